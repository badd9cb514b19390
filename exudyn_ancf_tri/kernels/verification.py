"""Patch test and modal checks (Sec. 9.2), shared by the tests and the validation study.

* :func:`homogeneous_state`: a constant deformation gradient with traction-free faces
  (S_xz = S_yz = S_zz = 0), rotated: an exact equilibrium state of the nonlinear SVK plate.
* :func:`patch_test`: impose it on the boundary nodes, solve the interior by Newton,
  report the errors against the exact linear field and the constant strain.
* :func:`generalized_eigenvalues`: K phi = lambda M phi at the reference, optionally with
  supports removed, and :func:`count_zero_modes`.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.kernels.kinematics import green_lagrange
from exudyn_ancf_tri.meshes.mesh import Mesh
from exudyn_ancf_tri.meshes.reference_surfaces import transform_coordinates


def rotation_matrix(axis, angle: float) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def homogeneous_state(material, in_plane=((1.05, 0.03), (-0.02, 0.97)), rotation=None):
    """(F (3, 3), E (3, 3)): in-plane block ``in_plane``, F_zz from S_zz = 0, then ``rotation``."""
    lam, mu = material.lame
    Fp = np.asarray(in_plane, float)
    Ep = 0.5 * (Fp.T @ Fp - np.eye(2))
    Ezz = -lam * np.trace(Ep) / (lam + 2 * mu)
    F = np.zeros((3, 3))
    F[:2, :2], F[2, 2] = Fp, np.sqrt(1 + 2 * Ezz)
    E = np.zeros((3, 3))
    E[:2, :2], E[2, 2] = Ep, Ezz
    R = rotation_matrix([1, 1, 0.2], 0.8) if rotation is None else np.asarray(rotation)
    return R @ F, E


def boundary_coordinates(mesh: Mesh, atol: float = 1e-12) -> np.ndarray:
    """All coordinates of the nodes on the outer rectangle of the straight mesh."""
    x, y = mesh.straight[:, 0], mesh.straight[:, 1]
    lo, hi = mesh.straight.min(0), mesh.straight.max(0)
    on = (np.abs(x - lo[0]) < atol) | (np.abs(x - hi[0]) < atol) | (np.abs(y - lo[1]) < atol) | (np.abs(y - hi[1]) < atol)
    return np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in np.flatnonzero(on)])


def patch_test(kernels: MeshKernels, F=None, seed: int = 0) -> dict:
    """Constant-strain patch test; returns the exact-state residual, the Newton
    solution's coordinate error and its strain error (all maxima, absolute)."""
    from exudyn_ancf_tri.kernels.statics import solve_static
    mesh = kernels.mesh
    Fh, Ec = homogeneous_state(kernels.material) if F is None else (F, green_lagrange(F))
    affine = (lambda X: X @ Fh.T + [0.01, 0.02, -0.03], lambda X: np.broadcast_to(Fh, (len(X), 3, 3)))
    q_exact = transform_coordinates(mesh, mesh.q0, *affine)
    fixed = boundary_coordinates(mesh)
    free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
    residual = np.abs(kernels.elastic_force(q_exact)[free]).max()
    q_start = q_exact.copy()
    q_start[free] += 1e-4 * np.random.default_rng(seed).standard_normal(free.size)
    q, iterations = solve_static(kernels, q_start, fixed)
    E = green_lagrange(kernels.deformation_gradient(q))
    return dict(free_coordinates=int(free.size), residual=float(residual), iterations=iterations,
                coordinate_error=float(np.abs(q[free] - q_exact[free]).max()),
                strain_error=float(np.abs(E - Ec).max()), strain=Ec)


def generalized_eigenvalues(kernels: MeshKernels, fixed=()) -> np.ndarray:
    """Eigenvalues omega^2 [rad^2/s^2] of K phi = omega^2 M phi at the reference (dense)."""
    keep = np.setdiff1d(np.arange(kernels.n), np.asarray(fixed, int))
    M = kernels.mass_matrix().toarray()[np.ix_(keep, keep)]
    K = kernels.tangent_stiffness(kernels.mesh.q0).toarray()[np.ix_(keep, keep)]
    return sla.eigh(0.5 * (K + K.T), M, eigvals_only=True)


def count_zero_modes(eigenvalues, threshold_hz: float = 1.0) -> int:
    """Modes below ``threshold_hz`` (a mechanism for a structure whose elastic modes are far above)."""
    return int(np.sum(np.abs(eigenvalues) < (2 * np.pi * threshold_hz) ** 2))
