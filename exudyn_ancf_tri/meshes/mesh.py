"""Mesh data and generators.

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
                        raise ValueError(f"node {node}: {name} = {np.round(v, 6).tolist()} is neither in "
                                         f"nor normal to the symmetry plane with normal {axis}")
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
        cells = _check_cells(cells, nc, len(pts), etype.name)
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


def _check_cells(cells, n_corners, n_points, name) -> np.ndarray:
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


def map_reference(mesh: Mesh, surface: Callable) -> np.ndarray:
    """Curved stress-free reference coordinates q0 from a surface map (Sec. 7.2).

    ``surface(xy)`` takes straight mid-surface points (N, 2) (the mesh's x, y) and
    returns ``(X, X_x, X_y)``, each (N, 3): the mapped point and its two
    derivatives. Nodal gradients: r_x = X_x, r_y = X_y, r_z = unit normal
    X_x x X_y / |X_x x X_y| (thickness kept); director slopes = that normal.
    The straight mesh must lie in a plane z = const.
    """
    if np.ptp(mesh.straight[:, 2]) != 0.0:
        raise ValueError("a surface map needs a flat straight mesh in a plane z = const")
    X, Xx, Xy = (np.asarray(a, float) for a in surface(mesh.straight[:, :2]))
    for name, a in (("X", X), ("X_x", Xx), ("X_y", Xy)):
        if a.shape != (mesh.n_nodes, 3) or not np.all(np.isfinite(a)):
            raise ValueError(f"surface map must return finite {name} of shape ({mesh.n_nodes}, 3)")
    n = np.cross(Xx, Xy)
    norm = np.linalg.norm(n, axis=1)
    if np.any(norm <= 0):
        raise ValueError(f"surface map is singular at node(s) {np.flatnonzero(norm <= 0)[:10].tolist()}")
    n /= norm[:, None]
    out = []
    for k, kind in enumerate(mesh.node_kinds):
        out.append(X[k])
        if kind == "full":
            out += [Xx[k], Xy[k], n[k]]
        elif kind == "director":
            out.append(n[k])
    return np.concatenate(out)


# ----------------------------------------------------------- surface maps
def cylindrical_panel(radius: float, axis_z: float | None = None):
    """Map (x, y) -> cylinder of ``radius`` about an axis parallel to y through (0, 0, axis_z)
    (default -radius: the panel touches the plane z = 0 along x = 0); x is the arc length
    from the top, (0, y, axis_z + radius); the normal points away from the axis."""
    centre = -radius if axis_z is None else axis_z

    def surface(xy):
        x, y = xy[:, 0], xy[:, 1]
        a = x / radius
        X = np.c_[radius * np.sin(a), y, centre + radius * np.cos(a)]
        Xx = np.c_[np.cos(a), 0 * a, -np.sin(a)]
        Xy = np.c_[0 * a, 1 + 0 * a, 0 * a]
        return X, Xx, Xy
    return surface


def twisted_plate(twist_per_length: float):
    """Map (x, y) -> plate twisted about the x axis by ``twist_per_length`` [rad/m]."""
    def surface(xy):
        x, y = xy[:, 0], xy[:, 1]
        a = twist_per_length * x
        X = np.c_[x, y * np.cos(a), y * np.sin(a)]
        Xx = np.c_[1 + 0 * x, -y * twist_per_length * np.sin(a), y * twist_per_length * np.cos(a)]
        Xy = np.c_[0 * x, np.cos(a), np.sin(a)]
        return X, Xx, Xy
    return surface


def spherical_cap(radius: float, centre_xy=(0.0, 0.0)):
    """Map (x, y) -> sphere of ``radius`` above the plane, apex at ``centre_xy`` (z = 0)."""
    cx, cy = centre_xy

    def surface(xy):
        x, y = xy[:, 0] - cx, xy[:, 1] - cy
        h = np.sqrt(radius**2 - x**2 - y**2)
        X = np.c_[xy[:, 0], xy[:, 1], h - radius]
        Xx = np.c_[np.ones_like(x), 0 * x, -x / h]
        Xy = np.c_[0 * x, np.ones_like(x), -y / h]
        return X, Xx, Xy
    return surface


# ------------------------------------------------------- structured meshes
def coincident_pairs(points, tol: float = 1e-9) -> np.ndarray:
    """(T, 2) pairs (i < j) of points (N, 3) at the same place, within ``tol`` x the mesh size."""
    from scipy.spatial import cKDTree
    P = np.asarray(points, float)
    size = max(np.ptp(P, axis=0).max(), 1e-300)
    pairs = cKDTree(P).query_pairs(tol * size, output_type="ndarray")
    return np.sort(pairs, axis=1) if len(pairs) else np.zeros((0, 2), np.int64)


def tube(element, radius: float, length: float, thickness: float, n_around: int, n_along: int,
         pattern: str = "symmetric") -> "Mesh":
    """Closed circular tube, axis y in [0, length] through the origin, wall mid-surface radius
    ``radius`` [m]: the (arc length, y) rectangle in ``n_around`` x ``n_along`` macro-elements
    wrapped round by :func:`cylindrical_panel` (analytic curved reference; arc length 0 at the
    top, (0, y, radius)); the seam nodes at arc length 0 and 2 pi radius are tied (``mesh.ties``)."""
    _check_lengths(radius=radius, length=length, thickness=thickness)
    pts, cells = rectangle_triangulation(2 * np.pi * radius, length, n_around, n_along, pattern)
    mesh = Mesh.from_arrays(pts, cells, element, thickness, reference=cylindrical_panel(radius, axis_z=0.0))
    mesh.ties = coincident_pairs(mesh.positions(mesh.q0))
    return mesh


def rectangle_triangulation(length: float, width: float, nx: int, ny: int,
                            pattern: str = "symmetric") -> tuple[np.ndarray, np.ndarray]:
    """Triangulate [0, length] x [0, width] (z = 0) with nx x ny macro-elements.

    pattern ``"asymmetric"``: each macro square cut by its diagonal from the lower
    left to the upper right corner into 2 triangles (Fig. 11);
    ``"symmetric"``: 8 triangles around the macro centre, nodes at the 4 corners,
    4 edge midpoints and the centre (Fig. 16): 8 nx ny triangles.
    Returns points (N, 3) and counter-clockwise triangles (E, 3).
    """
    if pattern not in ("symmetric", "asymmetric"):
        raise ValueError(f"pattern must be 'symmetric' or 'asymmetric', got {pattern!r}")
    for name, n in (("nx", nx), ("ny", ny)):
        if int(n) != n or n < 1:
            raise ValueError(f"{name} must be a positive integer, got {n!r}")
    _check_lengths(length=length, width=width)
    sub = 2 if pattern == "symmetric" else 1
    gx, gy = sub * nx + 1, sub * ny + 1
    X, Y = np.meshgrid(np.linspace(0, length, gx), np.linspace(0, width, gy), indexing="ij")
    points = np.c_[X.ravel(), Y.ravel(), np.zeros(X.size)]
    idx = np.arange(gx * gy).reshape(gx, gy)
    tris = []
    for i in range(nx):
        for j in range(ny):
            if pattern == "asymmetric":
                a, b, c, d = idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]
                tris += [(a, b, c), (a, c, d)]
            else:
                I, J = 2 * i, 2 * j
                ring = [idx[I, J], idx[I + 1, J], idx[I + 2, J], idx[I + 2, J + 1],
                        idx[I + 2, J + 2], idx[I + 1, J + 2], idx[I, J + 2], idx[I, J + 1]]
                ctr = idx[I + 1, J + 1]
                tris += [(ctr, ring[k], ring[(k + 1) % 8]) for k in range(8)]
    return points, np.array(tris, dtype=np.int64)


def patch_triangulation(length: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Irregular, distorted 10-triangle mesh of [0, length] x [0, width] for the patch test (Sec. 9.2).

    The paper's node table (Table 3) was lost; this mesh has 9 nodes: the 4
    corners, 2 off-centre nodes on the lower and upper sides and 3 interior
    nodes, so no two triangles are congruent. Returns points (9, 3), triangles (10, 3).
    """
    _check_lengths(length=length, width=width)
    unit = np.array([(0, 0), (1, 0), (1, 1), (0, 1), (0.45, 0), (0.6, 1),
                     (0.25, 0.4), (0.7, 0.35), (0.5, 0.7)], float)
    tris = np.array([[5, 8, 2], [8, 5, 3], [6, 3, 0], [6, 8, 3], [4, 6, 0],
                     [7, 4, 1], [2, 7, 1], [8, 7, 2], [6, 7, 8], [7, 6, 4]])
    return np.c_[unit * [length, width], np.zeros(len(unit))], tris


def patch_mesh(element, length: float, width: float, thickness: float) -> "Mesh":
    """The patch-test mesh of [0, length] x [0, width]: :func:`patch_triangulation` for
    triangles; for the rectangle (parallelograms only) an uneven 3 x 3 grid."""
    etype = element_type(element)
    if etype.cell == "quad":
        pts, cells = tensor_quad_grid([0, 0.3 * length, 0.65 * length, length], [0, 0.4 * width, 0.7 * width, width])
    else:
        pts, cells = patch_triangulation(length, width)
    return Mesh.from_arrays(pts, cells, etype, thickness)


def tensor_quad_grid(xs, ys) -> tuple[np.ndarray, np.ndarray]:
    """Quads of the tensor grid xs x ys (strictly increasing coordinate arrays)."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    if np.any(np.diff(xs) <= 0) or np.any(np.diff(ys) <= 0):
        raise ValueError("grid coordinates must be strictly increasing")
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    points = np.c_[X.ravel(), Y.ravel(), np.zeros(X.size)]
    idx = np.arange(X.size).reshape(len(xs), len(ys))
    quads = [(idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1])
             for i in range(len(xs) - 1) for j in range(len(ys) - 1)]
    return points, np.array(quads, dtype=np.int64)


def quad_grid(length: float, width: float, nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """Rectangular grid of nx x ny counter-clockwise quads on [0, length] x [0, width]."""
    _check_lengths(length=length, width=width)
    return tensor_quad_grid(np.linspace(0, length, nx + 1), np.linspace(0, width, ny + 1))


def _check_lengths(**values):
    for k, v in values.items():
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{k} must be positive, got {v!r}")


def plate(element, length: float, width: float, thickness: float, nm: int = 1,
          pattern: str = "symmetric", ny: int | None = None, reference: Callable | None = None,
          origin=(0.0, 0.0, 0.0)) -> Mesh:
    """The paper's rectangular plate [0, length] x [0, width], mid-surface z = 0, moved by
    ``origin`` (3,) [m] (its corner (0, 0, 0) goes there; e.g. a blade root at the hub radius;
    a ``reference`` map then receives the moved straight coordinates).

    Triangles use ``nm`` x ``ny`` (default nm) macro-elements of ``pattern``;
    the rectangle element uses an nm x ny quad grid (``pattern`` is ignored).
    """
    etype = element_type(element)
    ny = nm if ny is None else ny
    if etype.cell == "quad":
        pts, cells = quad_grid(length, width, nm, ny)
    else:
        pts, cells = rectangle_triangulation(length, width, nm, ny, pattern)
    o = np.asarray(origin, float)
    if o.shape != (3,) or not np.all(np.isfinite(o)):
        raise ValueError(f"origin must be a finite point of shape (3,), got {o.tolist()}")
    pts = np.c_[pts, np.zeros(len(pts))] if pts.shape[1] == 2 else pts
    return Mesh.from_arrays(pts + o, cells, etype, thickness, reference=reference)


def transform_coordinates(mesh: Mesh, q: np.ndarray, mapping: Callable, jacobian: Callable) -> np.ndarray:
    """Push the nodal coordinates ``q`` (n,) through a 3D map phi: X -> phi(X).

    ``mapping(X)`` and ``jacobian(X)`` take node positions (N, 3) and return
    (N, 3) and (N, 3, 3). Positions become phi(r), gradient vectors g (r_x, r_y,
    r_z or the director slope) become dphi(r) g. Exact for affine maps
    (rigid motions, homogeneous deformations), which the patch and rigid-body
    tests use; a useful smooth large deformation otherwise.
    """
    q = np.asarray(q, float)
    if q.shape != (mesh.n_coordinates,):
        raise ValueError(f"q must have shape ({mesh.n_coordinates},), got {q.shape}")
    vec = q.reshape(-1, 3).copy()
    pos_slots = mesh.offsets[:-1]
    X = vec[pos_slots]
    phi, dphi = np.asarray(mapping(X), float), np.asarray(jacobian(X), float)
    owner = np.repeat(np.arange(mesh.n_nodes), np.diff(mesh.offsets))
    is_pos = np.zeros(len(vec), bool)
    is_pos[pos_slots] = True
    out = np.einsum("sij,sj->si", dphi[owner], vec)
    out[is_pos] = phi
    return out.ravel()
