"""Compiled (numba) Kelvin-Voigt force of the assumed-strain kernels along the points k.

The force of :func:`~exudyn_ancf_tri.kernels.compiled_assumed_viscous.assumed_viscoelastic_force`
through the steps of the elastic pass (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed`): the map is
linear, so the stress S* = dV C (E* + eta Edot*) = dV C M (E_k + eta Edot_k) needs nothing but the
rate at the points k, Edot_k = sym(F_k^T Fdot_k), Fdot_k = sum_a v_a G_ka^T, added to E_k in the
front; then the same map products (BLAS on the shared maps), S~, P = F S~ and the force. The pass
returns no strain energy (its E* includes eta Edot*): the energy stays the elastic pass's. Own work
buffers (the elastic plan's are left as they are); blocks as the elastic pass: the result does not
depend on the thread count.
"""
from __future__ import annotations

import numpy as np

from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_assumed import back_force, front, map_strains, scatter_forces
from exudyn_ancf_tri.kernels.compiled_passes import njit, numba, prange

FAST = {"reassoc", "contract"}


@njit(fastmath=FAST, inline="always")
def _front_rate(e, sl, u, v, dofs, GK, F0, nQ, eta, x, xd, Fd, Fk, Ev):
    """As compiled_assumed's front, with Ev = E + eta Edot (Voigt, engineering shears); Fd (9, Kp):
    Fdot along k (work). An element at rest (v == 0 on it) skips the rate."""
    res = front(e, sl, u, dofs, GK, F0, nQ, x, Fk, Ev)
    nA, kp = dofs.shape[1] // 3, GK.shape[3]
    moving = False
    for a in range(nA):
        for i in range(3):
            xd[a, i] = v[dofs[e, 3 * a + i]]
            moving = moving or xd[a, i] != 0.0
    if not moving:
        return res
    for J in range(3):                                         # Fdot rows (0..2, J) along k
        for k in range(kp):
            Fd[J, k] = 0.0
            Fd[3 + J, k] = 0.0
            Fd[6 + J, k] = 0.0
        for a in range(0, GK.shape[2], 4):
            xa, xb, xc, xe = xd[a, 0], xd[a + 1, 0], xd[a + 2, 0], xd[a + 3, 0]
            ya, yb, yc, ye = xd[a, 1], xd[a + 1, 1], xd[a + 2, 1], xd[a + 3, 1]
            za, zb, zc, ze = xd[a, 2], xd[a + 1, 2], xd[a + 2, 2], xd[a + 3, 2]
            for k in range(kp):
                ga, gb, gc, ge = GK[e, J, a, k], GK[e, J, a + 1, k], GK[e, J, a + 2, k], GK[e, J, a + 3, k]
                Fd[J, k] += xa * ga + xb * gb + xc * gc + xe * ge
                Fd[3 + J, k] += ya * ga + yb * gb + yc * gc + ye * ge
                Fd[6 + J, k] += za * ga + zb * gb + zc * gc + ze * ge
    for k in range(kp):                                        # E += eta sym(F^T Fdot)
        f00, f01, f02, f10, f11, f12, f20, f21, f22 = (Fk[sl, 0, k], Fk[sl, 1, k], Fk[sl, 2, k], Fk[sl, 3, k],
                                                       Fk[sl, 4, k], Fk[sl, 5, k], Fk[sl, 6, k], Fk[sl, 7, k], Fk[sl, 8, k])
        d00, d01, d02, d10, d11, d12, d20, d21, d22 = (Fd[0, k], Fd[1, k], Fd[2, k], Fd[3, k], Fd[4, k],
                                                       Fd[5, k], Fd[6, k], Fd[7, k], Fd[8, k])
        Ev[0, sl, k] += eta * (f00 * d00 + f10 * d10 + f20 * d20)
        Ev[1, sl, k] += eta * (f01 * d01 + f11 * d11 + f21 * d21)
        Ev[2, sl, k] += eta * (f02 * d02 + f12 * d12 + f22 * d22)
        Ev[3, sl, k] += eta * (f01 * d02 + f11 * d12 + f21 * d22 + f02 * d01 + f12 * d11 + f22 * d21)
        Ev[4, sl, k] += eta * (f00 * d02 + f10 * d12 + f20 * d22 + f02 * d00 + f12 * d10 + f22 * d20)
        Ev[5, sl, k] += eta * (f00 * d01 + f10 * d11 + f20 * d21 + f01 * d00 + f11 * d10 + f21 * d20)
    return res


@njit(fastmath=FAST)
def _chunk_rate(t, nchunk, u, v, eta, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first,
                det_first, x, xd, Fd, P, Fk, Ev, Es, Ss, St, fe_all):
    """The blocks of chunk t (of nchunk), as compiled_assumed's chunk with the rate in the front."""
    nb = blocks.shape[0]
    for j in range(nb * t // nchunk, nb * (t + 1) // nchunk):
        m, a, b, whole = blocks[j, 0], blocks[j, 1], blocks[j, 2], blocks[j, 3] != 0
        for sl in range(a, b):
            e = order[sl]
            nbad[e], first[e], det_first[e] = _front_rate(e, sl, u, v, dofs, GK, F0, nQc, eta, x[t], xd[t],
                                                          Fd[t], Fk, Ev)
        if whole:                                              # T* = T M^T, a component at a time
            for c in range(6):
                np.dot(Ev[c, a:b], MT[m, c], Es[c, a:b])
        for sl in range(a, b):                                 # (the energy of T*: not kept)
            map_strains(order[sl], sl, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 0)
        if whole:                                              # S~ = S* M
            for c in range(6):
                np.dot(Ss[c, a:b], M[m, c], St[c, a:b])
        for sl in range(a, b):
            map_strains(order[sl], sl, whole, m, M, kr, cv, cs, X, dV, Ct, ci, Ev, Es, Ss, St, 1)
            back_force(sl, order[sl], GK, Fk, St, P[t], fe_all[order[sl]])


@njit()
def _rate_serial(u, v, eta, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, force, nbad, first, det_first,
                 energy, x, xd, Fd, P, Fk, Ev, Es, Ss, St, fe_all):
    """All elements in one chunk, then the force (n,); returns the inverted rule points."""
    _chunk_rate(0, 1, u, v, eta, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first, det_first,
                x, xd, Fd, P, Fk, Ev, Es, Ss, St, fe_all)
    return scatter_forces(dofs, force, nbad, energy, fe_all)[0]


@njit(parallel=True)
def _rate_parallel(u, v, eta, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, force, nbad, first,
                   det_first, energy, x, xd, Fd, P, Fk, Ev, Es, Ss, St, fe_all, nchunk):
    """As :func:`_rate_serial`, the blocks in nchunk chunks in parallel (the same sums per element)."""
    for t in prange(nchunk):
        _chunk_rate(t, nchunk, u, v, eta, dofs, GK, F0, order, blocks, M, MT, kr, cv, cs, X, dV, Ct, ci, nQc, nbad, first,
                    det_first, x, xd, Fd, P, Fk, Ev, Es, Ss, St, fe_all)
    return scatter_forces(dofs, force, nbad, energy, fe_all)[0]


class RateWork:
    """The work buffers of the pass for one compiled_assumed plan p."""

    def __init__(self, p):
        T, nE, nQ = p.slots, p.nE, p.nP                     # the passes' points (compiled_assumed)
        ap, kp = p.GK.shape[2], p.GK.shape[3]
        self.buffers = (np.zeros((T, ap, 3)), np.zeros((T, ap, 3)), np.zeros((T, 9, kp)), np.zeros((T, 9, kp)),
                        np.zeros((nE, 9, kp)), np.zeros((6, nE, kp)), np.zeros((6, nE, nQ)), np.zeros((6, nE, nQ)),
                        np.zeros((6, nE, kp)), np.empty((nE, 3, p.nA)))  # x, xd, Fdot, P; F, T, T*, S*, S~; forces
        self.nbad, self.first, self.det = np.zeros(nE, np.int64), np.zeros(nE, np.int64), np.zeros(nE)
        self.energy = np.zeros(nE)                             # stays zero: the pass keeps no energy


def rate_force(p, w: RateWork, u, v, eta: float, force, threads: int) -> int:
    """The Kelvin-Voigt force into force (n,) (overwritten) at u, v (n,) contiguous float64; returns the
    rule points with det F <= 0 or non-finite. No parallel region on one thread or a small mesh."""
    res = (w.nbad, w.first, w.det, w.energy)
    if threads == 1 or p.serial:
        return _rate_serial(u, v, float(eta), *p.fixed, force, *res, *w.buffers)
    previous = numba.set_parallel_chunksize(1)
    try:
        return _rate_parallel(u, v, float(eta), *p.fixed, force, *res, *w.buffers,
                              min(CHUNKS_PER_THREAD * threads, p.slots, len(p.blocks)))
    finally:
        numba.set_parallel_chunksize(previous)


#: the front with the rate, for the Kelvin-Voigt jacobian (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_jacobian`)
front_rate = _front_rate
