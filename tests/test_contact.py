"""Penalty contact of a plate with rigid obstacles: the surfaces' distances, normals and
normal derivatives, the penalty law (its normal part conservative, its jacobian exact), the
contact points' position operator, and in Exudyn a plate at rest on a plane (contact force =
weight), a short drop through impact, the jacobian callback's convention and bad input."""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import (Box, Cylinder, MeshKernels, Plane, PlaneStressCorrectedSVK, Sphere, add_contact,
                             add_plate, default_settings, plate, solve_dynamic, solve_static)
from exudyn_ancf_tri.kernels.contact import (PenaltyContact, contact_points, default_parameters, penalty_energy,
                                             penalty_forces)

LAW = PlaneStressCorrectedSVK(1e8, 0.3, 1000.0)
RNG = np.random.default_rng(7)
OBSTACLES = {
    "plane": Plane([0.0, 0.0, 0.001], [0.1, 0.0, 1.0]),
    "sphere": Sphere([0.1, 0.1, -0.3], 0.3005),
    "cylinder": Cylinder([0.0, 0.1, 0.1026], [1.0, 0.2, 0.0], 0.1),
    "box": Box([0.1, 0.1, -0.05], [0.08, 0.2, 0.05006]),
    "rotated box": Box([0.1, 0.1, -0.05], [0.06, 0.07, 0.0501],
                       rotation=np.array([[np.cos(0.3), -np.sin(0.3), 0], [np.sin(0.3), np.cos(0.3), 0], [0, 0, 1]])),
}


# ------------------------------------------------------------------ surfaces
def test_signed_distances_and_normals_at_known_points():
    g, n, _ = Plane([0, 0, 1.0], [0, 0, 2.0]).evaluate([[3.0, 4.0, 1.5], [0.0, 0.0, 0.25]])
    assert np.allclose(g, [0.5, -0.75]) and np.allclose(n, [0, 0, 1])
    g, n, _ = Sphere([1.0, 0, 0], 2.0).evaluate([[1.0, 0, 3.0], [1.0, -1.5, 0]])
    assert np.allclose(g, [1.0, -0.5]) and np.allclose(n, [[0, 0, 1], [0, -1, 0]])
    g, n, _ = Cylinder([0, 0, 0], [0, 0, 5.0], 1.0).evaluate([[3.0, 0, 7.0], [0, -0.5, -2.0]])
    assert np.allclose(g, [2.0, -0.5]) and np.allclose(n, [[1, 0, 0], [0, -1, 0]])
    box = Box([0, 0, 0], [1.0, 2.0, 3.0])
    g, n, _ = box.evaluate([[0, 0, 4.0], [2.0, 3.0, 0], [2.0, 3.0, 4.0], [0.9, 0, 0], [0, -1.5, 0]])
    assert np.allclose(g, [1.0, np.sqrt(2), np.sqrt(3), -0.1, -0.5])
    assert np.allclose(n[:2], [[0, 0, 1], [np.sqrt(0.5), np.sqrt(0.5), 0]])
    assert np.allclose(n[3:], [[1, 0, 0], [0, -1, 0]])
    rot = Box([0, 0, 0], [1.0, 1.0, 1.0], rotation=[[0, -1, 0], [1, 0, 0], [0, 0, 1]])     # 90 deg about z
    g, n, _ = rot.evaluate([[0, 0, 2.0], [1.5, 0, 0]])
    assert np.allclose(g, [1.0, 0.5]) and np.allclose(n, [[0, 0, 1], [1, 0, 0]])


@pytest.mark.parametrize("name", list(OBSTACLES))
def test_normal_is_the_distance_gradient_and_its_derivative_exact(name):
    o = OBSTACLES[name]
    x = np.c_[RNG.uniform(0.0, 0.2, (40, 2)), RNG.uniform(-0.02, 0.02, 40)]
    g, n, H = o.evaluate(x)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    eps = 1e-7
    for j in range(3):
        dx = np.zeros(3)
        dx[j] = eps
        (gp, n_p, _), (gm, n_m, _) = o.evaluate(x + dx), o.evaluate(x - dx)
        assert np.allclose((gp - gm) / (2 * eps), n[:, j], atol=1e-6)
        assert np.allclose((n_p - n_m) / (2 * eps), H[:, :, j], atol=1e-4 * max(1.0, np.abs(H).max()))


# ------------------------------------------------------------------ points
@pytest.fixture(scope="module")
def kernels():
    return MeshKernels(plate("FNMC", 0.2, 0.2, 0.005, nm=1), LAW)


@pytest.mark.parametrize("points", ["nodes", "nodes+centroids", "nodes+midpoints", "quadrature"])
def test_contact_points_positions_and_areas(kernels, points):
    mesh = kernels.mesh
    cp = contact_points(kernels, points, "both")
    q = mesh.q0 + 1e-3 * RNG.standard_normal(mesh.n_coordinates)
    assert np.allclose(cp.positions(q), kernels.position_at(q, cp.elements, cp.parametric), atol=1e-14)
    bottom = cp.chi == -1
    assert np.isclose(cp.area[bottom].sum(), 0.04) and np.isclose(cp.area[~bottom].sum(), 0.04)
    x0 = cp.positions(mesh.q0)
    assert np.allclose(x0[bottom, 2], -0.0025) and np.allclose(x0[~bottom, 2], 0.0025)
    nodes = cp.nodes[bottom & (cp.nodes >= 0)]
    assert np.allclose(x0[bottom & (cp.nodes >= 0), :2], mesh.straight[nodes, :2])


@pytest.mark.parametrize("element", ["FNMC", "TN2", "SNQ", "RECT"])
def test_quadrature_points_load_a_uniform_pressure_consistently(element):
    """points="quadrature": sum_p A_p W_p^T e_z (mid-surface points) is the consistent load
    int S^T e_z dA = M t_z / (rho h) (t_z: the rigid translation in z), so a flat plate pressed
    evenly moves as a rigid body; the nodes with equal area shares put the whole load on the
    nodal positions and miss it by far (what bent the stiff plate landing flat: REPORT Sec. 18)."""
    mesh = plate(element, 0.2, 0.1, 0.005, nm=2, ny=1)
    kern = MeshKernels(mesh, LAW)
    t_z = np.zeros(mesh.n_coordinates)
    t_z[3 * mesh.offsets[:-1] + 2] = 1.0                           # every node's position z: the translation in z
    consistent = kern.mass_matrix() @ t_z / (LAW.density * 0.005)
    for points, tol in (("quadrature", 1e-12), ("nodes", None)):
        cp = contact_points(kern, points, "mid")
        load = cp.W.T @ np.kron(cp.area, [0.0, 0.0, 1.0])
        err = np.abs(load - consistent).max() / np.abs(consistent).max()
        if tol:
            assert err < tol and np.isclose(cp.area.sum(), 0.02)
        else:
            assert err > 1e-3                                       # FNMC 0.36, SNQ 2.0, TN2 0.0037, RECT 0.017


# ------------------------------------------------------------------ the law
def _state(n):
    return 1e-3 * RNG.standard_normal(n), 0.3 * RNG.standard_normal(n)


def test_normal_force_is_minus_the_gradient_of_the_penalty_potential(kernels):
    mesh = kernels.mesh
    cp = contact_points(kernels, "nodes+midpoints")
    pc = PenaltyContact(cp, [OBSTACLES["plane"], OBSTACLES["sphere"]], 1e7, 0.0, 0.0, 2e-4, 1e-3)
    q = mesh.q0 + _state(mesh.n_coordinates)[0]
    assert np.count_nonzero(pc.penetration(q)) > 3
    Q = pc.force(q)
    eps, dq = 1e-8, RNG.standard_normal(mesh.n_coordinates)
    dU = (pc.energy(q + eps * dq) - pc.energy(q - eps * dq)) / (2 * eps)
    assert np.isclose(Q @ dq, -dU, rtol=1e-6)


def test_penalty_law_onset_is_c1_and_never_tensile():
    k, d, delta0 = np.array([2e4]), np.array([50.0]), 1e-4
    n, H = np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3, 3))
    pens = np.array([0.0, 0.5e-4, 1e-4 - 1e-12, 1e-4 + 1e-12, 3e-4])
    F = [penalty_forces(np.array([-p]), n, H, np.zeros((1, 3)), k, d, 0.0, delta0, 1e-3)[0, 2] for p in pens]
    assert np.isclose(F[0], 0.0) and np.isclose(F[1], 0.5 * 2e4 * 0.25e-8 / 1e-4)
    assert np.isclose(F[2], F[3]) and np.isclose(F[4], 2e4 * 2.5e-4)
    assert np.allclose(penalty_energy(np.array([-1e-4 + 1e-12, -1e-4 - 1e-12]), k, delta0), 2e4 * 1e-8 / 6)
    # fast separation: damping would pull, the force is clipped at zero
    f = penalty_forces(np.array([-2e-4]), n, H, np.array([[0, 0, 10.0]]), k, d, 0.5, delta0, 1e-3)
    assert np.all(f == 0.0)


def test_damping_is_capped_by_the_elastic_force_at_first_touch():
    """An impact at 1 m/s: the damping force d v = 50 N would jump in at touch; capped at ``cap``
    times f_e it grows from zero with the penetration (no jump), then is d w v once f_e is large;
    the capped branch's jacobian (F = (1 + cap) f_e: no velocity term) by finite differences."""
    k, d, delta0 = np.array([2e7]), np.array([50.0]), 1e-7
    n, H, v = np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3, 3)), np.array([[0.0, 0.0, -1.0]])
    F = lambda pen, vz=-1.0: penalty_forces(np.array([-pen]), n, H, np.array([[0, 0, vz]]), k, d, 0.0, delta0, 1e-3,  # noqa: E731
                                            delta_d=delta0, cap=1.0)[0, 2]
    fe = lambda pen: k[0] * (pen - 0.5 * delta0)                                  # noqa: E731
    assert F(1e-9) < 1e-3 * 50.0                                                 # no jump at first touch
    assert F(1e-6) == pytest.approx(2 * fe(1e-6))                                # capped: 2 f_e < f_e + d v
    assert F(1e-5) == pytest.approx(fe(1e-5) + 50.0)                             # past it: f_e + d v
    unc = penalty_forces(np.array([-1e-6]), n, H, v, k, d, 0.0, delta0, 1e-3, delta_d=delta0, cap=np.inf)[0, 2]
    assert unc == pytest.approx(fe(1e-6) + 50.0)                                 # without the cap it jumps
    _, A, B = penalty_forces(np.array([-1e-6]), n, H, v, k, d, 0.3, delta0, 1e-3, True, delta0, 1.0)
    eps = 1e-12
    fz = lambda z, vz=-1.0: penalty_forces(np.array([-1e-6 + z]), n, H, np.array([[0, 0, vz]]), k, d, 0.3,  # noqa: E731
                                           delta0, 1e-3, delta_d=delta0, cap=1.0)[0]
    np.testing.assert_allclose(A[0, :, 2], (fz(eps) - fz(-eps)) / (2 * eps), rtol=1e-6)
    np.testing.assert_allclose(B[0, :, 2], (fz(0, -1 + 1e-6) - fz(0, -1 - 1e-6)) / 2e-6, atol=1e-6)
    assert np.all(B[0, 2] == 0.0)                                                # capped: no damping derivative


@pytest.mark.parametrize("name", list(OBSTACLES))
def test_jacobian_K_and_D_by_finite_differences(kernels, name):
    mesh = kernels.mesh
    cp = contact_points(kernels, "nodes+midpoints")
    pc = PenaltyContact(cp, OBSTACLES[name], 1e6, 50.0, 0.4, 1e-4, 1e-2, delta_d=3e-4)
    rng = np.random.default_rng(list(OBSTACLES).index(name))       # its own draw: not the order of the tests
    u, v = 1e-3 * rng.standard_normal(mesh.n_coordinates), 0.3 * rng.standard_normal(mesh.n_coordinates)
    q = mesh.q0 + u
    Q, K, D = pc.force_and_jacobian(q, v)
    assert np.count_nonzero(pc.penetration(q)) >= 1 and np.abs(Q).max() > 0
    eps, dq = 1e-7, rng.standard_normal(mesh.n_coordinates)
    fd_K = -(pc.force(q + eps * dq, v) - pc.force(q - eps * dq, v)) / (2 * eps)
    fd_D = -(pc.force(q, v + eps * dq) - pc.force(q, v - eps * dq)) / (2 * eps)
    assert np.linalg.norm(K @ dq - fd_K) < 1e-6 * np.linalg.norm(fd_K)
    assert np.linalg.norm(D @ dq - fd_D) < 1e-6 * np.linalg.norm(fd_D)
    assert not np.allclose(K.toarray(), K.toarray().T)          # friction and damping: not symmetric


# ------------------------------------------------------------------ Exudyn
def _model(h=0.005, z=None, **contact):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate("FNMC", 0.2, 0.2, h, nm=1, origin=(0, 0, h / 2 if z is None else z))
    body = add_plate(mbs, mesh, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    return SC, mbs, mesh, body, add_contact(body, Plane([0, 0, 0], [0, 0, 1]), **contact)


def test_plate_callbacks_carry_the_contact_force_and_its_jacobian():
    """The contact rides in the plate's own callbacks (body.force_hooks): the plate's force callback
    is its force without the contact plus the contact's, and the plate's jacobian callback equals
    finite differences of it (fODE2 -df/dq + fODE2_t -df/dq_t) with points pushed in and sliding."""
    SC, mbs, mesh, body, c = _model(friction=0.3, stiffness=1e7)
    assert body.force_hooks == [c] and c.object_number == body.object_number
    n = len(body.active)
    rng = np.random.default_rng(9)
    q = 1e-6 * rng.standard_normal(n)
    q[2::3] -= 1e-5                                            # z components pushed into the ground
    qt = 0.05 * rng.standard_normal(n)
    f = lambda q_, qt_: body._force(mbs, 0.0, body.object_number, list(q_), list(qt_))      # noqa: E731
    body.force_hooks.clear()
    bare = f(q, qt)
    body.force_hooks.append(c)
    u = body.full_displacement(q)
    Qc = c.law.force(u[c.coordinates], body.full_velocity(qt)[c.coordinates])
    assert np.abs(Qc).max() > 0
    np.testing.assert_allclose(f(q, qt) - bare, Qc, rtol=0, atol=1e-9 * np.abs(Qc).max())
    a, b = 2.77e-7, 5.53e-4
    J = body.jacobian_matrix(q, qt, a, b)
    eps, dq = 1e-9, rng.standard_normal(n)
    fd = -a * (f(q + eps * dq, qt) - f(q - eps * dq, qt)) / (2 * eps) \
        - b * (f(q, qt + eps * dq) - f(q, qt - eps * dq)) / (2 * eps)
    assert np.linalg.norm(J @ dq - fd) < 1e-5 * np.linalg.norm(fd)
    body.force_hooks.clear()                                   # the plate alone misses the contact's part
    assert np.linalg.norm(body.jacobian_matrix(q, qt, a, b) @ dq - fd) > 1e-3 * np.linalg.norm(fd)


def test_jacobian_callback_follows_exudyns_convention():
    SC, mbs, mesh, body, c = _model(friction=0.3, stiffness=1e7)
    m = len(c.coordinates)
    q = np.zeros(m)
    q[2::3] = -1e-5 * RNG.uniform(0.5, 1.5, m // 3)              # every third: a z component, pushed in
    qt = 0.05 * RNG.standard_normal(m)
    a, b = 2.77e-7, 5.53e-4                                    # GeneralizedAlpha's factors at h = 1e-3
    J = c.jacobian_callback(mbs, 0.0, 0, list(q), list(qt), a, b)
    f = lambda q_, qt_: np.asarray(c.force_callback(mbs, 0.0, 0, list(q_), list(qt_)))
    eps, dq = 1e-9, RNG.standard_normal(m)
    fd = -a * (f(q + eps * dq, qt) - f(q - eps * dq, qt)) / (2 * eps) \
        - b * (f(q, qt + eps * dq) - f(q, qt - eps * dq)) / (2 * eps)
    assert np.linalg.norm(J @ dq - fd) < 1e-6 * np.linalg.norm(fd)


def test_plate_resting_on_a_plane_carries_its_weight():
    h = 0.005
    SC, mbs, mesh, body, c = _model(h)                          # bottom face on the plane, default stiffness
    n0, n1 = mesh.node_at([0, 0, h / 2]), mesh.node_at([0.2, 0, h / 2])
    body.fix_coordinates([mesh.coordinate_index(n0, "r", "x"), mesh.coordinate_index(n0, "r", "y"),
                          mesh.coordinate_index(n1, "r", "y")])   # the in-plane rigid motions only
    mbs.Assemble()
    st = default_settings(0.005, 1e-4, solution_file=False)
    solve_dynamic(mbs, st, progress=False, updateInitialValues=True)     # into contact ...
    assert solve_static(mbs, st, check_supports=False)                    # ... and to rest
    weight = body.mass_properties()["mass"] * 9.81
    F = c.total_force()
    assert abs(F[2] / weight - 1.0) < 1e-6 and np.allclose(F[:2], 0.0, atol=1e-9 * weight)
    assert 0 < c.max_penetration() < 0.01 * h
    assert c.n_active() == 17                                    # every bottom node, no top one
    lift = np.zeros(mesh.n_coordinates)
    lift[mesh.position_indices[:, 2]] = 1.0                      # a unit rigid translation along z
    assert np.isclose(c.generalized_force() @ lift, F[2])


def test_short_drop_runs_through_impact_without_inversion():
    h = 0.005
    SC, mbs, mesh, body, c = _model(h, z=h / 2 + 1e-3, friction=0.2)  # 1 mm above the plane
    s = c.add_force_sensor()
    body.set_rigid_body_velocity([0.2, 0.0, -0.5])
    mbs.Assemble()
    st = default_settings(0.006, 1e-4, solution_file=False)
    st.timeIntegration.adaptiveStep = False                      # every step must converge as it is
    assert solve_dynamic(mbs, st, progress=False)
    F = np.asarray(mbs.GetSensorStoredData(s))
    assert F[:, 3].max() > 10 * body.mass_properties()["mass"] * 9.81     # an impact happened
    assert np.all(F[:, 3] >= 0.0)
    assert np.all(F[F[:, 3] > 0, 1] <= 1e-12)                    # friction against the sliding (+x)
    assert c.max_penetration() < 0.05 * h


# ------------------------------------------------------------------ bad input
def test_bad_inputs_raise_clear_errors():
    SC, mbs, mesh, body, c = _model()
    with pytest.raises(TypeError, match="not a known surface"):
        add_contact(body, "floor")
    with pytest.raises(TypeError, match="obstacle 1 is"):
        add_contact(body, [Plane(), (0, 0, 1)])
    with pytest.raises(ValueError, match="friction"):
        add_contact(body, Plane(), friction=-0.1)
    with pytest.raises(ValueError, match="stiffness"):
        add_contact(body, Plane(), stiffness=0.0)
    with pytest.raises(ValueError, match="stiffness"):
        add_contact(body, Plane(), stiffness=-1e6)
    with pytest.raises(ValueError, match="points must be one of"):
        add_contact(body, Plane(), points="everywhere")
    with pytest.raises(ValueError, match=r"penetrates an obstacle at the start: node \d+ \(bottom\) 0.001 m"):
        add_contact(body, Plane([0, 0, 0.001]))
    with pytest.raises(ValueError, match="radius"):
        Sphere([0, 0, 0], -1.0)
    with pytest.raises(ValueError, match="normal"):
        Plane([0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="rotation"):
        Box([0, 0, 0], [1, 1, 1], rotation=np.diag([1.0, 1.0, -1.0]))
    assert mbs.systemData.NumberOfObjects() == 1                 # the plate: contacts ride in its callbacks
    assert len(body.force_hooks) == 1                            # the first contact only: the refused ones left none


def test_default_parameters_are_documented_values():
    mesh = plate("FNMC", 0.4, 0.4, 0.01, nm=2)
    p = default_parameters(mesh, 1e8, 10.0)
    L = np.mean(np.linalg.norm(mesh.corner_vertices() - np.roll(mesh.corner_vertices(), -1, axis=1), axis=2))
    assert np.isclose(p["stiffness"], 1e4 * 10.0 * 9.81 / 0.01)                 # the weight: 1e-4 h in
    assert np.isclose(p["damping"], np.sqrt(p["stiffness"] * 10.0))             # 2 * 0.5 * sqrt(k rho h)
    assert np.isclose(p["delta0"], 1e-7) and np.isclose(p["delta_d"], 1e-7)    # 1e-5 h: the rest (1e-4 h) is linear
    soft = default_parameters(mesh, 1e5, 10.0)                                  # a soft law: the cap E / L_e
    assert np.isclose(soft["stiffness"], 1e5 / L)


def test_impact_of_the_issue_plate_converges_in_every_step():
    """The issue's plate (FNMC 0.4 x 0.4 x 0.01 m, 32 triangles, E 1e8) hitting the plane at
    0.94 m/s (a 4.5 cm drop), default contact: every GeneralizedAlpha step at h = 1e-4
    converges (modified Newton; a jacobian renewal inside a step is allowed), without Exudyn's
    step reduction (off here). Guards the damping ramp: with delta_d = delta0 this fails."""
    h = 0.01
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate("FNMC", 0.4, 0.4, h, nm=2, origin=(0, 0, h / 2 + 7.8e-5))      # as in the drop, a step before
    body = add_plate(mbs, mesh, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    c = add_contact(body, Plane())
    body.set_rigid_body_velocity([0.0, 0.0, -np.sqrt(2 * 9.81 * 0.045)])
    s = c.add_force_sensor()
    mbs.Assemble()
    st = default_settings(0.004, 1e-4, solution_file=False)
    st.timeIntegration.adaptiveStep = False
    assert solve_dynamic(mbs, st, progress=False)
    F = np.asarray(mbs.GetSensorStoredData(s))
    assert F[:, 3].max() > 100 * body.mass_properties()["mass"] * 9.81
    assert np.isclose(mbs.systemData.GetTime(), 0.004)


def test_fixed_pattern_jacobian_equals_a_k_plus_b_d():
    """PenaltyContact.jacobian (the callbacks' one sparse product with a constant assembly map) equals
    a K + b D of force_and_jacobian, with node and centroid points (two nonzero counts per row) and
    two obstacles, some points in contact, sliding."""
    mesh = plate("FNMC", 0.2, 0.2, 0.005, nm=2, origin=(0, 0, 0.0025))
    kern = MeshKernels(mesh, LAW)
    cp = contact_points(kern, "nodes+centroids")
    pc = PenaltyContact(cp, [Plane([0, 0, 0.0005], [0.1, 0, 1]), Sphere([0.1, 0.1, -0.3], 0.3004)], 1e9, 3e4, 0.3,
                        1e-6, 1e-2, delta_d=1e-5)
    q = mesh.q0 + 1e-4 * RNG.standard_normal(mesh.n_coordinates)
    v = 0.05 * RNG.standard_normal(mesh.n_coordinates)
    _, K, D = pc.force_and_jacobian(q, v)
    assert K.nnz > 0
    J = pc.jacobian(q, v, 2.5, 0.7)
    want = (2.5 * K + 0.7 * D).toarray()
    assert np.abs(J.toarray() - want).max() <= 1e-12 * np.abs(want).max()


def test_compiled_law_equals_the_numpy_law():
    """The numba law (kernels/compiled_contact.py) against penalty_forces point by point, to 1e-13:
    soft onset, damping ramp and cap, clipping, friction, two obstacles."""
    pytest.importorskip("numba")
    mesh = plate("FNMC", 0.2, 0.2, 0.005, nm=2, origin=(0, 0, 0.0025))
    cp = contact_points(MeshKernels(mesh, LAW), "nodes+centroids")
    obstacles = [Plane([0, 0, 0.0005], [0.1, 0, 1]), Sphere([0.1, 0.1, -0.3], 0.3004)]
    args = (cp, obstacles, 1e9, 3e4, 0.3, 2e-5, 1e-2)
    fast, ref = PenaltyContact(*args, delta_d=1e-4), PenaltyContact(*args, delta_d=1e-4, backend="numpy")
    assert fast.compiled and not ref.compiled
    rng = np.random.default_rng(11)                                  # its own draw: not the order of the tests
    q = mesh.q0 + 1e-4 * rng.standard_normal(mesh.n_coordinates)
    v = 0.05 * rng.standard_normal(mesh.n_coordinates)
    v[2::3] -= 40.0 * rng.random(mesh.n_coordinates // 3)           # z down at random speeds: capped points too
    got, want = fast.point_forces(q, v, jacobian=True), ref.point_forces(q, v, jacobian=True)
    assert np.count_nonzero(np.abs(want[0]).sum(axis=1)) > 5
    free = PenaltyContact(*args, delta_d=1e-4, backend="numpy", cap=np.inf).point_forces(q, v)
    differs = np.abs(free - want[0]).sum(axis=1) > 1e-9 * np.abs(want[0]).max()
    assert differs.any() and (~differs & (np.abs(want[0]).sum(axis=1) > 0)).any()   # capped points and others
    for a, b in zip(got, want):
        assert np.abs(a - b).max() <= 1e-13 * np.abs(b).max()
    assert np.abs(fast.force(q, v) - ref.force(q, v)).max() <= 1e-13 * np.abs(ref.force(q, v)).max()


def test_contact_period_and_energy_queries():
    """contact_period = 2 pi sqrt(rho h / k_a) (a point's mass on its spring, any tributary area);
    energy = the penalty potential of the pushed-in state (k_a A pen^2 / 2-type, positive)."""
    h = 0.005
    SC, mbs, mesh, body, c = _model(h)
    mbs.Assemble()
    assert c.contact_period() == pytest.approx(2 * np.pi * np.sqrt(LAW.density * h / c.stiffness), rel=1e-12)
    assert c.recommended_step() == pytest.approx(c.contact_period() / 40, rel=1e-15)
    assert c.recommended_step(100) == pytest.approx(c.contact_period() / 100, rel=1e-15)
    with pytest.raises(ValueError, match="steps_per_period must be > 0"):
        c.recommended_step(0)
    assert c.energy() == 0.0                                   # resting exactly on the plane: no penetration
    q = body.coordinates()
    q[2::3] -= 1e-6                                            # every z (positions and slopes' z) pushed in
    u = (q - body.q_ref)[c.coordinates]
    assert c.law.energy(u) > 0.0


def test_solves_with_contact_use_an_absolute_tolerance_of_the_weight():
    """With a contact in the model and Exudyn's default absolute tolerance 1e-10 N, the solve
    wrappers use 1e-7 of the contacting plates' weight (m g) while they run and restore the
    setting; a tolerance the user set is left alone; a model without contact keeps 1e-10."""
    from exudyn_ancf_tri.multibody.contact_tolerance import contact_absolute_tolerance, contact_tolerances, weight
    SC, mbs, mesh, body, c = _model(friction=0.3)
    mbs.Assemble()
    W = body.mass_properties()["mass"] * 9.81
    assert weight(body) == pytest.approx(W, rel=1e-12)
    assert contact_absolute_tolerance(mbs) == pytest.approx(1e-7 * W, rel=1e-12)
    s = default_settings(1e-3, 1e-4, solution_file=False)
    newton = s.timeIntegration.newton
    assert newton.absoluteTolerance == 1e-10
    with contact_tolerances(mbs, newton):
        assert newton.absoluteTolerance == pytest.approx(1e-7 * W)
    assert newton.absoluteTolerance == 1e-10
    newton.absoluteTolerance = 3e-9                                  # the user's choice
    with contact_tolerances(mbs, newton):
        assert newton.absoluteTolerance == 3e-9
    newton.absoluteTolerance = 1e-10
    seen = []
    mbs.SetPreStepUserFunction(lambda mbs_, t: seen.append(newton.absoluteTolerance) or True)
    assert solve_dynamic(mbs, s, progress=False) and newton.absoluteTolerance == 1e-10
    assert seen and np.allclose(seen, 1e-7 * W)                     # in force during the run
    bare = exu.SystemContainer().AddSystem()
    add_plate(bare, plate("FNMC", 0.2, 0.2, 0.005, nm=1), LAW, gravity=[0, 0, -9.81])
    assert contact_absolute_tolerance(bare) is None
