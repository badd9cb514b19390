"""Rigid triangle meshes fixed in space as penalty-contact obstacles, and the vectorized
point-triangle closest point they (and the plate-plate pairs of
:mod:`exudyn_ancf_tri.kernels.contact_pairs`) are built on.

:func:`closest_points` takes P points and P triangles (one triangle per point, any pairing)
and returns the closest point, its barycentric weights and which feature it lies on: the
face (0), a vertex (1, 2, 3 = a, b, c) or an edge (4, 5, 6 = ab, bc, ca). It projects onto
the triangle's plane and, where the projection falls outside, takes the nearest of the three
clamped edge points: numpy only, no loop over points.

:class:`TriangleMesh` is an :class:`~exudyn_ancf_tri.kernels.contact_surfaces.Obstacle`:
``evaluate(x)`` gives the signed distance g (P,) [m] to the closest point on the mesh, the
unit direction n (P, 3) and dn/dx (P, 3, 3):

- sign: from the normal of the feature the closest point lies on (Baerentzen & Aanaes'
  pseudo-normals): the facet normal in a face, the sum of the two facet normals at an edge,
  the angle-weighted sum at a vertex. A closed, consistently outward-oriented mesh is solid
  inside (g < 0 there); an open one (a flat square) is one-sided like a Plane: behind its
  facets counts as solid.
- n = the facet normal in a face (dn/dx = 0); at an edge or vertex n = sign (x - c) / |x - c|
  (the gradient of g) with dn/dx = sign (I - e e^T - n n^T) / |x - c| at an edge of direction e
  and sign (I - n n^T) / |x - c| at a vertex (the curvature of the distance field around it,
  exact, as the Box's). A point exactly on an edge or vertex gets the unit pseudo-normal and
  dn/dx = 0.
- search: a cKDTree over the facet centroids, queried with the radius (max centroid-to-corner
  distance) + ``margin``: it finds every facet within ``margin`` of a point (candidates whose
  facet plane is farther than ``margin`` are dropped before the closest-point step). A point farther
  than ``margin`` from every facet gets g = +inf, n = 0, dn/dx = 0 (no contact; a point that
  deep inside a closed mesh is reported outside: margin >> any penalty penetration).

Constructors: :meth:`TriangleMesh.from_graphics_data` (an Exudyn 'TriangleList' dict as
``exudyn.graphics.Brick``, ``Cylinder``, ``Quad`` ... return in 1.13.6: 'points' (N, 3) or flat,
'triangles' (T, 3) or flat and / or 'triangles6' (T, 6), split into four like
``exudyn.graphics.Triangles6ToTriangles``; coincident points are merged so that edges are
shared) and :meth:`TriangleMesh.from_stl` (through meshio, a core dependency: neither numpy-stl
nor trimesh is installed).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from exudyn_ancf_tri.kernels.contact_surfaces import Obstacle

#: feature codes of :func:`closest_points`
FACE, VERTEX_A, VERTEX_B, VERTEX_C, EDGE_AB, EDGE_BC, EDGE_CA = range(7)
#: barycentric tolerance below which a projection still counts as inside the face
INSIDE_TOL = 1e-12


def barycentric(x, a, b, c):
    """Barycentric weights (P, 3) of the projections of x (P, 3) onto the planes of the
    triangles a, b, c (P, 3 each), and the unit facet normals (P, 3) (right hand a -> b -> c)."""
    e1, e2, d = b - a, c - a, x - a
    m = np.cross(e1, e2)
    N = m / np.linalg.norm(m, axis=1)[:, None]
    # the 2 x 2 normal equations of p - a = l_b e1 + l_c e2
    d11, d12, d22 = np.einsum("pi,pi->p", e1, e1), np.einsum("pi,pi->p", e1, e2), np.einsum("pi,pi->p", e2, e2)
    r1, r2 = np.einsum("pi,pi->p", d, e1), np.einsum("pi,pi->p", d, e2)
    det = d11 * d22 - d12 ** 2
    lb = (d22 * r1 - d12 * r2) / det
    lc = (d11 * r2 - d12 * r1) / det
    return np.stack([1.0 - lb - lc, lb, lc], axis=1), N


def closest_points(x, a, b, c):
    """Closest points (P, 3) on the triangles (a, b, c) (P, 3 each) to x (P, 3), their
    barycentric weights (P, 3) and feature codes (P,) (FACE, VERTEX_*, EDGE_*)."""
    lam, _ = barycentric(x, a, b, c)
    inside = np.all(lam >= -INSIDE_TOL, axis=1)
    corners = np.stack([a, b, c], axis=1)                               # (P, 3 corners, 3)
    start, end = corners, np.roll(corners, -1, axis=1)                  # edges ab, bc, ca
    e = end - start
    t = np.einsum("pki,pki->pk", x[:, None] - start, e) / np.einsum("pki,pki->pk", e, e)
    t = np.clip(t, 0.0, 1.0)                                            # (P, 3)
    q = start + t[:, :, None] * e                                       # (P, 3 edges, 3)
    k = np.argmin(np.einsum("pki,pki->pk", x[:, None] - q, x[:, None] - q), axis=1)
    rows = np.arange(len(x))
    tk = t[rows, k]
    lam_edge = np.zeros_like(lam)
    lam_edge[rows, k] = 1.0 - tk
    lam_edge[rows, (k + 1) % 3] = tk
    feature_edge = np.where(tk <= 0.0, VERTEX_A + k, np.where(tk >= 1.0, VERTEX_A + (k + 1) % 3, EDGE_AB + k))
    lam = np.where(inside[:, None], np.clip(lam, 0.0, None), lam_edge)
    lam /= lam.sum(axis=1)[:, None]
    feature = np.where(inside, FACE, feature_edge)
    return np.einsum("pk,pki->pi", lam, corners), lam, feature


class TriangleMesh(Obstacle):
    """A rigid triangle mesh fixed in space: ``points`` (N, 3) [m], ``triangles`` (T, 3)
    node indices (outward normals by the right hand for a closed solid); ``margin`` [m]: how
    far from the mesh the distance is computed (default: half the mean edge length). See the
    module docstring for g, n, dn/dx and the search."""

    def __init__(self, points, triangles, margin: float | None = None):
        P = np.asarray(points, float)
        T = np.asarray(triangles)
        if P.ndim != 2 or P.shape[1] != 3 or not np.all(np.isfinite(P)):
            raise ValueError(f"TriangleMesh points must be a finite (N, 3) array, got shape {P.shape}")
        if T.ndim != 2 or T.shape[1] != 3 or len(T) == 0 or not np.issubdtype(T.dtype, np.integer):
            raise ValueError(f"TriangleMesh triangles must be a non-empty (T, 3) integer array, got {T.shape} {T.dtype}")
        if T.min() < 0 or T.max() >= len(P):
            raise ValueError(f"TriangleMesh triangles index points 0..{len(P) - 1}, got {T.min()}..{T.max()}")
        m = np.cross(P[T[:, 1]] - P[T[:, 0]], P[T[:, 2]] - P[T[:, 0]])
        area2 = np.linalg.norm(m, axis=1)
        if np.any(area2 <= 1e-14 * np.max(area2, initial=0.0)) or not np.any(area2 > 0):
            raise ValueError(f"TriangleMesh has degenerate (zero-area) triangles: {np.flatnonzero(area2 <= 0)[:10].tolist()}")
        self.points, self.triangles = P, T.astype(np.int64)
        self.face_normals = m / area2[:, None]                                  # (T, 3)
        self.centroids = P[T].mean(axis=1)                                      # (T, 3)
        edges_len = np.linalg.norm(P[T] - P[np.roll(T, -1, axis=1)], axis=2)
        self.margin = 0.5 * float(edges_len.mean()) if margin is None else float(margin)
        if not np.isfinite(self.margin) or self.margin <= 0:
            raise ValueError(f"TriangleMesh margin must be positive, got {margin!r}")
        self.radius = float(np.linalg.norm(P[T] - self.centroids[:, None], axis=2).max()) + self.margin
        self._tree = cKDTree(self.centroids)
        self._pseudo_normals()

    def _pseudo_normals(self):
        """Edge pseudo-normals (sum of the adjacent facet normals) per facet edge (T, 3, 3) and
        angle-weighted vertex pseudo-normals (N, 3)."""
        T, P, Nf = self.triangles, self.points, self.face_normals
        pairs = np.sort(np.stack([T, np.roll(T, -1, axis=1)], axis=2), axis=2).reshape(-1, 2)   # (3T, 2): ab, bc, ca
        _, inverse = np.unique(pairs, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        edge_sum = np.zeros((inverse.max() + 1, 3))
        np.add.at(edge_sum, inverse, np.repeat(Nf, 3, axis=0))
        self.edge_normals = edge_sum[inverse].reshape(-1, 3, 3)                 # (T, edge, 3)
        u = P[np.roll(T, -1, axis=1)] - P[T]                                    # corner k -> k+1
        w = P[np.roll(T, 1, axis=1)] - P[T]                                     # corner k -> k-1
        cosang = np.einsum("tki,tki->tk", u, w) / (np.linalg.norm(u, axis=2) * np.linalg.norm(w, axis=2))
        angle = np.arccos(np.clip(cosang, -1.0, 1.0))                           # (T, 3)
        vsum = np.zeros_like(P)
        np.add.at(vsum, T.ravel(), (angle[:, :, None] * Nf[:, None, :]).reshape(-1, 3))
        self.vertex_normals = vsum

    @classmethod
    def from_graphics_data(cls, data, margin: float | None = None, merge_tol: float = 1e-9) -> "TriangleMesh":
        """From an Exudyn graphics dict of type 'TriangleList' (see the module docstring);
        points closer than ``merge_tol`` [m] are merged."""
        if not isinstance(data, dict) or data.get("type") != "TriangleList":
            raise TypeError(f"expected an Exudyn graphics dict with 'type': 'TriangleList', got {type(data).__name__}"
                            + (f" of type {data.get('type')!r}" if isinstance(data, dict) else ""))
        points = np.asarray(data["points"], float).reshape(-1, 3)
        tri = [np.asarray(data.get("triangles", []), np.int64).reshape(-1, 3)]
        if "triangles6" in data:                         # 6-node triangles: four flat ones each
            c0, c1, c2, m01, m12, m20 = np.asarray(data["triangles6"], np.int64).reshape(-1, 6).T
            tri.append(np.stack([np.stack(v, axis=1) for v in
                                 ((c0, m01, m20), (m01, c1, m12), (m20, m12, c2), (m01, m12, m20))], axis=1).reshape(-1, 3))
        triangles = np.concatenate(tri)
        # Exudyn duplicates points per face (flat shading): merge them so that facets share edges
        key = np.round(points / merge_tol).astype(np.int64)
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        return cls(points[first], inverse.ravel()[triangles], margin)

    @classmethod
    def from_stl(cls, path, margin: float | None = None, merge_tol: float = 1e-9) -> "TriangleMesh":
        """From an STL file (ASCII or binary, read by meshio); coincident points merged."""
        import meshio                                    # only this constructor needs it
        m = meshio.read(str(path), file_format="stl")
        triangles = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
        return cls.from_graphics_data({"type": "TriangleList", "points": m.points, "triangles": triangles},
                                      margin, merge_tol)

    def candidates(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Candidate (point, facet) index pairs (K,), (K,): every facet whose centroid lies
        within the search radius of the point."""
        pairs = cKDTree(x).sparse_distance_matrix(self._tree, self.radius, output_type="ndarray")
        return pairs["i"].astype(np.int64), pairs["j"].astype(np.int64)

    def evaluate(self, x):
        x = np.asarray(x, float)
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"points must have shape (P, 3), got {x.shape}")
        P = len(x)
        g, n, H = np.full(P, np.inf), np.zeros((P, 3)), np.zeros((P, 3, 3))
        ip, it = self.candidates(x)
        # a facet whose plane lies farther than the margin is farther than the margin: drop it early
        near = np.abs(np.einsum("pi,pi->p", x[ip] - self.points[self.triangles[it, 0]], self.face_normals[it])) <= self.margin
        ip, it = ip[near], it[near]
        if not len(ip):
            return g, n, H
        T = self.triangles[it]
        c, lam, feature = closest_points(x[ip], *(self.points[T[:, k]] for k in range(3)))
        d = x[ip] - c
        dist = np.linalg.norm(d, axis=1)
        # per point, the nearest facet; on a tie (a shared edge) prefer a face region (flat)
        scale = 1e-12 * (1.0 + dist.max())
        order = np.lexsort((dist - scale * (feature == FACE), ip))
        first = order[np.r_[True, ip[order][1:] != ip[order][:-1]]]
        ip, it, c, lam, feature, d, dist = ip[first], it[first], c[first], lam[first], feature[first], d[first], dist[first]
        # the pseudo-normal of the feature: its sign decides inside / outside
        rows = np.arange(len(ip))
        k_vertex = np.clip(feature - VERTEX_A, 0, 2)
        k_edge = np.clip(feature - EDGE_AB, 0, 2)
        pseudo = np.where((feature == FACE)[:, None], self.face_normals[it],
                          np.where((feature >= EDGE_AB)[:, None], self.edge_normals[it, k_edge],
                                   self.vertex_normals[self.triangles[it, k_vertex]]))
        sign = np.where(np.einsum("pi,pi->p", d, pseudo) < 0.0, -1.0, 1.0)
        on_feature = dist <= scale
        safe = np.where(on_feature, 1.0, dist)
        unit_pseudo = pseudo / np.linalg.norm(pseudo, axis=1)[:, None]
        nn = np.where((feature == FACE)[:, None], self.face_normals[it],
                      np.where(on_feature[:, None], unit_pseudo, sign[:, None] * d / safe[:, None]))
        nn_outer = nn[:, :, None] * nn[:, None, :]
        e = self.points[self.triangles[it, (k_edge + 1) % 3]] - self.points[self.triangles[it, k_edge]]
        e /= np.linalg.norm(e, axis=1)[:, None]
        ee = np.where((feature >= EDGE_AB)[:, None, None], e[:, :, None] * e[:, None, :], 0.0)
        curved = (feature != FACE) & ~on_feature
        Hk = np.where(curved[:, None, None], sign[:, None, None] * (np.eye(3) - ee - nn_outer) / safe[:, None, None], 0.0)
        g[ip] = sign * dist
        n[ip] = nn
        H[ip] = Hk
        return g, n, H

    def __repr__(self):
        return f"TriangleMesh({len(self.points)} points, {len(self.triangles)} triangles, margin={self.margin:.3g})"
