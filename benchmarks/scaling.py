"""Scaling and profile of one Exudyn step: FNMC, Sec. 9.3 pendulum, 128 ... 4608 triangles.

Each mesh (N_m = 4, 8, 12, 16, 24) runs in its own process per configuration for
--end-time (default 0.05 s, h = 1e-3 s, GeneralizedAlpha rho_inf 0.9, modified Newton,
EigenSparse), so that its peak memory (max RSS) is its own. Configurations, in one run:

- ``numpy``: the state of issue 11 (numpy kernels, ``EXUDYN_ANCF_TRI_BACKEND=numpy``,
  ``default_settings`` with Exudyn's Newton residual test, relative 1e-8 / absolute 1e-10,
  pinned): the "today" the goal is measured against;
- ``compiled``: the compiled kernels (the default backend), the same settings;
- ``tuned``: the compiled kernels and Exudyn settings that cut its solve (see below):
  Newton relative tolerance ``--tuned-reltol`` (default 1e-4) and
  ``linearSolver.reuseAnalyzedPattern = True``.

Why the solve costs what it costs (Exudyn 1.13.6 source, main/src/Solver/CSolverBase.cpp
``Newton``, CSolverImplicitSecondOrder.cpp, Linalg/LinearSolver.cpp): a Newton iteration is
one ``Solve`` (triangular solves with Eigen's SparseLU factors, COLAMD ordering) and one
residual (our force callback plus M * a over the constant mass matrix's triplets); the system
matrix is assembled from triplets (M added), pattern-analysed and factorized only when the
jacobian is updated (modified Newton: rarely), and once more for the initial accelerations.
At 42 636 coordinates the factors hold about 46 million nonzeros (scipy's SuperLU with
COLAMD on the same matrix: 46.5 million, 19 times nnz of the matrix), read once per
Newton iteration: that memory traffic is the ~50 ms. It is fixed by the fill, not by
re-analysis, ordering settings (none are exposed) or the mass term, so the lever is the
number of Newton iterations per step.

Reported per step: wall time (whole SolveDynamic / steps, and the median step from a
pre-step timestamp, i.e. without the one-time initial factorization), our force and
jacobian callbacks, Exudyn's own CPU-time split (``settings.show.computationTime``:
factorization, Newton increment = sparse solve, ODE2 right-hand side = our force callback
plus M * a and Exudyn's handling, jacobian), Newton iterations, peak RSS, and z_B(T) against
the ``numpy`` configuration's. Writes the "scaling" section of benchmarks/RESULTS.md and
benchmarks/scaling.png.

    python benchmarks/scaling.py [--nm 4 8 12 16 24] [--end-time 0.05] [--quick] [--report-only]

``--quick``: N_m = 4 and 8, 0.02 s, no RESULTS.md (under a minute).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np

CONFIGS = ("numpy", "compiled", "tuned")
TIMERS = ("total", "factorization", "newtonIncrement", "ODE2RHS", "totalJacobian", "massMatrix")


def one_case(nm: int, end_time: float, config: str, reltol: float) -> dict:
    """Run in a child process (the backend is read from the environment at import)."""
    import exudyn as exu
    from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    sB = body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    kern = body.kernels
    u0 = np.zeros(mesh.n_coordinates)
    t1 = time.perf_counter()
    kern.elastic_force(u=u0)                          # first call: numba's cache load (compiled)
    first_call = time.perf_counter() - t1
    from peer_thinplate import exudyn_newton
    # Exudyn's residual test pinned (default_settings' Newton policy may change): 1e-8 / 1e-10
    s = exudyn_newton(default_settings(end_time, 1e-3, spectral_radius=0.9), reltol if config == "tuned" else 1e-8)
    s.show.computationTime = True
    if config == "tuned":
        s.linearSolver.reuseAnalyzedPattern = True
    stamps = []

    def pre_step(mbs, t):
        stamps.append(time.perf_counter())
        return True
    mbs.SetPreStepUserFunction(pre_step)
    t0 = time.perf_counter()
    solve_dynamic(mbs, s)
    wall = time.perf_counter() - t0
    stamps.append(time.perf_counter())
    solver = mbs.sys["dynamicSolver"]
    q = list(u0)
    t1 = time.perf_counter()
    for _ in range(20):
        np.asarray(q)
    convert = (time.perf_counter() - t1) / 20
    qq = mesh.q0.copy()
    t2 = time.perf_counter()
    for _ in range(5):
        kern.elastic_force(qq)
    kernel = (time.perf_counter() - t2) / 5
    steps = s.timeIntegration.numberOfSteps
    return dict(nm=nm, config=config, elements=mesh.n_elements, coordinates=mesh.n_coordinates, steps=steps,
                wall=wall, per_step_ms=1e3 * wall / steps, median_step_ms=1e3 * float(np.median(np.diff(stamps))),
                first_step_ms=1e3 * (stamps[1] - t0), force=body.times.force, n_force=body.times.n_force,
                jacobian=body.times.jacobian, n_jacobian=body.times.n_jacobian, convert_ms=1e3 * convert,
                kernel_ms=1e3 * kernel, first_call=first_call, backend=kern.backend,
                compiled=bool(kern._use_compiled()), newton_iterations=int(solver.it.newtonStepsCount),
                jacobians=int(solver.it.newtonJacobiCount),
                timers={k: float(getattr(solver.timer, k)) for k in TIMERS},
                relTol=s.timeIntegration.newton.relativeTolerance,
                reuseAnalyzedPattern=bool(s.linearSolver.reuseAnalyzedPattern),
                zB=float(mbs.GetSensorStoredData(sB)[-1, 3]), load=os.getloadavg()[0],
                max_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)


def run_child(nm, end_time, config, reltol) -> dict:
    env = dict(os.environ)
    env["EXUDYN_ANCF_TRI_BACKEND"] = "numpy" if config == "numpy" else "auto"
    p = subprocess.run([sys.executable, __file__, "--case", str(nm), "--config", config, "--end-time", str(end_time),
                        "--tuned-reltol", str(reltol)], capture_output=True, text=True, env=env)
    if p.returncode:
        raise RuntimeError(f"N_m = {nm} {config} failed:\n{p.stderr[-3000:]}")
    return json.loads(p.stdout.split("RESULT ", 1)[1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 8, 12, 16, 24])
    ap.add_argument("--end-time", type=float, default=0.05)
    ap.add_argument("--tuned-reltol", type=float, default=1e-4, help="Newton relative tolerance of 'tuned'")
    ap.add_argument("--repeat", type=int, default=2, help="rounds per mesh (the fastest run of each configuration counts)")
    ap.add_argument("--quick", action="store_true", help="N_m = 4, 8 for 0.02 s, no RESULTS.md")
    ap.add_argument("--case", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--config", default="compiled", help=argparse.SUPPRESS)
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--report-only", action="store_true", help="rewrite the section from benchmarks/scaling.json")
    a = ap.parse_args(argv)
    if a.case is not None:
        print("RESULT " + json.dumps(one_case(a.case, a.end_time, a.config, a.tuned_reltol)))
        return None
    if a.quick:
        a.nm, a.end_time, a.no_write, a.repeat = [4, 8], 0.02, True, 1
    from exudyn_ancf_tri.results.files import read_json, write_json
    if a.report_only:
        return report(read_json(ROOT / "benchmarks" / "scaling.json"), write=True)
    from kernels import machine_details        # benchmarks/kernels.py: CPU model, clock, vector extensions
    from time_to_accuracy import code_state
    load = [os.getloadavg()[0]]
    best = {}
    for nm in a.nm:                             # configurations interleaved per mesh, --repeat rounds
        for round_ in range(a.repeat):
            for config in (CONFIGS if round_ % 2 == 0 else CONFIGS[::-1]):
                r = run_child(nm, a.end_time, config, a.tuned_reltol)
                old = best.get((nm, config))
                r["runs_ms"] = (old["runs_ms"] if old else []) + [r["per_step_ms"]]
                r["loads"] = (old["loads"] if old else []) + [r["load"]]
                if old is None or r["per_step_ms"] < old["per_step_ms"]:
                    best[(nm, config)] = r                # the fastest run counts (shared machine)
                else:
                    old["runs_ms"], old["loads"] = r["runs_ms"], r["loads"]
                tm = r["timers"]
                print(f"{r['elements']:5d} el {r['coordinates']:6d} {config:8s}: {r['per_step_ms']:7.1f} ms/step "
                      f"(median {r['median_step_ms']:6.1f}), force {1e3 * r['force'] / r['steps']:6.1f} ms/step "
                      f"({r['n_force'] / r['steps']:.1f} calls), it/step {r['newton_iterations'] / r['steps']:.2f}, "
                      f"solve {1e3 * tm['newtonIncrement'] / r['steps']:.1f}, fact {1e3 * tm['factorization'] / r['steps']:.1f} "
                      f"ms/step, RSS {r['max_rss_mb']:.0f} MB, z_B {r['zB']:.8f}, load {r['load']:.1f}", flush=True)
    rows = [best[(nm, c)] for nm in a.nm for c in CONFIGS]
    load.append(os.getloadavg()[0])
    data = dict(rows=rows, load=load, end_time=a.end_time, tuned_reltol=a.tuned_reltol, machine=machine_details(),
                code=code_state(), nm=a.nm, repeat=a.repeat)
    if not a.no_write:
        write_json(ROOT / "benchmarks" / "scaling.json", data, indent=1)
    return report(data, write=not a.no_write)


def dz(d: float) -> str:
    """A z_B difference; the JSON keeps 12 significant digits of z_B."""
    return "< 1e-12" if abs(d) < 1e-12 else f"{d:.1e}"


def report(data: dict, write: bool = True) -> list:
    """Table, figure and RESULTS.md section from the measured rows."""
    from _results import write_section
    rows, load = data["rows"], data["load"]
    a = argparse.Namespace(end_time=data["end_time"], tuned_reltol=data["tuned_reltol"], nm=data["nm"], no_write=not write)
    by = {(r["nm"], r["config"]): r for r in rows}
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    slopes = {}
    for config, style in zip(CONFIGS, ("o-", "s-", "^-")):
        rr = [r for r in rows if r["config"] == config]
        n = np.array([r["elements"] for r in rr], float)
        t = np.array([r["per_step_ms"] for r in rr])
        slopes[config] = float(np.polyfit(np.log(n), np.log(t), 1)[0]) if len(n) > 1 else float("nan")
        ax.loglog(n, t, style, label=f"{config}: wall per step")
        ax.loglog(n, [1e3 * r["timers"]["newtonIncrement"] / r["steps"] for r in rr], style[0] + ":",
                  label=f"{config}: Exudyn's solve per step")
    ax.set(xlabel="triangles", ylabel="ms", title="FNMC, Sec. 9.3 pendulum, h = 1e-3 s")
    ax.legend(fontsize=7)
    fig.tight_layout()
    if not a.no_write:
        fig.savefig(ROOT / "benchmarks" / "scaling.png", dpi=110)
    big = max(a.nm)
    b0, b1, b2 = by[(big, "numpy")], by[(big, "compiled")], by[(big, "tuned")]
    loads = [r["load"] for r in rows]
    lines = ["## Scaling and step profile (`python benchmarks/scaling.py`)", "",
             f"Machine: {data['machine']}; code: {data['code']}. Load average (1 min) {load[0]:.1f} at the start, {load[1]:.1f} at the "
             f"end, {min(loads):.1f} ... {max(loads):.1f} after the cases (shared machine: the three configurations "
             f"ran interleaved, mesh by mesh, {data.get('repeat', 1)} rounds in alternating order; the fastest run of each "
             "counts, all runs' ms per step in the last column). FNMC, Sec. 9.3 pendulum, "
             f"{a.end_time} s at h = 1e-3 s per case, each in its own process (peak memory = its max RSS); "
             "GeneralizedAlpha rho_inf 0.9, modified Newton, EigenSparse, spherical joints at A1, A2. "
             "Configurations: **numpy** = issue 11's state (numpy kernels, `default_settings`); **compiled** = "
             "compiled kernels, `default_settings`; **tuned** = compiled kernels, Newton `relativeTolerance` "
             f"{a.tuned_reltol:g} (default {b0['relTol']:g}) and `linearSolver.reuseAnalyzedPattern = True`. "
             "Exudyn's timers in ms per step: solve = `newtonIncrement` (sparse triangular solves), "
             "factorization (incl. pattern analysis), RHS = `ODE2RHS` (our force callback, M * a, Exudyn's handling).",
             "",
             f"**{b0['elements']} triangles ({b0['coordinates']} coordinates): {b0['per_step_ms']:.0f} ms per step "
             f"(numpy) -> {b1['per_step_ms']:.0f} (compiled) -> {b2['per_step_ms']:.0f} (tuned), "
             f"{b0['per_step_ms'] / b2['per_step_ms']:.1f}x less"
             f" ({'meets' if b2['per_step_ms'] <= b0['per_step_ms'] / 4 else 'misses'} the goal of 1/4); median "
             f"step {b0['median_step_ms']:.0f} -> {b1['median_step_ms']:.0f} -> {b2['median_step_ms']:.0f} ms "
             f"({b0['median_step_ms'] / b2['median_step_ms']:.1f}x). z_B({a.end_time} s) tuned - numpy: "
             f"{dz(b2['zB'] - b0['zB'])} m; over the whole 1 s pendulum the tuned tolerance leaves the error "
             "against the reference unchanged to 3 digits (time_to_accuracy section, its relTol 1e-4 table).**", "",
             "| triangles | coordinates | config | ms per step (median step) | Newton it./step | force callback ms/step "
             "(calls/step) | jacobian ms/step (calls) | Exudyn: solve / factorization / RHS / jacobian ms/step | "
             "solve ms per iteration | force kernel ms/call | peak RSS MB (kB/triangle) | z_B(T) - numpy's m | runs ms/step |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        tm, st = r["timers"], r["steps"]
        ref = by[(r["nm"], "numpy")]["zB"]
        lines.append(f"| {r['elements']} | {r['coordinates']} | {r['config']} | {r['per_step_ms']:.1f} "
                     f"({r['median_step_ms']:.1f}) | {r['newton_iterations'] / st:.2f} | "
                     f"{1e3 * r['force'] / st:.1f} ({r['n_force'] / st:.1f}) | {1e3 * r['jacobian'] / st:.1f} "
                     f"({r['n_jacobian']}) | {1e3 * tm['newtonIncrement'] / st:.1f} / {1e3 * tm['factorization'] / st:.1f} / "
                     f"{1e3 * tm['ODE2RHS'] / st:.1f} / {1e3 * tm['totalJacobian'] / st:.1f} | "
                     f"{1e3 * tm['newtonIncrement'] / max(r['newton_iterations'], 1):.1f} | {r['kernel_ms']:.1f} | "
                     f"{r['max_rss_mb']:.0f} ({1024 * r['max_rss_mb'] / r['elements']:.0f}) | {dz(r['zB'] - ref)} | "
                     + ", ".join(f"{x:.0f}" for x in r.get("runs_ms", [r["per_step_ms"]])) + " |")
    s0, s2 = by[(min(a.nm), "numpy")], by[(min(a.nm), "compiled")]
    lines += ["", f"At {b2['elements']} triangles one jacobian update costs {b2['timers']['factorization'] / max(b2['jacobians'], 1):.1f} s "
              f"of factorization ({b2['jacobians']} in this run; one more, for the initial accelerations, is outside "
              f"the timers), i.e. {1e3 * b2['timers']['factorization'] / b2['steps']:.0f} of tuned's {b2['per_step_ms']:.0f} ms "
              f"per step over {int(b2['steps'])} steps; the median step ({b2['median_step_ms']:.0f} ms) is the cost once that "
              f"is paid. Peak RSS per triangle at {b0['elements']}: numpy {1024 * b0['max_rss_mb'] / b0['elements']:.0f} kB, "
              f"compiled {1024 * b1['max_rss_mb'] / b1['elements']:.0f} kB: the compiled path (numba/LLVM runtime and its "
              f"plan) adds {b1['max_rss_mb'] - b0['max_rss_mb']:.0f} MB per process here and "
              f"{s2['max_rss_mb'] - s0['max_rss_mb']:.0f} MB already at {s0['elements']} triangles, i.e. mostly a fixed "
              "cost; the Exudyn settings of 'tuned' add nothing."]
    lines += ["", "Wall time per step grows as " + ", ".join(f"n^{s:.2f} ({c})" for c, s in slopes.items())
              + f" over {rows[0]['elements']} ... {b0['elements']} triangles.", "",
              "What a Newton iteration costs in Exudyn 1.13.6 (its source: `CSolverBase::Newton`, "
              "`CSolverImplicitSecondOrderTimeInt::ComputeNewtonJacobian` / `ComputeNewtonResidual`, "
              "`GeneralMatrixEigenSparse::FactorizeNew` / `Solve`): one `Solve` with Eigen's SparseLU factors "
              "(COLAMD ordering, fixed in the build) and one residual; the system matrix is rebuilt from triplets "
              "(our jacobian plus the constant mass matrix, `AddSubmatrix`), pattern-analysed (skipped with "
              "`reuseAnalyzedPattern` when nnz is unchanged) and factorized only at a jacobian update, and once "
              "more for the initial accelerations (outside the timers, in the first step's wall time). The mass "
              "matrix is built once (`reuseConstantMassMatrix`) and multiplied with the accelerations in every "
              "residual, over its triplets. The solve's cost per iteration is the memory traffic over the LU "
              "factors (SuperLU with COLAMD on the same matrix at 42 636 coordinates: 46.5 million nonzeros, 19x "
              "the matrix, 71 ms a solve); EigenSparseSymmetric (an LDL^T with half the factor) raises "
              "'not available' in this build. So the lever is fewer Newton iterations per step: the tolerance "
              "(accuracy in the last column and in the time_to_accuracy section) and the reuse of the pattern "
              "at jacobian updates.",
              "", "![scaling](scaling.png)"]
    if not a.no_write:
        write_section("scaling", "\n".join(lines))
    print("\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
