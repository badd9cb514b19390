"""Selective reduced integration of the transverse shear energy (MeshKernels(shear_rule=...)):
an exact split, the same invariants as the full rule, and its measured effect and limit."""
import numpy as np
import pytest

from exudyn_ancf_tri import (MeshKernels, PlaneStressCorrectedSVK, SaintVenantKirchhoff, plate,
                             transform_coordinates)
from exudyn_ancf_tri.core.materials.svk import VoigtPart
from exudyn_ancf_tri import patch_mesh, triangle_prism_rule
from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues, patch_test
from tests.conftest import PLATE_91, affine_map, large_deformation, rotation

ONE_POINT = triangle_prism_rule(1, 2)


def _state(mesh):
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    return q + 1e-6 * np.random.default_rng(3).standard_normal(q.shape)


@pytest.mark.parametrize("law", [SaintVenantKirchhoff(2.1e9, 0.3, 7860), PlaneStressCorrectedSVK(2.1e9, 0.3, 7860)])
@pytest.mark.parametrize("name", ["TNL", "FNMC"])
def test_split_on_the_same_rule_is_the_whole_law(name, law):
    mesh = plate(name, **PLATE_91, nm=1)
    whole = MeshKernels(mesh, law)
    split = MeshKernels(mesh, law, shear_rule=whole.rule)
    q = _state(mesh)
    Q, K = whole.force_and_tangent(q)
    Qs, Ks = split.force_and_tangent(q)
    assert split.strain_energy(q) == pytest.approx(whole.strain_energy(q), rel=1e-12)
    np.testing.assert_allclose(Qs, Q, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_allclose(split.elastic_force(q), Q, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_allclose((Ks - K).toarray(), 0, atol=1e-12 * abs(K).max())


def test_reduced_shear_rule_keeps_the_invariants(steel):
    """TNL with a 1-point shear rule: -dU/dq = Q, -dQ/dq = K (symmetric), rigid motion free of
    force, constant-strain patch passed, 6 zero modes free-free and none once supported."""
    mesh = plate("TNL", **PLATE_91, nm=1)
    kern = MeshKernels(mesh, steel, shear_rule=ONE_POINT)
    q = _state(mesh)
    Q, K = kern.force_and_tangent(q)
    rng = np.random.default_rng(0)
    d = rng.standard_normal(q.shape)
    h = 1e-8
    dU = (kern.strain_energy(q + h * d) - kern.strain_energy(q - h * d)) / (2 * h)
    assert -Q @ d == pytest.approx(dU, rel=1e-6)
    dQ = (kern.elastic_force(q + h * d) - kern.elastic_force(q - h * d)) / (2 * h)
    np.testing.assert_allclose(K @ d, -dQ, atol=1e-6 * np.abs(dQ).max())
    np.testing.assert_allclose(K.toarray(), K.toarray().T, atol=1e-10 * abs(K).max())
    turned = transform_coordinates(mesh, mesh.q0, *affine_map(rotation([1, -2, 0.5], 2.3), [0.4, -1, 2]))
    assert np.abs(kern.elastic_force(turned)).max() < 1e-10 * np.abs(Q).max()
    patch = patch_mesh("TNL", PLATE_91["length"], PLATE_91["width"], PLATE_91["thickness"])
    pk = MeshKernels(patch, steel, shear_rule=ONE_POINT)
    assert patch_test(pk)["strain_error"] < 1e-12
    assert count_zero_modes(generalized_eigenvalues(pk)) == 6
    supports = patch.minimal_supports([0, 0, 0], [0, PLATE_91["width"], 0])
    assert count_zero_modes(generalized_eigenvalues(pk, supports)) == 0


def test_one_point_shear_rule_gives_tn2_spurious_modes(steel):
    """Why the option is not for TN1/TN2: with a 1-point shear rule the free-free patch has more
    than the 6 rigid-body modes (measured 13)."""
    patch = patch_mesh("TN2", PLATE_91["length"], PLATE_91["width"], PLATE_91["thickness"])
    assert count_zero_modes(generalized_eigenvalues(MeshKernels(patch, steel, shear_rule=ONE_POINT))) > 6


def test_only_decoupled_constant_laws_split():
    class Coupled(SaintVenantKirchhoff):
        def tangent_voigt(self, strain=None):
            C = super().tangent_voigt()
            C[0, 3] = C[3, 0] = 1.0
            return C
    with pytest.raises(ValueError, match="couples the components"):
        VoigtPart(Coupled(1e6, 0.3, 1.0), (0, 0, 0, 1, 1, 0))

    class Nonlinear(SaintVenantKirchhoff):
        def tangent_voigt(self, strain=None):
            return np.broadcast_to(super().tangent_voigt(), (2, 6, 6))
    with pytest.raises(ValueError, match="strain-dependent tangent"):
        VoigtPart(Nonlinear(1e6, 0.3, 1.0), (0, 0, 0, 1, 1, 0))
