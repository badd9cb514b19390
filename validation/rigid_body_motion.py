"""Sec. 9.1 rigid-body motion (Fig. 12): the stiff pendulum against the rigid model.

Plate 0.1 x 0.1 x 0.01 m, E = 2.1e9 Pa, nu = 0.27, rho = 7860 kg/m^3, gravity, released
horizontally; every triangle on one asymmetric macro-element (2 triangles) and the ANCF
rectangle (1 element) on spherical joints at A1, A2; the rigid plate on a revolute joint
about A1-A2. GeneralizedAlpha (rho_inf = 0.9), h = 1e-3 s, T = 1 s (quick: 0.25 s).

    python validation/rigid_body_motion.py [--quick]
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

ELEMENTS = ["TNL", "SNQ", "TN1", "TN2", "FNMC", "RECT"]
SEC91 = dict(length=0.1, width=0.1, thickness=0.01, youngs_modulus=2.1e9, poisson=0.27, density=7860.0)


def plot(summary: dict, cases: dict) -> dict:
    """The figure from a summary and its cases (as run, or ``_study.load_results``): {file name: Figure}."""
    plt = pyplot()
    T, h, res = summary["end_time"], summary["step"], cases
    elements = [r["element"] for r in summary["rows"]]
    zr = np.asarray(res["rigid"]["B"])[:, 2]
    fig, ax = plt.subplots(1, 2, figsize=(12, 4))
    t = np.asarray(res["rigid"]["t"])
    ax[0].plot(t, zr, "k*", ms=3, markevery=max(1, len(t) // 60), label="rigid body")
    for e in elements:
        ax[0].plot(t, np.asarray(res[e]["B"])[:, 2], label=e, lw=1)
        ax[1].plot(t, np.asarray(res[e]["B"])[:, 2] - zr, label=e, lw=1)
    ax[0].set(xlabel="t [s]", ylabel="vertical position of B [m]", title="Stiff pendulum (paper Fig. 12)")
    ax[1].set(xlabel="t [s]", ylabel="flexible - rigid [m]", title="deviation from the rigid model")
    ax[0].legend(fontsize=8)
    return {"tip_displacement.png": captioned(
        fig, f"Sec. 9.1 plate; triangles: 1 asymmetric macro-element (2 triangles), RECT: 1 element; "
             f"GeneralizedAlpha rho_inf 0.9, h = {h} s, T = {T} s; rigid: ObjectRigidBody + revolute joint")}


def main(argv=None):
    args = _study.parser("rigid_body_motion", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    T, h = (0.25 if args.quick else 1.0), 1e-3
    base = dict(SEC91, end_time=T, step=h, spectral_radius=0.9, pattern="asymmetric", nm=1)
    cases = {"rigid": dict(base, model="rigid")}
    cases.update({e: dict(base, model="flexible", element=e, sensors=["B", "strain_C", "energy"]) for e in ELEMENTS})
    res = run_cases(args, cases, _study.run_pendulum_case, CaseStore(out))
    zr = np.asarray(res["rigid"]["B"])[:, 2]
    rows = []
    for e in ELEMENTS:
        z = np.asarray(res[e]["B"])[:, 2]
        d = z - zr
        rows.append(dict(element=e, elements=res[e]["meta"]["elements"], coordinates=res[e]["meta"]["coordinates"],
                         max_deviation_m=float(np.abs(d).max()), rms_deviation_m=float(np.sqrt(np.mean(d**2))),
                         max_deviation_over_L=float(np.abs(d).max() / SEC91["length"]),
                         wall_time_s=res[e]["meta"]["case_wall_time_s"]))
    summary = dict(study="rigid_body_motion", quick=args.quick, rows=rows, end_time=T, step=h,
                   figures={"tip": "tip_displacement.png"},
                   total_wall_time_s=sum(c["meta"]["case_wall_time_s"] for c in res.values()),
                   setup=dict(mesh="asymmetric 1x1 (2 triangles); RECT 1 element", solver="GeneralizedAlpha rho_inf 0.9",
                              step=h, end_time=T, paper="explicit Adams-Bashforth 4, dt = 5e-6 s"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        print(f"{r['element']:5s} max |dz| = {r['max_deviation_m']:.3e} m ({100 * r['max_deviation_over_L']:.4f} % of L), "
              f"RMS {r['rms_deviation_m']:.3e} m")
    return summary


if __name__ == "__main__":
    main()
