"""SVK law and its use by the kernels: uniaxial stretch of one element against the analytic stress."""
import numpy as np
import pytest

from exudyn_ancf_tri import Mesh, MeshKernels, SaintVenantKirchhoff, transform_coordinates
from exudyn_ancf_tri.core.materials.voigt import to_voigt
from tests.conftest import affine_map


def one_element(name, W=0.01):
    from exudyn_ancf_tri import element
    if element(name).cell == "quad":
        return Mesh.from_arrays([[0, 0], [0.1, 0], [0.1, 0.06], [0, 0.06]], [[0, 1, 2, 3]], name, W)
    return Mesh.from_arrays([[0, 0], [0.1, 0], [0.03, 0.08]], [[0, 1, 2]], name, W)


@pytest.mark.parametrize("stretch", [1.2, 0.8])
def test_uniaxial_stretch_matches_analytic_svk(element_name, steel, stretch):
    """F = diag(l, lt, lt) with lt chosen for zero lateral stress: S_xx = E * E_xx exactly."""
    mesh = one_element(element_name)
    kern = MeshKernels(mesh, steel)
    Exx = 0.5 * (stretch**2 - 1)
    lt = np.sqrt(1 - 2 * steel.poisson_ratio * Exx)     # SVK is linear in E: E_yy = -nu E_xx
    F = np.diag([stretch, lt, lt])
    q = transform_coordinates(mesh, mesh.q0, *affine_map(F, [0, 0, 0]))
    S = kern.material.stress(0.5 * (np.einsum("eqki,eqkj->eqij", *(2 * [kern.deformation_gradient(q)])) - np.eye(3)))
    expected = np.zeros((3, 3))
    expected[0, 0] = steel.youngs_modulus * Exx
    np.testing.assert_allclose(S, np.broadcast_to(expected, S.shape), atol=1e-9 * abs(expected[0, 0]))
    # generalized force by virtual work of a uniform virtual stretch dF = e_x e_x^T:
    # Q . dq = -int P : dF dV = -V F_xx S_xx
    dq = transform_coordinates(mesh, mesh.q0, *affine_map(np.diag([1.0, 0, 0]), [0, 0, 0]))
    V = kern.dV.sum()
    assert kern.elastic_force(q) @ dq == pytest.approx(-V * stretch * expected[0, 0], rel=1e-10)
    # strain energy = V psi
    assert kern.strain_energy(q) == pytest.approx(V * 0.5 * steel.youngs_modulus * Exx**2, rel=1e-10)


def test_svk_tangent_is_stress_derivative(steel):
    rng = np.random.default_rng(2)
    E = rng.standard_normal((3, 3)) * 0.1
    E = 0.5 * (E + E.T)
    dE = rng.standard_normal((3, 3))
    dE = 0.5 * (dE + dE.T)
    h = 1e-6
    dS = (steel.stress(E + h * dE) - steel.stress(E - h * dE)) / (2 * h)
    dE_voigt = to_voigt(dE) * np.array([1, 1, 1, 2, 2, 2])    # engineering shears
    np.testing.assert_allclose(to_voigt(dS), steel.tangent_voigt() @ dE_voigt, rtol=1e-8)
    dpsi = (steel.energy_density(E + h * dE) - steel.energy_density(E - h * dE)) / (2 * h)
    assert dpsi == pytest.approx(np.sum(steel.stress(E) * dE), rel=1e-8)


@pytest.mark.parametrize("kwargs, message", [
    (dict(youngs_modulus=0.0, poisson_ratio=0.3, density=1.0), "youngs_modulus must be positive"),
    (dict(youngs_modulus=-1.0, poisson_ratio=0.3, density=1.0), "youngs_modulus must be positive"),
    (dict(youngs_modulus=1.0, poisson_ratio=0.3, density=0.0), "density must be positive"),
    (dict(youngs_modulus=1.0, poisson_ratio=0.5, density=1.0), r"poisson_ratio must lie in \(-1, 0.5\)"),
    (dict(youngs_modulus=1.0, poisson_ratio=-1.0, density=1.0), r"poisson_ratio must lie in \(-1, 0.5\)"),
    (dict(youngs_modulus=np.nan, poisson_ratio=0.3, density=1.0), "youngs_modulus"),
])
def test_bad_material_parameters(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SaintVenantKirchhoff(**kwargs)


def test_kernel_accepts_a_strain_dependent_tangent(steel):
    """The kernel's generic path (one 6 x 6 tangent per point) gives the same tangent."""
    from exudyn_ancf_tri import plate
    from tests.conftest import large_deformation

    class PerPoint(SaintVenantKirchhoff):
        def tangent_voigt(self, strain=None):
            return np.broadcast_to(super().tangent_voigt(), np.shape(strain)[:-2] + (6, 6))

    mesh = plate("TN2", 0.1, 0.1, 0.01, nm=1)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    K_const = MeshKernels(mesh, steel).tangent_stiffness(q)
    per_point = PerPoint(steel.youngs_modulus, steel.poisson_ratio, steel.density)
    K_point = MeshKernels(mesh, per_point).tangent_stiffness(q)
    np.testing.assert_allclose(K_point.toarray(), K_const.toarray(), rtol=1e-12, atol=1e-9 * abs(K_const).max())


def test_plane_stress_corrected_law_is_consistent():
    """The locking remedy: tangent = dS/dE, S = dpsi/dE, and the kernel's FD checks hold."""
    from exudyn_ancf_tri import PlaneStressCorrectedSVK, plate
    from tests.conftest import large_deformation
    law = PlaneStressCorrectedSVK(2.1e9, 0.3, 7860)
    rng = np.random.default_rng(5)
    E = rng.standard_normal((3, 3)) * 0.05
    E = 0.5 * (E + E.T)
    dE = rng.standard_normal((3, 3))
    dE = 0.5 * (dE + dE.T)
    h = 1e-6
    dS = (law.stress(E + h * dE) - law.stress(E - h * dE)) / (2 * h)
    np.testing.assert_allclose(to_voigt(dS), law.tangent_voigt() @ (to_voigt(dE) * [1, 1, 1, 2, 2, 2]), rtol=1e-8)
    dpsi = (law.energy_density(E + h * dE) - law.energy_density(E - h * dE)) / (2 * h)
    assert dpsi == pytest.approx(np.sum(law.stress(E) * dE), rel=1e-8)
    # uniaxial in-plane stress state of a plate: S_xx = E/(1-nu^2) E_xx when E_yy = E_zz = 0
    Exx = np.zeros((3, 3)); Exx[0, 0] = 1e-3
    assert law.stress(Exx)[0, 0] == pytest.approx(2.1e9 / (1 - 0.09) * 1e-3)
    assert law.stress(Exx)[2, 2] == 0.0
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    kern = MeshKernels(mesh, law)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    Q, K = kern.force_and_tangent(q)
    d = rng.standard_normal(q.shape)
    dQ = (kern.elastic_force(q + 1e-9 * d) - kern.elastic_force(q - 1e-9 * d)) / 2e-9
    np.testing.assert_allclose(K @ d, -dQ, atol=1e-6 * np.abs(dQ).max())


@pytest.mark.parametrize("name", ["FNMC", "TN2", "SNQ"])
def test_plane_stress_correction_follows_the_shell_normal(name):
    """The corrected law acts in the local shell frame: the same plate, reference and
    deformation rotated out of the xy plane together, stores the same energy (a law
    applied in the global frame would put its 'thickness' axis in the shell's plane)."""
    import dataclasses
    from exudyn_ancf_tri import PlaneStressCorrectedSVK, plate
    from tests.conftest import large_deformation, rotation
    law = PlaneStressCorrectedSVK(2.1e9, 0.3, 7860)
    mesh = plate(name, 0.1, 0.1, 0.01, nm=1)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    Q = rotation([1.0, -2.0, 0.5], 1.1)
    turn = affine_map(Q, [0.3, 0.0, -0.2])
    turned = dataclasses.replace(mesh, q0=transform_coordinates(mesh, mesh.q0, *turn))
    U = MeshKernels(mesh, law).strain_energy(q)
    U_turned = MeshKernels(turned, law).strain_energy(transform_coordinates(mesh, q, *turn))
    assert U > 0
    assert U_turned == pytest.approx(U, rel=1e-10)


@pytest.mark.parametrize("name", ["FNMC", "TNL", "RECT"])
def test_plane_stress_correction_on_a_plate_meshed_out_of_the_xy_plane(name):
    """A plate given in 3D (Mesh.from_arrays with points in a tilted plane: straight = reference,
    J0 = I, as for a fold read with faceted=True) is the same plate as in the xy plane: the
    corrected law takes the element's own normal as its thickness axis, so the deformed
    states rotated together store the same energy (before the fix the law used global z)."""
    from exudyn_ancf_tri import Mesh, PlaneStressCorrectedSVK, plate
    from tests.conftest import large_deformation, rotation
    law = PlaneStressCorrectedSVK(2.1e9, 0.3, 7860)
    flat = plate(name, 0.1, 0.1, 0.01, nm=1)
    Q = rotation([1.0, -2.0, 0.5], 1.1)
    cells = flat.connectivity[:, :flat.element.n_corners()]
    tilted = Mesh.from_arrays(flat.straight[:flat.n_corner_nodes] @ Q.T, cells, name, 0.01)
    q = transform_coordinates(flat, flat.q0, *large_deformation(0.1))
    U = MeshKernels(flat, law).strain_energy(q)
    # the tilted mesh's coordinates: the flat state turned, gradients w.r.t. the tilted straight axes
    phi, dphi = large_deformation(0.1)
    turned = transform_coordinates(tilted, tilted.q0, lambda X: phi(X @ Q) @ Q.T,
                                   lambda X: Q @ dphi(X @ Q) @ Q.T)
    assert U > 0
    assert MeshKernels(tilted, law).strain_energy(turned) == pytest.approx(U, rel=1e-10)
