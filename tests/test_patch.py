"""Patch test (Sec. 9.2) on an irregular 10-triangle mesh, and free / supported modal analysis."""
import numpy as np
import pytest
import scipy.linalg as sla

from exudyn_ancf_tri import Mesh, MeshKernels, patch_triangulation, tensor_quad_grid, transform_coordinates
from exudyn_ancf_tri.statics import solve_static
from tests.conftest import PLATE_91, affine_map, rotation

L, H, W = PLATE_91["length"], PLATE_91["width"], PLATE_91["thickness"]


def patch_mesh(name):
    from exudyn_ancf_tri import element
    if element(name).cell == "quad":    # the rectangle: an uneven 3 x 3 grid (parallelograms only)
        pts, cells = tensor_quad_grid([0, 0.3 * L, 0.65 * L, L], [0, 0.4 * H, 0.7 * H, H])
    else:
        pts, cells = patch_triangulation(L, H)
    return Mesh.from_arrays(pts, cells, name, W)


def constant_strain_state(material):
    """Homogeneous F with traction-free faces z = +-W/2 (S_xz = S_yz = S_zz = 0), rotated:
    an exact equilibrium state of the nonlinear SVK plate."""
    lam, mu = material.lame
    Fp = np.array([[1.05, 0.03], [-0.02, 0.97]])
    Ep = 0.5 * (Fp.T @ Fp - np.eye(2))
    Ezz = -lam * np.trace(Ep) / (lam + 2 * mu)
    F = np.zeros((3, 3))
    F[:2, :2] = Fp
    F[2, 2] = np.sqrt(1 + 2 * Ezz)
    E = np.zeros((3, 3))
    E[:2, :2], E[2, 2] = Ep, Ezz
    return rotation([1, 1, 0.2], 0.8) @ F, E


def boundary_coordinates(mesh):
    x, y = mesh.straight[:, 0], mesh.straight[:, 1]
    on_edge = np.isclose(x, 0) | np.isclose(x, L) | np.isclose(y, 0) | np.isclose(y, H)
    return np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)]
                           for k in np.flatnonzero(on_edge)])


def test_patch_mesh_is_irregular():
    pts, tris = patch_triangulation(L, H)
    assert tris.shape == (10, 3) and len(pts) == 9
    v = pts[tris]
    areas = 0.5 * np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2]
    assert np.all(areas > 0) and len(np.unique(np.round(areas / areas.max(), 6))) >= 8


def test_constant_strain_patch(element_name, steel):
    """A linear displacement field imposed on the boundary gives the constant strain inside."""
    mesh = patch_mesh(element_name)
    kern = MeshKernels(mesh, steel)
    F, E_const = constant_strain_state(steel)
    q_exact = transform_coordinates(mesh, mesh.q0, *affine_map(F, [0.01, 0.02, -0.03]))
    fixed = boundary_coordinates(mesh)
    free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
    assert free.size > 0
    # the exact state is in equilibrium: free residual at round-off of the element forces
    Q = kern.elastic_force(q_exact)
    scale = np.abs(kern.elastic_force(transform_coordinates(mesh, mesh.q0, *affine_map(np.diag([1.01, 1, 1]), [0, 0, 0])))).max()
    assert np.abs(Q[free]).max() < 1e-9 * scale
    # Newton from a disturbed interior recovers it
    q_start = q_exact.copy()
    q_start[free] += 1e-4 * np.random.default_rng(0).standard_normal(free.size)
    q, its = solve_static(kern, q_start, fixed)
    np.testing.assert_allclose(q[free], q_exact[free], atol=1e-12)
    Fq = kern.deformation_gradient(q)
    E = 0.5 * (np.einsum("eqki,eqkj->eqij", Fq, Fq) - np.eye(3))
    np.testing.assert_allclose(E, np.broadcast_to(E_const, E.shape), atol=1e-12)


def generalized_eigenvalues(kern, fixed=()):
    keep = np.setdiff1d(np.arange(kern.n), fixed)
    M = kern.mass_matrix().toarray()[np.ix_(keep, keep)]
    K = kern.tangent_stiffness(kern.mesh.q0).toarray()[np.ix_(keep, keep)]
    return sla.eigh(0.5 * (K + K.T), M, eigvals_only=True)


ZERO = (2 * np.pi * 1.0) ** 2     # a mode below 1 Hz in this 10 cm plate is a mechanism


def test_free_free_modes_six_rigid(element_name, steel):
    kern = MeshKernels(patch_mesh(element_name), steel)
    lam = generalized_eigenvalues(kern)
    assert np.sum(np.abs(lam) < ZERO) == 6
    assert lam[6] > 1e4 * ZERO          # first elastic mode far above (it is kHz)


def test_minimal_supports_remove_all_zero_modes(element_name, steel):
    mesh = patch_mesh(element_name)
    kern = MeshKernels(mesh, steel)
    lam = generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, H, 0]))
    assert lam.min() > 100 * ZERO       # lowest: plate bending about the support line, about 60 Hz
