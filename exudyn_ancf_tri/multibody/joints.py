"""Spherical joints of a plate body: to ground, to a rigid body or to another plate, and the
paper's revolute-type support (two spherical joints, Sec. 9.1).

A joint is Exudyn's ``ObjectJointSpherical`` between the plate's position marker at a point
(3,) [m] of the straight mesh (:meth:`~exudyn_ancf_tri.multibody.markers.PlateMarkers.marker`)
and a marker of the other side placed where the plate's marker is in the reference, so that
every joint starts closed. A joint at a mesh node claims that node
(:mod:`~exudyn_ancf_tri.multibody.claims`): a clamp or hinge there later is refused as
redundant, and the other way round. Clamps, hinge lines and welds of whole node sets:
:mod:`~exudyn_ancf_tri.multibody.connections`.

:class:`PlateJoints` is a mixin of :class:`~exudyn_ancf_tri.multibody.body.PlateBody`.
"""
from __future__ import annotations

import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri.core.rotations import rotation
from exudyn_ancf_tri.multibody.arguments import as_point, is_index
from exudyn_ancf_tri.multibody.claims import check_free, record


class PlateJoints:
    """Spherical joints of a PlateBody (a mixin; it uses the body's markers,
    :class:`~exudyn_ancf_tri.multibody.markers.PlateMarkers`)."""

    def add_spherical_joint(self, point, body=None, local_position=None) -> int:
        """Spherical joint between the plate at ``point`` (straight mesh coordinates) and
        ground (``body=None`` or an ObjectGround), a rigid ``body`` at ``local_position``
        (default: the marker's reference position in the body frame at the body's initial
        position and rotation, so that the joint starts closed), or another PlateBody at its
        straight-mesh point ``local_position`` (default: the same point). Returns the joint's
        ObjectIndex. (A clamp or hinge line: :mod:`exudyn_ancf_tri.multibody.connections`.)"""
        point = as_point(point, "spherical joint point")
        if not (body is None or isinstance(body, PlateJoints) or is_index(body)):
            raise ValueError(f"add_spherical_joint: body must be None (ground), an object index (ground or a rigid "
                             f"body) or a PlateBody, got {type(body).__name__} {str(body)[:80]}")
        claim = self._marker_weights(point)[0]
        if claim is not None and self.pinned_node(claim):
            claim = None                                 # a pinned node joined to a body: nothing to claim
        label = f"spherical joint at {np.round(point, 9).tolist()}"
        if claim is not None:                            # a clamp, hinge or joint there already: redundant
            check_free(self, [claim], label)
        m_plate = self.marker(point)
        at = self.marker_reference_position(point)
        if body is None:
            g = self.mbs.AddObject(ei.ObjectGround(referencePosition=list(at)))
            m_other = self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=g))
        elif isinstance(body, PlateJoints):
            other = np.asarray(at if local_position is None else local_position, float)
            if local_position is None and np.linalg.norm(body.marker_reference_position(other) - at) > 1e-9:
                raise ValueError(f"point {np.round(at, 9).tolist()} of the other plate is not where this plate's is; "
                                 "give local_position (a straight-mesh point of the other plate)")
            m_other = body.marker(other)
        else:
            obj = self.mbs.GetObject(body)
            if str(obj["objectType"]) == "Ground":
                local = at - np.asarray(obj["referencePosition"], float)
            elif "nodeNumber" not in obj:
                raise ValueError(f"object {int(body)} ({obj['objectType']}) is neither ground, a rigid body "
                                 "nor a PlateBody")
            elif local_position is None:
                node = obj["nodeNumber"]
                c = (np.asarray(self.mbs.GetNodeParameter(node, "referenceCoordinates"), float)
                     + np.asarray(self.mbs.GetNodeParameter(node, "initialCoordinates"), float))
                kind = str(self.mbs.GetNode(node)["nodeType"])
                R0 = rotation(kind, c[3:]) if len(c) > 3 else np.eye(3)
                local = R0.T @ (at - c[:3])
            else:
                local = np.asarray(local_position, float)
            m_other = self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=body, localPosition=list(local)))
        if claim is not None:
            record(self, [claim], label)
        return self.mbs.AddObject(ei.ObjectJointSpherical(markerNumbers=[m_other, m_plate]))

    def add_revolute_support(self, a1, a2, body=None) -> list[int]:
        """The paper's revolute-type support (Sec. 9.1): spherical joints at A1 and A2,
        to ground or to a rigid ``body``. Returns the two joints. A1 == A2 is a ValueError."""
        p1, p2 = as_point(a1, "revolute support A1"), as_point(a2, "revolute support A2")
        if np.linalg.norm(p1 - p2) <= 1e-9 * max(1.0, np.ptp(self.mesh.straight, axis=0).max()):
            raise ValueError(f"revolute support: A1 and A2 are the same point {p1.tolist()}; the hinge axis "
                             "runs from A1 to A2, give two distinct points")
        return [self.add_spherical_joint(p1, body), self.add_spherical_joint(p2, body)]
