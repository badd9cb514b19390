"""Nonlinear static shell benchmark 3.1 of Sze, Liu and Lo (2004): cantilever under end shear.

Strip L = 10, b = 1, h = 0.1, E = 1.2e6, nu = 0, clamped at x = 0 (all nodal coordinates
of the nodes there fixed), P_max = 4 in z spread over the free end (trapezoidal weights on
its nodes), dead load. Exudyn's SolveStatic with 10 (quick) or 20 equal load steps; symmetric
macro-element meshes nx x 1 (nx = 10, 20, 40; quick: 10) for every triangle type, and TNL
with its transverse shear on a 1-point rule ("TNL rs", against shear locking); and FNMC and
SNQ at nu = 0.3 with SVK and with PlaneStressCorrectedSVK (160 triangles; Poisson thickness
locking; the reference is for nu = 0, which a narrow strip's w hardly depends on).
Reference tip displacements (Sze et al.): P/P_max = 0.5: -u = 1.604, w = 4.933; 1.0:
-u = 3.286, w = 6.698.

    python validation/sze_cantilever.py [--quick]
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

ELEMENTS = ["FNMC", "TN1", "TN2", "SNQ", "TNL", "TN1Q"]
REFERENCE = {0.5: (1.604, 4.933), 1.0: (3.286, 6.698)}     # P/P_max: (-u, w) at the tip


def run_case(params: dict) -> dict:
    import exudyn as exu
    import exudyn.itemInterface as ei
    from exudyn_ancf_tri import (PlaneStressCorrectedSVK, SaintVenantKirchhoff, add_plate, default_settings,
                                 plate, solve_static)
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate(params["element"], 10.0, 1.0, 0.1, nm=params["nx"], ny=1, pattern="symmetric")
    law = PlaneStressCorrectedSVK if params.get("law") == "corrected" else SaintVenantKirchhoff
    body = add_plate(mbs, mesh, law(1.2e6, params.get("nu", 0.0), 1.0), shear_rule=_study.shear_rule(params))
    X = mesh.straight
    clamped = np.flatnonzero(np.isclose(X[:, 0], 0.0))
    body.fix_coordinates(np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped]))
    end = np.flatnonzero(np.isclose(X[:, 0], 10.0))
    end = end[np.argsort(X[end, 1])]
    w = np.zeros(len(end))
    dy = np.diff(X[end, 1])
    w[:-1] += dy / 2
    w[1:] += dy / 2
    for k, wk in zip(end, w / w.sum()):
        marker = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k]))
        mbs.AddLoad(ei.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, 4.0 * wk]))
    sensor = body.add_position_sensor([10.0, 0.0, 0.0])
    mbs.Assemble()
    steps = params["load_steps"]
    s = default_settings(1.0, 1.0, write_period=1.0 / steps / 2)
    s.staticSolver.numberOfLoadSteps = steps
    t0 = time.perf_counter()
    solve_static(mbs, s)
    d = np.asarray(mbs.GetSensorStoredData(sensor))
    return dict(load_factor=d[:, 0], minus_u=10.0 - d[:, 1], w=d[:, 3], elements=mesh.n_elements,
                coordinates=mesh.n_coordinates, wall_time_s=time.perf_counter() - t0, params=params)


def plot(summary: dict, cases: dict) -> dict:
    """The load-displacement curves of the finest meshes against Sze et al.'s from a summary and its
    cases: {file name: Figure}."""
    res, steps = cases, summary["load_steps"]
    finest = max(r["nx"] for r in summary["rows"])
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.3))
    for e in ELEMENTS + ["TNL-rs"]:
        c = res[f"{e}-nx{finest:02d}"]
        name = _study.case_label(c["params"])
        ax[0].plot(c["w"], c["load_factor"], "-", label=f"{name} w")
        ax[1].plot(c["minus_u"], c["load_factor"], "-", label=f"{name} -u")
    for f, (ru, rw) in REFERENCE.items():
        ax[0].plot(rw, f, "k*", ms=10)
        ax[1].plot(ru, f, "k*", ms=10)
    ax[0].set(xlabel="tip w", ylabel="P / P_max", title=f"Sze 3.1 cantilever, {finest} x 1 symmetric macro-elements")
    ax[1].set(xlabel="tip -u", title="stars: Sze et al. (2004)")
    ax[0].legend(fontsize=8)
    return {"load_displacement.png": captioned(
        fig, f"L = 10, b = 1, h = 0.1, E = 1.2e6, nu = 0; clamped at x = 0; "
             f"Exudyn SolveStatic, {steps} load steps; {8 * finest} triangles per element type")}


def main(argv=None):
    args = _study.parser("sze_cantilever", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    meshes = [10] if args.quick else [10, 20, 40]
    steps = 10 if args.quick else 20
    cases = {f"{e}-nx{nx:02d}": dict(element=e, nx=nx, load_steps=steps) for e in ELEMENTS for nx in meshes}
    cases.update({f"TNL-rs-nx{nx:02d}": dict(element="TNL", nx=nx, load_steps=steps, reduced_shear=True)
                  for nx in meshes})
    if not args.quick:                       # Poisson thickness locking in the nonlinear range
        cases.update({f"{e}-nu0.3-{law}-nx20": dict(element=e, nx=20, load_steps=steps, nu=0.3, law=law)
                      for e in ("FNMC", "SNQ") for law in ("svk", "corrected")})
    cost = {k: p["nx"] * (3 if p["element"] == "SNQ" else 1) for k, p in cases.items()}
    res = run_cases(args, cases, run_case, CaseStore(out), cost)
    rows = []
    for k, c in res.items():
        lf = np.asarray(c["load_factor"])
        row = dict(element=_study.case_label(c["params"]), nx=c["params"]["nx"], elements=c["elements"],
                   coordinates=c["coordinates"], wall_time_s=c["wall_time_s"])
        for f, (ru, rw) in REFERENCE.items():
            i = int(np.argmin(np.abs(lf - f)))
            row[f"P{f}"] = dict(minus_u=float(c["minus_u"][i]), w=float(c["w"][i]),
                                error_u=float(c["minus_u"][i] / ru - 1), error_w=float(c["w"][i] / rw - 1))
        rows.append(row)
    summary = dict(study="sze_cantilever", quick=args.quick, rows=rows, reference={str(k): v for k, v in REFERENCE.items()},
                   figures={"curves": "load_displacement.png"}, load_steps=steps,
                   total_wall_time_s=sum(c["wall_time_s"] for c in res.values()),
                   setup=dict(mesh="symmetric nx x 1 macro-elements (8 nx triangles)", solver=f"SolveStatic, {steps} load steps"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        print(f"{r['element']:5s} {r['elements']:4d} triangles: P/Pmax 1: -u {r['P1.0']['minus_u']:.3f} (ref 3.286), "
              f"w {r['P1.0']['w']:.3f} (ref 6.698)")
    return summary


if __name__ == "__main__":
    main()
