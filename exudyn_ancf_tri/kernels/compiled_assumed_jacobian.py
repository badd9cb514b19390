"""Compiled (numba) Kelvin-Voigt jacobian J = a K + b D of the assumed-strain kernels, one element pass.

The J of :mod:`~exudyn_ancf_tri.kernels.compiled_jacobian` with B* = M B in place of B: the map is
linear, so with F' = (a + b eta) F + a eta Fdot at the rule's and the tying points k,

    J_e = sum_(v,q) s_v R1[(a,i), (v,q)] R2[(b,j), (v,q)] + a (sum_k G_ka . S~_k G_kb) delta_ij,
    R1 = sqrt(dV_q) Lt M B(F_k),   R2 = sqrt(dV_q) Lt M B(F'_k)

(S~ = M^T dV C (E* + eta Edot*), the total stress of
:func:`~exudyn_ancf_tri.kernels.compiled_assumed_viscous.element_force`): the combined B is formed at
the points k first and mapped once, then one non-symmetric Gram product
(:func:`~exudyn_ancf_tri.kernels.compiled_jacobian.gram_full`; symmetric on an element at rest).
Elements in parallel into per-element buffers, then one serial scatter into one csr data array
(the result does not depend on the thread count). Numpy reference: ``a K + b D`` of
``AssumedStrainKernels.viscoelastic_force_and_tangents``.
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import compiled, compiled_assumed
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_assumed_viscous import element_force
from exudyn_ancf_tri.kernels.compiled_jacobian import gram_full, scatter_matrix
from exudyn_ancf_tri.kernels.compiled_passes import njit, numba, prange


@njit(fastmath={"reassoc", "contract"})
def strain_rows(Fk, Fdk, c1, c2, GT, e, Bk):
    """Bk[k] (6, 3A) = B(c1 F_k + c2 Fdot_k) = dE_v/dx of F' at every point k (Voigt, engineering
    shears), the columns after 3A left as they are (zero)."""
    nK, nA = GT.shape[1], GT.shape[3]
    for k in range(nK):
        F, Fd, g, B = Fk[k], Fdk[k], GT[e, k], Bk[k]
        for a in range(nA):
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            for i in range(3):
                f0 = c1 * F[i, 0] + c2 * Fd[i, 0]
                f1 = c1 * F[i, 1] + c2 * Fd[i, 1]
                f2 = c1 * F[i, 2] + c2 * Fd[i, 2]
                c = 3 * a + i
                B[0, c] = f0 * g0
                B[1, c] = f1 * g1
                B[2, c] = f2 * g2
                B[3, c] = f1 * g2 + f2 * g1
                B[4, c] = f0 * g2 + f2 * g0
                B[5, c] = f0 * g1 + f1 * g0


@njit(fastmath={"reassoc", "contract"})
def mapped_rows(Me, Xe, cv, cs, Bk, Bs, dV, e, Lt, off, npos, Hq, Bh):
    """Bh[(a,i), off[v] + q] = sqrt(dV_q) (Lt B*_q)_v with B*_q,v = sum_k M[v, q, k] B_k,v (+ cross
    terms X B_k,s), the map three points q and six points k at a time (as compiled_assumed's tangent).
    Work: Bs (Q + 2, 6, mp), Hq (R, mp). Returns kp, where the negative factor rows start."""
    nK, mp = Bk.shape[0], Bs.shape[2]
    nQ = Me.shape[1]
    m = Bh.shape[0]
    R, width = off.shape[0], Bh.shape[1]
    kp = off[npos] if npos < R else width
    for c in range(m):                                         # Bh's padding
        for k in range(npos * nQ, kp):
            Bh[c, k] = 0.0
        for k in range(kp + (R - npos) * nQ, width):
            Bh[c, k] = 0.0
    for v in range(6):
        for q0 in range(0, nQ, 3):
            qa, qb = min(q0 + 1, nQ - 1), min(q0 + 2, nQ - 1)  # rows past nQ: into Bs[nQ:], unused
            o0, o1, o2 = Bs[q0, v], Bs[q0 + 1, v], Bs[q0 + 2, v]
            m0, m1, m2 = Me[v, q0], Me[v, qa], Me[v, qb]
            for c in range(mp):
                o0[c] = 0.0
                o1[c] = 0.0
                o2[c] = 0.0
            for k in range(0, nK - nK % 6, 6):
                r0, r1, r2, r3, r4, r5 = Bk[k, v], Bk[k + 1, v], Bk[k + 2, v], Bk[k + 3, v], Bk[k + 4, v], Bk[k + 5, v]
                a0, a1, a2, a3, a4, a5 = m0[k], m0[k + 1], m0[k + 2], m0[k + 3], m0[k + 4], m0[k + 5]
                b0, b1, b2, b3, b4, b5 = m1[k], m1[k + 1], m1[k + 2], m1[k + 3], m1[k + 4], m1[k + 5]
                d0, d1, d2, d3, d4, d5 = m2[k], m2[k + 1], m2[k + 2], m2[k + 3], m2[k + 4], m2[k + 5]
                if (a0 == 0.0 and a1 == 0.0 and a2 == 0.0 and a3 == 0.0 and a4 == 0.0 and a5 == 0.0 and b0 == 0.0
                        and b1 == 0.0 and b2 == 0.0 and b3 == 0.0 and b4 == 0.0 and b5 == 0.0 and d0 == 0.0
                        and d1 == 0.0 and d2 == 0.0 and d3 == 0.0 and d4 == 0.0 and d5 == 0.0):
                    continue
                for c in range(mp):
                    x0, x1, x2, x3, x4, x5 = r0[c], r1[c], r2[c], r3[c], r4[c], r5[c]
                    o0[c] += a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4 + a5 * x5
                    o1[c] += b0 * x0 + b1 * x1 + b2 * x2 + b3 * x3 + b4 * x4 + b5 * x5
                    o2[c] += d0 * x0 + d1 * x1 + d2 * x2 + d3 * x3 + d4 * x4 + d5 * x5
            for k in range(nK - nK % 6, nK):
                r0, a0, b0, d0 = Bk[k, v], m0[k], m1[k], m2[k]
                for c in range(mp):
                    o0[c] += a0 * r0[c]
                    o1[c] += b0 * r0[c]
                    o2[c] += d0 * r0[c]
    for j in range(cv.shape[0]):                               # cross terms, three q at a time
        t, s = cv[j], cs[j]
        Xj = Xe[j]
        for q0 in range(0, nQ, 3):
            qa, qb = min(q0 + 1, nQ - 1), min(q0 + 2, nQ - 1)
            o0, o1, o2 = Bs[q0, t], Bs[q0 + 1, t], Bs[q0 + 2, t]
            for k in range(nK):
                a0, b0, d0 = Xj[q0, k], Xj[qa, k], Xj[qb, k]
                if a0 != 0.0 or b0 != 0.0 or d0 != 0.0:
                    r0 = Bk[k, s]
                    for c in range(mp):
                        o0[c] += a0 * r0[c]
                        o1[c] += b0 * r0[c]
                        o2[c] += d0 * r0[c]
    for q in range(nQ):
        sw = np.sqrt(dV[e, q])
        for v in range(R):
            l0, l1, l2 = sw * Lt[v, 0], sw * Lt[v, 1], sw * Lt[v, 2]
            l3, l4, l5 = sw * Lt[v, 3], sw * Lt[v, 4], sw * Lt[v, 5]
            h, bq = Hq[v], Bs[q]
            s0, s1, s2, s3, s4, s5 = bq[0], bq[1], bq[2], bq[3], bq[4], bq[5]
            for c in range(mp):
                h[c] = l0 * s0[c] + l1 * s1[c] + l2 * s2[c] + l3 * s3[c] + l4 * s4[c] + l5 * s5[c]
        for v in range(R):
            col, h = off[v] + q, Hq[v]
            for c in range(m):
                Bh[c, col] = h[c]
    return kp


@njit(fastmath={"reassoc", "contract"})
def element_assumed_jacobian(e, GT, mi, M, cv, cs, X, dV, Lt, off, npos, eta, a, b, moving, Fk, Fdk, St,
                             Bk, Bs, Hq, Bh, Bh2, Gq, SG, Ke):
    """Element e's J_e = a K_e + b D_e (3A, 3A) whole, after :func:`element_force` filled Fk, Fdk
    (K, 3, 3) and S~ St (6, K) (module docstring). Work: Bk (K, 6, mp) (zero after 3A), Bs, Hq as
    :func:`mapped_rows`, Bh, Bh2 (3A, width), Gq / SG (A, 3K rounded up to 4, zeros after 3K)."""
    nK, nA = GT.shape[1], GT.shape[3]
    Me, Xe = M[mi[e]], X[mi[e]]
    c1 = a + b * eta
    strain_rows(Fk, Fdk, 1.0, 0.0, GT, e, Bk)
    kp = mapped_rows(Me, Xe, cv, cs, Bk, Bs, dV, e, Lt, off, npos, Hq, Bh)
    if moving:
        strain_rows(Fk, Fdk, c1, a * eta, GT, e, Bk)           # the combined B, mapped once
        mapped_rows(Me, Xe, cv, cs, Bk, Bs, dV, e, Lt, off, npos, Hq, Bh2)
    else:                                                      # at rest: R2 = c1 R1
        for r in range(Bh.shape[0]):
            h, h2 = Bh[r], Bh2[r]
            for c in range(Bh.shape[1]):
                h2[c] = c1 * h[c]
    for k in range(nK):                                        # geometric rows, a S~ (dV in)
        s0, s1, s2, s3, s4, s5 = a * St[0, k], a * St[1, k], a * St[2, k], a * St[3, k], a * St[4, k], a * St[5, k]
        g = GT[e, k]
        for p in range(nA):
            h0, h1, h2 = g[0, p], g[1, p], g[2, p]
            Gq[p, k], Gq[p, nK + k], Gq[p, 2 * nK + k] = h0, h1, h2
            SG[p, k] = s0 * h0 + s5 * h1 + s4 * h2
            SG[p, nK + k] = s5 * h0 + s1 * h1 + s3 * h2
            SG[p, 2 * nK + k] = s4 * h0 + s3 * h1 + s2 * h2
    gram_full(nA, Bh, Bh2, kp, not moving, Gq, SG, Ke)


@njit(parallel=True)
def assumed_jacobian_pass(u, v, dofs, GT, F0, mi, M, cv, cs, X, dV, C, Lt, off, npos, eta, a, b, nchunk, csr_map,
                          data, nbad, first, det_first, x, xd, Fk, Fdk, Tv, Ts, St, fe, Bk, Bs, Hq, Bh, Bh2, Gq, SG,
                          Ke_all):
    """All elements (nchunk chunks) into Ke_all (E, 3A, 3A), then one serial scatter into data (nnz,)
    (overwritten). Returns the number of rule points with det F <= 0 or non-finite."""
    nE = dofs.shape[0]
    for t in prange(nchunk):
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            nbad[e], first[e], det_first[e], moving = element_force(
                e, u, v, dofs, GT, F0, mi, M, cv, cs, X, dV, C, eta, x[t], xd[t], Fk[t], Fdk[t], Tv[t], Ts[t],
                St[t], fe[t])
            element_assumed_jacobian(e, GT, mi, M, cv, cs, X, dV, Lt, off, npos, eta, a, b, moving, Fk[t], Fdk[t],
                                     St[t], Bk[t], Bs[t], Hq[t], Bh[t], Bh2[t], Gq[t], SG[t], Ke_all[e])
    for i in range(data.shape[0]):
        data[i] = 0.0
    bad = 0
    for e in range(nE):
        scatter_matrix(e, csr_map, Ke_all[e], data)
        bad += nbad[e]
    return bad


class _Buffers:
    """Work buffers of :func:`assumed_jacobian_pass` for one plan (made once)."""

    def __init__(self, kern, p):
        T, nA, nK, nQ, m = p.slots, p.nA, p.GT.shape[1], p.nQ, 3 * p.nA
        mp = -(-m // 8) * 8                                    # whole vectors (the tail stays zero in Bk)
        k3, kp = -(-3 * nK // 4) * 4, p.Mp.shape[3]            # kp: the padded map rows (element_force)
        self.work = (np.empty((T, nA, 3)), np.empty((T, nA, 3)), np.empty((T, nK, 3, 3)), np.empty((T, nK, 3, 3)),
                     np.zeros((T, 6, kp)), np.empty((T, nQ, 6)), np.empty((T, 6, kp)), np.empty((T, 3, nA)),
                     np.zeros((T, nK, 6, mp)), np.empty((T, nQ + 2, 6, mp)), np.empty((T, len(p.Lt), mp)),
                     np.empty((T, m, p.width)), np.empty((T, m, p.width)), np.zeros((T, nA, k3)), np.zeros((T, nA, k3)))
        self.Ke_all = np.empty((p.nE, m, m))
        itype = np.int32 if kern.nnz < 2**31 else np.int64
        self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(p.nE, m, m), dtype=itype)
        self.nbad, self.first, self.det = np.zeros(p.nE, np.int64), np.zeros(p.nE, np.int64), np.zeros(p.nE)


_BUFFERS = weakref.WeakKeyDictionary()                         # AssumedStrainKernels -> _Buffers


def assumed_viscoelastic_jacobian(kern, u, v, eta: float, a: float, b: float) -> sp.csr_matrix:
    """J = a K + b D csr (n, n) of an AssumedStrainKernels' Kelvin-Voigt force (K = -dQ/du, D = -dQ/dv)
    at the displacement u (n,) and coordinate velocities v (n,), eta [s], in the kernels' fixed csr
    pattern: equals a K + b D of the numpy ``kern.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)``."""
    if not np.array_equal(kern.C, kern.reference_tangent):     # cannot happen: both the law's tangent at 0
        raise TypeError("the compiled assumed-strain Kelvin-Voigt pass needs C0 = C")
    p = compiled_assumed.plan(kern)
    u = np.ascontiguousarray(u, dtype=float)
    v = np.ascontiguousarray(v, dtype=float)
    for name, arr in (("coordinate", u), ("velocity", v)):
        if arr.shape != (p.n,):
            raise ValueError(f"{name} vector must have shape ({p.n},), got {arr.shape}")
    bf = _BUFFERS.get(kern)
    if bf is None:
        bf = _BUFFERS[kern] = _Buffers(kern, p)
    data = np.empty(kern.nnz)
    threads = numba.get_num_threads()
    one = threads > 1 and p.nE * p.nQ < compiled.SERIAL_BELOW  # small meshes: one thread
    nchunk = 1 if one else min(CHUNKS_PER_THREAD * threads, p.slots)
    previous = numba.set_parallel_chunksize(1)
    if one:
        numba.set_num_threads(1)
    try:
        nbad = assumed_jacobian_pass(u, v, p.dofs, p.GT, p.F0, p.mi, p.Mp, p.cv, p.cs, p.X, p.dV, p.C, p.Lt, p.off,
                                     p.npos, float(eta), float(a), float(b), nchunk, bf.csr_map, data, bf.nbad,
                                     bf.first, bf.det, *bf.work, bf.Ke_all)
    finally:
        numba.set_parallel_chunksize(previous)
        if one:
            numba.set_num_threads(threads)
    if nbad:
        kern.state_all(None, u)                                # the numpy path's own error
        raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain Kelvin-Voigt pass found {nbad} "
                                 "inverted point(s) the numpy check did not")      # cannot happen
    indptr, indices = kern.csr_pattern[:2]
    return sp.csr_matrix((data, indices.copy(), indptr.copy()), shape=(kern.n, kern.n))
