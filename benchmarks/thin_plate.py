"""Newton on stiff thin shells: force calls and jacobians per step, accuracy and wall time of
Exudyn's Newton settings on a steel cantilever plate and a clamped spinning blade.

Cases (GeneralizedAlpha, h = 1e-3 s, EigenSparse, compiled kernels):

- cantilever: steel plate 0.5 x 0.2 x 0.002 m (E 2.1e11, nu 0.3, rho 7800), FNMC 8 x 2 symmetric
  macro-elements (128 triangles), PlaneStressCorrectedSVK, edge x = 0 clamped (every coordinate
  of its nodes fixed, ``fix_coordinates``), released flat under gravity, rho_inf 0.8;
- blade: models/spinning_blade.py (FNMC 80 triangles, clamped to a hub on a revolute joint, hub
  speed ramped to 30 rad/s in 0.05 s), rho_inf 0.9.

Accuracy: the tip's z history against a tight run (a jacobian every step, relative tolerance
1e-10, absolute 1e-7), max deviation over the run / the history's range. Steps: steps Exudyn
took (more than planned: Newton failed and the adaptive step was reduced).

Jacobian drift: the iteration matrix I - J(t)^-1 J(t + m h) of modified Newton with a jacobian
m steps old, J = (1 - alpha_m)/(1 - alpha_f) M + beta h^2 K on the free plate coordinates; its
spectral radius (power iteration) is the error factor per iteration in the worst direction
(above 1: that direction diverges). Writes the "thin_plate" section of benchmarks/RESULTS.md.

    python benchmarks/thin_plate.py [--cantilever-time 0.5] [--blade-time 0.2] [--no-write]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import exudyn as exu
import numpy as np
import scipy.sparse.linalg as spla

from _results import write_section
from exudyn_ancf_tri import (PlaneStressCorrectedSVK, add_plate, clamped_coordinates, default_settings,
                             nodes_on_segment, plate, solve_dynamic)

#: Newton settings compared (on top of exudyn_ancf_tri.default_settings); name -> {setting: value}
POLICIES = {
    "default_settings: residual test 1e-8, jacobian renewed below 4x contraction": {},
    "Exudyn's defaults (before): renewed below 2x": {"newton.modifiedNewtonContractivity": 0.5},
    "renewed below 10x": {"newton.modifiedNewtonContractivity": 0.1},
    "residual test, relative 1e-6": {"newton.relativeTolerance": 1e-6},
    "residual test, relative 1e-5": {"newton.relativeTolerance": 1e-5},
    "correction test (residualMode 1), RMS 1e-8 L": {"newton.residualMode": 1, "newton.weightTolerancePerCoordinate": True,
                                                     "newton.relativeTolerance": 5e-9, "newton.absoluteTolerance": 5e-9},
    "new jacobian after the 1st iteration": {"newton.maxModifiedNewtonIterations": 0},
    "jacobian every step": {"newton.modifiedNewtonJacUpdatePerStep": True},
    "full Newton": {"newton.useModifiedNewton": False},
}
REFERENCE = {"newton.modifiedNewtonJacUpdatePerStep": True, "newton.relativeTolerance": 1e-10,
             "newton.absoluteTolerance": 1e-7}


def cantilever(end_time):
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.5, 0.2, 0.002, nm=8, ny=2, pattern="symmetric")
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(2.1e11, 0.3, 7800.0), gravity=[0, 0, -9.81])
    root = nodes_on_segment(mesh, (0, 0, 0), (0, 0.2, 0))
    body.fix_coordinates(clamped_coordinates(mesh, root))
    tip = body.add_position_sensor([0.5, 0.0, 0.0])
    mbs.Assemble()
    return mbs, body, tip, default_settings(end_time, 1e-3, spectral_radius=0.8), root


def blade(end_time):
    from models import spinning_blade
    args = spinning_blade.parser().parse_args(["--end-time", str(end_time), "--spin-up", "0.05"])
    mbs = exu.SystemContainer().AddSystem()
    run = spinning_blade.build(args, mbs)
    body = mbs.sys["exudyn_ancf_tri_bodies"][0]
    root = np.flatnonzero(np.isclose(body.mesh.straight[:, 0], args.hub_radius))
    return mbs, body, run.sensors["tip"], default_settings(end_time, 1e-3, spectral_radius=0.9), root


CASES = {"cantilever": cantilever, "blade": blade}


def configure(s, options):
    for key, value in options.items():
        obj = s if key.startswith("linearSolver") else s.timeIntegration
        *path, name = key.split(".")
        for p in path:
            obj = getattr(obj, p)
        setattr(obj, name, value)
    return s


def run(case, end_time, options, on_step=None):
    mbs, body, tip, s, _ = CASES[case](end_time)
    configure(s, options)
    if on_step is not None:
        mbs.SetPostStepUserFunction(on_step(mbs, body))
    t0 = time.perf_counter()
    solve_dynamic(mbs, s)
    wall = time.perf_counter() - t0
    n = s.timeIntegration.numberOfSteps
    it = mbs.sys["dynamicSolver"].it
    z = np.asarray(mbs.GetSensorStoredData(tip))[:, 3]
    return dict(wall=wall, steps=it.currentStepIndex - 1, planned=int(n), force_per_step=body.times.n_force / n,
                jac_per_step=body.times.n_jacobian / n, newton_per_step=it.newtonStepsCount / n, z=z)


def jacobian_drift(case, start_step, ages) -> dict:
    """Spectral radius of I - J(t0)^-1 J(t0 + m h) for each age m (see the module docstring)."""
    states, keep = {}, {start_step + m for m in (0, *ages)}

    def on_step(mbs, body):
        ltg = np.asarray(mbs.systemData.GetObjectLTGODE2(body.object_number))

        def post(mbs, t):
            k = int(round(t / 1e-3))
            if k in keep:
                states[k] = body.full_displacement(np.asarray(mbs.systemData.GetODE2Coordinates())[ltg])
            return True
        return post
    mbs, body, _, s, root = CASES[case]((start_step + max(ages)) * 1e-3)
    mbs.SetPostStepUserFunction(on_step(mbs, body))
    solve_dynamic(mbs, s)
    solver = mbs.sys["dynamicSolver"]
    cM = (1 - solver.alphaM) / (1 - solver.alphaF)
    bh2 = solver.newmarkBeta * 1e-6
    fixed = np.concatenate([np.arange(body.mesh.n_coordinates)[body.mesh.node_coordinates(k)] for k in root])
    free = np.setdiff1d(np.arange(body.mesh.n_coordinates), fixed)
    M = body.mass_matrix[free][:, free]

    def J(u):
        return (cM * M + bh2 * body.kernels.tangent_stiffness(u=u)[free][:, free]).tocsc()
    Ja = spla.splu(J(states[start_step]))
    out = {}
    rng = np.random.default_rng(0)
    for m in ages:
        Jb = J(states[start_step + m])
        x = rng.standard_normal(len(free))
        rho = 0.0
        for _ in range(150):                                 # power iteration on x - Ja^-1 Jb x
            y = x - Ja.solve(Jb @ x)
            rho, x = np.linalg.norm(y) / np.linalg.norm(x), y / np.linalg.norm(y)
        out[m] = rho
    return out


def machine() -> str:
    from kernels import machine_details
    return machine_details()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cantilever-time", type=float, default=0.5, help="simulated time of the cantilever [s]")
    ap.add_argument("--blade-time", type=float, default=0.2, help="simulated time of the blade [s]")
    ap.add_argument("--policies", nargs="*", default=None, help="subset of the policy names (default: all)")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    machine_text = machine()
    load = [__import__("os").getloadavg()[0]]
    rows, drift = {}, {}
    for case, T in (("cantilever", a.cantilever_time), ("blade", a.blade_time)):
        ref = run(case, T, REFERENCE)
        rows[case] = {"reference: jacobian every step, relative 1e-10": dict(ref, error=0.0)}
        zr, span = ref["z"], np.ptp(ref["z"])
        for name, options in POLICIES.items():
            if a.policies and name not in a.policies:
                continue
            r = run(case, T, options)
            r["error"] = float(np.abs(r["z"] - zr).max() / span) if len(r["z"]) == len(zr) else float("nan")
            rows[case][name] = r
            print(f"{case:10s} {name:48s} force/step {r['force_per_step']:5.2f} jac/step {r['jac_per_step']:.3f} "
                  f"error {r['error']:.1e} steps {r['steps']} wall {r['wall']:.2f} s", flush=True)
        drift[case] = jacobian_drift(case, 50 if case == "cantilever" else 100, (1, 2, 5, 10, 20))
        print(case, "jacobian drift", {m: round(v, 3) for m, v in drift[case].items()}, flush=True)
    load.append(__import__("os").getloadavg()[0])
    lines = ["## Newton on stiff thin shells (`python benchmarks/thin_plate.py`)", "",
             f"Machine: {machine_text}; exudyn {exu.__version__}. Load average (1 min) {load[0]:.1f} at the start, "
             f"{load[1]:.1f} at the end (shared machine: compare wall times within a table only).", "",
             f"Steel cantilever 0.5 x 0.2 x 0.002 m (FNMC 128 triangles, PlaneStressCorrectedSVK, clamped edge, gravity, "
             f"rho_inf 0.8, {a.cantilever_time} s) and the clamped spinning blade of models/spinning_blade.py (FNMC 80 "
             f"triangles, hub ramped to 30 rad/s in 0.05 s, rho_inf 0.9, {a.blade_time} s); h = 1e-3 s, compiled "
             "kernels. Error: max |z_tip - z_tip,ref| / range(z_tip,ref) over the run; steps: steps taken of the "
             "planned ones (more: Newton failed and Exudyn reduced the step).", ""]
    for case in rows:
        lines += [f"**{case}**", "", "| Newton settings | force calls / step | jacobians / step | Newton iterations / step "
                  "| tip error / range | steps | wall [s] |", "|---|---|---|---|---|---|---|"]
        for name, r in rows[case].items():
            lines.append(f"| {name} | {r['force_per_step']:.2f} | {r['jac_per_step']:.3f} | {r['newton_per_step']:.2f} | "
                         f"{r['error']:.1e} | {r['steps']}/{r['planned']} | {r['wall']:.2f} |")
        lines.append("")
    lines += ["Jacobian drift: spectral radius of I - J(t0)^-1 J(t0 + m h) (modified Newton's error factor per "
              "iteration in its worst direction with a jacobian m steps old; cantilever t0 = 0.05 s, blade "
              "t0 = 0.1 s):", "", "| case | " + " | ".join(f"m = {m}" for m in drift["cantilever"]) + " |",
              "|---|" + "---|" * len(drift["cantilever"])]
    lines += [f"| {case} | " + " | ".join(f"{v:.3g}" for v in d.values()) + " |" for case, d in drift.items()]
    dc, db = drift["cantilever"], drift["blade"]
    now, before = (rows["blade"][k] for k in list(POLICIES)[:2])
    lines += ["", "Reading: the targets of issue 11 (<= 3 force calls and <= 0.05 jacobians per step at unchanged "
              "accuracy) are not reachable together with Exudyn's Newton on these shells. A step needs one force call "
              "for its first residual and one per iteration, so <= 3 calls means <= 2 iterations, and a jacobian more "
              "than a step or two old does not contract that fast: the stale jacobian's worst-direction error factor "
              f"is {dc[1]:.2g} after one step and {dc[20]:.2g} after 20 on the cantilever, {db[1]:.2g} after one step "
              "on the 30 rad/s blade (the membrane, shear and thickness stiffness, (L/h)^2 ~ 1e4 times the bending "
              "stiffness, turns with the plate). Only fresh jacobians give 2 iterations (full Newton: 2 jacobians per "
              "step), and a jacobian (tangent + Exudyn's sparse LU) costs some 15 iterations. Loosening the test "
              "saves iterations but moves the blade's answer first. What pays is renewing a jacobian as soon as it "
              "contracts by less than 4x (Exudyn's modifiedNewtonContractivity 0.25 instead of 0.5): on the blade it "
              "avoids Exudyn's restarts of diverging steps "
              f"({before['force_per_step']:.2f} -> {now['force_per_step']:.2f} force calls and "
              f"{before['jac_per_step']:.2f} -> {now['jac_per_step']:.2f} jacobians per step, wall "
              f"{before['wall']:.1f} -> {now['wall']:.1f} s), elsewhere it costs about nothing; "
              "multibody.solve.default_settings uses it (``renew_jacobian_at=0.5`` restores Exudyn's)."]
    text = "\n".join(lines)
    if not a.no_write:
        write_section("thin_plate", text)
    print(text)
    return rows, drift


if __name__ == "__main__":
    main()
