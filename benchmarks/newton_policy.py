"""Newton settings on the Sec. 9.3 pendulum: force calls, jacobians, accuracy and wall time.

FNMC N_m = 4 (128 triangles), 1 s at h = 1e-3 s, GeneralizedAlpha rho_inf 0.9, EigenSparse,
compiled kernels, one position sensor (B). Each policy is a set of Exudyn Newton settings on top
of ``exudyn_ancf_tri.default_settings`` (modified Newton, Exudyn's residual test at 1e-8); error:
max |z_B - z_B,tight| / range(z_B,tight) against a tight run (a jacobian every step, relative
tolerance 1e-10). This is the evidence for the pendulum models' tolerance (models/common.py,
NEWTON_TOLERANCE); benchmarks/thin_plate.py holds the stiff shells, where no looser test is safe.
Writes the "newton" section of benchmarks/RESULTS.md.

    python benchmarks/newton_policy.py [--end-time 1.0]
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

from _results import write_section
from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic

TIGHT = {"modifiedNewtonJacUpdatePerStep": True, "relativeTolerance": 1e-10}
POLICIES = {
    "default_settings: residual test 1e-8, jacobian renewed below 4x contraction": {},
    "Exudyn's defaults (before): renewed below 2x": {"modifiedNewtonContractivity": 0.5},
    "relative 1e-6": {"relativeTolerance": 1e-6},
    "relative 1e-5 (models/common.py: the pendulum models)": {"relativeTolerance": 1e-5},
    "relative 1e-5, renewed below 2x": {"relativeTolerance": 1e-5, "modifiedNewtonContractivity": 0.5},
    "relative 3e-5": {"relativeTolerance": 3e-5},
    "relative 1e-4": {"relativeTolerance": 1e-4},
    "correction test (residualMode 1), RMS 1e-8 m": {"residualMode": 1, "weightTolerancePerCoordinate": True,
                                                     "relativeTolerance": 1e-8, "absoluteTolerance": 1e-8},
    "correction test (residualMode 1), RMS 1e-6 m": {"residualMode": 1, "weightTolerancePerCoordinate": True,
                                                     "relativeTolerance": 1e-6, "absoluteTolerance": 1e-6},
    "jacobian every step": {"modifiedNewtonJacUpdatePerStep": True},
    "full Newton": {"useModifiedNewton": False},
}


def run(options: dict, nm: int = 4, end_time: float = 1.0):
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    sB = body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    s = default_settings(end_time, 1e-3, spectral_radius=0.9)
    for k, v in options.items():
        setattr(s.timeIntegration.newton, k, v)
    t0 = time.perf_counter()
    solve_dynamic(mbs, s)
    n = s.timeIntegration.numberOfSteps
    it = mbs.sys["dynamicSolver"].it
    return dict(wall=time.perf_counter() - t0, force=body.times.n_force / n, jac=body.times.n_jacobian,
                steps=it.currentStepIndex - 1, zB=np.asarray(mbs.GetSensorStoredData(sB))[:, 3])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--end-time", type=float, default=1.0)
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    from kernels import machine_details
    machine = machine_details()
    ref = run(TIGHT, end_time=a.end_time)
    span = np.ptp(ref["zB"])
    rows = {}
    for name, opt in POLICIES.items():
        r = run(opt, end_time=a.end_time)
        r["error"] = float(np.abs(r["zB"] - ref["zB"]).max() / span) if len(r["zB"]) == len(ref["zB"]) else float("nan")
        rows[name] = r
        print(f"{name:60s} force/step {r['force']:.2f} jacobians {r['jac']} error {r['error']:.1e} wall {r['wall']:.2f}",
              flush=True)
    lines = ["## Newton settings on the pendulum (`python benchmarks/newton_policy.py`)", "",
             f"Machine: {machine}; exudyn {exu.__version__}. FNMC N_m = 4 (128 triangles), Sec. 9.3 pendulum, "
             f"{a.end_time} s at h = 1e-3 s, GA rho_inf 0.9, compiled kernels, sensor B only. Error: max |z_B - "
             "z_B,tight| / range against a jacobian every step at relative 1e-10 "
             f"({ref['force']:.2f} force calls per step).", "",
             "| Newton settings | force calls / step | jacobians | z_B error / range | steps | wall [s] |",
             "|---|---|---|---|---|---|"]
    lines += [f"| {k} | {r['force']:.2f} | {r['jac']} | {r['error']:.1e} | {r['steps']} | {r['wall']:.2f} |"
              for k, r in rows.items()]
    lines += ["", "On this soft, thick plate the stale jacobian still contracts by about 10x per iteration, so the "
              "tolerance decides the iteration count: relative 1e-5 keeps z_B to a few 1e-6 of its range with 40 % "
              "fewer force calls than 1e-8, and is what models/common.py uses for the pendulum models. It is not "
              "the library default: on the stiff shells of benchmarks/thin_plate.py it moves the answer by more "
              "than 1e-4, and the correction test (Exudyn's residualMode 1), which looks at displacements, lets the "
              "hub model of tests/test_connections.py drift by 1e-3, because a small correction from a stale "
              "jacobian is not a small residual."]
    text = "\n".join(lines)
    if not a.no_write:
        write_section("newton", text)
    print(text)


if __name__ == "__main__":
    main()
