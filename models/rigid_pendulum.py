"""Rigid plate pendulum: an ObjectRigidBody with the plate's inertia on a revolute joint
about the axis through A1 and A2 (the y axis), released horizontally (Sec. 9.1 reference).

    python models/rigid_pendulum.py --length 0.1 --width 0.1 --thickness 0.01

Importable: ``build(args)`` returns a Run with the assembled mbs and its sensors.
"""
from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu
import exudyn.graphics as graphics
import exudyn.itemInterface as ei
import numpy as np
from exudyn.utilities import InertiaCuboid

from models import common


def add_rigid_plate(mbs, args, centre):
    """The plate as a rigid body; reference point at its centre of mass. Returns (body, inertia)."""
    inertia = InertiaCuboid(density=args.density, sideLengths=[args.length, args.width, args.thickness])
    body = mbs.CreateRigidBody(inertia=inertia, referencePosition=list(centre), gravity=list(common.GRAVITY),
                               graphicsDataList=[graphics.Brick(size=[args.length, args.width, args.thickness])])
    return body, inertia


def rigid_energy_sensor(mbs, bodies_and_inertias):
    """[kinetic, gravity potential (zero at t = 0), 0] of rigid bodies, as a user sensor."""
    g = np.asarray(common.GRAVITY)
    z0 = {}

    def energy(mbs, t, sensorNumbers, factors, configuration):
        T = V = 0.0
        for b, inert in bodies_and_inertias:
            x = np.asarray(mbs.GetObjectOutputBody(b, exu.OutputVariableType.Position, [0, 0, 0], configuration))
            v = np.asarray(mbs.GetObjectOutputBody(b, exu.OutputVariableType.Velocity, [0, 0, 0], configuration))
            w = np.asarray(mbs.GetObjectOutputBody(b, exu.OutputVariableType.AngularVelocityLocal, [0, 0, 0], configuration))
            x0 = z0.setdefault(int(b), x)
            T += 0.5 * inert.Mass() * v @ v + 0.5 * w @ inert.Inertia() @ w
            V += -inert.Mass() * g @ (x - x0)
        return [T, V, 0.0]
    return mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=energy,
                                               storeInternal=True, writeToFile=False))


def build(args, mbs=None) -> common.Run:
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    P = common.points(args)
    C = np.asarray(P["C"])
    body, inertia = add_rigid_plate(mbs, args, C)
    ground = mbs.AddObject(ei.ObjectGround())
    mbs.CreateRevoluteJoint(itemNumbers=[ground, body], position=list(P["A1"]),
                            axis=list(np.subtract(P["A2"], P["A1"])), useGlobalFrame=True,
                            axisRadius=0.02 * args.width, axisLength=args.width)
    sB = mbs.AddSensor(ei.SensorBody(bodyNumber=body, localPosition=list(np.subtract(P["B"], C)),
                                     outputVariableType=exu.OutputVariableType.Position, storeInternal=True))
    sensors = {"B": sB, "energy": rigid_energy_sensor(mbs, [(body, inertia)])}
    mbs.Assemble()
    meta = dict(model="rigid_pendulum", element="rigid body", mesh="-", coordinates=7,
                solver=args.solver, step=args.step, spectral_radius=args.spectral_radius,
                end_time=args.end_time, mass=inertia.Mass(), inertia=np.diag(inertia.Inertia()),
                parameters=dict(L=args.length, H=args.width, W=args.thickness, rho=args.density), points=P)
    run = common.Run(mbs, sensors, meta)
    run.body, run.inertia = body, inertia
    return run


def main(argv=None):
    args = common.parser(__doc__.split("\n")[0]).parse_args(argv)
    if args.plot is None and args.out is None:
        args.out, args.plot = "rigid_pendulum.json", "rigid_pendulum.png"
    run = build(args)
    res = common.simulate(run, args)
    print(f"rigid pendulum: B at t = {res['t'][-1]:.3f} s: {res['B'][-1].round(5).tolist()}")
    return res


if __name__ == "__main__":
    common.run_script(main)
