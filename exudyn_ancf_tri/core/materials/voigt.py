"""Voigt notation used throughout: the order xx, yy, zz, yz, xz, xy of symmetric 3 x 3 tensors.

Strains in Voigt form carry engineering shears (2 E_ij), stresses the tensor components.
"""
from __future__ import annotations

import numpy as np

#: Voigt order used throughout: (i, j) index pairs of xx, yy, zz, yz, xz, xy
VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))


def to_voigt(T: np.ndarray) -> np.ndarray:
    """Symmetric tensors (..., 3, 3) -> tensor components (..., 6) in VOIGT order."""
    return np.stack([T[..., i, j] for i, j in VOIGT], axis=-1)


def voigt_strain(strain: np.ndarray) -> np.ndarray:
    """Green-Lagrange strain (..., 3, 3) -> Voigt (..., 6) with engineering shears."""
    return to_voigt(strain) * np.array([1, 1, 1, 2, 2, 2])


def from_voigt_stress(Sv: np.ndarray) -> np.ndarray:
    """Voigt stress (..., 6) -> symmetric tensor (..., 3, 3)."""
    S = np.empty(Sv.shape[:-1] + (3, 3))
    for k, (i, j) in enumerate(VOIGT):
        S[..., i, j] = S[..., j, i] = Sv[..., k]
    return S
