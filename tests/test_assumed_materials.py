"""Laminates and strain-dependent (hyperelastic) laws on the assumed-strain variants (numpy path):
the map carried to a laminate's ply-wise points, one ply tangent per point, S* = law.stress(E*);
force = -dU/dq and tangent = -dQ/dq by central differences at a deformed state, zero force for a
rigid motion, one isotropic ply = PlaneStressCorrectedSVK, a cross-ply's A / D = lamination theory,
det(I + 2 E*) <= 0 named."""
import warnings

import numpy as np
import pytest

from exudyn_ancf_tri import (ElementInversionError, MaterialInversionError, MeshKernels, PlaneStressCorrectedSVK,
                             SaintVenantKirchhoff, cylindrical_panel, plate, transform_coordinates)
from exudyn_ancf_tri.core.elements import VARIANTS
from exudyn_ancf_tri.core.materials import Laminate, MooneyRivlin, NeoHookean, OrthotropicElastic, Ply
from exudyn_ancf_tri.core.materials.voigt import voigt_strain
from exudyn_ancf_tri.kernels.plate_stiffness import recovered_stiffness
from exudyn_ancf_tri.kernels.verification import rotation_matrix

E, NU, RHO, T = 2.1e11, 0.3, 7850.0, 0.01
G = E / (2 * (1 + NU))
ISO = OrthotropicElastic(E, E, G, NU, G, G, RHO, E3=E)
CF = OrthotropicElastic(181e9, 10.3e9, 7.17e9, 0.28, 7.17e9, 4.0e9, 1600.0)
HEAVY = OrthotropicElastic(181e9, 10.3e9, 7.17e9, 0.28, 7.17e9, 4.0e9, 8000.0)
#: unsymmetric angle plies of two densities: every tangent differs, B != 0
ANGLE_PLY = Laminate([Ply(0.3 * T, 30, CF), Ply(0.3 * T, -45, HEAVY), Ply(0.4 * T, 90, CF)])
NAMES = sorted(VARIANTS)


def small_mesh(name, t=T, reference=None):
    return plate(name, 0.1, 0.1, t, nm=1, pattern="symmetric", reference=reference)


def neo_hookean():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)                  # compressible at nu = 0.3: intended
        return NeoHookean.from_youngs(1e7, NU, 1000.0)


def deformed(mesh, scale, seed=1):
    """A finite state: the reference rotated and moved, plus random nodal coordinates x ``scale``."""
    R = rotation_matrix([1, 2, 3], 0.4)
    q = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T + [0.01, -0.02, 0.03],
                              lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    return q + scale * np.random.default_rng(seed).standard_normal(mesh.n_coordinates)


def rigid(mesh):
    R = rotation_matrix([-1, 2, 0.5], 1.1)
    return transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T + [0.3, 0.2, -0.1],
                                 lambda X: np.broadcast_to(R, (len(X), 3, 3)))


def check_derivatives(kern, q, seed=2, h=1e-7):
    """Q = -dU/dq and K = -dQ/dq along random directions (central differences), K symmetric."""
    rng = np.random.default_rng(seed)
    Q, K = kern.force_and_tangent(q)
    np.testing.assert_allclose(Q, kern.elastic_force(q), rtol=0, atol=1e-12 * np.abs(Q).max())
    assert abs(K - K.T).max() <= 1e-10 * abs(K).max()
    for _ in range(2):
        d = rng.standard_normal(len(q))
        dU = (kern.strain_energy(q + h * d) - kern.strain_energy(q - h * d)) / (2 * h)
        assert Q @ d == pytest.approx(-dU, rel=1e-6)
        fd = -(kern.elastic_force(q + h * d) - kern.elastic_force(q - h * d)) / (2 * h)
        assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    return Q


# ------------------------------------------------------------------ laminates
@pytest.mark.parametrize("name", NAMES)
def test_one_isotropic_ply_is_plane_stress_corrected_svk(name):
    mesh = small_mesh(name)
    ref = MeshKernels(mesh, PlaneStressCorrectedSVK(E, NU, RHO), backend="numpy")
    lam = MeshKernels(mesh, Laminate([Ply(T, 0.0, ISO)]))
    u = np.random.default_rng(1).standard_normal(mesh.n_coordinates) * 1e-3      # finite strains
    f0, K0 = ref.force_and_tangent(u=u)
    f1, K1 = lam.force_and_tangent(u=u)
    assert np.abs(f1 - f0).max() <= 1e-12 * np.abs(f0).max()
    assert abs(K1 - K0).max() <= 1e-12 * abs(K0).max()
    assert lam.strain_energy(u=u) == pytest.approx(ref.strain_energy(u=u), rel=1e-12)
    assert abs(lam.mass_matrix() - ref.mass_matrix()).max() <= 1e-15 * abs(ref.mass_matrix()).max()


@pytest.mark.parametrize("name", NAMES)
def test_laminate_force_and_tangent_are_the_energy_derivatives(name):
    kern = MeshKernels(small_mesh(name), ANGLE_PLY)
    assert kern.dV.shape[1] == 12 * 6 and kern.M.shape[2] == 12 * 6        # the plies' points carry the map
    q = deformed(kern.mesh, 1e-3)
    Q = check_derivatives(kern, q)
    assert np.abs(kern.elastic_force(rigid(kern.mesh))).max() < 1e-10 * np.abs(Q).max()


def test_laminate_on_a_curved_panel():
    """Curved reference (the points' dV and frames vary with chi), plies turned by a direction."""
    lam = Laminate(ANGLE_PLY.plies, direction=(1, 1, 0))
    kern = MeshKernels(small_mesh("FNMC-AS", reference=cylindrical_panel(0.3)), lam)
    Q = check_derivatives(kern, deformed(kern.mesh, 1e-3))
    assert np.abs(kern.elastic_force(rigid(kern.mesh))).max() < 1e-10 * np.abs(Q).max()


@pytest.mark.parametrize("name", ["FNMC-AS", "SNQ-AS"])
def test_cross_ply_stiffness_is_lamination_theory(name):
    lam = Laminate([Ply(0.25e-3, a, CF) for a in (0, 90, 90, 0)])
    got, ref = recovered_stiffness(MeshKernels(plate(name, 0.1, 0.1, 1e-3, nm=1, pattern="asymmetric"), lam)), lam.abd()
    for key in ("A", "D", "As"):
        assert np.abs(got[key] - ref[key]).max() <= 1e-10 * np.abs(ref[key]).max(), key
    scale = np.sqrt(np.abs(ref["A"]).max() * np.abs(ref["D"]).max())
    assert np.abs(got["B"]).max() <= 1e-10 * scale                      # symmetric: no coupling


def test_unsymmetric_laminate_couples_as_lamination_theory():
    """[0/45/90]: B != 0, its sign and size from the plies' order through the thickness."""
    lam = Laminate([Ply(1e-3 / 3, a, CF) for a in (0, 45, 90)])
    kern = MeshKernels(plate("FNMC-AS", 0.1, 0.1, 1e-3, nm=1, pattern="asymmetric"), lam)
    got, ref = recovered_stiffness(kern), lam.abd()
    for key in ("A", "B", "D"):
        assert np.abs(got[key] - ref[key]).max() <= 1e-10 * np.abs(ref[key]).max(), key


def test_mass_from_the_ply_densities():
    kern = MeshKernels(small_mesh("SNQ-AS"), ANGLE_PLY)
    mass = kern.mass_properties()["mass"]
    assert mass == pytest.approx(0.1 * 0.1 * T * (0.3 * 1600 + 0.3 * 8000 + 0.4 * 1600), rel=1e-12)


def test_strain_and_stress_output_at_the_plies():
    """strain_at at the laminate's points = the assumed strain the energy integrates; stress_at =
    each point's own rotated ply tangent times it."""
    kern = MeshKernels(small_mesh("TN1Q-AS", reference=cylindrical_panel(0.3)), ANGLE_PLY)
    q = deformed(kern.mesh, 1e-3)
    Es, pts, e = kern.assumed_strain(q), kern.rule.points, kern.nE - 1
    got = voigt_strain(kern.strain_at(q, np.full(len(pts), e), pts))
    np.testing.assert_allclose(got, Es[e], rtol=0, atol=1e-12 * np.abs(Es[e]).max())
    S = kern.stress_at(q, np.full(len(pts), e), pts)
    C = kern.law.table[kern.law.index[e]]                                 # (Q, 6, 6) the points' plies
    ref = np.einsum("qvw,qw->qv", C, Es[e])
    np.testing.assert_allclose(S.reshape(-1, 9)[:, [0, 4, 8, 5, 2, 1]], ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_laminate_kelvin_voigt():
    kern = MeshKernels(small_mesh("SNQ-RM"), ANGLE_PLY)
    check_kelvin_voigt(kern, deformed(kern.mesh, 1e-3))


def check_kelvin_voigt(kern, q, eta=1e-3, h=1e-7):
    """eta = 0: the elastic force; K = -dQ/dq and D = -dQ/dv by central differences; no viscous
    force for a rigid velocity field at a rotated state."""
    rng = np.random.default_rng(4)
    v = rng.standard_normal(len(q))
    Q, K, D = kern.viscoelastic_force_and_tangents(q, v=v, eta=eta)
    np.testing.assert_allclose(kern.viscoelastic_force(q, v=v, eta=0.0), kern.elastic_force(q), rtol=0,
                               atol=1e-12 * np.abs(Q).max())
    assert np.abs(Q - kern.elastic_force(q)).max() > 1e-3 * np.abs(Q).max()
    d = rng.standard_normal(len(q))
    fq = -(kern.viscoelastic_force(q + h * d, v=v, eta=eta) - kern.viscoelastic_force(q - h * d, v=v, eta=eta)) / (2 * h)
    fv = -(kern.viscoelastic_force(q, v=v + h * d, eta=eta) - kern.viscoelastic_force(q, v=v - h * d, eta=eta)) / (2 * h)
    assert np.linalg.norm(K @ d - fq) < 1e-6 * np.linalg.norm(fq)
    assert np.linalg.norm(D @ d - fv) < 1e-6 * np.linalg.norm(fv)
    mesh = kern.mesh
    R, W = rotation_matrix([1, 2, 3], 0.7), np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0.0]])
    qr = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T, lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    WR = W @ R
    vr = transform_coordinates(mesh, mesh.q0, lambda X: X @ WR.T, lambda X: np.broadcast_to(WR, (len(X), 3, 3)))
    assert np.abs(kern.viscoelastic_force(qr, v=vr, eta=eta)).max() < 1e-10 * np.abs(Q).max()
    J = kern.viscoelastic_jacobian(q, v=v, eta=eta, a=2.0, b=3.0)
    assert abs(J - (2.0 * K + 3.0 * D)).max() <= 1e-12 * abs(J).max()


# ------------------------------------------------------------------ hyperelastic laws
@pytest.mark.parametrize("name", NAMES)
def test_hyperelastic_force_and_tangent_are_the_energy_derivatives(name):
    kern = MeshKernels(small_mesh(name), neo_hookean())
    assert not kern._compiled_force()
    Q = check_derivatives(kern, deformed(kern.mesh, 3e-4))               # strains of a few per cent
    assert np.abs(kern.elastic_force(rigid(kern.mesh))).max() < 1e-10 * np.abs(Q).max()


def test_mooney_rivlin_on_a_curved_panel():
    kern = MeshKernels(small_mesh("SNQ-AS", reference=cylindrical_panel(0.3)), MooneyRivlin(2e6, 1e6, 1e8, 1000.0))
    Q = check_derivatives(kern, deformed(kern.mesh, 3e-4))
    assert np.abs(kern.elastic_force(rigid(kern.mesh))).max() < 1e-10 * np.abs(Q).max()


@pytest.mark.parametrize("name", ["FNMC-AS", "SNQ-RM"])
def test_hyperelastic_approaches_svk_at_small_strain(name):
    """NeoHookean.from_youngs(E, nu) against SaintVenantKirchhoff(E, nu): the gap falls with the strain."""
    mesh = small_mesh(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        nh = MeshKernels(mesh, NeoHookean.from_youngs(E, NU, RHO))
    svk = MeshKernels(mesh, SaintVenantKirchhoff(E, NU, RHO), backend="numpy")
    gaps = []
    for s in (1e-4, 1e-6):
        u = s * np.random.default_rng(1).standard_normal(mesh.n_coordinates)
        f0, K0 = svk.force_and_tangent(u=u)
        f1, K1 = nh.force_and_tangent(u=u)
        gaps.append(max(np.abs(f1 - f0).max() / np.abs(f0).max(), abs(K1 - K0).max() / abs(K0).max()))
    assert gaps[1] < 1e-3 and gaps[1] < 0.02 * gaps[0]


def test_hyperelastic_kelvin_voigt():
    kern = MeshKernels(small_mesh("FNMC-AS"), neo_hookean())
    check_kelvin_voigt(kern, deformed(kern.mesh, 3e-4))


def test_inverted_assumed_strain_is_named():
    """Directors squeezed to a few per cent of the thickness and tilted node by node: det F > 0 at
    every point, but the tied E*_zz and the projected shear give det(I + 2 E*) <= 0."""
    kern = MeshKernels(small_mesh("SNQ-AS"), neo_hookean())
    vec = kern.mesh.q0.reshape(-1, 3)
    dirs = np.flatnonzero(np.all(vec == [0, 0, 1], axis=1))
    rng = np.random.default_rng(0)
    u = np.zeros_like(vec)
    u[dirs] = np.c_[0.5 * rng.standard_normal((len(dirs), 2)), rng.uniform(0.02, 0.1, len(dirs)) - 1]
    u = u.ravel()
    assert np.all(np.linalg.det(kern.deformation_gradient(u=u)) > 0)
    for call in (kern.elastic_force, kern.strain_energy, kern.tangent_stiffness):
        with pytest.raises(MaterialInversionError, match=r"det C\* .* SNQ-AS element \d+, quadrature point \d+"):
            call(u=u)


def test_crushed_thickness_names_the_element():
    kern = MeshKernels(small_mesh("FNMC-AS"), neo_hookean())
    q = transform_coordinates(kern.mesh, kern.mesh.q0, lambda X: X * [1, 1, -0.5],
                              lambda X: np.broadcast_to(np.diag([1, 1, -0.5]), (len(X), 3, 3)))
    with pytest.raises(ElementInversionError, match=r"FNMC-AS element \d+ inverted"):
        kern.elastic_force(q)


def test_laws_s_equals_c_e_take_the_compiled_pass():
    """Constant laws and laminates (one C per point) compiled, strain-dependent laws on numpy."""
    pytest.importorskip("numba")
    mesh = small_mesh("FNMC-AS")
    assert MeshKernels(mesh, PlaneStressCorrectedSVK(E, NU, RHO))._compiled_force()
    assert MeshKernels(mesh, Laminate([Ply(T, 0.0, ISO)]), backend="compiled")._compiled_force()
    assert not MeshKernels(mesh, neo_hookean(), backend="compiled")._compiled_force()


@pytest.mark.parametrize("name", NAMES)
def test_compiled_laminate_equals_the_numpy_path(name):
    """The compiled assumed-strain passes with one ply tangent per point (C = Ct[ci[e, q]], its factors
    in the tangent's Gram rows) against numpy to 1e-12 on a curved panel at a finite state: force,
    energy, tangent, Kelvin-Voigt force and jacobian (exact and with rate_tol)."""
    pytest.importorskip("numba")
    mesh = small_mesh(name, reference=cylindrical_panel(0.3))
    lam = Laminate(ANGLE_PLY.plies, direction=(1, 1, 0))
    fast, ref = MeshKernels(mesh, lam), MeshKernels(mesh, lam, backend="numpy")
    assert fast._compiled_force() and not ref._compiled_force()
    rng = np.random.default_rng(4)
    u, v = 1e-3 * rng.standard_normal(fast.n), rng.standard_normal(fast.n)

    def close(a, b):
        a, b = (x.toarray() if hasattr(x, "toarray") else np.asarray(x) for x in (a, b))
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()

    close(fast.elastic_force(u=u), ref.elastic_force(u=u))
    assert fast.strain_energy(u=u) == pytest.approx(ref.strain_energy(u=u), rel=1e-12)
    close(fast.force_and_tangent(u=u)[1], ref.force_and_tangent(u=u)[1])
    close(fast.viscoelastic_force(u=u, v=v, eta=1e-3), ref.viscoelastic_force(u=u, v=v, eta=1e-3))
    for tol in (0.0, 1e-3):
        close(fast.viscoelastic_jacobian(u=u, v=v, eta=1e-3, a=1e-3, b=0.9, rate_tol=tol),
              ref.viscoelastic_jacobian(u=u, v=v, eta=1e-3, a=1e-3, b=0.9, rate_tol=tol))
