"""Newton solution of static equilibrium with the mesh kernels alone (no Exudyn).

Solves Q_s(q) + f = 0 on the free coordinates, with prescribed values on the
fixed ones; the reference solution that Exudyn's SolveStatic is checked against.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from exudyn_ancf_tri.kernels.diagnostics import free_motions, rigid_body_motions, unsupported_message
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels


def check_supported(mesh, fixed, q=None) -> None:
    """Raise ValueError naming the rigid-body motions that the ``fixed`` coordinates leave free
    (the stiffness is singular then: no unique static solution)."""
    V, c, L = rigid_body_motions(mesh, q)
    modes = free_motions(V[np.asarray(fixed, int)])
    if modes.shape[1]:
        raise ValueError(unsupported_message("the mesh with these fixed coordinates", modes, c, L))


def solve_static(kernels: MeshKernels, q_start, fixed, load=None, *, tol: float = 1e-10,
                 max_iterations: int = 50, load_steps: int = 1) -> tuple[np.ndarray, int]:
    """Equilibrium q (n,) by Newton's method with the analytic tangent.

    q_start: (n,) initial guess; fixed coordinates keep their values from it.
    fixed:   indices of prescribed coordinates.
    load:    (n,) external generalized force (e.g. ``kernels.body_force(g)``), optional.
    tol:     on the free residual norm, relative to the load (or first residual) norm; Newton
             also stops when its correction falls to round-off (the residual's floor).
    load_steps: apply the load in this many equal increments.
    Returns (q, total Newton iterations). Raises RuntimeError if it does not converge.
    """
    q = np.array(q_start, float)
    n = kernels.n
    check_supported(kernels.mesh, fixed, q)
    free = np.setdiff1d(np.arange(n), np.asarray(fixed, int))
    f = np.zeros(n) if load is None else np.asarray(load, float)
    its = 0
    for step in range(1, load_steps + 1):
        fs = f * step / load_steps
        r0 = None
        for _ in range(max_iterations):
            Q, K = kernels.force_and_tangent(q)
            res = (Q + fs)[free]
            r0 = r0 or max(np.linalg.norm(fs[free]), np.linalg.norm(res), 1e-300)
            if np.linalg.norm(res) <= tol * r0:
                break
            dq = spla.spsolve(K[free][:, free].tocsc(), res)
            q[free] += dq
            its += 1
            if np.linalg.norm(dq) <= 1e-13 * max(1.0, np.linalg.norm(q[free])):
                break                                  # correction at round-off: residual floor reached
        else:
            raise RuntimeError(f"Newton did not converge in {max_iterations} iterations "
                               f"(load step {step}/{load_steps}, residual {np.linalg.norm(res):.3e})")
    return q, its


def solve_linear(kernels: MeshKernels, fixed, load, q_ref=None) -> np.ndarray:
    """Linear static displacement u (n,) of K(q_ref) u = f on the free coordinates.

    kernels: any object with ``tangent_stiffness(q)`` and ``mesh`` (the plain kernels or a
             remedy built on them); q_ref: the state of the tangent, default the reference q0.
    fixed:   indices of coordinates held at u = 0; load: (n,) generalized force [N].
    The sparse LU uses the fill-reducing MMD ordering of A^T + A, no pivoting and the
    symmetric mode (SuperLU's default COLAMD with partial pivoting was 10x slower on shell
    meshes of ~20 k coordinates, once 490 s).
    """
    q_ref = kernels.mesh.q0 if q_ref is None else np.asarray(q_ref, float)
    K = kernels.tangent_stiffness(q_ref)
    n = K.shape[0]
    check_supported(kernels.mesh, fixed, q_ref)
    free = np.setdiff1d(np.arange(n), np.asarray(fixed, int))
    f = np.asarray(load, float)
    lu = spla.splu(K[free][:, free].tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    u = np.zeros(n)
    u[free] = lu.solve(f[free])
    return u
