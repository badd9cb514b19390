"""Hyperelastic laws (issue 24, goal 2): Neo-Hookean and Mooney-Rivlin in the decoupled form."""
import warnings

import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate, transform_coordinates
from exudyn_ancf_tri.core.materials import MaterialInversionError, MooneyRivlin, NeoHookean
from exudyn_ancf_tri.core.materials.voigt import VOIGT, to_voigt, voigt_strain
from tests.conftest import large_deformation, rotation

MU = 1.0e6
LAWS = {
    "neo-hookean": lambda: NeoHookean(MU, 50 * MU, 1100.0),
    "mooney-rivlin": lambda: MooneyRivlin(0.3 * MU, 0.2 * MU, 50 * MU, 1100.0),
}


@pytest.fixture(params=sorted(LAWS))
def law(request):
    return LAWS[request.param]()


def random_strains(n, seed=0):
    """(n, 3, 3) Green-Lagrange strains whose C = I + 2E has eigenvalues in 0.3 ... 3."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
        C = Q @ np.diag(rng.uniform(0.3, 3.0, 3)) @ Q.T
        out.append(0.5 * (C - np.eye(3)))
    return np.array(out)


def unit_strain(k):
    """Symmetric 3 x 3 direction of the Voigt component k with dE_v = e_k (engineering shears)."""
    i, j = VOIGT[k]
    dE = np.zeros((3, 3))
    if i == j:
        dE[i, i] = 1.0
    else:
        dE[i, j] = dE[j, i] = 0.5
    return dE


def test_stress_is_energy_derivative(law):
    h = 1e-6
    for E in random_strains(5):
        S = law.stress(E)
        for i, j in VOIGT:
            dE = np.zeros((3, 3))
            dE[i, j] = dE[j, i] = 1.0                          # symmetric perturbation: dpsi = S_ij (2 on shears)
            dpsi = (law.energy_density(E + h * dE) - law.energy_density(E - h * dE)) / (2 * h)
            assert dpsi == pytest.approx((1 if i == j else 2) * S[i, j], abs=1e-7 * np.abs(S).max())


def test_tangent_is_stress_derivative_and_symmetric(law):
    E = random_strains(4, seed=1)
    C = law.tangent_voigt(E)
    assert C.shape == (4, 6, 6)
    h = 1e-6
    fd = np.stack([(to_voigt(law.stress(E + h * unit_strain(k))) - to_voigt(law.stress(E - h * unit_strain(k)))) / (2 * h)
                   for k in range(6)], axis=-1)                 # (4, 6, 6): d S_v / d E_v
    np.testing.assert_allclose(C, fd, atol=1e-7 * np.abs(C).max())
    np.testing.assert_allclose(C, C.swapaxes(-1, -2), atol=1e-12 * np.abs(C).max())
    assert law.tangent_voigt(E[0]).shape == (6, 6)
    np.testing.assert_array_equal(law.tangent_voigt(E[0]), C[0])
    # a batch (2, 2) of strains keeps its shape
    assert law.stress(E.reshape(2, 2, 3, 3)).shape == (2, 2, 3, 3)
    assert law.energy_density(E.reshape(2, 2, 3, 3)).shape == (2, 2)
    assert law.tangent_voigt(E.reshape(2, 2, 3, 3)).shape == (2, 2, 6, 6)


def test_frame_indifference(law):
    """psi depends on the invariants of C: psi(R^T E R) = psi(E), S(R^T E R) = R^T S(E) R."""
    R = rotation([1, -2, 0.5], 2.3)
    for E in random_strains(3, seed=2):
        Er = R.T @ E @ R
        assert law.energy_density(Er) == pytest.approx(law.energy_density(E), rel=1e-12)
        np.testing.assert_allclose(law.stress(Er), R.T @ law.stress(E) @ R, atol=1e-10 * np.abs(law.stress(E)).max())


def test_stress_free_reference_and_linear_limit(law):
    Z = np.zeros((3, 3))
    assert np.all(law.stress(Z) == 0) and law.energy_density(Z) == 0
    mu, k = law.shear_modulus, law.bulk_modulus
    lam = k - 2 * mu / 3
    C_lin = np.zeros((6, 6))
    C_lin[:3, :3] = lam
    C_lin[np.arange(3), np.arange(3)] += 2 * mu
    C_lin[np.arange(3, 6), np.arange(3, 6)] = mu
    np.testing.assert_allclose(law.reference_tangent(), C_lin, rtol=1e-13, atol=1e-13 * k)
    assert law.lame == pytest.approx((lam, mu))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)                   # SVK's nearly-incompressible warning
        lin = SaintVenantKirchhoff(law.youngs_modulus, law.poisson_ratio, 1.0)
    np.testing.assert_allclose(lin.tangent_voigt(), C_lin, rtol=1e-12, atol=1e-12 * k)
    assert law.youngs_modulus == pytest.approx(9 * k * mu / (3 * k + mu), rel=1e-14)
    assert law.poisson_ratio == pytest.approx((3 * k - 2 * mu) / (2 * (3 * k + mu)), rel=1e-14)
    # tiny strains keep their relative precision (no cancellation against I1 = 3, J = 1)
    E = random_strains(1, seed=3)[0] * 1e-10
    Ev = voigt_strain(E)
    np.testing.assert_allclose(to_voigt(law.stress(E)), C_lin @ Ev, rtol=1e-7, atol=1e-8 * np.abs(C_lin @ Ev).max())
    assert law.energy_density(E) == pytest.approx(0.5 * Ev @ C_lin @ Ev, rel=1e-4)


def test_neo_hookean_is_mooney_rivlin_without_c01():
    nh, mr = NeoHookean(2.0e6, 3.0e8, 1000.0), MooneyRivlin(1.0e6, 0.0, 3.0e8, 1000.0)
    E = random_strains(6, seed=4)
    np.testing.assert_allclose(nh.energy_density(E), mr.energy_density(E), rtol=1e-14)
    np.testing.assert_allclose(nh.stress(E), mr.stress(E), rtol=1e-14, atol=1e-14 * np.abs(mr.stress(E)).max())
    np.testing.assert_allclose(nh.tangent_voigt(E), mr.tangent_voigt(E), rtol=1e-14, atol=1e-14 * 3e8)
    assert (nh.shear_modulus, nh.bulk_modulus) == (mr.shear_modulus, mr.bulk_modulus) == (2.0e6, 3.0e8)
    assert nh.youngs_modulus == mr.youngs_modulus and nh.poisson_ratio == mr.poisson_ratio


def test_from_youngs_matches_the_small_strain_moduli():
    with pytest.warns(UserWarning, match=r"compressible: nu = 0\.3"):
        nh = NeoHookean.from_youngs(2.1e6, 0.3, 1000.0)
    assert nh.mu == pytest.approx(2.1e6 / 2.6) and nh.kappa == pytest.approx(2.1e6 / 1.2)
    assert nh.youngs_modulus == pytest.approx(2.1e6, rel=1e-14) and nh.poisson_ratio == pytest.approx(0.3, rel=1e-14)
    np.testing.assert_allclose(nh.reference_tangent(), SaintVenantKirchhoff(2.1e6, 0.3, 1.0).tangent_voigt(),
                               rtol=1e-13, atol=1e-13 * 2.1e6)


def uniaxial_stress(law, stretch, t=None):
    """(E, S, lateral stretch t) of F = diag(stretch, t, t) with S_yy = S_zz = 0: damped Newton on
    ln t from t (default: continuation from the reference in 40 steps, so that the branch of
    the reference is followed; a compressible law has other roots in strong compression)."""
    if t is None:
        t = 1.0
        for s in np.linspace(1.0, stretch, 41)[1:-1]:
            t = uniaxial_stress(law, s, t)[2]
    diag = lambda t: np.diag([0.5 * (stretch**2 - 1), 0.5 * (t * t - 1), 0.5 * (t * t - 1)])   # noqa: E731
    for _ in range(60):
        E = diag(t)
        S, C = law.stress(E), law.tangent_voigt(E)
        ds = -S[1, 1] / ((C[1, 1] + C[1, 2]) * t * t)                   # dE_yy/d(ln t) = t^2 (E_zz too)
        t *= np.exp(np.clip(ds, -0.2, 0.2))
        if abs(ds) < 1e-14:
            break
    else:
        raise AssertionError(f"no lateral stretch with S_yy = 0 at stretch {stretch}")
    E = diag(t)
    return E, law.stress(E), t


@pytest.mark.parametrize("stretch", [3.0, 0.5])
@pytest.mark.parametrize("c01", [0.0, 0.4e6])
def test_uniaxial_cauchy_stress_matches_incompressible_mooney_rivlin(stretch, c01):
    c10 = 0.6e6
    law = MooneyRivlin(c10, c01, 1e4 * 2 * (c10 + c01), 1000.0)
    E, S, t = uniaxial_stress(law, stretch)
    assert abs(S[1, 1]) < 1e-9 * abs(S[0, 0]) and abs(S[2, 2]) < 1e-9 * abs(S[0, 0])
    J = stretch * t * t
    assert J == pytest.approx(1.0, abs=1e-3)
    sigma = stretch**2 * S[0, 0] / J                               # Cauchy: F S F^T / J
    exact = 2 * (stretch**2 - 1 / stretch) * (c10 + c01 / stretch)
    assert sigma == pytest.approx(exact, rel=1e-3)


def test_svk_softens_in_compression_where_neo_hookean_does_not():
    """The trap issue 24 names: SVK's nominal stress P = stretch S_xx (force / reference area)
    in uniaxial compression falls again below stretch = 1/sqrt(3) (dP/dstretch < 0, a limit
    point); Neo-Hookean's stays monotonic (the nearly incompressible one to 0.2, see below for nu = 0.3)."""
    Y, nu = 2.1e6, 0.3
    svk = SaintVenantKirchhoff(Y, nu, 1000.0)
    with pytest.warns(UserWarning, match="compressible"):
        nh_c = NeoHookean.from_youngs(Y, nu, 1000.0)                      # same small-strain law
    nh_i = NeoHookean(Y / 3, 1e4 * Y / 3, 1000.0)                         # nearly incompressible
    stretches = np.linspace(0.2, 1.2, 51)

    def nominal(law):                                                     # continuation down from 1.2
        P, t = [], uniaxial_stress(law, stretches[-1])[2]
        for s in stretches[::-1]:
            E, S, t = uniaxial_stress(law, s, t)
            P.append(s * S[0, 0])
        return np.array(P[::-1])

    P = nominal(svk)
    np.testing.assert_allclose(P, Y * stretches * (stretches**2 - 1) / 2, rtol=1e-10, atol=1e-10 * Y)
    dP = np.diff(P)
    soft = stretches[1:] < 1 / np.sqrt(3) - 0.02
    assert np.all(dP[soft] < 0) and np.all(dP[stretches[:-1] > 1 / np.sqrt(3) + 0.02] > 0)
    assert np.all(np.diff(nominal(nh_i)) > 0)
    # the compressible one (nu = 0.3) too, down to 0.45: below about 0.395 its (J - 1)^2 volume term,
    # whose pressure is bounded by kappa, lets the lateral equilibrium fold (the reference branch ends)
    stretches = stretches[stretches >= 0.45]
    assert np.all(np.diff(nominal(nh_c)) > 0)


def test_inversion_is_named():
    law = NeoHookean(MU, 50 * MU, 1000.0)
    E = np.zeros((2, 3, 3, 3))
    E[0, 2] = -0.6 * np.eye(3)                                           # det C = (1 - 1.2)^3 < 0
    E[1, 1] = np.diag([-0.7, 0.0, 0.0])                                  # det C = -0.4 < 0
    for f in (law.stress, law.energy_density, law.tangent_voigt):
        with pytest.raises(MaterialInversionError,
                           match=r"det C = det\(I \+ 2E\) = -0\.008 <= 0.*point \(0, 2\).*2 bad point") as err:
            f(E)
        assert err.value.index == (0, 2) and err.value.detC == pytest.approx(-0.008)
    assert isinstance(err.value, FloatingPointError)
    with pytest.raises(MaterialInversionError, match=r"det C .* = 0 <= 0 .*point \(\)") as err:
        law.stress(np.diag([-0.5, 0.0, 0.0]))                           # det C = 0 exactly
    assert err.value.index == ()
    E = np.zeros((3, 3, 3))
    E[1, 0, 2] = np.nan
    with pytest.raises(MaterialInversionError, match=r"non-finite strain at point \(1,\)") as err:
        MooneyRivlin(1e5, 1e5, 1e7, 1.0).tangent_voigt(E)
    assert err.value.index == (1,) and np.isnan(err.value.detC)
    with pytest.raises(MaterialInversionError, match="non-finite"):
        law.energy_density(np.full((3, 3), np.inf))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        law.stress(np.zeros((3, 2)))
    with pytest.raises(TypeError, match="strain-dependent tangent"):
        law.tangent_voigt()


@pytest.mark.parametrize("make, message", [
    (lambda: NeoHookean(0.0, 1e8, 1000), "mu must be positive"),
    (lambda: NeoHookean(np.nan, 1e8, 1000), "mu must be positive and finite"),
    (lambda: NeoHookean(1e6, -1e8, 1000), "kappa must be positive"),
    (lambda: NeoHookean(1e6, np.inf, 1000), "kappa must be positive and finite"),
    (lambda: NeoHookean(1e6, 1e8, 0.0), "density must be positive"),
    (lambda: MooneyRivlin(0.0, 1e5, 1e8, 1000), "C10 must be positive"),
    (lambda: MooneyRivlin(1e5, -1e4, 1e8, 1000), "C01 must be >= 0"),
    (lambda: MooneyRivlin(1e5, np.nan, 1e8, 1000), "C01 must be >= 0 and finite"),
    (lambda: MooneyRivlin(1e5, 1e5, 0.0, 1000), "kappa must be positive"),
    (lambda: MooneyRivlin(1e5, 1e5, 1e8, -1.0), "density must be positive"),
    (lambda: NeoHookean.from_youngs(-1.0, 0.3, 1000), "youngs_modulus must be positive"),
    (lambda: NeoHookean.from_youngs(1e6, 0.5, 1000), r"poisson_ratio nu must lie in \(-1, 0.5\)"),
])
def test_bad_parameters(make, message):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        with pytest.raises(ValueError, match=message):
            make()


def test_compressible_warning():
    with pytest.warns(UserWarning, match=r"kappa/mu = 5 < 10 is compressible: nu = 0\.4"):
        NeoHookean(1e6, 5e6, 1000.0)
    with pytest.warns(UserWarning, match="MooneyRivlin: kappa/mu = 2"):
        MooneyRivlin(1e6, 0.0, 4e6, 1000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        NeoHookean(1e6, 1e7, 1000.0)
        MooneyRivlin(0.3e6, 0.2e6, 1e7, 1000.0)


@pytest.mark.parametrize("name", ["FNMC", "TNL", "SNQ"])
def test_kernels_with_a_hyperelastic_law(name, law):
    """Numpy path of MeshKernels: force = -dU/dq and tangent = -dQ/dq at a large deformation."""
    mesh = plate(name, 0.1, 0.1, 0.01, nm=1, pattern="asymmetric")
    kern = MeshKernels(mesh, law)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    q = q + 1e-6 * np.random.default_rng(3).standard_normal(q.shape)
    Q, K = kern.force_and_tangent(q)
    np.testing.assert_allclose(Q, kern.elastic_force(q), rtol=1e-12, atol=1e-12 * np.abs(Q).max())
    rng = np.random.default_rng(0)
    for _ in range(3):
        d = rng.standard_normal(q.shape)
        d /= np.abs(d).max()
        h = 1e-7
        dU = (kern.strain_energy(q + h * d) - kern.strain_energy(q - h * d)) / (2 * h)
        assert -Q @ d == pytest.approx(dU, rel=1e-6)
        dQ = (kern.elastic_force(q + h * d) - kern.elastic_force(q - h * d)) / (2 * h)
        np.testing.assert_allclose(K @ d, -dQ, atol=1e-6 * np.abs(dQ).max())
    Kd = K.toarray()
    np.testing.assert_allclose(Kd, Kd.T, atol=1e-10 * np.abs(Kd).max())
    # "auto" takes the compiled hyperelastic pass (kernels/compiled_hyperelastic.py): it equals the numpy path
    Qn, Kn = MeshKernels(mesh, law, backend="numpy").force_and_tangent(q)
    assert kern._use_compiled()
    np.testing.assert_allclose(Q, Qn, rtol=0, atol=1e-12 * np.abs(Qn).max())
    np.testing.assert_allclose(K.toarray(), Kn.toarray(), rtol=0, atol=1e-12 * abs(Kn).max())
    # stress-free reference
    assert np.abs(kern.elastic_force(mesh.q0)).max() == 0 and kern.strain_energy(mesh.q0) == 0


def test_assumed_strain_variants_take_hyperelastic_laws_at_the_assumed_strain():
    """The variants evaluate S(E*) (not the tangent at E = 0: that passed silently before issue 24's
    end): at a stretched state the force differs from SVK's with the same small-strain moduli."""
    from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate
    mesh = plate("FNMC-AS", 0.1, 0.1, 1e-3)
    law = NeoHookean.from_youngs(1e6, 0.3, 1000.0)
    neo, svk = MeshKernels(mesh, law), MeshKernels(mesh, SaintVenantKirchhoff(1e6, 0.3, 1000.0))
    u = 0.3 * (mesh.q0 - mesh.q0.mean()) * (np.arange(mesh.q0.size) % 3 == 0)      # 30 % along x
    f_neo, f_svk = neo.elastic_force(u=u), svk.elastic_force(u=u)
    assert np.all(np.isfinite(f_neo)) and np.abs(f_neo - f_svk).max() > 1e-2 * np.abs(f_svk).max()
