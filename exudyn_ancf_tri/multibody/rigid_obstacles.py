"""Obstacles carried by an Exudyn rigid body: their frame follows the body, and the contact's
reaction acts on it.

``add_contact(plate, obstacles, rigid_body=b)`` gives the obstacles in the body frame of the
rigid body ``b`` (an Exudyn object number, e.g. of ``mbs.CreateRigidBody``; like its graphics
data). In every evaluation the plate's contact points are taken into that frame at the body's
current pose (:class:`~exudyn_ancf_tri.kernels.contact.Pose`: position and rotation of its
reference point, velocity and angular velocity), the law sees the velocity relative to the
body's material point there, and the sum of the point forces goes back to the body as a force
F = -sum f_p and a torque M = -sum (x_p - p) x f_p about its reference point p, through an Exudyn
``LoadForceVector`` and ``LoadTorqueVector`` with user functions on a ``MarkerBodyRigid``.

Newton's matrix holds the plate's side (the obstacle frozen at the iterate's pose, with the
rotating frame's velocity term) but not the coupling to the rigid body's coordinates: the
reaction is a load without derivative. Modified Newton converges on it while the rigid body's
inertia over the step, m / (beta h^2), outweighs the contact springs it carries (measured in
tests/test_rigid_obstacles.py). A free rigid body hit by a plate keeps the total momentum.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.itemInterface import LoadForceVector, LoadTorqueVector, MarkerBodyRigid

from exudyn_ancf_tri.kernels.contact import Pose

_ORIGIN = [0.0, 0.0, 0.0]


def rigid_pose(mbs, body: int, configuration=exu.ConfigurationType.Current) -> Pose:
    """The pose of Exudyn rigid body ``body`` (object number): its reference point's position,
    rotation matrix (body -> global), velocity and angular velocity (global axes)."""
    out = exu.OutputVariableType
    get = lambda v: np.asarray(mbs.GetObjectOutputBody(body, v, _ORIGIN, configuration), float)  # noqa: E731
    return Pose(get(out.Position), get(out.RotationMatrix).reshape(3, 3), get(out.Velocity),
                get(out.AngularVelocity))


def check_rigid_body(mbs, body, name: str) -> int:
    """The object number of ``body`` if it is an Exudyn rigid body of ``mbs``, else ValueError."""
    try:
        number = int(body)
        kind = mbs.GetObject(number)["objectType"]
    except Exception:
        raise ValueError(f"{name}: rigid_body must be the object number of a rigid body in the plate's "
                         f"system, got {body!r}") from None
    if "RigidBody" not in kind:
        raise ValueError(f"{name}: rigid_body {number} is an {kind}, not a rigid body")
    return number


def add_reaction_loads(contact) -> tuple[int, int]:
    """The force and torque loads that put ``contact``'s reaction on its rigid body; (force load,
    torque load) numbers."""
    mbs, body = contact.body.mbs, contact.rigid_body
    marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=_ORIGIN))

    def reaction(t):
        f = contact.point_forces()                             # sets the law's pose (Current)
        if not f.any():
            return np.zeros(3), np.zeros(3)
        x = contact.point_positions()
        r = x - contact.law.pose.position
        return -f.sum(axis=0), -np.cross(r, f).sum(axis=0)

    force = mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=_ORIGIN, bodyFixed=False,
                                        loadVectorUserFunction=lambda mbs_, t, load: list(reaction(t)[0])))
    torque = mbs.AddLoad(LoadTorqueVector(markerNumber=marker, loadVector=_ORIGIN, bodyFixed=False,
                                          loadVectorUserFunction=lambda mbs_, t, load: list(reaction(t)[1])))
    return force, torque
