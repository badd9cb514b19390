"""The small-mesh thread rule of the compiled kernels (compiled.SERIAL_BELOW), measured in situ.

Between two of Exudyn's force callbacks numba's idle OpenMP threads sleep (OMP_WAIT_POLICY=PASSIVE,
exudyn_ancf_tri/kernels/compiled.py), so a pass on two threads pays for waking one. This runs the Sec. 9.3
pendulum (FNMC, symmetric N_m x N_m, default_settings, h = 1e-3 s) in a fresh process per case with
the rule off (every pass on numba's threads) and forced on (every pass on one thread), alternating,
and reports the force callback's time per call. Writes the "small_mesh_threads" section of
benchmarks/RESULTS.md.

    python benchmarks/small_mesh_threads.py [--nm 4 6 8] [--end-time 0.3] [--repeat 2] [--no-write]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

try:
    from _results import machine, write_section
except ImportError:
    from benchmarks._results import machine, write_section

ROOT = Path(__file__).resolve().parents[1]
CHILD = """
import json, sys, time
sys.path.insert(0, {root!r})
from exudyn_ancf_tri.kernels import compiled
compiled.SERIAL_BELOW = {serial_below}
from models import common
from models.flexible_pendulum import build
args = common.parser("x").parse_args(["--nm", "{nm}", "--end-time", "{T}"])
run = build(args)
t0 = time.perf_counter(); common.simulate(run, args); wall = time.perf_counter() - t0
tm = run.body.times
import numba
print(json.dumps(dict(wall=wall, force=tm.force, calls=tm.n_force, threads=numba.config.NUMBA_NUM_THREADS)))
"""


def one(nm: int, T: float, rule: str) -> dict:
    code = CHILD.format(root=str(ROOT), serial_below=0 if rule == "off" else 10**9, nm=nm, T=T)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    r.update(nm=nm, elements=8 * nm * nm, rule=rule, us_per_call=1e6 * r["force"] / r["calls"])
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 6, 8])
    ap.add_argument("--end-time", type=float, default=0.3)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    from exudyn_ancf_tri.kernels import compiled
    load0 = os.getloadavg()
    best = {}
    for nm in a.nm:
        for r in range(a.repeat):
            for rule in (("off", "on") if r % 2 == 0 else ("on", "off")):
                res = one(nm, a.end_time, rule)
                key = (nm, rule)
                if key not in best or res["us_per_call"] < best[key]["us_per_call"]:
                    best[key] = res
                print(f"nm {nm} ({res['elements']} tri) rule {rule:3s}: {res['us_per_call']:.0f} us per force call, "
                      f"solve {res['wall']:.2f} s", flush=True)
    load1 = os.getloadavg()
    threads = next(iter(best.values()))["threads"]
    lines = ["## Small meshes on one thread (`python benchmarks/small_mesh_threads.py`)", "",
             f"Machine: {machine()}. Load average (1 min) {load0[0]:.1f} at the start, {load1[0]:.1f} at the end "
             f"(shared). Sec. 9.3 pendulum, FNMC, {a.end_time} s at h = 1e-3 s, default_settings, a fresh process "
             f"per case, rule off / on alternating, best of {a.repeat}; numba {threads} threads, "
             "OMP_WAIT_POLICY=PASSIVE. Force callback time per call (Exudyn's q list in, our kernel, gravity, "
             f"the finite check). The rule in the package: one thread below {compiled.SERIAL_BELOW} elements x "
             "quadrature points (FNMC: 24 points per triangle).", "",
             "| N_m | triangles | elements x points | all threads [us/call] | one thread [us/call] | one / all |",
             "|---|---|---|---|---|---|"]
    for nm in a.nm:
        off, on = best[(nm, "off")], best[(nm, "on")]
        lines.append(f"| {nm} | {off['elements']} | {24 * off['elements']} | {off['us_per_call']:.0f} | "
                     f"{on['us_per_call']:.0f} | {on['us_per_call'] / off['us_per_call']:.2f} |")
    if not a.no_write:
        write_section("small_mesh_threads", "\n".join(lines))


if __name__ == "__main__":
    main()
