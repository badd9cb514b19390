"""Invariants of the assumed-strain kernels (exudyn_ancf_tri.assumed_strain) on the Sec. 9.2 patch
mesh, and their gain on the obstacle course's quick hemisphere."""
import sys
from pathlib import Path

import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff
from exudyn_ancf_tri.assumed_strain import AssumedStrainKernels, remedy_kernels
from exudyn_ancf_tri.mesh import patch_mesh, transform_coordinates
from exudyn_ancf_tri.verification import count_zero_modes, generalized_eigenvalues, patch_test, rotation_matrix

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
def test_no_option_is_the_plain_element(element):
    mesh = patch_mesh(element, 0.1, 0.1, 0.01)
    u = 1e-3 * np.random.default_rng(0).standard_normal(mesh.n_coordinates)
    f0 = MeshKernels(mesh, MAT, backend="numpy").elastic_force(u=u)
    assert np.abs(AssumedStrainKernels(mesh, MAT).elastic_force(u=u) - f0).max() <= 1e-12 * np.abs(f0).max()


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz", "ansz-am1"])
def test_invariants(element, remedy):
    mesh = patch_mesh(element, 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, remedy)
    # zero-energy modes: 6 rigid modes free-free, none with the minimal supports
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    # a finite rigid motion gives zero force
    rng = np.random.default_rng(1)
    u = 1e-3 * rng.standard_normal(mesh.n_coordinates)
    R = rotation_matrix([1, 2, 3], 0.7)
    qr = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T + [0.1, 0.2, 0.3],
                               lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    assert np.abs(kern.elastic_force(qr)).max() < 1e-10 * np.abs(kern.elastic_force(mesh.q0 + u)).max()
    # tangent = central differences of the force; force = -dU/dq
    q = mesh.q0 + u
    Q, K = kern.force_and_tangent(q)
    d, eps = rng.standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    dU = (kern.strain_energy(q + eps * d) - kern.strain_energy(q - eps * d)) / (2 * eps)
    assert Q @ d == pytest.approx(-dU, rel=1e-6)
    # constant-strain patch test
    assert patch_test(kern)["strain_error"] < 1e-10


def test_thickness_tying_unlocks_the_quick_hemisphere():
    """FNMC, 4 x 4 (128 triangles): plain 0.079 of 0.094, with E_zz tied at the corners 0.815."""
    import obstacle_course as oc
    r = oc.run_case(dict(benchmark="hemisphere", law="corrected", element="FNMC", n=4, remedy="ansz"))
    assert r["ratio"] == pytest.approx(0.815, rel=0.02)
