"""The start of a dynamic run (issue 22, items 3 and 4): Exudyn's exact initial accelerations
against the step-consistent ones solve_dynamic starts from; a suddenly loaded and a suddenly
moving thin plate, damped and undamped, on a fine mesh with the default settings (each
inverted elements in the first step or two with Exudyn's start); what an inversion says."""
import exudyn as exu
import numpy as np
import pytest
import scipy.linalg as sl

from exudyn_ancf_tri import (ElementInversionError, KelvinVoigtDamping, PlaneStressCorrectedSVK, RayleighDamping,
                             add_clamp, add_plate, add_point_load, clamped_coordinates, default_settings,
                             nodes_on_segment, plate, solve_dynamic, start_from_static)
from exudyn_ancf_tri.multibody.initial_accelerations import (exact_initial_accelerations, newmark_parameters,
                                                             step_consistent_initial_accelerations)

ALU = PlaneStressCorrectedSVK(70e9, 0.33, 2700)
L, W, T = 0.5, 0.2, 0.002                    # the aluminium plate of the issue [m]
CORNER = [L, W, 0.0]                          # the free corner: load point and sensor
ETA = 6e-6                                    # [s], the damping (zeta 0.2 % at 100 Hz)


def thin_plate(nm=8, ny=4, damping=None, clamped=True, load=True):
    """FNMC plate, 5 N downwards at the free corner from t = 0 (``load``), clamped along x = 0."""
    mesh = plate("FNMC", L, W, T, nm=nm, ny=ny)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, ALU, damping=damping)
    if clamped:
        add_clamp(body, nodes_on_segment(mesh, [0, 0, 0], [0, W, 0]))
    if load:
        add_point_load(body, CORNER, [0, 0, -5.0])
    return mbs, mesh, body


def tip_history(mbs, body, step=1e-3, end=0.01, **kw):
    """Tip z [m] at 2, 5 and 10 ms of a run with default_settings(end, step)."""
    sensor = body.add_position_sensor(CORNER)
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(end, step, solution_file=False), progress=False, **kw)
    data = mbs.GetSensorStoredData(sensor)
    return np.interp([0.002, 0.005, 0.01], data[:, 0], data[:, 3])


def modal_pair(nm=4, ny=2, h=1e-3):
    """The 64-triangle plate's exact and step-consistent initial accelerations (its active
    coordinates), its free coordinates and their mass and reference stiffness."""
    mbs, mesh, body = thin_plate(nm, ny)
    mbs.Assemble()
    settings = default_settings(0.01, h, solution_file=False)
    exact = exact_initial_accelerations(mbs, settings)[body.ode2_indices()]
    step = step_consistent_initial_accelerations(mbs, settings)[body.ode2_indices()]
    free = np.setdiff1d(np.arange(mesh.n_coordinates), sorted(body.fixed_coordinates))
    M = body.mass_matrix[free][:, free]
    K = body.kernels.tangent_stiffness(u=np.zeros(mesh.n_coordinates))[free][:, free]
    return body, settings, free, M, K, exact, step


def test_exudyns_initial_accelerations_are_the_constrained_mass_solve_and_hold_the_clamp():
    """Exudyn's a0 is M_ff^-1 f_f on the free coordinates to 1e-12 (the clamp's are 0): the
    constraints enter consistently; what goes wrong is what a0 holds (next test)."""
    body, settings, free, M, K, exact, step = modal_pair()
    fixed = sorted(body.fixed_coordinates)
    assert np.abs(exact[fixed]).max() == 0.0 and np.abs(step[fixed]).max() < 1e-12 * np.abs(step).max()
    f = M @ exact[free]                                 # the load, as Exudyn saw it
    n = body.mesh.node_at(CORNER)
    loaded = {3 * body.mesh.offsets[n] + 2}
    assert np.isclose(f[list(free).index(3 * body.mesh.offsets[n] + 2)], -5.0, rtol=1e-12)
    others = [k for k, c in enumerate(free) if c not in loaded]
    assert np.abs(f[others]).max() < 1e-9                # nothing else: a single point force
    # 5 N on 0.54 kg, but 1.7e4 m/s^2 at the corner and 1.2e6 1/s^2 on its gradients
    assert np.abs(exact).max() > 1e6


def test_step_consistent_accelerations_keep_the_resolved_modes_and_drop_the_stiff_ones():
    """Mode by mode, a0_step = a0_exact / (1 + beta (omega h)^2) to 1e-9 of the largest
    component: the lowest bending modes (omega h = 0.04) keep 99.96 %, the thickness modes
    (omega h up to 8800) lose all but 1e-7; most of Exudyn's a0 sits in modes with omega h > 20."""
    body, settings, free, M, K, exact, step = modal_pair()
    w2, phi = sl.eigh(K.toarray(), M.toarray())              # M-orthonormal modes
    omega_h = np.sqrt(np.abs(w2)) * 1e-3
    beta, _ = newmark_parameters(settings)
    assert beta == 0.25                                       # rho_inf = 1: the trapezoidal rule
    exact_m, step_m = phi.T @ (M @ exact[free]), phi.T @ (M @ step[free])
    assert np.allclose(step_m, exact_m / (1 + beta * omega_h ** 2), rtol=0, atol=1e-9 * np.abs(exact_m).max())
    assert np.sum(exact_m[omega_h > 20] ** 2) > 0.75 * np.sum(exact_m ** 2)
    assert omega_h[0] < 0.05 and omega_h.max() > 5000


@pytest.mark.parametrize("damping", [None, KelvinVoigtDamping(ETA), RayleighDamping(beta=ETA)],
                         ids=["undamped", "kelvin-voigt", "rayleigh"])
def test_suddenly_loaded_thin_plate_runs_with_the_default_settings(damping):
    """256 triangles, 5 N at the free corner from t = 0, h = 1e-3 s: Exudyn's start inverted 24+
    elements at t = 1 ms; now the tip at 2, 5 and 10 ms is within 2.5 % of its range from the
    converged run (h = 5e-6 s; measured 1.2 % undamped, 1.4 % damped; a zero start is 8 % off)."""
    reference = {None: [-0.7444, -2.1700, -5.1971]}.get(damping, [-0.7402, -2.1657, -5.2059])
    mbs, mesh, body = thin_plate(damping=damping)
    z = tip_history(mbs, body)
    assert np.abs(z * 1e3 - reference).max() < 0.025 * np.abs(reference).max()


@pytest.mark.parametrize("damping", [KelvinVoigtDamping(ETA), RayleighDamping(beta=ETA)],
                         ids=["kelvin-voigt", "rayleigh"])
def test_suddenly_moving_damped_thin_plate_runs_with_the_default_settings(damping):
    """The clamped plate set moving upwards, v_z = 0.5 m/s (x / L)^2 (set_initial_velocities),
    no load: the damping force -D v0 of a field that is not a rigid motion threw Exudyn's start
    off (inverted at t = 1 ms); now the tip is within 0.5 % of the converged run (measured 0.07 %)."""
    mbs, mesh, body = thin_plate(damping=damping, load=False)
    body.set_initial_velocities(lambda x: np.c_[0 * x[:, :2], 0.5 * (x[:, 0] / L) ** 2])
    z = tip_history(mbs, body)
    reference = [0.9721, 2.3479, 4.4112]
    assert np.abs(z * 1e3 - reference).max() < 0.005 * max(reference)


def test_thrown_and_loaded_thin_plate_runs_with_the_default_settings():
    """A free plate thrown upwards and spinning about its normal (set_rigid_body_velocity), undamped,
    with the 5 N corner load from t = 0: Exudyn's start inverted at t = 1 ms; now the corner at
    2, 5, 10 ms is within 2.5 % of its range from the converged run."""
    mbs, mesh, body = thin_plate(clamped=False)
    body.set_rigid_body_velocity(v0=[0, 0, 1.0], omega0=[0, 0, 5.0], about=[0.25, 0.1, 0])
    z = tip_history(mbs, body)
    reference = [1.2567, 2.8389, 4.7965]
    assert np.abs(z * 1e3 - reference).max() < 0.025 * np.abs(reference).max()


def test_the_settings_and_the_initial_state_are_left_as_they_were():
    mbs, mesh, body = thin_plate(nm=2, ny=1)
    mbs.Assemble()
    settings = default_settings(0.002, 1e-3, solution_file=False)
    solve_dynamic(mbs, settings, progress=False)
    ga = settings.timeIntegration.generalizedAlpha
    assert ga.computeInitialAccelerations and not ga.resetAccelerations
    assert not np.any(mbs.systemData.GetODE2Coordinates_tt(exu.ConfigurationType.Initial))


def test_an_inversion_in_the_first_steps_names_the_step_and_the_start():
    """The issue's 64-triangle plate from Exudyn's own start (initial_accelerations="exact")
    still inverts at t = 2 ms; the error now says the step, what to try, and the start."""
    mbs, mesh, body = thin_plate(nm=4, ny=2)
    with pytest.raises(ElementInversionError) as info:
        tip_history(mbs, body, initial_accelerations="exact")
    text = str(info.value)
    assert text.startswith("at t = 0.002 s: FNMC element ")
    assert "in step 2 of the run (h = 0.001 s" in text and "the step may be too large" in text
    assert "try a smaller one (e.g. h = 0.00025 s)" in text
    assert "initial_accelerations='exact'" in text and "'step'" in text


def test_a_release_from_a_static_deflection_runs_at_a_hundredth_of_the_period():
    """Issue 22 item 4: a steel strip 0.4 x 0.1 x 0.002 m (128 triangles) released from a
    static tip deflection of 5.9 mm (1.5 % of L), undamped, h = T1 / 100 (T1 = 2 pi / 65.6 s,
    beam estimate): the released load's a0 inverted elements at t = 1.9 ms with Exudyn's start;
    now the tip at T1 / 4 (near its zero crossing, 0.310 mm converged at h = T1 / 2000) is
    within 1 % of the 5.9 mm amplitude (measured 0.27 %; a zero start: 3.2 %)."""
    steel, mesh = PlaneStressCorrectedSVK(2.1e11, 0.3, 7860), plate("FNMC", 0.4, 0.1, 0.002, nm=8, ny=2)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, steel)
    body.fix_coordinates(clamped_coordinates(mesh, nodes_on_segment(mesh, [0, 0, 0], [0, 0.1, 0])))
    on = {"factor": 1.0}
    add_point_load(body, [0.4, 0.05, 0], lambda t: [0, 0, -4.0 * on["factor"]])
    tip = body.add_position_sensor([0.4, 0.05, 0])
    mbs.Assemble()
    start_from_static(mbs, default_settings(1.0, 1.0, solution_file=False))
    on["factor"] = 0.0                                            # released
    T1 = 2 * np.pi / 65.6
    solve_dynamic(mbs, default_settings(T1 / 4, T1 / 100, solution_file=False), progress=False)
    z = mbs.GetSensorStoredData(tip)[:, 3]
    assert abs(z[0] + 5.904e-3) < 1e-5
    assert abs(z[-1] - 0.310e-3) < 0.01 * 5.904e-3


def test_an_inversion_later_in_a_run_says_the_step_may_be_too_large():
    """100 N switched on at the corner at t = 4.5 ms inverts elements at h = 1e-3 s in step 6;
    the error says so, with h / 4, which then runs."""
    def run(step):
        mbs, mesh, body = thin_plate(nm=2, ny=1, load=False)
        add_point_load(body, CORNER, lambda t: [0, 0, -100.0 if t > 0.0045 else 0.0])
        return tip_history(mbs, body, step=step)
    with pytest.raises(ElementInversionError) as info:
        run(1e-3)
    text = str(info.value)
    assert "in step 6 of the run (h = 0.001 s, 0.006 s after its start)" in text
    assert "the step may be too large for this load or motion; try a smaller one (e.g. h = 0.00025 s)" in text
    assert "first steps" not in text
    assert run(2.5e-4)[-1] < -0.01                               # h / 4 runs (the tip 2-3 cm down)
