"""Penalty contact between plates, and of a plate with itself: contact points of one plate
against the facets of another's bottom and top faces (numpy, scipy; no exudyn).

Facets: each element's mid-surface triangle through its corner node positions a, b, c (a quad
element gives two: abc, acd), linear in the coordinates; its faces lie at +- h/2 along the
unit facet normal N = (b - a) x (c - a) / |.|. A contact point x (a
:class:`~exudyn_ancf_tri.kernels.contact.ContactPoints` point, both faces of its plate) meets
a facet where its projection p = x - s N falls inside the facet, or within ``edge_band``
outside it (barycentric weights lambda of p with min lambda >= -edge_band, default 0; s =
(x - a) . N its height over the mid-surface) and |s| - h/2 < margin; of several such facets it takes the one
it lies most inside (the largest edge weight w, below), then the nearest mid-surface
(smallest |s|). Then

    g = sigma s - h/2,   n = sigma N,   sigma = sign(s) (the face on the point's side),
    v_rel = v_x - sum_i lambda_i v_i   (gdot = n . v_rel exactly),

the law is :func:`~exudyn_ancf_tri.kernels.contact.penalty_forces` (its stiffness and damping
scaled by the point's tributary area), times the edge weight w = smoothstep((lambda_min +
edge_band) / edge_band) (1 inside the facet, C1 down to 0 across the band: a point crossing a
plate's boundary edge loses its force smoothly; without a band w = 1); the force w f acts on
the point and -lambda_i w f on the facet's corner nodes (extrapolated weights in the band; they sum to 1):
the forces sum to zero. Inside a facet (w = 1) it is the exact gradient of the penalty
potential: dg/dx = n, dg/da_i = -lambda_i n (moving a corner along N lifts the plane at p by
lambda_i; in-plane it leaves the plane alone). The jacobian is exact (checked against finite
differences) with

    dN/da_i = -grad(lambda_i) N^T,   grad(lambda_i) = N x e_i / |(b - a) x (c - a)|
    (e_a = c - b, e_b = a - c, e_c = b - a: the in-plane gradient of the barycentric weight),
    dlambda_i/dx = grad(lambda_i)^T,
    dlambda_i/da_j = -lambda_j grad(lambda_i)^T + s (grad(lambda_i) . grad(lambda_j)) N^T,

plus w' f dlambda_min/dz in the band, and the law's partial derivatives from
``penalty_forces`` itself: its df/dx is linear in its H argument (the chain rule's dn/dx), so
H = 0 gives f_g n^T and H = I adds f_n.

Limits: a point farther beyond the facets' edges than the band (a plate's boundary, the gap
over a convex fold) meets nothing. The faceted surface has kinks: a point over a shared edge
or vertex of a bent plate switches facet (and normal) with a jump. Measured (a 0.2 m plate
resting on a 0.4 m plate clamped on two edges, 50 GeneralizedAlpha steps of 1e-4 s): with the
small plate's nodes right over the large one's nodes and edges, 7282 Newton iterations and
2598 jacobians; shifted by 2 cm, 367 and 6 (as on a rigid plane). Smooth (averaged) normals or
a blend over neighbouring facets would remove it; not done. A point pushed past the
mid-surface (|penetration| > h/2) is pushed on through (sigma flips): the penalty keeps
penetrations far smaller. Self-contact (one plate) leaves out,
for each point, its own element and every element sharing a node with it.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from exudyn_ancf_tri.kernels.contact import penalty_forces
from exudyn_ancf_tri.kernels.contact_triangles import barycentric

#: barycentric tolerance of "the projection lies in the facet" (a point on a shared edge meets one of them)
INSIDE_TOL = 1e-10


def edge_weight(lam, band: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The edge weight w (K,) of barycentric weights lam (K, 3) for an edge band ``band``
    (0: w = 1), its derivative w' (K,) by lambda_min, and which weight is the smallest (K,)."""
    kmin = np.argmin(lam, axis=1)
    if band <= 0.0:
        return np.ones(len(lam)), np.zeros(len(lam)), kmin
    t = np.clip((lam[np.arange(len(lam)), kmin] + band) / band, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) / band, kmin


def plate_facets(mesh) -> tuple[np.ndarray, np.ndarray]:
    """Mid-surface facets of a mesh: corner node indices (F, 3) and their elements (F,)."""
    nc = mesh.element.n_corners()
    corners = mesh.connectivity[:, :nc]
    E = np.arange(len(corners))
    if nc == 3:
        return corners.astype(np.int64), E
    tri = np.concatenate([corners[:, [0, 1, 2]], corners[:, [0, 2, 3]]])
    return tri.astype(np.int64), np.concatenate([E, E])


def _node_rows(mesh, offset: int, n_total: int) -> sp.csr_matrix:
    """Selection (3 N, n_total) of the node positions r_k of ``mesh`` (its coordinates start at ``offset``)."""
    cols = offset + mesh.position_indices.ravel()
    return sp.csr_matrix((np.ones(len(cols)), (np.arange(len(cols)), cols)), shape=(len(cols), n_total))


def _neighbour_keys(mesh) -> np.ndarray:
    """Sorted keys e1 * E + e2 of the element pairs sharing a node (itself included)."""
    conn = mesh.connectivity
    E = len(conn)
    inc = sp.csr_matrix((np.ones(conn.size), (np.repeat(np.arange(E), conn.shape[1]), conn.ravel())),
                        shape=(E, mesh.n_nodes))
    A = (inc @ inc.T).tocoo()
    return np.sort(A.row.astype(np.int64) * E + A.col)


class PlatePairs:
    """Penalty contact among plates in one coordinate space q = [q_0, q_1, ...] (each plate's
    mesh coordinates, in order; n = their sum). ``plates``: a list of (mesh, ContactPoints);
    one plate: self-contact, two: each plate's points against the other's facets (symmetric).
    ``stiffness`` k_a [N/m^3], ``damping`` c_a [N s/m^3] areal (times each point's area),
    ``friction`` mu, ``delta0``, ``v_eps``, ``delta_d`` as in PenaltyContact; ``margin`` [m]:
    how far outside a face a gap is still evaluated (default: the largest thickness);
    ``edge_band``: the barycentric band outside a facet over which a point's force ramps in
    (default 0: off; 0.1 made the case with node-over-node alignment of the limits below worse,
    12263 against 7282 Newton iterations in 50 steps).
    ``columns`` / ``reference`` as in :class:`~exudyn_ancf_tri.kernels.contact.PenaltyContact`:
    q, v, forces and K, D on those coordinates alone, q measured from the reference."""

    def __init__(self, plates, stiffness: float, damping: float, friction: float, delta0: float, v_eps: float,
                 columns=None, reference=None, delta_d: float | None = None, margin: float | None = None,
                 edge_band: float = 0.0):
        if len(plates) not in (1, 2):
            raise ValueError(f"PlatePairs takes one plate (self-contact) or two, got {len(plates)}")
        self.meshes = [m for m, _ in plates]
        self.points = [cp for _, cp in plates]
        sizes = [m.n_coordinates for m in self.meshes]
        offsets = np.r_[0, np.cumsum(sizes)]
        n = int(offsets[-1])
        # position rows: every plate's contact points, then every plate's nodes
        blocks = [sp.hstack([sp.csr_matrix((cp.W.shape[0], offsets[i])), cp.W,
                             sp.csr_matrix((cp.W.shape[0], n - offsets[i + 1]))]) for i, cp in enumerate(self.points)]
        blocks += [_node_rows(m, offsets[i], n) for i, m in enumerate(self.meshes)]
        X = sp.vstack(blocks).tocsr()
        self.point_start = np.r_[0, np.cumsum([len(cp) for cp in self.points])]
        self.node_start = self.point_start[-1] + np.r_[0, np.cumsum([m.n_nodes for m in self.meshes])]
        self.plate_of_point = np.repeat(np.arange(len(self.points)), [len(cp) for cp in self.points])
        self.k = float(stiffness) * np.concatenate([cp.area for cp in self.points])
        self.d = float(damping) * np.concatenate([cp.area for cp in self.points])
        self.mu, self.delta0, self.v_eps = float(friction), float(delta0), float(v_eps)
        self.delta_d = self.delta0 if delta_d is None else float(delta_d)
        self.columns = None if columns is None else np.asarray(columns, int)
        self.X = X if columns is None else X[:, self.columns].tocsr()
        if reference is not None and np.shape(reference) != (n,):
            raise ValueError(f"reference must have shape ({n},), got {np.shape(reference)}")
        self.x0 = np.zeros(X.shape[0]) if reference is None else X @ np.asarray(reference, float)
        self.facets = []                                          # (corner rows (F, 3), half thickness (F,), element (F,))
        for i, m in enumerate(self.meshes):
            corners, el = plate_facets(m)
            self.facets.append((self.node_start[i] + corners, 0.5 * np.asarray(m.thickness, float)[el], el))
        self.edge_band = float(edge_band)
        self.margin = 2.0 * max(f[1].max() for f in self.facets) if margin is None else float(margin)
        self.sets = [(0, 0)] if len(plates) == 1 else [(0, 1), (1, 0)]   # (points of, facets of)
        self._neighbours = _neighbour_keys(self.meshes[0]) if len(plates) == 1 else None

    # ------------------------------------------------------------ geometry
    def positions(self, q) -> np.ndarray:
        """All position rows (M, 3) [m]: contact points of every plate, then every plate's nodes."""
        return (self.x0 + self.X @ np.asarray(q, float)).reshape(-1, 3)

    def pairs(self, y) -> dict:
        """The active pairs at positions y (M, 3): point row p (K,), facet corner rows (K, 3),
        barycentric weights lam (K, 3), unit facet normal N (K, 3), height s (K,), half
        thickness (K,); one facet per point (the nearest mid-surface)."""
        out = {key: [] for key in ("p", "corners", "lam", "N", "s", "half")}
        for i, j in self.sets:
            rows, half, el = self.facets[j]
            pts = np.arange(self.point_start[i], self.point_start[i + 1])
            cen = y[rows].mean(axis=1)                                        # (F, 3)
            radius = np.linalg.norm(y[rows] - cen[:, None], axis=2).max() + half.max() + self.margin
            hit = cKDTree(y[pts]).sparse_distance_matrix(cKDTree(cen), radius, output_type="ndarray")
            ip, jf = pts[hit["i"].astype(np.int64)], hit["j"].astype(np.int64)
            if self._neighbours is not None:                                  # self-contact: not next door
                E = len(self.meshes[0].connectivity)
                key = self.points[0].elements[ip - self.point_start[0]].astype(np.int64) * E + el[jf]
                far = ~np.isin(key, self._neighbours)
                ip, jf = ip[far], jf[far]
            c = rows[jf]
            lam, N = barycentric(y[ip], y[c[:, 0]], y[c[:, 1]], y[c[:, 2]])
            s = np.einsum("pi,pi->p", y[ip] - y[c[:, 0]], N)
            keep = (lam.min(axis=1) >= -max(self.edge_band, INSIDE_TOL)) & (np.abs(s) - half[jf] < self.margin)
            ip, c, lam, N, s, h = ip[keep], c[keep], lam[keep], N[keep], s[keep], half[jf][keep]
            w = edge_weight(lam, self.edge_band)[0]
            order = np.lexsort((np.abs(s), -w, ip))                # per point: most inside, then nearest mid-surface
            first = order[np.r_[True, ip[order][1:] != ip[order][:-1]]] if len(order) else order
            for key, v in zip(out, (ip, c, lam, N, s, h)):
                out[key].append(v[first])
        return {key: np.concatenate(v) for key, v in out.items()}

    # ------------------------------------------------------------ forces
    def _evaluate(self, q, v, jacobian: bool):
        """(pairs, the pairs' point forces w f (K, 3), with ``jacobian`` the 12 x 12 blocks
        dF_z/dz and dF_z/dz_t over z = (x, a, b, c))."""
        y = self.positions(q)
        yv = np.zeros_like(y) if v is None else (self.X @ np.asarray(v, float)).reshape(-1, 3)
        pr = self.pairs(y)
        p, c, lam, N, s = pr["p"], pr["corners"], pr["lam"], pr["N"], pr["s"]
        sigma = np.where(s < 0.0, -1.0, 1.0)
        g, n = sigma * s - pr["half"], sigma[:, None] * N
        v_rel = yv[p] - np.einsum("pk,pki->pi", lam, yv[c])
        k, d = self.k[p], self.d[p]
        zero = np.zeros((len(p), 3, 3))
        w, dw, kmin = edge_weight(lam, self.edge_band)
        if not jacobian:
            f = penalty_forces(g, n, zero, v_rel, k, d, self.mu, self.delta0, self.v_eps, False, self.delta_d)
            return pr, w[:, None] * f, None
        f, A0, Bv = penalty_forces(g, n, zero, v_rel, k, d, self.mu, self.delta0, self.v_eps, True, self.delta_d)
        AI = penalty_forces(g, n, zero + np.eye(3), v_rel, k, d, self.mu, self.delta0, self.v_eps, True, self.delta_d)[1]
        f_g, f_n = np.einsum("pij,pj->pi", A0, n), AI - A0                       # (K, 3), (K, 3, 3)
        # derivatives over z = (x, a, b, c) (12)
        a, b, cc = y[c[:, 0]], y[c[:, 1]], y[c[:, 2]]
        m = np.linalg.norm(np.cross(b - a, cc - a), axis=1)
        grad = np.stack([np.cross(N, e) for e in (cc - b, a - cc, b - a)], axis=1) / m[:, None, None]   # (K, 3, 3)
        wz = np.concatenate([np.ones((len(p), 1)), -lam], axis=1)                # G = [I, -lam_a I, ...]: (K, 4)
        dg = wz[:, :, None] * n[:, None, :]                                      # (K, 4, 3)
        dn = np.zeros((len(p), 3, 4, 3))
        dn[:, :, 1:, :] = -np.einsum("pki,pj->pikj", grad, n)                    # dn_i / dz_{k j}
        dlam = np.zeros((len(p), 3, 4, 3))                                       # dlam_i / dz_{k j}
        dlam[:, :, 0, :] = grad
        gg = np.einsum("pil,pjl->pij", grad, grad)
        dlam[:, :, 1:, :] = -lam[:, None, :, None] * grad[:, :, None, :] \
            + (s[:, None, None] * gg)[:, :, :, None] * N[:, None, None, :]
        dv = -np.einsum("pki,pkzj->pizj", yv[c], dlam)                          # dv_rel / dz (K, 3, 4, 3)
        df = f_g[:, :, None, None] * dg[:, None] + np.einsum("pil,plzj->pizj", f_n, dn) \
            + np.einsum("pil,plzj->pizj", Bv, dv)                                # (K, 3, 4, 3)
        # F_z = wz f: dF_z/dz = wz df + f (x) dwz/dz, dwz_{1..3} = -dlam
        dF = wz[:, :, None, None, None] * df[:, None]                            # (K, 4, 3, 4, 3)
        dF[:, 1:] -= f[:, None, :, None, None] * dlam[:, :, None]
        dFv = np.einsum("pa,pij,pb->paibj", wz, Bv, wz)
        # the edge weight: F_z = w wz f, dw/dz = w' dlambda_min/dz
        rows = np.arange(len(p))
        dF = w[:, None, None, None, None] * dF + (dw[:, None, None, None, None] * wz[:, :, None, None, None]
                                                  * f[:, None, :, None, None] * dlam[rows, kmin][:, None, None])
        return pr, w[:, None] * f, (dF.reshape(-1, 12, 12), (w[:, None, None, None, None] * dFv).reshape(-1, 12, 12))

    def _rows(self, pr) -> np.ndarray:
        """Position rows z = (point, corners) of every pair (K, 4)."""
        return np.concatenate([pr["p"][:, None], pr["corners"]], axis=1)

    def force(self, q, v=None) -> np.ndarray:
        """Generalized contact force (on the selected coordinates) [N]."""
        pr, f, _ = self._evaluate(q, v, False)
        wz = np.concatenate([np.ones((len(f), 1)), -pr["lam"]], axis=1)
        F = np.zeros((self.X.shape[0] // 3, 3))
        np.add.at(F, self._rows(pr).ravel(), (wz[:, :, None] * f[:, None, :]).reshape(-1, 3))
        return self.X.T @ F.ravel()

    def force_and_jacobian(self, q, v=None):
        """(Q, K = -dQ/dq, D = -dQ/dq_t) on the selected coordinates (csr)."""
        pr, f, (dF, dFv) = self._evaluate(q, v, True)
        wz = np.concatenate([np.ones((len(f), 1)), -pr["lam"]], axis=1)
        F = np.zeros((self.X.shape[0] // 3, 3))
        rows = self._rows(pr)
        np.add.at(F, rows.ravel(), (wz[:, :, None] * f[:, None, :]).reshape(-1, 3))
        Q = self.X.T @ F.ravel()
        m = self.X.shape[1]
        active = np.flatnonzero(np.any(dF != 0.0, axis=(1, 2)) | np.any(dFv != 0.0, axis=(1, 2)))
        if not len(active):
            return Q, sp.csr_matrix((m, m)), sp.csr_matrix((m, m))
        Z = self.X[(3 * rows[active][:, :, None] + np.arange(3)).ravel()]        # (12 K, m)
        ZT = Z.T.tocsr()
        K = len(active)
        bd = lambda blocks: sp.bsr_matrix((blocks, np.arange(K), np.arange(K + 1)), shape=(12 * K, 12 * K)).tocsr()
        return Q, (ZT @ bd(-dF[active]) @ Z).tocsr(), (ZT @ bd(-dFv[active]) @ Z).tocsr()

    # ------------------------------------------------------------ queries
    def plate_forces(self, q, v=None) -> np.ndarray:
        """Total contact force on each plate (n_plates, 3) [N] (they sum to zero)."""
        pr, f, _ = self._evaluate(q, v, False)
        out = np.zeros((len(self.points), 3))
        np.add.at(out, self.plate_of_point[pr["p"]], f)
        facet_plate = np.searchsorted(self.node_start, pr["corners"][:, 0], side="right") - 1
        np.add.at(out, facet_plate, -f * pr["lam"].sum(axis=1)[:, None])
        return out

    def point_forces(self, q, v=None) -> np.ndarray:
        """Force (P_all, 3) [N] on every contact point (all plates, in order) from the facets it meets."""
        pr, f, _ = self._evaluate(q, v, False)
        out = np.zeros((self.point_start[-1], 3))
        out[pr["p"]] = f
        return out

    def penetration(self, q) -> np.ndarray:
        """Penetration max(-g, 0) (P_all,) [m] of every contact point."""
        pr = self.pairs(self.positions(q))
        out = np.zeros(self.point_start[-1])
        out[pr["p"]] = np.maximum(pr["half"] - np.abs(pr["s"]), 0.0)
        return out
