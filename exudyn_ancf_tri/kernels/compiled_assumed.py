"""Compiled (numba) elastic force, tangent and strain energy of the assumed-strain kernels.

The same quantities as :meth:`AssumedStrainKernels.elastic_force` and ``strain_energy`` (the
numpy path stays the reference they are tested against, to 1e-12, and the fallback where numba
is missing), in one pass per element over the rule's and the tying points k = 1..K:

    H_k = sum_a u_a G_ka^T,  F_k = F0_k + H_k,  E_k = sym(F0_k^T H_k) + H_k^T H_k / 2      (Voigt)
    E*_q,v = sum_k M[v, q, k] E_k,v  (+ cross terms X E_k,s)        the assumed strain at the rule
    S*_q = dV_q C E*_q,   S~_k,v = sum_q M[v, q, k] S*_q,v  (+ X^T)  back to the points k
    f_a -= sum_k F_k S~_k G_ka,   U = sum_q E*_q . S*_q / 2

with the fixed maps M (6, E, Q, K) (or their r < Q virtual points, the same results:
:mod:`~exudyn_ancf_tri.kernels.assumed_virtual_points`) and the cross terms of :class:`AssumedStrainKernels`; the
tangent K = sum_q B*_q^T (dV C) B*_q + (G_ka . S~_k G_kb) I3 with B*_q = M B (upper block triangle,
mirrored in the element buffer: exactly symmetric) as the Gram products of
:func:`compiled_passes.gram_tiles` (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_tangent`).
Everything runs along the points k (rows padded with zeros to Kp, a multiple of 4: whole vectors):
G as (E, 3, A, Kp), F, E, S~ and P = F S~ as rows over k. The maps of congruent elements are kept once
(:func:`shared_maps`) and the elements sit in slots sorted by map: a group of at least
:data:`GEMM_MIN` elements with one map maps its strains in blocks of at most :data:`GEMM_BLOCK`
slots, one matrix product (BLAS) per component (E* = E M^T, S~ = S* M); the others element by
element over each component's columns of M. Blocks in parallel (numba prange over chunks of
blocks) into per-element buffers, then one serial scatter: the result does not depend on the thread
count. One thread or a small mesh (:data:`compiled.SERIAL_BELOW`): no parallel region.

Measured (``python benchmarks/assumed_kernels.py``, benchmarks/RESULTS.md, shared 2-core Xeon): force
18-69x faster than numpy over the variants, force + tangent 8-15x (FNMC-AS, 128 triangles: 9.9 ->
0.43 ms and 53 -> 6.8 ms; 2.4x the plain FNMC force). Issue 23 (2-core AVX2 EPYC, 1 thread, 64
triangles): FNMC-AS force + tangent 4.6 -> 2.6 ms (B* in blocks and the Gram tangent). The force
along k (the same EPYC, Zen 3, 1 thread, ``kern.elastic_force(u=u, out=out)`` end to end, before and after
in one process, load 1-2): FNMC-AS 32 triangles 144 -> 88 us, 128: 501 -> 345 us, TN1Q-AS 32:
139 -> 84 us, SNQ-RM 32: 284 -> 200 us (along k, the shared maps by BLAS, no parallel region on
one thread). First use compiles for about 9 s (the parallel pass, used with threads on large
meshes, 30 s more); numba caches both on disk.
"""
from __future__ import annotations

import weakref

import numpy as np

from exudyn_ancf_tri.kernels import compiled
from exudyn_ancf_tri.kernels.assumed_virtual_points import virtual_points
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD, factor_table
from exudyn_ancf_tri.kernels.compiled_assumed_tangent import TileLayout as tangent_layout
from exudyn_ancf_tri.kernels.compiled_assumed_tangent import assumed_tangent_pass, tile_buffers
from exudyn_ancf_tri.kernels.compiled_passes import force_buffer, njit, numba, prange, segment_starts

#: groups of elements with one map at least this large map their strains by matrix products (BLAS),
#: in blocks of at most GEMM_BLOCK elements (the units of work of the parallel pass)
GEMM_MIN, GEMM_BLOCK = 8, 64
FAST = {"reassoc", "contract"}             # no "nnan": the inversion check ``not det > 0`` must see a NaN


@njit(fastmath=FAST, inline="always")
def _front(e, sl, u, dofs, GK, F0, nQ, x, Fk, Ev):
    """Element e into slot sl: F (Fk[sl], (9, Kp), rows (i, J)) and E (Ev[:, sl], Ev (6, E, Kp)) at the
    points k; returns (rule points with det F <= 0 or non-finite, the first such point, its det F).
    GK (E, 3, Ap, Kp): G_ka,J at [e, J, a, k], F0 (E, 9, Kp); both zero past A and K; x (Ap, 3) zero past A."""
    nA, kp = dofs.shape[1] // 3, GK.shape[3]
    for a in range(nA):
        for i in range(3):
            x[a, i] = u[dofs[e, 3 * a + i]]
    for J in range(3):                                         # H rows (0..2, J) along k, four a at a time
        for k in range(kp):
            Fk[sl, J, k] = 0.0
            Fk[sl, 3 + J, k] = 0.0
            Fk[sl, 6 + J, k] = 0.0
        for a in range(0, GK.shape[2], 4):
            xa, xb, xc, xd = x[a, 0], x[a + 1, 0], x[a + 2, 0], x[a + 3, 0]
            ya, yb, yc, yd = x[a, 1], x[a + 1, 1], x[a + 2, 1], x[a + 3, 1]
            za, zb, zc, zd = x[a, 2], x[a + 1, 2], x[a + 2, 2], x[a + 3, 2]
            for k in range(kp):
                ga, gb, gc, gd = GK[e, J, a, k], GK[e, J, a + 1, k], GK[e, J, a + 2, k], GK[e, J, a + 3, k]
                Fk[sl, J, k] += xa * ga + xb * gb + xc * gc + xd * gd
                Fk[sl, 3 + J, k] += ya * ga + yb * gb + yc * gc + yd * gd
                Fk[sl, 6 + J, k] += za * ga + zb * gb + zc * gc + zd * gd
    for k in range(kp):                                        # E = sym(F0^T H) + H^T H / 2
        h00, h01, h02, h10, h11, h12, h20, h21, h22 = (Fk[sl, 0, k], Fk[sl, 1, k], Fk[sl, 2, k], Fk[sl, 3, k],
                                                       Fk[sl, 4, k], Fk[sl, 5, k], Fk[sl, 6, k], Fk[sl, 7, k], Fk[sl, 8, k])
        R00, R01, R02, R10, R11, R12, R20, R21, R22 = (F0[e, 0, k], F0[e, 1, k], F0[e, 2, k], F0[e, 3, k], F0[e, 4, k],
                                                       F0[e, 5, k], F0[e, 6, k], F0[e, 7, k], F0[e, 8, k])
        Ev[0, sl, k] = R00 * h00 + R10 * h10 + R20 * h20 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20)
        Ev[1, sl, k] = R01 * h01 + R11 * h11 + R21 * h21 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21)
        Ev[2, sl, k] = R02 * h02 + R12 * h12 + R22 * h22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22)
        Ev[3, sl, k] = R01 * h02 + R11 * h12 + R21 * h22 + R02 * h01 + R12 * h11 + R22 * h21 + h01 * h02 + h11 * h12 + h21 * h22
        Ev[4, sl, k] = R00 * h02 + R10 * h12 + R20 * h22 + R02 * h00 + R12 * h10 + R22 * h20 + h00 * h02 + h10 * h12 + h20 * h22
        Ev[5, sl, k] = R00 * h01 + R10 * h11 + R20 * h21 + R01 * h00 + R11 * h10 + R21 * h20 + h00 * h01 + h10 * h11 + h20 * h21
    for r in range(9):
        for k in range(kp):
            Fk[sl, r, k] += F0[e, r, k]
    nbad = 0                                                   # the rule's points: inversion check
    for k in range(nQ):
        det = (Fk[sl, 0, k] * (Fk[sl, 4, k] * Fk[sl, 8, k] - Fk[sl, 5, k] * Fk[sl, 7, k])
               - Fk[sl, 1, k] * (Fk[sl, 3, k] * Fk[sl, 8, k] - Fk[sl, 5, k] * Fk[sl, 6, k])
               + Fk[sl, 2, k] * (Fk[sl, 3, k] * Fk[sl, 7, k] - Fk[sl, 4, k] * Fk[sl, 6, k]))
        nbad += 0 if det > 0 else 1
    if nbad:
        for k in range(nQ):
            det = (Fk[sl, 0, k] * (Fk[sl, 4, k] * Fk[sl, 8, k] - Fk[sl, 5, k] * Fk[sl, 7, k])
                   - Fk[sl, 1, k] * (Fk[sl, 3, k] * Fk[sl, 8, k] - Fk[sl, 5, k] * Fk[sl, 6, k])
                   + Fk[sl, 2, k] * (Fk[sl, 3, k] * Fk[sl, 7, k] - Fk[sl, 4, k] * Fk[sl, 6, k]))
            if not det > 0:
                return nbad, k, det
    return nbad, -1, 0.0


@njit(fastmath=FAST, inline="always")
def _maps(e, sl, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, part):
    """Slot sl (element e, map m): part 0: E* = M E (unless whole, for a group: its product) (+ cross
    terms X E_s), S* = dV C E*, returns the strain energy; part 1: S~ = M^T S* (unless whole) (+ X^T S*).
    M (U, 6, Q, Kp) over the columns kr[v] (whole vectors) of component v, four points q at a time;
    X (U, nc, Q, Kp); Ev, St (6, E, Kp), Es, Ss (6, E, Q); the law C_q = Ct[ci[e, q]] (Ct (P, 6, 6), ci (E, Q))."""
    nQ, kp = dV.shape[1], M.shape[3]
    if part == 1:
        if not whole:
            for v in range(6):
                lo, hi = kr[v, 0], kr[v, 1]
                for k in range(kp):
                    St[v, sl, k] = 0.0
                sv = St[v, sl, lo:hi]
                for q0 in range(0, nQ, 4):
                    r0, r1 = M[m, v, q0, lo:hi], M[m, v, min(q0 + 1, nQ - 1), lo:hi]
                    r2, r3 = M[m, v, min(q0 + 2, nQ - 1), lo:hi], M[m, v, min(q0 + 3, nQ - 1), lo:hi]
                    s0 = Ss[v, sl, q0]
                    s1 = Ss[v, sl, q0 + 1] if q0 + 1 < nQ else 0.0
                    s2 = Ss[v, sl, q0 + 2] if q0 + 2 < nQ else 0.0
                    s3 = Ss[v, sl, q0 + 3] if q0 + 3 < nQ else 0.0
                    for k in range(hi - lo):
                        sv[k] += s0 * r0[k] + s1 * r1[k] + s2 * r2[k] + s3 * r3[k]
        for c in range(cv.shape[0]):
            t, s = cv[c], cs[c]
            for q in range(nQ):
                st = Ss[t, sl, q]
                for k in range(kp):
                    St[s, sl, k] += X[m, c, q, k] * st
        return 0.0
    if not whole:
        for v in range(6):
            lo, hi = kr[v, 0], kr[v, 1]
            ev = Ev[v, sl, lo:hi]
            for q0 in range(0, nQ, 4):
                r0, r1 = M[m, v, q0, lo:hi], M[m, v, min(q0 + 1, nQ - 1), lo:hi]
                r2, r3 = M[m, v, min(q0 + 2, nQ - 1), lo:hi], M[m, v, min(q0 + 3, nQ - 1), lo:hi]
                a0 = a1 = a2 = a3 = 0.0
                for k in range(hi - lo):
                    y = ev[k]
                    a0 += r0[k] * y
                    a1 += r1[k] * y
                    a2 += r2[k] * y
                    a3 += r3[k] * y
                Es[v, sl, q0] = a0                             # rows past nQ: not kept
                if q0 + 1 < nQ:
                    Es[v, sl, q0 + 1] = a1
                if q0 + 2 < nQ:
                    Es[v, sl, q0 + 2] = a2
                if q0 + 3 < nQ:
                    Es[v, sl, q0 + 3] = a3
    for c in range(cv.shape[0]):
        t, s = cv[c], cs[c]
        for q in range(nQ):
            acc = 0.0
            for k in range(kp):
                acc += X[m, c, q, k] * Ev[s, sl, k]
            Es[t, sl, q] += acc
    energy = 0.0
    for q in range(nQ):                                        # S* = dV C_q E*, C_q = Ct[ci[e, q]]
        C = Ct[ci[e, q]]
        e0, e1, e2 = Es[0, sl, q], Es[1, sl, q], Es[2, sl, q]
        e3, e4, e5 = Es[3, sl, q], Es[4, sl, q], Es[5, sl, q]
        for v in range(6):
            sv = dV[e, q] * (C[v, 0] * e0 + C[v, 1] * e1 + C[v, 2] * e2 + C[v, 3] * e3 + C[v, 4] * e4 + C[v, 5] * e5)
            Ss[v, sl, q] = sv
            energy += 0.5 * Es[v, sl, q] * sv
    return energy


@njit(fastmath=FAST, inline="always")
def _back(sl, e, GK, Fk, St, P, fe):
    """Element e's force fe (3, A) (overwritten) from F (Fk[sl]) and S~ (St[:, sl]): P = F S~ (rows (i, J)
    along k, in P (9, Kp)), f_a = -sum_k P_k G_ka, two a at a time (GK zero past A)."""
    nA, kp = fe.shape[1], GK.shape[3]
    for r in range(9):
        i, J = r // 3, r % 3
        va, vb, vc = (0, 5, 4) if J == 0 else ((5, 1, 3) if J == 1 else (4, 3, 2))    # S~[L, J] in Voigt
        for k in range(kp):
            P[r, k] = Fk[sl, 3 * i, k] * St[va, sl, k] + Fk[sl, 3 * i + 1, k] * St[vb, sl, k] + Fk[sl, 3 * i + 2, k] * St[vc, sl, k]
    for a in range(0, nA, 2):
        b0 = b1 = b2 = c0 = c1 = c2 = 0.0
        for k in range(kp):
            g0, g1, g2 = GK[e, 0, a, k], GK[e, 1, a, k], GK[e, 2, a, k]
            h0, h1, h2 = GK[e, 0, a + 1, k], GK[e, 1, a + 1, k], GK[e, 2, a + 1, k]
            p0, p1, p2, p3, p4, p5, p6, p7, p8 = P[0, k], P[1, k], P[2, k], P[3, k], P[4, k], P[5, k], P[6, k], P[7, k], P[8, k]
            b0 += p0 * g0 + p1 * g1 + p2 * g2
            b1 += p3 * g0 + p4 * g1 + p5 * g2
            b2 += p6 * g0 + p7 * g1 + p8 * g2
            c0 += p0 * h0 + p1 * h1 + p2 * h2
            c1 += p3 * h0 + p4 * h1 + p5 * h2
            c2 += p6 * h0 + p7 * h1 + p8 * h2
        fe[0, a], fe[1, a], fe[2, a] = -b0, -b1, -b2
        if a + 1 < nA:
            fe[0, a + 1], fe[1, a + 1], fe[2, a + 1] = -c0, -c1, -c2


@njit(fastmath=FAST)
def _chunk(t, nchunk, u, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first, det_first, energy,
           x, P, Fk4, Ev4, Es4, Ss4, St4, fe_all, local):
    """The blocks of chunk t (of nchunk): blocks (B, 4) = (map, first slot, end slot, by products), element
    order[sl] in slot sl: F, E; E*, S*, S~ (a block by products: BLAS, else slot by slot); the forces into
    fe_all (E, 3, A). A block is done the same way whatever the chunks: the sums do not depend on them.
    The work buffers Fk4 (G, S, 9, Kp), Ev4, St4 (G, 6, S, Kp), Es4, Ss4 (G, 6, S, nP): ``local``: chunk t's
    own (G the chunks, S the largest block, slot sl of a block at sl - its first), else one set by slot
    (G = 1, S = E: kept for the tangent)."""
    nb = blocks.shape[0]
    g = np.int64(t) if local else np.int64(0)          # one integer type (prange may give t unsigned)
    Fk, Ev, Es, Ss, St = Fk4[g], Ev4[g], Es4[g], Ss4[g], St4[g]
    for j in range(nb * t // nchunk, nb * (t + 1) // nchunk):
        m, a, b, whole = blocks[j, 0], blocks[j, 1], blocks[j, 2], blocks[j, 3] != 0
        o = a if local else 0
        for sl in range(a, b):
            e = order[sl]
            nbad[e], first[e], det_first[e] = _front(e, sl - o, u, dofs, GK, F0, nQc, x[t], Fk, Ev)
        if whole:                                              # E* = E M^T, a component at a time
            for v in range(6):
                np.dot(Ev[v, a - o:b - o], MT[m, v], Es[v, a - o:b - o])
        for sl in range(a, b):
            energy[order[sl]] = _maps(order[sl], sl - o, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 0)
        if whole:                                              # S~ = S* M
            for v in range(6):
                np.dot(Ss[v, a - o:b - o], M[m, v], St[v, a - o:b - o])
        for sl in range(a, b):
            _maps(order[sl], sl - o, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 1)
            _back(sl - o, order[sl], GK, Fk, St, P[t], fe_all[order[sl]])


@njit()
def _scatter(dofs, force, nbad, energy, fe_all):
    """force (n,) (overwritten) = the sum of the element forces fe_all (E, 3, A); returns (rule points
    with det F <= 0 or non-finite, strain energy [J])."""
    nA = fe_all.shape[2]
    for i in range(force.shape[0]):
        force[i] = 0.0
    bad, total = 0, 0.0
    for e in range(dofs.shape[0]):
        fe = fe_all[e]
        for a in range(nA):
            for i in range(3):
                force[dofs[e, 3 * a + i]] += fe[i, a]
        bad += nbad[e]
        total += energy[e]
    return bad, total


@njit()
def _pass_serial(u, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, force, nbad, first, det_first,
                 energy, x, P, Fk, Ev, Es, Ss, St, fe_all, local):
    """All elements in one chunk (no parallel region) into fe_all (E, 3, A), then the force (n,)."""
    _chunk(0, 1, u, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first, det_first, energy,
           x, P, Fk, Ev, Es, Ss, St, fe_all, local)
    return _scatter(dofs, force, nbad, energy, fe_all)


@njit(parallel=True)
def _pass_parallel(u, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, force, nbad, first, det_first,
                   energy, x, P, Fk, Ev, Es, Ss, St, fe_all, local, nchunk):
    """As :func:`_pass_serial`, the elements in nchunk chunks in parallel (the same sums per element)."""
    for t in prange(nchunk):
        _chunk(t, nchunk, u, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first, det_first,
               energy, x, P, Fk, Ev, Es, Ss, St, fe_all, local)
    return _scatter(dofs, force, nbad, energy, fe_all)


#: the pass's steps, for the Kelvin-Voigt force along k (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_rate`)
front, map_strains, back_force, scatter_forces = _front, _maps, _back, _scatter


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
        # the law as a table: C_q = Ct[ci[e, q]] (a constant law: one row; a laminate: one per ply and
        # fibre angle) and its factors Ct[p] = Lt[p]^T diag(+-1) Lt[p] (one segment layout)
        law = kern.assumed_law
        if law.kind == "constant":
            self.Ct, self.ci = np.ascontiguousarray(np.asarray(law.C, float)[None]), np.zeros(kern.dV.shape, np.int64)
        elif law.kind == "pointwise" and getattr(law.law, "table", None) is not None:
            self.Ct = np.ascontiguousarray(np.asarray(law.law.table, float))
            self.ci = np.ascontiguousarray(np.asarray(law.law.index), dtype=np.int64)
        else:
            raise TypeError(f"the compiled assumed-strain kernels need S = C E laws (one C per point); "
                            f"{type(law.law).__name__} runs on numpy")
        if self.ci.shape != kern.dV.shape:
            raise TypeError(f"law index of shape {self.ci.shape} for the kernels' {kern.dV.shape} points")
        #: the points k checked for det F <= 0: the map rule's (the element's own; under a laminate its two
        #: layers, from which the map is carried to the ply points)
        self.nQc = len(kern.map_rule.points)
        self.C = self.Ct[0] if law.kind == "constant" else None    # the Kelvin-Voigt K, D pass's (constant) law
        self.Lt, self.npos = factor_table(law.law, self.Ct)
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
        T = self.slots = CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
        kp = -(-nK // 4) * 4                                    # the map rows padded to whole vectors
        self.Mp = np.zeros(self.M.shape[:3] + (kp,))
        self.Mp[..., :nK] = self.M
        # the force pass's layout, along the points k (zeros past A and K): G (E, 3, Ap, Kp), F0 (E, 9, Kp)
        nA, ap = kern.nA, -(-kern.nA // 4) * 4
        self.GK = np.zeros((nE, 3, ap, kp))
        self.GK[:, :, :nA, :nK] = self.GT.transpose(0, 2, 3, 1)
        self.F0k = np.zeros((nE, 9, kp))
        self.F0k[:, :, :nK] = self.F0.reshape(nE, nK, 9).transpose(0, 2, 1)
        self.Xp = np.zeros(self.X.shape[:3] + (kp,))
        self.Xp[..., :nK] = self.X
        # the passes' points: the maps' virtual points where they apply (fewer, the same results), else
        # the rule's; Mq (U, 6, nP, Kp), dVq / ciq (E, nP). The numpy path and the Kelvin-Voigt K, D pass
        # (compiled_assumed_viscous) keep the rule's (Mp, dV, ci).
        vp = virtual_points(self.Mp, self.X, self.dV, self.mi, law.kind == "constant")
        if vp is None:
            self.Mq, self.dVq, self.ciq = self.Mp, self.dV, self.ci
        else:
            self.Mq, self.dVq = vp
            self.ciq = np.zeros(self.dVq.shape, np.int64)
        self.nP = self.dVq.shape[1]
        self.off, self.width = segment_starts(self.Lt.shape[1], self.npos, self.nP)
        self.MT = np.ascontiguousarray(self.Mq.transpose(0, 1, 3, 2))                       # (U, 6, Kp, nP)
        used = np.abs(self.Mp).max(axis=(0, 2)) > 0                                       # (6, Kp)
        self.kr = np.zeros((6, 2), np.int64)                   # each component's columns of M, whole vectors
        for v in range(6):
            cols = np.flatnonzero(used[v])
            if cols.size:
                self.kr[v] = cols[0] // 4 * 4, -(-(cols[-1] + 1) // 4) * 4
        # slots sorted by map; blocks (map, first and end slot, by products): a group of elements with one
        # map, those of >= GEMM_MIN elements split into near-equal blocks of <= GEMM_BLOCK
        self.order = np.argsort(self.mi, kind="stable").astype(np.int64)
        start, blocks = np.r_[0, np.cumsum(np.bincount(self.mi, minlength=len(first)))], []
        for m in range(len(first)):
            size = start[m + 1] - start[m]
            cut = np.linspace(start[m], start[m + 1], -(-size // GEMM_BLOCK) + 1).round().astype(np.int64)
            blocks += [(m, c0, c1, size >= GEMM_MIN) for c0, c1 in zip(cut[:-1], cut[1:])]
        self.blocks = np.array(blocks, np.int64).reshape(-1, 4)
        self.work = (np.zeros((T, ap, 3)), np.zeros((T, 9, kp)), np.zeros((nE, 9, kp)), np.zeros((6, nE, kp)),
                     np.zeros((6, nE, self.nP)), np.zeros((6, nE, self.nP)), np.zeros((6, nE, kp)))  # x, P; F, E, E*, S*, S~
        self.fe_all = np.empty((nE, 3, kern.nA))
        self.nbad = np.zeros(nE, np.int64)
        self.first = np.zeros(nE, np.int64)
        self.det = np.zeros(nE)
        self.energy_e = np.zeros(nE)
        self.Ke_all = None                                     # tangent buffers, on the first tangent
        self.last_u = np.full(self.n, np.nan)                  # displacement of the last pass ...
        self.last_energy = np.nan                              # ... and its strain energy [J]
        self.fixed = (self.dofs, self.GK, self.F0k, self.order, self.blocks, self.Mq, self.MT, self.kr, self.cv,
                      self.cs, self.Xp, self.dVq, self.Ct, self.ciq, self.nQc)   # the pass's arguments: u, fixed, force, results
        # a force alone works in each chunk's own buffers of one block (in cache: the whole-mesh ones
        # streamed through memory cost the FNMC-AS force on 512 triangles 2.3 against 1.4 ms between
        # Exudyn's solves); a tangent's force in the whole-mesh ones it reads (results_tangent)
        S = int((self.blocks[:, 2] - self.blocks[:, 1]).max()) if len(self.blocks) else 1
        x, P, Fk, Ev, Es, Ss, St = self.work
        own = (np.zeros((T, S, 9, kp)), np.zeros((T, 6, S, kp)), np.zeros((T, 6, S, self.nP)),
               np.zeros((T, 6, S, self.nP)), np.zeros((T, 6, S, kp)))
        self.results = (self.nbad, self.first, self.det, self.energy_e, x, P, *own, self.fe_all, True)
        self.results_tangent = (self.nbad, self.first, self.det, self.energy_e, x, P, Fk[None], Ev[None], Es[None],
                                Ss[None], St[None], self.fe_all, False)
        self.serial = nE * nQ < compiled.SERIAL_BELOW or numba.config.NUMBA_NUM_THREADS == 1

    def _force(self, u, force, threads, tangent=False):
        """The force pass into force (n,): (inverted points, strain energy); no parallel region on one
        thread or a small mesh (the blocks are the same: only the chunks differ). ``tangent``: F and S~
        kept by slot in self.work for the tangent pass."""
        self.last_u[0] = np.nan
        results = self.results_tangent if tangent else self.results
        if threads == 1 or self.serial:
            return _pass_serial(u, *self.fixed, force, *results)
        previous = numba.set_parallel_chunksize(1)
        try:
            return _pass_parallel(u, *self.fixed, force, *results,
                                  min(CHUNKS_PER_THREAD * threads, self.slots, len(self.blocks)))
        finally:
            numba.set_parallel_chunksize(previous)

    def _done(self, kern, u, nbad, energy):
        if nbad:
            kern.state_all(None, u)                           # the numpy path's own error
            raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain pass found {nbad} "
                                     "inverted point(s) the numpy check did not")      # cannot happen
        self.last_u[:] = u
        self.last_energy = energy

    def run(self, kern, u: np.ndarray, out=None) -> np.ndarray:
        """Force (n,) at the displacement u (into ``out`` when given); keeps the pass's energy."""
        force = np.empty(self.n) if out is None else out
        self._done(kern, u, *self._force(u, force, 1 if self.serial else numba.get_num_threads()))
        return force

    def run_tangent(self, kern, u: np.ndarray):
        """(force (n,), csr data (nnz,)) at the displacement u, in the kernels' fixed pattern."""
        if self.Ke_all is None:                                 # made on the first tangent
            m = 3 * self.nA
            itype = np.int32 if kern.nnz < 2**31 else np.int64
            self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(self.nE, m, m), dtype=itype)
            self.tiles = tangent_layout(self)
            self.tangent_work = tile_buffers(self, self.tiles, self.slots, 1)
            self.Ke_all = np.empty((self.nE, m, m))
        force, data = np.empty(self.n), np.empty(kern.nnz)
        threads = numba.get_num_threads()
        nbad, energy = self._force(u, force, threads, tangent=True)
        if not nbad:
            L = self.tiles
            kp = self.off[self.npos] if self.npos < self.Lt.shape[1] else self.width
            previous = numba.set_parallel_chunksize(1)
            try:
                assumed_tangent_pass(self.order, L.tiles, self.GK, self.GT.shape[1], L.lo, L.w, L.moff, L.Mc, self.cv,
                                     self.cs, L.Xc, self.dVq, self.Lt, self.ciq, self.off, kp,
                                     min(CHUNKS_PER_THREAD * threads, self.slots, len(L.tiles)), self.csr_map, data,
                                     self.work[2], self.work[6], *self.tangent_work, self.Ke_all)
            finally:
                numba.set_parallel_chunksize(previous)
        self._done(kern, u, nbad, energy)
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
    if not (type(u) is np.ndarray and u.dtype == np.float64 and u.flags.c_contiguous):
        u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kern.n,):
        raise ValueError(f"coordinate vector must have shape ({kern.n},), got {u.shape}")
    if out is not None:
        force_buffer(out, kern.n, zero=False)                   # checked here; the pass writes it
    p = _PLANS.get(kern)
    return (p if p is not None else plan(kern)).run(kern, u, out)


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
