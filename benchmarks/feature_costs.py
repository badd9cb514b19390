"""Per-step cost of each feature a model can switch on, compiled and numpy, in one run.

The model is issue 23's: a steel cantilever 0.5 x 0.2 x 0.002 m (E 2.1e11, nu 0.3, rho 7800),
PlaneStressCorrectedSVK, symmetric macro-elements (4 x 2 = 64 triangles, 16 x 4 = 512), the edge
x = 0 clamped (``fix_coordinates``), released flat under gravity, GeneralizedAlpha rho_inf 0.8,
h = 1e-3 s, ``default_settings``, one thread per process. Each feature changes one thing:

    none              FNMC as above
    Rayleigh          RayleighDamping(beta=1e-4)
    Kelvin-Voigt      KelvinVoigtDamping(1e-4)
    FNMC-AS (+ ...)   the assumed-strain variant, undamped / Rayleigh / Kelvin-Voigt
    SNQ-RM, SNQ       the Regge-membrane variant and its plain twin (+ Kelvin-Voigt)
    follower pressure add_pressure(body, lambda t: 200 t, follower=True) (vector and load stiffness)
    point load (t)    add_point_load at the tip with a time function
    4 stress sensors  add_strain_sensor(quantity="stress") at four points (+ one von Mises)
    hub clamp         the root clamped to a rigid hub on a revolute joint (add_clamp(to=hub))
                      instead of fixed coordinates

Start-up: a new process per backend and feature of STARTUP, its first one-step model against
the same model again in that process (the on-disk numba cache filled by the rows' run).

A row is one process per backend (``EXUDYN_ANCF_TRI_BACKEND=compiled`` / ``numpy``), a warm-up
run of the same model first (numba's compilation, Exudyn's first call), then a timed
``solve_dynamic`` of ``--steps`` steps: wall time per step, force and jacobian callbacks per
step. The ratio column is the row's time over the "none" row of the same element family
(FNMC or SNQ) and backend. Writes the "feature_costs" section of benchmarks/RESULTS.md.

    python benchmarks/feature_costs.py [--steps 50] [--repeat 3] [--sizes 64 512] [--backends compiled numpy]
                                       [--features ...] [--no-write]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

#: feature -> (element, damping, extras); extras: "pressure", "point", "line", "traction", "sensors",
#: "resultants", "hub"
FEATURES = {
    "none": ("FNMC", None, ()),
    "Rayleigh": ("FNMC", "rayleigh", ()),
    "Kelvin-Voigt": ("FNMC", "kv", ()),
    "FNMC-AS": ("FNMC-AS", None, ()),
    "FNMC-AS + Rayleigh": ("FNMC-AS", "rayleigh", ()),
    "FNMC-AS + Kelvin-Voigt": ("FNMC-AS", "kv", ()),
    "SNQ": ("SNQ", None, ()),
    "SNQ-RM": ("SNQ-RM", None, ()),
    "SNQ-RM + Kelvin-Voigt": ("SNQ-RM", "kv", ()),
    "TN1Q-AS": ("TN1Q-AS", None, ()),
    "TN1Q-AS + Kelvin-Voigt": ("TN1Q-AS", "kv", ()),
    "SNQ-AS": ("SNQ-AS", None, ()),
    "SNQ-AS + Kelvin-Voigt": ("SNQ-AS", "kv", ()),
    "SNQ-ST": ("SNQ-ST", None, ()),
    "SNQ-ST + Kelvin-Voigt": ("SNQ-ST", "kv", ()),
    "follower pressure": ("FNMC", None, ("pressure",)),
    "point load (t)": ("FNMC", None, ("point",)),
    "4 stress sensors": ("FNMC", None, ("sensors",)),
    "pressure + 4 sensors": ("FNMC", None, ("pressure", "sensors")),
    "resultants sensor": ("FNMC", None, ("resultants",)),
    "line load (t)": ("FNMC", None, ("line",)),
    "traction (t)": ("FNMC", None, ("traction",)),
    "hub clamp": ("FNMC", None, ("hub",)),
}
#: features whose start-up (first model of a new process) is measured
STARTUP = ("none", "FNMC-AS + Kelvin-Voigt", "pressure + 4 sensors")
SIZES = {64: (4, 2), 512: (16, 4)}                       # triangles -> symmetric macro-elements nm x ny
L, W, H = 0.5, 0.2, 0.002


def build(feature: str, triangles: int, steps: int, h: float = 1e-3):
    """(mbs, settings, body) of one row's model."""
    import exudyn as exu
    from exudyn_ancf_tri import (KelvinVoigtDamping, PlaneStressCorrectedSVK, RayleighDamping, add_clamp,
                                 add_line_load, add_plate, add_point_load, add_pressure, add_traction,
                                 clamped_coordinates,
                                 default_settings, nodes_on_segment, plate)
    element, damping, extras = FEATURES[feature]
    nm, ny = SIZES[triangles]
    mesh = plate(element, L, W, H, nm=nm, ny=ny, pattern="symmetric")
    mbs = exu.SystemContainer().AddSystem()
    law = {None: None, "rayleigh": RayleighDamping(beta=1e-4), "kv": KelvinVoigtDamping(1e-4)}[damping]
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(2.1e11, 0.3, 7800.0), gravity=[0, 0, -9.81],
                     damping=law, locking_warning=False)
    root = nodes_on_segment(mesh, (0, 0, 0), (0, W, 0))
    if "hub" in extras:
        from exudyn.itemInterface import ObjectGround
        from exudyn.utilities import InertiaCuboid
        hub = mbs.CreateRigidBody(inertia=InertiaCuboid(7800.0, [0.05, W, 0.02]), referencePosition=[-0.025, W / 2, 0])
        ground = mbs.AddObject(ObjectGround())
        mbs.CreateRevoluteJoint(itemNumbers=[ground, hub], position=[-0.05, W / 2, 0], axis=[0, 1, 0])
        add_clamp(body, root, to=hub)
    else:
        body.fix_coordinates(clamped_coordinates(mesh, root))
    if "pressure" in extras:
        add_pressure(body, lambda t: 200.0 * t, follower=True)
    if "point" in extras:
        add_point_load(body, [L, W / 2, 0], lambda t: [0.0, 0.0, -2.0 * t])
    if "line" in extras:
        add_line_load(body, [[L, 0.0, 0.0], [L, W, 0.0]], lambda t: [0.0, 0.0, -10.0 * t])
    if "traction" in extras:
        add_traction(body, lambda t: [0.0, 0.0, -100.0 * t])
    if "resultants" in extras:
        body.add_strain_sensor([0.2, 0.1, 0], quantity="resultants")
    if "sensors" in extras:
        for p in ([0.1, 0.05, 0], [0.2, 0.1, 0], [0.3, 0.15, 0]):
            body.add_strain_sensor(p, chi=1.0, quantity="stress")
        body.add_strain_sensor([0.05, 0.1, 0], chi=1.0, quantity="von_mises")
    body.add_position_sensor([L, 0.0, 0.0])
    mbs.Assemble()
    return mbs, default_settings(steps * h, h, spectral_radius=0.8), body


def worker(features, sizes, steps, repeat: int = 1) -> list[dict]:
    """Rows of this process's backend (set by the environment before the package is imported):
    each feature's timed run ``repeat`` times, features interleaved, the fastest run kept."""
    import numba
    numba.set_num_threads(1)
    from exudyn_ancf_tri import solve_dynamic
    best = {}
    for triangles in sizes:
        for feature in features:                                         # warm-up: compile, first calls
            mbs, settings, body = build(feature, triangles, 5)
            solve_dynamic(mbs, settings, progress=False)
        for _ in range(repeat):
            for feature in features:
                mbs, settings, body = build(feature, triangles, steps)
                t0 = time.perf_counter()
                solve_dynamic(mbs, settings, progress=False)
                wall = time.perf_counter() - t0
                tm = body.times
                row = dict(feature=feature, triangles=triangles, ms=1e3 * wall / steps, runs=repeat,
                           force=tm.n_force / steps, jac=tm.n_jacobian / steps,
                           force_ms=1e3 * tm.force / steps, jac_ms=1e3 * tm.jacobian / steps)
                key = (triangles, feature)
                if key not in best or row["ms"] < best[key]["ms"]:
                    best[key] = row
                print(f"  {os.environ.get('EXUDYN_ANCF_TRI_BACKEND')}: {triangles} {feature}: {row['ms']:.2f} ms/step",
                      file=sys.stderr, flush=True)
    return list(best.values())


def startup(feature: str) -> dict:
    """Start-up of a new process: the import, then the first one-step model (build + solve) against
    the same model built and solved again in that process [s]."""
    t0 = time.perf_counter()
    import numba
    numba.set_num_threads(1)
    from exudyn_ancf_tri import solve_dynamic
    imported = time.perf_counter() - t0
    walls = []
    for _ in range(2):
        t0 = time.perf_counter()
        mbs, settings, body = build(feature, 64, 1)
        solve_dynamic(mbs, settings, progress=False)
        walls.append(time.perf_counter() - t0)
    return dict(feature=feature, imported=imported, first=walls[0], warm=walls[1])


def table(rows, machine: str, steps: int) -> str:
    runs = max((r.get("runs", 1) for r in rows if r.get("backend") == "compiled"), default=1)
    load = os.getloadavg()[0]
    out = [f"Per-step cost of each feature (`python benchmarks/feature_costs.py --steps {steps} --repeat {runs}`), one "
           f"process per backend, one thread, after a warm-up run of the same model; compiled rows: the fastest of "
           f"{runs} interleaved runs, numpy rows: one run. Machine: {machine}; load average {load:.1f} at the end.",
           "Steel cantilever 0.5 x 0.2 x 0.002 m, clamped, gravity, GeneralizedAlpha rho_inf 0.8, h = 1e-3 s. "
           "ms: wall time per step; x: over the `none` row (FNMC) or the `SNQ` row (SNQ family) of the same "
           "size and backend; f / J: force and jacobian callbacks per step; cb ms: time in them.", "",
           "x twin: a damped row over its undamped twin (compiled).", "",
           "| triangles | feature | compiled ms | x | x twin | f / J | cb ms | numpy ms | x | numpy / compiled |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    by = {(r["backend"], r["triangles"], r["feature"]): r for r in rows if "triangles" in r}
    for triangles in sorted({r["triangles"] for r in rows if "triangles" in r}):
        for feature in FEATURES:
            c, n = by.get(("compiled", triangles, feature)), by.get(("numpy", triangles, feature))
            if c is None and n is None:
                continue
            base = "SNQ" if feature.startswith("SNQ") else "none"

            def ratio(r, backend):
                b = by.get((backend, triangles, base))
                return f"{r['ms'] / b['ms']:.2f}" if r and b else "-"
            twin = "none" if feature in ("Rayleigh", "Kelvin-Voigt") else \
                feature.split(" + ")[0] if " + " in feature and FEATURES[feature][1] else None
            t = by.get(("compiled", triangles, twin)) if twin else None
            cells = [str(triangles), feature]
            cells += [f"{c['ms']:.2f}", ratio(c, "compiled"), f"{c['ms'] / t['ms']:.2f}" if t else "",
                      f"{c['force']:.2f} / {c['jac']:.2f}", f"{c['force_ms'] + c['jac_ms']:.2f}"] if c else ["-"] * 5
            cells += [f"{n['ms']:.2f}", ratio(n, "numpy")] if n else ["-"] * 2
            cells += [f"{n['ms'] / c['ms']:.1f}" if c and n else "-"]
            out.append("| " + " | ".join(cells) + " |")
    starts = [r for r in rows if "first" in r]
    if starts:
        out += ["", "Start-up of a new process (numba's on-disk cache already filled by an earlier run): the "
                "first one-step model of the process (build + solve_dynamic, 64 triangles) against the same "
                "model again in that process [s].", "",
                "| backend | feature | import [s] | first model [s] | again [s] | first - again [s] |",
                "|---|---|---|---|---|---|"]
        out += [f"| {r['backend']} | {r['feature']} | {r['imported']:.2f} | {r['first']:.3f} | {r['warm']:.3f} | "
                f"{r['first'] - r['warm']:.3f} |" for r in starts]
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--sizes", type=int, nargs="+", default=[64, 512], choices=sorted(SIZES))
    ap.add_argument("--backends", nargs="+", default=["compiled", "numpy"], choices=["compiled", "numpy"])
    ap.add_argument("--features", nargs="+", default=list(FEATURES), choices=list(FEATURES))
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per compiled row, fastest kept (numpy: 1)")
    ap.add_argument("--section", default="feature_costs", help="the RESULTS.md section written")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--startup", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        print(json.dumps(worker(args.features, args.sizes, args.steps, args.repeat)))
        return
    if args.startup:
        print(json.dumps([startup(args.startup)]))
        return
    rows = []
    for backend in args.backends:
        env = dict(os.environ, EXUDYN_ANCF_TRI_BACKEND=backend, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
        cmd = [sys.executable, __file__, "--worker", "--steps", str(args.steps), "--sizes", *map(str, args.sizes),
               "--repeat", str(args.repeat if backend == "compiled" else 1), "--features", *args.features]
        for c in [cmd] + [[sys.executable, __file__, "--startup", f] for f in STARTUP if f in args.features]:
            res = subprocess.run(c, env=env, stdout=subprocess.PIPE, text=True, check=True)
            for r in json.loads(res.stdout.strip().splitlines()[-1]):
                rows.append(dict(r, backend=backend))
    from _results import machine, write_section
    text = table(rows, machine(), args.steps)
    print(text)
    if not args.no_write:
        write_section(args.section, text)


if __name__ == "__main__":
    main()
