"""Checks of what a user passes to the multibody functions: points (3,) [m] of the straight
mesh, Exudyn object indices and mesh coordinate indices. Each returns the checked value or
raises a ValueError that names the argument and shows the value."""
from __future__ import annotations

import numpy as np


def is_index(item) -> bool:
    """An Exudyn ObjectIndex or an integer (not a bool, not a float)."""
    return (type(item).__name__ == "ObjectIndex" or isinstance(item, (int, np.integer))) and not isinstance(item, bool)


def as_point(point, name: str) -> np.ndarray:
    """A finite point (3,) [m] of the straight mesh, or a ValueError naming ``name`` and the value."""
    try:
        p = np.asarray(point, float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a point [x, y, z], got {point!r}") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        hint = " (a 2-D [x, y]: add z, e.g. [x, y, 0.0])" if p.shape == (2,) else ""
        raise ValueError(f"{name} must be a finite point [x, y, z] of shape (3,), got {np.asarray(point).tolist()}{hint}")
    return p


def coordinate_indices(coordinates, n: int, name: str) -> np.ndarray:
    """Mesh coordinate indices (K,) checked to be integers in 0..n-1 (no negative wrap-around)."""
    c = np.atleast_1d(np.asarray(coordinates))
    if c.size and (c.dtype.kind not in "iu" and not (c.dtype.kind == "f" and np.all(np.mod(c, 1) == 0))):
        raise ValueError(f"{name}: coordinates must be integer mesh coordinate indices, got {c.ravel()[:10].tolist()}")
    c = c.astype(np.int64).ravel()
    bad = c[(c < 0) | (c >= n)]
    if bad.size:
        raise ValueError(f"{name}: coordinate index {bad[:10].tolist()} out of range: the mesh has "
                         f"coordinates 0..{n - 1} (negative indices are not accepted)")
    return c
