"""The Regge-interpolated membrane strain (SNQ-RM's remedy): Neunteufel and Schoeberl 2021's remedy
of membrane locking, in ANCF's Green-Lagrange setting.

The thickness mean E_m of the membrane strain, as covariant components on the straight triangle,
E_cov = T^T E_loc T (T = R^T J0 E2^T: the local shell frame's components of the straight plane's
axes, :func:`~.fields.mid_surface_T`), is replaced by the Regge field of degree k (P_k per element)
with the same tangential strains t.E_cov.t at the k + 1 Gauss points of each edge and the same
moments of E_cov against P_(k-1) (k = 1: the element means); the bending part (E(+c) - E(-c)) / 2
stays compatible. The tangential strain along an edge depends only on that edge's coordinates, so
neighbours share the edge constraints (k = 1: 1.5 x 2 + 3 per element against the element-wise
P1's 9). On FNMC / TN1Q it has spurious zero-energy modes (validation/assumed_candidates.py).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.kernels.assumed.fields import (MEMBRANE, FixedMap, PointStrains, Strategy, layer_bending,
                                                    mid_surface_T, monomials, point_T, straight_frame)

#: the edges of a triangle, opposite corners 0, 1, 2
EDGES = ((1, 2), (2, 0), (0, 1))


def _voigt_basis() -> np.ndarray:
    """S (3, 2, 2): the symmetric 2 x 2 tensors of the Voigt components xx, yy, xy (= yx = 1)."""
    S = np.zeros((3, 2, 2))
    S[0, 0, 0] = S[1, 1, 1] = 1.0
    S[2, 0, 1] = S[2, 1, 0] = 1.0
    return S


def _covariant(T) -> np.ndarray:
    """(..., 2, 2, 3): covariant components (i, j) of the local Voigt strain (xx, yy, 2xy) through T."""
    return np.stack([T[..., 0, :, None] * T[..., 0, None, :], T[..., 1, :, None] * T[..., 1, None, :],
                     (T[..., 0, :, None] * T[..., 1, None, :] + T[..., 1, :, None] * T[..., 0, None, :]) / 2],
                    axis=-1)


@dataclass(frozen=True, eq=False)
class ReggeData:
    """A built Regge field: degree k, coef (E, m, 3 basis, 3 source, K) of the field's monomials
    from the compatible membrane strains at all points, E2 (E, 2, 3) the straight planes."""
    degree: int
    coef: np.ndarray
    E2: np.ndarray

    @functools.cached_property
    def flat(self) -> np.ndarray:
        """coef as (E, m 3 basis, 3 source K): the field's coefficients from the membrane strains
        (source-major) by one matrix product per element."""
        E, m, b, s, K = self.coef.shape
        return np.ascontiguousarray(self.coef.reshape(E, m * b, s * K))


@dataclass(frozen=True)
class ReggeMembrane(Strategy):
    """The membrane strain's Regge interpolant of ``degree`` k (1: SNQ-RM's; 2 is a study candidate)."""

    degree: int = 1

    def __post_init__(self):
        if int(self.degree) not in (1, 2):
            raise ValueError(f"membrane_tying: Regge degree 1 or 2, got {self.degree!r}")

    @property
    def components(self) -> tuple:
        return MEMBRANE

    def build(self, kern, fmap: FixedMap) -> ReggeData:
        nE, nQ, Qp, k, pts = kern.nE, fmap.nQ, fmap.Qp, int(self.degree), fmap.pts
        g = (np.polynomial.legendre.leggauss(k + 1)[0] + 1) / 2
        bary = np.array([(1 - s) * np.eye(3)[a] + s * np.eye(3)[b] for a, b in EDGES for s in g])   # (3(k+1), 3)
        nT = len(bary)
        tie = np.array([[*p, c] for c in fmap.chi for p in bary])            # (2 nT, 4), layer-major
        K0 = fmap.append_points(tie)[0]
        E2, w, _ = straight_frame(kern.mesh)
        Tq = np.tile(mid_surface_T(kern, pts[:Qp, :3], E2), (1, 2, 1, 1))   # (E, Q, 2, 2)
        Tt = np.tile(mid_surface_T(kern, bary, E2), (1, 2, 1, 1))           # (E, 2 nT, 2, 2)
        Cq, Ct = _covariant(Tq), _covariant(Tt)
        tk = np.stack([w[:, b] - w[:, a] for a, b in EDGES], axis=1)          # (E, 3, 2)
        tk = tk / np.linalg.norm(tk, axis=-1, keepdims=True)
        S = _voigt_basis()
        W = fmap.weights()
        W = W / W.sum(axis=1, keepdims=True)                                  # (E, Qp)
        pick = [(0, 0), (1, 1), (0, 1)]
        Pk_t, Pk_q = monomials(bary, k), monomials(pts[:Qp], k)               # P_k at tying / rule points
        Pm_q = monomials(pts[:Qp], k - 1)                                     # P_(k-1): the interior moments
        m, mi = Pk_q.shape[1], Pm_q.shape[1]
        n = 3 * m                                                             # psi_(m b) = phi_m S_b
        # A[i, j] = dof_i(psi_j) (straight-plane components)
        A = np.zeros((nE, n, n))
        tSt = np.einsum("eki,bij,ekj->ekb", tk, S, tk)                        # (E, 3 edges, 3 basis)
        for t in range(nT):
            A[:, t] = (Pk_t[t][:, None] * tSt[:, t // (k + 1)][:, None, :]).reshape(nE, n)
        for c, (i, j) in enumerate(pick):
            for r in range(mi):
                A[:, nT + mi * c + r] = np.einsum("ep,pm,b->emb", W * Pm_q[:, r], Pk_q, S[:, i, j]).reshape(nE, n)
        # dofs from the compatible strains: Dm[e, dof, source comp, point in K]
        nK = fmap.nK
        Dm = np.zeros((nE, n, 3, nK))
        ttC = np.einsum("eki,etijs,ekj->etks", tk, Ct, tk)                    # (E, 2 nT, 3 edges, 3)
        for t in range(nT):
            for lay in range(2):
                Dm[:, t, :, K0 + nT * lay + t] = ttC[:, nT * lay + t, t // (k + 1)] / 2   # thickness mean
        for c, (i, j) in enumerate(pick):
            for r in range(mi):
                wr = (W * Pm_q[:, r])[:, :, None]
                Dm[:, nT + mi * c + r, :, :Qp] = (wr * Cq[:, :Qp, i, j]).swapaxes(1, 2) / 2
                Dm[:, nT + mi * c + r, :, Qp:nQ] = (wr * Cq[:, Qp:, i, j]).swapaxes(1, 2) / 2
        coef = np.linalg.solve(A, Dm.reshape(nE, n, -1)).reshape(nE, m, 3, 3, nK)   # (E, m, b, s, K)
        # field at the rule points, straight-plane tensor (E, Q, 2, 2, s, K), back to local Voigt
        Pall = np.concatenate([Pk_q, Pk_q])                                   # (Q, m)
        Ecov = np.einsum("qa,bij,eabsk->eqijsk", Pall, S, coef)
        Ti = np.linalg.inv(Tq)                                                # E_loc = T^-T E_cov T^-1
        Eloc = np.einsum("eqia,eqijsk,eqjb->eqabsk", Ti, Ecov, Ti)
        R = np.stack([Eloc[:, :, 0, 0], Eloc[:, :, 1, 1], 2 * Eloc[:, :, 0, 1]], axis=2)   # (E, Q, 3 out, 3 s, K)
        bend = layer_bending(nQ)                                              # (Q, Q)
        for o, vo in enumerate(MEMBRANE):
            fmap.M[vo] = R[:, :, o, o]
            fmap.M[vo, :, :, :nQ] += bend
            for si, vs in enumerate(MEMBRANE):
                if si != o:
                    fmap.cross.append((vo, vs, np.ascontiguousarray(R[:, :, o, si])))
        return ReggeData(k, coef, E2)

    def strain(self, kern, data: ReggeData, ps: PointStrains) -> None:
        inv, els = ps.pair_inv, ps.els
        # the field's coefficients per element first (e, m 3 basis), then its values at the pairs
        flat = data.flat if len(els) == len(data.flat) else data.flat[els]
        src = np.ascontiguousarray(ps.Eall[..., list(MEMBRANE)].swapaxes(1, 2)).reshape(len(els), -1, 1)
        Y = (flat @ src)[..., 0]                                                           # (e, m 3)
        V = ps.table(("regge-map", id(data)), lambda: self.output_map(kern, data, ps))      # (U, 3, m 3)
        Eloc = np.einsum("uoj,uj->uo", V, Y[inv])                                          # (U, 3) xx, yy, 2 xy
        v = list(MEMBRANE)
        ps.E[:, v] = ps.expand(Eloc, (ps.Ep[:, v] - ps.Em[:, v]) / 2)

    @staticmethod
    def output_map(kern, data: ReggeData, ps: PointStrains) -> np.ndarray:
        """(U, 3, m 3): the local Voigt membrane strain (xx, yy, 2 xy) at the in-plane pairs from
        the field's coefficients Y (m, 3 basis) of their element: T^-T (sum phi_m S_b Y_mb) T^-1."""
        S = _voigt_basis()
        phi = monomials(ps.pairs, data.degree)                                              # (U, m)
        Ti = np.linalg.inv(point_T(kern, ps.els[ps.pair_inv], ps.pairs, data.E2))           # (U, 2, 2)
        TST = np.einsum("uia,bij,ujc->ubac", Ti, S, Ti)                                     # (U, 3 b, 2, 2)
        V = np.stack([TST[..., 0, 0], TST[..., 1, 1], 2 * TST[..., 0, 1]], axis=1)          # (U, 3 out, 3 b)
        return np.einsum("um,uob->uomb", phi, V).reshape(len(phi), 3, -1)
