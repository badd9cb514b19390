"""Virtual points of the assumed-strain maps: the same energy, force and tangent on fewer points.

The assumed strain of component v at the rule's Q points is E*_v = A_v E_v (A_v = M[v] (Q, K), E_v
at the points k). Where every A_v of a map maps into one r-dimensional space, r < Q (FNMC-AS and
TN1Q-AS: the in-plane and shear components by one projection of rank 15, E_zz's map of rank 6
inside it), the law is one C, there are no cross terms, and the weights of the map's elements are
multiples dV_e = c_e w of one w, then with

    U (Q, r): a basis of the maps' range with U^T diag(w) U = I,   R_v = U^T diag(w) A_v   (r, K)

the energy, the stress carried back to the points k and the tangent's Gram rows are those of r
virtual points of weight c_e and strains z_v = R_v E_v:

    sum_q dV_q E*_q . C E*_q = c_e sum_j z_j . C z_j,    sum_q dV_q A_v[q, k] (C E*_q)_v = c_e (R_v^T (C z)_v)_k

(A_v E_v = U z_v lies in the range, and U^T diag(w) U = I). The map and Gram products shrink by
r / Q (15 / 24 for FNMC-AS); the results are the same to rounding. The compiled passes of
:mod:`~exudyn_ancf_tri.kernels.compiled_assumed` run on these points where :func:`virtual_points`
finds the conditions, else on the rule's own.
"""
from __future__ import annotations

import numpy as np


def virtual_points(Mp: np.ndarray, X: np.ndarray, dV: np.ndarray, mi: np.ndarray, one_law: bool,
                   rtol: float = 1e-12):
    """The virtual points of the maps Mp (U, 6, Q, Kp) (shared by the elements with mi (E,) == m),
    or None where they do not apply (several laws, cross terms X (U, nc, Q, K) with nc > 0, weights
    dV (E, Q) of a map's elements not multiples of one another to ``rtol``, or no fewer points).

    Returns (Rp (U, 6, r, Kp): the maps to the r virtual points, rows past a map's own rank zero;
    dVv (E, r): each element's weight c_e at every virtual point)."""
    nU, _, nQ, kp = Mp.shape
    if not one_law or X.shape[1] or nU == 0:
        return None
    bases, c = [], np.zeros(dV.shape[0])
    for m in range(nU):
        members = np.flatnonzero(mi == m)
        w = dV[members[0]]
        scale = dV[members] @ w / (w @ w)                      # c_e, least squares
        if not np.allclose(dV[members], scale[:, None] * w, rtol=rtol, atol=0.0) or not np.all(w > 0):
            return None
        c[members] = scale
        sw = np.sqrt(w)
        Y = (sw[:, None, None] * Mp[m].transpose(1, 0, 2)).reshape(nQ, -1)       # (Q, 6 Kp) weighted
        Us, s, _ = np.linalg.svd(Y, full_matrices=False)
        r = int(np.sum(s > rtol * s[0])) if s.size and s[0] > 0 else 0
        R = np.einsum("qj,q,vqk->vjk", Us[:, :r], sw, Mp[m])                     # (6, r, Kp)
        back = np.einsum("qj,vjk->vqk", Us[:, :r] / sw[:, None], R)              # U R_v = A_v ?
        if not np.allclose(back, Mp[m], rtol=0.0, atol=1e3 * rtol * max(np.abs(Mp[m]).max(), 1e-300)):
            return None
        bases.append(R)
    r = max(R.shape[1] for R in bases)
    if r >= nQ:
        return None
    Rp = np.zeros((nU, 6, r, kp))
    for m, R in enumerate(bases):
        Rp[m, :, :R.shape[1]] = R
    return Rp, np.repeat(c[:, None], r, axis=1)
