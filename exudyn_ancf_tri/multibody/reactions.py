"""Reactions: the resultant force and moment a connection exerts on a plate, as a call and as a sensor.

A connection is what :func:`~exudyn_ancf_tri.multibody.connections.add_clamp`, ``add_hinge``,
``add_weld``, ``add_prescribed_motion``, :meth:`PlateBody.add_spherical_joint` or
``add_revolute_support`` returned (one object number or a list of them), or any list of Exudyn
constraints on plate nodes (``fix_coordinates``' CoordinateConstraints included). Each constraint
C(q) = 0 acts on the plate node coordinates it holds with the generalized force

    f = s C_q^T lambda          lambda: the constraint's multipliers, Exudyn's ``Force`` output

with s = +1 after (and during) SolveStatic and s = -1 after (and during) SolveDynamic: Exudyn 1.13.6
gives its multipliers, and its joint force output, opposite signs in its static and its dynamic
solvers (measured: a mass point of weight 10 N on a spherical joint to ground reads +10 after
SolveStatic, -10 after SolveDynamic, GeneralizedAlpha and TrapezoidalIndex2 alike). The solver is
the one Exudyn stored last in ``mbs.sys`` (``staticSolver`` / ``dynamicSolver``, by start time).

which this module sums, per node, over the connection's constraints. An ANCF node carries its
position r and gradient vectors g (r_x, r_y, r_z or the director slope r_z), so the virtual work
of a rigid virtual motion (translation d, rotation theta about the point p: dr = d + theta x (r - p),
dg = theta x g) gives the resultants

    F = sum_nodes f_r                                      [N]
    M = sum_nodes (r - p) x f_r + sum_g g x f_g            [N m]

with r, g the current values. They are the force and moment the connection exerts on the plate, in
the global frame: at static equilibrium F = -(the plate's other external forces), e.g. +m g upward
for a plate hanging on it under gravity. For a spherical joint (``add_spherical_joint`` puts the plate
on the joint's marker 1) F equals Exudyn's own joint force output
``GetObjectOutput(joint, OutputVariableType.Force)`` after SolveStatic, and its negative during and
after SolveDynamic (the sign above).
A connection between two plates (a weld, a plate-to-plate hinge or joint) exerts -F, -M (about the
same point) on the other plate; ``on=`` picks the plate.

Defaults: ``on`` is the plate whose nodes were given (``add_clamp(plate, ...)``, ``add_weld(plate,
nodes, other)``, ``plate.add_spherical_joint(...)``); ``about`` is the centroid of the current
positions of the points where the connection acts on that plate (the held nodes, or the joint
points: the midpoint of A1 and A2 for a revolute support), each point counted once.

The multipliers are those of Exudyn's current state (after a solve: its last step); Exudyn computes
connector outputs for the current configuration only. Positions pinned by ``add_plate(...,
pinned=...)`` are eliminated, not constrained: they have no multipliers, and no reaction here.

Example (a cantilever clamped at x = 0 under gravity; root reaction and moment about the root edge)::

    clamp = add_clamp(body, nodes_on_segment(mesh, [0, 0, 0], [0, 0.2, 0]))
    mbs.Assemble(); solve_static(mbs, default_settings(1.0, 1.0))
    F, M = reaction(mbs, clamp)                  # F = (0, 0, m g), M = (0, -m g L / 2, 0)
    sensor = add_reaction_sensor(mbs, clamp)     # t, Fx, Fy, Fz, Mx, My, Mz every output step
"""
from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np

from exudyn_ancf_tri.multibody.registry import plate_bodies


@dataclass
class _Row:
    """One constraint object's action on one plate node part: generalized force
    f = J^T lambda on the part's coordinates ``coordinates`` (mesh indices, (m,)), J (k, m)
    its jacobian columns of those coordinates, lambda (k,) the object's multipliers.
    ``node``: the mesh node; ``weight``: a joint marker's weight of that node (None: a held node)."""
    obj: int
    body: object
    node: int
    coordinates: np.ndarray
    J: np.ndarray
    weight: float | None = None


def _as_objects(connection) -> list[int]:
    """Object numbers from one object number (int, ObjectIndex) or a (nested) list of them."""
    if isinstance(connection, (list, tuple, np.ndarray)):
        out = []
        for c in connection:
            out.extend(_as_objects(c))
        return out
    try:
        return [int(connection)]
    except (TypeError, ValueError):
        raise TypeError(f"a connection is an object number or a list of them (what add_clamp, add_hinge, "
                        f"add_weld, add_prescribed_motion, add_spherical_joint return), got {connection!r}") from None


def _owners(mbs) -> dict:
    """Exudyn node number -> (PlateBody, mesh node k, first mesh coordinate of that Exudyn node)
    for every node of the plate bodies in ``mbs``."""
    out = {}
    for body in plate_bodies(mbs):
        offsets = body.mesh.offsets
        for k, (nP, nG) in enumerate(zip(body.point_nodes, body.gradient_nodes)):
            out[int(nP)] = (body, k, 3 * int(offsets[k]))
            if nG is not None:
                out[int(nG)] = (body, k, 3 * int(offsets[k]) + 3)
    return out


def _marker_parts(mbs, marker, owners) -> list:
    """[(owner, detail)] of a marker a constraint acts through: owner (PlateBody, mesh node,
    first mesh coordinate of the Exudyn node) or None (not a plate node: ground, a rigid body);
    detail: the coordinate of a NodeCoordinate marker, the weight of a node in a
    SuperElementPosition marker, else None."""
    mk = mbs.GetMarker(marker)
    kind = str(mk["markerType"])
    if kind == "NodeCoordinate":
        return [(owners.get(int(mk["nodeNumber"])), int(mk["coordinate"]))]
    if kind in ("NodeCoordinates", "NodePosition"):
        return [(owners.get(int(mk["nodeNumber"])), None)]
    if kind == "SuperElementPosition":
        nodes = mbs.GetObject(int(mk["bodyNumber"]))["nodeNumbers"]
        return [(owners.get(int(nodes[i])), float(w)) for i, w in zip(mk["meshNodeNumbers"], mk["weightingFactors"])]
    if kind in ("BodyRigid", "NodeRigid", "BodyPosition"):
        return [(None, None)]                                 # a rigid body or ground: no plate node
    raise ValueError(f"marker {marker} of type {kind}: reactions know node coordinate, node position, "
                     "super-element position and rigid-body markers")


def _frame_jacobian(obj, item):
    """The plate-side jacobian A (rows, node coordinates) of one of this package's frame
    connectors (clamp, hinge, prescribed motion to a frame: A q_node = p + R a, A constant)."""
    fn = item["jacobianUserFunction"]
    own = getattr(fn.get("function") if isinstance(fn, dict) else fn, "__self__", None)
    if own is None or not (hasattr(own, "A") and hasattr(own, "frame")):
        raise ValueError(f"object {obj} ({item['name']}): a connector with a user jacobian other than this "
                         "package's clamps, hinges and prescribed motions; its reaction is not known here")
    return np.asarray(own.A, float)


def _rows(mbs, obj, owners) -> tuple[list, int]:
    """(rows of the object on plate node parts with their marker index, the default side's marker
    index) for one constraint object."""
    item = mbs.GetObject(obj)
    kind = str(item["objectType"])
    if kind not in ("ConnectorCoordinate", "ConnectorCoordinateVector", "JointSpherical"):
        raise ValueError(f"object {obj} is a {kind}; reactions cover CoordinateConstraint, ConnectorCoordinateVector "
                         "(clamps, hinges, welds, prescribed motion) and JointSpherical (spherical joints, "
                         "revolute supports)")
    markers = [int(m) for m in item["markerNumbers"]]
    rows = []
    if kind == "ConnectorCoordinate":                         # factor1 q_m1 - q_m0 - offset = 0
        for side, dc in ((0, -1.0), (1, float(item.get("factor1", 1.0)))):
            (owner, coordinate), = _marker_parts(mbs, markers[side], owners)
            if owner is not None:
                rows.append((side, _Row(obj, owner[0], owner[1], np.array([owner[2] + coordinate]),
                                        np.array([[dc]]))))
        return rows, 1
    if kind == "ConnectorCoordinateVector":
        if item.get("jacobianUserFunction"):                  # frame connectors: [frame, plate node]
            J0, J1 = None, _frame_jacobian(obj, item)
        else:                                                 # scalingMarker1 q1 - scalingMarker0 q0 - offset = 0
            if np.size(item.get("quadraticTermMarker0", [])) or np.size(item.get("quadraticTermMarker1", [])):
                raise ValueError(f"object {obj}: reactions of connectors with quadratic terms are not implemented")
            J0, J1 = -np.atleast_2d(item["scalingMarker0"]), np.atleast_2d(item["scalingMarker1"])
        plates = []
        for side, J in ((0, J0), (1, J1)):
            (owner, _), = _marker_parts(mbs, markers[side], owners)
            if owner is not None and J is not None:
                rows.append((side, _Row(obj, owner[0], owner[1], owner[2] + np.arange(J.shape[1]), J)))
                plates.append(side)
        return rows, (0 if len(plates) == 2 else 1)           # plate to plate: the plate given first
    # JointSpherical: p_m1 - p_m0 = 0 (constrainedAxes all set)
    if list(item.get("constrainedAxes", [1, 1, 1])) != [1, 1, 1]:
        raise ValueError(f"object {obj}: a spherical joint with free axes; reactions need all three held")
    for side, sign in ((0, -1.0), (1, 1.0)):
        for owner, w in _marker_parts(mbs, markers[side], owners):
            if owner is not None:
                weight = 1.0 if w is None else w
                rows.append((side, _Row(obj, owner[0], owner[1], owner[2] + np.arange(3),
                                        sign * weight * np.eye(3), weight)))
    return rows, 1                                            # add_spherical_joint: [other side, plate]


def multiplier_sign(mbs) -> float:
    """+1 if the multipliers in ``mbs`` come from Exudyn's static solver, -1 from its dynamic one
    (the last one stored in ``mbs.sys``, by its start time; -1 when none is stored): the factor s
    of f = s C_q^T lambda (module docstring)."""
    solvers = [(mbs.sys[key].output.cpuStartTime, sign) for key, sign in (("staticSolver", 1.0), ("dynamicSolver", -1.0))
               if key in mbs.sys]
    return max(solvers)[1] if solvers else -1.0


class _Plan:
    """Which plate node coordinates a connection acts on, and how (set up once per call or sensor)."""

    def __init__(self, mbs, connection, about, on):
        objects = _as_objects(connection)
        if not objects:
            raise ValueError("empty connection: no constraint objects given")
        owners = _owners(mbs)
        self.mbs, self.rows, default = mbs, [], None
        n = mbs.systemData.NumberOfObjects()
        for obj in objects:
            if not 0 <= obj < n:
                raise ValueError(f"object {obj} does not exist (the mbs has objects 0..{n - 1})")
            rows, side = _rows(mbs, obj, owners)
            if default is None:
                default = next((r.body for s, r in rows if s == side), None)
            self.rows.extend(r for _, r in rows)
        self.on = on if on is not None else default
        if self.on is None:
            raise ValueError("the connection acts on no plate node")
        self.rows = [r for r in self.rows if r.body is self.on]
        if not self.rows:
            raise ValueError("the connection does not act on the plate given as on=")
        self.about = None if about is None else np.asarray(about, float)
        if self.about is not None and self.about.shape != (3,):
            raise ValueError(f"about must be a point (3,) [m], got shape {self.about.shape}")
        self.nodes = np.unique([r.node for r in self.rows])                   # (K,) mesh nodes
        points = {}                     # where it acts: held nodes, or a joint's point (node weights)
        for r in self.rows:
            if r.weight is None:
                points.setdefault(("node", r.node), {r.node: 1.0})
            else:
                points.setdefault(("joint", r.obj), {})[r.node] = r.weight
        self.points = list(points.values())

    def __call__(self):
        """(F (3,) [N], M (3,) [N m]) at the current state."""
        mbs, body = self.mbs, self.on
        q = body.coordinates()
        f = np.zeros(body.mesh.n_coordinates)
        sign = multiplier_sign(mbs)
        for r in self.rows:
            lam = np.atleast_1d(np.asarray(mbs.GetObjectOutput(r.obj, exu.OutputVariableType.Force), float))
            np.add.at(f, r.coordinates, sign * (r.J.T @ lam))
        mesh = body.mesh
        F, M = np.zeros(3), np.zeros(3)
        if self.about is None:
            X = mesh.positions(q)
            p = np.mean([sum(w * X[k] for k, w in pt.items()) for pt in self.points], axis=0)
        else:
            p = self.about
        for k in self.nodes:
            sl = mesh.node_coordinates(k)
            fk, qk = f[sl].reshape(-1, 3), q[sl].reshape(-1, 3)
            F += fk[0]
            M += np.cross(qk[0] - p, fk[0]) + np.cross(qk[1:], fk[1:]).sum(axis=0)
        return F, M


def reaction(mbs, connection, about=None, *, on=None) -> tuple[np.ndarray, np.ndarray]:
    """Resultant force F (3,) [N] and moment M (3,) [N m] that ``connection`` exerts on a plate,
    in the global frame, the moment about the point ``about`` (3,) [m].

    connection: what add_clamp / add_hinge / add_weld / add_prescribed_motion / add_spherical_joint /
                add_revolute_support returned (an object number or a list of them), or a list of
                constraints on plate nodes (e.g. from ``fix_coordinates``)
    about:      default the centroid of the current positions where it acts on the plate (its
                nodes; a joint's point)
    on:         the PlateBody (default: the plate whose nodes were given; for a plate-to-plate
                connection the other plate gets -F, -M)
    At Exudyn's current state (after a solve: its last step). Sign: the force on the plate, so at
    equilibrium it balances the plate's loads (a spherical joint: minus Exudyn's joint force output).
    """
    return _Plan(mbs, connection, about, on)()


def add_reaction_sensor(mbs, connection, about=None, *, on=None) -> int:
    """Sensor of :func:`reaction`: [Fx, Fy, Fz, Mx, My, Mz] [N, N m] every output step
    (``mbs.GetSensorStoredData(sensor)`` rows: t, Fx, Fy, Fz, Mx, My, Mz). ``about`` fixed in
    space (3,) [m], or None: the connection's current centroid at each step. Add it before
    ``mbs.Assemble()`` (after the connection); the multipliers are Exudyn's current ones."""
    plan = _Plan(mbs, connection, about, on)

    def sensor(mbs, t, sensorNumbers, factors, configuration):
        F, M = plan()
        return [*F, *M]
    return plan.on.add_user_sensor(sensor)
