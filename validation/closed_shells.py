"""Closed shells (seam tied by coordinate constraints): a pinched ring against thin-ring theory
and a tube cantilever against Euler-Bernoulli, under mesh refinement.

Ring: ``tube(element, R = 1, b = 0.2, h = 0.02, n, 1)`` (R/h = 50), E = 1e7, nu = 0; supported
on its bottom line (positions fixed; the top's x fixed against rotation), pinched at the top
by P = 0.05 (linear regime, Exudyn SolveStatic); the top's displacement against
(pi/4 - 2/pi) P R^3 / (E I), I = b h^3 / 12. Tube: ``models/tube_cantilever.py`` (aluminium,
R = 0.05, h = 0.002, L = 1, clamped; 4 x 5, 6 x 8, 8 x 10 macro-elements around x along),
Exudyn's f1 (ComputeODE2Eigenvalues, dense) against Euler-Bernoulli (Timoshenko's shear
correction for this tube, about -1.4 %, is not applied). Elements FNMC, SNQ, TN2 and TNL with its shear on a 1-point rule ("TNL rs").

    python validation/closed_shells.py [--quick]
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

RING = dict(R=1.0, b=0.2, h=0.02, E=1e7, P=0.05)


def pinched_ring_deflection(mesh, law, load: float, radius: float, shear_rule=None) -> float:
    """Exudyn SolveStatic of a ring mesh (axis y, centre on it, top at z = radius) supported
    on its bottom line (positions fixed; the top's x fixed against rotation about the line)
    and pinched by ``load`` [N] at the top (trapezoidal over the top line's nodes); returns
    the top's mean downward displacement [m]."""
    import exudyn as exu
    import exudyn.itemInterface as ei
    from exudyn_ancf_tri import add_plate, default_settings, solve_static
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, law, shear_rule=shear_rule)
    X = mesh.positions(mesh.q0)
    bottom = np.flatnonzero(np.isclose(X[:, 2], -radius))
    top = np.flatnonzero(np.isclose(X[:, 2], radius))
    top = top[np.argsort(X[top, 1])]
    body.fix_coordinates(np.r_[mesh.position_indices[bottom].ravel(), mesh.position_indices[top, 0]])
    weights = np.full(len(top), 1.0)
    weights[[0, -1]] = 0.5
    for k, w in zip(top, weights / weights.sum()):
        marker = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k]))
        mbs.AddLoad(ei.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, -load * w]))
    mbs.Assemble()
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 2
    solve_static(mbs, s)
    return float(-np.mean([mbs.GetNodeOutput(body.point_nodes[k], exu.OutputVariableType.Displacement)[2]
                           for k in top]))


def ring_theory(load: float, radius: float, E: float, width: float, thickness: float) -> float:
    """Thin-ring diameter change under diametral pinching, (pi/4 - 2/pi) P R^3 / (E I) [m]."""
    return (np.pi / 4 - 2 / np.pi) * load * radius**3 / (E * width * thickness**3 / 12)


def ring_case(p: dict) -> dict:
    from exudyn_ancf_tri import SaintVenantKirchhoff, tube
    R, b, h, E, P = (RING[k] for k in ("R", "b", "h", "E", "P"))
    mesh = tube(p["element"], R, b, h, p["n_around"], 1)
    t0 = time.perf_counter()
    d = pinched_ring_deflection(mesh, SaintVenantKirchhoff(E, 0.0, 1.0), P, R, _study.shear_rule(p))
    theory = ring_theory(P, R, E, b, h)
    return dict(params=p, deflection=d, theory=float(theory), ratio=float(d / theory),
                elements=mesh.n_elements, ties=len(mesh.ties), wall_time_s=time.perf_counter() - t0)


def tube_case(p: dict) -> dict:
    from models import tube_cantilever
    args = tube_cantilever.parser().parse_args(["--element", p["element"], "--n-around", str(p["n_around"]),
                                                "--n-along", str(p["n_along"])])
    t0 = time.perf_counter()
    run = tube_cantilever.build(args)
    f = tube_cantilever.eigenfrequencies(run.mbs)
    beam = run.meta["beam"]
    return dict(params=p, f1_hz=float(f[0]), beam_f1_hz=beam["f1_hz"], ratio=float(f[0] / beam["f1_hz"]),
                mass_ratio=run.meta["mass_kg"] / (2 * np.pi * args.radius * args.thickness * args.length * args.density),
                elements=run.meta["elements"], wall_time_s=time.perf_counter() - t0)


def run_case(p: dict) -> dict:
    return ring_case(p) if p["kind"] == "ring" else tube_case(p)


def plot(summary: dict, cases: dict) -> dict:
    """The ring deflection and tube frequency over theory against mesh size, from a summary (the
    cases are not needed): {file name: Figure}."""
    rows = summary["rows"]
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for a, kind, what in ((ax[0], "ring", "pinched ring: deflection / thin-ring theory"),
                          (ax[1], "tube", "tube cantilever: f1 / Euler-Bernoulli")):
        for el in dict.fromkeys(r["element"] for r in rows if r["kind"] == kind):
            rr = sorted((r for r in rows if r["kind"] == kind and r["element"] == el), key=lambda r: r["n_around"])
            a.semilogx([r["n_around"] for r in rr], [r["ratio"] for r in rr], "o-", base=2, label=el)
        a.axhline(1.0, color="k", lw=0.8)
        a.set(xlabel="macro-elements around", title=what)
        a.legend(fontsize=8)
    return {"closed_shells.png": captioned(
        fig, "ring R = 1, b = 0.2, h = 0.02 (R/h = 50), E = 1e7, nu = 0, P = 0.05, "
             "SolveStatic; tube R = 0.05, h = 0.002, L = 1 m, aluminium, (around, along) = (4, 5), (6, 8), (8, 10), "
             "ComputeODE2Eigenvalues; seams tied by CoordinateConstraints")}


def main(argv=None):
    args = _study.parser("closed_shells", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    variants = [("FNMC", False)] if args.quick else [("FNMC", False), ("SNQ", False), ("TN2", False), ("TNL", True)]
    rings = [16, 32] if args.quick else [16, 32, 64]
    tubes = [(4, 5)] if args.quick else [(4, 5), (6, 8), (8, 10)]      # (around, along)
    cases = {}
    for e, rs in variants:
        tag = e + ("-rs" if rs else "")
        cases.update({f"ring-{tag}-n{n}": dict(kind="ring", element=e, reduced_shear=rs, n_around=n) for n in rings})
        if e in ("FNMC", "SNQ"):
            cases.update({f"tube-{tag}-n{n}x{m}": dict(kind="tube", element=e, n_around=n, n_along=m)
                          for n, m in tubes})
    cost = {k: p["n_around"] * (5 * p["n_along"] if p["kind"] == "tube" else 1) for k, p in cases.items()}
    res = run_cases(args, cases, run_case, CaseStore(out), cost)
    rows = [dict(kind=c["params"]["kind"], element=_study.case_label(c["params"]), n_around=c["params"]["n_around"],
                 n_along=c["params"].get("n_along", 1),
                 elements=c["elements"], ratio=c["ratio"], wall_time_s=c["wall_time_s"],
                 **({"mass_ratio": c["mass_ratio"]} if "mass_ratio" in c else {})) for c in res.values()]
    summary = dict(study="closed_shells", quick=args.quick, rows=rows, figures={"closed": "closed_shells.png"},
                   setup=dict(ring="tube(element, 1, 0.2, 0.02, n, 1), bottom line supported, pinched at the top",
                              tube="models/tube_cantilever.py, (around x along) macro-elements 4 x 5, 6 x 8, 8 x 10"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        extra = f", mass {r['mass_ratio']:.4f}" if "mass_ratio" in r else ""
        print(f"{r['kind']:4s} {r['element']:7s} n {r['n_around']:3d} ({r['elements']:4d} triangles): "
              f"ratio {r['ratio']:.4f}{extra}")
    return summary


if __name__ == "__main__":
    main()
