"""Sparse matrix operations of the time-step path that allocate nothing per call.

``out -= A @ x`` for a csr ``A`` (Rayleigh's alpha M in the force callback) and the active
sub-pattern of the kernels' fixed csr pattern (the jacobian of a body with pinned coordinates):
scipy's ``A @ x`` and ``K[active][:, active]`` build new arrays at every call; here the pattern
work is done once and a call only gathers, scales and adds data arrays.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels.compiled_passes import available, njit


@njit()
def _subtract_product(indptr, indices, data, x, out):
    for r in range(indptr.shape[0] - 1):
        acc = 0.0
        for j in range(indptr[r], indptr[r + 1]):
            acc += data[j] * x[indices[j]]
        out[r] -= acc


def subtract_product(A: sp.csr_matrix, x: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out -= A @ x in place (A csr (m, k), x (k,), out (m,) float64); no array is allocated
    where numba is installed (else scipy's product, which allocates one). Returns out."""
    if available():
        _subtract_product(A.indptr, A.indices, A.data, x, out)
    else:                                                    # pragma: no cover - without numba
        out -= A @ x
    return out


class SubPattern:
    """The rows and columns ``keep`` of matrices in one fixed csr pattern, as data gathers.

    indptr (n + 1,), indices (nnz,): the pattern (sorted column indices in each row, as the
    kernels' ``csr_pattern``); keep (m,): the kept coordinates, increasing. ``take(data)`` gives
    the (nnz_sub,) data of the submatrix, ``matrix(data)`` a csr (m, m) with the sub-pattern,
    ``aligned(A)`` the data of another csr A (m, m) whose entries all lie in the sub-pattern.
    """

    def __init__(self, indptr: np.ndarray, indices: np.ndarray, keep: np.ndarray):
        n = len(indptr) - 1
        self.indptr, self.indices, self.n = np.asarray(indptr), np.asarray(indices), n
        new = np.full(n, -1, np.int64)
        new[keep] = np.arange(len(keep))
        rows = np.repeat(np.arange(n), np.diff(self.indptr))
        mask = (new[rows] >= 0) & (new[self.indices] >= 0)
        self.select = np.flatnonzero(mask)                       # positions in the full data
        sub_rows = new[rows[self.select]]
        self.sub_indices = new[self.indices[self.select]].astype(np.int32)
        self.sub_indptr = np.r_[0, np.cumsum(np.bincount(sub_rows, minlength=len(keep)))].astype(np.int32)
        self.m = len(keep)
        self._keys = sub_rows.astype(np.int64) * self.m + self.sub_indices   # sorted (row, column)

    def matches(self, A: sp.csr_matrix) -> bool:
        """Whether A (n, n) has exactly this fixed pattern."""
        return (A.shape == (self.n, self.n) and A.nnz == len(self.indices)
                and np.array_equal(A.indptr, self.indptr) and np.array_equal(A.indices, self.indices))

    def take(self, data: np.ndarray) -> np.ndarray:
        """(nnz_sub,) data of the kept submatrix from the full pattern's data (nnz,)."""
        return data[self.select]

    def matrix(self, data: np.ndarray) -> sp.csr_matrix:
        """csr (m, m) of sub-pattern data (nnz_sub,) (index arrays copied: a caller may edit it in place)."""
        return sp.csr_matrix((data, self.sub_indices.copy(), self.sub_indptr.copy()), shape=(self.m, self.m))

    def aligned(self, A: sp.csr_matrix) -> np.ndarray | None:
        """Data (nnz_sub,) of the csr A (m, m) in the sub-pattern, or None where A has an entry outside it."""
        A = sp.csr_matrix(A)
        A.sum_duplicates()
        rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
        keys = rows.astype(np.int64) * self.m + A.indices
        pos = np.searchsorted(self._keys, keys)
        if A.shape != (self.m, self.m) or np.any(pos >= len(self._keys)) or np.any(self._keys[np.minimum(pos, len(self._keys) - 1)] != keys):
            return None
        out = np.zeros(len(self._keys))
        np.add.at(out, pos, A.data)
        return out
