"""Compiled (numba) Kelvin-Voigt force and tangents of the assumed-strain kernels.

The same quantities as :meth:`AssumedStrainKernels.viscoelastic_force` and
``viscoelastic_force_and_tangents`` (the numpy path stays the reference they are tested against,
to 1e-12, and the fallback where numba is missing), one pass per element over the rule's and the
tying points k = 1..K, with u the displacement and v the coordinate velocities:

    F_k = F0_k + sum_a u_a G_ka^T,  Fdot_k = sum_a v_a G_ka^T
    T_k = E_k + eta Edot_k,  Edot_k = sym(F_k^T Fdot_k)                        (Voigt, 6)
    T*_q = M T (+ cross terms X T_s)           E* + eta Edot*: the same fixed map for the rate
    S*_q = dV_q C T*_q                         C E* + eta C0 Edot* (C0 = C: the laws are SVK-type)
    S~_k = M^T S* (+ X^T),  f_a -= sum_k F_k S~_k G_ka
    Km = sum_q B*_q^T dV C B*_q,   Kv = eta sum_q B*_q^T dV C Bdot*_q,   kg = sum_k G_ka . S~_k G_kb
    K = -df/du = Km + Kv + kg I3,  D = -df/dv = eta Km

with B_k = dE_k/dx = B(F_k), Bdot_k = B(Fdot_k) (6, 3A) and B* = M B, Bdot* = M Bdot (the rate's
map is linear, so the rate terms need nothing but Fdot at the points). Km and kg are computed on
the upper block triangle (symmetric), Kv full; the scatter
(:func:`~exudyn_ancf_tri.kernels.compiled_viscous.scatter_viscous`) assembles K and D in the
kernels' fixed csr pattern. The geometry and maps are those of
:func:`~exudyn_ancf_tri.kernels.compiled_assumed.plan`; this module keeps its own work buffers.
Elements run in parallel (prange over chunks) into per-element buffers, then one serial scatter:
the result does not depend on the thread count. The force alone (:func:`assumed_viscoelastic_force`)
runs through the elastic pass's steps instead (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_rate`:
along k, the shared maps by BLAS; issue 23, 64 triangles, 1 thread: 1.4-2x -> 1.2-1.35x the elastic
force); it returns no strain energy.
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import compiled, compiled_assumed
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_assumed_rate import RateWork, rate_force
from exudyn_ancf_tri.kernels.compiled_passes import force_buffer, njit, numba, prange
from exudyn_ancf_tri.kernels.compiled_viscous import scatter_viscous


@njit(fastmath={"reassoc", "contract"})
def element_force(e, u, v, dofs, GT, F0, mi, M, cv, cs, X, dV, C, eta, x, xd, Fk, Fdk, Tv, Ts, St, fe):
    """Element e: force fe (3, A) (overwritten) of the stress S* = dV C (E* + eta Edot*); fills
    Fk, Fdk (K, 3, 3) (F and Fdot at the points) and S~ St (6, K) for the tangent. GT (E, K, 3, A),
    F0 (E, K, 3, 3), maps M[mi[e]] (6, Q, K) and cross terms (target cv, source cs, X[mi[e]] (nc, Q, K))
    as in compiled_assumed (M padded with zeros to Kp >= K, a multiple of 4); dV (E, Q); C (6, 6); eta [s].
    Work: x, xd (A, 3), Tv (6, Kp) (zeros after K), Ts (Q, 6), St (6, Kp).
    Returns (rule points with det F <= 0 or non-finite, the first such point, its det F)."""
    nK, nA = GT.shape[1], GT.shape[3]
    nQ = M.shape[2]
    moving = False                                             # v == 0 on the element: no rate terms
    for a in range(nA):
        for i in range(3):
            x[a, i] = u[dofs[e, 3 * a + i]]
            xd[a, i] = v[dofs[e, 3 * a + i]]
            moving = moving or xd[a, i] != 0.0
    nbad, first, det_first = 0, -1, 0.0
    for k in range(nK):
        g = GT[e, k]
        h00 = h01 = h02 = h10 = h11 = h12 = h20 = h21 = h22 = 0.0
        d00 = d01 = d02 = d10 = d11 = d12 = d20 = d21 = d22 = 0.0
        for a in range(nA):
            x0, x1, x2 = x[a, 0], x[a, 1], x[a, 2]
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            h00 += x0 * g0
            h01 += x0 * g1
            h02 += x0 * g2
            h10 += x1 * g0
            h11 += x1 * g1
            h12 += x1 * g2
            h20 += x2 * g0
            h21 += x2 * g1
            h22 += x2 * g2
        if moving:
            for a in range(nA):
                y0, y1, y2 = xd[a, 0], xd[a, 1], xd[a, 2]
                g0, g1, g2 = g[0, a], g[1, a], g[2, a]
                d00 += y0 * g0
                d01 += y0 * g1
                d02 += y0 * g2
                d10 += y1 * g0
                d11 += y1 * g1
                d12 += y1 * g2
                d20 += y2 * g0
                d21 += y2 * g1
                d22 += y2 * g2
        R = F0[e, k]
        f00, f01, f02 = R[0, 0] + h00, R[0, 1] + h01, R[0, 2] + h02
        f10, f11, f12 = R[1, 0] + h10, R[1, 1] + h11, R[1, 2] + h12
        f20, f21, f22 = R[2, 0] + h20, R[2, 1] + h21, R[2, 2] + h22
        f = Fk[k]
        f[0, 0], f[0, 1], f[0, 2], f[1, 0], f[1, 1], f[1, 2], f[2, 0], f[2, 1], f[2, 2] = (
            f00, f01, f02, f10, f11, f12, f20, f21, f22)
        fd = Fdk[k]
        fd[0, 0], fd[0, 1], fd[0, 2], fd[1, 0], fd[1, 1], fd[1, 2], fd[2, 0], fd[2, 1], fd[2, 2] = (
            d00, d01, d02, d10, d11, d12, d20, d21, d22)
        if k < nQ:                                             # the rule's points: inversion check
            det = (f00 * (f11 * f22 - f12 * f21) - f01 * (f10 * f22 - f12 * f20)
                   + f02 * (f10 * f21 - f11 * f20))
            if not det > 0:                                    # catches NaN too
                if first < 0:
                    first, det_first = k, det
                nbad += 1
        r00 = R[0, 0] * h00 + R[1, 0] * h10 + R[2, 0] * h20     # F0^T H
        r01 = R[0, 0] * h01 + R[1, 0] * h11 + R[2, 0] * h21
        r02 = R[0, 0] * h02 + R[1, 0] * h12 + R[2, 0] * h22
        r10 = R[0, 1] * h00 + R[1, 1] * h10 + R[2, 1] * h20
        r11 = R[0, 1] * h01 + R[1, 1] * h11 + R[2, 1] * h21
        r12 = R[0, 1] * h02 + R[1, 1] * h12 + R[2, 1] * h22
        r20 = R[0, 2] * h00 + R[1, 2] * h10 + R[2, 2] * h20
        r21 = R[0, 2] * h01 + R[1, 2] * h11 + R[2, 2] * h21
        r22 = R[0, 2] * h02 + R[1, 2] * h12 + R[2, 2] * h22
        # T = E + eta Edot (engineering shears): E = sym(F0^T H) + H^T H / 2, Edot = sym(F^T Fdot)
        Tv[0, k] = r00 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20) + eta * (f00 * d00 + f10 * d10 + f20 * d20)
        Tv[1, k] = r11 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21) + eta * (f01 * d01 + f11 * d11 + f21 * d21)
        Tv[2, k] = r22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22) + eta * (f02 * d02 + f12 * d12 + f22 * d22)
        Tv[3, k] = (r12 + r21 + (h01 * h02 + h11 * h12 + h21 * h22)
                    + eta * (f01 * d02 + f11 * d12 + f21 * d22 + f02 * d01 + f12 * d11 + f22 * d21))
        Tv[4, k] = (r02 + r20 + (h00 * h02 + h10 * h12 + h20 * h22)
                    + eta * (f00 * d02 + f10 * d12 + f20 * d22 + f02 * d00 + f12 * d10 + f22 * d20))
        Tv[5, k] = (r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)
                    + eta * (f00 * d01 + f10 * d11 + f20 * d21 + f01 * d00 + f11 * d10 + f21 * d20))
    # T* = M T (+ cross terms), S* = dV C T*, S~ = M^T S* (+ X^T); the map rows M[v, q] padded with
    # zeros to kp (a multiple of 4, Tv zero after K), four points q at a time (as compiled_assumed)
    Me, Xe = M[mi[e]], X[mi[e]]
    kp = Me.shape[2]
    for c in range(6):
        tv = Tv[c]
        for q0 in range(0, nQ, 4):
            r0, r1 = Me[c, q0], Me[c, min(q0 + 1, nQ - 1)]
            r2, r3 = Me[c, min(q0 + 2, nQ - 1)], Me[c, min(q0 + 3, nQ - 1)]
            a0 = a1 = a2 = a3 = 0.0
            for k in range(kp):
                xk = tv[k]
                a0 += r0[k] * xk
                a1 += r1[k] * xk
                a2 += r2[k] * xk
                a3 += r3[k] * xk
            Ts[q0, c] = a0                                     # rows past nQ: not kept
            if q0 + 1 < nQ:
                Ts[q0 + 1, c] = a1
            if q0 + 2 < nQ:
                Ts[q0 + 2, c] = a2
            if q0 + 3 < nQ:
                Ts[q0 + 3, c] = a3
    for j in range(cv.shape[0]):
        t, s = cv[j], cs[j]
        for q in range(nQ):
            acc = 0.0
            for k in range(nK):
                acc += Xe[j, q, k] * Tv[s, k]
            Ts[q, t] += acc
    for c in range(6):
        for k in range(kp):
            St[c, k] = 0.0
    for q in range(nQ):
        w = dV[e, q]
        t0, t1, t2, t3, t4, t5 = Ts[q, 0], Ts[q, 1], Ts[q, 2], Ts[q, 3], Ts[q, 4], Ts[q, 5]
        for c in range(6):                                     # S* = dV C T*, overwriting T*
            Ts[q, c] = w * (C[c, 0] * t0 + C[c, 1] * t1 + C[c, 2] * t2 + C[c, 3] * t3 + C[c, 4] * t4 + C[c, 5] * t5)
        for j in range(cv.shape[0]):
            st, Xq = Ts[q, cv[j]], Xe[j, q]
            s = cs[j]
            for k in range(nK):
                St[s, k] += Xq[k] * st
    for c in range(6):                                         # S~ += M^T S*, four q at a time
        sv = St[c]
        for q0 in range(0, nQ, 4):
            r0, r1 = Me[c, q0], Me[c, min(q0 + 1, nQ - 1)]
            r2, r3 = Me[c, min(q0 + 2, nQ - 1)], Me[c, min(q0 + 3, nQ - 1)]
            s0 = Ts[q0, c]
            s1 = Ts[q0 + 1, c] if q0 + 1 < nQ else 0.0
            s2 = Ts[q0 + 2, c] if q0 + 2 < nQ else 0.0
            s3 = Ts[q0 + 3, c] if q0 + 3 < nQ else 0.0
            for k in range(kp):
                sv[k] += s0 * r0[k] + s1 * r1[k] + s2 * r2[k] + s3 * r3[k]
    # f_a -= sum_k (F_k S~_k) G_ka
    for i in range(3):
        for a in range(nA):
            fe[i, a] = 0.0
    fa0, fa1, fa2 = fe[0], fe[1], fe[2]
    for k in range(nK):
        s0, s1, s2, s3, s4, s5 = St[0, k], St[1, k], St[2, k], St[3, k], St[4, k], St[5, k]
        F = Fk[k]
        p00 = F[0, 0] * s0 + F[0, 1] * s5 + F[0, 2] * s4
        p01 = F[0, 0] * s5 + F[0, 1] * s1 + F[0, 2] * s3
        p02 = F[0, 0] * s4 + F[0, 1] * s3 + F[0, 2] * s2
        p10 = F[1, 0] * s0 + F[1, 1] * s5 + F[1, 2] * s4
        p11 = F[1, 0] * s5 + F[1, 1] * s1 + F[1, 2] * s3
        p12 = F[1, 0] * s4 + F[1, 1] * s3 + F[1, 2] * s2
        p20 = F[2, 0] * s0 + F[2, 1] * s5 + F[2, 2] * s4
        p21 = F[2, 0] * s5 + F[2, 1] * s1 + F[2, 2] * s3
        p22 = F[2, 0] * s4 + F[2, 1] * s3 + F[2, 2] * s2
        ga, gb, gc = GT[e, k, 0], GT[e, k, 1], GT[e, k, 2]
        for a in range(nA):
            g0, g1, g2 = ga[a], gb[a], gc[a]
            fa0[a] -= p00 * g0 + p01 * g1 + p02 * g2
            fa1[a] -= p10 * g0 + p11 * g1 + p12 * g2
            fa2[a] -= p20 * g0 + p21 * g1 + p22 * g2
    return nbad, first, det_first, moving


@njit(fastmath={"reassoc", "contract"})
def strain_operator(F, g, scale, B):
    """B (6, 3A) = scale dE_v/dx of the strain at a point with deformation gradient F (3, 3) and
    shape gradients g (3, A) (Voigt, engineering shears; as MeshKernels.strain_operator)."""
    for a in range(g.shape[1]):
        g0, g1, g2 = scale * g[0, a], scale * g[1, a], scale * g[2, a]
        for i in range(3):
            f0, f1, f2 = F[i, 0], F[i, 1], F[i, 2]
            c = 3 * a + i
            B[0, c] = f0 * g0
            B[1, c] = f1 * g1
            B[2, c] = f2 * g2
            B[3, c] = f1 * g2 + f2 * g1
            B[4, c] = f0 * g2 + f2 * g0
            B[5, c] = f0 * g1 + f1 * g0


@njit(fastmath={"reassoc", "contract"})
def element_tangents(e, GT, mi, M, cv, cs, X, dV, Cw, Cv, Cc, eta, moving, Fk, Fdk, St, Bk, Bdk, Bs, Bds, Dq,
                     kg, Km, Kv):
    """Element e's tangents after :func:`element_force` (Fk, Fdk (K, 3, 3), St (6, K)): the upper
    block triangles of Km (3A, 3A) and kg (A, A), and Kv (3A, 3A) full (zero where the element is
    at rest, ``moving`` False), all overwritten (see the module docstring). (Cw, Cv, Cc): the
    nonzeros of C (row, column, value). Work: Bk, Bdk (K, 6, 3A) B and eta Bdot at the points;
    Bs, Bds, Dq (6, 3A): B*_q, eta Bdot*_q and dV C B*_q."""
    nK, nA = GT.shape[1], GT.shape[3]
    nQ = M.shape[2]
    m = 3 * nA
    for k in range(nK):
        strain_operator(Fk[k], GT[e, k], 1.0, Bk[k])
        if moving:
            strain_operator(Fdk[k], GT[e, k], eta, Bdk[k])     # eta folded in: Kv = B*^T dV C (eta Bdot*)
    for r in range(m):
        for c in range(m):
            Km[r, c] = 0.0
            Kv[r, c] = 0.0
    Me, Xe = M[mi[e]], X[mi[e]]
    for q in range(nQ):
        for v in range(6):                                     # B*_q and eta Bdot*_q: one walk of the map
            row, b, bd = Me[v, q], Bs[v], Bds[v]
            for c in range(m):
                b[c] = 0.0
                bd[c] = 0.0
            for k in range(nK):
                w = row[k]
                if w != 0.0:
                    bk, bdk = Bk[k, v], Bdk[k, v]
                    if moving:
                        for c in range(m):
                            b[c] += w * bk[c]
                            bd[c] += w * bdk[c]
                    else:
                        for c in range(m):
                            b[c] += w * bk[c]
        for j in range(cv.shape[0]):
            t, s = cv[j], cs[j]
            Xq, b, bd = Xe[j, q], Bs[t], Bds[t]
            for k in range(nK):
                w = Xq[k]
                if w != 0.0:
                    bk, bdk = Bk[k, s], Bdk[k, s]
                    if moving:
                        for c in range(m):
                            b[c] += w * bk[c]
                            bd[c] += w * bdk[c]
                    else:
                        for c in range(m):
                            b[c] += w * bk[c]
        wq = dV[e, q]
        for v in range(6):                                     # Dq = dV C B*, over the nonzeros of C
            d = Dq[v]
            for c in range(m):
                d[c] = 0.0
        for j in range(Cc.shape[0]):
            d, b, cc = Dq[Cw[j]], Bs[Cv[j]], wq * Cc[j]
            for c in range(m):
                d[c] += cc * b[c]
        # Km (upper block triangle) += B*_(r) . Dq[:, c]; Kv (full) += Dq[:, r] . (eta Bdot*)[:, c]:
        # row views from the block start, so that the column loops vectorize
        for r in range(m):
            a3 = 3 * (r // 3)
            b0, b1, b2, b3, b4, b5 = Bs[0, r], Bs[1, r], Bs[2, r], Bs[3, r], Bs[4, r], Bs[5, r]
            km = Km[r, a3:]
            m0, m1, m2, m3, m4, m5 = Dq[0, a3:], Dq[1, a3:], Dq[2, a3:], Dq[3, a3:], Dq[4, a3:], Dq[5, a3:]
            for c in range(m - a3):
                km[c] += b0 * m0[c] + b1 * m1[c] + b2 * m2[c] + b3 * m3[c] + b4 * m4[c] + b5 * m5[c]
            if moving:
                e0, e1, e2, e3, e4, e5 = Dq[0, r], Dq[1, r], Dq[2, r], Dq[3, r], Dq[4, r], Dq[5, r]
                kv = Kv[r]
                n0, n1, n2, n3, n4, n5 = Bds[0], Bds[1], Bds[2], Bds[3], Bds[4], Bds[5]
                for c in range(m):
                    kv[c] += e0 * n0[c] + e1 * n1[c] + e2 * n2[c] + e3 * n3[c] + e4 * n4[c] + e5 * n5[c]
    for a in range(nA):                                        # geometric part of the total S~, b >= a
        for b_ in range(nA):
            kg[a, b_] = 0.0
    for k in range(nK):
        s0, s1, s2, s3, s4, s5 = St[0, k], St[1, k], St[2, k], St[3, k], St[4, k], St[5, k]
        g = GT[e, k]
        for b_ in range(nA):
            h0, h1, h2 = g[0, b_], g[1, b_], g[2, b_]
            sg0 = s0 * h0 + s5 * h1 + s4 * h2
            sg1 = s5 * h0 + s1 * h1 + s3 * h2
            sg2 = s4 * h0 + s3 * h1 + s2 * h2
            for a in range(b_ + 1):
                kg[a, b_] += g[0, a] * sg0 + g[1, a] * sg1 + g[2, a] * sg2


@njit(parallel=True)
def viscous_pass(u, v, dofs, GT, F0, mi, M, cv, cs, X, dV, C, Cw, Cv, Cc, eta, tangent, nchunk, csr_map,
                 force, data_K, data_D, nbad, first, det_first, x, xd, Fk, Fdk, Tv, Ts, St, Bk, Bdk, Bs, Bds, Dq,
                 fe_all, kg_all, Km_all, Kv_all):
    """All elements in nchunk chunks into fe_all (E, 3, A) (and, with ``tangent``, kg_all (E, A, A),
    Km_all, Kv_all (E, 3A, 3A)), then one serial scatter into force (n,), data_K, data_D (nnz,)
    (all overwritten; the data of size 0 without ``tangent``). Work buffers: a leading chunk axis.
    Returns the number of rule points with det F <= 0 or non-finite."""
    nE = dofs.shape[0]
    for t in prange(nchunk):
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            nbad[e], first[e], det_first[e], moving = element_force(
                e, u, v, dofs, GT, F0, mi, M, cv, cs, X, dV, C, eta, x[t], xd[t], Fk[t], Fdk[t], Tv[t], Ts[t],
                St[t], fe_all[e])
            if tangent:
                element_tangents(e, GT, mi, M, cv, cs, X, dV, Cw, Cv, Cc, eta, moving, Fk[t], Fdk[t], St[t], Bk[t],
                                 Bdk[t], Bs[t], Bds[t], Dq[t], kg_all[e], Km_all[e], Kv_all[e])
    for i in range(force.shape[0]):
        force[i] = 0.0
    for i in range(data_K.shape[0]):
        data_K[i] = 0.0
        data_D[i] = 0.0
    bad = 0
    for e in range(nE):
        w = e if tangent else 0
        scatter_viscous(e, dofs, csr_map, fe_all[e], Km_all[w], Kv_all[w], kg_all[w], eta, tangent, force,
                        data_K, data_D)
        bad += nbad[e]
    return bad


class _Buffers:
    """Work buffers of :func:`viscous_pass` for one plan: per chunk and per element (the element
    matrices on the first tangent)."""

    def __init__(self, kern, p):
        T, nA, nK, nQ = p.slots, p.nA, p.GT.shape[1], p.nQ
        m = 3 * nA
        kp = p.Mp.shape[3]                                     # the map rows padded to whole vectors
        self.work = (np.empty((T, nA, 3)), np.empty((T, nA, 3)), np.empty((T, nK, 3, 3)), np.empty((T, nK, 3, 3)),
                     np.zeros((T, 6, kp)), np.empty((T, nQ, 6)), np.empty((T, 6, kp)))
        self.tangent_work = (np.empty((T, nK, 6, m)), np.empty((T, nK, 6, m)), np.empty((T, 6, m)),
                             np.empty((T, 6, m)), np.empty((T, 6, m)))
        self.fe_all = np.empty((p.nE, 3, nA))
        self.nbad, self.first, self.det = np.zeros(p.nE, np.int64), np.zeros(p.nE, np.int64), np.zeros(p.nE)
        Cw, Cv = np.nonzero(p.Ct[0])                            # (used by the K, D pass: constant laws)
        self.Cw, self.Cv, self.Cc = Cw.astype(np.int64), Cv.astype(np.int64), np.ascontiguousarray(p.Ct[0][Cw, Cv])
        self.no_matrices = (np.empty((1, 1, 1)), np.empty((1, m, m)), np.empty((1, m, m)))
        self.matrices = None                                   # (kg_all, Km_all, Kv_all), on the first tangent
        self.csr_map = np.zeros((1, 1, 1), np.int32)
        self.empty = np.empty(0)
        self.rate = RateWork(p)                                # the force alone: along k, as the elastic pass

    def tangent_buffers(self, kern, p):
        if self.matrices is None:
            m = 3 * p.nA
            itype = np.int32 if kern.nnz < 2**31 else np.int64
            self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(p.nE, m, m), dtype=itype)
            self.matrices = (np.empty((p.nE, p.nA, p.nA)), np.empty((p.nE, m, m)), np.empty((p.nE, m, m)))
        return self.matrices


_BUFFERS = weakref.WeakKeyDictionary()                         # AssumedStrainKernels -> _Buffers


def _run(kern, u, v, eta: float, tangent: bool, out=None):
    """(force (n,), K data (nnz,), D data (nnz,)); the data empty without ``tangent``."""
    p = compiled_assumed.plan(kern)
    if tangent and p.C is None:                                # cannot happen: kern routes these to numpy
        raise TypeError("the compiled assumed-strain Kelvin-Voigt K, D pass needs one constant law")
    u = np.ascontiguousarray(u, dtype=float)
    v = np.ascontiguousarray(v, dtype=float)
    for name, a in (("coordinate", u), ("velocity", v)):
        if a.shape != (p.n,):
            raise ValueError(f"{name} vector must have shape ({p.n},), got {a.shape}")
    b = _BUFFERS.get(kern)
    if b is None:
        b = _BUFFERS[kern] = _Buffers(kern, p)
    force = force_buffer(out, p.n, zero=False)                 # the pass overwrites it
    threads = numba.get_num_threads()
    if not tangent:                                            # the force alone: the elastic pass's steps
        nbad = rate_force(p, b.rate, u, v, eta, force, threads)
        if nbad:
            kern.state_all(None, u)                            # the numpy path's own error
            raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain Kelvin-Voigt pass found "
                                     f"{nbad} inverted point(s) the numpy check did not")      # cannot happen
        return force, b.empty, b.empty
    if tangent:
        matrices, tangent_work = b.tangent_buffers(kern, p), b.tangent_work
        data_K, data_D = np.empty(kern.nnz), np.empty(kern.nnz)
    else:
        matrices, tangent_work, data_K, data_D = b.no_matrices, b.tangent_work, b.empty, b.empty
    one = threads > 1 and p.nE * p.nQ < compiled.SERIAL_BELOW  # small meshes: one thread (as the elastic pass)
    nchunk = 1 if one else min(CHUNKS_PER_THREAD * threads, p.slots)
    previous = numba.set_parallel_chunksize(1)
    if one:
        numba.set_num_threads(1)
    try:
        nbad = viscous_pass(u, v, p.dofs, p.GT, p.F0, p.mi, p.Mp, p.cv, p.cs, p.X, p.dV, p.C, b.Cw, b.Cv, b.Cc,
                            float(eta), tangent, nchunk, b.csr_map, force, data_K, data_D, b.nbad, b.first, b.det,
                            *b.work, *tangent_work, b.fe_all, *matrices)
    finally:
        numba.set_parallel_chunksize(previous)
        if one:
            numba.set_num_threads(threads)
    if nbad:
        kern.state_all(None, u)                                # the numpy path's own error
        raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain Kelvin-Voigt pass found {nbad} "
                                 "inverted point(s) the numpy check did not")      # cannot happen
    return force, data_K, data_D


# ------------------------------------------------------------------ public
def assumed_viscoelastic_force(kern, u, v, eta: float, *, out=None) -> np.ndarray:
    """Elastic + Kelvin-Voigt force (n,) [N] of an AssumedStrainKernels at the displacement u (n,)
    and coordinate velocities v (n,), eta [s]: equals the numpy ``kern.viscoelastic_force(u=u, v=v,
    eta=eta)``. ``out``: a contiguous float64 (n,) array to write into (and return); a call then
    allocates nothing that scales with the mesh."""
    return _run(kern, u, v, eta, False, out)[0]


def assumed_viscoelastic_force_and_tangents(kern, u, v, eta: float
                                            ) -> tuple[np.ndarray, sp.csr_matrix, sp.csr_matrix]:
    """(Q (n,) [N], K = -dQ/du csr (n, n) [N/m], D = -dQ/dv csr (n, n) [N s/m]) of
    :func:`assumed_viscoelastic_force`, in the kernels' fixed csr pattern (K not symmetric where
    v != 0; D = eta Km exactly symmetric)."""
    force, data_K, data_D = _run(kern, u, v, eta, True)
    indptr, indices = kern.csr_pattern[:2]
    shape = (kern.n, kern.n)
    return (force, sp.csr_matrix((data_K, indices.copy(), indptr.copy()), shape=shape),
            sp.csr_matrix((data_D, indices.copy(), indptr.copy()), shape=shape))
