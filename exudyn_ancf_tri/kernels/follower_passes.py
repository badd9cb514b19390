"""The follower pressure's per-call passes (for
:class:`~exudyn_ancf_tri.kernels.load_vectors.FollowerPressure`): force and load stiffness on
tables and a csr pattern set up once, in numpy (the reference: batched products over
(element, point)) and compiled (numba: one loop over (element, point), scattered straight into
the output vector / the csr data, no temporaries that scale with the mesh). Both compute, per
element e and mid-surface point p (S elements, Q points, A shape functions),

    x_ea   = base_ea + v[idx_ea]            nodal 3-vectors (A, 3); idx < 0: v contributes 0
    r1, r2 = sum_a G1_pa x_a, sum_a G2_pa x_a
    f_a   -= scale w_pa (r1 x r2)                            w = wA N (S, Q, A) [m^2]
    K_ac  += scale [s_ac]x,  s_ac = sum_p w_pa (G1_pc r2 - G2_pc r1)    ([s]x y = s x y)

(d(r1 x r2)/dx_c = -[r2]x G1_c + [r1]x G2_c and the skew map is linear.) ``rows`` (S, A, 3):
output index of each element coordinate (< 0: not an output); the pattern's ``kidx``
(S, A, A, 6): index of block entry (a, c, i, k), row (a, i), column (c, k), in the csr data for
the off-diagonal (i, k) = 01, 02, 10, 12, 20, 21 (nnz: left out, a spare entry past the data;
i = k is exactly zero).
"""
from __future__ import annotations

import os

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels.compiled_passes import available, njit

__all__ = ["FollowerPasses", "follower_backend", "follower_force", "follower_stiffness"]

#: flat positions 01, 02, 10, 12, 20, 21 of a 3 x 3 block: the entries of a skew block [s]x
OFF_DIAGONAL = np.array([1, 2, 3, 5, 6, 7])


class FollowerPasses:
    """Force and stiffness passes of the tables G1, G2, w (S, Q, A) and output rows (S, A, 3)
    of ``m`` outputs; the csr pattern (``nnz`` entries, sorted: all element blocks' kept entries
    but the blocks' diagonals, zero in a skew block, so Exudyn adds a third fewer triplets) and the numpy path's constant halves w_pa G_pc are set up here, once.
    backend: "compiled" or "numpy" (see :func:`follower_backend`)."""

    def __init__(self, G1, G2, w, rows, m: int, backend: str):
        S, Q, A = w.shape
        self.G1, self.G2, self.w = (np.ascontiguousarray(a, float) for a in (G1, G2, w))
        self.rows, self.m, self.backend = np.ascontiguousarray(rows, np.int64), int(m), backend
        self._NG1 = np.einsum("eqa,eqc->eacq", self.w, self.G1).reshape(S, A * A, Q)    # numpy path
        self._NG2 = np.einsum("eqa,eqc->eacq", self.w, self.G2).reshape(S, A * A, Q)
        ld = self.rows
        self._frow = ld.ravel()
        self._fkeep = self._frow >= 0
        r = np.broadcast_to(ld[:, :, None, :, None], (S, A, A, 3, 3)).ravel()
        c = np.broadcast_to(ld[:, None, :, None, :], (S, A, A, 3, 3)).ravel()
        diagonal = np.broadcast_to(np.eye(3, dtype=bool), (S, A, A, 3, 3)).ravel()    # [s]x: zero there
        self._kkeep = (r >= 0) & (c >= 0) & ~diagonal
        uniq, self._kmap = np.unique(r[self._kkeep] * m + c[self._kkeep], return_inverse=True)
        kidx = np.full(r.size, len(uniq), np.int32)                     # left out: the spare entry nnz
        kidx[self._kkeep] = self._kmap
        self.kidx = np.ascontiguousarray(kidx.reshape(S, A, A, 9)[..., OFF_DIAGONAL])     # (S, A, A, 6)
        pr, pc = np.divmod(uniq, m)
        self.indptr = np.r_[0, np.cumsum(np.bincount(pr, minlength=m))].astype(np.int32)
        self.indices = pc.astype(np.int32)
        self.nnz = len(uniq)

    def force(self, base, v, idx, scale: float, out: np.ndarray) -> np.ndarray:
        """out (m,) = scale f at x = base (S, A, 3) + v[idx] (idx (S, A, 3) >= 0 here)."""
        if self.backend == "compiled":
            follower_force(base, v, idx, self.G1, self.G2, self.w, self.rows, float(scale), out)
            return out
        r1, r2 = self._tangents(base, v, idx)
        fe = -scale * np.matmul(self.w.transpose(0, 2, 1), np.cross(r1, r2))           # (S, A, 3)
        out[:] = np.bincount(self._frow[self._fkeep], fe.ravel()[self._fkeep], minlength=self.m)
        return out

    def stiffness(self, base, v, idx, scale: float) -> sp.csr_matrix:
        """scale K (m, m) csr at x = base + v[idx], in the fixed pattern (a new matrix)."""
        if self.backend == "compiled":
            data = np.empty(self.nnz + 1)
            follower_stiffness(base, v, idx, self.G1, self.G2, self.w, self.kidx, float(scale), data)
            data = data[:-1]
        else:
            r1, r2 = self._tangents(base, v, idx)
            s = scale * (self._NG1 @ r2 - self._NG2 @ r1)                               # (S, A*A, 3)
            data = np.bincount(self._kmap, _skew(s).ravel()[self._kkeep], minlength=self.nnz)
        return sp.csr_matrix((data, self.indices.copy(), self.indptr.copy()), shape=(self.m, self.m))

    def _tangents(self, base, v, idx):
        x = base + v[idx]                                                             # (S, A, 3)
        return np.matmul(self.G1, x), np.matmul(self.G2, x)                           # (S, Q, 3) each


def follower_backend(mesh_or_kernels, backend=None) -> str:
    """"compiled" or "numpy" from a requested backend: "auto" (compiled where numba imports),
    "compiled" (an error without numba) or "numpy"; None: the kernels' own ``backend``, else
    the environment's EXUDYN_ANCF_TRI_BACKEND, else "auto"."""
    if backend is None:
        backend = getattr(mesh_or_kernels, "backend", None) or os.environ.get("EXUDYN_ANCF_TRI_BACKEND", "auto")
    if backend not in ("auto", "numpy", "compiled"):
        raise ValueError(f"backend must be 'auto', 'numpy' or 'compiled', got {backend!r}")
    if backend == "compiled" and not available():
        raise RuntimeError("backend 'compiled' needs numba, which did not import")
    return "compiled" if backend != "numpy" and available() else "numpy"


def _skew(v: np.ndarray) -> np.ndarray:
    """[v]x (..., 3, 3) with [v]x w = v x w."""
    z = np.zeros(v.shape[:-1])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


# reassociation and contraction (FMA) let LLVM vectorize the sums along the shape functions
@njit(fastmath={"reassoc", "contract"})
def _tangents(e, base, v, idx, G1, G2, xT, r1, r2):
    """xT (3, A) of element e (x transposed: the sums run along A), r1, r2 (Q, 3) at its points."""
    Q, A = G1.shape[1], G1.shape[2]
    for a in range(A):
        for i in range(3):
            j = idx[e, a, i]
            xT[i, a] = base[e, a, i] + (v[j] if j >= 0 else 0.0)
    for p in range(Q):
        for i in range(3):
            s = 0.0
            t = 0.0
            for a in range(A):
                s += G1[e, p, a] * xT[i, a]
                t += G2[e, p, a] * xT[i, a]
            r1[p, i] = s
            r2[p, i] = t


@njit(fastmath={"reassoc", "contract"})
def follower_force(base, v, idx, G1, G2, w, rows, scale, out):
    """out (m,) = scale f: zeroed here, then the element vectors scattered in (see module)."""
    S, Q, A = G1.shape
    xT = np.empty((3, A))
    feT = np.empty((3, A))
    r1 = np.empty((Q, 3))
    r2 = np.empty((Q, 3))
    out[:] = 0.0
    for e in range(S):
        _tangents(e, base, v, idx, G1, G2, xT, r1, r2)
        feT[:] = 0.0
        for p in range(Q):
            c0 = r1[p, 1] * r2[p, 2] - r1[p, 2] * r2[p, 1]
            c1 = r1[p, 2] * r2[p, 0] - r1[p, 0] * r2[p, 2]
            c2 = r1[p, 0] * r2[p, 1] - r1[p, 1] * r2[p, 0]
            for a in range(A):
                wa = w[e, p, a]
                feT[0, a] += wa * c0
                feT[1, a] += wa * c1
                feT[2, a] += wa * c2
        for a in range(A):
            for i in range(3):
                k = rows[e, a, i]
                if k >= 0:
                    out[k] -= scale * feT[i, a]


@njit(fastmath={"reassoc", "contract"})
def follower_stiffness(base, v, idx, G1, G2, w, kidx, scale, data):
    """data (nnz + 1,) = scale K in the fixed csr pattern, data[:nnz] (zeroed here, then summed,
    see module); kidx (S, A, A, 6) int32: the data index of block entries 01, 02, 10, 12, 20, 21
    (the diagonal of a skew block is zero), entries left out pointing at the spare data[nnz]."""
    S, Q, A = G1.shape
    xT = np.empty((3, A))
    r1 = np.empty((Q, 3))
    r2 = np.empty((Q, 3))
    M = np.empty((Q, 3 * A))                 # M_p(c, i) = G1_pc r2_pi - G2_pc r1_pi
    sa = np.empty(3 * A)                     # s_a(c, i) = sum_p w_pa M_p(c, i)
    data[:] = 0.0
    for e in range(S):
        _tangents(e, base, v, idx, G1, G2, xT, r1, r2)
        for p in range(Q):
            for c in range(A):
                g1, g2 = G1[e, p, c], G2[e, p, c]
                for i in range(3):
                    M[p, 3 * c + i] = g1 * r2[p, i] - g2 * r1[p, i]
        for a in range(A):
            sa[:] = 0.0
            for p in range(Q):
                wa = scale * w[e, p, a]
                for j in range(3 * A):
                    sa[j] += wa * M[p, j]
            for c in range(A):
                s0, s1, s2 = sa[3 * c], sa[3 * c + 1], sa[3 * c + 2]
                data[kidx[e, a, c, 0]] -= s2
                data[kidx[e, a, c, 1]] += s1
                data[kidx[e, a, c, 2]] += s2
                data[kidx[e, a, c, 3]] -= s0
                data[kidx[e, a, c, 4]] -= s1
                data[kidx[e, a, c, 5]] += s0
