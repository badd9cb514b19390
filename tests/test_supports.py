"""Support helpers: node selection, which coordinates each support fixes, and the supports
against plate and beam theory (Navier, cantilever, tube between rigid diaphragms)."""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate, tube
from exudyn_ancf_tri.kernels.statics import solve_static as newton_static
from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri import (PlaneStressCorrectedSVK, add_plate, clamped_coordinates, default_settings,
                             nodes_on_segment, nodes_where, rigid_diaphragm_coordinates,
                             simply_supported_coordinates, solve_static)


def names(mesh, coordinates):
    """{(node, vector, component)} of global coordinate indices, for readable assertions."""
    out = set()
    for c in coordinates:
        node = int(np.searchsorted(mesh.offsets, c // 3, side="right") - 1)
        out.add((node, NODE_VECTORS[mesh.node_kinds[node]][c // 3 - mesh.offsets[node]], "xyz"[c % 3]))
    return out


# ------------------------------------------------------------ node selection
def test_nodes_on_segment_and_where():
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=2, ny=1)          # symmetric macro-elements: 5 x 3 corner grid
    left = nodes_on_segment(mesh, (0, 0, 0), (0, 0.5, 0))
    np.testing.assert_array_equal(mesh.straight[left, 1], [0, 0.25, 0.5])     # ordered from a to b
    assert np.all(mesh.straight[left, 0] == 0)
    back = nodes_on_segment(mesh, (0, 0.5, 0), (0, 0, 0))
    np.testing.assert_array_equal(back, left[::-1])
    half = nodes_on_segment(mesh, (0, 0, 0), (0.5, 0, 0))
    np.testing.assert_array_equal(mesh.straight[half, 0], [0, 0.25, 0.5])
    diagonal = nodes_on_segment(mesh, (0, 0, 0), (1.0, 0.5, 0))
    np.testing.assert_allclose(mesh.straight[diagonal, 1], 0.5 * mesh.straight[diagonal, 0])
    np.testing.assert_array_equal(nodes_where(mesh, lambda X: X[:, 0] == 0.0), np.sort(left))
    # a tube's end in its straight (arc length, y) and in its reference (curved) positions
    pipe = tube("FNMC", 0.05, 1.0, 0.002, 4, 2)
    end = nodes_on_segment(pipe, (0, 0, 0), (2 * np.pi * 0.05, 0, 0))
    np.testing.assert_array_equal(nodes_where(pipe, lambda X: X[:, 1] == 0.0, configuration="reference"),
                                  np.sort(end))
    assert len(end) == 2 * 4 + 1                                # seam node listed twice (tied copies)


def test_node_selection_errors():
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=1)
    with pytest.raises(ValueError, match="no node of the straight mesh lies on the segment"):
        nodes_on_segment(mesh, (0, 0.1, 0.1), (1, 0.1, 0.1))
    with pytest.raises(ValueError, match="zero length"):
        nodes_on_segment(mesh, (0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError, match="no node of the straight mesh satisfies"):
        nodes_where(mesh, lambda X: X[:, 0] > 2.0)
    with pytest.raises(ValueError, match="boolean array"):
        nodes_where(mesh, lambda X: X[:, 0])
    with pytest.raises(ValueError, match="configuration"):
        nodes_where(mesh, lambda X: X[:, 0] == 0, configuration="current")


# ------------------------------------------------------------ which coordinates
def test_each_support_fixes_the_coordinates_its_docstring_names():
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=1)
    edge = nodes_on_segment(mesh, (0, 0, 0), (1, 0, 0))          # along the straight x axis: r_s = r_x
    assert names(mesh, clamped_coordinates(mesh, edge)) == {
        (k, v, s) for k in edge for v in ("r", "r_x", "r_y", "r_z") for s in "xyz"}
    assert names(mesh, simply_supported_coordinates(mesh, edge)) == {(k, "r", s) for k in edge for s in "xyz"}
    assert names(mesh, simply_supported_coordinates(mesh, edge, kind="hard")) == {
        (k, v, s) for k in edge for v in ("r", "r_x") for s in "xyz"}
    assert names(mesh, simply_supported_coordinates(mesh, edge, kind="hard", components="z")) == {
        (k, v, "z") for k in edge for v in ("r", "r_x")}
    side = nodes_on_segment(mesh, (1, 0, 0), (1, 0.5, 0))        # along y: r_s = r_y
    assert names(mesh, simply_supported_coordinates(mesh, side, kind="hard")) == {
        (k, v, s) for k in side for v in ("r", "r_y") for s in "xyz"}
    # a rigid diaphragm with normal x: the in-plane (y, z) components of r and r_s
    assert names(mesh, rigid_diaphragm_coordinates(mesh, side, "x")) == {
        (k, v, s) for k in side for v in ("r", "r_y") for s in "yz"}
    np.testing.assert_array_equal(rigid_diaphragm_coordinates(mesh, side, [-2.0, 0, 0]),
                                  rigid_diaphragm_coordinates(mesh, side, "x"))
    # an FNMC centre node carries r only; TNL/SNQ nodes r and r_z, and hard = soft for them
    centre = mesh.node_kinds.index("position")
    assert names(mesh, clamped_coordinates(mesh, [centre])) == {(centre, "r", s) for s in "xyz"}
    snq = plate("SNQ", 1.0, 0.5, 0.01, nm=1)
    e2 = nodes_on_segment(snq, (0, 0, 0), (1, 0, 0))
    assert len(e2) == 5                                          # corners and mid-side nodes
    assert names(snq, clamped_coordinates(snq, e2)) == {(k, v, s) for k in e2 for v in ("r", "r_z") for s in "xyz"}
    np.testing.assert_array_equal(simply_supported_coordinates(snq, e2, kind="hard"),
                                  simply_supported_coordinates(snq, e2, kind="soft"))


def test_support_input_errors():
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=1)
    edge = nodes_on_segment(mesh, (0, 0, 0), (1, 0, 0))
    for fn in (clamped_coordinates, simply_supported_coordinates):
        with pytest.raises(ValueError, match="empty node set"):
            fn(mesh, [])
        with pytest.raises(ValueError, match=rf"node\(s\) \[{mesh.n_nodes}\] do not exist"):
            fn(mesh, [0, mesh.n_nodes])
        with pytest.raises(ValueError, match=r"node\(s\) \[-1\] do not exist"):
            fn(mesh, [-1])
        with pytest.raises(ValueError, match="node indices"):
            fn(mesh, [0.5])
    with pytest.raises(ValueError, match="kind must be 'soft' or 'hard'"):
        simply_supported_coordinates(mesh, edge, kind="pinned")
    with pytest.raises(ValueError, match="components"):
        simply_supported_coordinates(mesh, edge, components="w")
    diagonal = nodes_on_segment(mesh, (0, 0, 0), (1, 0.5, 0))
    simply_supported_coordinates(mesh, diagonal, kind="soft")    # positions only: any edge is fine
    with pytest.raises(ValueError, match="not along a global axis"):
        simply_supported_coordinates(mesh, diagonal, kind="hard")
    with pytest.raises(ValueError, match="do not lie on one straight line"):
        simply_supported_coordinates(mesh, mesh.boundary_nodes(), kind="hard")
    with pytest.raises(ValueError, match="give edge_direction"):
        simply_supported_coordinates(mesh, edge[:1], kind="hard")
    assert len(simply_supported_coordinates(mesh, edge[:1], kind="hard", edge_direction=[1, 0, 0])) == 6
    with pytest.raises(ValueError, match="not along a global axis"):
        rigid_diaphragm_coordinates(mesh, edge, [1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="normal must be"):
        rigid_diaphragm_coordinates(mesh, edge, "xy")


# ------------------------------------------------------------ against theory
NAVIER = 0.00406235                 # w_max D / (q a^4), simply supported square plate, uniform q, nu = 0.3


@pytest.fixture(scope="module")
def navier_runs():
    """Square steel plate a = 1 m, h = 0.01 m (a/h = 100), FNMC, PlaneStressCorrectedSVK
    (nu = 0.3), uniform load q = rho g h (gravity; w/h ~ 2e-3: linear), all four edges simply
    supported; static Newton on the kernels. Returns {(nm, kind): (w_centre D/(q a^4), max |w|
    along the edge between its nodes / w_centre)}."""
    a, h, E, nu, rho, g = 1.0, 0.01, 2.1e11, 0.3, 7860.0, 9.81
    D, q = E * h**3 / (12 * (1 - nu**2)), rho * g * h
    corners = [(0, 0, 0), (a, 0, 0), (a, a, 0), (0, a, 0)]
    out = {}
    for nm in (4, 6):
        mesh = plate("FNMC", a, a, h, nm=nm)
        kern = MeshKernels(mesh, PlaneStressCorrectedSVK(E, nu, rho))
        edge_points = [((j + 0.5) * a / (2 * nm), 0.0, 0.0) for j in range(2 * nm)]    # between edge nodes
        hits = [kern.locate(p)[0] for p in edge_points]
        for kind in ("soft", "hard"):
            fixed = np.unique(np.concatenate([
                simply_supported_coordinates(mesh, nodes_on_segment(mesh, p0, p1), kind=kind)
                for p0, p1 in zip(corners, corners[1:] + corners[:1])]))
            qs, _ = newton_static(kern, mesh.q0, fixed, kern.body_force([0, 0, -g]))
            w = -qs[mesh.position_indices[mesh.node_at([a / 2, a / 2, 0]), 2]]
            w_edge = kern.position_at(qs, np.array([e for e, _ in hits]), np.array([p for _, p in hits]))[:, 2]
            out[nm, kind] = (w * D / (q * a**4), np.abs(w_edge).max() / w)
    return out


def test_simply_supported_square_plate_against_navier(navier_runs):
    """Measured w D/(q a^4) / 0.00406235: nm = 4 (128 triangles) 0.95379 soft, 0.95377 hard;
    nm = 6 (288) 0.98125 soft, 0.98118 hard: within 2.5 % at nm = 6, the error falling by more
    than half from 4 to 6. Hard holds the whole edge line (w between edge nodes 0 to round-off,
    2e-16 of w_max); soft holds the nodes only (the edge waves between them by 3.1e-4 / 1.0e-4
    of w_max at nm = 4 / 6) and is slightly more flexible."""
    for kind in ("soft", "hard"):
        err4, err6 = (abs(navier_runs[nm, kind][0] / NAVIER - 1) for nm in (4, 6))
        assert err6 < 0.025 and err6 < 0.5 * err4, (kind, err4, err6)
    for nm in (4, 6):
        (w_soft, wave_soft), (w_hard, wave_hard) = navier_runs[nm, "soft"], navier_runs[nm, "hard"]
        assert wave_hard < 1e-12
        assert wave_soft > 1e-5
        assert w_soft > w_hard


@pytest.mark.parametrize("element", ["FNMC", "SNQ"])
def test_clamped_cantilever_against_beam_theory(element):
    """Plate 1 x 0.1 x 0.01 m, nu = 0, clamped along x = 0 (clamped_coordinates through
    fix_coordinates, Exudyn SolveStatic), own weight: mean tip deflection against
    q L^4 / (8 E I) within 1 % (measured FNMC 0.9948, SNQ 0.9952 on 4 macro-elements)."""
    L, b, h, E, rho, g = 1.0, 0.1, 0.01, 2.1e11, 7860.0, 9.81
    mesh = plate(element, L, b, h, nm=4, ny=1)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E, 0.0, rho), gravity=[0, 0, -g])
    body.fix_coordinates(clamped_coordinates(mesh, nodes_on_segment(mesh, (0, 0, 0), (0, b, 0))))
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    tip = nodes_on_segment(mesh, (L, 0, 0), (L, b, 0))
    w = -np.mean(body.coordinates()[mesh.position_indices[tip, 2]])
    assert w / (rho * g * b * h * L**4 / (8 * E * b * h**3 / 12)) == pytest.approx(1.0, abs=0.01)


def test_tube_between_rigid_diaphragms_against_simply_supported_beam():
    """Closed aluminium tube R = 0.05 m, t = 2 mm, L = 1 m (FNMC, 6 x 4 macro-elements, seam
    tied), rigid diaphragms (normal y) at both ends and one axial coordinate fixed, own weight:
    mid-span sag of the centre line against the simply supported Timoshenko beam
    5 q L^4 / (384 E I) + q L^2 / (8 G A_s), I = pi R^3 t, A_s = pi R t: within 3 % (measured
    0.982; 0.988 on 8 x 6). Fixing the axial instead of an in-plane component would clamp the
    ends (measured 0.24)."""
    R, L, t, E, nu, rho, g = 0.05, 1.0, 0.002, 70e9, 0.3, 2700.0, 9.81
    mesh = tube("FNMC", R, L, t, 6, 4)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E, nu, rho), gravity=[0, 0, -g])
    ends = [nodes_on_segment(mesh, (0, y, 0), (2 * np.pi * R, y, 0)) for y in (0.0, L)]
    fixed = np.concatenate([rigid_diaphragm_coordinates(mesh, end, "y") for end in ends])
    body.fix_coordinates(np.r_[fixed, mesh.coordinate_index(ends[0][0], "r", "y")])
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    u = body.coordinates() - mesh.q0
    top, bottom = mesh.node_at([0.0, L / 2, 0.0]), mesh.node_at([np.pi * R, L / 2, 0.0])
    w = -0.5 * (u[mesh.position_indices[top, 2]] + u[mesh.position_indices[bottom, 2]])
    q, I, G, As = rho * g * 2 * np.pi * R * t, np.pi * R**3 * t, E / (2 * (1 + nu)), np.pi * R * t
    assert w / (5 * q * L**4 / (384 * E * I) + q * L**2 / (8 * G * As)) == pytest.approx(1.0, abs=0.03)
