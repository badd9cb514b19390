"""Compiled (numba) Kelvin-Voigt jacobian J = a K + b D of the assumed-strain kernels.

With F' = (a + b eta) F + a eta Fdot at the rule's and the tying points k (the map is linear):

    J_e = sum_(v,q) s_v R1[(a,i), (v,q)] R2[(b,j), (v,q)] + a (sum_k G_ka . S~_k G_kb) delta_ij,
    R1 = sqrt(dV_q) Lt M B(F_k),   R2 = sqrt(dV_q) Lt M B(F'_k)

(S~ = M^T dV C (E* + eta Edot*), the total stress). Two steps: the Kelvin-Voigt front of
:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_rate` (F, Fdot, S~ at the points; the shared maps by
BLAS), then the tiles of :mod:`~exudyn_ancf_tri.kernels.compiled_assumed_tangent`: B(F) and B(F')
side by side in one map product per component, one non-symmetric Gram product per element.

``rate_tol`` > 0 (the time-step callbacks: :data:`~exudyn_ancf_tri.kernels.viscous.JACOBIAN_RATE_TOL`): an element whose rate
eta max_k |Fdot_k| (entries) is below it keeps J's symmetric part only, R2 = (a + b eta) R1:
the dropped a eta B*^T C Bdot* is at most rate_tol of the kept (a + b eta) B*^T C B*
(|B*| ~ |F| ~ 1). That matrix is Newton's iteration matrix, the residual stays exact: measured
(issue 23, TN1Q-AS + Kelvin-Voigt 1e-4 on the 64-triangle cantilever of benchmarks/feature_costs.py)
7.44 -> 7.64 force calls a step and a jacobian at the elastic tangent's cost. ``rate_tol`` = 0
(the default of ``kern.viscoelastic_jacobian``): J exactly. Elements (tiles) in parallel into
per-element buffers, then one serial scatter: the result does not depend on the thread count.
Numpy reference: ``AssumedStrainKernels.viscoelastic_jacobian`` (with the same ``rate_tol``).
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import compiled_assumed
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_assumed import map_strains
from exudyn_ancf_tri.kernels.compiled_assumed_rate import front_rate
from exudyn_ancf_tri.kernels.compiled_assumed_tangent import (TileLayout, gram_rows, geometric_rows, map_columns,
                                                              scatter_elements, strain_columns, tile_buffers)
from exudyn_ancf_tri.kernels.compiled_jacobian import gram_full
from exudyn_ancf_tri.kernels.compiled_passes import gram_tiles, njit, numba, prange

FAST = {"reassoc", "contract"}


@njit(fastmath=FAST)
def _front_chunk(t, nchunk, u, v, eta, rate_tol, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad,
                 first, det_first, exact, x, xd, Fd, Fk, Ev, Es, Ss, St):
    """The blocks of chunk t (of nchunk): F (Fk), Fdot (Fd) and the total S~ (St) by slot; exact[e]:
    the element keeps its rate terms (it moves and eta max |Fdot| >= rate_tol)."""
    nb, nA, kp = blocks.shape[0], dofs.shape[1] // 3, GK.shape[3]
    for j in range(nb * t // nchunk, nb * (t + 1) // nchunk):
        m, a, b, whole = blocks[j, 0], blocks[j, 1], blocks[j, 2], blocks[j, 3] != 0
        for sl in range(a, b):
            e = order[sl]
            for r in range(9):                                 # an element at rest leaves Fd as it is
                for k in range(kp):
                    Fd[sl, r, k] = 0.0
            nbad[e], first[e], det_first[e] = front_rate(e, sl, u, v, dofs, GK, F0, nQc, eta, x[t], xd[t],
                                                         Fd[sl], Fk, Ev)
            rate = 0.0
            for r in range(9):
                for k in range(kp):
                    rate = max(rate, abs(Fd[sl, r, k]))
            exact[e] = rate > 0.0 and eta * rate >= rate_tol
        if whole:                                              # T* = T M^T, a component at a time
            for c in range(6):
                np.dot(Ev[c, a:b], MT[m, c], Es[c, a:b])
        for sl in range(a, b):
            map_strains(order[sl], sl, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 0)
        if whole:                                              # S~ = S* M
            for c in range(6):
                np.dot(Ss[c, a:b], M[m, c], St[c, a:b])
        for sl in range(a, b):
            map_strains(order[sl], sl, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 1)


@njit(fastmath=FAST)
def _tile_jacobian(j, tiles, order, exact, GK, nK, lo, w, moff, Mc, cv, cs, Xc, dV, Lt, ci, off, kp, c1, c2, ag, Fk, Fd,
                   St, Bf, Sf, tmp, Bh, Bh2, Gq, SG, Ke_all):
    """J_e of tile j's elements into Ke_all[e]: B(F) and, for the exact ones, B(F') in one product."""
    m, s0, s1 = tiles[j, 0], tiles[j, 1], tiles[j, 2]
    nA, nQ = Gq.shape[0], dV.shape[1]
    mm = 3 * nA
    two = False
    for sl in range(s0, s1):
        two = two or exact[order[sl]]
    W = 2 * mm if two else mm
    N = (s1 - s0) * W
    for sl in range(s0, s1):
        strain_columns(order[sl], GK, nA, Fk[sl], 1.0, Fd[sl], 0.0, nK, (sl - s0) * W, N, Bf)
        if two:
            strain_columns(order[sl], GK, nA, Fk[sl], c1, Fd[sl], c2, nK, (sl - s0) * W + mm, N, Bf)
    map_columns(m, N, nQ, lo, w, moff, Mc, cv, cs, Xc, Bf, Sf, tmp)
    for sl in range(s0, s1):
        e = order[sl]
        geometric_rows(e, sl, GK, nK, St, ag, Gq, SG)
        if exact[e]:
            gram_rows(e, (sl - s0) * W, N, nQ, mm, Sf, dV, Lt, ci, off, 1.0, Bh)
            gram_rows(e, (sl - s0) * W + mm, N, nQ, mm, Sf, dV, Lt, ci, off, 1.0, Bh2)
            gram_full(nA, Bh, Bh2, kp, False, Gq, SG, Ke_all[e])
        else:                                                  # R2 = c1 R1: sqrt(c1) R1 in a symmetric Gram
            gram_rows(e, (sl - s0) * W, N, nQ, mm, Sf, dV, Lt, ci, off, np.sqrt(c1), Bh)
            gram_tiles(nA, Bh, kp, Gq, SG, Ke_all[e])


@njit(parallel=True)
def assumed_jacobian_pass(u, v, eta, rate_tol, a, b, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc,
                          tiles, nK, lo, w, moff, Mc, Xc, Lt, off, kp, nchunk, csr_map, data, nbad, first, det_first,
                          exact, x, xd, Fd, Fk, Ev, Es, Ss, St, Bf, Sf, tmp, Bh, Bh2, Gq, SG, Ke_all):
    """J = a K + b D of all elements into the csr data (nnz,) (overwritten); returns the number of rule
    points with det F <= 0 or non-finite (then data is not written)."""
    nbk, nT = blocks.shape[0], tiles.shape[0]
    cb = min(nchunk, nbk)
    for t in prange(cb):
        _front_chunk(t, cb, u, v, eta, rate_tol, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad,
                     first, det_first, exact, x, xd, Fd, Fk, Ev, Es, Ss, St)
    bad = 0
    for e in range(nbad.shape[0]):
        bad += nbad[e]
    if bad:
        return bad
    ct = min(nchunk, nT)
    for t in prange(ct):
        for j in range(nT * t // ct, nT * (t + 1) // ct):
            _tile_jacobian(j, tiles, order, exact, GK, nK, lo, w, moff, Mc, cv, cs, Xc, dV, Lt, ci, off, kp,
                           a + b * eta, a * eta, a, Fk, Fd, St, Bf[t], Sf[t], tmp[t], Bh[t], Bh2[t], Gq[t], SG[t],
                           Ke_all)
    scatter_elements(csr_map, Ke_all, data)
    return 0


class _Buffers:
    """Work buffers of :func:`assumed_jacobian_pass` for one plan (made once)."""

    def __init__(self, kern, p):
        T, nE, nQ, m = p.slots, p.nE, p.nP, 3 * p.nA
        ap, kp = p.GK.shape[2], p.GK.shape[3]
        self.layout = TileLayout(p)
        self.front = (np.zeros((T, ap, 3)), np.zeros((T, ap, 3)), np.zeros((nE, 9, kp)), np.zeros((nE, 9, kp)),
                      np.zeros((6, nE, kp)), np.zeros((6, nE, nQ)), np.zeros((6, nE, nQ)), np.zeros((6, nE, kp)))
        Bf, Sf, tmp, Bh, Gq, SG = tile_buffers(p, self.layout, T, 2)
        self.tiles = (Bf, Sf, tmp, Bh, np.zeros_like(Bh), Gq, SG)
        self.Ke_all = np.empty((nE, m, m))
        itype = np.int32 if kern.nnz < 2**31 else np.int64
        self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(nE, m, m), dtype=itype)
        self.nbad, self.first, self.det = np.zeros(nE, np.int64), np.zeros(nE, np.int64), np.zeros(nE)
        self.exact = np.zeros(nE, np.bool_)


_BUFFERS = weakref.WeakKeyDictionary()                         # AssumedStrainKernels -> _Buffers


def assumed_viscoelastic_jacobian(kern, u, v, eta: float, a: float, b: float, rate_tol: float = 0.0) -> sp.csr_matrix:
    """J = a K + b D csr (n, n) of an AssumedStrainKernels' Kelvin-Voigt force (K = -dQ/du, D = -dQ/dv)
    at the displacement u (n,) and coordinate velocities v (n,), eta [s], in the kernels' fixed csr
    pattern: equals the numpy ``kern.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b, rate_tol=rate_tol)``
    (rate_tol: module docstring; 0: exactly a K + b D)."""
    p = compiled_assumed.plan(kern)                            # S = C_q E laws: the rate's C0 is C_q
    u = np.ascontiguousarray(u, dtype=float)
    v = np.ascontiguousarray(v, dtype=float)
    for name, arr in (("coordinate", u), ("velocity", v)):
        if arr.shape != (p.n,):
            raise ValueError(f"{name} vector must have shape ({p.n},), got {arr.shape}")
    bf = _BUFFERS.get(kern)
    if bf is None:
        bf = _BUFFERS[kern] = _Buffers(kern, p)
    L = bf.layout
    data = np.empty(kern.nnz)
    threads = numba.get_num_threads()
    one = threads == 1 or p.serial
    nchunk = 1 if one else min(CHUNKS_PER_THREAD * threads, p.slots)
    kp = p.off[p.npos] if p.npos < p.Lt.shape[1] else p.width
    previous = numba.set_parallel_chunksize(1)
    if one and threads > 1:
        numba.set_num_threads(1)
    try:
        nbad = assumed_jacobian_pass(u, v, float(eta), float(rate_tol), float(a), float(b), *p.fixed, L.tiles,
                                     p.GT.shape[1], L.lo, L.w, L.moff, L.Mc, L.Xc, p.Lt, p.off, kp, nchunk,
                                     bf.csr_map, data, bf.nbad, bf.first, bf.det, bf.exact, *bf.front, *bf.tiles,
                                     bf.Ke_all)
    finally:
        numba.set_parallel_chunksize(previous)
        if one and threads > 1:
            numba.set_num_threads(threads)
    if nbad:
        kern.state_all(None, u)                                # the numpy path's own error
        raise FloatingPointError(f"{kern.element.name}: compiled assumed-strain Kelvin-Voigt pass found {nbad} "
                                 "inverted point(s) the numpy check did not")      # cannot happen
    indptr, indices = kern.csr_pattern[:2]
    return sp.csr_matrix((data, indices.copy(), indptr.copy()), shape=(kern.n, kern.n))
