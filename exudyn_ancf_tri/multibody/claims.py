"""Which connection holds which plate node, so that a second one on the same node is refused.

Two constraints on the same coordinates make Exudyn's algebraic equations redundant (a
singular system matrix, or Lagrange multipliers that split the reaction arbitrarily), so
every clamp, hinge, weld, prescribed motion and spherical joint at a node first asks
:func:`check_free` and then :func:`record` s its nodes with a label naming it. The claims
live on the plate body itself (a dict node index -> label); coordinates fixed by
``fix_coordinates`` and seam ties (``tied_coordinates``) count as held too.
"""
from __future__ import annotations

import numpy as np


def claims(plate) -> dict:
    """Node index -> label of the connection holding it, for ``plate`` (made on first use)."""
    return plate.__dict__.setdefault("_connections", {})


def check_free(plate, nodes, label: str, *, pinned_only: bool = False) -> None:
    """Refuse a connection that would be redundant with an earlier one on the same node
    (``pinned_only``: only refuse nodes without coordinates, for the leading side of a
    plate-to-plate pair, whose node may be held otherwise)."""
    reg = claims(plate)
    tied = plate.tied_coordinates
    fixed_coordinates = plate.fixed_coordinates
    for k in nodes:
        k = int(k)
        if plate.pinned_node(k):
            raise ValueError(f"{label}: node {k} is pinned (add_plate(..., pinned=...)); it is already held")
        if pinned_only:
            continue
        if k in reg:
            raise ValueError(f"{label}: node {k} is already connected by {reg[k]} (redundant constraint)")
        sl = plate.mesh.node_coordinates(k)
        fixed = [c for c in range(sl.start, sl.stop) if c in fixed_coordinates]
        if fixed:
            raise ValueError(f"{label}: coordinates {fixed[:6]} of node {k} are fixed by fix_coordinates "
                             "(redundant constraint)")
        partners = {int(np.searchsorted(plate.mesh.offsets, tied[c] // 3, side="right") - 1)
                    for c in range(sl.start, sl.stop) if c in tied}
        for j in partners:
            if j in reg or j in nodes:
                raise ValueError(f"{label}: node {k} is tied to node {j}, which is connected too "
                                 f"({reg.get(j, label)}): redundant constraint; connect one of the two")


def record(plate, nodes, label: str) -> None:
    """Mark ``nodes`` of ``plate`` as held by the connection ``label``."""
    reg = claims(plate)
    for k in nodes:
        reg[int(k)] = label
