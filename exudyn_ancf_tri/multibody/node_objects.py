"""Massless Exudyn objects over some of a plate's nodes: the loads (:mod:`.loads`) and the contacts
(:mod:`.contact`, :mod:`.plate_contact`) are each one ``ObjectGenericODE2`` with force and jacobian
user functions on the plate nodes they act on (Exudyn adds their forces and jacobians to the
plate's own on the shared nodes).
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import scipy.sparse as sp


def node_coordinates(body, mesh_nodes) -> tuple[list[int], np.ndarray]:
    """Exudyn nodes of the given mesh nodes, in the plate object's order (NodePoint, then
    gradient node), and the mesh coordinates (m,) they carry, in Exudyn's order. Pinned
    positions (NodePointGround) carry none and are left out (setup only: a loop over nodes)."""
    mesh = body.mesh
    nodes, coords = [], []
    for k in np.unique(np.asarray(mesh_nodes, int)):
        start, stop = 3 * mesh.offsets[k], 3 * mesh.offsets[k + 1]
        if not body.pinned_node(int(k)):
            nodes.append(body.point_nodes[k])
            coords.append(np.arange(start, start + 3))
        if body.gradient_nodes[k] is not None:
            nodes.append(body.gradient_nodes[k])
            coords.append(np.arange(start + 3, stop))
    return nodes, (np.concatenate(coords) if coords else np.zeros(0, np.int64))


def nodes_of_coordinates(mesh, coordinates) -> np.ndarray:
    """The mesh nodes (sorted, unique) that own the given mesh coordinate indices."""
    return np.unique(np.searchsorted(mesh.offsets, np.asarray(coordinates, int) // 3, side="right") - 1)


def add_node_object(mbs, name: str, nodes, m: int, force, jacobian) -> int:
    """One massless ObjectGenericODE2 over ``nodes`` (m coordinates) with the user functions
    ``force(mbs, t, i, q, q_t)`` and ``jacobian(mbs, t, i, q, q_t, fODE2, fODE2_t)``; its ObjectIndex."""
    return mbs.AddObject(ei.ObjectGenericODE2(
        nodeNumbers=[int(k) for k in nodes],
        massMatrix=exu.MatrixContainer(sp.csr_matrix((m, m))),      # no mass of its own
        forceUserFunction=force,
        jacobianUserFunction=jacobian,
        name=name,
        visualization=ei.VObjectGenericODE2(show=False)))
