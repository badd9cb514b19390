"""Quadrature tables for the reference cells (tables only, no element logic).

Conventions (the kernels rely on them):

* triangle cell: points are volume coordinates ``(xi, eta, zeta, chi)`` with
  ``xi + eta + zeta = 1`` and ``chi`` in [-1, 1]; triangle weights sum to 1/2
  and the thickness weights to 2, so all weights sum to 1 and
  ``int_V f dV = V * sum_k w_k f(p_k)`` with ``V = det(V)`` = area x thickness.
* quad cell: points are ``(xi, eta, chi)`` with ``xi, eta`` in [0, 1]; weights
  sum to 2 (unit square x [-1, 1]), and ``int_V f dV = |det A| sum_k w_k f``
  with ``A = dx/d(xi, eta, chi)`` = (area x thickness) / 2.

A :class:`Rule` stores the points and weights of one cell.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Rule:
    """Quadrature rule on a reference cell.

    points: (Q, 4) ``(xi, eta, zeta, chi)`` for triangles, (Q, 3) ``(xi, eta, chi)`` for quads.
    weights: (Q,).
    """
    name: str
    cell: str
    points: np.ndarray
    weights: np.ndarray

    @property
    def npoints(self) -> int:
        return len(self.weights)


# ---------------------------------------------------------------- 1D Gauss
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre rule on [-1, 1] (exact to degree 2n-1)."""
    x, w = np.polynomial.legendre.leggauss(n)
    return x, w


# ------------------------------------------------------- triangle rules (area)
# Each: (barycentric points (n, 3), weights (n,) summing to 1/2).

# Paper, Table 2: 12 points, degree 6 (printed to 15 digits; the rows below are
# the table's rows a ... l in its order).
_T2_A, _T2_B = 0.063089014491502, 0.873821971016996
_T2_C, _T2_D, _T2_E = 0.053145049844817, 0.636502499121399, 0.310352451033784
_T2_F, _T2_G = 0.249286745170910, 0.501426509658179
_T2_WA, _T2_WB, _T2_WJ = 0.025422453185104, 0.041425537809187, 0.058393137863189
TABLE2_TRIANGLE = (
    np.array([
        [_T2_A, _T2_B, _T2_A],   # a
        [_T2_C, _T2_D, _T2_E],   # b
        [_T2_C, _T2_E, _T2_D],   # c
        [_T2_A, _T2_A, _T2_B],   # d
        [_T2_E, _T2_C, _T2_D],   # e
        [_T2_D, _T2_C, _T2_E],   # f
        [_T2_B, _T2_A, _T2_A],   # g
        [_T2_D, _T2_E, _T2_C],   # h
        [_T2_E, _T2_D, _T2_C],   # i
        [_T2_F, _T2_G, _T2_F],   # j
        [_T2_F, _T2_F, _T2_G],   # k
        [_T2_G, _T2_F, _T2_F],   # l
    ]),
    np.array([_T2_WA, _T2_WB, _T2_WB, _T2_WA, _T2_WB, _T2_WB,
              _T2_WA, _T2_WB, _T2_WB, _T2_WJ, _T2_WJ, _T2_WJ]),
)
# Table 2's thickness points: chi = +-1/sqrt(3), weight 1.
TABLE2_CHI = 0.577350269189626


def _symmetric_orbit(a: float) -> np.ndarray:
    """The three points (1-2a, a, a) and permutations."""
    b = 1.0 - 2.0 * a
    return np.array([[b, a, a], [a, b, a], [a, a, b]])


def triangle_rule(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Symmetric triangle rule exact to ``degree``: (bary (n, 3), weights summing to 1/2).

    degree 1: centroid; 2: 3 points; 4: 6 points (Dunavant); 6: Table 2.
    Higher degrees use the collapsed (conical) Gauss product rule.
    """
    if degree <= 1:
        return np.array([[1 / 3, 1 / 3, 1 / 3]]), np.array([0.5])
    if degree == 2:
        return _symmetric_orbit(1 / 6), np.full(3, 1 / 6)
    if degree <= 4:
        pts = np.vstack([_symmetric_orbit(0.445948490915965),
                         _symmetric_orbit(0.091576213509771)])
        w = np.r_[np.full(3, 0.223381589678011), np.full(3, 0.109951743655322)] / 2
        return pts, w
    if degree <= 6:
        return TABLE2_TRIANGLE
    return collapsed_gauss_triangle(degree // 2 + 1)


def collapsed_gauss_triangle(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Conical product rule with n x n points, exact to degree 2n-1 (reference use)."""
    x, w = gauss_legendre(n)
    u, wu = (x + 1) / 2, w / 2
    # Gauss-Jacobi in v would be tighter; a plain Gauss rule of n+1 points on the
    # collapsed direction stays exact to 2n-1 after the (1-v) Jacobian factor.
    xv, wv = gauss_legendre(n + 1)
    v, wv = (xv + 1) / 2, wv / 2
    U, V = np.meshgrid(u, v, indexing="ij")
    W = np.outer(wu, wv) * (1 - V)
    eta = U * (1 - V)
    zeta = V
    xi = 1 - eta - zeta
    return np.c_[xi.ravel(), eta.ravel(), zeta.ravel()], W.ravel()


# ------------------------------------------------------------ rule builders
def triangle_prism_rule(area_degree: int, n_thickness: int, name: str | None = None) -> Rule:
    """Product of a triangle rule (exact to ``area_degree``) and a Gauss rule in chi."""
    bary, wa = triangle_rule(area_degree)
    chi, wc = gauss_legendre(n_thickness)
    if area_degree == 6 and n_thickness == 2:
        chi = np.array([TABLE2_CHI, -TABLE2_CHI])  # exactly as printed, + layer first
    pts = np.array([[*b, c] for c in chi for b in bary])
    w = np.array([wb * wcc for wcc in wc for wb in wa])
    return Rule(name or f"triangle deg{area_degree} x {n_thickness}", "triangle", pts, w)


def table2() -> Rule:
    """The paper's Table 2: 12 triangle points x 2 thickness points (24 in all)."""
    return triangle_prism_rule(6, 2, name="Table 2 (12 x 2)")


def quad_rule(n_inplane: int, n_thickness: int) -> Rule:
    """Gauss product rule on the unit square x [-1, 1]."""
    x, w = gauss_legendre(n_inplane)
    u, wu = (x + 1) / 2, w / 2
    chi, wc = gauss_legendre(n_thickness)
    pts = np.array([[a, b, c] for c in chi for b in u for a in u])
    wts = np.array([wa * wb * wcc for wcc in wc for wb in wu for wa in wu])
    return Rule(f"Gauss {n_inplane}x{n_inplane} x {n_thickness}", "quad", pts, wts)
