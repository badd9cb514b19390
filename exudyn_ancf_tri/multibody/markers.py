"""Where a plate body can be held: position markers at straight-mesh points, markers of single
mesh coordinates, coordinates fixed to ground and tied node pairs.

Points are (3,) [m] in the straight (reference parameter) mesh; mesh coordinates are the
global indices of ``mesh.coordinate_index`` (0..n-1). A point at a mesh node gets an exact
``MarkerNodePosition``; elsewhere a ``MarkerSuperElementPosition`` weights the enclosing
element's corner nodes linearly. Fixed and tied coordinates are ``CoordinateConstraint`` s;
the body remembers them (``fixed_coordinates``, ``tied_coordinates``) so that no redundant
constraint is added later (:mod:`~exudyn_ancf_tri.multibody.claims`,
:mod:`~exudyn_ancf_tri.multibody.initial_conditions`).

:class:`PlateMarkers` is a mixin of :class:`~exudyn_ancf_tri.multibody.body.PlateBody`.
"""
from __future__ import annotations

from types import MappingProxyType

import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri.multibody.arguments import as_point, coordinate_indices


class PlateMarkers:
    """Markers, fixed coordinates and ties of a PlateBody (a mixin; the state lives in PlateBody:
    ``mesh``, ``kernels``, ``active``, ``point_nodes``, ``gradient_nodes``, ``_fixed``, ``_tied``)."""

    @property
    def fixed_coordinates(self) -> frozenset:
        """Mesh coordinates fixed to ground by :meth:`fix_coordinates` (pinned ones not included)."""
        return frozenset(self._fixed)

    @property
    def tied_coordinates(self) -> MappingProxyType:
        """Tied mesh coordinate -> its partner (both directions), from :meth:`tie_nodes`; read-only."""
        return MappingProxyType(self._tied)

    def node_at(self, point) -> int:
        """Index of the mesh node at ``point`` (3,) [m] of the straight mesh (ValueError if none)."""
        return self.mesh.node_at(point)

    def marker(self, point) -> int:
        """Position marker at ``point`` (3,) of the straight mesh.

        At a mesh node: ``MarkerNodePosition`` on its NodePoint (exact). Elsewhere: a
        ``MarkerSuperElementPosition`` weighting the enclosing element's corner
        NodePoints with the point's linear (barycentric or bilinear) coordinates:
        exact for a flat reference and its rigid motions, an approximation of the
        cubic field under deformation (and of a curved reference); put a node at a
        point that needs an exact joint.
        """
        node, corners, w = self._marker_weights(point)
        if node is not None:
            return self.mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=self.point_nodes[node]))
        import warnings
        warnings.warn(f"point {np.round(as_point(point, 'point'), 9).tolist()} is not a mesh node: its marker weights "
                      f"the corner nodes {corners.tolist()} linearly (exact in rigid motion, approximate under "
                      "deformation); put a node there for an exact joint or load", stacklevel=3)
        local = [self._local_point_index[k] for k in corners]
        return self.mbs.AddMarker(ei.MarkerSuperElementPosition(
            bodyNumber=self.object_number, meshNodeNumbers=local, weightingFactors=list(w)))

    def _marker_weights(self, point):
        """(node, None, None) at a node, else (None, corner nodes, linear weights)."""
        point = as_point(point, "point")
        try:
            return self.mesh.node_at(point), None, None
        except ValueError:
            pass
        e, p = self.kernels.locate(point)[0]
        corners = self.mesh.connectivity[e, :self.mesh.element.n_corners()]
        if self.mesh.element.cell == "triangle":
            w = p[:3]
        else:
            u, v = p[0], p[1]
            w = np.array([(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v])
        if any(self.pinned_node(k) for k in corners):
            raise ValueError(f"point {list(point)} lies next to a pinned node; Exudyn's weighted "
                             "markers cannot use ground nodes")
        return None, corners, w

    def marker_reference_position(self, point) -> np.ndarray:
        """Reference position [m] of the marker :meth:`marker` makes for ``point``."""
        node, corners, w = self._marker_weights(point)
        X = self.mesh.positions(self.mesh.q0)
        return X[node] if node is not None else w @ X[corners]

    def pinned_node(self, node: int) -> bool:
        """Whether mesh node ``node``'s position is eliminated (``add_plate(..., pinned=...)``)."""
        return not np.isin(3 * self.mesh.offsets[node], self.active)

    def fix_coordinates(self, coordinates) -> list[int]:
        """Fix mesh coordinates (global indices, e.g. from ``mesh.coordinate_index``) at their
        reference values with CoordinateConstraints to a ground node. Returns the constraints.
        (For explicit solvers pin positions with ``add_plate(..., pinned=...)`` instead.)
        An index outside 0..n-1 (negative ones included) is a ValueError naming it."""
        coordinates = coordinate_indices(coordinates, self.mesh.n_coordinates, "fix_coordinates")
        if not hasattr(self, "_ground_node"):
            self._ground_node = self.mbs.AddNode(ei.NodePointGround())
            self._ground_coordinate = self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=self._ground_node,
                                                                                 coordinate=0))
        out = []
        for c in np.atleast_1d(coordinates):
            c = int(c)
            if c in self._fixed or self._tied.get(c) in self._fixed:
                continue                           # already fixed, directly or through a tie: no redundancy
            m = self._coordinate_marker(c)
            if m is not None:                                 # None: a pinned (eliminated) position
                out.append(self.mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[self._ground_coordinate, m])))
                self._fixed.add(c)
        return out

    def _coordinate_marker(self, c: int) -> int | None:
        """MarkerNodeCoordinate of global mesh coordinate ``c``; None if it is pinned."""
        node = int(np.searchsorted(self.mesh.offsets, c // 3, side="right") - 1)
        local = int(c - 3 * self.mesh.offsets[node])
        if self.pinned_node(node) and local < 3:
            return None
        exu_node, k = (self.point_nodes[node], local) if local < 3 else (self.gradient_nodes[node], local - 3)
        return self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=exu_node, coordinate=k))

    def tie_nodes(self, pairs) -> list[int]:
        """Make each pair of nodes (a, b) one material point: all their coordinates equal,
        by CoordinateConstraints (the seam of a closed surface, ``mesh.ties``; add_plate
        ties those itself). Both nodes must carry the same reference coordinates. Fixing a
        tied coordinate later fixes its partner too (no redundant constraint is added)."""
        out = []
        for a, b in np.atleast_2d(np.asarray(pairs, int)).reshape(-1, 2):
            sa, sb = self.mesh.node_coordinates(a), self.mesh.node_coordinates(b)
            if self.mesh.node_kinds[a] != self.mesh.node_kinds[b] or not np.allclose(
                    self.mesh.q0[sa], self.mesh.q0[sb], rtol=0, atol=1e-9 * max(1.0, np.abs(self.mesh.q0[sa]).max())):
                raise ValueError(f"nodes {a} and {b} cannot be tied: different kinds or reference coordinates")
            if self.pinned_node(a) != self.pinned_node(b):
                raise ValueError(f"tied nodes {a} and {b}: pin both or neither")
            for ca, cb in zip(range(sa.start, sa.stop), range(sb.start, sb.stop)):
                if ca in self._fixed and cb in self._fixed:
                    continue                       # both fixed already: a tie would be redundant
                ma, mb = self._coordinate_marker(ca), self._coordinate_marker(cb)
                if ma is not None:
                    out.append(self.mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[ma, mb])))
                    self._tied[ca], self._tied[cb] = cb, ca
        return out
