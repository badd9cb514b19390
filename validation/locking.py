"""Locking of the fully parameterized plates: shear locking against thickness, Poisson thickness
locking against nu, and the plane-stress-corrected law as a remedy.

A cantilever strip L = 10, b = 1, clamped at x = 0 (all coordinates of its nodes), with a
small end shear P (linear regime: w/L ~ 1e-6) spread over the end nodes; symmetric
macro-elements 20 x 1 (160 triangles; quick: 10 x 1, two thicknesses). Tip deflection against
Euler-Bernoulli beam theory, w_beam = P L^3 / (3 E I), I = b h^3 / 12 (for nu > 0 the
strip lies between the narrow beam, ratio 1, and the wide plate, ratio 1 - nu^2 = 0.91), for
h = L/100, L/300, L/1000, nu = 0 and 0.3, with SVK and with PlaneStressCorrectedSVK, and
for the shear-locking elements with SVK, nu = 0 and the transverse shear energy on a reduced
rule ("svk-reduced-shear": TNL 1 point, TN1/TN2 3 points in-plane; 1 point gives TN1/TN2
spurious modes). Solved by the kernels' Newton method (exudyn_ancf_tri.kernels.statics).

    python validation/locking.py [--quick]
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
L, B, E = 10.0, 1.0, 1.2e6
#: in-plane degree of the reduced transverse-shear rule (x 2 thickness points) per element
REDUCED_SHEAR_DEGREE = {"TNL": 1, "TN1": 2, "TN2": 2}


def run_case(p: dict) -> dict:
    from exudyn_ancf_tri import (MeshKernels, PlaneStressCorrectedSVK, SaintVenantKirchhoff, plate,
                                 triangle_prism_rule)
    from exudyn_ancf_tri.kernels.statics import solve_static
    h, nu = p["h"], p["nu"]
    law = (PlaneStressCorrectedSVK if p["law"] == "corrected" else SaintVenantKirchhoff)(E, nu, 1.0)
    mesh = plate(p["element"], L, B, h, nm=p["nx"], ny=1, pattern="symmetric")
    shear_rule = (triangle_prism_rule(REDUCED_SHEAR_DEGREE[p["element"]], 2)
                  if p["law"] == "svk-reduced-shear" else None)
    kern = MeshKernels(mesh, law, shear_rule=shear_rule)
    X = mesh.straight
    clamped = np.flatnonzero(np.isclose(X[:, 0], 0.0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped])
    I = B * h**3 / 12
    P = 1e-6 * 3 * E * I / L**2                       # beam tip deflection 1e-6 L
    end = np.flatnonzero(np.isclose(X[:, 0], L))
    end = end[np.argsort(X[end, 1])]
    w = np.zeros(len(end))
    dy = np.diff(X[end, 1])
    w[:-1] += dy / 2
    w[1:] += dy / 2
    f = np.zeros(mesh.n_coordinates)
    f[mesh.position_indices[end, 2]] = P * w / w.sum()
    t0 = time.perf_counter()
    q, its = solve_static(kern, mesh.q0, fixed, f)
    tip = np.mean(q[mesh.position_indices[end, 2]] - mesh.q0[mesh.position_indices[end, 2]])
    return dict(params=p, ratio=float(tip / (P * L**3 / (3 * E * I))), iterations=its,
                elements=mesh.n_elements, wall_time_s=time.perf_counter() - t0)


def plot(summary: dict, cases: dict) -> dict:
    """The tip deflection over the beam's against slenderness, per element and law, from a summary
    (the cases are not needed): {file name: Figure}."""
    rows = summary["rows"]
    elements = [e for e in ELEMENTS if any(r["element"] == e for r in rows)]
    variants = list(dict.fromkeys((r["law"], r["nu"]) for r in rows))
    nx = rows[0]["elements"] // 8
    plt = pyplot()
    fig, axs = plt.subplots(1, len(elements), figsize=(3.2 * len(elements), 3.8), sharey=True)
    for ax, e in zip(np.atleast_1d(axs), elements):
        for law, nu in variants:
            rr = sorted((r for r in rows if r["element"] == e and r["law"] == law and r["nu"] == nu),
                        key=lambda r: r["slenderness"])
            if rr:
                ax.semilogx([r["slenderness"] for r in rr], [r["ratio"] for r in rr], "o-", label=f"{law}, nu = {nu}")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.axhline(1 - 0.3**2, color="gray", ls=":", lw=0.8)
        ax.set(title=e, xlabel="L / h", ylim=(0, 1.15))
    np.atleast_1d(axs)[0].set(ylabel="w / w_beam")
    for ax in np.atleast_1d(axs):
        ax.legend(fontsize=6)
    return {"locking.png": captioned(fig, f"cantilever strip L = 10, b = 1, {8 * nx} triangles (symmetric {nx} x 1), "
                                          "small end shear; dotted: 1 - nu^2 (wide-plate bound for nu = 0.3)")}


def main(argv=None):
    args = _study.parser("locking", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    slender = [100, 1000] if args.quick else [100, 300, 1000]
    elements = ["FNMC", "TN2", "TNL"] if args.quick else ELEMENTS
    nx = 10 if args.quick else 20
    variants = [("svk", 0.0), ("svk", 0.3), ("corrected", 0.3), ("svk-reduced-shear", 0.0)]
    cases = {f"{e}-Lh{s}-{law}-nu{nu}": dict(element=e, nx=nx, h=L / s, nu=nu, law=law)
             for e in elements for s in slender for law, nu in variants
             if law != "svk-reduced-shear" or e in REDUCED_SHEAR_DEGREE}
    res = run_cases(args, cases, run_case, CaseStore(out))
    rows = [dict(element=c["params"]["element"], slenderness=round(L / c["params"]["h"]), nu=c["params"]["nu"],
                 law=c["params"]["law"], ratio=c["ratio"], elements=c["elements"]) for c in res.values()]
    summary = dict(study="locking", quick=args.quick, rows=rows, figures={"locking": "locking.png"},
                   setup=dict(mesh=f"symmetric {nx} x 1 ({8 * nx} triangles)", solver="kernels' Newton (linear regime)"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for e in elements:
        line = "; ".join(f"L/h {r['slenderness']} {r['law']} nu {r['nu']}: {r['ratio']:.3f}"
                         for r in rows if r["element"] == e)
        print(f"{e}: {line}")
    return summary


if __name__ == "__main__":
    main()
