"""Connections of plate bodies: clamps, hinge lines and welds to ground, rigid bodies and
other plates, and prescribed (driven) motion of plate nodes.

How a plate node is held, in ANCF terms. A full ANCF node carries its position r and the
gradient vectors r_x, r_y, r_z (derivatives with respect to the straight mesh coordinates);
at the stress-free reference they are X and the columns of J0 = dX/dx. A node that moves
with a rigid frame (position p, rotation R) follows it exactly when

    r = p + R x          (x: the node's reference position in the frame)
    g = R a              for every gradient vector g (a: its reference value in the frame)

which is what a **clamp** imposes: 12 equations per full node (6 for a TNL/SNQ node:
r and its director slope r_z; 3 for an FNMC centre node). A **hinge line** keeps only the
position and the gradient along the line, J0^-1 s . (r_x, r_y, r_z) = R s (s: the line's
unit direction), so the plate may turn about the line and nothing else. Both are exact for
any finite rotation; the reactions (forces and moments) reach the rigid body through the
Lagrange multipliers.

Each (node, Exudyn node) pair is one ``ObjectConnectorCoordinateVector`` between the rigid
body's node coordinates and the plate node's coordinates (Exudyn's user connectors take
dense jacobians only, so one small connector per node beats one large one). Its
constraint and jacobian are Python callbacks with the exact derivative of R with respect
to the rotation coordinates (:mod:`~exudyn_ancf_tri.core.rotations`); R is computed once per
state and shared by every node of the clamp. Plate-to-plate welds and hinges are linear
in the coordinates and use the connector's native linear form (no Python callback):

    weld:   r_b = r_a,   (g_b1, g_b2, g_b3) = (g_a1, g_a2, g_a3) G,  G = J0a^-1 J0b
    hinge:  r_b = r_a,   J_b J0b^-1 s = J_a J0a^-1 s

so the two nodes share one deformation gradient (weld; exact in rigid motion, what a
shared node of one mesh gives) or one tangent along the line (hinge).

Functions take a :class:`~exudyn_ancf_tri.multibody.body.PlateBody` and node indices (or
straight-mesh points) and return the connector object numbers:

    add_clamp(plate, nodes, to=None)             to: None (ground), a rigid body, a PlateBody
    add_hinge(plate, nodes, to=None, axis=None)  the nodes must lie on one straight line
    add_prescribed_motion(plate, nodes, motion)  motion(t) -> (displacement (3,), R (3, 3))

Example (a blade clamped to a hub along its root edge)::

    hub = mbs.CreateRigidBody(inertia=..., referencePosition=[0, 0, 0], returnDict=False)
    blade = add_plate(mbs, mesh, steel, gravity=[0, 0, -9.81])
    root = nodes_where(mesh, lambda X: np.isclose(X[:, 0], 0.1))
    add_clamp(blade, root, to=hub)
"""
from __future__ import annotations

from typing import Callable

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri.core.rotations import rotation_and_derivative
from exudyn_ancf_tri.multibody.claims import check_free, record
from exudyn_ancf_tri.multibody.registry import register_frame_connector


# ------------------------------------------------------------------ frames
class _Frame:
    """A moving frame (p, R) and its derivatives with respect to its Exudyn node coordinates.

    ground: no coordinates, p = 0, R = I. A rigid body: its node's coordinates (3 position +
    k rotation); p, R are the node's current position and rotation. A prescribed motion: no
    coordinates, p and R from a user function of time.
    """

    def __init__(self, mbs, kind: str, n: int, node: int | None, p0, R0, motion=None, centre=None):
        self.kind, self.n, self.node = kind, n, node
        self.p0, self.R0 = np.asarray(p0, float), np.asarray(R0, float)
        self.motion, self.centre = motion, centre
        self._cache_key, self._cache = None, None
        self._mbs, self._marker = mbs, None

    @property
    def marker(self) -> int:
        """Coordinates marker of the frame's node (a ground node for ground and prescribed
        frames: connectors need a marker on both sides); made on first use, so that a refused
        connection adds nothing to the mbs."""
        if self._marker is None:
            node = self.node
            if node is None:
                node = self._mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
            self._marker = self._mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=node))
        return self._marker

    def local(self, X) -> np.ndarray:
        """Reference position X (3,) -> frame coordinates x with X = p0 + R0 x."""
        return self.R0.T @ (np.asarray(X, float) - self.p0)

    def state(self, q_frame, t):
        """(p (3,), R (3, 3), dp (3, n), dR (n, 3, 3)) at the frame coordinates ``q_frame``."""
        if self.kind == "ground":
            return self.p0, self.R0, np.zeros((3, 0)), np.zeros((0, 3, 3))
        if self.kind == "prescribed":
            d, R = _motion_at(self.motion, t)
            # frame: origin at centre + d, rotation R (reference frame: origin 0, R0 = I)
            return self.centre + d - R @ self.centre, R, np.zeros((3, 0)), np.zeros((0, 3, 3))
        key = q_frame.tobytes()
        if key != self._cache_key:                # every node of a clamp asks at the same state
            R, dR = rotation_and_derivative(self.kind, q_frame[3:])
            dp = np.zeros((3, self.n))
            dp[:, :3] = np.eye(3)
            dRfull = np.zeros((self.n, 3, 3))
            dRfull[3:] = dR
            self._cache_key, self._cache = key, (q_frame[:3], R, dp, dRfull)
        return self._cache


def _motion_at(motion, t):
    """(d (3,), R (3, 3)) of a prescribed motion at time t, checked."""
    d, R = motion(t)
    d, R = np.asarray(d, float), np.asarray(R, float)
    if d.shape != (3,) or R.shape != (3, 3) or not (np.all(np.isfinite(d)) and np.all(np.isfinite(R))):
        raise ValueError(f"prescribed motion at t = {t:.6g} s must return a finite displacement (3,) "
                         f"and rotation matrix (3, 3), got shapes {d.shape}, {R.shape}")
    return d, R


def _frame_of(mbs, to) -> _Frame:
    """The frame of ``to``: None (ground), an ObjectGround or a rigid body (object index)."""
    if to is None:
        return _Frame(mbs, "ground", 0, None, np.zeros(3), np.eye(3))
    obj = mbs.GetObject(int(to))
    otype = str(obj["objectType"])
    if otype == "Ground":
        return _Frame(mbs, "ground", 0, None, np.zeros(3), np.eye(3))
    if "nodeNumber" not in obj:
        raise ValueError(f"object {int(to)} ({otype}) is neither ground, a rigid body nor a PlateBody")
    node = obj["nodeNumber"]
    ntype = str(mbs.GetNode(node)["nodeType"])
    coords = (np.asarray(mbs.GetNodeParameter(node, "referenceCoordinates"), float)
              + np.asarray(mbs.GetNodeParameter(node, "initialCoordinates"), float))
    from exudyn_ancf_tri.core.rotations import PARAMETRIZATIONS, rotation
    if ntype not in PARAMETRIZATIONS:
        raise ValueError(f"object {int(to)} ({otype}) has a node of type {ntype}; a plate can be clamped to "
                         f"rigid bodies with nodes {sorted(PARAMETRIZATIONS)} (RigidBody2D excepted)")
    return _Frame(mbs, ntype, len(coords), node, coords[:3], rotation(ntype, coords[3:]))


# ------------------------------------------------------------------ node parts
def _node_list(plate, nodes) -> np.ndarray:
    """Node indices from indices or straight-mesh points (K, 3); checked."""
    arr = np.asarray(nodes)
    if arr.size == 0:
        raise ValueError("empty node set: nothing to connect")
    if arr.dtype.kind == "f" and arr.ndim == 2 and arr.shape[1] == 3:
        idx = np.array([plate.mesh.node_at(p) for p in arr], int)
    else:
        if arr.dtype.kind not in "iu":
            if not np.all(np.mod(arr, 1) == 0):
                raise ValueError(f"nodes must be node indices or points of shape (K, 3), got {arr.shape} {arr.dtype}")
            arr = arr.astype(int)
        idx = np.atleast_1d(arr).ravel()
    bad = idx[(idx < 0) | (idx >= plate.mesh.n_nodes)]
    if bad.size:
        raise ValueError(f"node(s) {bad[:10].tolist()} do not exist (the mesh has nodes 0..{plate.mesh.n_nodes - 1})")
    if len(np.unique(idx)) < len(idx):
        raise ValueError("node set lists a node twice")
    return idx


def _node_vectors(plate, k):
    """(names, reference vectors (m, 3)) of node k: r first, then its gradient vectors."""
    names = NODE_VECTORS[plate.mesh.node_kinds[k]]
    return names, plate.mesh.q0[plate.mesh.node_coordinates(k)].reshape(-1, 3)


# ------------------------------------------------------------------ frame connectors
class _FrameConnector:
    """Constraint A q_node = p + R a (position part) or A q_node = R a (gradient part) for one
    Exudyn node of a plate node, against a frame. A (3m, n_node) acts on the node's current
    coordinates; ``local`` (m, 3) are the target vectors in the frame."""

    def __init__(self, frame: _Frame, A: np.ndarray, local: np.ndarray, with_position: bool):
        self.frame, self.A, self.local, self.with_position = frame, A, local, with_position
        self.m = len(local)
        self.n_constraint = self.n_jacobian = 0      # callback counts (solve_dynamic's allocation check)

    def constraint(self, mbs, t, itemNumber, q, q_t, velocityLevel):
        self.n_constraint += 1
        q = np.asarray(q)
        f = self.frame
        p, R, _, _ = f.state(q[:f.n], t)
        target = self.local @ R.T                                   # (m, 3): R a
        if self.with_position:
            target[0] += p
        return self.A @ q[f.n:] - target.ravel()

    def jacobian(self, mbs, t, itemNumber, q, q_t, velocityLevel):
        self.n_jacobian += 1
        q = np.asarray(q)
        f = self.frame
        _, _, dp, dR = f.state(q[:f.n], t)
        J = np.empty((3 * self.m, f.n + self.A.shape[1]))
        dtarget = np.einsum("kij,mj->mik", dR, self.local)          # (m, 3, n): d(R a)/dq_frame
        if self.with_position:
            dtarget[0] += dp
        J[:, :f.n] = -dtarget.reshape(3 * self.m, f.n)
        J[:, f.n:] = self.A
        return J

    def add(self, mbs, node_marker, name) -> int:
        register_frame_connector(mbs, self)          # solve_dynamic counts its callbacks
        return mbs.AddObject(ei.ObjectConnectorCoordinateVector(
            name=name, markerNumbers=[self.frame.marker, node_marker],
            scalingMarker0=np.zeros((3 * self.m, 1)),          # sets the number of equations
            constraintUserFunction=self.constraint, jacobianUserFunction=self.jacobian))


def _node_marker(plate, k, part: str) -> int:
    """MarkerNodeCoordinates of node k's NodePoint (part "position") or gradient node ("gradients")."""
    node = plate.point_nodes[k] if part == "position" else plate.gradient_nodes[k]
    return plate.mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=node))


def _connect_to_frame(plate, nodes, frame, label, line_direction=None) -> list[int]:
    """Clamp (line_direction None) or hinge each node to ``frame``; returns connector numbers.
    Every equation is set up (and can fail) before anything is added to the mbs."""
    specs = []                                                      # (node, part, A, local, with_position)
    for k in nodes:
        names, ref = _node_vectors(plate, k)
        specs.append((k, "position", np.eye(3), frame.local(ref[0])[None], True))
        if plate.gradient_nodes[k] is None:
            continue
        grads = ref[1:]                                             # (m, 3) reference gradient vectors
        if line_direction is None:                                  # clamp: every gradient vector
            specs.append((k, "gradients", np.eye(3 * len(grads)), grads @ frame.R0, False))   # R0^T g0
        else:                                                       # hinge: the tangent along the line
            c = _line_coefficients(names, grads, line_direction, k)
            if c is not None:                                       # director node: positions carry the line
                specs.append((k, "gradients", np.kron(c[None], np.eye(3)), (frame.R0.T @ (c @ grads))[None], False))
    record(plate, nodes, label)
    out = []
    for k, part, A, local, with_position in specs:
        out.append(_FrameConnector(frame, A, local, with_position).add(
            plate.mbs, _node_marker(plate, k, part), f"{label}: node {k} {part}"))
    return out


def _line_coefficients(names, grads, s, k):
    """Coefficients c over a node's gradient vectors with c . (r_x, r_y, r_z) = dr/ds along the
    reference direction s (3,): c = J0^-1 s for a full node; None for a director node (its
    in-plane field comes from positions only)."""
    if tuple(names[1:]) != ("r_x", "r_y", "r_z"):
        return None
    J0 = grads.T                                                    # columns r_x, r_y, r_z
    c = np.linalg.solve(J0, s)
    if not np.allclose(J0 @ c, s, atol=1e-10):
        raise ValueError(f"node {k}: singular reference gradients")
    return c


# ------------------------------------------------------------------ public API
def add_clamp(plate, nodes, to=None, *, name: str = "clamp") -> list[int]:
    """Clamp plate ``nodes`` rigidly to ground, a rigid body, or another plate.

    plate:  :class:`~exudyn_ancf_tri.multibody.body.PlateBody`
    nodes:  node indices (K,) or straight-mesh points (K, 3) of ``plate`` (a point, an edge,
            any set; e.g. from :func:`~exudyn_ancf_tri.multibody.supports.nodes_on_segment`)
    to:     None or an ObjectGround: fixed in space (every coordinate of the nodes held at its
            reference value by CoordinateConstraints, as ``plate.fix_coordinates``);
            an Exudyn rigid body (object index; node types RigidBodyEP, RigidBodyRotVecLG,
            RigidBodyRxyz): the nodes' positions and all gradient vectors follow the body,
            r = p + R x, g = R a, with x, a the reference values in the body frame at its
            initial configuration; reactions and moments act on the body;
            a PlateBody: a weld (see :func:`add_weld`); each node is paired with the node of
            the other plate at the same reference position.
    Returns the constraint object numbers. A node already held (clamped, hinged, fixed,
    pinned, or tied to a held node) is refused as redundant.
    """
    if _is_plate(to):
        return add_weld(plate, nodes, to, name=name)
    idx = _node_list(plate, nodes)
    frame = _frame_of(plate.mbs, to)
    if frame.kind == "ground":
        check_free(plate, idx, f"{name} (ground)")
        record(plate, idx, f"{name} (ground)")
        coords = np.concatenate([np.arange(plate.mesh.n_coordinates)[plate.mesh.node_coordinates(k)] for k in idx])
        return plate.fix_coordinates(coords)
    check_free(plate, idx, f"{name} (to object {int(to)})")
    return _connect_to_frame(plate, idx, frame, f"{name} (to object {int(to)})")


def add_hinge(plate, nodes, to=None, *, axis=None, name: str = "hinge") -> list[int]:
    """Hinge line: ``nodes`` (on one straight line of the reference) keep their positions and
    the tangent along the line in the frame of ``to`` (ground, a rigid body, or a PlateBody:
    see :func:`add_clamp`); the plate turns freely about the line. ``axis`` (3,): the line's
    direction, checked against the nodes (default: from the nodes; needs >= 2 nodes).
    TNL/SNQ nodes have no in-plane gradients: their positions alone carry the line.
    Returns the constraint object numbers."""
    idx = _node_list(plate, nodes)
    s = _line_direction(plate, idx, axis, name)
    if _is_plate(to):
        return _plate_pairs(plate, idx, to, name, s)
    frame = _frame_of(plate.mbs, to)
    label = f"{name} (to {'ground' if frame.kind == 'ground' else f'object {int(to)}'})"
    check_free(plate, idx, label)
    return _connect_to_frame(plate, idx, frame, label, line_direction=s)


def add_prescribed_motion(plate, nodes, motion: Callable, *, centre=None, name: str = "driven") -> list[int]:
    """Drive ``nodes`` as one rigid body: r = c + d(t) + R(t) (X - c), g = R(t) g0.

    motion: ``motion(t) -> (d (3,) [m], R (3, 3))``, displacement of the centre ``c`` and
            rotation about it; must give d = 0, R = I at the initial time (the nodes start at
            their reference). c: default the nodes' centroid.
    Returns the constraint object numbers."""
    idx = _node_list(plate, nodes)
    if not callable(motion):
        raise ValueError("motion must be a function of time t returning (displacement (3,), R (3, 3))")
    X = plate.mesh.q0[plate.mesh.position_indices[idx]]
    c = X.mean(axis=0) if centre is None else np.asarray(centre, float)
    if c.shape != (3,):
        raise ValueError(f"centre must have shape (3,), got {c.shape}")
    d0, R0 = _motion_at(motion, 0.0)                               # a bad function fails here, not in the solver
    if np.linalg.norm(d0) > 1e-12 * max(1.0, np.abs(X).max()) or not np.allclose(R0, np.eye(3), atol=1e-12):
        raise ValueError(f"{name}: motion(0) must be (0, I) (the nodes start at their reference), got "
                         f"d = {np.round(d0, 9).tolist()}, R = {np.round(R0, 9).tolist()}")
    check_free(plate, idx, f"{name} (prescribed motion)")
    frame = _Frame(plate.mbs, "prescribed", 0, None, np.zeros(3), np.eye(3), motion=motion, centre=c)
    return _connect_to_frame(plate, idx, frame, f"{name} (prescribed motion)")


def add_weld(plate, nodes, other, *, name: str = "weld", atol: float = 1e-9) -> list[int]:
    """Weld ``nodes`` of ``plate`` to the nodes of PlateBody ``other`` at the same reference
    positions (a fold or a lap between two meshes): positions equal and one deformation
    gradient, g_b = g_a G with G = J0a^-1 J0b (linear, exact in rigid motion; what a node
    shared by both meshes would give). The partner of a TNL/SNQ node must be a full ANCF
    node unless both lie in one plane (then their director slopes are made equal).
    Returns the constraint object numbers (native linear connectors, no Python callback)."""
    idx = _node_list(plate, nodes)
    return _plate_pairs(plate, idx, other, name, None, atol)


# ------------------------------------------------------------------ plate to plate
def _is_plate(obj) -> bool:
    return hasattr(obj, "mesh") and hasattr(obj, "point_nodes")


def _partner_nodes(plate, idx, other, name, atol):
    if other is plate:
        raise ValueError(f"{name}: a plate cannot be welded or hinged to itself; tie nodes with plate.tie_nodes")
    if other.mbs is not plate.mbs:
        raise ValueError(f"{name}: the two plates live in different mbs")
    Xa = plate.mesh.q0[plate.mesh.position_indices[idx]]
    Xb = other.mesh.q0[other.mesh.position_indices]
    scale = max(np.ptp(Xa, axis=0).max(), np.ptp(Xb, axis=0).max(), 1.0)
    out = []
    for k, x in zip(idx, Xa):
        d = np.linalg.norm(Xb - x, axis=1)
        j = int(np.argmin(d))
        if d[j] > atol * scale:
            raise ValueError(f"{name}: node {k} at {np.round(x, 9).tolist()} has no node of the other plate at its "
                             f"reference position (nearest: node {j}, {d[j]:.3g} m away)")
        out.append(j)
    return np.array(out, int)


def _plate_pairs(plate, idx, other, name, line_direction, atol=1e-9) -> list[int]:
    """Linear weld (line_direction None) or hinge between node pairs of two plates: each node of
    ``other`` follows its partner in ``plate``. The partners in ``other`` must be free; the nodes
    of ``plate`` may be held otherwise (a corner on a root hinge and on a panel hinge). Every
    equation is set up (and can fail) before anything is added to the mbs."""
    jdx = _partner_nodes(plate, idx, other, name, atol)
    label = f"{name} ({'weld' if line_direction is None else 'hinge'} to another plate)"
    check_free(plate, idx, label, pinned_only=True)
    check_free(other, jdx, label)
    specs = []                                                      # (a, b, part, S0, S1, ref a, ref b)
    for a, b in zip(idx, jdx):
        na, ra = _node_vectors(plate, a)
        nb, rb = _node_vectors(other, b)
        specs.append((a, b, "position", -np.eye(3), np.eye(3), ra[0], rb[0]))
        ga, gb = plate.gradient_nodes[a] is not None, other.gradient_nodes[b] is not None
        if not (ga and gb):
            if ga != gb and line_direction is None:
                raise ValueError(f"{name}: node {a} ({plate.mesh.node_kinds[a]}) and node {b} "
                                 f"({other.mesh.node_kinds[b]}): one carries gradients, the other none")
            continue
        if line_direction is not None:
            ca = _line_coefficients(na, ra[1:], line_direction, a)
            cb = _line_coefficients(nb, rb[1:], line_direction, b)
            if ca is None or cb is None:
                continue                                            # director nodes: positions carry the line
            S0, S1 = -np.kron(ca[None], np.eye(3)), np.kron(cb[None], np.eye(3))
        else:
            S0, S1 = _weld_gradient_maps(plate, a, na, ra[1:], other, b, nb, rb[1:], name)
        specs.append((a, b, "gradients", S0, S1, ra[1:].ravel(), rb[1:].ravel()))
    record(other, jdx, label)
    mbs, out = plate.mbs, []
    for a, b, part, S0, S1, qa, qb in specs:
        out.append(_linear(mbs, _node_marker(plate, a, part), _node_marker(other, b, part), S0, S1, qa, qb,
                           f"{name}: node {a} / {b} {part}"))
    return out


def _weld_gradient_maps(plate, a, na, ga, other, b, nb, gb, name):
    """(S0, S1) with S1 g_b = -S0 g_a: one deformation gradient at the welded pair."""
    full = ("r_x", "r_y", "r_z")
    if tuple(na[1:]) == full:
        c = np.linalg.solve(ga.T, gb.T)                  # (3, mb): J0a c = (g_b columns)
        return -np.kron(c.T, np.eye(3)), np.eye(3 * len(gb))
    if tuple(nb[1:]) == full:
        c = np.linalg.solve(gb.T, ga.T)
        return np.eye(3 * len(ga)), -np.kron(c.T, np.eye(3))
    if np.allclose(np.abs(ga[0] @ gb[0]), np.linalg.norm(ga[0]) * np.linalg.norm(gb[0]), atol=1e-9):
        return -np.eye(3) * (ga[0] @ gb[0] / (ga[0] @ ga[0])), np.eye(3)     # coplanar directors
    raise ValueError(f"{name}: node {a} and node {b} are both director (TNL/SNQ) nodes with different normals; "
                     "a rigid fold between them needs a full ANCF node on one side")


def _linear(mbs, m0, m1, S0, S1, q0_ref, q1_ref, name) -> int:
    """Native linear connector S0 q0 + S1 q1 + c = 0 on absolute coordinates, c such that the
    reference satisfies it exactly. (Exudyn's form, measured in 1.13.6, is
    scalingMarker1 q1 - scalingMarker0 q0 - offset = 0.)"""
    c = -(S0 @ q0_ref + S1 @ q1_ref)
    return mbs.AddObject(ei.ObjectConnectorCoordinateVector(
        name=name, markerNumbers=[m0, m1], scalingMarker0=-S0, scalingMarker1=S1, offset=list(-c)))


def _line_direction(plate, idx, axis, name) -> np.ndarray:
    X = plate.mesh.q0[plate.mesh.position_indices[idx]]
    if axis is None:
        if len(idx) < 2:
            raise ValueError(f"{name}: a hinge line needs at least 2 nodes or an axis")
        d = X - X.mean(axis=0)
        s = np.linalg.svd(d)[2][0]
    else:
        s = np.asarray(axis, float)
        if s.shape != (3,) or not np.linalg.norm(s) > 0:
            raise ValueError(f"{name}: axis must be a nonzero vector of shape (3,), got {s.tolist()}")
        s = s / np.linalg.norm(s)
    off = X - X[0] - np.outer((X - X[0]) @ s, s)
    dist = np.linalg.norm(off, axis=1)
    scale = max(np.ptp(X, axis=0).max(), 1e-300)
    if np.any(dist > 1e-9 * max(scale, 1.0)):
        k = int(idx[np.argmax(dist)])
        raise ValueError(f"{name}: node {k} lies {dist.max():.3g} m off the hinge line through node {int(idx[0])} "
                         f"along {np.round(s, 6).tolist()}; a hinge needs its nodes on one straight line")
    return s


def constraint_reaction(mbs, connectors) -> np.ndarray:
    """Exudyn's raw Lagrange multipliers of ``connectors``, concatenated (diagnostics: one row per
    constraint equation, e.g. 18 for a clamp of three FNMC corner nodes; their sign flips between
    SolveStatic and SolveDynamic). The force and moment a connection carries:
    :func:`~exudyn_ancf_tri.multibody.reactions.reaction`."""
    return np.concatenate([np.atleast_1d(mbs.GetObjectOutput(c, exu.OutputVariableType.Force)) for c in connectors])
