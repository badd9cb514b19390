"""Compiled (numba) elastic force, tangent and strain energy of the assumed-strain kernels.

The same quantities as :meth:`AssumedStrainKernels.elastic_force` and ``strain_energy`` (the
numpy path stays the reference they are tested against, to 1e-12, and the fallback where numba
is missing), in one pass per element over the rule's and the tying points k = 1..K:

    H_k = sum_a u_a G_ka^T,  F_k = F0_k + H_k,  E_k = sym(F0_k^T H_k) + H_k^T H_k / 2      (Voigt)
    E*_q,v = sum_k M[v, q, k] E_k,v  (+ cross terms X E_k,s)        the assumed strain at the rule
    S*_q = dV_q C E*_q,   S~_k,v = sum_q M[v, q, k] S*_q,v  (+ X^T)  back to the points k
    f_a -= sum_k F_k S~_k G_ka,   U = sum_q E*_q . S*_q / 2

with the fixed maps M (6, E, Q, K) and the cross terms of :class:`AssumedStrainKernels`; the
tangent K = sum_q B*_q^T (dV C) B*_q + (G_ka . S~_k G_kb) I3 with B*_q = M B (upper block triangle,
mirrored in the element buffer: exactly symmetric) as the Gram products of
:func:`compiled_passes.gram_tiles` (B* three points q and six points k at a time; then
sqrt(dV) Lt B*_q into rows along q). Elements in parallel
(numba prange over chunks) into per-element buffers, then one serial scatter: the result does not
depend on the thread count. Small meshes (:data:`compiled.SERIAL_BELOW`) run on one thread.

Measured (``python benchmarks/assumed_kernels.py``, benchmarks/RESULTS.md, shared 2-core Xeon): force
18-69x faster than numpy over the variants, force + tangent 8-15x (FNMC-AS, 128 triangles: 9.9 ->
0.43 ms and 53 -> 6.8 ms; 2.4x the plain FNMC force). The map loops run over the points k with the
component first (contiguous rows, reassociation allowed: they vectorize), and the maps of congruent
elements are kept once (:func:`shared_maps`): together 1.8x on the force. Issue 23 (2-core AVX2 EPYC,
1 thread, 64 triangles): FNMC-AS force + tangent 4.6 -> 2.6 ms (B* in blocks and the Gram tangent;
the force's maps four points q at a time, rows padded to whole vectors: 0.29 -> 0.25 ms).
"""
from __future__ import annotations

import weakref

import numpy as np

from exudyn_ancf_tri.kernels import compiled
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_passes import (force_buffer, gram_tiles, njit, numba, prange, scatter_full,
                                                     segment_starts, voigt_factor)



@njit(fastmath={"reassoc", "contract"})
def _element_assumed(e, u, dofs, GT, F0, mi, M, cv, cs, X, dV, C, x, Fk, Ev, Es, St, Ss, fe):
    """Element e: force fe (3, A) (overwritten); returns (points of the rule with det F <= 0 or
    non-finite, the first such point, its det F, the element's strain energy [J]).
    GT (E, K, 3, A): G transposed; F0 (E, K, 3, 3); element e's maps M[mi[e]] (M: (U, 6, Q, K),
    the distinct maps of the mesh); cross terms: target cv (nc,), source cs (nc,), X[mi[e]]
    (X: (U, nc, Q, K)). Work buffers: x (A, 3), Fk (K, 3, 3), Ev (6, Kp), Es (Q, 6), St (6, Kp), Ss (Q, 6)
    (component first: the map rows M[v, q] run over k; M here padded with zeros to Kp >= K, a multiple
    of 4, as are Ev (zeros after K) and St)."""
    nK, nA = GT.shape[1], GT.shape[3]
    nQ = M.shape[2]
    for a in range(nA):
        for i in range(3):
            x[a, i] = u[dofs[e, 3 * a + i]]
    nbad, first, det_first = 0, -1, 0.0
    for k in range(nK):
        g = GT[e, k]
        h00 = h01 = h02 = h10 = h11 = h12 = h20 = h21 = h22 = 0.0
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
        R = F0[e, k]
        f = Fk[k]
        f[0, 0], f[0, 1], f[0, 2] = R[0, 0] + h00, R[0, 1] + h01, R[0, 2] + h02
        f[1, 0], f[1, 1], f[1, 2] = R[1, 0] + h10, R[1, 1] + h11, R[1, 2] + h12
        f[2, 0], f[2, 1], f[2, 2] = R[2, 0] + h20, R[2, 1] + h21, R[2, 2] + h22
        if k < nQ:                                             # the rule's points: inversion check
            det = (f[0, 0] * (f[1, 1] * f[2, 2] - f[1, 2] * f[2, 1])
                   - f[0, 1] * (f[1, 0] * f[2, 2] - f[1, 2] * f[2, 0])
                   + f[0, 2] * (f[1, 0] * f[2, 1] - f[1, 1] * f[2, 0]))
            if not det > 0:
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
        Ev[0, k] = r00 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20)
        Ev[1, k] = r11 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21)
        Ev[2, k] = r22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22)
        Ev[3, k] = r12 + r21 + (h01 * h02 + h11 * h12 + h21 * h22)
        Ev[4, k] = r02 + r20 + (h00 * h02 + h10 * h12 + h20 * h22)
        Ev[5, k] = r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)
    # E* = M E (+ cross terms), S* = dV C E*, energy; the map rows M[v, q] (zeros to Kp) four q at a time
    Me = M[mi[e]]
    kp = Me.shape[2]
    energy = 0.0
    for v in range(6):
        ev = Ev[v]
        for q0 in range(0, nQ, 4):
            r0, r1 = Me[v, q0], Me[v, min(q0 + 1, nQ - 1)]
            r2, r3 = Me[v, min(q0 + 2, nQ - 1)], Me[v, min(q0 + 3, nQ - 1)]
            a0 = a1 = a2 = a3 = 0.0
            for k in range(kp):
                x = ev[k]
                a0 += r0[k] * x
                a1 += r1[k] * x
                a2 += r2[k] * x
                a3 += r3[k] * x
            Es[q0, v] = a0                                     # rows past nQ: not kept
            if q0 + 1 < nQ:
                Es[q0 + 1, v] = a1
            if q0 + 2 < nQ:
                Es[q0 + 2, v] = a2
            if q0 + 3 < nQ:
                Es[q0 + 3, v] = a3
    for c in range(cv.shape[0]):
        Xc = X[mi[e], c]
        t, s = cv[c], cs[c]
        for q in range(nQ):
            acc = 0.0
            for k in range(nK):
                acc += Xc[q, k] * Ev[s, k]
            Es[q, t] += acc
    for v in range(6):
        sv = St[v]
        for k in range(kp):
            sv[k] = 0.0
    for q in range(nQ):
        w = dV[e, q]
        e0, e1, e2, e3, e4, e5 = Es[q, 0], Es[q, 1], Es[q, 2], Es[q, 3], Es[q, 4], Es[q, 5]
        for v in range(6):
            sv = w * (C[v, 0] * e0 + C[v, 1] * e1 + C[v, 2] * e2 + C[v, 3] * e3 + C[v, 4] * e4 + C[v, 5] * e5)
            energy += 0.5 * Es[q, v] * sv
            Ss[q, v] = sv
        for c in range(cv.shape[0]):
            t, s = cv[c], cs[c]
            st = w * (C[t, 0] * e0 + C[t, 1] * e1 + C[t, 2] * e2 + C[t, 3] * e3 + C[t, 4] * e4 + C[t, 5] * e5)
            Xq = X[mi[e], c, q]
            for k in range(nK):
                St[s, k] += Xq[k] * st
    for v in range(6):                                         # S~ = M^T S*, four q at a time
        sv = St[v]
        for q0 in range(0, nQ, 4):
            r0, r1 = Me[v, q0], Me[v, min(q0 + 1, nQ - 1)]
            r2, r3 = Me[v, min(q0 + 2, nQ - 1)], Me[v, min(q0 + 3, nQ - 1)]
            s0 = Ss[q0, v]
            s1 = Ss[q0 + 1, v] if q0 + 1 < nQ else 0.0
            s2 = Ss[q0 + 2, v] if q0 + 2 < nQ else 0.0
            s3 = Ss[q0 + 3, v] if q0 + 3 < nQ else 0.0
            for k in range(kp):
                sv[k] += s0 * r0[k] + s1 * r1[k] + s2 * r2[k] + s3 * r3[k]
    # f_a -= sum_k (F_k S~_k) G_ka
    for i in range(3):
        for a in range(nA):
            fe[i, a] = 0.0
    f0, f1, f2 = fe[0], fe[1], fe[2]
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
            f0[a] -= p00 * g0 + p01 * g1 + p02 * g2
            f1[a] -= p10 * g0 + p11 * g1 + p12 * g2
            f2[a] -= p20 * g0 + p21 * g1 + p22 * g2
    return nbad, first, det_first, energy


@njit(fastmath={"reassoc", "contract"})
def _element_assumed_tangent(e, GT, mi, M, cv, cs, X, dV, Lt, off, npos, Fk, St, Bk, Bs, Hq, Bh, Gq, SG, Ke):
    """Element e's tangent after :func:`_element_assumed` filled Fk (K, 3, 3) and S~ St (6, K):
    Ke (3A, 3A) whole (its upper block triangle computed and mirrored: exactly symmetric),
    Ke = sum_q B*_q^T (dV_q C) B*_q + (sum_k G_ka . S~_k G_kb) I3, B*_q,v = sum_k M[v, q, k] B_k,v
    (+ cross terms), as Gram products (:func:`compiled_passes.gram_tiles`) of the rows
    Bh[(a,i), (v,q)] = sqrt(dV_q) (Lt B*_q)_v (C = Lt^T diag(+-1) Lt, segment v at off[v]) and
    Gq / SG[a, J K + k] = G_kaJ / (S~_k G_ka)_J. Work: Bk (K, 6, mp), Bs (Q + 2, 6, mp), Hq (R, mp): 3A
    columns rounded up to whole vectors, the columns after 3A zero in Bk."""
    nK, nA = GT.shape[1], GT.shape[3]
    nQ = M.shape[2]
    m = 3 * nA
    R, width = off.shape[0], Bh.shape[1]
    kp = off[npos] if npos < R else width
    for k in range(nK):                                        # B_k = dE_k/dx (6, 3A)
        F = Fk[k]
        g = GT[e, k]
        B = Bk[k]
        for a in range(nA):
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            for i in range(3):
                f0, f1, f2 = F[i, 0], F[i, 1], F[i, 2]
                c = 3 * a + i
                B[0, c] = f0 * g0
                B[1, c] = f1 * g1
                B[2, c] = f2 * g2
                B[3, c] = f1 * g2 + f2 * g1
                B[4, c] = f0 * g2 + f2 * g0
                B[5, c] = f0 * g1 + f1 * g0
    for c in range(m):                                         # Bh's padding
        for k in range(npos * nQ, kp):
            Bh[c, k] = 0.0
        for k in range(kp + (R - npos) * nQ, width):
            Bh[c, k] = 0.0
    Me = M[mi[e]]
    mp = Bs.shape[2]                                           # 3A rounded up: whole vectors
    for v in range(6):                                         # B*_q,v for three q, six points k at a time
        for q0 in range(0, nQ, 3):
            qa, qb = min(q0 + 1, nQ - 1), min(q0 + 2, nQ - 1)  # rows past nQ: computed into Bs[nQ:], unused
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
                    continue                                   # (a component's points it does not use)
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
        Xe = X[mi[e], j]
        for q0 in range(0, nQ, 3):
            qa, qb = min(q0 + 1, nQ - 1), min(q0 + 2, nQ - 1)
            o0, o1, o2 = Bs[q0, t], Bs[q0 + 1, t], Bs[q0 + 2, t]
            for k in range(nK):
                a0, b0, d0 = Xe[q0, k], Xe[qa, k], Xe[qb, k]
                if a0 != 0.0 or b0 != 0.0 or d0 != 0.0:
                    r0 = Bk[k, s]
                    for c in range(mp):
                        o0[c] += a0 * r0[c]
                        o1[c] += b0 * r0[c]
                        o2[c] += d0 * r0[c]
    for q in range(nQ):
        sw = np.sqrt(dV[e, q])                                 # Bh[:, off[v] + q] = sqrt(dV) Lt B*_q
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
    for k in range(nK):                                        # geometric part's rows
        s0, s1, s2, s3, s4, s5 = St[0, k], St[1, k], St[2, k], St[3, k], St[4, k], St[5, k]
        g = GT[e, k]
        for a in range(nA):
            h0, h1, h2 = g[0, a], g[1, a], g[2, a]
            Gq[a, k], Gq[a, nK + k], Gq[a, 2 * nK + k] = h0, h1, h2
            SG[a, k] = s0 * h0 + s5 * h1 + s4 * h2
            SG[a, nK + k] = s5 * h0 + s1 * h1 + s3 * h2
            SG[a, 2 * nK + k] = s4 * h0 + s3 * h1 + s2 * h2
    gram_tiles(nA, Bh, kp, Gq, SG, Ke)


@njit(parallel=True)
def _pass_assumed_tangent(u, dofs, GT, F0, mi, M, cv, cs, X, dV, C, Lt, off, npos, nchunk, csr_map, force, data,
                          nbad, first, det_first, energy, x, Fk, Ev, Es, St, Ss, Bk, Bs, Hq, Bh, Gq, SG, fe_all, Ke_all):
    """Force and tangent of all elements (nchunk chunks) into fe_all (E, 3, A) and Ke_all (E, 3A, 3A),
    then one serial scatter into force (n,) and the csr data (nnz,) (both overwritten)."""
    nE = dofs.shape[0]
    for t in prange(nchunk):
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            nbad[e], first[e], det_first[e], energy[e] = _element_assumed(
                e, u, dofs, GT, F0, mi, M, cv, cs, X, dV, C, x[t], Fk[t], Ev[t], Es[t], St[t], Ss[t], fe_all[e])
            _element_assumed_tangent(e, GT, mi, M, cv, cs, X, dV, Lt, off, npos, Fk[t], St[t], Bk[t], Bs[t], Hq[t],
                                     Bh[t], Gq[t], SG[t], Ke_all[e])
    for i in range(force.shape[0]):
        force[i] = 0.0
    for i in range(data.shape[0]):
        data[i] = 0.0
    bad, total = 0, 0.0
    for e in range(nE):
        scatter_full(e, dofs, csr_map, fe_all[e], Ke_all[e], True, force, data)
        bad += nbad[e]
        total += energy[e]
    return bad, total


@njit(parallel=True)
def _pass_assumed(u, dofs, GT, F0, mi, M, cv, cs, X, dV, C, nchunk, force, nbad, first, det_first, energy,
                  x, Fk, Ev, Es, St, Ss, fe_all):
    """All elements in nchunk chunks into fe_all (E, 3, A), then one serial scatter into force (n,)
    (overwritten). Returns (rule points with det F <= 0 or non-finite, strain energy [J])."""
    nE, nA = dofs.shape[0], GT.shape[3]
    for t in prange(nchunk):
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            nbad[e], first[e], det_first[e], energy[e] = _element_assumed(
                e, u, dofs, GT, F0, mi, M, cv, cs, X, dV, C, x[t], Fk[t], Ev[t], Es[t], St[t], Ss[t], fe_all[e])
    for i in range(force.shape[0]):
        force[i] = 0.0
    bad, total = 0, 0.0
    for e in range(nE):
        fe = fe_all[e]
        for a in range(nA):
            for i in range(3):
                force[dofs[e, 3 * a + i]] += fe[i, a]
        bad += nbad[e]
        total += energy[e]
    return bad, total


def shared_maps(flat: np.ndarray, digits: int = 13) -> tuple[np.ndarray, np.ndarray]:
    """Group the rows of ``flat`` (E, m) that agree to ``digits`` significant digits of the
    largest entry: (index (E,) int64 of each row's group, the first row (U,) of every group).
    A group's members differ from its first row by less than 10^-digits of that scale."""
    scale = float(np.abs(flat).max()) if flat.size else 0.0
    if scale == 0.0 or flat.shape[0] < 2:
        return np.zeros(flat.shape[0], np.int64), np.zeros(min(flat.shape[0], 1), np.int64)
    keys = np.round(flat / scale, digits) + 0.0              # + 0.0: -0.0 and 0.0 alike
    groups: dict = {}                                          # the rows' bytes (hashing, not sorting)
    index = np.array([groups.setdefault(row.tobytes(), len(groups)) for row in keys], dtype=np.int64)
    first = np.unique(index, return_index=True)[1]             # group ids count up in order of appearance
    return index, first.astype(np.int64)


class _AssumedPlan:
    """The arrays of one AssumedStrainKernels in the kernel's layout, and work buffers."""

    def __init__(self, kern):
        C = np.asarray(kern.C, float)
        self.C = np.ascontiguousarray(C)
        factor = voigt_factor(C)                               # the tangent's C = Lt^T diag(+-1) Lt
        if factor is None:
            raise TypeError("the compiled assumed-strain kernels need a symmetric Voigt tangent")
        self.Lt, self.npos = factor
        self.dofs = np.ascontiguousarray(kern.dofs, dtype=np.int64)
        self.GT = np.ascontiguousarray(kern.G_all.transpose(0, 1, 3, 2), dtype=float)      # (E, K, 3, A)
        self.F0 = np.ascontiguousarray(kern.F0_all, dtype=float)                          # (E, K, 3, 3)
        M = kern.M.transpose(1, 0, 2, 3)                                                # (E, 6, Q, K)
        nE, nQ, nK = kern.nE, kern.M.shape[2], kern.M.shape[3]
        cross = list(kern.cross)
        self.cv = np.array([c[0] for c in cross], np.int64)
        self.cs = np.array([c[1] for c in cross], np.int64)
        X = np.stack([c[2] for c in cross], axis=1) if cross else np.zeros((nE, 0, nQ, nK))
        # the maps of congruent elements (a flat mesh of one pattern: all of them) are equal:
        # keep each once, so that they stay in cache (34 kB an element for FNMC's 6 x 24 x 30)
        self.mi, first = shared_maps(np.concatenate([M.reshape(nE, -1), X.reshape(nE, -1)], axis=1))
        self.M = np.ascontiguousarray(M[first], dtype=float)                             # (U, 6, Q, K)
        self.X = np.ascontiguousarray(X[first], dtype=float)                             # (U, nc, Q, K)
        self.dV = np.ascontiguousarray(kern.dV, dtype=float)
        self.n, self.nE, self.nA, self.nQ = kern.n, nE, kern.nA, nQ
        self.off, self.width = segment_starts(len(self.Lt), self.npos, nQ)
        T = self.slots = CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
        kp = -(-nK // 4) * 4                                    # the map rows padded to whole vectors
        self.Mp = np.zeros(self.M.shape[:3] + (kp,))
        self.Mp[..., :nK] = self.M
        self.work = (np.empty((T, kern.nA, 3)), np.empty((T, nK, 3, 3)), np.zeros((T, 6, kp)),
                     np.empty((T, nQ, 6)), np.empty((T, 6, kp)), np.empty((T, nQ, 6)))
        self.fe_all = np.empty((nE, 3, kern.nA))
        self.nbad = np.zeros(nE, np.int64)
        self.first = np.zeros(nE, np.int64)
        self.det = np.zeros(nE)
        self.energy_e = np.zeros(nE)
        self.Ke_all = None                                     # tangent buffers, on the first tangent
        self.last_u = np.full(self.n, np.nan)                  # displacement of the last pass ...
        self.last_energy = np.nan                              # ... and its strain energy [J]

    def run(self, kern, u: np.ndarray, out=None) -> np.ndarray:
        """Force (n,) at the displacement u (into ``out`` when given); keeps the pass's energy."""
        force = np.empty(self.n) if out is None else out
        threads = numba.get_num_threads()
        one = threads > 1 and self.nE * self.nQ < compiled.SERIAL_BELOW
        nchunk = 1 if one else min(CHUNKS_PER_THREAD * threads, self.slots)
        self.last_u[0] = np.nan
        previous = numba.set_parallel_chunksize(1)
        if one:
            numba.set_num_threads(1)
        try:
            nbad, energy = _pass_assumed(u, self.dofs, self.GT, self.F0, self.mi, self.Mp, self.cv, self.cs, self.X, self.dV,
                                         self.C, nchunk, force, self.nbad, self.first, self.det, self.energy_e,
                                         *self.work, self.fe_all)
        finally:
            numba.set_parallel_chunksize(previous)
            if one:
                numba.set_num_threads(threads)
        if nbad:
            kern.state_all(None, u)                           # the numpy path's own error
            raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain pass found {nbad} "
                                     "inverted point(s) the numpy check did not")      # cannot happen
        self.last_u[:] = u
        self.last_energy = energy
        return force

    def run_tangent(self, kern, u: np.ndarray):
        """(force (n,), csr data (nnz,)) at the displacement u, in the kernels' fixed pattern."""
        if self.Ke_all is None:                                 # made on the first tangent
            m = 3 * self.nA
            itype = np.int32 if kern.nnz < 2**31 else np.int64
            self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(self.nE, m, m), dtype=itype)
            T, nK = self.slots, self.GT.shape[1]
            k3 = -(-3 * nK // 4) * 4
            mp = -(-m // 8) * 8                                # whole vectors (the tail stays zero in Bk)
            self.tangent_work = (np.zeros((T, nK, 6, mp)), np.empty((T, self.nQ + 2, 6, mp)), np.empty((T, len(self.Lt), mp)),
                                 np.empty((T, m, self.width)), np.zeros((T, self.nA, k3)), np.zeros((T, self.nA, k3)))
            self.Ke_all = np.empty((self.nE, m, m))
        force, data = np.empty(self.n), np.empty(kern.nnz)
        threads = numba.get_num_threads()
        nchunk = min(CHUNKS_PER_THREAD * threads, self.slots)
        self.last_u[0] = np.nan
        previous = numba.set_parallel_chunksize(1)
        try:
            nbad, energy = _pass_assumed_tangent(u, self.dofs, self.GT, self.F0, self.mi, self.Mp, self.cv, self.cs, self.X,
                                                 self.dV, self.C, self.Lt, self.off, self.npos, nchunk,
                                                 self.csr_map, force, data, self.nbad,
                                                 self.first, self.det, self.energy_e, *self.work,
                                                 *self.tangent_work, self.fe_all, self.Ke_all)
        finally:
            numba.set_parallel_chunksize(previous)
        if nbad:
            kern.state_all(None, u)                           # the numpy path's own error
            raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain pass found {nbad} "
                                     "inverted point(s) the numpy check did not")      # cannot happen
        self.last_u[:] = u
        self.last_energy = energy
        return force, data

    def energy(self, kern, u: np.ndarray) -> float:
        """Strain energy [J] at u: the last pass's when it was at this state, else a pass of its own."""
        if not np.array_equal(u, self.last_u):
            self.run(kern, u, np.empty(self.n))
        return self.last_energy


_PLANS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def plan(kern) -> _AssumedPlan:
    """The cached plan of an AssumedStrainKernels (made on first use)."""
    if numba is None:
        raise RuntimeError("numba is not installed: the compiled assumed-strain force is unavailable")
    p = _PLANS.get(kern)
    if p is None:
        p = _PLANS[kern] = _AssumedPlan(kern)
    return p


def assumed_elastic_force(kern, u, out=None) -> np.ndarray:
    """Q_s (n,) [N] at the displacement u (n,): equals the numpy ``kern.elastic_force(u=u)``.
    ``out``: a contiguous float64 (n,) array to write into (a call then allocates nothing that
    scales with the mesh)."""
    u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kern.n,):
        raise ValueError(f"coordinate vector must have shape ({kern.n},), got {u.shape}")
    if out is not None:
        force_buffer(out, kern.n, zero=False)                   # checked here; the pass writes it
    return plan(kern).run(kern, u, out)


def assumed_strain_energy(kern, u) -> float:
    """U [J] at the displacement u: equals the numpy ``kern.strain_energy(u=u)``."""
    u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kern.n,):
        raise ValueError(f"coordinate vector must have shape ({kern.n},), got {u.shape}")
    return plan(kern).energy(kern, u)


def assumed_force_and_tangent(kern, u):
    """(Q_s (n,) [N], K = -dQ_s/dq csr (n, n) [N/m]) at the displacement u: equals the numpy
    ``kern.force_and_tangent(u=u)``, in its csr pattern."""
    import scipy.sparse as sp
    u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kern.n,):
        raise ValueError(f"coordinate vector must have shape ({kern.n},), got {u.shape}")
    force, data = plan(kern).run_tangent(kern, u)
    return force, sp.csr_matrix((data, kern.csr_pattern[1].copy(), kern.csr_pattern[0].copy()), shape=(kern.n, kern.n))
