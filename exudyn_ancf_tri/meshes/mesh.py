"""Mesh data: the :class:`Mesh` of one element type, its input checks and the isoparametric
straight coordinates (generators: :mod:`~exudyn_ancf_tri.meshes.generators`; curved references:
:mod:`~exudyn_ancf_tri.meshes.reference_surfaces`).

A :class:`Mesh` holds, for one element type:

* ``straight`` (N, 3): node positions of the straight (flat, undeformed)
  configuration that defines each element's geometry (Sec. 7.1) [m];
* ``connectivity`` (E, n): element nodes, in the element's node order;
* ``thickness`` (E,) [m];
* ``q0`` (n_coordinates,): reference (stress-free, possibly curved) Cartesian
  nodal coordinates, node by node: ``[r, r_x, r_y, r_z]`` for full ANCF nodes,
  ``[r, r_z]`` for TNL/SNQ nodes, ``[r]`` for FNMC centre nodes;
* ``ties`` (T, 2): pairs of nodes that are one material point (the seam of a closed
  surface, :func:`~exudyn_ancf_tri.meshes.reading.surface_mesh`): equal coordinates throughout.

Global coordinate ``3 * slot + i`` is component i of 3-vector ``slot``; node k
owns slots ``offsets[k] : offsets[k + 1]``.

Generators: :func:`rectangle_triangulation` (asymmetric 2-triangle or symmetric
8-triangle macro-elements), :func:`quad_grid`, :func:`plate` (one call for the
paper's plates), :meth:`Mesh.from_arrays` (any triangulation or parallelogram
grid) and :func:`map_reference` (curved reference from a surface map).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from exudyn_ancf_tri.core.elements.base import ElementType
from exudyn_ancf_tri.core.elements import element as element_type
from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri.core.geometry import quad_frame
from exudyn_ancf_tri.meshes.reference_surfaces import map_reference


@dataclass
class Mesh:
    element: type[ElementType]
    straight: np.ndarray
    connectivity: np.ndarray
    thickness: np.ndarray
    q0: np.ndarray
    node_kinds: tuple[str, ...]
    n_corner_nodes: int
    ties: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    offsets: np.ndarray = field(init=False)

    def __post_init__(self):
        sizes = np.array([len(NODE_VECTORS[k]) for k in self.node_kinds])
        self.offsets = np.r_[0, np.cumsum(sizes)]
        if self.q0.shape != (self.n_coordinates,):
            raise ValueError(f"q0 must have shape ({self.n_coordinates},), got {self.q0.shape}")
        if not np.all(np.isfinite(self.q0)):
            raise ValueError("reference coordinates q0 contain non-finite values")

    # ------------------------------------------------------------ sizes
    @property
    def n_nodes(self) -> int:
        return len(self.node_kinds)

    @property
    def n_elements(self) -> int:
        return len(self.connectivity)

    @property
    def n_coordinates(self) -> int:
        return 3 * int(self.offsets[-1])

    def node_coordinates(self, node: int) -> slice:
        """Slice of the global coordinate vector owned by ``node``."""
        return slice(3 * self.offsets[node], 3 * self.offsets[node + 1])

    @property
    def position_indices(self) -> np.ndarray:
        """(N, 3) global indices of every node's position r."""
        return 3 * self.offsets[:-1, None] + np.arange(3)

    @property
    def element_slots(self) -> np.ndarray:
        """(E, A) global 3-vector slot of each element shape function."""
        per_node = [np.arange(len(NODE_VECTORS[k])) for k in self.element.node_kinds]
        cols = [self.offsets[self.connectivity[:, j]][:, None] + per_node[j]
                for j in range(self.connectivity.shape[1])]
        return np.concatenate(cols, axis=1)

    @property
    def element_dofs(self) -> np.ndarray:
        """(E, 3 A) global coordinate indices of each element, element coordinate order."""
        s = self.element_slots
        return (3 * s[:, :, None] + np.arange(3)).reshape(len(s), -1)

    def corner_vertices(self) -> np.ndarray:
        """(E, n_corners, 3) straight-configuration corner positions."""
        return self.straight[self.connectivity[:, :self.element.n_corners()]]

    def positions(self, q: np.ndarray) -> np.ndarray:
        """(N, 3) node positions in configuration ``q``."""
        return np.asarray(q)[self.position_indices]

    def node_at(self, point, atol: float = 1e-9) -> int:
        """Index of the node whose straight position is ``point`` (3,) [m]."""
        d = np.linalg.norm(self.straight - np.asarray(point, float), axis=1)
        k = int(np.argmin(d))
        if d[k] > atol * max(np.ptp(self.straight, axis=0).max(), 1.0):
            raise ValueError(f"no node at {list(point)} (nearest is node {k} at {self.straight[k].tolist()})")
        return k

    def coordinate_index(self, node: int, vector: str, component: str) -> int:
        """Global index of e.g. ``(node, "r_z", "x")``: component x of node's r_z."""
        names = NODE_VECTORS[self.node_kinds[node]]
        if vector not in names:
            raise ValueError(f"node {node} ({self.node_kinds[node]}) carries {names}, not {vector!r}")
        return 3 * (self.offsets[node] + names.index(vector)) + "xyz".index(component)

    def minimal_supports(self, a1, a2) -> np.ndarray:
        """The 6 coordinates that remove the rigid-body modes with supports at A1 and A2 (Sec. 9.2).

        r at A1 (3, translations), r[x] and r[z] at A2 (2, rotations about z and x
        for A1-A2 along y) and r_z[x] at A1 (1, the rotation about the axis A1-A2).
        Returns the 6 global coordinate indices.
        """
        n1, n2 = self.node_at(a1), self.node_at(a2)
        r1 = [self.coordinate_index(n1, "r", c) for c in "xyz"]
        return np.array(r1 + [self.coordinate_index(n2, "r", "x"), self.coordinate_index(n2, "r", "z"),
                              self.coordinate_index(n1, "r_z", "x")])

    def symmetry_coordinates(self, nodes, axis: str, atol: float = 1e-9) -> np.ndarray:
        """Coordinates to fix (global indices) so that ``nodes`` stay on a symmetry plane
        with normal along ``axis`` ("x", "y" or "z") through their reference positions.

        Per node: the position's ``axis`` component; a gradient vector (r_x, r_y, r_z,
        director) lying in the plane at the reference keeps its ``axis`` component zero;
        one along the normal keeps its two other components zero (it stays normal).
        Fixing these at their reference values is the mirror condition. A gradient that is
        neither in the plane nor normal to it is an error (the plane is not a symmetry
        plane of the reference there).

        atol [-]: how close to the plane, or to its normal, a gradient vector must be, as the
        sine of its angle to it (its off component over its length). The default 1e-9 suits
        generated meshes (``plate``, ``tube``: exact). A mesh read from a file has gradients
        from local surface fits (:func:`~exudyn_ancf_tri.meshes.reading.surface_mesh`), off by
        the fit error: a quarter cylinder (jittered 6 x 6 grid, 72 triangles) read with
        arc-length ``uv=`` has r_x 0.4 % off the plane's normal at its symmetry edge (read as a
        graph over its best-fit plane: 3.6 %, with axes that need not lie along the plane;
        tests/test_fileio.py). Then pass an
        ``atol`` above that error (1e-2 there): each vector is held as its reference has it
        (the small off components at their reference values), so the mirror condition holds
        to the fit's accuracy. The error message gives each vector's angles.
        """
        if axis not in ("x", "y", "z"):
            raise ValueError(f"axis must be 'x', 'y' or 'z' (the symmetry plane's normal), got {axis!r}")
        k = "xyz".index(axis)
        out = []
        for node in np.atleast_1d(np.asarray(nodes, int)):
            names = NODE_VECTORS[self.node_kinds[node]]
            block = self.q0[self.node_coordinates(node)].reshape(-1, 3)
            for name, v in zip(names, block):
                if name == "r":
                    comps = [k]
                else:
                    size = np.linalg.norm(v)
                    if abs(v[k]) <= atol * size:
                        comps = [k]                                  # in the plane
                    elif np.linalg.norm(np.delete(v, k)) <= atol * size:
                        comps = [j for j in range(3) if j != k]      # along the normal
                    else:
                        off = np.degrees(np.arcsin(min(abs(v[k]) / size, 1.0)))
                        raise ValueError(f"node {node}: {name} = {np.round(v, 6).tolist()} is neither in "
                                         f"nor normal to the symmetry plane with normal {axis}: {off:.3g} deg "
                                         f"out of the plane, {90 - off:.3g} deg off its normal (sine "
                                         f"{abs(v[k]) / size:.3g} and {np.linalg.norm(np.delete(v, k)) / size:.3g}; "
                                         f"atol = {atol:g}). A mesh read from a file has fitted gradients: read "
                                         "it with arc-length uv= and pass an atol above the fit error, e.g. "
                                         "atol=1e-2")
                out += [self.coordinate_index(node, name, "xyz"[j]) for j in comps]
        return np.array(out, int)

    def boundary_nodes(self, atol: float = 1e-12) -> np.ndarray:
        """Indices of nodes on the straight mesh's outer boundary (edges used once)."""
        edges = _element_edges(self)
        key = np.sort(edges, axis=1)
        uniq, counts = np.unique(key, axis=0, return_counts=True)
        return np.unique(uniq[counts == 1])

    # ------------------------------------------------------------ building
    @classmethod
    def from_arrays(cls, points, cells, element, thickness, *, reference: Callable | None = None,
                    check_orientation: bool = True, allow_coincident: bool = False) -> "Mesh":
        """Mesh from node coordinates and corner connectivity.

        points:    (N, 3) corner-node positions [m] (a (N, 2) array means z = 0);
        cells:     (E, 3) counter-clockwise triangles, or (E, 4) counter-clockwise
                   parallelograms for the rectangle element;
        element:   element name or class (``"FNMC"``, ``"TN1"``, ``"TN2"``,
                   ``"TNL"``, ``"SNQ"``, ``"RECT"``);
        thickness: scalar or (E,) [m];
        reference: optional surface map for a curved stress-free reference,
                   see :func:`map_reference`;
        allow_coincident: accept distinct nodes at the same place (a slit or crack).
        SNQ mid-side nodes and FNMC centre nodes are added (after the corners).
        """
        etype = element_type(element)
        pts = _check_points(points)
        nc = etype.n_corners()
        cells = check_cells(cells, nc, len(pts), etype.name)
        W = np.asarray(thickness, float)
        if W.ndim > 1 or W.ndim == 1 and len(W) not in (1, len(cells)):
            raise ValueError(f"thickness must be a scalar or one value per element, shape ({len(cells)},); "
                             f"got shape {W.shape}")
        W = np.broadcast_to(W, (len(cells),)).copy()
        bad = np.flatnonzero(~np.isfinite(W) | (W <= 0))
        if bad.size:
            raise ValueError(f"thickness must be positive; element(s) {bad[:10].tolist()} "
                             f"have {W[bad[:10]].tolist()}")
        if not allow_coincident:
            _check_duplicates(pts)
        _check_cell_geometry(pts, cells, check_orientation)
        if etype.cell == "quad":
            quad_frame(pts[cells], W)          # raises unless every cell is a parallelogram

        kinds = [etype.node_kinds[0]] * len(pts)
        straight = [pts]
        conn = [cells]
        n = len(pts)
        if "midside" in etype.node_roles:
            edges = np.stack([cells[:, [0, 1]], cells[:, [1, 2]], cells[:, [2, 0]]], axis=1)
            key = np.sort(edges, axis=2).reshape(-1, 2)
            uniq, inv = np.unique(key, axis=0, return_inverse=True)
            straight.append(pts[uniq].mean(axis=1))
            conn.append(n + inv.reshape(len(cells), 3))
            kinds += [etype.node_kinds[etype.node_roles.index("midside")]] * len(uniq)
            n += len(uniq)
        if "centre" in etype.node_roles:
            straight.append(pts[cells].mean(axis=1))
            conn.append(n + np.arange(len(cells))[:, None])
            kinds += [etype.node_kinds[etype.node_roles.index("centre")]] * len(cells)
            n += len(cells)
        straight = np.vstack(straight)
        connectivity = np.hstack(conn)
        kinds = tuple(kinds)
        q0 = _straight_coordinates(etype, straight, connectivity, kinds, W)
        mesh = cls(etype, straight, connectivity, W, q0, kinds, len(pts))
        if reference is not None:
            mesh.q0 = map_reference(mesh, reference)
        return mesh


# ----------------------------------------------------------------- checks
def _check_points(points) -> np.ndarray:
    p = np.asarray(points, float)
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ValueError(f"points must have shape (N, 2) or (N, 3), got {p.shape}")
    if p.shape[1] == 2:
        p = np.c_[p, np.zeros(len(p))]
    bad = np.flatnonzero(~np.all(np.isfinite(p), axis=1))
    if bad.size:
        raise ValueError(f"node(s) {bad[:10].tolist()} have non-finite coordinates")
    return p


def check_cells(cells, n_corners, n_points, name) -> np.ndarray:
    c = np.asarray(cells)
    if c.ndim != 2 or c.shape[1] != n_corners:
        raise ValueError(f"{name} needs cells of shape (E, {n_corners}), got {c.shape}")
    if len(c) == 0:
        raise ValueError("mesh has no elements")
    if not np.issubdtype(c.dtype, np.integer):
        if not np.all(np.equal(np.mod(c, 1), 0)):
            raise ValueError("cell connectivity must be integer node indices")
        c = c.astype(np.int64)
    bad = np.flatnonzero((c < 0).any(1) | (c >= n_points).any(1))
    if bad.size:
        raise ValueError(f"element(s) {bad[:10].tolist()} reference nodes outside 0..{n_points - 1}")
    rep = np.flatnonzero([len(set(row)) < n_corners for row in c])
    if rep.size:
        raise ValueError(f"element(s) {rep[:10].tolist()} repeat a node: {c[rep[0]].tolist()}")
    _, inverse, counts = np.unique(np.sort(c, axis=1), axis=0, return_inverse=True, return_counts=True)
    inverse = np.ravel(inverse)
    if np.any(counts > 1):
        group = np.flatnonzero(counts[inverse] > 1)                 # every element with a copy
        same = np.flatnonzero(inverse == inverse[group[0]])         # the first set of copies
        raise ValueError(f"element(s) {same.tolist()} are duplicates: the same nodes {np.sort(c[same[0]]).tolist()} "
                         f"({len(group)} elements in {int(np.sum(counts > 1))} duplicated groups); remove the copies")
    unused = np.setdiff1d(np.arange(n_points), c.ravel())
    if unused.size:
        raise ValueError(f"node(s) {unused[:10].tolist()} are not referenced by any element")
    return c.astype(np.int64)


def _check_duplicates(pts: np.ndarray) -> None:
    size = max(np.ptp(pts, axis=0).max(), 1e-300)
    key = np.round(pts / (1e-9 * size)).astype(np.int64)
    _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    if np.any(counts > 1):
        dup = first[counts > 1][0]
        same = np.flatnonzero(np.all(key == key[dup], axis=1))
        raise ValueError(f"duplicated nodes {same.tolist()} at {pts[dup].tolist()}")


def _check_cell_geometry(pts, cells, check_orientation) -> None:
    v = pts[cells]
    normal = np.cross(v[:, 1] - v[:, 0], v[:, -1] - v[:, 0])
    area2 = np.linalg.norm(normal, axis=1)
    scale = np.max(np.linalg.norm(v - v[:, :1], axis=2), axis=1) ** 2
    degenerate = np.flatnonzero(area2 <= 1e-10 * scale)
    if degenerate.size:
        e = degenerate[0]
        raise ValueError(f"element(s) {degenerate[:10].tolist()} have zero area "
                         f"(element {e}: nodes {cells[e].tolist()} at {v[e].tolist()})")
    if not check_orientation:
        return
    if np.ptp(pts[:, 2]) == 0.0:   # plate in a plane z = const: counter-clockwise seen from +z
        cw = np.flatnonzero(normal[:, 2] < 0)
        if cw.size:
            raise ValueError(f"element(s) {cw[:10].tolist()} are ordered clockwise (seen from +z); "
                             f"list corners counter-clockwise, e.g. {cells[cw[0]][::-1].tolist()}")
    else:                          # curved or faceted: neighbours must agree
        edges = np.stack([cells, np.roll(cells, -1, axis=1)], axis=2)     # (E, k, 2)
        uniq, counts = np.unique(edges.reshape(-1, 2), axis=0, return_counts=True)
        if np.any(counts > 1):
            edge = uniq[counts > 1][0]
            pair = np.flatnonzero((edges == edge).all(-1).any(-1))
            raise ValueError(f"elements {pair.tolist()} are inconsistently oriented: both traverse "
                             f"edge {edge.tolist()} in the same direction")


def _element_edges(mesh: Mesh) -> np.ndarray:
    c = mesh.connectivity[:, :mesh.element.n_corners()]
    return np.stack([c, np.roll(c, -1, axis=1)], axis=2).reshape(-1, 2)


# ------------------------------------------------------- reference coordinates
def _node_normals(straight, connectivity, n_corners, n_nodes) -> np.ndarray:
    """Area-weighted mean unit normal at every node of the straight mesh (N, 3)."""
    v = straight[connectivity[:, :n_corners]]
    n = np.cross(v[:, 1] - v[:, 0], v[:, -1] - v[:, 0])
    acc = np.zeros((n_nodes, 3))
    np.add.at(acc, connectivity.ravel(), np.repeat(n, connectivity.shape[1], axis=0))
    return acc / np.linalg.norm(acc, axis=1, keepdims=True)


def _straight_coordinates(etype, straight, connectivity, kinds, thickness) -> np.ndarray:
    """Isoparametric coordinates of the straight configuration (Eq. 39):
    r = node position, (r_x, r_y, r_z) = identity, director slope = node normal."""
    normals = _node_normals(straight, connectivity, etype.n_corners(), len(kinds))
    out = []
    for k, kind in enumerate(kinds):
        out.append(straight[k])
        if kind == "full":
            out.append(np.eye(3).ravel())
        elif kind == "director":
            out.append(normals[k])
    return np.concatenate(out)


def coincident_pairs(points, tol: float = 1e-9) -> np.ndarray:
    """(T, 2) pairs (i < j) of points (N, 3) at the same place, within ``tol`` x the mesh size."""
    from scipy.spatial import cKDTree
    P = np.asarray(points, float)
    size = max(np.ptp(P, axis=0).max(), 1e-300)
    pairs = cKDTree(P).query_pairs(tol * size, output_type="ndarray")
    return np.sort(pairs, axis=1) if len(pairs) else np.zeros((0, 2), np.int64)
