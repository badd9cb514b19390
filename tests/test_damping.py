"""Damping: Kelvin-Voigt kernel derivatives against central differences, frame indifference,
the Exudyn callbacks' jacobian contract, and the decay of a free vibration at the rate set."""
from functools import lru_cache

import exudyn as exu
import numpy as np
import pytest
import scipy.linalg as sla

from exudyn_ancf_tri import (KelvinVoigtDamping, MeshKernels, PlaneStressCorrectedSVK, RayleighDamping,
                             SaintVenantKirchhoff, add_plate, clamped_coordinates, cylindrical_panel,
                             default_settings, nodes_on_segment, plate, solve_dynamic, transform_coordinates,
                             triangle_prism_rule)
from conftest import complex_step_jacobian, large_deformation

CASES = {  # element, curved reference, shear rule: the viscous stress follows the law's split too
    "FNMC": ("FNMC", None, None),
    "TNL-shear-rule": ("TNL", None, triangle_prism_rule(1, 2)),
    "SNQ-curved": ("SNQ", cylindrical_panel(0.3), None),
    "RECT": ("RECT", None, None),
}


def deformed_state(name, seed=1):
    element, reference, shear_rule = CASES[name]
    mesh = plate(element, 0.1, 0.1, 0.01, nm=1, reference=reference)
    kern = MeshKernels(mesh, PlaneStressCorrectedSVK(2.1e9, 0.3, 7860), shear_rule=shear_rule)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))   # bent ~1 rad, stretched, twisted, rotated
    v = 0.5 * np.random.default_rng(seed).standard_normal(mesh.n_coordinates)
    return mesh, kern, q, v


@pytest.mark.parametrize("name", sorted(CASES))
def test_kelvin_voigt_force_and_both_jacobians_equal_central_differences(name):
    mesh, kern, q, v = deformed_state(name)
    eta = 1e-3                                              # viscous force ~ 0.01-0.7 of the elastic one here
    Q, K, D = kern.viscoelastic_force_and_tangents(q, v=v, eta=eta)
    np.testing.assert_allclose(kern.viscoelastic_force(q, v=v, eta=eta), Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    viscous = Q - kern.elastic_force(q)
    assert np.abs(viscous).max() > 1e-3 * np.abs(Q).max()  # the viscous part is really there
    n = mesh.n_coordinates
    Kfd, Dfd = np.empty((n, n)), np.empty((n, n))
    hq, hv = 1e-6, 1e-3                                     # Q is linear in v: any step is exact
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        Kfd[:, j] = -(kern.viscoelastic_force(q + hq * e, v=v, eta=eta)
                      - kern.viscoelastic_force(q - hq * e, v=v, eta=eta)) / (2 * hq)
        Dfd[:, j] = -(kern.viscoelastic_force(q, v=v + hv * e, eta=eta)
                      - kern.viscoelastic_force(q, v=v - hv * e, eta=eta)) / (2 * hv)
    K_el = kern.tangent_stiffness(q).toarray()
    assert np.abs(Kfd - K_el).max() > 1e-3 * np.abs(Kfd).max()    # d/dq of the viscous force matters
    assert np.abs(K.toarray() - Kfd).max() < 1e-6 * np.abs(Kfd).max()
    assert np.abs(D.toarray() - Dfd).max() < 1e-6 * np.abs(Dfd).max()


@pytest.mark.parametrize("name", ["FNMC", "SNQ-curved"])
def test_rigid_velocity_gives_no_viscous_force(name):
    """Any rigid velocity field (v0 + omega x r on positions, omega x g on gradients) at a
    strongly deformed state: zero strain rate, so zero viscous force (frame indifference)."""
    mesh, kern, q, v = deformed_state(name)
    omega, v0 = np.array([3.0, -1.0, 2.0]), np.array([0.5, 0.2, -0.4])
    rigid = np.cross(omega, q.reshape(-1, 3))
    rigid[mesh.offsets[:-1]] += v0
    rigid = rigid.ravel()
    eta = 1e-3
    elastic = kern.elastic_force(q)
    typical = kern.viscoelastic_force(q, v=v * np.linalg.norm(rigid) / np.linalg.norm(v), eta=eta) - elastic
    from_rigid = kern.viscoelastic_force(q, v=rigid, eta=eta) - elastic
    assert np.abs(from_rigid).max() < 1e-10 * np.abs(typical).max()
    # and its jacobian D maps the rigid velocity to zero too
    _, _, D = kern.viscoelastic_force_and_tangents(q, v=rigid, eta=eta)
    assert np.abs(D @ rigid).max() < 1e-10 * np.abs(D @ (v * np.linalg.norm(rigid) / np.linalg.norm(v))).max()


def test_kelvin_voigt_at_small_strain_is_stiffness_proportional():
    """At the reference the Kelvin-Voigt velocity jacobian is eta K(q0): Rayleigh with beta = eta."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860))
    eta = 2e-4
    _, _, D = kern.viscoelastic_force_and_tangents(mesh.q0, v=np.zeros(mesh.n_coordinates), eta=eta)
    K0 = kern.tangent_stiffness(mesh.q0)
    assert abs(D - eta * K0).max() < 1e-12 * abs(eta * K0).max()


def bent_about_pinned_edge(radius):
    """Bending (radius [m]) about the y axis plus a stretch and twist; the line x = z = 0 stays."""
    def phi(X):
        x, y, z = X[:, 0], X[:, 1], X[:, 2]
        a = x / radius
        return np.stack([(radius - z) * np.sin(a), y * (1 + 2 * x), radius - (radius - z) * np.cos(a)
                         + 3 * x * y], axis=-1)
    return phi, complex_step_jacobian(phi)


@pytest.mark.parametrize("damping", [RayleighDamping(alpha=3.0, beta=2e-4), KelvinVoigtDamping(2e-4),
                                     [RayleighDamping(alpha=3.0), KelvinVoigtDamping(2e-4)]],
                         ids=["rayleigh", "kelvin-voigt", "both"])
def test_jacobian_callback_is_exudyns_contract(damping):
    """body._jacobian = fODE2 (-df/dq) + fODE2_t (-df/dq_t) of body._force, by central
    differences of the force callback itself, on a plate with pinned (eliminated) nodes."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860), gravity=[0, 0, -9.81],
                     pinned=[[0, 0, 0], [0, 0.1, 0]], damping=damping)
    assert not body.all_active
    mbs.Assemble()
    full = transform_coordinates(mesh, mesh.q0, *bent_about_pinned_edge(0.1)) - mesh.q0
    assert np.abs(full[np.setdiff1d(np.arange(mesh.n_coordinates), body.active)]).max() < 1e-15
    u = full[body.active]
    v = 0.5 * np.random.default_rng(3).standard_normal(len(u))
    f = lambda uu, vv: body._force(mbs, 0.0, body.object_number, list(uu), list(vv))   # noqa: E731
    a, b = 2e-4, 0.9                  # arbitrary factors, chosen so that both blocks weigh alike
    J = body._jacobian(mbs, 0.0, body.object_number, list(u), list(v), a, b).toarray()
    n = len(u)
    Jfd = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        dq = (f(u + 1e-6 * e, v) - f(u - 1e-6 * e, v)) / 2e-6
        dv = (f(u, v + 1e-3 * e) - f(u, v - 1e-3 * e)) / 2e-3
        Jfd[:, j] = -a * dq - b * dv
    velocity_part = np.abs(body._jacobian(mbs, 0.0, body.object_number, list(u), list(v), 0.0, b)).max()
    assert velocity_part > 1e-3 * np.abs(Jfd).max()         # the fODE2_t term is a real part of it
    assert np.abs(J - Jfd).max() < 1e-6 * np.abs(Jfd).max()


@pytest.mark.parametrize("damping", [RayleighDamping(alpha=3.0), [RayleighDamping(alpha=3.0), KelvinVoigtDamping(2e-4)]],
                         ids=["rayleigh-alpha", "alpha-and-kelvin-voigt"])
def test_jacobian_velocity_block_is_alpha_m_plus_d(damping):
    """The fODE2_t block of the jacobian callback alone (fODE2 = 0): fODE2_t (alpha M + D) on the active
    coordinates, alpha M from the body's damping matrix, D = -df/dv of the kernels (numpy reference)."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860), pinned=[[0, 0, 0], [0, 0.1, 0]],
                     damping=damping)
    mbs.Assemble()
    rng = np.random.default_rng(5)
    u, v = 1e-4 * rng.standard_normal(len(body.active)), 0.3 * rng.standard_normal(len(body.active))
    b = 0.7
    J = body._jacobian(mbs, 0.0, body.object_number, list(u), list(v), 0.0, b).toarray()
    act = body.active
    expected = b * 3.0 * body.mass_matrix[act][:, act].toarray()
    if body.viscosity:
        ref = MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860), backend="numpy")
        D = ref.viscoelastic_force_and_tangents(u=body.full_displacement(u), v=body.full_velocity(v),
                                                eta=body.viscosity)[2]
        expected += b * D[act][:, act].toarray()
    np.testing.assert_allclose(J, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


# ------------------------------------------------------------ free vibration decay
L, B, H = 1.0, 0.2, 0.02                                     # steel cantilever plate, clamped at x = 0
TIP = (L, B / 2, 0.0)


@lru_cache(maxsize=None)
def cantilever_mode():
    """First bending mode of the clamped plate (discrete, scipy): (omega_1 [rad/s], mode (n,))."""
    mesh = plate("FNMC", L, B, H, nm=4, ny=1)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7860))
    clamped = clamped_coordinates(mesh, nodes_on_segment(mesh, (0, 0, 0), (0, B, 0)))
    free = np.setdiff1d(np.arange(mesh.n_coordinates), clamped)
    K = kern.tangent_stiffness(mesh.q0).toarray()[np.ix_(free, free)]
    M = kern.mass_matrix().toarray()[np.ix_(free, free)]
    lam, phi = sla.eigh(K, M, subset_by_index=[0, 0])
    mode = np.zeros(mesh.n_coordinates)
    mode[free] = phi[:, 0]
    return float(np.sqrt(lam[0])), mode / mode[mesh.position_indices[mesh.node_at(TIP), 2]]


@lru_cache(maxsize=None)
def measured_damping_ratio(damping, periods=4, steps_per_period=100, amplitude=1e-4):
    """Release the cantilever from its first mode shape (tip amplitude 1e-4 L: linear), run
    GeneralizedAlpha (spectral radius 1: no numerical damping) and fit the tip's peaks:
    log decrement delta = -slope(ln|peak|, t) * T_d, zeta = delta / sqrt(4 pi^2 + delta^2)."""
    omega, mode = cantilever_mode()
    mesh = plate("FNMC", L, B, H, nm=4, ny=1)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7860), damping=damping)
    body.fix_coordinates(clamped_coordinates(mesh, nodes_on_segment(mesh, (0, 0, 0), (0, B, 0))))
    body.set_initial_coordinates(mesh.q0 + amplitude * L * mode)
    sensor = body.add_position_sensor(TIP)
    mbs.Assemble()
    period = 2 * np.pi / omega
    solve_dynamic(mbs, default_settings(periods * period, period / steps_per_period, spectral_radius=1.0))
    t, z = mbs.GetSensorStoredData(sensor)[:, [0, 3]].T
    k = np.flatnonzero((np.abs(z[1:-1]) > np.abs(z[:-2])) & (np.abs(z[1:-1]) >= np.abs(z[2:]))) + 1
    za, zb, zc = z[k - 1], z[k], z[k + 1]
    shift = 0.5 * (za - zc) / (za - 2 * zb + zc)             # parabola through 3 samples per extremum
    t_peak, z_peak = t[k] + shift * (t[1] - t[0]), np.abs(zb - 0.25 * (za - zc) * shift)
    assert len(t_peak) >= 2 * periods - 1
    slope = np.polyfit(t_peak, np.log(z_peak), 1)[0]
    delta = -slope * 2 * np.mean(np.diff(t_peak))
    return delta / np.sqrt(4 * np.pi**2 + delta**2)


ZETA = 0.03


def law(kind):
    omega = cantilever_mode()[0]
    return {"rayleigh-beta": RayleighDamping(beta=2 * ZETA / omega),
            "rayleigh-alpha": RayleighDamping(alpha=2 * ZETA * omega),
            "kelvin-voigt": KelvinVoigtDamping(2 * ZETA / omega)}[kind]


@pytest.mark.parametrize("kind", ["rayleigh-beta", "rayleigh-alpha", "kelvin-voigt"])
def test_free_vibration_decays_at_the_rate_set(kind):
    """zeta_1 = alpha / (2 omega_1) + beta omega_1 / 2 (Kelvin-Voigt: eta omega_1 / 2) = 3 %,
    measured from the log decrement over 4 periods within 1 % of itself (measured: -0.06 to -0.10 %)."""
    damping = law(kind)
    assert damping.damping_ratio(cantilever_mode()[0]) == pytest.approx(ZETA, rel=1e-12)
    assert measured_damping_ratio(damping) == pytest.approx(ZETA, rel=0.01)


def test_undamped_and_kelvin_voigt_equals_rayleigh_beta():
    """Without damping the measured ratio is zero (no numerical damping to mistake for it), and
    Kelvin-Voigt with eta decays like Rayleigh with beta = eta (small strain: eta K_mat = beta K(q0));
    measured 7e-8 and a relative difference of 3.4e-4."""
    assert abs(measured_damping_ratio(None)) < 3e-3 * ZETA
    kv, rb = measured_damping_ratio(law("kelvin-voigt")), measured_damping_ratio(law("rayleigh-beta"))
    assert kv == pytest.approx(rb, rel=2e-3)


# ------------------------------------------------------------ large rotation: no damping of rigid motion
def test_rayleigh_stiffness_part_gives_no_force_for_a_rigid_velocity_at_any_rotation():
    """A plate turned by 1 rad and bent, moving rigidly (v0 + omega x r, omega x g): the force
    callback with RayleighDamping(beta) gives the elastic force alone. The constant beta K(q0) of
    the law before gave a damping force of 1 % of the elastic one there."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    law = SaintVenantKirchhoff(2.1e9, 0.27, 7860)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    omega, v0 = np.array([3.0, -1.0, 2.0]), np.array([0.5, 0.2, -0.4])
    rigid = np.cross(omega, q.reshape(-1, 3))
    rigid[mesh.offsets[:-1]] += v0
    forces = {}
    for name, damping in (("undamped", None), ("rayleigh", RayleighDamping(beta=1e-3))):
        mbs = exu.SystemContainer().AddSystem()
        body = add_plate(mbs, mesh, law, damping=damping, locking_warning=False)
        mbs.Assemble()
        forces[name] = body._force(mbs, 0.0, body.object_number, list(q - mesh.q0), list(rigid.ravel()))
    strain_rate = 1e-3 * np.abs(forces["undamped"]).max()          # a damping force worth noticing
    assert np.abs(forces["rayleigh"] - forces["undamped"]).max() < 1e-9 * strain_rate


# ------------------------------------------------------------ amplitude: a thin steel cantilever plate
PL, PB, PH = 0.5, 0.2, 0.002                                 # the tip turns by h/L at a tip deflection of 0.3 % L


@lru_cache(maxsize=None)
def thin_cantilever():
    """(mesh, law, kernels, clamped coordinates, omega_1 [rad/s]) of the plate clamped at x = 0."""
    mesh = plate("FNMC", PL, PB, PH, nm=4, ny=1)
    steel = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800)
    kern = MeshKernels(mesh, steel)
    clamped = clamped_coordinates(mesh, nodes_on_segment(mesh, (0, 0, 0), (0, PB, 0)))
    free = np.setdiff1d(np.arange(mesh.n_coordinates), clamped)
    K = kern.tangent_stiffness(mesh.q0).toarray()[np.ix_(free, free)]
    M = kern.mass_matrix().toarray()[np.ix_(free, free)]
    lam = sla.eigh(K, M, eigvals_only=True, subset_by_index=[0, 0])[0]
    return mesh, steel, kern, clamped, float(np.sqrt(lam))


def released_damping_ratio(damping, tip_deflection, periods=2, steps_per_period=200):
    """Damping ratio of the thin cantilever released from rest at its static deflection under a
    tip load (``tip_deflection``: that of the linear beam, a fraction of L), from the log decrement
    of the mid-tip point's peaks over ``periods`` periods (GeneralizedAlpha, spectral radius 1)."""
    from exudyn_ancf_tri.kernels.statics import solve_static as newton_static
    mesh, steel, kern, clamped, omega = thin_cantilever()
    D = 2.1e11 * PH**3 / (12 * (1 - 0.3**2))
    force = 3 * D * PB * tip_deflection * PL / PL**3        # beam: w = F L^3 / (3 D b)
    load = np.zeros(mesh.n_coordinates)
    for corner in ((PL, 0, 0), (PL, PB, 0)):
        load[mesh.position_indices[mesh.node_at(corner), 2]] = -force / 2
    q, _ = newton_static(kern, mesh.q0, clamped, load, load_steps=4)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, steel, damping=damping, locking_warning=False)
    body.fix_coordinates(clamped)
    body.set_initial_coordinates(q)
    sensor = body.add_position_sensor((PL, PB / 2, 0))
    mbs.Assemble()
    period = 2 * np.pi / omega
    solve_dynamic(mbs, default_settings(periods * period, period / steps_per_period, spectral_radius=1.0,
                                        solution_file=False))
    t, z = mbs.GetSensorStoredData(sensor)[:, [0, 3]].T
    assert abs(z[0]) == pytest.approx(tip_deflection * PL, rel=0.2)
    k = np.flatnonzero((np.abs(z[1:-1]) > np.abs(z[:-2])) & (np.abs(z[1:-1]) >= np.abs(z[2:]))) + 1
    za, zb, zc = z[k - 1], z[k], z[k + 1]
    shift = 0.5 * (za - zc) / (za - 2 * zb + zc)
    t_peak, z_peak = t[k] + shift * (t[1] - t[0]), np.abs(zb - 0.25 * (za - zc) * shift)
    assert len(t_peak) >= periods                           # 2 periods - 1 here (the law before: 2 at 1.5 % L)
    delta = -np.polyfit(t_peak, np.log(z_peak), 1)[0] * 2 * np.mean(np.diff(t_peak))
    return delta / np.sqrt(4 * np.pi**2 + delta**2)


def test_rayleigh_decay_does_not_depend_on_the_amplitude():
    """Issue 22: beta set for 2 % at f1, released from 0.04 % and 1.5 % of L (the tip turning by
    0.1 and 4 times h/L). The constant beta K(q0) of the law before decayed at 0.020 and 0.069 here
    (its stiff membrane directions fixed in space); measured now: 0.0198 at both."""
    omega = thin_cantilever()[-1]
    law = RayleighDamping(beta=2 * 0.02 / omega)
    small, large = released_damping_ratio(law, 4e-4), released_damping_ratio(law, 1.5e-2)
    assert large == pytest.approx(small, rel=0.1)
    assert small == pytest.approx(0.02, rel=0.03) and large == pytest.approx(0.02, rel=0.03)


# ------------------------------------------------------------ input
@pytest.mark.parametrize("make", [lambda: RayleighDamping(alpha=-1.0), lambda: RayleighDamping(beta=-1e-4),
                                  lambda: RayleighDamping(alpha=np.nan), lambda: KelvinVoigtDamping(-1e-3),
                                  lambda: KelvinVoigtDamping(np.inf)])
def test_negative_or_non_finite_coefficients_are_errors(make):
    with pytest.raises(ValueError, match="damping coefficient"):
        make()


def test_add_plate_rejects_unknown_damping_before_adding_anything():
    mbs = exu.SystemContainer().AddSystem()
    with pytest.raises(TypeError, match="RayleighDamping, KelvinVoigtDamping"):
        add_plate(mbs, plate("FNMC", 0.1, 0.1, 0.01), SaintVenantKirchhoff(2.1e9, 0.27, 7860), damping=0.02)
    assert mbs.systemData.NumberOfNodes() == 0 and mbs.systemData.NumberOfObjects() == 0


def test_rayleigh_from_two_modal_ratios():
    d = RayleighDamping.from_modal_ratios(10.0, 0.02, 100.0, 0.05)
    assert d.damping_ratio(10.0) == pytest.approx(0.02) and d.damping_ratio(100.0) == pytest.approx(0.05)
    with pytest.raises(ValueError, match="two different positive frequencies"):
        RayleighDamping.from_modal_ratios(10.0, 0.02, 10.0, 0.05)
