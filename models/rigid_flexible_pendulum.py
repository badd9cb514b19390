"""Rigid-flexible double pendulum: a rigid link on a revolute joint to ground carries the
flexible plate through spherical joints at A1 and A2; rigid and flexible bodies in one system.

The link (length --link-length, the plate's width and thickness) spans
-l <= x <= 0; its revolute axis is the line x = -l, z = 0, parallel to y. Both
bodies start horizontal and at rest.

    python models/rigid_flexible_pendulum.py --element TN1 --nm 2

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

from exudyn_ancf_tri import add_plate
from models import common
from models.rigid_pendulum import rigid_energy_sensor


def build(args, mbs=None) -> common.Run:
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    P = common.points(args)
    l = args.link_length
    centre = np.array([-l / 2, args.width / 2, 0.0])
    inertia = InertiaCuboid(density=args.density, sideLengths=[l, args.width, args.thickness])
    link = mbs.CreateRigidBody(inertia=inertia, referencePosition=list(centre), gravity=list(common.GRAVITY),
                               graphicsDataList=[graphics.Brick(size=[l, args.width, args.thickness],
                                                                color=graphics.color.red)])
    ground = mbs.AddObject(ei.ObjectGround())
    mbs.CreateRevoluteJoint(itemNumbers=[ground, link], position=[-l, 0, 0], axis=[0, 1, 0],
                            useGlobalFrame=True, axisRadius=0.02 * args.width, axisLength=args.width)
    mesh = common.plate_mesh(args)
    body = add_plate(mbs, mesh, common.material(args), gravity=common.GRAVITY,
                     locking_warning=False)             # the paper's element and law, as Sec. 9.3
    joints = body.add_revolute_support(P["A1"], P["A2"], body=link)
    s_plate = body.add_energy_sensor()
    s_link = rigid_energy_sensor(mbs, [(link, inertia)])

    def total(mbs, t, sensorNumbers, factors, configuration):
        return list(np.add(mbs.GetSensorValues(s_plate), mbs.GetSensorValues(s_link)))
    sensors = {"B": body.add_position_sensor(P["B"]), "strain_C": body.add_strain_sensor(P["C"]),
               "energy_plate": s_plate, "energy_link": s_link,
               "energy": mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=total,
                                                             storeInternal=True, writeToFile=False))}
    mbs.Assemble()
    meta = dict(model="rigid_flexible_pendulum", element=mesh.element.name,
                mesh=f"{args.pattern} {args.nm}x{args.nm}, {mesh.n_elements} elements",
                coordinates=mesh.n_coordinates + 7, solver=args.solver, step=args.step,
                spectral_radius=args.spectral_radius, end_time=args.end_time, link_length=l, points=P)
    run = common.Run(mbs, sensors, meta)
    run.body, run.link, run.joints = body, link, joints
    return run


def main(argv=None):
    ap = common.parser(__doc__.split("\n")[0], nm=2, end_time=0.5)
    ap.add_argument("--link-length", type=float, default=0.5, help="rigid link length l [m]")
    args = ap.parse_args(argv)
    if args.plot is None and args.out is None:
        args.out, args.plot = "rigid_flexible_pendulum.json", "rigid_flexible_pendulum.png"
    run = build(args)
    res = common.simulate(run, args)
    print(f"{run.meta['element']}: B at t = {res['t'][-1]:.3f} s: {res['B'][-1].round(5).tolist()}")
    return res


if __name__ == "__main__":
    common.run_script(main)
