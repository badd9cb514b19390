"""The same measurements on two commits, in one run, interleaved: did a change cost speed?

For each round, every tree (a git worktree of ``--base`` in a temporary folder, and this checkout)
runs in its own fresh process with its package first on PYTHONPATH:

* kernels: compiled elastic force and force + tangent per call on the Sec. 9.3 plate (1 x 1 x 0.1 m,
  symmetric macro-elements, ``--nm``), every element of ELEMENTS and FNMC-AS, a bent state; the
  minimum over ``--repeat`` calls after a warm-up (first call and compile not counted);
* the main job: ``models/flexible_pendulum.py`` (README's first command) for ``--end-time`` s,
  wall time of its run in the process after imports (``time`` of the whole subprocess minus its
  import time is not stable enough; the model's own ``meta.wall_time`` is used where it has one).

Rounds alternate base / head so that a load change on a shared machine hits both; the table gives
each tree's best round and head / base. Writes the "compare_commits" section of
benchmarks/RESULTS.md (``--no-write``: print only).

    python benchmarks/compare_commits.py --base e8d201d [--rounds 3] [--nm 8] [--end-time 0.3]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

KERNEL_CHILD = r"""
import json, sys, time
import numpy as np
from exudyn_ancf_tri import ELEMENTS, MeshKernels, SaintVenantKirchhoff, plate
out = {}
law = SaintVenantKirchhoff(2.1e6, 0.27, 7860)
for name in sorted(ELEMENTS) + ["FNMC-AS"]:
    mesh = plate(name, 1.0, 1.0, 0.1, nm=__NM__)
    k = MeshKernels(mesh, law)
    u = np.zeros_like(mesh.q0)
    u[2::3] = 0.05 * np.sin(3.0 * mesh.q0[0::3]) * np.cos(2.0 * mesh.q0[1::3])   # smooth bending, z
    k.elastic_force(u=u); k.force_and_tangent(u=u)                                # warm-up, compile
    tf, tk = [], []
    for _ in range(__REPEAT__):
        t = time.perf_counter(); k.elastic_force(u=u); tf.append(time.perf_counter() - t)
        t = time.perf_counter(); k.force_and_tangent(u=u); tk.append(time.perf_counter() - t)
    out[name] = {"elements": mesh.n_elements, "force_ms": 1e3 * min(tf), "tangent_ms": 1e3 * min(tk)}
print("RESULT" + json.dumps(out))
"""


def run_child(tree: Path, code: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               NUMBA_CACHE_DIR=str(Path(tempfile.gettempdir()) / f"numba-cache-{tree.name}"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tree, env=env, check=True)
    line = [l for l in out.stdout.splitlines() if l.startswith("RESULT")][-1]
    return json.loads(line[len("RESULT"):])


def main_job(tree: Path, end_time: float) -> float:
    """Wall time [s] of the main job's run, imports excluded (measured inside the process)."""
    code = (f"import sys, time, runpy\nsys.argv = ['flexible_pendulum.py', '--end-time', '{end_time}', "
            f"'--out', {str(Path(tempfile.gettempdir()) / ('fp-' + tree.name + '.json'))!r}]\n"
            "import exudyn, numpy, exudyn_ancf_tri\n"
            "try:\n    import exudyn_ancf_tri.multibody\nexcept ImportError:\n    import exudyn_ancf_tri.exudyn_bridge\n"
            "t = time.perf_counter()\nrunpy.run_path('models/flexible_pendulum.py', run_name='__main__')\n"
            "print('RESULT' + str(time.perf_counter() - t))\n")
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(Path(tempfile.gettempdir()) / f"numba-cache-{tree.name}"),
               MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tree, env=env)
    if out.returncode:
        raise RuntimeError(f"main job in {tree} failed:\n{out.stderr[-2000:]}")
    return float([l for l in out.stdout.splitlines() if l.startswith("RESULT")][-1][len("RESULT"):])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", required=True, help="the commit to compare against (e.g. e8d201d)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=20, help="kernel calls per measurement")
    ap.add_argument("--nm", type=int, default=8, help="macro-elements per side of the kernels' plate")
    ap.add_argument("--end-time", type=float, default=0.3, help="simulated time of the main job [s]")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    base = subprocess.run(["git", "rev-parse", "--short", a.base], capture_output=True, text=True, cwd=REPO,
                          check=True).stdout.strip()
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=REPO,
                          check=True).stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / f"base-{base}"
        subprocess.run(["git", "worktree", "add", "--detach", str(wt), base], cwd=REPO, check=True,
                       capture_output=True)
        try:
            trees = {"base": wt, "head": REPO}
            code = KERNEL_CHILD.replace("__NM__", str(a.nm)).replace("__REPEAT__", str(a.repeat))
            kern = {k: [] for k in trees}
            job = {k: [] for k in trees}
            for r in range(a.rounds):
                for label in (("base", "head") if r % 2 == 0 else ("head", "base")):
                    t0 = time.perf_counter()
                    kern[label].append(run_child(trees[label], code))
                    job[label].append(main_job(trees[label], a.end_time))
                    print(f"round {r + 1}/{a.rounds} {label}: kernels + main job {time.perf_counter() - t0:.1f} s, "
                          f"main job {job[label][-1]:.2f} s", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(wt)], cwd=REPO, capture_output=True)
    best = {lab: {name: {q: min(run[name][q] for run in kern[lab]) for q in ("force_ms", "tangent_ms")}
                  for name in kern[lab][0]} for lab in kern}
    from _results import machine, write_section
    rows = ["| element | elements | force base / head [ms] | ratio | tangent base / head [ms] | ratio |",
            "|---|---|---|---|---|---|"]
    for name in best["head"]:
        b, h = best["base"][name], best["head"][name]
        rows.append(f"| {name} | {kern['head'][0][name]['elements']} | {b['force_ms']:.3f} / {h['force_ms']:.3f} | "
                    f"{h['force_ms'] / b['force_ms']:.2f} | {b['tangent_ms']:.3f} / {h['tangent_ms']:.3f} | "
                    f"{h['tangent_ms'] / b['tangent_ms']:.2f} |")
    jb, jh = min(job["base"]), min(job["head"])
    body = "\n".join([
        f"## Two commits, one run: base {base} against head {head}", "",
        f"Machine: {machine()}. `python benchmarks/compare_commits.py --base {a.base} --rounds {a.rounds} "
        f"--nm {a.nm} --end-time {a.end_time}`: {a.rounds} rounds alternating the trees, each in fresh processes "
        f"(kernels on one thread, min of {a.repeat} calls after a warm-up); best round per tree, ratio = head / base.",
        "", *rows, "",
        f"Main job (`models/flexible_pendulum.py --end-time {a.end_time}`, imports excluded): base {jb:.2f} s, "
        f"head {jh:.2f} s, ratio {jh / jb:.2f} (all rounds: base {', '.join(f'{x:.2f}' for x in job['base'])}; "
        f"head {', '.join(f'{x:.2f}' for x in job['head'])})."])
    print(body)
    if not a.no_write:
        write_section("compare_commits", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
