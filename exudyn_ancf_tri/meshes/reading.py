"""Mesh files in (through meshio); ParaView files out are in :mod:`exudyn_ancf_tri.results.vtu`.

* :func:`read_mesh`: triangles (or quads for the rectangle) from any file meshio reads
  (gmsh .msh, VTK/VTU, OBJ, ...): unused points dropped, non-manifold edges and mixed
  orientation rejected, a uniformly clockwise planar mesh turned round. A curved surface
  that is a graph over its best-fit plane gets nodal gradients from local surface fits
  (:func:`curved_mesh`).

Which reading suits which file:

* a planar file: ``read_mesh(path, element, h)``, used as it is;
* a gently curved panel or cap (every cell within :data:`STEEP_TILT_DEG` of the best-fit plane):
  the same call, read as a graph over that plane; its straight axes are the plane's principal
  directions and its in-plane coordinates the projection;
* a steep or closed surface (a quarter cylinder, a half sphere, a tube), or one whose symmetry
  planes or supports should lie along the straight axes: ``uv=`` with (u, v) arc-length
  coordinates (a cylinder: u = R times the angle, v along the axis; a closed one lists its seam
  nodes twice). The graph reading warns on a steep surface and refuses one that folds over;
* a folded or faceted surface (an L-section, a box): ``faceted=True``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from exudyn_ancf_tri.core.elements import element as element_type
from exudyn_ancf_tri.meshes.mesh import Mesh, check_cells, coincident_pairs
from exudyn_ancf_tri.meshes.reference_surfaces import map_reference

#: the graph reading warns when a cell is tilted more than this [deg] from the best-fit plane:
#: fitted in projected coordinates, a quarter cylinder (cells up to 40-42 deg) comes out with a
#: radius error between the nodes 5 (6 cells along the arc) to 30 (12 cells) times that of
#: arc-length (u, v) coordinates (jittered Delaunay meshes, tests/test_fileio.py); a 60 deg arc
#: (cells up to 28 deg) 6 to 27 times, at a fifth of the quarter cylinder's error
STEEP_TILT_DEG = 35.0


def read_mesh(path, element, thickness, *, reference=None, uv=None, faceted: bool = False) -> Mesh:
    """Read a planar or curved triangle (or quad, for ``"RECT"``) mesh from ``path``.

    Planar meshes are used as they are (``reference``: an optional surface map, see
    :func:`~exudyn_ancf_tri.meshes.mesh.map_reference`); a curved surface that is a graph over its
    best-fit plane is parametrized by the projection (:func:`curved_mesh`; a warning where it is
    steep, an error where it folds over); any other surface, closed ones included, needs ``uv``:
    the name of a point-data array (N, 2) in the file, or such an array, giving (u, v) surface
    coordinates [m], best arc lengths (:func:`surface_mesh`). Which suits which file: the
    module docstring.
    ``faceted=True``: a folded or faceted surface (an L-section, a box) taken as it is, every
    cell flat, nodes on a fold shared by the cells on both sides: the ANCF nodes' gradients
    are the global axes there, so the fold is welded (one deformation gradient at the node),
    as with :meth:`Mesh.from_arrays` and (N, 3) points. Cells must be consistently oriented.

    6-node triangles: SNQ takes the file's mid-side nodes as the reference positions of its
    mid-side nodes (curved edges, e.g. on a hole, or points on a curved surface), with the
    straight configuration's mid-side nodes at the chord midpoints; the ANCF triangles and
    TNL have no mid-side nodes and use the corners. Raises ValueError for a file without
    such cells, non-manifold edges (an edge in more than two cells) or mixed orientation;
    other checks as :meth:`Mesh.from_arrays`.
    """
    import meshio
    etype = element_type(element)
    m = meshio.read(str(path))
    wanted = ("triangle", "triangle6") if etype.cell == "triangle" else ("quad", "quad8", "quad9")
    nc = etype.n_corners()
    found = [c for c in m.cells if c.type in wanted]
    if found:                                                    # a mixed file: split its quads, or refuse
        found = found + _split_quads(m.cells, etype, path)
    if not found:
        raise ValueError(f"{path}: no {' or '.join(wanted)} cells (found {sorted({c.type for c in m.cells})})")
    all_points = np.asarray(m.points, float)
    if all_points.shape[1] == 2:
        all_points = np.c_[all_points, np.zeros(len(all_points))]
    cells = np.vstack([c.data[:, :nc] for c in found]).astype(np.int64)
    used, cells = np.unique(cells, return_inverse=True)
    cells = cells.reshape(-1, nc)
    points = all_points[used]
    bad = np.flatnonzero(~np.all(np.isfinite(points), axis=1))
    if bad.size:
        raise ValueError(f"{path}: point(s) {used[bad[:10]].tolist()} (file numbering) have non-finite "
                         f"coordinates, e.g. {all_points[used[bad[0]]].tolist()}")
    try:
        check_cells(cells, nc, len(points), etype.name)              # duplicates, repeated nodes
    except ValueError as exc:
        raise ValueError(f"{path}: {exc} (file cells in the order {[c.type for c in found]})") from None
    _check_manifold(cells, path)
    if uv is not None:
        if reference is not None:
            raise ValueError("give either uv (a parametrized surface) or reference (a map of a planar mesh)")
        if isinstance(uv, str):
            if uv not in m.point_data:
                raise ValueError(f"{path}: no point data {uv!r} (has {sorted(m.point_data)})")
            uv = m.point_data[uv]
        uv = np.asarray(uv, float)
        if uv.ndim != 2 or uv.shape[0] != len(all_points) or uv.shape[1] < 2:
            raise ValueError(f"{path}: uv must have shape ({len(all_points)}, 2), got {uv.shape}")
        mesh = surface_mesh(points, cells, uv[used, :2], etype, thickness, source=path)
    elif faceted:
        if reference is not None:
            raise ValueError("a faceted mesh is its own reference; reference= is for planar meshes")
        mesh = Mesh.from_arrays(points, cells, etype, thickness)
    elif np.ptp(points[:, 2]) == 0.0:
        v = points[cells]
        signed = np.cross(v[:, 1] - v[:, 0], v[:, -1] - v[:, 0])[:, 2]
        if np.all(signed < 0):
            cells = cells[:, ::-1].copy()                       # a uniformly clockwise file
        elif np.any(signed < 0):
            bad = np.flatnonzero(signed < 0)
            raise ValueError(f"{path}: mixed orientation, cells {bad[:10].tolist()} are clockwise "
                             f"and {int(np.sum(signed > 0))} counter-clockwise")
        mesh = Mesh.from_arrays(points, cells, etype, thickness, reference=reference)
    else:
        if reference is not None:
            raise ValueError("a curved mesh makes its own reference; reference= is for planar meshes")
        mesh = curved_mesh(points, cells, etype, thickness, source=path)
    if "midside" in etype.node_roles and all(c.type == "triangle6" for c in found):
        _use_file_midside_nodes(mesh, np.vstack([c.data for c in found]).astype(np.int64), all_points, used)
    return mesh


def _split_quads(cells, etype, path) -> list:
    """Cells of the other shape in a mixed file: for a triangle element, 4-node quads become two
    triangles each (corners 0-1-2 and 0-2-3, same orientation), with a warning that says so; for
    the quad element, triangles are an error. Higher-order cells of the other shape: an error."""
    import warnings
    import meshio
    tri = etype.cell == "triangle"
    other = [c for c in cells if c.type in (("quad", "quad8", "quad9") if tri else ("triangle", "triangle6"))]
    if not other:
        return []
    kinds = sorted({c.type for c in other})
    n = sum(len(c.data) for c in other)
    if not tri:
        raise ValueError(f"{path}: the file mixes {n} {'/'.join(kinds)} cells with the quads; the {etype.name} "
                         "element takes quadrilaterals only (mesh the surface with quads, or use a triangle element)")
    if kinds != ["quad"]:
        raise ValueError(f"{path}: the file mixes {n} {'/'.join(kinds)} cells with the triangles; only 4-node quads "
                         "can be split into triangles (mesh the surface with triangles only)")
    warnings.warn(f"{path}: the file mixes {n} quad cells with the triangles; each quad is split into two "
                  f"triangles (corners 0-1-2 and 0-2-3), {2 * n} triangles added", stacklevel=3)
    data = np.vstack([c.data for c in other]).astype(np.int64)
    return [meshio.CellBlock("triangle", np.vstack([data[:, [0, 1, 2]], data[:, [0, 2, 3]]]))]


def _use_file_midside_nodes(mesh: Mesh, cells6: np.ndarray, points: np.ndarray, used: np.ndarray) -> None:
    """Set the reference positions of ``mesh``'s mid-side nodes to the file's (in place).

    cells6 (E, 6): file triangles, corners then mid-sides of edges 0-1, 1-2, 2-0 (gmsh/VTK
    order), in file point indices; ``used`` maps mesh corner index -> file point index.
    """
    n = len(points)
    edges = np.array([(0, 1), (1, 2), (2, 0)])
    file_keys = np.sort(cells6[:, edges], axis=2)                      # (E, 3, 2)
    file_keys = (file_keys[..., 0] * n + file_keys[..., 1]).ravel()
    file_mid = cells6[:, 3:6].ravel()
    order = np.argsort(file_keys)
    corners = used[mesh.connectivity[:, :3]]                           # mesh corners in file indices
    keys = np.sort(corners[:, edges], axis=2)
    keys = keys[..., 0] * n + keys[..., 1]                             # (E, 3)
    where = order[np.searchsorted(file_keys, keys, sorter=order)]
    mid_nodes = mesh.connectivity[:, 3:6]
    mesh.q0[mesh.position_indices[mid_nodes.ravel()]] = points[file_mid[where].ravel()]


def curved_mesh(points, cells, element, thickness, source="mesh") -> Mesh:
    """A curved triangulated surface that is a graph over its best-fit plane: its (u, v)
    parametrization is the projection onto that plane (see :func:`surface_mesh`).

    points (N, 3) [m], cells (E, 3). Raises ValueError where cells fold over in the projection
    (not a graph: a closed cylinder, more than a half cylinder); warns (UserWarning) where a cell is
    tilted more than :data:`STEEP_TILT_DEG` from the plane (a quarter cylinder): both point to
    ``read_mesh(..., uv=...)``."""
    import warnings
    P = np.asarray(points, float)
    cells = np.asarray(cells, np.int64)
    c = P.mean(axis=0)
    _, _, Vt = np.linalg.svd(P - c)
    uv = (P - c) @ Vt.T[:, :2]
    signed = _signed_areas(uv, cells)
    if np.all(signed < 0):                                # the other side of the plane
        uv[:, 1] *= -1
        signed = -signed
    if np.any(signed <= 0):
        raise ValueError(f"{source}: the surface is not a graph over its best-fit plane (cells "
                         f"{np.flatnonzero(signed <= 0)[:10].tolist()} fold over; a closed cylinder or tube, "
                         "more than half a cylinder or sphere, is none); give (u, v) arc-length "
                         "coordinates for such surfaces (read_mesh(..., uv=...); a closed one lists its seam "
                         "nodes twice), or read a folded or faceted surface as it is (read_mesh(..., faceted=True))")
    v = P[cells]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    cos_tilt = np.clip(0.5 * signed / np.maximum(area, 1e-300), 0.0, 1.0)   # projected / true area
    tilt = float(np.degrees(np.arccos(cos_tilt.min())))
    if tilt > STEEP_TILT_DEG:
        warnings.warn(f"{source}: read as a graph over its best-fit plane, the surface is steep: cells up to "
                      f"{tilt:.0f} deg from that plane (more than {STEEP_TILT_DEG:g}; e.g. a quarter cylinder). The "
                      "straight mesh is the projection, those cells shrunk to "
                      f"{cos_tilt.min():.2f} of their size, its axes the plane's principal directions (not "
                      "your symmetry planes'), and the nodal gradients are fitted in the projected "
                      "coordinates: a quarter cylinder's reference radius comes out 5 to 30 times less "
                      "accurate than with arc lengths. Give (u, v) arc-length coordinates: read_mesh(..., "
                      "uv=...) (a cylinder: u = R times the angle, v along its axis)", stacklevel=3)
    return surface_mesh(P, cells, uv, element, thickness, source=source)


def surface_mesh(points, cells, uv, element, thickness, source="mesh", seam_tol: float = 1e-9) -> Mesh:
    """A curved surface from its triangulation and a (u, v) parametrization of it.

    points (N, 3) node positions [m], cells (E, 3) triangles, uv (N, 2) parameters [m] (a
    length scale: the straight configuration is the flat (u, v) mesh, so u, v should be
    roughly arc lengths). Reference: the given 3D positions; nodal gradients r_u, r_v from a
    quadratic least-squares fit of X(u, v) over each corner node's two-ring (so the same for
    every element at a node), r_z = the unit normal; mid-side and centre nodes lie on the
    nearest corner node's fitted surface.

    Closed or periodic surfaces (a tube, a torus): give the seam nodes twice, at the same 3D
    position with their two (u, v) values; the parametrization must continue across the seam
    by a translation in (u, v). The two copies then share one fit (over both sides), hence
    identical coordinates, and are listed in ``mesh.ties``; ``add_plate`` joins them with
    coordinate constraints. Raises ValueError if a fit does not represent the surface (a
    parametrization that jumps or folds).
    """
    etype = element_type(element)
    P = np.asarray(points, float)
    UV = np.asarray(uv, float)
    cells = np.asarray(cells, np.int64)
    if UV.shape != (len(P), 2):
        raise ValueError(f"{source}: uv must have shape ({len(P)}, 2), got {UV.shape}")
    if np.all(_signed_areas(UV, cells) < 0):
        cells = cells[:, ::-1].copy()                     # clockwise in (u, v): turn round
    try:
        flat = Mesh.from_arrays(np.c_[UV, np.zeros(len(UV))], cells, etype, thickness)
    except ValueError as exc:                 # name the frame the positions refer to
        raise ValueError(f"{source}: in the (u, v) plane (u, v, 0): {exc}") from None
    fits = _surface_fits(P, UV, cells, coincident_pairs(P, seam_tol), source)   # (N, 5, 3): u, v, uu, uv, vv

    def surface(xy):
        near = np.argmin(((xy[:, None, :] - UV[None]) ** 2).sum(-1), axis=1)
        du, dv = (xy - UV[near]).T
        a = fits[near]
        X = P[near] + (du[:, None] * a[:, 0] + dv[:, None] * a[:, 1] + (du**2)[:, None] * a[:, 2]
                       + (du * dv)[:, None] * a[:, 3] + (dv**2)[:, None] * a[:, 4])
        Xu = a[:, 0] + 2 * du[:, None] * a[:, 2] + dv[:, None] * a[:, 3]
        Xv = a[:, 1] + du[:, None] * a[:, 3] + 2 * dv[:, None] * a[:, 4]
        return X, Xu, Xv
    flat.q0 = map_reference(flat, surface)
    flat.ties = coincident_pairs(flat.positions(flat.q0), seam_tol)     # corner and mid-side copies
    return flat


def _signed_areas(uv: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Twice the signed (u, v) area of each triangle (E,)."""
    a, b = uv[cells[:, 1]] - uv[cells[:, 0]], uv[cells[:, 2]] - uv[cells[:, 0]]
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def _surface_fits(P, UV, cells, ties, source) -> np.ndarray:
    """Per corner node, least-squares X - X_k = sum_m a_m b_m(du, dv), b = (du, dv, du^2,
    du dv, dv^2), over its two-ring; seam copies pool their rings (neighbours seen from
    each copy's own (u, v)). Returns a (N, 5, 3)."""
    n = len(P)
    ring = [set() for _ in range(n)]
    for tri in cells:
        for a in tri:
            ring[a].update(tri.tolist())
    group = {k: {k} for k in range(n)}
    for a, b in ties:                                     # copies of one point (transitively)
        g = group[a] | group[b]
        for k in g:
            group[k] = g
    out = np.zeros((n, 5, 3))
    done = {}
    for k in range(n):
        key = min(group[k])
        if key not in done:
            du, dX = [], []
            for c in group[k]:                            # each copy's two-ring, from that copy
                two = set().union(*(ring[j] for j in ring[c])) - group[k]
                idx = np.fromiter(two, int)
                du.append(UV[idx] - UV[c])
                dX.append(P[idx] - P[c])
            d, dX = np.vstack(du), np.vstack(dX)
            A = np.c_[d[:, 0], d[:, 1], d[:, 0] ** 2, d[:, 0] * d[:, 1], d[:, 1] ** 2]
            coef, *_ = np.linalg.lstsq(A, dX, rcond=None)
            misfit = np.abs(A @ coef - dX).max()
            if misfit > 0.05 * np.linalg.norm(dX, axis=1).max():
                raise ValueError(f"{source}: the (u, v) parametrization does not describe the surface "
                                 f"smoothly around node {k} (fit misfit {misfit:.3g}): a seam must "
                                 "continue by a translation in (u, v); a fold or a kink is no smooth "
                                 "surface: read it with read_mesh(..., faceted=True)")
            done[key] = coef
        out[k] = done[key]
    return out


def _check_manifold(cells: np.ndarray, path) -> None:
    edges = np.sort(np.stack([cells, np.roll(cells, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    if np.any(counts > 2):
        edge = uniq[counts > 2][0]
        owners = np.flatnonzero(np.isin(cells, edge).sum(axis=1) == 2)
        raise ValueError(f"{path}: non-manifold edge {edge.tolist()} is shared by cells {owners.tolist()}")
