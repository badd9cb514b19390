"""Mesh files in (meshio; the gmsh-made plate with a hole), ParaView files out (VTU/PVD)."""
import dataclasses
import warnings
import numpy as np
import pytest
from models import common, plate_with_hole

from exudyn_ancf_tri import MeshKernels, read_mesh, rectangle_triangulation, write_vtu
from exudyn_ancf_tri.results.vtu import nodal_fields

meshio = pytest.importorskip("meshio")


def test_read_gmsh_plate_with_hole():
    mesh = read_mesh(plate_with_hole.MESH, "FNMC", 0.05)
    assert mesh.n_elements == 223 and mesh.n_corner_nodes == 138
    v = mesh.corner_vertices()
    assert np.all(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2] > 0)     # counter-clockwise
    r = np.linalg.norm(mesh.straight[:mesh.n_corner_nodes, :2] - 0.5, axis=1)
    assert r.min() == pytest.approx(0.2, abs=1e-9)                              # the hole's rim


def _write(tmp_path, points, cells, name="m.vtu"):
    path = tmp_path / name
    meshio.write(path, meshio.Mesh(np.asarray(points, float), [("triangle", np.asarray(cells))]))
    return path


def test_bad_files_are_rejected(tmp_path):
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [-1, 0.5, 0]]
    with pytest.raises(ValueError, match=r"non-manifold edge \[1, 2\] is shared by cells \[0, 1, 2\]"):
        read_mesh(_write(tmp_path, pts, [[0, 1, 2], [1, 3, 2], [1, 2, 4]]), "TN1", 0.01)
    with pytest.raises(ValueError, match="mixed orientation"):
        read_mesh(_write(tmp_path, pts[:4], [[0, 1, 2], [1, 2, 3]]), "TN1", 0.01)
    flipped = read_mesh(_write(tmp_path, pts[:4], [[0, 2, 1], [1, 2, 3]]), "TN1", 0.01)   # all clockwise
    assert flipped.n_elements == 2
    with pytest.raises(ValueError, match="no triangle or triangle6 cells"):
        path = tmp_path / "lines.vtu"
        meshio.write(path, meshio.Mesh(np.asarray(pts, float), [("line", np.array([[0, 1]]))]))
        read_mesh(path, "TN1", 0.01)


def test_plate_with_hole_runs_and_writes_paraview_files(tmp_path):
    args = common.parser("t", element="TN2").parse_args(["--end-time", "0.04", "--step", "1e-3"])
    args.mesh, args.vtk, args.vtk_period = str(plate_with_hole.MESH), str(tmp_path / "vtu"), 0.02
    run = plate_with_hole.build(args)
    res = common.simulate(run, args)
    assert res["B"][-1][2] < -0.005                                             # it swings
    pvd = (tmp_path / "vtu" / "plate_with_hole.pvd").read_text()
    assert pvd.count("<DataSet") == 3                                           # t = 0, 0.02, 0.04
    last = meshio.read(tmp_path / "vtu" / "plate_with_hole_0002.vtu")
    body = run.body
    q = body.coordinates()
    np.testing.assert_allclose(last.points, body.mesh.positions(q)[:body.mesh.n_corner_nodes], atol=1e-12)
    fields = nodal_fields(body.kernels, q)
    np.testing.assert_allclose(last.point_data["pk2_stress"], fields["pk2_stress"], rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(last.point_data["displacement"][:, 2].min(), q[body.mesh.position_indices[:, 2]].min(),
                               atol=1e-12)


def test_render_png_for_docs(tmp_path, steel):
    from exudyn_ancf_tri import plate, render_png
    mesh = plate("RECT", 1, 1, 0.1, nm=2)
    q = mesh.q0.copy()
    q[mesh.position_indices[:, 2]] += 0.05 * mesh.straight[:, 0] ** 2
    path = render_png(tmp_path / "r.png", mesh, q, MeshKernels(mesh, steel))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10000
    render_png(tmp_path / "d.png", mesh, q)          # without kernels: displacement magnitude


def test_write_vtu_round_trip_rectangle(tmp_path, steel):
    from exudyn_ancf_tri import plate
    mesh = plate("RECT", 1, 1, 0.1, nm=3)
    kern = MeshKernels(mesh, steel)
    q = mesh.q0.copy()
    q[mesh.position_indices[:, 2]] += 0.01 * mesh.straight[:, 0] ** 2
    write_vtu(tmp_path / "r.vtu", mesh, q, kern)
    back = meshio.read(tmp_path / "r.vtu")
    assert back.cells[0].type == "quad" and len(back.cells[0].data) == 9
    np.testing.assert_allclose(back.point_data["displacement"][:, 2], 0.01 * mesh.straight[:16, 0] ** 2, atol=1e-15)


def test_gmsh_makes_the_mesh(tmp_path):
    pytest.importorskip("gmsh")
    from models.make_plate_with_hole import make
    mesh = read_mesh(make(tmp_path / "hole.msh", size=0.2), "TN1", 0.05)
    assert mesh.n_elements > 30
    assert MeshKernels(mesh, __import__("exudyn_ancf_tri").SaintVenantKirchhoff(2.1e6, 0.27, 7860)).dV.sum() == \
        pytest.approx((1 - np.pi * 0.2**2) * 0.05, rel=2e-2)          # polygonal hole: area within 2 %


def _cylinder(nm, angle=np.pi / 2, R=1.0):
    from exudyn_ancf_tri import rectangle_triangulation
    pts, tris = rectangle_triangulation(angle * R, 1.0, nm, 2, "symmetric")
    a = pts[:, 0] / R
    return np.c_[R * np.sin(a), pts[:, 1], R * (np.cos(a) - 1)], tris


def _radius_error(kern, R=1.0):
    pp = np.array([[1 / 3, 1 / 3, 1 / 3, 0], [.5, .5, 0, 0], [0, .5, .5, 0], [.5, 0, .5, 0]])
    x = kern.position_at(kern.mesh.q0, np.repeat(np.arange(kern.nE), 4), np.tile(pp, (kern.nE, 1)))
    return np.abs(np.hypot(x[:, 0], x[:, 2] + R) - R).max()


@pytest.mark.parametrize("element", ["FNMC", "TN2", "SNQ"])
def test_curved_mesh_file_gets_smooth_nodal_gradients(tmp_path, element, steel):
    """A triangulated quarter cylinder read from a file: closer to the
    cylinder between the nodes than the flat facets, more so on finer meshes."""
    from exudyn_ancf_tri import Mesh
    errors = []
    for nm in (2, 4):
        pts, tris = _cylinder(nm)
        with warnings.catch_warnings():           # 4 around: cells 39 deg steep, warned (test_steep_surface_...)
            warnings.filterwarnings("ignore", ".*read as a graph over its best-fit plane, the surface is steep")
            mesh = read_mesh(_write(tmp_path, pts, tris, f"cyl{nm}.vtu"), element, 0.02)
        kern = MeshKernels(mesh, steel)
        # (F = R at q0 holds by construction, u = q - q0; the radius error between the nodes is the check)
        errors.append(_radius_error(kern))
        faceted = _radius_error(MeshKernels(Mesh.from_arrays(pts, tris, "FNMC", 0.02), steel))
        assert errors[-1] < 0.6 * faceted
    assert errors[1] < 0.5 * errors[0]


def test_folded_surface_is_rejected(tmp_path):
    pts, tris = _cylinder(3, angle=1.5 * np.pi)
    with pytest.raises(ValueError, match="not a graph over its best-fit plane"):
        read_mesh(_write(tmp_path, pts, tris, "fold.vtu"), "TN1", 0.02)


def _triangle6(param, tris, mapping):
    """Quadratic triangles from a corner triangulation of a parameter domain: points
    mapped by ``mapping`` (N, 2) -> (N, 3), one mid-side point per edge on the mapped curve."""
    edges = np.sort(tris[:, [[0, 1], [1, 2], [2, 0]]], axis=2).reshape(-1, 2)
    uniq, inv = np.unique(edges, axis=0, return_inverse=True)
    mid = param[uniq].mean(axis=1)
    pts = mapping(np.vstack([param, mid]))
    return pts, np.c_[tris, len(param) + inv.reshape(-1, 3)]


def test_snq_takes_midside_nodes_from_six_node_files(tmp_path, steel):
    """An annular sector (r in [0.5, 1], quarter turn) whose mid-side nodes lie on the arcs:
    read as 6-node triangles, SNQ's area is far closer to the exact one than with chords;
    the ANCF triangles read the same file by its corners."""
    from exudyn_ancf_tri import rectangle_triangulation
    param, tris = rectangle_triangulation(0.5, np.pi / 2, 2, 3, "symmetric")
    r, t = 0.5 + param[:, 0], param[:, 1]

    def annulus(p):
        return np.c_[(0.5 + p[:, 0]) * np.cos(p[:, 1]), (0.5 + p[:, 0]) * np.sin(p[:, 1]), 0 * p[:, 0]]
    pts6, cells6 = _triangle6(param[:, :2], tris, annulus)
    path6 = tmp_path / "sector6.vtu"
    meshio.write(path6, meshio.Mesh(pts6, [("triangle6", cells6)]))
    path3 = _write(tmp_path, np.c_[r * np.cos(t), r * np.sin(t), 0 * r], tris, "sector3.vtu")
    exact = np.pi / 4 * (1 - 0.25) * 0.01 * steel.density
    mass = {name: MeshKernels(read_mesh(path, "SNQ", 0.01), steel).mass_properties()["mass"]
            for name, path in (("six", path6), ("three", path3))}
    assert abs(mass["three"] / exact - 1) > 3e-3                      # chords cut the arcs off
    assert abs(mass["six"] / exact - 1) < 0.05 * abs(mass["three"] / exact - 1)
    fnmc = read_mesh(path6, "FNMC", 0.01)
    assert fnmc.n_corner_nodes == len(r) and fnmc.n_elements == len(tris)
    snq = read_mesh(path6, "SNQ", 0.01)
    np.testing.assert_allclose(np.linalg.norm(snq.positions(snq.q0)[:, :2], axis=1).max(), 1.0, atol=1e-12)
    # the curved reference between the nodes: the mass above (the arcs), not strain at q0 (zero by construction)


def _ring_file(tmp_path, n_around=32, R=1.0, width=0.2, seam=6):
    """A closed ring (axis y) as a VTU with point data "uv": the (u, v) rectangle
    [0, 2 pi R] x [0, width] wrapped round, the seam ``seam`` grid steps from the top, so
    the seam nodes appear twice (u = 0 and u = 2 pi R)."""
    from exudyn_ancf_tri import rectangle_triangulation
    uv, tris = rectangle_triangulation(2 * np.pi * R, width, n_around, 1, "symmetric")
    theta = uv[:, 0] / R + seam * np.pi / n_around
    pts = np.c_[R * np.sin(theta), uv[:, 1], R * np.cos(theta)]
    path = tmp_path / "ring.vtu"
    meshio.write(path, meshio.Mesh(pts, [("triangle", tris)], point_data={"uv": uv[:, :2]}))
    return path


@pytest.mark.parametrize("element", ["FNMC", "SNQ"])
def test_closed_ring_from_uv_file_pinched_matches_ring_theory(tmp_path, element):
    """A closed ring read with (u, v) coordinates: its seam is tied, and pinched by P
    (Exudyn SolveStatic, supported on its bottom line) its diameter shrinks by (pi/4 - 2/pi) P R^3 / (E I) (thin-ring theory, nu = 0) within 1.5 % on 32
    macro-elements around (R/h = 50; on 16 the curved elements are 23 % too stiff, membrane
    locking; on 64 within 0.4 %); with the seam left open it would be several times softer."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
    from closed_shells import pinched_ring_deflection, ring_theory
    from exudyn_ancf_tri import SaintVenantKirchhoff
    R, b, h, E, P = 1.0, 0.2, 0.02, 1e7, 0.05
    mesh = read_mesh(_ring_file(tmp_path, R=R, width=b), element, h, uv="uv")
    assert len(mesh.ties) == (3 if element == "FNMC" else 5)           # seam corners (+ SNQ mid-sides)
    law = SaintVenantKirchhoff(E, 0.0, 1.0)
    theory = ring_theory(P, R, E, b, h)
    closed = pinched_ring_deflection(mesh, law, P, R)
    print(f"{element}: closed ring {closed:.6e}, theory {theory:.6e}, ratio {closed / theory:.4f}")
    assert closed == pytest.approx(theory, rel=0.015)
    open_seam = dataclasses.replace(mesh, ties=np.zeros((0, 2), np.int64))
    assert pinched_ring_deflection(open_seam, law, P, R) > 3 * closed


def test_seam_that_is_not_a_translation_is_rejected():
    """A ring whose u runs twice as fast on one half: at the seam the two sides' (u, v)
    scales differ, so no single set of nodal gradients fits; the reader says where."""
    from exudyn_ancf_tri import rectangle_triangulation
    from exudyn_ancf_tri.meshes.reading import surface_mesh
    uv, tris = rectangle_triangulation(2 * np.pi, 0.2, 32, 1, "symmetric")
    pts = np.c_[np.sin(uv[:, 0]), uv[:, 1], np.cos(uv[:, 0])]
    u = np.where(uv[:, 0] > np.pi, np.pi + 2 * (uv[:, 0] - np.pi), uv[:, 0])
    with pytest.raises(ValueError, match=r"does not describe the surface smoothly around node \d+"):
        surface_mesh(pts, tris, np.c_[u, uv[:, 1]], "FNMC", 0.02)
    assert len(surface_mesh(pts, tris, uv[:, :2], "FNMC", 0.02).ties) == 3


def test_gmsh_order2_plate_with_hole_gives_snq_a_round_hole(steel):
    """The gmsh-made 6-node mesh (models/make_plate_with_hole.py --order 2; same 223 triangles):
    SNQ's area, from the mass, is exact to 2e-5 against 5.5e-3 with the 3-node file's chords."""
    order2 = plate_with_hole.MESH.with_name("plate_with_hole_order2.msh")
    exact = (1 - np.pi * 0.2**2) * 0.05 * steel.density
    err = {}
    for name, path in (("order2", order2), ("order1", plate_with_hole.MESH)):
        mesh = read_mesh(path, "SNQ", 0.05)
        assert mesh.n_elements == 223
        err[name] = abs(MeshKernels(mesh, steel).mass_properties()["mass"] / exact - 1)
    assert err["order2"] < 2e-5 < 1e-3 < err["order1"]


def test_uv_input_errors_are_clear(tmp_path):
    path = _ring_file(tmp_path, n_around=8)
    with pytest.raises(ValueError, match=r"no point data 'UV' \(has \['uv'\]\)"):
        read_mesh(path, "FNMC", 0.01, uv="UV")
    with pytest.raises(ValueError, match=r"uv must have shape \(\d+, 2\), got \(3, 2\)"):
        read_mesh(path, "FNMC", 0.01, uv=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="either uv .* or reference"):
        read_mesh(path, "FNMC", 0.01, uv="uv", reference=lambda xy: None)


def test_nodal_fields_are_one_value_across_a_tied_seam(steel):
    """SNQ (fields differ between elements) on a bent tube: both copies of every seam node get
    the average over the elements of both sides."""
    from exudyn_ancf_tri import transform_coordinates, tube
    from tests.conftest import large_deformation
    mesh = tube("SNQ", 0.05, 0.2, 0.005, 4, 1)
    kern = MeshKernels(mesh, steel)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.2))
    f = nodal_fields(kern, q)["pk2_stress"]
    corner_ties = mesh.ties[np.all(mesh.ties < mesh.n_corner_nodes, axis=1)]
    assert len(corner_ties) == 3
    np.testing.assert_array_equal(f[corner_ties[:, 0]], f[corner_ties[:, 1]])
    assert np.abs(f).max() > 0


def test_midside_directors_of_a_fitted_surface_are_as_good_as_the_fits():
    """Mutant fileio-fit-dv-factor (the fitted surface's dX/dv without the 2 of its dv^2 term):
    SNQ's mid-side nodes take their director from the nearest corner's quadratic fit evaluated
    half an edge away, so a wrong derivative of the fit shows there (at the corners du = dv = 0
    and the fit's own gradients are used). A spherical cap (radius 1, 0.8 x 0.8, 4 x 4 squares)
    from points: measured max director error at the mid-side nodes 1.0x that at the corners
    (0.7-1.3x on 2 x 2 ... 8 x 8), the mutant 3.7x (4.5-5.2x); bound 2x."""
    from exudyn_ancf_tri.meshes.reading import curved_mesh
    pts, tris = rectangle_triangulation(0.8, 0.8, 4, 4, "asymmetric")
    x, y = pts[:, 0] - 0.4, pts[:, 1] - 0.4
    P = np.c_[x, y, np.sqrt(1.0 - x**2 - y**2) - 1.0]                # sphere about (0, 0, -1)
    mesh = curved_mesh(P, tris, "SNQ", 0.01)

    def director_error(nodes):
        X = mesh.positions(mesh.q0)[nodes]
        d = np.array([mesh.q0[mesh.node_coordinates(k)][3:] for k in nodes])
        n = (X - [0.0, 0.0, -1.0]) / np.linalg.norm(X - [0.0, 0.0, -1.0], axis=1)[:, None]
        return np.abs(d - n).max()

    corner = director_error(np.arange(mesh.n_corner_nodes))
    midside = director_error(np.unique(mesh.connectivity[:, 3:]))
    assert midside < 2.0 * corner, (midside, corner)


def _jittered_quarter_cylinder(tmp_path, n=6, R=1.0, L=1.0, angle=np.pi / 2):
    """A gmsh-like (unstructured) quarter cylinder of axis y: a jittered n x n grid of arc length s and
    y, Delaunay-triangulated, at X = (R sin(s/R), y, R (cos(s/R) - 1)): the top edge x = 0 lies on the
    symmetry plane with normal x. Written with point data "uv" = (s, y)."""
    from scipy.spatial import Delaunay
    rng = np.random.default_rng(0)
    S, Y = (a.copy() for a in np.meshgrid(np.linspace(0, angle * R, n + 1), np.linspace(0, L, n + 1), indexing="ij"))
    S[1:-1, 1:-1] += rng.uniform(-0.25, 0.25, (n - 1, n - 1)) * angle * R / n
    Y[1:-1, 1:-1] += rng.uniform(-0.25, 0.25, (n - 1, n - 1)) * L / n
    uv = np.c_[S.ravel(), Y.ravel()]
    tris = Delaunay(uv).simplices
    pts = np.c_[R * np.sin(uv[:, 0] / R), uv[:, 1], R * (np.cos(uv[:, 0] / R) - 1)]
    path = tmp_path / f"quarter{n}.vtu"
    meshio.write(path, meshio.Mesh(pts, [("triangle", tris)], point_data={"uv": uv}))
    return path


def test_steep_surface_read_as_a_graph_warns_and_symmetry_atol_is_explained(tmp_path, steel):
    """Issue 22.12: a quarter cylinder read as a graph over its best-fit plane (cells up to 40 deg
    from it) warns and points to uv=; read with arc-length uv= it does not, and its reference radius
    is 5 (6 cells along the arc) to 30 (12) times closer. On the symmetry plane x = 0 the fitted
    r_x is 0.4 % (uv=) or 3.6 % (graph) off the plane's normal: the default atol refuses, naming the
    angles and atol; atol=1e-2 takes the uv= mesh. A closed cylinder is no graph: refused, uv= named."""
    from exudyn_ancf_tri.meshes.reading import STEEP_TILT_DEG
    for n, factor in ((6, 5.0), (12, 25.0)):
        path = _jittered_quarter_cylinder(tmp_path, n)
        with pytest.warns(UserWarning, match=rf"surface is steep: cells up to (39|4\d) deg from that plane \(more than "
                                             rf"{STEEP_TILT_DEG:g}.*read_mesh\(\.\.\., uv=\.\.\.\)"):
            graph = read_mesh(path, "FNMC", 0.01)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            arc = read_mesh(path, "FNMC", 0.01, uv="uv")
        errors = [_radius_error(MeshKernels(m, steel)) for m in (graph, arc)]
        assert errors[0] > factor * errors[1], (n, errors)
    path = _jittered_quarter_cylinder(tmp_path, 6)
    with pytest.warns(UserWarning, match="steep"):
        graph = read_mesh(path, "FNMC", 0.01)
    arc = read_mesh(path, "FNMC", 0.01, uv="uv")
    for mesh, off in ((arc, 0.0044), (graph, 0.036)):
        top = np.flatnonzero(np.abs(mesh.positions(mesh.q0)[:, 0]) < 1e-9)
        with pytest.raises(ValueError, match=r"r_x = .* is neither in nor normal to the symmetry plane with normal x: "
                                             r"[\d.]+ deg out of the plane, [\d.]+ deg off its normal \(sine .*; "
                                             r"atol = 1e-09\)\. A mesh read from a file has fitted gradients"):
            mesh.symmetry_coordinates(top, "x")
        with pytest.raises(ValueError, match="neither in nor normal"):
            mesh.symmetry_coordinates(top, "x", atol=0.5 * off)            # the worst vector: about `off`
        fixed = mesh.symmetry_coordinates(top, "x", atol=2 * off)
        assert len(fixed) >= 3 * len(top)                                    # per node: r_x, r_y, r_z, r (x)
    assert len(arc.symmetry_coordinates(np.flatnonzero(np.abs(arc.positions(arc.q0)[:, 0]) < 1e-9), "x",
                                        atol=1e-2))
    ring = _ring_file(tmp_path)                                              # closed, read without uv=
    with pytest.raises(ValueError, match=r"fold over; a closed cylinder or tube.*uv=\.\.\.\); a closed one lists"):
        read_mesh(ring, "FNMC", 0.01)
