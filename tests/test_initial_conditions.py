"""Initial conditions in one call: a rigid-body initial velocity, a velocity field, a deformed
start, and a static (prestressed) state carried into the dynamics with rigid bodies and joints."""
import exudyn as exu
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid
import exudyn.itemInterface as ei

from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, clamped_coordinates, default_settings,
                             nodes_on_segment, plate, solve_dynamic, start_from_static,
                             transform_coordinates, tube)
from conftest import affine_map

INITIAL = exu.ConfigurationType.Initial
STEEL = SaintVenantKirchhoff(2.1e11, 0.3, 7860)


def free_plate(**kw):
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 0.5, 0.05, nm=1)
    return mbs, mesh, add_plate(mbs, mesh, STEEL, **kw)


@pytest.mark.parametrize("assemble_first", [False, True], ids=["before-assemble", "after-assemble"])
def test_rigid_body_velocity_is_rigid_and_has_the_rigid_energy_and_momentum(assemble_first):
    """Free steel plate, v0 about a point off the plate, |omega0| = 3.7 rad/s: at the start
    kinetic energy 1/2 m v_c^2 + 1/2 omega.I_c.omega, momentum m v_c and angular momentum
    I_c omega + m c x v_c (mass_properties) to 1e-10, zero strain energy; then 0.5 s of
    GeneralizedAlpha: momentum kept to 1e-12, centre of mass on c + v_c t to 1e-12 m, strain
    energy below 1e-6 of the kinetic one (measured 6e-8), kinetic energy within 1e-5 (5e-6)."""
    mbs, mesh, body = free_plate()
    v0, omega0, about = np.array([0.3, -0.2, 0.5]), np.array([1.0, -2.0, 3.0]), np.array([0.2, 0.1, -0.1])
    if assemble_first:
        mbs.Assemble()
    body.set_rigid_body_velocity(v0, omega0, about)
    energy = body.add_energy_sensor()
    mbs.Assemble()
    mp = body.mass_properties()
    m, c, I = mp["mass"], mp["centre_of_mass"], mp["inertia"]
    vc = v0 + np.cross(omega0, c - about)
    kinetic = 0.5 * m * vc @ vc + 0.5 * omega0 @ I @ omega0
    e = body.energies(INITIAL)
    assert e[0] == pytest.approx(kinetic, rel=1e-10)
    assert e[2] == 0.0
    p, L = body.momentum(INITIAL)
    np.testing.assert_allclose(p, m * vc, rtol=0, atol=1e-10 * np.linalg.norm(m * vc))
    L_rigid = I @ omega0 + m * np.cross(c, vc)
    np.testing.assert_allclose(L, L_rigid, rtol=0, atol=1e-10 * np.linalg.norm(L_rigid))

    T = 0.5
    solve_dynamic(mbs, default_settings(T, 1e-3, spectral_radius=1.0))
    p_end, _ = body.momentum()
    np.testing.assert_allclose(p_end, p, rtol=0, atol=1e-12 * np.linalg.norm(p))
    Q = body.coordinates().reshape(-1, 3)
    Ms = body.mass_matrix[0::3, 0::3]
    unit = np.zeros(len(Q))
    unit[mesh.offsets[:-1]] = 1.0
    np.testing.assert_allclose(unit @ Ms @ Q / m, c + vc * T, rtol=0, atol=1e-12)
    hist = mbs.GetSensorStoredData(energy)                   # t, kinetic, gravity, strain
    assert np.abs(hist[:, 3]).max() < 1e-6 * kinetic
    assert np.abs(hist[:, 1] / kinetic - 1).max() < 1e-5


def test_velocity_field_and_rigid_velocity_at_a_deformed_initial_state():
    """From a stretched and sheared start x = F X + t (gradients g = F e_j, not unit): a field
    v(x) = (a y, 0, c x^2) gives r_t = v(x) and g_t = (dv/dx) g = (a g_y, 0, 2 c x g_x) at every
    node (central differences exact for quadratics: to 1e-8), gradient= the same; a rigid
    velocity gives r_t = v0 + omega x (x - about), g_t = omega x g (to 1e-12); a full vector
    is taken as it is; what Exudyn starts from equals what was set, before or after Assemble."""
    mbs, mesh, body = free_plate()
    F, shift = np.array([[1.5, 0.3, 0.0], [0.1, 0.8, 0.2], [0.0, -0.2, 1.2]]), np.array([0.1, -0.2, 0.3])
    body.set_initial_coordinates(transform_coordinates(mesh, mesh.q0, *affine_map(F, shift)))
    x = mesh.straight @ F.T + shift                            # node positions of the start
    full = [k for k in range(mesh.n_nodes) if mesh.node_kinds[k] == "full"]
    idx = {name: np.array([[mesh.coordinate_index(k, name, s) for s in "xyz"] for k in nodes])
           for name, nodes in (("r", range(mesh.n_nodes)), ("r_x", full), ("r_y", full), ("r_z", full))}
    gradients = {"r_x": F[:, 0], "r_y": F[:, 1], "r_z": F[:, 2]}

    a, c = 0.7, -1.3
    field = lambda x: np.c_[a * x[:, 1], 0 * x[:, 0], c * x[:, 0] ** 2]          # noqa: E731
    grad = lambda x: np.stack([np.tile([0, a, 0], (len(x), 1)), np.zeros((len(x), 3)),  # noqa: E731
                               np.c_[2 * c * x[:, 0], 0 * x[:, 0], 0 * x[:, 0]]], axis=1)    # dv_i/dx_j
    v = body.set_initial_velocities(field)
    tol = 1e-8 * max(abs(a), 2 * abs(c) * np.abs(x).max())
    np.testing.assert_allclose(v[idx["r"]], field(x), rtol=0, atol=tol)
    for name, g in gradients.items():
        expect = np.c_[a * g[1] + 0 * x[full, 0], 0 * x[full, 0], 2 * c * x[full, 0] * g[0]]
        np.testing.assert_allclose(v[idx[name]], expect, rtol=0, atol=tol)
    v_exact = body.set_initial_velocities(field, gradient=grad)
    np.testing.assert_allclose(v_exact, v, rtol=0, atol=tol)

    v0, omega, about = np.array([0.3, 0.0, -0.1]), np.array([0.5, -1.0, 2.0]), np.array([1.0, 1.0, 0.0])
    v_rigid = body.set_rigid_body_velocity(v0, omega, about)
    np.testing.assert_allclose(v_rigid[idx["r"]], v0 + np.cross(omega, x - about), rtol=0, atol=1e-12)
    for name, g in gradients.items():
        np.testing.assert_allclose(v_rigid[idx[name]], np.tile(np.cross(omega, g), (len(full), 1)), rtol=0, atol=1e-12)
    mbs.Assemble()
    np.testing.assert_array_equal(body.velocities(INITIAL), v_rigid)
    w = np.random.default_rng(0).standard_normal(mesh.n_coordinates)
    body.set_initial_velocities(w)                            # after Assemble: Exudyn's initial state too
    np.testing.assert_array_equal(body.velocities(INITIAL), w)


def test_initial_coordinates_start_the_dynamics_there():
    """A deformed start q: Exudyn's initial configuration and the first stored sensor value
    equal it (set before or after Assemble); a pinned, fixed or tied coordinate that would
    move is refused, naming it."""
    mbs, mesh, body = free_plate()
    w = 0.01                                                   # bent start z = w x^2, fibres normal to it
    bend = (lambda X: X + np.c_[-2 * w * X[:, 0] * X[:, 2], 0 * X[:, 0], w * X[:, 0] ** 2],
            lambda X: np.eye(3) + np.einsum("n,ij->nij", 2 * w * X[:, 0], [[0, 0, -1], [0, 0, 0], [1, 0, 0]])
            + np.einsum("n,ij->nij", 2 * w * X[:, 2], [[-1, 0, 0], [0, 0, 0], [0, 0, 0]]))
    q = transform_coordinates(mesh, mesh.q0, *bend)
    body.set_initial_coordinates(q)
    tip = body.add_position_sensor([1.0, 0.0, 0.0])
    mbs.Assemble()
    np.testing.assert_array_equal(body.coordinates(INITIAL), q)
    np.testing.assert_array_equal(body.initial_coordinates(), q)
    solve_dynamic(mbs, default_settings(2e-4, 1e-4))
    assert mbs.GetSensorStoredData(tip)[0, 3] == pytest.approx(w)

    mbs, mesh, body = free_plate(pinned=[[0, 0, 0]])
    clamped = clamped_coordinates(mesh, nodes_on_segment(mesh, (1, 0, 0), (1, 0.5, 0)))
    body.fix_coordinates(clamped)
    for moved, what in ((mesh.coordinate_index(0, "r", "z"), "pinned"), (clamped[4], "fixed")):
        bad = mesh.q0.copy()
        bad[moved] += 1e-3
        with pytest.raises(ValueError, match=f"mesh coordinate {moved} .* is {what}"):
            body.set_initial_coordinates(bad)
        with pytest.raises(ValueError, match=f"mesh coordinate {moved} .* is {what}"):
            body.set_initial_velocities(bad - mesh.q0)
    with pytest.raises(ValueError, match="is fixed"):          # the clamped edge cannot spin
        body.set_rigid_body_velocity(omega0=[0, 0, 1.0], about=[0, 0, 0])
    with pytest.raises(ValueError, match="shape"):
        body.set_initial_coordinates(mesh.q0[:-1])
    with pytest.raises(ValueError, match="3-vector"):
        body.set_rigid_body_velocity(v0=[1, 2])
    with pytest.raises(ValueError, match="velocity field must map"):
        body.set_initial_velocities(lambda x: x[:, :2])


def cantilever_with_hanging_body():
    """Soft (E = 2.1 GPa) cantilever plate (clamped edge = CoordinateConstraints) under gravity, carrying at
    its tip a 125 kg rigid body (Euler parameters) on a spherical joint, whose rotation is held
    by a rotational spring to ground: static reactions in both kinds of constraint."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 0.2, 0.02, nm=2, ny=1)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.3, 7860), gravity=[0, 0, -9.81])
    body.fix_coordinates(clamped_coordinates(mesh, nodes_on_segment(mesh, (0, 0, 0), (0, 0.2, 0))))
    rigid = mbs.CreateRigidBody(inertia=InertiaCuboid(1000, [0.05] * 3), referencePosition=[1.0, 0, 0],
                                gravity=[0, 0, -9.81])
    body.add_spherical_joint([1.0, 0, 0], body=rigid)
    k = np.zeros((6, 6))
    k[3:, 3:] = 10 * np.eye(3)
    mbs.CreateRigidBodySpringDamper(itemNumbers=[mbs.AddObject(ei.ObjectGround()), rigid],
                                    localPosition0=[1.0, 0, 0], stiffness=k)
    sensor = body.add_position_sensor([1.0, 0.2, 0.0])
    mbs.Assemble()
    return mbs, mesh, body, sensor


@pytest.mark.parametrize("reassemble", [False, True], ids=["as-is", "assembled-again"])
def test_static_sag_carried_into_dynamics_stays_at_rest(reassemble):
    """After start_from_static the sagging plate (tip 0.105 m down) and the body on it stay put
    over 0.2 s of GeneralizedAlpha: tip position within 1e-9 of the sag, all velocities below
    1e-8 m/s (measured 1.5e-12 m, 4e-11 m/s); also when Assemble runs again in between (the
    nodes carry the start). Started from the reference instead, it swings by about the sag."""
    mbs, mesh, body, sensor = cantilever_with_hanging_body()
    settings = default_settings(0.2, 1e-3)
    start_from_static(mbs, settings)
    sag = body.coordinates()[mesh.position_indices[mesh.node_at([1.0, 0.2, 0.0]), 2]]
    assert sag < -0.1
    np.testing.assert_array_equal(body.coordinates(INITIAL), body.coordinates())
    if reassemble:
        mbs.Assemble()
    solve_dynamic(mbs, settings)
    z = mbs.GetSensorStoredData(sensor)[:, 3]
    assert np.abs(z - sag).max() < 1e-9 * abs(sag)
    assert np.abs(mbs.systemData.GetODE2Coordinates_t()).max() < 1e-8

    mbs, mesh, body, sensor = cantilever_with_hanging_body()
    solve_dynamic(mbs, settings)                               # from the unloaded reference
    assert np.ptp(mbs.GetSensorStoredData(sensor)[:, 3]) > 0.5 * abs(sag)


def test_tied_seam_copies_must_start_alike():
    """A closed tube's seam copies are tied: a rigid spin is accepted (the copies move alike),
    a start that splits them is refused, naming the pair."""
    mbs = exu.SystemContainer().AddSystem()
    pipe = tube("FNMC", 0.05, 0.2, 0.002, 4, 1)
    body = add_plate(mbs, pipe, STEEL)
    v = body.set_rigid_body_velocity(omega0=[0, 2.0, 0])
    a, b = pipe.ties[0]
    np.testing.assert_allclose(v[pipe.node_coordinates(a)], v[pipe.node_coordinates(b)], atol=1e-15)
    split = pipe.q0.copy()
    split[pipe.coordinate_index(a, "r_x", "z")] += 1e-3
    with pytest.raises(ValueError, match="tied mesh coordinates"):
        body.set_initial_coordinates(split)


def test_velocity_field_per_point_or_vectorized_and_a_clear_shape_error():
    """Issue 22.6: a field written for one point, x (3,) -> v (3,) (the issue's
    ``lambda X: np.array([0, 0, ...])``, which numpy refused on (N, 3) with "setting an array
    element with a sequence"), gives the same velocities as its vectorized form, gradients
    included; a constant 3-vector field too; a field of neither shape says both shapes."""
    mbs, mesh, body = free_plate()
    w = 2.0
    vectorized = body.set_initial_velocities(lambda X: np.c_[0 * X[:, 0], 0 * X[:, 0], w * X[:, 0] ** 2])
    per_point = body.set_initial_velocities(lambda X: np.array([0, 0, w * X[0] ** 2]))
    np.testing.assert_allclose(per_point, vectorized, rtol=0, atol=1e-9)
    assert np.abs(vectorized).max() > 1.0                                   # it moves (tip: 2 m/s)
    grad = lambda X: np.array([[0, 0, 0], [0, 0, 0], [2 * w * X[0], 0, 0]])   # noqa: E731 (3,) -> (3, 3)
    np.testing.assert_allclose(body.set_initial_velocities(lambda X: np.array([0, 0, w * X[0] ** 2]), gradient=grad),
                               vectorized, rtol=0, atol=1e-9)
    v = body.set_initial_velocities(lambda X: np.array([0.0, 0.0, 1.5]))    # one vector for every point
    np.testing.assert_array_equal(v[mesh.position_indices[:, 2]], 1.5)
    assert np.abs(np.delete(v, mesh.position_indices[:, 2])).max() == 0.0   # gradients: no rate
    with pytest.raises(ValueError, match=r"map node positions \(N, 3\) \[m\] to an array \(N, 3\), or one position "
                                         r"\(3,\) to one value \(3,\): given \(\d+, 3\) it returned shape \(\d+, 2\), "
                                         r"given \(3,\) it raised IndexError"):
        body.set_initial_velocities(lambda x: x[:, :2])
