"""Compiled (numba) penalty contact law: :func:`~exudyn_ancf_tri.kernels.contact.penalty_forces`
point by point, the same formulas (the numpy function stays the reference it is tested against, to
1e-13, and the path where numba is missing). Measured (issue 25, 836 points, two obstacles, 2-core
EPYC, one thread): the law with its jacobian blocks 3.3 ms (numpy, some 40 array operations on small
arrays) -> tens of microseconds.
"""
from __future__ import annotations

import numpy as np

from exudyn_ancf_tri.kernels.compiled_passes import njit, numba


@njit(fastmath={"contract"})
def penalty_into(g, n, H, v, k, d, mu, delta0, v_eps, delta_d, cap, jacobian, f, A, B):
    """Adds the contact force of every point to f (P, 3) and, with ``jacobian``, df/dx to A and df/dv
    to B (P, 3, 3); arguments as :func:`~exudyn_ancf_tri.kernels.contact.penalty_forces`."""
    for p in range(g.shape[0]):
        pen = -g[p] if g[p] < 0.0 else 0.0
        if pen <= 0.0:
            continue                                           # out of contact: exact zeros
        kp, dp = k[p], d[p]
        if pen < delta0:
            fe, dfe = 0.5 * kp * pen * pen / delta0, kp * pen / delta0
        else:
            fe, dfe = kp * (pen - 0.5 * delta0), kp
        if pen < delta_d:
            w, dw = pen / delta_d, 1.0 / delta_d
        else:
            w, dw = 1.0, 0.0
        n0, n1, n2 = n[p, 0], n[p, 1], n[p, 2]
        v0, v1, v2 = v[p, 0], v[p, 1], v[p, 2]
        gdot = n0 * v0 + n1 * v1 + n2 * v2
        damp = -dp * w * gdot
        capped = damp > cap * fe                               # the damping force at most cap times the elastic
        F = fe + (cap * fe if capped else damp)
        if not F > 0.0:
            continue                                           # clipped: no pull, zero derivatives
        t0, t1, t2 = v0 - gdot * n0, v1 - gdot * n1, v2 - gdot * n2
        s = np.sqrt(t0 * t0 + t1 * t1 + t2 * t2 + v_eps * v_eps)
        ph0, ph1, ph2 = t0 / s, t1 / s, t2 / s
        f[p, 0] += F * (n0 - mu * ph0)
        f[p, 1] += F * (n1 - mu * ph1)
        f[p, 2] += F * (n2 - mu * ph2)
        if not jacobian:
            continue
        nn = (n0, n1, n2)
        ph = (ph0, ph1, ph2)
        Hp = H[p]
        vH = (v0 * Hp[0, 0] + v1 * Hp[1, 0] + v2 * Hp[2, 0], v0 * Hp[0, 1] + v1 * Hp[1, 1] + v2 * Hp[2, 1],
              v0 * Hp[0, 2] + v1 * Hp[1, 2] + v2 * Hp[2, 2])
        if capped:
            a, dwo = (1.0 + cap) * dfe, 0.0
        else:
            a, dwo = dfe - dp * dw * gdot, dp * w
        dFdx = (-a * n0 - dwo * vH[0], -a * n1 - dwo * vH[1], -a * n2 - dwo * vH[2])
        dFdv = (-dwo * n0, -dwo * n1, -dwo * n2)
        for i in range(3):
            for j in range(3):
                A[p, i, j] += nn[i] * dFdx[j] + F * Hp[i, j]
                B[p, i, j] += nn[i] * dFdv[j]
        if mu == 0.0:
            continue
        # d v_t / dx = -(gdot H + n vH^T), d v_t / dv = I - n n^T, d phi / d v_t = (I - phi phi^T) / s
        for i in range(3):
            for j in range(3):
                qx = 0.0
                qv = 0.0
                for l in range(3):
                    Qil = ((1.0 if i == l else 0.0) - ph[i] * ph[l]) / s
                    qx += Qil * -(gdot * Hp[l, j] + nn[l] * vH[j])
                    qv += Qil * ((1.0 if l == j else 0.0) - nn[l] * nn[j])
                A[p, i, j] -= mu * (ph[i] * dFdx[j] + F * qx)
                B[p, i, j] -= mu * (ph[i] * dFdv[j] + F * qv)


def available() -> bool:
    """Whether numba imported (the compiled law can run)."""
    return numba is not None
