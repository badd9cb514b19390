"""Patch test (Sec. 9.2) on an irregular 10-triangle mesh, and free / supported modal analysis."""
import numpy as np

from exudyn_ancf_tri import MeshKernels, patch_mesh as _patch_mesh, patch_triangulation, transform_coordinates
from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues, patch_test
from tests.conftest import PLATE_91, affine_map

L, H, W = PLATE_91["length"], PLATE_91["width"], PLATE_91["thickness"]


def patch_mesh(name):
    return _patch_mesh(name, L, H, W)


def test_patch_mesh_is_irregular():
    pts, tris = patch_triangulation(L, H)
    assert tris.shape == (10, 3) and len(pts) == 9
    v = pts[tris]
    areas = 0.5 * np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2]
    assert np.all(areas > 0) and len(np.unique(np.round(areas / areas.max(), 6))) >= 8


def test_constant_strain_patch(element_name, steel):
    """A linear displacement field imposed on the boundary gives the constant strain inside."""
    kern = MeshKernels(patch_mesh(element_name), steel)
    r = patch_test(kern)
    assert r["free_coordinates"] > 0
    # the exact state is in equilibrium: free residual at round-off of the element forces
    stretch = transform_coordinates(kern.mesh, kern.mesh.q0, *affine_map(np.diag([1.01, 1, 1]), [0, 0, 0]))
    assert r["residual"] < 1e-9 * np.abs(kern.elastic_force(stretch)).max()
    # Newton from a disturbed interior recovers it, and the strain is constant everywhere
    assert r["coordinate_error"] < 1e-12
    assert r["strain_error"] < 1e-12
    assert np.abs(r["strain"]).max() > 0.02


def test_free_free_modes_six_rigid(element_name, steel):
    kern = MeshKernels(patch_mesh(element_name), steel)
    lam = generalized_eigenvalues(kern)
    assert count_zero_modes(lam) == 6           # below 1 Hz: mechanisms
    assert lam[6] > (2 * np.pi * 100) ** 2      # first elastic mode far above (it is kHz)


def test_minimal_supports_remove_all_zero_modes(element_name, steel):
    mesh = patch_mesh(element_name)
    lam = generalized_eigenvalues(MeshKernels(mesh, steel), mesh.minimal_supports([0, 0, 0], [0, H, 0]))
    assert count_zero_modes(lam) == 0
    assert lam.min() > (2 * np.pi * 10) ** 2    # lowest: plate bending about the support line, about 60 Hz
