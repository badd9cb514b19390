"""Peer baseline: the Sec. 9.3 flexible pendulum with Exudyn's native C++ ObjectANCFThinPlate.

Plate 1 x 1 x 0.1 m, E = 2.1e6 Pa, nu = 0.27, rho = 7860 kg/m^3, gravity [0, 0, -9.81];
0 <= x <= L, 0 <= y <= H, mid-surface z = 0, horizontal and at rest at t = 0; the
positions of the corners A1 = (0, 0, 0) and A2 = (0, H, 0) are pinned (spherical
supports, slopes free); tip B = (L, 0, 0). Rectangular 4-node Kirchhoff plates on
NodePointSlope12 nodes (9 coordinates per node), n x n elements, built with
``exudyn.shells.ShellMesh(...).CreateANCFThinPlateElements(mbs, useReducedOrderIntegration=0)``
(0: full 5 x 5 Gauss integration; 1: Lobatto/Gauss selective reduced integration, the
plate's fastest setting: the same z_B to 4 digits and about 4x faster, see
benchmarks/RESULTS.md "time_to_accuracy"). Gravity: LoadMassProportional on a MarkerBodyMass
of every element. GeneralizedAlpha (rho_inf = 0.9, modified Newton), h = 1e-3 s,
EigenSparse, sensors every 1e-3 s: ``exudyn_ancf_tri.default_settings`` with
Exudyn's own Newton residual test pinned (:func:`exudyn_newton`: relative 1e-8, absolute
1e-10), the same settings our elements get (``configure`` may change them for both codes).

Records per mesh: ODE2 coordinates, wall time of SolveDynamic (and of building the model),
Newton iterations and jacobians, Exudyn's CPU timers and the history of the vertical
position z_B of the tip; writes the histories to a JSON file (not to RESULTS.md).

    python benchmarks/peer_thinplate.py [--nm 4 8 12 16] [--end-time 1] [--reduced 1] [--out benchmarks/peer_thinplate.json]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
from exudyn.shells import ShellMesh

from exudyn_ancf_tri import default_settings, solve_dynamic
from exudyn_ancf_tri.results.files import write_json

SEC93 = dict(length=1.0, width=1.0, thickness=0.1, youngs_modulus=2.1e6, poisson=0.27, density=7860.0)
GRAVITY = [0.0, 0.0, -9.81]


def build(mbs, n: int, *, length=1.0, width=1.0, thickness=0.1, youngs_modulus=2.1e6, poisson=0.27,
          density=7860.0, gravity=GRAVITY, reduced: int = 0, support: str = "coordinate") -> dict:
    """Add the plate, its supports, gravity and position sensors at A1, A2, B to ``mbs``."""
    L, H = length, width
    mesh = ShellMesh(vertices=[[0, 0, 0], [L, 0, 0], [L, H, 0], [0, H, 0]],   # bottom-left, bottom-right, top-right, top-left
                     numberOfElementsX=n, numberOfElementsY=n, youngsModulus=youngs_modulus,
                     poissonsRatio=poisson, density=density, thickness=thickness)
    mesh.CreateANCFThinPlateElements(mbs, useReducedOrderIntegration=int(reduced))
    nA1, nB, _, nA2 = mesh.vertexNodeNumbers
    for node in (nA1, nA2):
        if support == "coordinate":      # three CoordinateConstraints on the position coordinates 0, 1, 2
            from exudyn.shells import AddSphericalJointToGround
            AddSphericalJointToGround(mbs, node)
        elif support == "spherical":     # ObjectJointSpherical between a ground marker and MarkerNodePosition
            p = mbs.GetNodeOutput(node, exu.OutputVariableType.Position, exu.ConfigurationType.Reference)
            oGround = mbs.AddObject(eii.ObjectGround(referencePosition=[0, 0, 0]))
            mG = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=oGround, localPosition=list(p)))
            mN = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=node))
            mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=[mG, mN], constrainedAxes=[1, 1, 1]))
        else:
            raise ValueError(f"support {support!r}: 'coordinate' or 'spherical'")
    for element in mesh.elementNumbers:
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=element)),
                                             loadVector=list(gravity)))
    sensors = {name: mbs.AddSensor(eii.SensorNode(nodeNumber=node, outputVariableType=exu.OutputVariableType.Position,
                                                  storeInternal=True, writeToFile=False))
               for name, node in (("A1", nA1), ("A2", nA2), ("B", nB))}
    return dict(mesh=mesh, sensors=sensors, nodes=dict(A1=nA1, A2=nA2, B=nB))


TIMERS = ("total", "factorization", "newtonIncrement", "ODE2RHS", "totalJacobian", "massMatrix", "AERHS",
          "reactionForces", "overhead")


def solver_stats(mbs) -> dict:
    """Newton iterations, jacobian updates and Exudyn's CPU timers [s] of the last SolveDynamic
    (timers need ``settings.show.computationTime = True``)."""
    solver = mbs.sys["dynamicSolver"]
    return dict(newton_iterations=int(solver.it.newtonStepsCount), jacobians=int(solver.it.newtonJacobiCount),
                timers={name: float(getattr(solver.timer, name)) for name in TIMERS})


def exudyn_newton(s, relative: float = 1e-8, absolute: float = 1e-10, *, correction: bool = False):
    """Pin the Newton test of ``s`` so that a benchmark does not follow changes of
    ``default_settings``' policy: Exudyn's own residual test (``residualMode = 0``, residual
    relative to the step's first one <= ``relative``, or <= ``absolute``; Exudyn's defaults
    1e-8 / 1e-10), or with ``correction=True`` the test on the Newton correction (``residualMode
    = 1``, RMS per coordinate, ``relative`` = ``absolute``). Modified Newton either way."""
    n = s.timeIntegration.newton
    n.useModifiedNewton = True
    n.residualMode = 1 if correction else 0
    n.weightTolerancePerCoordinate = bool(correction)
    n.relativeTolerance = relative
    n.absoluteTolerance = relative if correction else absolute
    return s


def settings_summary(s) -> str:
    """The solver settings that decide cost and accuracy, as one line."""
    n = s.timeIntegration.newton
    test = (f"correction test, RMS per coordinate <= {n.relativeTolerance:g}" if n.residualMode == 1 else
            f"residual test, relTol {n.relativeTolerance:g}, absTol {n.absoluteTolerance:g}")
    return (f"{str(s.timeIntegration.solverType).split('.')[-1]}, rho_inf "
            f"{s.timeIntegration.generalizedAlpha.spectralRadius}, h {s.timeIntegration.endTime / s.timeIntegration.numberOfSteps:g} s, "
            f"{'modified' if n.useModifiedNewton else 'full'} Newton ({test}"
            + (f"; jacobian renewed below {1 / n.modifiedNewtonContractivity:g}x contraction" if n.useModifiedNewton else "")
            + "), "
            f"{str(s.linearSolver.solverType).split('.')[-1]}, reuseAnalyzedPattern {int(s.linearSolver.reuseAnalyzedPattern)}")


def run_peer(n: int, end_time: float = 1.0, step: float = 1e-3, *, reduced: int = 0,
             support: str = "coordinate", spectral_radius: float = 0.9, configure=None, **geometry) -> dict:
    """One n x n mesh; returns t, zB (tip B vertical position), wall (SolveDynamic s), build
    (model and Assemble s), coordinates (ODE2), elements, Newton statistics, Exudyn's timers
    and the largest support position error. ``configure(settings)`` may change the settings."""
    t_build = time.perf_counter()
    mbs = exu.SystemContainer().AddSystem()
    p = dict(SEC93, **geometry)
    b = build(mbs, n, reduced=reduced, support=support, **p)
    mbs.Assemble()
    build_s = time.perf_counter() - t_build
    s = exudyn_newton(default_settings(end_time, step, spectral_radius=spectral_radius, write_period=step))
    s.show.computationTime = True          # Exudyn's CPU timers (printed only with verboseMode >= 1)
    if configure is not None:
        configure(s)
    t0 = time.perf_counter()
    solve_dynamic(mbs, s)
    wall = time.perf_counter() - t0
    data = {k: np.asarray(mbs.GetSensorStoredData(v)) for k, v in b["sensors"].items()}
    A1 = np.array([0.0, 0.0, 0.0])
    A2 = np.array([0.0, p["width"], 0.0])
    support_error = max(np.abs(data["A1"][:, 1:] - A1).max(), np.abs(data["A2"][:, 1:] - A2).max())
    return dict(n=n, t=data["B"][:, 0], zB=data["B"][:, 3], xB=data["B"][:, 1], yB=data["B"][:, 2],
                wall=wall, build=build_s, per_sim_s=wall / end_time, coordinates=mbs.systemData.ODE2Size(),
                settings=settings_summary(s), **solver_stats(mbs),
                constraints=mbs.systemData.AEsize(), elements=len(b["mesh"].elementNumbers),
                steps=s.timeIntegration.numberOfSteps, support_error=float(support_error),
                integration="reduced (Lobatto/Gauss SRI)" if reduced else "full (5x5 Gauss)",
                support=support, end_time=end_time, step=step, **p)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 8, 12, 16], help="elements per side")
    ap.add_argument("--end-time", type=float, default=1.0, help="simulated time T [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="time step h [s] (also the sensor period)")
    ap.add_argument("--reduced", type=int, default=1, choices=[0, 1],
                    help="useReducedOrderIntegration of ObjectANCFThinPlate (1, the default: its fastest setting; "
                         "0: full integration)")
    ap.add_argument("--support", default="coordinate", choices=["coordinate", "spherical"],
                    help="pin A1, A2 by CoordinateConstraints on the position coordinates or by ObjectJointSpherical")
    ap.add_argument("--out", default=str(Path(__file__).with_name("peer_thinplate.json")), help="JSON file")
    a = ap.parse_args(argv)
    rows = []
    print(f"exudyn {exu.__version__}: ObjectANCFThinPlate, {'reduced' if a.reduced else 'full'} integration, "
          f"supports {a.support}, T = {a.end_time} s, h = {a.step} s")
    print("| n x n | elements | coordinates | wall s | wall s per simulated s | z_B(T) m | support error m |")
    print("|---|---|---|---|---|---|---|")
    for n in a.nm:
        r = run_peer(n, a.end_time, a.step, reduced=a.reduced, support=a.support)
        rows.append(r)
        print(f"| {n} x {n} | {r['elements']} | {r['coordinates']} | {r['wall']:.2f} | {r['per_sim_s']:.1f} | "
              f"{r['zB'][-1]:.5f} | {r['support_error']:.1e} |", flush=True)
        write_json(a.out, dict(meta=dict(exudyn=exu.__version__, element="ObjectANCFThinPlate",
                                         integration=r["integration"], support=a.support, end_time=a.end_time,
                                         step=a.step, solver=rows[-1]["settings"],
                                         linear_solver="EigenSparse", **SEC93),
                               runs={str(q["n"]): q for q in rows}))
    return rows


if __name__ == "__main__":
    main()
