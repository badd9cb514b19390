"""Exudyn's own GeneralContact against this package's penalty contact with a TriangleMesh in the
same short drop onto a rigid triangle mesh, with implicit steps.

Plate: FNMC 0.4 x 0.4 x 0.01 m, 32 triangles, PlaneStressCorrectedSVK(1e8, 0.3, 1000), gravity,
started 1 mm above the obstacle at 0.94 m/s downwards (a 4.5 cm drop), GeneralizedAlpha
(default_settings: spectral radius 1, modified Newton), h = 1e-4 and 5e-4 s (``--steps``), ``--t-end`` (default 0.02 s:
impact at ~1 ms and the first bounce). Obstacle: the top of a rigid box (exudyn.graphics.Brick,
0.8 x 0.8 x 0.1 m, 12 triangles) fixed in space.

- ``TriangleMesh``: add_contact(body, TriangleMesh.from_graphics_data(brick, margin=h)): contact points
  at the nodes on both faces, the package's penalty law, analytic jacobian.
- ``GeneralContact``: a sphere of radius h/2 per plate node (AddSphereWithMarker on a
  MarkerNodePosition of the node's NodePoint: the sphere's bottom is the plate's bottom face),
  the brick's triangles by AddTrianglesRigidBodyBased on a MarkerBodyRigid of an ObjectGround;
  its contact stiffness [N/m] and damping [N s/m] per sphere.

Each engine runs at the package's default stiffness (areal k_a = 8.8e8 N/m^3, i.e. per node
point k_a A_p, and its half-critical damping) and at a soft 1e4 N/m, 10 N s/m per point (the
GeneralContact setting EXUDYN_NOTES found to run with modified Newton). Columns: finished
(reached t_end), steps (taken / nominal), step reductions (steps taken beyond the nominal count,
each a failed Newton retried at a smaller step), Newton iterations, jacobians, wall time [s]
(one run each, the same process, load printed), deepest penetration [mm] over the run's
output steps (the plate's lowest bottom-face node under the obstacle top).
Writes the "contact_engines" section of benchmarks/RESULTS.md.

    python benchmarks/contact_engines.py [--t-end 0.02] [--no-write]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import exudyn as exu
import exudyn.graphics as gr
import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri import PlaneStressCorrectedSVK, TriangleMesh, add_contact, add_plate, default_settings, plate, solve_dynamic
from exudyn_ancf_tri.kernels.contact import contact_points, default_parameters, law_modulus

try:
    from _results import write_section
    from kernels import machine_details
except ImportError:
    from benchmarks._results import write_section
    from benchmarks.kernels import machine_details

LAW = PlaneStressCorrectedSVK(1e8, 0.3, 1000.0)
H, SIDE, STEP, GAP = 0.01, 0.4, 1e-4, 1e-3
BRICK = gr.Brick(centerPoint=[0.2, 0.2, -0.05], size=[0.8, 0.8, 0.1])


def model(engine: str, soft: bool):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate("FNMC", SIDE, SIDE, H, nm=2, origin=(0, 0, H / 2 + GAP))
    body = add_plate(mbs, mesh, LAW, gravity=[0, 0, -9.81], locking_warning=False)
    body.set_rigid_body_velocity([0.0, 0.0, -np.sqrt(2 * 9.81 * 0.045)])
    cp = contact_points(body.kernels, "nodes", "bottom")
    area = float(cp.area.mean())                                     # a node point's tributary area
    m_area = body.mass_properties()["mass"] / SIDE ** 2
    d = default_parameters(mesh, law_modulus(LAW), m_area)
    k_point, c_point = (1e4, 10.0) if soft else (d["stiffness"] * area, d["damping"] * area)
    if engine == "TriangleMesh":
        add_contact(body, TriangleMesh.from_graphics_data(BRICK, margin=H), stiffness=k_point / area, damping=c_point / area)
    else:
        gc = mbs.AddGeneralContact()
        gc.SetFrictionPairings(np.zeros((1, 1)))
        gc.SetSearchTreeCellSize(numberOfCells=[8, 8, 2])
        for k in range(mesh.n_nodes):
            marker = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k]))
            gc.AddSphereWithMarker(marker, radius=H / 2, contactStiffness=k_point, contactDamping=c_point,
                                   frictionMaterialIndex=0)
        ground = mbs.AddObject(ei.ObjectGround())
        gmarker = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
        pts, trigs = np.asarray(BRICK["points"], float).reshape(-1, 3), np.asarray(BRICK["triangles"]).reshape(-1, 3)
        gc.AddTrianglesRigidBodyBased(gmarker, contactStiffness=k_point, contactDamping=c_point, frictionMaterialIndex=0,
                                      pointList=[list(p) for p in pts], triangleList=[list(map(int, t)) for t in trigs],
                                      staticTriangles=True)
    lowest = []
    body.add_user_sensor(lambda mbs_, t, s, f, configuration: lowest.append(
        float(body.mesh.positions(body.coordinates(configuration))[:, 2].min() - H / 2)) or [lowest[-1]])
    return SC, mbs, body, lowest, k_point, c_point


def run(engine: str, soft: bool, t_end: float, step: float = STEP) -> dict:
    SC, mbs, body, lowest, k, c = model(engine, soft)
    mbs.Assemble()
    st = default_settings(t_end, step, solution_file=False)
    st.timeIntegration.adaptiveStep = True                      # let Exudyn reduce a failing step
    t0 = time.perf_counter()
    try:
        ok = bool(solve_dynamic(mbs, st, progress=False))
        error = ""
    except Exception as exc:                                     # an inversion at impact, a failed solve
        ok, error = False, f"{type(exc).__name__}: {str(exc).splitlines()[0][:80]}"
    wall = time.perf_counter() - t0
    it = mbs.sys["dynamicSolver"].it
    t_reached = float(mbs.systemData.GetTime())
    nominal = int(round(t_end / step))
    return dict(engine=engine, step=step, k=k, c=c, ok=ok and abs(t_reached - t_end) < 1e-9, t=t_reached, steps=int(it.currentStepIndex) - 1,
                nominal=nominal, newton=int(it.newtonStepsCount), jac=int(it.newtonJacobiCount),
                wall=wall, pen=max(0.0, -min(lowest, default=0.0)), error=error)


def table(rows, t_end) -> str:
    load = os.getloadavg()
    out = [f"Machine: {machine_details()}; exudyn {exu.__version__}; load average {load[0]:.2f} (1 min) at the end, "
           f"{load[2]:.2f} (15 min). FNMC {SIDE} x {SIDE} x {H} m, 32 triangles, E 1e8, dropped 4.5 cm onto a rigid "
           f"12-triangle box top, GeneralizedAlpha, modified Newton, adaptive step on, t_end = {t_end:g} s; "
           "one run each, same process.",
           "", "| engine | step h [s] | point stiffness [N/m] | point damping [N s/m] | finished | t reached [s] | steps (nominal) | "
               "step reductions | Newton iterations | jacobians | wall [s] | deepest [mm] | note |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['engine']} | {r['step']:g} | {r['k']:.3g} | {r['c']:.3g} | {'yes' if r['ok'] else 'no'} | {r['t']:.4f} | "
                   f"{r['steps']} ({r['nominal']}) | {max(r['steps'] - r['nominal'], 0) if r['ok'] else '-'} | {r['newton']} | "
                   f"{r['jac']} | {r['wall']:.2f} | {1e3 * r['pen']:.3f} | {r['error']} |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--t-end", type=float, default=0.02)
    ap.add_argument("--steps", type=float, nargs="+", default=[1e-4, 5e-4])
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    rows = []
    for step in args.steps:
        for soft in (False, True):
            for engine in ("TriangleMesh", "GeneralContact"):
                rows.append(run(engine, soft, args.t_end, step))
                r = rows[-1]
                print(f"  {engine} h={step:g} k={r['k']:.3g}: ok={r['ok']} t={r['t']:.4f} steps={r['steps']} "
                      f"newton={r['newton']} wall={r['wall']:.2f}s {r['error']}", file=sys.stderr, flush=True)
    text = table(rows, args.t_end)
    print(text)
    if not args.no_write:
        write_section("contact_engines", text)


if __name__ == "__main__":
    main()
