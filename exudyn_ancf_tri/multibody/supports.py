"""Support conditions of a shell edge as coordinate selections (pure numpy, on a Mesh).

What a shell user calls a support is, for these elements, a set of nodal coordinates held
at their reference values; this module says which ones, beside
:meth:`~exudyn_ancf_tri.meshes.mesh.Mesh.symmetry_coordinates`. Each function returns global
coordinate indices to pass to ``body.fix_coordinates`` (Exudyn) or as ``fixed`` to
:func:`~exudyn_ancf_tri.kernels.statics.solve_static`.

The coordinates a node carries (in the straight coordinates x, y, z of the flat mesh the
elements are defined on; for a plate in the xy plane they are the global axes):

==========================  =====================  ==========================================
node                        vectors                meaning
==========================  =====================  ==========================================
ANCF corner (FNMC, TN1,     r, r_x, r_y, r_z       position and its derivatives along the
TN2, TN1Q, RECT)                                   straight x, y (in-plane) and z (the fibre
                                                   through the thickness)
TNL / SNQ node              r, r_z                 position and the fibre (director) slope
FNMC centre node            r                      position only
==========================  =====================  ==========================================

Along an edge of an ANCF element the position is a cubic in the edge's arc length,
interpolated from r and the gradient along the edge r_s at its two end nodes; r_s is r_x
or r_y when the edge runs along the straight x or y axis. So fixing r alone holds the
edge at its nodes only, while r together with r_s holds the whole edge line. TNL edges are
linear and SNQ edges quadratic in the node positions alone: their edges stay in place when
their nodes' positions do.

Node selection: :func:`nodes_on_segment`, :func:`nodes_where`; the outer boundary is
``mesh.boundary_nodes()``. Supports: :func:`clamped_coordinates`,
:func:`simply_supported_coordinates` (soft or hard), :func:`rigid_diaphragm_coordinates`.

Example (a square plate simply supported on all four edges, hard)::

    a = 1.0
    corners = [(0, 0, 0), (a, 0, 0), (a, a, 0), (0, a, 0)]
    fixed = np.unique(np.concatenate([
        simply_supported_coordinates(mesh, nodes_on_segment(mesh, p, q), kind="hard")
        for p, q in zip(corners, corners[1:] + corners[:1])]))
    body.fix_coordinates(fixed)
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri.meshes.mesh import Mesh

AXES = "xyz"


# ----------------------------------------------------------------- node selection
def _node_positions(mesh: Mesh, configuration: str) -> np.ndarray:
    if configuration == "straight":
        return mesh.straight
    if configuration == "reference":
        return mesh.positions(mesh.q0)
    raise ValueError(f"configuration must be 'straight' or 'reference', got {configuration!r}")


def nodes_on_segment(mesh: Mesh, a, b, *, atol: float = 1e-9, configuration: str = "straight") -> np.ndarray:
    """Nodes (indices, ordered from ``a`` to ``b``) lying on the straight segment a-b (3,) [m].

    configuration: ``"straight"`` (the flat mesh, e.g. (arc length, y) for a tube) or
    ``"reference"`` (the stress-free, possibly curved positions). A node is on the segment
    within ``atol`` times the mesh size. No node on it is a ValueError.
    """
    X = _node_positions(mesh, configuration)
    a, b = (np.asarray(p, float) for p in (a, b))
    if a.shape != (3,) or b.shape != (3,) or not np.all(np.isfinite(np.r_[a, b])):
        raise ValueError(f"segment end points must be finite 3-vectors, got {a!r}, {b!r}")
    size = max(np.ptp(X, axis=0).max(), 1e-300)
    d = b - a
    length = np.linalg.norm(d)
    if length <= atol * size:
        raise ValueError(f"segment from {a.tolist()} to {b.tolist()} has zero length")
    s = np.clip((X - a) @ d / length**2, 0.0, 1.0)                 # (N,) parameter of the closest point
    dist = np.linalg.norm(X - (a + s[:, None] * d), axis=1)
    hit = np.flatnonzero(dist <= atol * size)
    if not hit.size:
        k = int(np.argmin(dist))
        raise ValueError(f"no node of the {configuration} mesh lies on the segment {a.tolist()} - {b.tolist()} "
                         f"(nearest: node {k} at {X[k].tolist()}, {dist[k]:.3g} m away)")
    return hit[np.argsort(s[hit], kind="stable")]


def nodes_where(mesh: Mesh, predicate: Callable, *, configuration: str = "straight") -> np.ndarray:
    """Nodes whose positions satisfy ``predicate(X) -> bool (N,)``, X (N, 3) [m] the
    ``"straight"`` (default) or ``"reference"`` node positions, e.g.
    ``nodes_where(mesh, lambda X: np.isclose(X[:, 0], 0.0))``. None is a ValueError."""
    X = _node_positions(mesh, configuration)
    mask = np.asarray(predicate(X))
    if mask.shape != (mesh.n_nodes,) or mask.dtype != bool:
        raise ValueError(f"predicate must return a boolean array of shape ({mesh.n_nodes},), "
                         f"got {mask.dtype} {mask.shape}")
    if not mask.any():
        raise ValueError(f"no node of the {configuration} mesh satisfies the predicate")
    return np.flatnonzero(mask)


def _check_nodes(mesh: Mesh, nodes) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(nodes))
    if arr.size == 0:
        raise ValueError("empty node set: a support needs at least one node")
    if arr.ndim != 1 or not (np.issubdtype(arr.dtype, np.integer)
                             or (np.issubdtype(arr.dtype, np.floating) and np.all(np.mod(arr, 1) == 0))):
        raise ValueError(f"nodes must be a 1D list of node indices, got {arr!r}")
    arr = arr.astype(np.int64)
    bad = arr[(arr < 0) | (arr >= mesh.n_nodes)]
    if bad.size:
        raise ValueError(f"node(s) {bad[:10].tolist()} do not exist (the mesh has nodes 0..{mesh.n_nodes - 1})")
    return np.unique(arr)


def _check_components(components) -> list[int]:
    comps = list(components)
    if not comps or any(c not in AXES for c in comps) or len(set(comps)) != len(comps):
        raise ValueError(f"components must be distinct letters of 'xyz', got {components!r}")
    return [AXES.index(c) for c in comps]


def _axis_of(direction, what: str, atol: float = 1e-9) -> int:
    """Index of the global axis ``direction`` (3,) lies along, else a ValueError."""
    d = np.asarray(direction, float)
    if d.shape != (3,) or not np.all(np.isfinite(d)) or not np.linalg.norm(d) > 0:
        raise ValueError(f"{what} must be a nonzero finite 3-vector, got {direction!r}")
    d = np.abs(d) / np.linalg.norm(d)
    k = int(np.argmax(d))
    if 1.0 - d[k] > atol:
        raise ValueError(f"{what} {np.asarray(direction, float).tolist()} is not along a global axis: the "
                         "coordinates to fix would be a linear combination of nodal coordinates, which "
                         "fix_coordinates (single coordinates) cannot express. Align the edge with the mesh's "
                         "straight x or y axis (supports along oblique directions are not supported).")
    return k


def _edge_axis(mesh: Mesh, nodes: np.ndarray, edge_direction) -> int:
    """Straight axis (0: x, 1: y) along which the edge through ``nodes`` runs."""
    if edge_direction is None:
        X = mesh.straight[nodes]
        if len(nodes) < 2:
            raise ValueError(f"node {nodes.tolist()} alone does not define an edge direction: "
                             "give edge_direction (straight coordinates)")
        Xc = X - X.mean(axis=0)
        _, sv, vt = np.linalg.svd(Xc)
        size = max(np.ptp(mesh.straight, axis=0).max(), 1e-300)
        if len(sv) > 1 and sv[1] > 1e-9 * size:
            raise ValueError(f"nodes {nodes[:10].tolist()} do not lie on one straight line of the straight mesh: "
                             "give one straight edge at a time (or edge_direction)")
        edge_direction = vt[0]
    k = _axis_of(edge_direction, "edge direction (straight coordinates)")
    if k == 2:
        raise ValueError("edge direction is the straight z axis (the thickness); an edge runs along x or y")
    return k


# ----------------------------------------------------------------- supports
def clamped_coordinates(mesh: Mesh, nodes) -> np.ndarray:
    """Clamped (built-in) edge: every coordinate of ``nodes`` at its reference value.

    ANCF corner nodes: r, r_x, r_y, r_z (12): position and the whole local frame, i.e. no
    displacement, no rotation about any axis, and also no in-plane stretch or shear and no
    thickness change or transverse shear at the node (a rigid clamp, thickness included).
    TNL/SNQ nodes: r, r_z (6): position and the fibre direction (no rotation of the normal).
    FNMC centre nodes: r (3), if given. Returns the global coordinate indices (sorted).
    """
    nodes = _check_nodes(mesh, nodes)
    return np.concatenate([np.arange(mesh.node_coordinates(k).start, mesh.node_coordinates(k).stop)
                           for k in nodes]).astype(np.int64)


def simply_supported_coordinates(mesh: Mesh, nodes, *, kind: str = "soft", components: str = "xyz",
                                 edge_direction=None) -> np.ndarray:
    """Simply supported (hinged) edge through ``nodes``: the edge may rotate about itself.

    kind ``"soft"``: the positions r of the nodes, components ``components`` (global axes;
    default all three, "z" alone is a roller support of a plate in the xy plane). Every
    gradient is free, so on ANCF elements the edge is held at its nodes only: between them
    it is a cubic with free end slopes and may wave (w = 0 at the nodes, not along the
    edge); this converges to the support under refinement.

    kind ``"hard"``: the same, plus the same components of the gradient along the edge r_s
    (r_x or r_y of ANCF corner nodes; the edge must run along the straight x or y axis,
    taken from the nodes or ``edge_direction``, else ValueError): the whole edge line stays
    straight and in place (the cubic has fixed end values and slopes). That also fixes the
    edge's stretch along itself and its rotation in its own plane, both zero on a supported
    line anyway. Free in both kinds: the gradient across the edge and the fibre r_z, i.e.
    the rotation about the edge (the hinge), stretching across it, and the fibre's tilt
    along the edge, which only the transverse shear stiffness resists (Mindlin's "hard"
    support would fix that tilt too). TNL/SNQ nodes carry no in-plane gradient and their
    edges (linear, quadratic) stay in place with their nodes: hard = soft for them. FNMC
    centre nodes: positions only.
    Returns the global coordinate indices (sorted).
    """
    if kind not in ("soft", "hard"):
        raise ValueError(f"kind must be 'soft' or 'hard', got {kind!r}")
    nodes = _check_nodes(mesh, nodes)
    comps = _check_components(components)
    has_gradient = kind == "hard" and any(mesh.node_kinds[k] == "full" for k in nodes)
    along = ("r_x", "r_y")[_edge_axis(mesh, nodes, edge_direction)] if has_gradient else None
    out = []
    for k in nodes:
        names = NODE_VECTORS[mesh.node_kinds[k]]
        vectors = ["r"] + ([along] if along in names else [])
        out += [mesh.coordinate_index(k, v, AXES[c]) for v in vectors for c in comps]
    return np.unique(np.array(out, np.int64))


def rigid_diaphragm_coordinates(mesh: Mesh, nodes, normal, *, edge_direction=None) -> np.ndarray:
    """Rigid diaphragm at a shell end (e.g. a cylinder's end section): rigid in its own
    plane, free out of it.

    normal: the diaphragm plane's normal, ``"x"``, ``"y"``, ``"z"`` or a vector along a
    global axis (an oblique plane is a ValueError: its in-plane components are linear
    combinations of coordinates). Fixed: the two in-plane components of the positions r
    and, on ANCF corner nodes, of the gradient along the edge r_s (r_x or r_y; the edge
    in the straight mesh must run along x or y, e.g. the arc length of :func:`tube`), so
    the whole end curve keeps its in-plane shape and place between the nodes too (no
    ovalization, no in-plane rigid motion or rotation about the axis). Free: the
    out-of-plane (axial) component of r and r_s (warping, axial motion and the rotation
    of the section as in a simple support), and the other gradients (the shell may rotate
    about the edge). This is :func:`simply_supported_coordinates` ``(kind="hard")`` with
    the in-plane components; fix one axial coordinate elsewhere if the body has no other
    axial support. Returns the global coordinate indices (sorted).
    """
    if isinstance(normal, str):
        if normal not in AXES or len(normal) != 1:
            raise ValueError(f"normal must be 'x', 'y', 'z' or a 3-vector along a global axis, got {normal!r}")
        k = AXES.index(normal)
    else:
        k = _axis_of(normal, "diaphragm normal")
    in_plane = "".join(AXES[j] for j in range(3) if j != k)
    return simply_supported_coordinates(mesh, nodes, kind="hard", components=in_plane,
                                        edge_direction=edge_direction)
