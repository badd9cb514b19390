"""The compiled (numba) tangent of the assumed-strain kernels: B* = M B by matrix products over tiles
of elements that share a map, then Gram products per element.

After a force pass of :mod:`~exudyn_ancf_tri.kernels.compiled_assumed` (F in Fk (E, 9, Kp) rows (i, J)
along the points k, S~ in St (6, E, Kp), both by slot), the elements of a tile (at most
:data:`TILE` slots with one map m) put their strain operators B_k,v = dE_k,v/dx (6, K, 3A) side by side
as the columns of one matrix per component v, and one BLAS product per component maps them all:
B*_v (Q, N) = M[m, v] (Q, w_v) B_v (w_v, N) over the w_v points k that component v uses (+ cross terms
X B_s). The rows Bh[(a,i), off[r] + q] = sqrt(dV_q) (Lt B*_q)_r (C = Lt^T diag(+-1) Lt) then give

    K_e = Bh^T Bh + (sum_k G_ka . S~_k G_kb) I3                           (the elastic tangent)

(:func:`~exudyn_ancf_tri.kernels.compiled_passes.gram_tiles`: upper block triangle mirrored, exactly
symmetric). A second field per element (the Kelvin-Voigt jacobian of
:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_jacobian`: B(Fdot) beside B(F)) rides in the same
products. Tiles in parallel (numba prange over chunks) into per-element buffers, then one serial
scatter: the result does not depend on the thread count.

Measured (issue 23, 2-core AVX2 EPYC, 1 thread, FNMC-AS 128 triangles, ``kern.force_and_tangent``):
the element-by-element map walk this replaces took 8.1 ms, the tiles 4.3 ms (see
benchmarks/RESULTS.md, assumed_kernels).
"""
from __future__ import annotations

import numpy as np

from exudyn_ancf_tri.kernels.compiled_passes import gram_tiles, njit, prange

#: slots per tile: the columns of one map product (TILE x 3A per field); 4 keeps a tile's operators
#: (6 x K x 4 x 2 x 40 doubles for FNMC-AS with its rate field) in a core's L2 cache
TILE = 4
FAST = {"reassoc", "contract"}


class TileLayout:
    """The tiles of a compiled_assumed plan p and each component's map columns, made once.

    tiles (T, 3) int64: (map, first slot, end slot); lo, w (6,): the first point k and the number of
    points k component v's map uses; Mc (U, sum w Q): M[m, v, :, lo:lo + w] flat, component v at moff[v]."""

    def __init__(self, p):
        nK = p.GT.shape[1]
        used = np.abs(p.Mq[:, :, :, :nK]).max(axis=(0, 2)) > 0                   # (6, K)
        self.lo, self.w = np.zeros(6, np.int64), np.zeros(6, np.int64)
        for v in range(6):
            cols = np.flatnonzero(used[v])
            if cols.size:
                self.lo[v], self.w[v] = cols[0], cols[-1] + 1 - cols[0]
        self.moff = np.r_[0, np.cumsum(self.w * p.nP)].astype(np.int64)
        U = p.Mq.shape[0]
        self.Mc = np.zeros((U, max(int(self.moff[-1]), 1)))
        for v in range(6):
            blockv = p.Mq[:, v, :, self.lo[v]:self.lo[v] + self.w[v]]            # (U, nP, w)
            self.Mc[:, self.moff[v]:self.moff[v + 1]] = blockv.reshape(U, -1)
        self.Xc = np.ascontiguousarray(p.Xp[:, :, :, :nK])                         # (U, nc, Q, K)
        tiles = []
        for m, a, b, _ in p.blocks:
            for s0 in range(a, b, TILE):
                tiles.append((m, s0, min(s0 + TILE, b)))
        self.tiles = np.array(tiles, np.int64).reshape(-1, 3)


@njit(fastmath=FAST)
def strain_columns(e, GK, nA, F, c1, Fd, c2, nK, col, N, Bf):
    """B_k,v of c1 F + c2 Fd (F, Fd (9, Kp) rows (i, J) along k; Fd unread where c2 == 0) into the
    columns col .. col + 3A of Bf (6, K N) (row k of component v at v, k N), GK (E, 3, Ap, Kp)."""
    for k in range(nK):
        base = k * N + col
        for a in range(nA):
            g0, g1, g2 = GK[e, 0, a, k], GK[e, 1, a, k], GK[e, 2, a, k]
            for i in range(3):
                if c2 != 0.0:
                    f0 = c1 * F[3 * i, k] + c2 * Fd[3 * i, k]
                    f1 = c1 * F[3 * i + 1, k] + c2 * Fd[3 * i + 1, k]
                    f2 = c1 * F[3 * i + 2, k] + c2 * Fd[3 * i + 2, k]
                else:
                    f0, f1, f2 = c1 * F[3 * i, k], c1 * F[3 * i + 1, k], c1 * F[3 * i + 2, k]
                c = base + 3 * a + i
                Bf[0, c] = f0 * g0
                Bf[1, c] = f1 * g1
                Bf[2, c] = f2 * g2
                Bf[3, c] = f1 * g2 + f2 * g1
                Bf[4, c] = f0 * g2 + f2 * g0
                Bf[5, c] = f0 * g1 + f1 * g0


@njit(fastmath=FAST)
def map_columns(m, N, nQ, lo, w, moff, Mc, cv, cs, Xc, Bf, Sf, tmp):
    """Sf[v, :nQ N] (Q, N) = M[m, v, :, lo:lo + w] B_v[lo:lo + w] (+ sum of the cross terms X B_s): one
    matrix product (BLAS) per component over the N columns of Bf (6, K N)."""
    for v in range(6):
        out = Sf[v, :nQ * N].reshape((nQ, N))
        if w[v] == 0:
            out[:, :] = 0.0
            continue
        Mv = Mc[m, moff[v]:moff[v + 1]].reshape((nQ, w[v]))
        Bv = Bf[v, lo[v] * N:(lo[v] + w[v]) * N].reshape((w[v], N))
        np.dot(Mv, Bv, out)
    nK = Xc.shape[3]
    for j in range(cv.shape[0]):                               # cross terms: B*_t += X B_s
        t = tmp[:nQ * N].reshape((nQ, N))
        np.dot(Xc[m, j], Bf[cs[j], :nK * N].reshape((nK, N)), t)
        out = Sf[cv[j], :nQ * N].reshape((nQ, N))
        out += t


@njit(fastmath=FAST)
def gram_rows(e, col, N, nQ, m, Sf, dV, Lt, ci, off, scale, Bh):
    """Bh[c, off[r] + q] = scale sqrt(dV_q) sum_v L[r, v] B*_v[q, col + c] for the 3A columns c, with
    L = Lt[ci[e, q]] (R, 6) the factor of the point's C (Lt (P, R, 6))."""
    for q in range(nQ):
        sw = scale * np.sqrt(dV[e, q])
        base = q * N + col
        L = Lt[ci[e, q]]
        s0, s1, s2 = Sf[0, base:base + m], Sf[1, base:base + m], Sf[2, base:base + m]
        s3, s4, s5 = Sf[3, base:base + m], Sf[4, base:base + m], Sf[5, base:base + m]
        for r in range(L.shape[0]):
            l0, l1, l2 = sw * L[r, 0], sw * L[r, 1], sw * L[r, 2]
            l3, l4, l5 = sw * L[r, 3], sw * L[r, 4], sw * L[r, 5]
            cq = off[r] + q
            for c in range(m):
                Bh[c, cq] = l0 * s0[c] + l1 * s1[c] + l2 * s2[c] + l3 * s3[c] + l4 * s4[c] + l5 * s5[c]


@njit(fastmath=FAST)
def geometric_rows(e, sl, GK, nK, St, scale, Gq, SG):
    """Gq / SG[a, J K + k] = G_kaJ / scale (S~_k G_ka)_J (S~ = St[:, sl] (6, Kp), dV in)."""
    nA = Gq.shape[0]
    for k in range(nK):
        s0, s1, s2 = scale * St[0, sl, k], scale * St[1, sl, k], scale * St[2, sl, k]
        s3, s4, s5 = scale * St[3, sl, k], scale * St[4, sl, k], scale * St[5, sl, k]
        for a in range(nA):
            h0, h1, h2 = GK[e, 0, a, k], GK[e, 1, a, k], GK[e, 2, a, k]
            Gq[a, k], Gq[a, nK + k], Gq[a, 2 * nK + k] = h0, h1, h2
            SG[a, k] = s0 * h0 + s5 * h1 + s4 * h2
            SG[a, nK + k] = s5 * h0 + s1 * h1 + s3 * h2
            SG[a, 2 * nK + k] = s4 * h0 + s3 * h1 + s2 * h2


@njit(fastmath=FAST)
def _tile_tangent(j, tiles, order, GK, nK, lo, w, moff, Mc, cv, cs, Xc, dV, Lt, ci, off, kp, Fk, St,
                  Bf, Sf, tmp, Bh, Gq, SG, Ke_all):
    """The elastic tangents of tile j's elements into Ke_all[e] (3A, 3A)."""
    m, s0, s1 = tiles[j, 0], tiles[j, 1], tiles[j, 2]
    nA, nQ = Gq.shape[0], dV.shape[1]
    mm = 3 * nA
    N = (s1 - s0) * mm
    for sl in range(s0, s1):
        strain_columns(order[sl], GK, nA, Fk[sl], 1.0, Fk[sl], 0.0, nK, (sl - s0) * mm, N, Bf)
    map_columns(m, N, nQ, lo, w, moff, Mc, cv, cs, Xc, Bf, Sf, tmp)
    for sl in range(s0, s1):
        e = order[sl]
        gram_rows(e, (sl - s0) * mm, N, nQ, mm, Sf, dV, Lt, ci, off, 1.0, Bh)
        geometric_rows(e, sl, GK, nK, St, 1.0, Gq, SG)
        gram_tiles(nA, Bh, kp, Gq, SG, Ke_all[e])


@njit(parallel=True)
def assumed_tangent_pass(order, tiles, GK, nK, lo, w, moff, Mc, cv, cs, Xc, dV, Lt, ci, off, kp, nchunk, csr_map, data,
                         Fk, St, Bf, Sf, tmp, Bh, Gq, SG, Ke_all):
    """The tangent of all elements (tiles in nchunk chunks; work buffers with a leading chunk axis) into
    Ke_all (E, 3A, 3A), then one serial scatter into the csr data (nnz,) (overwritten)."""
    nT, m = tiles.shape[0], Ke_all.shape[1]
    for t in prange(nchunk):
        for j in range(nT * t // nchunk, nT * (t + 1) // nchunk):
            _tile_tangent(j, tiles, order, GK, nK, lo, w, moff, Mc, cv, cs, Xc, dV, Lt, ci, off, kp, Fk, St,
                          Bf[t], Sf[t], tmp[t], Bh[t], Gq[t], SG[t], Ke_all)
    scatter_elements(csr_map, Ke_all, data)


@njit()
def scatter_elements(csr_map, Ke_all, data):
    """data (nnz,) (overwritten) = the sum of the element matrices Ke_all (E, 3A, 3A) at csr_map."""
    m = Ke_all.shape[1]
    for i in range(data.shape[0]):
        data[i] = 0.0
    for e in range(Ke_all.shape[0]):
        for r in range(m):
            row, k = csr_map[e, r], Ke_all[e, r]
            for c in range(m):
                data[row[c]] += k[c]


def tile_buffers(p, layout: TileLayout, chunks: int, fields: int):
    """Work buffers of the tile passes: (Bf, Sf, tmp, Bh, Gq, SG), each with a leading chunk axis;
    ``fields`` operators per element (1: the tangent, 2: with the rate's)."""
    nA, nQ, nK = p.nA, p.nP, p.GT.shape[1]
    N = TILE * 3 * nA * fields
    k3 = -(-3 * nK // 4) * 4
    return (np.zeros((chunks, 6, nK * N)), np.zeros((chunks, 6, nQ * N)), np.zeros((chunks, nQ * N)),
            np.zeros((chunks, 3 * nA, p.width)), np.zeros((chunks, nA, k3)), np.zeros((chunks, nA, k3)))
