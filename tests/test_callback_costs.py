"""Per-call costs of the Exudyn callbacks: the force path allocates nothing that scales with the
mesh, the energy sensor takes the compiled path (same number), and Exudyn's "large amount of
memory allocations" warning is not printed for the allocations Exudyn itself makes for our
callbacks (but still is for other per-step allocations)."""
import tracemalloc

import exudyn as exu
import exudyn.itemInterface as ei
import exudyn.solver as xsolver
import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate
from exudyn_ancf_tri.kernels import compiled
from exudyn_ancf_tri import add_plate, default_settings, solve_dynamic
from exudyn_ancf_tri.multibody.allocations import allocations_of_our_callbacks
from exudyn_ancf_tri.multibody.initial_accelerations import step_consistent_initial_accelerations
from exudyn_ancf_tri import PlaneStressCorrectedSVK, triangle_prism_rule

SOFT = SaintVenantKirchhoff(2.1e6, 0.27, 7860)
needs_numba = pytest.mark.skipif(not compiled.available(), reason="numba not installed")


def _pendulum(nm=2, pinned=()):
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, plate("FNMC", 1.0, 1.0, 0.1, nm=nm), SOFT, gravity=[0, 0, -9.81], pinned=pinned)
    if not pinned:
        body.add_revolute_support([0, 0, 0], [0, 1, 0])
    return mbs, body


def _peak_bytes(fn) -> int:
    """Peak Python-side allocation (numpy's data included) of one call of fn, after a warm-up."""
    fn()
    tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    fn()
    peak = tracemalloc.get_traced_memory()[1] - base
    tracemalloc.stop()
    return peak


@needs_numba
@pytest.mark.parametrize("pinned", [(), ([0, 0, 0], [0, 1, 0])], ids=["all-active", "pinned"])
def test_force_callback_allocates_nothing_that_scales_with_the_mesh(pinned):
    """The forceUserFunction Exudyn calls: buffers reused, so one call's peak allocation is far
    below one coordinate vector (n doubles), on a mesh of 3000 coordinates."""
    mbs, body = _pendulum(nm=6, pinned=pinned)
    mbs.Assemble()
    n = len(body.active)
    u = (1e-3 * np.random.default_rng(0).standard_normal(n)).tolist()
    v = [0.0] * n
    peak = _peak_bytes(lambda: body._force_callback(mbs, 0.0, body.object_number, u, v))
    assert n > 2500
    assert peak < 8 * n / 4, f"{peak} bytes for {n} coordinates"
    uf = body.full_displacement(np.asarray(u))                   # the energy sensor's kernel too
    assert _peak_bytes(lambda: body.kernels.strain_energy(u=uf)) < 8 * n / 4
    # same numbers as the allocating path, and _force hands out its own array
    f = body._force(mbs, 0.0, body.object_number, u, v)
    assert f is not body._force_callback(mbs, 0.0, body.object_number, u, v)
    full = body.full_displacement(np.asarray(u))
    expected = body.kernels.elastic_force(u=full) + body.gravity_force
    np.testing.assert_allclose(f, expected[body.active], rtol=0, atol=1e-12 * np.abs(expected).max())


@needs_numba
def test_force_callback_finite_check_still_names_the_coordinate():
    mbs, body = _pendulum(nm=1)
    mbs.Assemble()
    body.gravity_force[7] = np.nan              # a non-finite load: the kernel's det check cannot see it
    with pytest.raises(FloatingPointError, match="non-finite generalized force at mesh coordinate 7"):
        body._force_callback(mbs, 0.25, body.object_number, [0.0] * len(body.active), [0.0] * len(body.active))


@needs_numba
@pytest.mark.parametrize("element, law, shear", [("FNMC", SOFT, False),
                                                  ("TNL", PlaneStressCorrectedSVK(2.1e11, 0.3, 7800), True),
                                                  ("RECT", PlaneStressCorrectedSVK(2.1e11, 0.3, 7800), False)])
def test_compiled_strain_energy_equals_numpy(element, law, shear):
    mesh = plate(element, 1.0, 0.5, 0.05, nm=2)
    rule = triangle_prism_rule(1, 2) if shear else None
    kn = MeshKernels(mesh, law, shear_rule=rule, backend="numpy")
    kc = MeshKernels(mesh, law, shear_rule=rule, backend="compiled")
    u = 1e-3 * np.random.default_rng(1).standard_normal(mesh.n_coordinates)
    Un, Uc = kn.strain_energy(u=u), kc.strain_energy(u=u)
    assert Un > 0
    assert abs(Uc - Un) < 1e-12 * Un
    assert compiled.compiled_strain_energy(kc, u) == Uc          # it took the compiled path


def _run_counted(mbs, body, end_time=0.1, plain=False):
    """Solve with Exudyn's own allocation check at threshold 0 (any count >= the Newton
    iterations warns); returns (Exudyn's [array, vector, matrix] news, the solver)."""
    mbs.Assemble()
    s = default_settings(end_time, 1e-3, spectral_radius=0.9)
    stat0 = np.asarray(exu.special.InfoStat(False))
    (mbs.SolveDynamic if plain else lambda st: solve_dynamic(mbs, st))(s)
    stat = np.asarray(exu.special.InfoStat(False)) - stat0
    return stat[[0, 2, 4]], mbs.sys["dynamicSolver"]


def _start_news(mbs):
    """Exudyn's [array, vector, matrix] news of solve_dynamic's start, once per run (the
    step-consistent initial accelerations: one solver initialization, each plate's mass matrix
    swapped and restored; measured 51, 14, 4 on this pendulum)."""
    stat0 = np.asarray(exu.special.InfoStat(False))
    step_consistent_initial_accelerations(mbs, default_settings(0.1, 1e-3, spectral_radius=0.9))
    return (np.asarray(exu.special.InfoStat(False)) - stat0)[[0, 2, 4]]


def test_exudyn_allocation_counts_per_callback_are_as_accounted(monkeypatch):
    """Exudyn's own temporaries per callback (2 Vectors per force call, 1 per user-sensor
    evaluation, arrays per jacobian) are what solve_dynamic discounts: the rest is a small
    constant of the run's setup, not a per-step count."""
    monkeypatch.setattr(xsolver, "solverCheckMemoryAllocationsThreshold", 0)
    mbs, body = _pendulum(nm=1)
    body.add_energy_sensor()
    news, solver = _run_counted(mbs, body)
    t = body.times
    assert t.n_force > 150 and t.n_sensor > 100
    ours = allocations_of_our_callbacks(body, t.n_force, t.n_jacobian, t.n_sensor)
    assert news[1] >= 2 * t.n_force + t.n_sensor                  # at least what we discount ...
    news = news - _start_news(mbs)                                # (the start's, once)
    assert np.all(news - ours < 40)                               # ... and not much more
    assert np.all(news - ours < solver.it.newtonStepsCount)


def test_allocation_warning_not_printed_for_plate_bodies(monkeypatch, capfd):
    """A short pendulum with Exudyn's threshold lowered to 0: mbs.SolveDynamic prints the
    warning (the check is live), solve_dynamic does not (our callbacks' temporaries discounted)."""
    monkeypatch.setattr(xsolver, "solverCheckMemoryAllocationsThreshold", 0)
    mbs, body = _pendulum(nm=1)
    body.add_energy_sensor()
    _run_counted(mbs, body, plain=True)
    assert "memory allocations" in capfd.readouterr().out
    mbs, body = _pendulum(nm=1)
    body.add_energy_sensor()
    _run_counted(mbs, body)
    out = capfd.readouterr()
    assert "memory allocations" not in out.out + out.err
    assert xsolver.solverCheckMemoryAllocationsThreshold == 0    # restored after the solve


def test_allocation_warning_still_printed_for_other_callbacks(monkeypatch, capfd):
    """Another ObjectGenericODE2 with a Python force (not a plate: Exudyn's temporaries for it
    are not discounted) still warns through solve_dynamic."""
    monkeypatch.setattr(xsolver, "solverCheckMemoryAllocationsThreshold", 0)
    mbs, body = _pendulum(nm=1)
    node = mbs.AddNode(ei.NodeGenericODE2(numberOfODE2Coordinates=1, referenceCoordinates=[0.0],
                                          initialCoordinates=[0.0], initialCoordinates_t=[0.0]))
    mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(1), stiffnessMatrix=np.eye(1) * 100.0,
                                       forceUserFunction=lambda mbs, t, i, q, q_t: [1.0]))
    _run_counted(mbs, body)
    assert "memory allocations" in capfd.readouterr().out


def _clamped_blade():
    """Steel blade (FNMC, 16 triangles) clamped to a torque-driven hub: 6 Python connectors."""
    from exudyn.utilities import InertiaCylinder
    from exudyn_ancf_tri import add_clamp
    from exudyn_ancf_tri.multibody.registry import CONNECTORS_KEY
    mbs = exu.SystemContainer().AddSystem()
    hub = mbs.CreateRigidBody(inertia=InertiaCylinder(7800, 0.02, 0.1, axis=2), referencePosition=[0, 0, 0])
    mbs.CreateRevoluteJoint(itemNumbers=[mbs.CreateGround(), hub], position=[0, 0, 0], axis=[0, 0, 1])
    mbs.CreateTorque(itemNumber=hub, loadVector=[0, 0, 2.0])
    mesh = plate("FNMC", length=0.5, width=0.2, thickness=0.002, nm=2, ny=1, origin=(0.1, 0, 0))
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(2.1e11, 0.3, 7800), gravity=[0, 0, -9.81])
    add_clamp(body, np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.1)), to=hub)
    return mbs, body, mbs.sys[CONNECTORS_KEY]


def test_clamp_connector_allocations_are_as_accounted(monkeypatch, capfd):
    """The clamp's Python connectors cost Exudyn about 4 Vectors per constraint call and 4
    Matrices per jacobian call (measured); solve_dynamic discounts them (bound 5, 5), so a
    clamped blade does not warn, while plain mbs.SolveDynamic does at threshold 0."""
    from exudyn_ancf_tri.multibody.allocations import allocations_of_connector_callbacks
    monkeypatch.setattr(xsolver, "solverCheckMemoryAllocationsThreshold", 0)
    mbs, body, connectors = _clamped_blade()
    news, solver = _run_counted(mbs, body, end_time=0.03, plain=True)
    assert "memory allocations" in capfd.readouterr().out
    nc = sum(c.n_constraint for c in connectors)
    nj = sum(c.n_jacobian for c in connectors)
    assert nc > 200 and nj > 200
    t = body.times
    ours = allocations_of_our_callbacks(body, t.n_force, t.n_jacobian, t.n_sensor)
    theirs = allocations_of_connector_callbacks(nc, nj)
    assert news[1] - ours[1] >= 4 * nc and news[2] >= 4 * nj           # at least 4 and 4 per call ...
    assert np.all(news - ours - theirs < solver.it.newtonStepsCount)   # ... and within the bound of 5
    mbs, body, connectors = _clamped_blade()
    _run_counted(mbs, body, end_time=0.03)
    out = capfd.readouterr()
    assert "memory allocations" not in out.out + out.err


@needs_numba
@pytest.mark.parametrize("shear", [False, True])
def test_energy_after_a_force_pass_comes_from_that_pass(monkeypatch, shear):
    """The force pass sums the strain energy on the way (S = C E_v is at hand): the energy
    sensor at the state of the last force call takes it (no pass of its own) and equals the
    numpy path's energy; at any other state the energy pass runs."""
    mesh = plate("FNMC", 1.0, 1.0, 0.1, nm=2)
    law = PlaneStressCorrectedSVK(2.1e6, 0.3, 7860)
    rule = triangle_prism_rule(1, 2) if shear else None
    kc = MeshKernels(mesh, law, shear_rule=rule, backend="compiled")
    kn = MeshKernels(mesh, law, shear_rule=rule, backend="numpy")
    rng = np.random.default_rng(3)
    u1, u2 = (1e-3 * rng.standard_normal(mesh.n_coordinates) for _ in range(2))
    reference = kc.strain_energy(u=u1)                           # energy pass (no force pass yet)
    assert abs(reference - kn.strain_energy(u=u1)) < 1e-12 * reference
    kc.elastic_force(u=u1)
    calls = []
    real = compiled.energy_pass
    monkeypatch.setattr(compiled, "energy_pass", lambda *a: (calls.append(1), real(*a))[1])
    U1 = kc.strain_energy(u=u1)
    assert calls == [] and abs(U1 - reference) < 1e-12 * reference
    U2 = kc.strain_energy(u=u2)                                  # another state: a pass of its own
    assert calls and abs(U2 - kn.strain_energy(u=u2)) < 1e-12 * U2
    kc.force_and_tangent(u=u2)                                   # the tangent pass counts as well
    calls.clear()
    assert kc.strain_energy(u=u2) == pytest.approx(U2, rel=1e-12) and calls == []
