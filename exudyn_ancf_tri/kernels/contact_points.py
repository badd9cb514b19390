"""Contact points of a plate: material points on its faces with their tributary areas and the
position operator W (3P, n), x = W q (numpy and scipy.sparse; no exudyn).

Point sets (:data:`POINT_SETS`): every mesh node (corners, and the centroid or mid-side nodes where
the element has them), optionally with element centroids or edge midpoints, each element's
reference area split equally over its points on a face; or ``"quadrature"``: the points of an
area rule exact to degree 4 in every element, each with its weight's share of the element's area
(a uniform pressure's load sum_p A_p S(p)^T is then the consistent one, int S^T dA). Each set lies
on the bottom (chi = -1), top (chi = +1) or both faces (:data:`SIDES`), or the mid-surface.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

#: sides of the plate a point set can lie on: thickness coordinates chi
SIDES = {"bottom": (-1.0,), "top": (1.0,), "both": (-1.0, 1.0), "mid": (0.0,)}
#: point sets: the mesh nodes, plus element centroids or edge midpoints; or the points of an area rule
POINT_SETS = ("nodes", "nodes+centroids", "nodes+midpoints", "quadrature")

@dataclass(frozen=True)
class ContactPoints:
    """Material points of a plate used for contact: element (P,), parametric points
    (P, nvars), mesh node (P,; -1 where the point is not a node), thickness coordinate chi
    (P,), tributary area (P,) [m^2] and the position operator W (3P, n): x = (W q).reshape(P, 3)."""
    elements: np.ndarray
    parametric: np.ndarray
    nodes: np.ndarray
    chi: np.ndarray
    area: np.ndarray
    W: sp.csr_matrix

    def __len__(self):
        return len(self.elements)

    def positions(self, q) -> np.ndarray:
        """Positions (P, 3) [m] at absolute mesh coordinates q (n,)."""
        return (self.W @ np.asarray(q, float)).reshape(-1, 3)

    def labels(self) -> list[str]:
        """A readable name of every point: 'node 12 (bottom)', 'element 3 point (top)'."""
        face = {-1.0: "bottom", 1.0: "top", 0.0: "mid"}
        return [(f"node {k}" if k >= 0 else f"element {e} point") + f" ({face.get(float(c), f'chi {c:g}')})"
                for k, e, c in zip(self.nodes, self.elements, self.chi)]


def contact_points(kernels, points: str = "nodes", side: str = "both") -> ContactPoints:
    """The contact points of the plate of ``kernels`` (a MeshKernels): ``points`` one of
    :data:`POINT_SETS`, ``side`` one of :data:`SIDES` (see the module docstring)."""
    if points not in POINT_SETS:
        raise ValueError(f"points must be one of {POINT_SETS}, got {points!r}")
    if side not in SIDES:
        raise ValueError(f"side must be one of {tuple(SIDES)}, got {side!r}")
    mesh, etype = kernels.mesh, kernels.element
    if points == "quadrature":
        el, par, node_id, area = _rule_points(mesh, etype)
        return _on_sides(kernels, el, par, node_id, area, side)
    conn = mesh.connectivity
    nE, nn = conn.shape
    local = etype.node_points()                                        # (nn, nvars)
    nodes, first = np.unique(conn.ravel(), return_index=True)          # every node, in its first element
    el, par, node_id = [first // nn], [local[first % nn]], [nodes]
    per_element = np.full(nE, nn)
    owner = [np.searchsorted(nodes, conn)]                             # (E, k) point index per element slot
    n_pts = len(nodes)
    centre_par = local[:etype.n_corners()].mean(axis=0)
    has_centre = np.any(np.all(np.isclose(local, centre_par), axis=1))
    if points == "nodes+centroids" and not has_centre:
        el.append(np.arange(nE))
        par.append(np.broadcast_to(centre_par, (nE, local.shape[1])))
        node_id.append(np.full(nE, -1))
        owner.append(n_pts + np.arange(nE)[:, None])
        per_element += 1
        n_pts += nE
    elif points == "nodes+midpoints":
        nc = etype.n_corners()
        a, b = np.arange(nc), (np.arange(nc) + 1) % nc
        pairs = np.sort(np.stack([conn[:, a], conn[:, b]], axis=2), axis=2).reshape(-1, 2)   # (E nc, 2)
        edges, first_edge, inverse = np.unique(pairs, axis=0, return_index=True, return_inverse=True)
        ee, kk = first_edge // nc, first_edge % nc
        mid = 0.5 * (local[a][kk] + local[b][kk])
        # an edge that already carries a mid-side node (SNQ) is left out
        dup = np.any(np.all(np.isclose(mid[:, None], local[None]), axis=2), axis=1)
        keep = ~dup
        new_index = np.full(len(edges), -1)
        new_index[keep] = n_pts + np.arange(keep.sum())
        el.append(ee[keep])
        par.append(mid[keep])
        node_id.append(np.full(keep.sum(), -1))
        slots = new_index[inverse.ravel()].reshape(nE, nc)
        owner.append(slots)
        per_element += (slots >= 0).sum(axis=1)
        n_pts += int(keep.sum())
    el, par, node_id = np.concatenate(el), np.concatenate(par), np.concatenate(node_id)
    # tributary areas: each element's reference area split equally over its points on a face
    owners = np.concatenate(owner, axis=1)
    share = np.broadcast_to((_element_areas(mesh) / per_element)[:, None], owners.shape)
    valid = owners >= 0
    area = np.bincount(owners[valid], weights=share[valid], minlength=n_pts)
    return _on_sides(kernels, el, par, node_id, area, side)


def _rule_points(mesh, etype):
    """(element, parametric point, node -1, area) of the "quadrature" set: every element's points of
    an area rule exact to degree 4 (triangles: Dunavant's 6 points; quads: Gauss 3 x 3), each with
    its weight's share of the element's area, so that a uniform pressure's load sum_p A_p S(p)^T is
    the consistent one, int S^T dA, of elements up to quartic: the load that moves a flat plate as
    a rigid body (nodes with equal shares load the nodal positions only, and a flat impact bends it)."""
    from exudyn_ancf_tri.core.quadrature import gauss_legendre, triangle_rule
    if etype.cell == "triangle":
        bary, w = triangle_rule(4)
        local, share = np.c_[bary, np.zeros(len(w))], 2.0 * w
    else:
        x, w = gauss_legendre(3)
        u, wu = (x + 1) / 2, w / 2
        local = np.array([[a, b, 0.0] for b in u for a in u])
        share = np.outer(wu, wu).ravel()
    nE, nq = mesh.connectivity.shape[0], len(share)
    return (np.repeat(np.arange(nE), nq), np.tile(local, (nE, 1)), np.full(nE * nq, -1),
            (_element_areas(mesh)[:, None] * share[None]).ravel())


def _on_sides(kernels, el, par, node_id, area, side) -> ContactPoints:
    """The points (el, par (P, nvars), node_id, area) on each face of ``side``, with their W."""
    mesh = kernels.mesh
    chis = SIDES[side]
    el_all = np.tile(el, len(chis))
    par_all = np.tile(par, (len(chis), 1))
    chi_all = np.repeat(np.asarray(chis), len(el))
    par_all[:, -1] = chi_all
    mp = kernels.material_points(el_all, par_all)
    W = position_operator(mesh, mp.elements, mp.N)
    return ContactPoints(el_all, par_all, np.tile(node_id, len(chis)), chi_all, np.tile(area, len(chis)), W)


def _element_areas(mesh) -> np.ndarray:
    """Reference (straight) area of every element (E,) [m^2]."""
    v = mesh.corner_vertices()
    normal = np.cross(v[:, 1] - v[:, 0], v[:, -1] - v[:, 0])
    return np.linalg.norm(normal, axis=1) * (0.5 if mesh.element.cell == "triangle" else 1.0)


def position_operator(mesh, elements, N) -> sp.csr_matrix:
    """W (3P, n) with x_p = sum_a N_pa r_a (the element's nodal vectors): rows 3p + i."""
    P, A = N.shape
    cols = mesh.element_dofs[elements].reshape(P, A, 3)
    rows = np.broadcast_to(3 * np.arange(P)[:, None, None] + np.arange(3), (P, A, 3))
    vals = np.broadcast_to(N[:, :, None], (P, A, 3))
    W = sp.coo_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * P, mesh.n_coordinates)).tocsr()
    W.sum_duplicates()
    W.eliminate_zeros()
    return W
