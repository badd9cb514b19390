"""Triangle-mesh obstacles and plate-plate / self contact: the closest point against brute
force, a TriangleMesh brick against the analytic Box, the sign on a dented (non-convex) cube
against the winding number, a flat TriangleMesh against the Plane, the pair forces (balance,
symmetric treatment, a folded strip's self-contact, the nearest layer) and their jacobians
against finite differences, and in Exudyn a plate resting on a mesh box and a small plate
resting on a larger clamped plate (contact force = weight, the plates' forces summing to zero)."""
import exudyn as exu
import exudyn.graphics as gr
import numpy as np
import pytest

from exudyn_ancf_tri import (Box, Mesh, MeshKernels, Plane, PlaneStressCorrectedSVK, TriangleMesh, add_clamp, add_contact,
                             add_plate, add_plate_contact, default_settings, nodes_on_segment, plate, solve_dynamic,
                             solve_static)
from exudyn_ancf_tri.kernels.contact import PenaltyContact, contact_points
from exudyn_ancf_tri.kernels.contact_pairs import PlatePairs
from exudyn_ancf_tri.kernels.contact_triangles import FACE, closest_points

LAW = PlaneStressCorrectedSVK(1e8, 0.3, 1000.0)
RNG = np.random.default_rng(11)


# ------------------------------------------------------------------ closest point, mesh distance
def test_closest_point_matches_brute_force_sampling():
    P = 300
    a, b, c = (RNG.standard_normal((P, 3)) for _ in range(3))
    x = 2.0 * RNG.standard_normal((P, 3))
    cp, lam, feature = closest_points(x, a, b, c)
    assert np.allclose(np.einsum("pk,pki->pi", lam, np.stack([a, b, c], axis=1)), cp) and np.all(lam >= 0)
    s = np.linspace(0.0, 1.0, 241)
    U, V = np.meshgrid(s, s)
    inside = U + V <= 1.0
    U, V = U[inside], V[inside]
    samples = a[:, None] + U[None, :, None] * (b - a)[:, None] + V[None, :, None] * (c - a)[:, None]
    d_brute = np.linalg.norm(samples - x[:, None], axis=2).min(axis=1)
    d = np.linalg.norm(cp - x, axis=1)
    assert np.all(d <= d_brute + 1e-12)                      # never worse than any sample
    longest = np.max([np.linalg.norm(e, axis=1) for e in (b - a, c - a)], axis=0)
    assert np.all(d_brute - d <= 1.5 * longest / 240)             # within the sampling grid's spacing
    assert len(np.unique(feature)) == 7                      # every region was exercised


def test_mesh_brick_is_the_analytic_box():
    """exudyn.graphics.Brick as a TriangleMesh: g, n and dn/dx equal the Box's (inside:
    nearest face; outside: face, edge, corner) on random points around it."""
    tm = TriangleMesh.from_graphics_data(gr.Brick(centerPoint=[0.1, 0.2, 0.3], size=[1.0, 2.0, 3.0]), margin=5.0)
    assert len(tm.points) == 8 and len(tm.triangles) == 12
    box = Box([0.1, 0.2, 0.3], [0.5, 1.0, 1.5])
    x = RNG.uniform(-2.0, 2.0, (3000, 3))
    (g, n, H), (gb, nb, Hb) = tm.evaluate(x), box.evaluate(x)
    assert np.count_nonzero(g < 0) > 100
    assert np.allclose(g, gb, atol=1e-12) and np.allclose(n, nb, atol=1e-12) and np.allclose(H, Hb, atol=1e-9)


def _winding_number(x, points, triangles):
    """Generalized winding number (P,) of a closed mesh (Van Oosterom & Strackee solid angles): 1 inside, 0 outside."""
    a, b, c = (points[triangles[:, k]][None] - x[:, None] for k in range(3))     # (P, T, 3)
    la, lb, lc = (np.linalg.norm(v, axis=2) for v in (a, b, c))
    num = np.einsum("pti,pti->pt", a, np.cross(b, c))
    den = la * lb * lc + np.einsum("pti,pti->pt", a, b) * lc + np.einsum("pti,pti->pt", b, c) * la \
        + np.einsum("pti,pti->pt", c, a) * lb
    return (2.0 * np.arctan2(num, den)).sum(axis=1) / (4.0 * np.pi)


def test_sign_on_a_dented_cube_follows_the_pseudo_normals():
    """A unit cube with one corner pushed in (concave edges, a saddle vertex): the sign of g is
    the inside test (winding number) at points around the dent, where facet normals alone
    disagree; the duplicated points of a flat-shaded TriangleList are merged."""
    data = gr.Brick(centerPoint=[0.5, 0.5, 0.5], size=[1.0, 1.0, 1.0])
    pts, tri = np.asarray(data["points"], float).reshape(-1, 3), np.asarray(data["triangles"]).reshape(-1, 3)
    corner = int(np.argmin(np.linalg.norm(pts - [1.0, 1.0, 1.0], axis=1)))
    pts[corner] = [0.6, 0.6, 0.6]
    flat = {"type": "TriangleList", "points": pts[tri].reshape(-1), "triangles": np.arange(3 * len(tri))}  # per face
    tm = TriangleMesh.from_graphics_data(flat, margin=2.0)
    assert len(tm.points) == 8
    near = np.repeat(tm.points, 2000, axis=0) + 0.1 * RNG.standard_normal((8 * 2000, 3))   # around every vertex
    x = np.r_[0.6 + 0.25 * RNG.standard_normal((4000, 3)), near]
    inside = _winding_number(x, tm.points, tm.triangles) > 0.5
    g = tm.distance(x)
    assert 0.2 < inside.mean() < 0.8
    assert np.array_equal(g < 0, inside)


def test_far_points_are_out_of_contact_and_bad_meshes_raise():
    tm = TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], margin=0.1)
    g, n, H = tm.evaluate([[0.2, 0.2, 0.05], [0.2, 0.2, 5.0]])
    assert np.isclose(g[0], 0.05) and g[1] == np.inf and np.all(n[1] == 0)
    with pytest.raises(ValueError, match="degenerate"):
        TriangleMesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]])
    with pytest.raises(ValueError, match="index points"):
        TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]])
    with pytest.raises(TypeError, match="TriangleList"):
        TriangleMesh.from_graphics_data({"type": "Line", "data": []})


def test_stl_round_trip(tmp_path):
    meshio = pytest.importorskip("meshio")
    data = gr.Brick(centerPoint=[0.0, 0.0, 0.0], size=[1.0, 1.0, 1.0])
    pts = np.asarray(data["points"], float).reshape(-1, 3)
    meshio.write(tmp_path / "brick.stl", meshio.Mesh(pts, [("triangle", np.asarray(data["triangles"]).reshape(-1, 3))]))
    tm = TriangleMesh.from_stl(tmp_path / "brick.stl")
    assert len(tm.points) == 8 and np.isclose(tm.distance([[0.0, 0.0, 0.0]])[0], -0.5)


def _square_mesh(z=0.0, size=2.0, n=4):
    s = np.linspace(-size / 2, size / 2, n + 1)
    X, Y = np.meshgrid(s, s)
    pts = np.c_[X.ravel(), Y.ravel(), np.full(X.size, z)]
    k = np.arange(n * n).reshape(n, n) + np.arange(n)[:, None]
    tri = np.r_[np.c_[k.ravel(), k.ravel() + 1, k.ravel() + n + 2], np.c_[k.ravel(), k.ravel() + n + 2, k.ravel() + n + 1]]
    return TriangleMesh(pts, tri)


@pytest.fixture(scope="module")
def kernels():
    return MeshKernels(plate("FNMC", 0.2, 0.2, 0.005, nm=1), LAW)


def test_flat_mesh_square_gives_the_planes_contact_forces(kernels):
    mesh = kernels.mesh
    cp = contact_points(kernels, "nodes+midpoints")
    args = (1e6, 50.0, 0.4, 1e-4, 1e-2)
    q = mesh.q0 + 1e-3 * RNG.standard_normal(mesh.n_coordinates)
    v = 0.3 * RNG.standard_normal(mesh.n_coordinates)
    Qp, Kp, Dp = PenaltyContact(cp, Plane([0, 0, 0], [0, 0, 1]), *args).force_and_jacobian(q, v)
    Qm, Km, Dm = PenaltyContact(cp, _square_mesh(), *args).force_and_jacobian(q, v)
    assert np.abs(Qp).max() > 0
    assert np.allclose(Qm, Qp, rtol=1e-12, atol=1e-12 * np.abs(Qp).max())
    assert abs(Km - Kp).max() <= 1e-12 * abs(Kp).max() and abs(Dm - Dp).max() <= 1e-12 * abs(Dp).max()


def test_mesh_obstacle_jacobian_at_edges_by_finite_differences(kernels):
    """A plate over the rim of a TriangleMesh box: points meet faces, edges and corners."""
    mesh = kernels.mesh
    cp = contact_points(kernels, "nodes+midpoints")
    tm = TriangleMesh.from_graphics_data(gr.Brick(centerPoint=[0.05, 0.05, -0.05], size=[0.1, 0.1, 0.1002]))
    pc = PenaltyContact(cp, tm, 1e6, 50.0, 0.4, 1e-4, 1e-2, delta_d=3e-4)
    q = mesh.q0 + 1e-4 * RNG.standard_normal(mesh.n_coordinates)
    v = 0.3 * RNG.standard_normal(mesh.n_coordinates)
    Q, K, D = pc.force_and_jacobian(q, v)
    assert np.count_nonzero(pc.penetration(q)) >= 1
    eps, dq = 1e-8, RNG.standard_normal(mesh.n_coordinates)
    fd_K = -(pc.force(q + eps * dq, v) - pc.force(q - eps * dq, v)) / (2 * eps)
    fd_D = -(pc.force(q, v + eps * dq) - pc.force(q, v - eps * dq)) / (2 * eps)
    assert np.linalg.norm(K @ dq - fd_K) < 1e-6 * np.linalg.norm(fd_K)
    assert np.linalg.norm(D @ dq - fd_D) < 1e-6 * np.linalg.norm(fd_D)


# ------------------------------------------------------------------ plate pairs (kernels)
def _two_plates(gap=-2e-4, h=0.01, element="FNMC"):
    A = plate(element, 0.4, 0.4, h, nm=2)
    B = plate(element, 0.2, 0.2, h, nm=1, origin=(0.13, 0.11, h + gap))     # no node over an edge of A
    return [(m, contact_points(MeshKernels(m, LAW))) for m in (A, B)]


def _folded_strip(pen=2e-4, h=0.01, L=0.6):
    """A strip whose last third is turned over (180 deg about y) onto its middle third,
    pressed ``pen`` into it: the mesh and its coordinates."""
    mesh = plate("FNMC", L, 0.1, h, nm=2)
    q = mesh.q0.copy()
    X = mesh.straight
    far = X[:, 0] > 2 * L / 3 - 1e-9
    pos = mesh.position_indices
    q[pos[far, 0]] = 4 * L / 3 - X[far, 0]
    q[pos[far, 2]] = h - pen - X[far, 2]
    # the far part's gradients turn with it: r_x -> -r_x, r_z -> -r_z
    for k in np.flatnonzero(far):
        sl = mesh.node_coordinates(k)
        g = q[sl][3:].reshape(-1, 3)
        g[:, [0, 2]] *= -1.0
        q[sl.start + 3:sl.stop] = g.ravel()
    return mesh, q


def _fd_check(pp, q, v):
    Q, K, D = pp.force_and_jacobian(q, v)
    eps, dq = 1e-8, RNG.standard_normal(len(q))
    fd_K = -(pp.force(q + eps * dq, v) - pp.force(q - eps * dq, v)) / (2 * eps)
    fd_D = -(pp.force(q, v + eps * dq) - pp.force(q, v - eps * dq)) / (2 * eps)
    assert np.linalg.norm(fd_K) > 0
    assert np.linalg.norm(K @ dq - fd_K) < 1e-6 * np.linalg.norm(fd_K)
    assert np.linalg.norm(D @ dq - fd_D) < 1e-6 * np.linalg.norm(fd_D)


@pytest.mark.parametrize("element", ["FNMC", "RECT"])          # RECT: a quad element, two facets each
def test_plate_pair_forces_balance_and_jacobian_is_exact(element):
    plates = _two_plates(element=element)
    pp = PlatePairs(plates, 1e8, 1e3, 0.3, 1e-5, 1e-2, delta_d=1e-4)
    n = sum(m.n_coordinates for m, _ in plates)
    q = np.concatenate([m.q0 for m, _ in plates]) + 1e-5 * RNG.standard_normal(n)
    v = 0.1 * RNG.standard_normal(n)
    F = pp.plate_forces(q, v)
    assert F[1, 2] > 0 and np.allclose(F.sum(axis=0), 0.0, atol=1e-9 * np.abs(F).max())
    # symmetric: A's top points under B's facets and B's bottom points over A's both push
    pf = pp.point_forces(q, v)
    nA = len(plates[0][1])
    assert np.any(pf[:nA, 2] < 0) and np.any(pf[nA:, 2] > 0)
    Q = pp.force(q, v)                                           # the generalized forces sum to zero too
    total = [Q[np.concatenate([off + m.position_indices[:, i] for m, off in
                               zip([p[0] for p in plates], [0, plates[0][0].n_coordinates])])].sum() for i in range(3)]
    assert np.allclose(total, 0.0, atol=1e-9 * np.abs(Q).max())
    _fd_check(pp, q, v)
    # with an edge band: more pairs (points just beyond B's edges), still balanced and exact
    banded = PlatePairs(plates, 1e8, 1e3, 0.3, 1e-5, 1e-2, delta_d=1e-4, edge_band=0.5)
    pr = banded.pairs(banded.positions(q))
    assert np.any((pr["lam"].min(axis=1) < 0) & (banded.penetration(q)[pr["p"]] > 0))
    assert np.allclose(banded.plate_forces(q, v).sum(axis=0), 0.0, atol=1e-9 * np.abs(F).max())
    _fd_check(banded, q, v)


def test_self_contact_of_a_folded_strip_repels_and_jacobian_is_exact():
    mesh, q = _folded_strip()
    cp = contact_points(MeshKernels(mesh, LAW))
    pp = PlatePairs([(mesh, cp)], 1e8, 1e3, 0.0, 1e-5, 1e-2, delta_d=1e-4)
    flat = pp.point_forces(mesh.q0)
    assert not np.any(flat)                                       # flat: its own faces never touch
    pf = pp.point_forces(q)
    on = np.any(pf != 0, axis=1)
    assert on.sum() >= 4
    # the turned-over end (reference x >= 2L/3) lies above: pushed up; the middle below: pushed down
    upper = cp.positions(mesh.q0)[:, 0] > 0.4 - 1e-9
    assert np.all(pf[on & upper, 2] > 0) and np.all(pf[on & ~upper, 2] < 0)
    assert np.any(on & upper) and np.any(on & ~upper)
    assert np.allclose(pp.plate_forces(q), 0.0, atol=1e-9 * np.abs(pf).max())
    _fd_check(pp, q + 1e-6 * RNG.standard_normal(len(q)), 0.1 * RNG.standard_normal(len(q)))


def test_self_contact_meets_the_nearest_layer():
    """One mesh of three separate stacked squares (mid-surfaces h - pen apart, so that a
    middle point sees the layer below penetrating and the one above within the margin): the
    middle layer's bottom points are pushed up by the layer below, not left free by the one above."""
    h, pen = 0.01, 2e-4
    tri = np.array([[0, 1, 2], [0, 2, 3]])
    square = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]])
    pts = np.concatenate([np.c_[square + 0.01 * k, np.full(4, k * (h - pen))] for k in range(3)])
    mesh = Mesh.from_arrays(pts, np.concatenate([tri + 4 * k for k in range(3)]), "FNMC", h, allow_coincident=True)
    cp = contact_points(MeshKernels(mesh, LAW))
    pp = PlatePairs([(mesh, cp)], 1e8, 0.0, 0.0, 1e-5, 1e-2)
    x0 = cp.positions(mesh.q0)
    over_bottom = np.all(x0[:, :2] < 0.1 - 1e-9, axis=1)                    # in-plane over the lowest square
    middle_bottom = np.isclose(x0[:, 2], h - pen - h / 2) & over_bottom
    pf = pp.point_forces(mesh.q0)
    assert middle_bottom.sum() >= 3 and np.all(pf[middle_bottom, 2] > 0)
    assert np.allclose(pp.plate_forces(mesh.q0), 0.0, atol=1e-9 * np.abs(pf).max())


# ------------------------------------------------------------------ Exudyn
def _settle(mbs, t_end=0.005):
    mbs.Assemble()
    st = default_settings(t_end, 1e-4, solution_file=False)
    solve_dynamic(mbs, st, progress=False, updateInitialValues=True)        # into contact ...
    return solve_static(mbs, st, check_supports=False)                       # ... and to rest


def _hold_in_plane(body, mesh, corner, other):
    n0, n1 = mesh.node_at(corner), mesh.node_at(other)
    body.fix_coordinates([mesh.coordinate_index(n0, "r", "x"), mesh.coordinate_index(n0, "r", "y"),
                          mesh.coordinate_index(n1, "r", "y")])          # the frictionless in-plane rigid motions


def test_plate_resting_on_a_mesh_box_carries_its_weight():
    h = 0.005
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate("FNMC", 0.2, 0.2, h, nm=1, origin=(0, 0, h / 2))
    body = add_plate(mbs, mesh, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    top = TriangleMesh.from_graphics_data(gr.Brick(centerPoint=[0.1, 0.1, -0.1], size=[0.4, 0.4, 0.2]))
    c = add_contact(body, top)
    _hold_in_plane(body, mesh, [0, 0, h / 2], [0.2, 0, h / 2])
    assert _settle(mbs)
    weight = body.mass_properties()["mass"] * 9.81
    F = c.total_force()
    assert abs(F[2] / weight - 1.0) < 1e-6 and np.allclose(F[:2], 0.0, atol=1e-9 * weight)
    assert c.n_active() == 17


def test_small_plate_rests_on_a_clamped_plate():
    """Released touching (g = 0) under gravity onto a plate clamped on two edges, then to rest.
    B's edges lie between A's nodes: with B's edges right over A's nodes (origin 0.1) the
    points there flicker in and out of B's facets and Newton needs ~20x the iterations."""
    h = 0.01
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    big = plate("FNMC", 0.4, 0.4, h, nm=2)
    small = plate("FNMC", 0.2, 0.2, h, nm=1, origin=(0.12, 0.12, h))
    a = add_plate(mbs, big, LAW, locking_warning=False)
    for p0, p1 in (([0, 0, 0], [0.4, 0, 0]), ([0, 0.4, 0], [0.4, 0.4, 0])):
        add_clamp(a, nodes_on_segment(big, p0, p1))
    b = add_plate(mbs, small, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    c = add_plate_contact(b, a)
    s = c.add_force_sensor()
    _hold_in_plane(b, small, [0.12, 0.12, h], [0.32, 0.12, h])
    assert _settle(mbs)
    assert np.asarray(mbs.GetSensorStoredData(s))[:, 3].max() > 0      # the dynamic part touched
    weight = b.mass_properties()["mass"] * 9.81
    F = c.forces()
    # in-plane: B sits off-centre on the sagging plate (tilted normals, held by B's in-plane supports)
    assert abs(F[0, 2] / weight - 1.0) < 1e-6 and np.allclose(F[:, :2], 0.0, atol=1e-3 * weight)
    assert np.allclose(F.sum(axis=0), 0.0, atol=1e-12 * weight)
    assert 0 < c.max_penetration() < 0.01 * h and c.n_active() >= 9
    z_mid = a.coordinates()[big.position_indices[big.node_at([0.2, 0.2, 0]), 2]]
    assert z_mid < 0.0                                               # the clamped plate sags under the load


def test_self_contact_object_in_exudyn_is_quiet_when_flat():
    """add_plate_contact(body) on a clamped strip falling under gravity: no force (a strip
    never meets its own faces away from a fold), and the run is unaffected."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate("FNMC", 0.6, 0.1, 0.01, nm=2)
    body = add_plate(mbs, mesh, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    add_clamp(body, nodes_on_segment(mesh, [0, 0, 0], [0, 0.1, 0]))
    c = add_plate_contact(body)
    mbs.Assemble()
    assert len(c.bodies) == 1 and c.n_active() == 0
    assert solve_dynamic(mbs, default_settings(0.003, 1e-4, solution_file=False), progress=False)
    assert c.n_active() == 0 and np.allclose(c.forces(), 0.0) and c.n_force > 30
