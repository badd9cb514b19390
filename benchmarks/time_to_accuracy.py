"""Time to accuracy: our elements against Exudyn's native C++ ObjectANCFThinPlate.

The Sec. 9.3 flexible pendulum (1 x 1 x 0.1 m, E = 2.1e6 Pa, nu = 0.27, rho = 7860,
A1 and A2 pinned, gravity, T = 1 s) on both codes with the same solver settings
(``default_settings``: GeneralizedAlpha rho_inf = 0.9, modified Newton, EigenSparse,
h = 1e-3 s, with Exudyn's own Newton residual test pinned, relative 1e-8 / absolute 1e-10,
so that the study does not follow changes of default_settings' policy; ``--variants`` reruns
the headline cases with other Newton tests, for both codes).
The native plate runs at its fastest setting, ``useReducedOrderIntegration=1`` (the
headline), and with full 5 x 5 integration (reported beside it: the two settings do not
give the same error). Error: normalized RMS of the vertical-displacement history of B
against our finest FNMC (N_m = 14, from validation/results/convergence, shown converged
by its mesh sequence); the native plate also against its own finest mesh. Ours: the paper's
elements, RECT, and the assumed-strain variants FNMC-AS, TN1Q-AS, SNQ-AS (``strain="ansz-ams1"``,
validation/REPORT.md Sec. 13), each a registered element a user picks by name.

Every case runs in a child process of its own, one at a time, both codes on one thread
(Exudyn's default parallel.numberOfThreads = 1; NUMBA_NUM_THREADS=1 for our compiled
kernels, whose first call (numba's cache load) is made before the timed solve and reported
apart). Wall = SolveDynamic only; building the model is reported apart. The headline cases
(native reduced, FNMC, FNMC-AS) run ``--repeat`` times in interleaved order (the machine may be
shared) and count with their fastest run; the load average is recorded around every case.
Writes the "time_to_accuracy" section of benchmarks/RESULTS.md,
benchmarks/time_to_accuracy.json and benchmarks/time_to_accuracy.png.

    python benchmarks/time_to_accuracy.py [--repeat 2] [--variants residual:1e-5 correction:1e-8] [--quick] [--report-only]

``--quick`` (under a minute): two meshes of the native plate (reduced) and of FNMC, 0.2 s,
one run each, files *-quick.*, no RESULTS.md.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np

REFERENCE = ROOT / "validation" / "results" / "convergence" / "cases" / "FNMC-nm14-h1.0e-03.json"
NATIVE = "ObjectANCFThinPlate (C++)"
#: native plate: n x n elements per setting; ours: N_m (RECT: n x n)
PEER = {"reduced": [4, 8, 12, 14, 16], "full": [4, 8, 10, 12]}
OURS = {"FNMC": [2, 3, 4, 5, 6], "FNMC-AS": [1, 2, 3, 4, 6], "TN2": [2, 4, 6], "TN1": [2, 4, 6],
        "TN1Q-AS": [2, 3, 4], "SNQ": [2, 4, 6], "SNQ-AS": [2, 3, 4], "TNL": [4, 8, 12], "RECT": [4, 8, 12]}
HEADLINE = ("peer-reduced", "FNMC", "FNMC-AS")          # repeated, interleaved
QUICK_PEER, QUICK_OURS = {"reduced": [8, 12]}, {"FNMC": [3, 4], "FNMC-AS": [2]}
#: fine runs of other elements, to say how far the reference itself may be from the converged history
CROSS_CHECKS = ("SNQ-nm14", "TN2-nm14", "RECT-nm14")
#: the second reference: FNMC-AS on N_m = 12 (and 8, its own convergence check), made once by this
#: script (``--make-reference``, about 3 min) and kept here; every plain element's sequence of
#: validation/results/convergence approaches it (the report prints how)
REFERENCE_AS = ROOT / "benchmarks" / "time_to_accuracy-reference.json"
REFERENCE_AS_MESHES = (8, 12)
TARGET = 0.01


# ---------------------------------------------------------------- one case (child process)
def run_case(case: dict) -> dict:
    """Run one case in this process; returns the measurements and the z_B history."""
    import exudyn as exu
    from peer_thinplate import exudyn_newton, run_peer, settings_summary, solver_stats

    def configure(s):                          # the same Newton test for both codes, pinned here
        s.show.computationTime = True
        exudyn_newton(s, case.get("reltol") or 1e-8, correction=bool(case.get("correction")))

    load0 = os.getloadavg()[0]
    if case["code"] == "peer":
        r = run_peer(case["n"], end_time=case["T"], step=1e-3, reduced=case["integration"] == "reduced",
                     configure=configure)
        out = dict(t=r["t"], zB=r["zB"], wall=r["wall"], build=r["build"], first_call=0.0,
                   coordinates=r["coordinates"], elements=r["elements"], newton_iterations=r["newton_iterations"],
                   jacobians=r["jacobians"], timers=r["timers"], settings=r["settings"])
    else:
        from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic
        t_build = time.perf_counter()
        mbs = exu.SystemContainer().AddSystem()
        mesh = plate(case["element"], 1.0, 1.0, 0.1, nm=case["n"], pattern="symmetric")
        body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
        body.add_revolute_support([0, 0, 0], [0, 1, 0])
        sB = body.add_position_sensor([1, 0, 0])
        mbs.Assemble()
        build = time.perf_counter() - t_build
        t1 = time.perf_counter()               # first kernel calls: numba's cache load, once per process
        body.kernels.elastic_force(u=np.zeros(mesh.n_coordinates))
        body.kernels.tangent_stiffness(u=np.zeros(mesh.n_coordinates))
        first_call = time.perf_counter() - t1
        s = default_settings(case["T"], 1e-3, spectral_radius=0.9)
        configure(s)
        t0 = time.perf_counter()
        solve_dynamic(mbs, s)
        wall = time.perf_counter() - t0
        hist = mbs.GetSensorStoredData(sB)
        out = dict(t=hist[:, 0], zB=hist[:, 3], wall=wall, build=build, first_call=first_call,
                   coordinates=mesh.n_coordinates, elements=mesh.n_elements, settings=settings_summary(s),
                   force_s=body.times.force, force_calls=body.times.n_force, jacobian_s=body.times.jacobian,
                   backend=backend_label(body.kernels),
                   **solver_stats(mbs))
    out["load"] = [load0, os.getloadavg()[0]]
    return out


def backend_label(kern) -> str:
    """Which path computed the force: the assumed-strain kernels (-AS variants) have their own."""
    if hasattr(kern, "_compiled_force"):
        return "assumed strain, " + ("compiled" if kern._compiled_force() else "numpy")
    return kern.backend + (" (compiled)" if kern._use_compiled() else " (numpy)")


def code_state() -> str:
    """git commit of the code measured, and whether the package had uncommitted changes."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "exudyn_ancf_tri"], cwd=ROOT, capture_output=True,
                               text=True).stdout.strip()
        return f"commit {head}" + (" with uncommitted changes in exudyn_ancf_tri" if dirty else "")
    except OSError:
        return "unknown"


def run_child(case: dict) -> dict:
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    p = subprocess.run([sys.executable, __file__, "--case", json.dumps(case)], capture_output=True, text=True,
                       env=env)
    if p.returncode:
        raise RuntimeError(f"case {case} failed:\n{p.stdout[-2000:]}\n{p.stderr[-4000:]}")
    return json.loads(p.stdout.split("RESULT ", 1)[1])


# ---------------------------------------------------------------- study
def nrms(y, ref):
    n = min(len(y), len(ref))
    return float(np.sqrt(np.mean((y[:n] - ref[:n]) ** 2)) / (ref[:n].max() - ref[:n].min()))


def wall_at(error_target, rows):
    """Wall time at which a mesh sequence reaches ``error_target`` (log-log interpolation), or None."""
    pts = sorted((r["error"], r["wall"]) for r in rows)
    for (e1, w1), (e2, w2) in zip(pts, pts[1:]):
        if e1 <= error_target <= e2:
            a = (np.log(error_target) - np.log(e1)) / (np.log(e2) - np.log(e1))
            return float(np.exp(np.log(w1) + a * (np.log(w2) - np.log(w1))))
    below = [w for e, w in pts if e <= error_target]
    return min(below) if below else None


def make_reference_as(path=REFERENCE_AS) -> dict:
    """Run FNMC-AS on REFERENCE_AS_MESHES (one child each) and write their z_B histories (finest
    last) with the code state; written whole at the end (never half)."""
    from exudyn_ancf_tri.results.files import write_json
    runs = {}
    for n in REFERENCE_AS_MESHES:
        r = run_child(dict(code="ours", element="FNMC-AS", n=n, T=1.0, reltol=None, correction=False))
        runs[n] = r
        print(f"reference FNMC-AS N_m = {n}: {r['coordinates']} coordinates, {r['wall']:.1f} s", flush=True)
    finest, coarser = runs[REFERENCE_AS_MESHES[-1]], runs[REFERENCE_AS_MESHES[0]]
    data = dict(element="FNMC-AS", nm=REFERENCE_AS_MESHES[-1], t=finest["t"], zB=finest["zB"],
                coarser=dict(nm=REFERENCE_AS_MESHES[0], zB=coarser["zB"]),
                self_check=nrms(np.asarray(coarser["zB"]), np.asarray(finest["zB"])),
                coordinates=finest["coordinates"], settings=finest["settings"], code=code_state())
    write_json(path, data, indent=None)
    return data


def code_name(case: dict) -> str:
    return f"{NATIVE}, {case['integration']}" if case["code"] == "peer" else case["element"]


def group(case: dict) -> str:
    return f"peer-{case['integration']}" if case["code"] == "peer" else case["element"]


def interleaved(groups: dict, reverse: bool = False) -> list:
    """Round-robin over the groups' case lists (one case of each in turn)."""
    lists = [list(reversed(v)) if reverse else list(v) for v in groups.values()]
    out = []
    while any(lists):
        for lst in lists:
            if lst:
                out.append(lst.pop(0))
    return out


def study(peer: dict, ours: dict, T: float, repeat: int, reltol=None, correction: bool = False,
          headline_only: bool = False) -> list:
    cases = {}
    newton = dict(reltol=reltol, correction=correction)
    for integration, ns in peer.items():
        cases[f"peer-{integration}"] = [dict(code="peer", integration=integration, n=n, T=T, **newton) for n in ns]
    for element, nms in ours.items():
        cases[element] = [dict(code="ours", element=element, n=n, T=T, **newton) for n in nms]
    if headline_only:
        cases = {k: v for k, v in cases.items() if k in HEADLINE}
    order = interleaved(cases)
    for k in range(1, repeat):                 # further rounds: headline cases only, reversed order
        order += interleaved({g: v for g, v in cases.items() if g in HEADLINE}, reverse=k % 2 == 1)
    runs = {}
    for case in order:
        key = json.dumps(case, sort_keys=True)
        r = run_child(case)
        print(f"{code_name(case):40s} n={case['n']:2d}: {r['coordinates']:5d} coords, {r['wall']:6.2f} s, "
              f"{r['newton_iterations']} Newton it., {r['jacobians']} jac., load {r['load'][0]:.1f}/{r['load'][1]:.1f}",
              flush=True)
        if key in runs:
            runs[key]["walls"].append(r["wall"])
            runs[key]["loads"].append(r["load"])
            if r["wall"] < runs[key]["wall"]:
                runs[key].update({k: v for k, v in r.items() if k not in ("t", "zB", "load")})
        else:
            runs[key] = dict(case=case, walls=[r["wall"]], loads=[r["load"]], **r)
    return list(runs.values())


def summarize(runs: list, ref_z, ref_as=None) -> dict:
    rows = []
    for r in runs:
        c = r["case"]
        extra = {} if ref_as is None else dict(error_as=nrms(np.asarray(r["zB"]), ref_as))
        rows.append(dict(code=code_name(c), group=group(c), n=c["n"],
                         mesh=f"{c['n']}x{c['n']}" + ("" if c["code"] == "peer" or c["element"] == "RECT" else " macro"),
                         error=nrms(np.asarray(r["zB"]), ref_z), z=np.asarray(r["zB"]), **extra,
                         **{k: v for k, v in r.items() if k not in ("t", "zB", "case")}))
    for g in {r["group"] for r in rows if r["group"].startswith("peer")}:
        own = sorted((r for r in rows if r["group"] == g), key=lambda r: r["n"])
        for r in own[:-1]:
            r["error_vs_own_finest"] = nrms(r["z"], own[-1]["z"])
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--end-time", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=2, help="runs of each headline case (native reduced, FNMC, FNMC-AS)")
    ap.add_argument("--variants", nargs="*", default=["residual:1e-5", "residual:1e-4", "correction:1e-8"],
                    help="also run the headline cases with these Newton tests for both codes: residual:RELTOL "
                         "(Exudyn's residual test) or correction:TOL (residualMode 1, RMS correction per "
                         "coordinate, the policy default_settings is moving to); none: skip")
    ap.add_argument("--quick", action="store_true", help="two meshes per headline code, 0.2 s (files *-quick.*, no RESULTS.md)")
    ap.add_argument("--report-only", action="store_true", help="rewrite the section from time_to_accuracy.json")
    ap.add_argument("--make-reference", action="store_true",
                    help=f"(re)make {REFERENCE_AS.name}, the FNMC-AS N_m = 12 history (about 3 min), and stop")
    ap.add_argument("--case", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    from exudyn_ancf_tri.results.files import read_json, write_json
    if a.case is not None:
        print("RESULT " + json.dumps(run_case(json.loads(a.case)), default=lambda x: np.asarray(x).tolist()))
        return None
    name = "time_to_accuracy" + ("-quick" if a.quick else "")
    if a.report_only:
        return report(read_json(ROOT / "benchmarks" / f"{name}.json"), write=not a.quick)
    if not REFERENCE.exists():
        raise SystemExit(f"missing {REFERENCE}: run python validation/convergence.py first")
    ref_z = np.asarray(read_json(REFERENCE)["B"])[:, 2]
    if a.make_reference:
        make_reference_as()
        return None
    if REFERENCE_AS.exists() or not a.quick:           # --quick does not make it (3 min)
        ref_as_data = read_json(REFERENCE_AS) if REFERENCE_AS.exists() else make_reference_as()
        ref_as = np.asarray(ref_as_data["zB"])
    else:
        ref_as_data, ref_as = None, None
    T = 0.2 if a.quick else a.end_time
    peer, ours, repeat = (QUICK_PEER, QUICK_OURS, 1) if a.quick else (PEER, OURS, a.repeat)
    from kernels import machine_details          # benchmarks/kernels.py: CPU model, clock, vector extensions
    t0 = time.perf_counter()
    load = [os.getloadavg()[0]]
    rows = summarize(study(peer, ours, T, repeat), ref_z, ref_as)
    variants = {}
    for spec in ([] if a.quick else a.variants):
        kind, tol = spec.split(":")
        label = (f"Newton's residual test with relative tolerance {float(tol):g}" if kind == "residual" else
                 f"Newton's correction test (residualMode 1, RMS correction per coordinate <= {float(tol):g} m)")
        variants[label] = summarize(study(peer, ours, T, 1, reltol=float(tol), correction=kind == "correction",
                                          headline_only=True), ref_z, ref_as)
    load.append(os.getloadavg()[0])
    strip = lambda rr: [{k: v for k, v in r.items() if k != "z"} for r in rr]     # noqa: E731
    cross = {}
    for name_ in CROSS_CHECKS:
        path = REFERENCE.parent / f"{name_}-h1.0e-03.json"
        if path.exists():
            cross[name_] = nrms(np.asarray(read_json(path)["B"])[:, 2], ref_z)
    toward, shapes = {}, []                      # plain sequences against the FNMC-AS reference
    for el in ("FNMC", "SNQ", "TN2") if ref_as is not None else ():
        for n_ in (4, 8, 14):
            path = REFERENCE.parent / f"{el}-nm{n_:02d}-h1.0e-03.json"
            if path.exists():
                z_ = np.asarray(read_json(path)["B"])[:, 2]
                toward.setdefault(el, {})[n_] = nrms(z_, ref_as)
                shapes.append(z_[:len(ref_as)] - ref_as[:len(z_)])
    # do they differ from it in the same way? (smallest correlation of the difference histories)
    same_shape = (min(float(a @ b / np.linalg.norm(a) / np.linalg.norm(b)) for a in shapes for b in shapes)
                  if shapes else None)
    data = dict(rows=strip(rows), cross_checks=cross, toward_as=toward, same_shape=same_shape,
                reference_as=None if ref_as is None else dict(
                    element=ref_as_data["element"], nm=ref_as_data["nm"], coarser_nm=ref_as_data["coarser"]["nm"],
                    self_check=ref_as_data["self_check"], vs_reference=nrms(ref_as, ref_z), code=ref_as_data.get("code")), variants={k: strip(v) for k, v in variants.items()}, end_time=T, code=code_state(), quick=a.quick, repeat=repeat, machine=machine_details(),
                load=load, study_s=time.perf_counter() - t0,
                settings=next(r["settings"] for r in rows if r["group"] == "FNMC"))
    write_json(ROOT / "benchmarks" / f"{name}.json", data, indent=1)
    return report(data, write=not a.quick)


# ---------------------------------------------------------------- report
def reach_table(rows: list, error: str = "error") -> dict:
    """Time to TARGET per code group, with the error column ``error`` ("error": against FNMC N_m = 14,
    "error_as": against the FNMC-AS reference)."""
    groups = list(dict.fromkeys(r["group"] for r in rows))
    return {g: wall_at(TARGET, [dict(error=r[error], wall=r["wall"]) for r in rows if r["group"] == g and error in r])
            for g in groups}


def fmt_s(w) -> str:
    return "-" if w is None else f"{w:.1f} s"


def report(data: dict, write: bool = True) -> list:
    """Tables, figure and RESULTS.md section from the measured rows."""
    rows, T = data["rows"], data["end_time"]
    variants = data.get("variants") or {}
    names = {r["group"]: r["code"] for r in rows}
    reach = reach_table(rows)
    reach_as = reach_table(rows, "error_as") if any("error_as" in r for r in rows) else {}
    native_as = reach_as.get("peer-reduced")
    ras = data.get("reference_as")
    native = reach.get("peer-reduced")
    native_full = reach.get("peer-full")
    own = {g: wall_at(TARGET, [dict(error=r["error_vs_own_finest"], wall=r["wall"]) for r in rows
                               if r["group"] == g and "error_vs_own_finest" in r])
           for g in ("peer-reduced", "peer-full") if g in reach}
    ours = {g: w for g, w in reach.items() if not g.startswith("peer")}
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for g in reach:
        rr = sorted((r for r in rows if r["group"] == g), key=lambda r: r["n"])
        style = {"peer-reduced": "ks-", "peer-full": "ks--"}.get(g, "o-")
        ax[0].loglog([r["wall"] for r in rr], [r["error"] for r in rr], style, label=names[g],
                     mfc="none" if g == "peer-full" else None)
        ax[1].loglog([r["coordinates"] for r in rr], [r["error"] for r in rr], style, label=names[g],
                     mfc="none" if g == "peer-full" else None)
    for x in ax:
        x.axhline(TARGET, color="gray", ls=":")
    ax[0].set(xlabel=f"wall time of SolveDynamic for {T} s simulated [s]", ylabel="normalized RMS error of z_B history")
    ax[1].set(xlabel="coordinates")
    ax[0].legend(fontsize=7)
    fig.suptitle(f"Sec. 9.3 pendulum against FNMC N_m = 14; {data['settings']}; one thread each\n{data['machine']}",
                 fontsize=7)
    fig.tight_layout()
    fig.savefig(ROOT / "benchmarks" / ("time_to_accuracy" + ("-quick" if data.get("quick") else "") + ".png"), dpi=110)

    def table(rr):
        out = ["| code | mesh | coordinates | wall [s] (runs) | build [s] | Newton it./step | jacobians | "
               "Exudyn solve / factorization / RHS [s] | error against FNMC N_m = 14 | against FNMC-AS N_m = 12 | "
               "native: against its own finest |",
               "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rr:
            tm = r["timers"]
            steps = round(T / 1e-3)
            out.append(f"| {r['code']} | {r['mesh']} | {r['coordinates']} | {r['wall']:.2f} ("
                       + ", ".join(f"{w:.2f}" for w in r["walls"]) + f") | {r['build']:.2f} | "
                       f"{r['newton_iterations'] / steps:.2f} | {r['jacobians']} | {tm['newtonIncrement']:.2f} / "
                       f"{tm['factorization']:.2f} / {tm['ODE2RHS']:.2f} | {r['error']:.2e} | "
                       + (f"{r['error_as']:.2e}" if "error_as" in r else "") + " | "
                       + (f"{r['error_vs_own_finest']:.2e}" if "error_vs_own_finest" in r else "") + " |")
        return out

    best = min((w, g) for g, w in ours.items() if w is not None) if any(ours.values()) else (None, None)
    first = [r["first_call"] for r in rows if r.get("first_call")]
    loads = [l for r in rows for pair in r["loads"] for l in pair]
    lines = ["## Time to accuracy against the native C++ plate (`python benchmarks/time_to_accuracy.py`)", "",
             f"Machine: {data['machine']} (this process; every case ran in a child with NUMBA_NUM_THREADS=1); "
             f"exudyn 1.13.6; code: {data.get('code', '?')}. Load average (1 min) {data['load'][0]:.1f} at the start, "
             f"{data['load'][1]:.1f} at the end, {min(loads):.1f} ... {max(loads):.1f} around the cases: the "
             f"machine is shared with other jobs, so the headline cases (native reduced, FNMC, FNMC-AS) ran {data['repeat']} "
             "times in interleaved order and count with their fastest run (all runs listed); the study took "
             f"{data['study_s'] / 60:.0f} min.",
             "",
             f"Sec. 9.3 pendulum, T = {T} s; the same solver settings for both codes: {data['settings']}; one thread "
             "each (Exudyn's default; NUMBA_NUM_THREADS=1 for our compiled kernels, whose first call in a process, "
             f"numba's cache load, {np.median(first) if first else 0:.2f} s, is made before the timed solve). "
             "Wall = SolveDynamic; build = model + Assemble, apart. Error: normalized RMS of the z_B history against "
             "our FNMC N_m = 14 (1568 triangles). **Native plate at its fastest setting, "
             "`CreateANCFThinPlateElements(mbs, useReducedOrderIntegration=1)`**, and with full 5 x 5 integration "
             "(`=0`, the setting this study used before) for comparison; both pinned at A1, A2 by CoordinateConstraints.",
             "", "**Time to 1 % error** (log-log interpolation between meshes; - : not reached on these meshes), "
             "against the issue's reference (FNMC N_m = 14) and against the converged FNMC-AS N_m = 12 (below):", "",
             "| code | time to 1 %, against FNMC N_m = 14 | native reduced / this | time to 1 %, against FNMC-AS N_m = 12 "
             "| native reduced / this |", "|---|---|---|---|---|"]
    def closest(g, error):                       # what a code that misses 1 % gets at best
        rr = [r for r in rows if r["group"] == g and error in r]
        b = min(rr, key=lambda r: r[error]) if rr else None
        return "" if b is None else f" (best {b[error]:.1e}, {b['mesh']}, {b['wall']:.1f} s)"

    lines += [f"| {names[g]} | {fmt_s(w)}" + (closest(g, "error") if w is None else "") + " | "
              + (f"{native / w:.2f}" if native and w else "-") + " | "
              + fmt_s(reach_as.get(g)) + (closest(g, "error_as") if reach_as and reach_as.get(g) is None else "") + " | "
              + (f"{native_as / reach_as[g]:.2f}" if native_as and reach_as.get(g) else "-") + " |"
              for g, w in reach.items()]
    lines += ["", f"Native plate against its own finest mesh instead of our reference: reduced {fmt_s(own.get('peer-reduced'))}, "
              f"full {fmt_s(own.get('peer-full'))}.", ""]
    if best[0] is not None and native:
        verdict = "met" if native / best[0] >= 5 else "not met"
        plain = ours.get("FNMC")
        lines.append(f"**Fastest of ours: {names[best[1]]}, {best[0]:.1f} s against the native plate's {native:.1f} s "
                     f"(reduced integration): {native / best[0]:.1f}x sooner; the 5x goal is {verdict}.** Against full "
                     f"integration ({fmt_s(native_full)}): "
                     + (f"{native_full / best[0]:.1f}x." if native_full else "-")
                     + (f" The paper's FNMC alone: {plain:.1f} s, {native / plain:.1f}x." if plain else ""))
    best_as = min(((w, g) for g, w in reach_as.items() if w is not None and not g.startswith("peer")), default=None)
    own_finest_gap = min((r["error_vs_own_finest"] for r in rows if r["group"] == "peer-reduced"
                          and "error_vs_own_finest" in r), default=float("nan"))
    if best_as and not native_as and "peer-reduced" in reach_as:
        lines += ["", f"Against the FNMC-AS reference the native plate (reduced) does not reach 1 % on its meshes"
                  f"{closest('peer-reduced', 'error_as')}, though its own meshes agree to {own_finest_gap:.1e}: the "
                  "Kirchhoff plate (no transverse shear, no thickness strain) converges to another history on this "
                  f"thick plate (side / thickness 10); the fastest of ours, {names[best_as[1]]}, reaches it in {best_as[0]:.1f} s"
                  + (f", the paper's FNMC in {reach_as['FNMC']:.1f} s." if reach_as.get("FNMC") else
                     f"; the paper's FNMC does not on its meshes{closest('FNMC', 'error_as')}.")]
    if best_as and native_as:
        lines.append("")
        lines.append(f"Against the FNMC-AS reference: fastest of ours {names[best_as[1]]}, {best_as[0]:.1f} s, native "
                     f"reduced {native_as:.1f} s: {native_as / best_as[0]:.1f}x"
                     + (f"; the paper's FNMC {reach_as['FNMC']:.1f} s ({native_as / reach_as['FNMC']:.1f}x)."
                        if reach_as.get("FNMC") else "; the paper's FNMC does not reach 1 % of it on these meshes."))
    if ras:
        tw = data.get("toward_as") or {}
        lines += ["", f"**The second reference.** FNMC-AS (`strain=\"ansz-ams1\"`) on N_m = {ras['nm']} differs from "
                  f"its own N_m = {ras['coarser_nm']} run by {ras['self_check']:.1e} and from the issue's reference "
                  f"(plain FNMC N_m = 14) by {ras['vs_reference']:.1e}. Every plain element's sequence approaches it "
                  "(validation/results/convergence): "
                  + "; ".join(f"{el} " + ", ".join(f"N_m = {n}: {e:.1e}" for n, e in sorted(v.items(), key=lambda x: int(x[0])))
                              for el, v in tw.items())
                  + (f"; their differences from it have one shape (correlation >= {data['same_shape']:.2f} between "
                     "any two of these runs)" if data.get("same_shape") is not None else "")
                  + ", and plain FNMC N_m = 14 and SNQ N_m = 14 agree with each other: the plain elements converge "
                  "slowly (about 1 / N_m) to the same history from the same side, so the issue's reference is itself "
                  f"some {ras['vs_reference']:.0e} away from the converged answer, and a code that converges to it "
                  "shows that much error against the issue's reference however fine its mesh."]
    lines += ["", "All cases:", ""] + table(rows)
    for reltol, variant in variants.items():
        vr = reach_table(variant)
        vl = [l for r in variant for pair in r["loads"] for l in pair]
        lines += ["", f"Headline cases again with {reltol} for both codes "
                  f"(one run each, after the main table, load {min(vl):.1f} ... {max(vl):.1f}: compare its times with "
                  "each other, not with the main table's; the error column shows what the looser tolerance costs):",
                  ""] + table(variant)
        lines += ["", "Time to 1 % with it (against FNMC N_m = 14): " + "; ".join(f"{names[g]}: {fmt_s(w)}" for g, w in vr.items()) + "; "
                  + "; ".join(f"native reduced / {names[g]} = {vr['peer-reduced'] / w:.2f}" for g, w in vr.items()
                              if not g.startswith("peer") and w and vr.get("peer-reduced")) + "."]
    same_mesh = [(r["n"], r["error"], f["error"]) for r in rows if r["group"] == "peer-reduced"
                 for f in rows if f["group"] == "peer-full" and f["n"] == r["n"]]
    finest = max((r for r in rows if r["group"].startswith("peer")), key=lambda r: (r["coordinates"], r["group"]))
    lines += ["", f"Kirchhoff (native, {finest['code']} {finest['mesh']}) against continuum (FNMC N_m = 14): normalized "
              f"RMS difference {finest['error']:.2e} of the z_B history. Part of the native plate's error "
              "against our reference is this model difference, not its mesh: the column 'against its own finest' "
              "shows how far each native mesh still is from the native plate's own finest answer. Reduced "
              "integration changes the native plate's accuracy: history error reduced / full on the same mesh "
              + ", ".join(f"{n}x{n}: {e_r:.2e} / {e_f:.2e}" for n, e_r, e_f in same_mesh)
              + ". Its time to 1 % is therefore counted on its own meshes, as above. Our FNMC reference is converged by its own sequence "
              "(validation/REPORT.md, Sec. 3: 1.0e-3 at 1152 triangles against 1568)"
              + (": the finest runs of other elements differ from it by " + ", ".join(
                  f"{k.replace('-nm', ' N_m = ')}: {e:.1e}" for k, e in data["cross_checks"].items()) if data.get("cross_checks") else "")
              + "."]
    lines += ["",
              "![time to accuracy](time_to_accuracy.png)"]
    if write:
        from _results import write_section
        write_section("time_to_accuracy", "\n".join(lines))
    print("\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
