"""Flexible plate pendulum (Secs. 9.1, 9.3-9.5): any element, either mesh pattern, any size,
on spherical joints at A1 and A2, swinging from the horizontal under gravity.

    python models/flexible_pendulum.py                          # Sec. 9.3 plate, 4 x 4 FNMC macro-elements
    python models/flexible_pendulum.py --element TN2 --nm 6 --out tn2.json --plot tn2.png

Importable: ``build(args)`` returns a Run with the assembled mbs and its sensors.
"""
from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu

from exudyn_ancf_tri import add_plate
from exudyn_ancf_tri.multibody.solver_checks import EXPLICIT_SOLVERS
from models import common


def build(args, mbs=None, extra_sensors=None) -> common.Run:
    """Plate, supports and sensors in ``mbs`` (a new one by default), assembled.
    ``extra_sensors(body, P)`` may return more {name: sensor} before assembly."""
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    mesh = common.plate_mesh(args)
    P = common.points(args)
    explicit = getattr(exu.DynamicSolverType, args.solver) in EXPLICIT_SOLVERS
    # explicit solvers: supports by elimination (exact, Sec. 9.1); implicit: Exudyn joints
    body = add_plate(mbs, mesh, common.material(args), gravity=common.GRAVITY,
                     pinned=[P["A1"], P["A2"]] if explicit else (), strain=getattr(args, "strain", None),
                     locking_warning=False)             # the paper's element and law, as Sec. 9.3
    if not explicit:
        body.add_revolute_support(P["A1"], P["A2"])
    sensors = {"B": body.add_position_sensor(P["B"]),
               "strain_C": body.add_strain_sensor(P["C"]),
               "stress_C": body.add_strain_sensor(P["C"], quantity="stress"),
               "energy": body.add_energy_sensor()}
    if extra_sensors is not None:
        sensors.update(extra_sensors(body, P))
    mbs.Assemble()
    meta = dict(model="flexible_pendulum", element=mesh.element.name, strain=getattr(args, "strain", None),
                mesh=f"{args.pattern} {args.nm}x{args.nm}, {mesh.n_elements} elements",
                elements=mesh.n_elements, coordinates=mesh.n_coordinates, solver=args.solver,
                step=args.step, spectral_radius=args.spectral_radius, end_time=args.end_time,
                supports="eliminated (pinned)" if explicit else "spherical joints",
                parameters=dict(L=args.length, H=args.width, W=args.thickness, E=args.youngs_modulus,
                                nu=args.poisson, rho=args.density), points=P)
    run = common.Run(mbs, sensors, meta)
    run.body = body
    return run


def main(argv=None):
    ap = common.parser(__doc__.split("\n")[0])
    args = ap.parse_args(argv)
    if args.plot is None and args.out is None:
        args.out, args.plot = "flexible_pendulum.json", "flexible_pendulum.png"
    run = build(args)
    res = common.simulate(run, args)
    B = res["B"]
    strain = f" + {run.meta['strain']}" if run.meta.get("strain") else ""
    print(f"{run.meta['element']}{strain} {run.meta['mesh']}: B at t = {res['t'][-1]:.3f} s: "
          f"{B[-1].round(5).tolist()}; wall {res['meta']['wall_time_s']:.1f} s; "
          f"wrote {args.out or '-'} {args.plot or '-'}")
    return res


if __name__ == "__main__":
    common.run_script(main)
