"""Straight-configuration geometry of triangles (Secs. 2-3) and parallelograms.

Everything is vectorized over elements: vertex arrays have shape (E, 3, 3)
(element, vertex, xyz) for triangles and (E, 4, 3) for quads. Units: metres.

Triangle (paper notation):
    director  w = W/2 (v21 x v31)/|v21 x v31|                      Eq. (4)
    vertex matrix V = [[1 1 1 0], [v1 v2 v3 w]]  (4 x 4)           Eq. (7)
    V^-1 = (1/V) [C | L]   (V = det V = area x thickness)          Eq. (8)
    d(xi, eta, zeta, chi)/dx = L / V = N / V                        Eqs. (9)-(12)
Node transformations T^1, T^2, T^3 (Eqs. 16-19) map the Cartesian gradients
(r_x, r_y, r_z) of a corner node to its volume gradients along the two element
sides through it and along w. The element transformation T (Eqs. 20, 28) is
block diagonal; kernels use its scalar form (each block without the 3x3
identity factor), since ``T_full = kron(T_scalar, I3)``.
"""
from __future__ import annotations

import numpy as np


def _as_vertices(vertices: np.ndarray, n: int) -> np.ndarray:
    v = np.asarray(vertices, dtype=float)
    if v.ndim == 2:
        v = v[None]
    if v.ndim != 3 or v.shape[1:] != (n, 3):
        raise ValueError(f"vertices must have shape (E, {n}, 3) or ({n}, 3), got {np.shape(vertices)}")
    if not np.all(np.isfinite(v)):
        raise ValueError("vertices contain non-finite coordinates")
    return v


def unit_normal(edge_a: np.ndarray, edge_b: np.ndarray) -> np.ndarray:
    """Unit normal of the plane of two edge vectors (E, 3) -> (E, 3)."""
    n = np.cross(edge_a, edge_b)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def triangle_director(vertices: np.ndarray, thickness) -> np.ndarray:
    """Eq. (4): w = W/2 * unit normal of the mid-surface. (E, 3, 3) -> (E, 3)."""
    v = _as_vertices(vertices, 3)
    W = np.broadcast_to(np.asarray(thickness, float), v.shape[:1])
    return 0.5 * W[:, None] * unit_normal(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])


def vertex_matrix(vertices: np.ndarray, thickness) -> np.ndarray:
    """Eq. (7): the 4 x 4 vertex matrix V per element. Returns (E, 4, 4)."""
    v = _as_vertices(vertices, 3)
    w = triangle_director(v, thickness)
    V = np.zeros((len(v), 4, 4))
    V[:, 0, :3] = 1.0
    V[:, 1:, :3] = np.swapaxes(v, 1, 2)   # columns are v1, v2, v3
    V[:, 1:, 3] = w
    return V


def vertex_cofactors(vertices: np.ndarray, thickness) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. (8): (det V (E,), C (E, 4), L = N (E, 4, 3)) with V^-1 = [C | L] / det V."""
    V = vertex_matrix(vertices, thickness)
    det = np.linalg.det(V)
    adj = np.linalg.inv(V) * det[:, None, None]
    return det, adj[:, :, 0], adj[:, :, 1:]


def volume_coordinates(points: np.ndarray, vertices: np.ndarray, thickness) -> np.ndarray:
    """Eq. (9): (xi, eta, zeta, chi) of Cartesian ``points`` (E, 3) in element e's triangle.

    ``vertices`` (E, 3, 3) and ``points`` (E, 3) pair up element by element.
    """
    det, C, L = vertex_cofactors(vertices, thickness)
    x = np.asarray(points, float).reshape(-1, 3)
    return (C + np.einsum("eij,ej->ei", L, x)) / det[:, None]


def triangle_param_gradients(vertices: np.ndarray, thickness) -> tuple[np.ndarray, np.ndarray]:
    """d(xi, eta, zeta, chi)/dx = N / V (E, 4, 3) and the volume V (E,), Eqs. (10)-(12)."""
    det, _, L = vertex_cofactors(vertices, thickness)
    return L / det[:, None, None], det


def triangle_corner_directions(vertices: np.ndarray, thickness) -> np.ndarray:
    """Directions of the volume gradients at the three corners (Eqs. 16-19).

    Returns (E, 3 corners, 3 directions, 3 xyz): corner 1 (v21, v31, w),
    corner 2 (v32, v12, w), corner 3 (v13, v23, w), where v_ij = v_i - v_j.
    """
    v = _as_vertices(vertices, 3)
    w = triangle_director(v, thickness)
    d = np.empty((len(v), 3, 3, 3))
    for k, (i, j) in enumerate([(1, 2), (2, 0), (0, 1)]):
        d[:, k, 0] = v[:, i] - v[:, k]
        d[:, k, 1] = v[:, j] - v[:, k]
        d[:, k, 2] = w
    return d


def node_transformation(directions: np.ndarray) -> np.ndarray:
    """Eq. (18)-(19): scalar node block [[1,0,0,0],[0,d1],[0,d2],[0,d3]] (..., 4, 4).

    ``directions`` (..., 3, 3): rows d1, d2, d3. ``kron(block, I3)`` is the
    paper's 12 x 12 matrix T^k acting on [r, r_x, r_y, r_z].
    """
    d = np.asarray(directions, float)
    T = np.zeros(d.shape[:-2] + (4, 4))
    T[..., 0, 0] = 1.0
    T[..., 1:, 1:] = d
    return T


def full_transformation(T_scalar: np.ndarray) -> np.ndarray:
    """kron(T_scalar, I3): the paper's T (36 x 36 for TN1/TN2, 39 x 39 for FNMC)."""
    T = np.asarray(T_scalar, float)
    return np.einsum("...ab,ij->...aibj", T, np.eye(3)).reshape(
        T.shape[:-2] + (3 * T.shape[-2], 3 * T.shape[-1]))


# ------------------------------------------------------------ parallelograms
def quad_frame(vertices: np.ndarray, thickness) -> tuple[np.ndarray, np.ndarray]:
    """Affine map x = v1 + xi v21 + eta v41 + chi w of a parallelogram element.

    Returns A (E, 3, 3) with columns (v21, v41, w) and d(xi, eta, chi)/dx = A^-1.
    Raises if the four vertices (counter-clockwise) are not a parallelogram.
    """
    v = _as_vertices(vertices, 4)
    scale = np.linalg.norm(v[:, 2] - v[:, 0], axis=-1)
    gap = np.linalg.norm(v[:, 2] - v[:, 1] - v[:, 3] + v[:, 0], axis=-1)
    bad = np.flatnonzero(gap > 1e-9 * scale)
    if bad.size:
        raise ValueError(f"quad element(s) {bad[:10].tolist()} are not parallelograms "
                         "(the rectangular plate needs v3 = v2 + v4 - v1)")
    W = np.broadcast_to(np.asarray(thickness, float), v.shape[:1])
    e1, e2 = v[:, 1] - v[:, 0], v[:, 3] - v[:, 0]
    w = 0.5 * W[:, None] * unit_normal(e1, e2)
    A = np.stack([e1, e2, w], axis=-1)
    return A, np.linalg.inv(A)
