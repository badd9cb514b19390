"""Sec. 9.4 continuity (Figs. 26-31): strain and stress at C computed from each of the
8 elements of one symmetric macro-element.

Sec. 9.3 pendulum (1 x 1 x 0.1 m, E = 2.1e6 Pa), one symmetric macro-element of 8
triangles whose common centre node is C; eps_xx, eps_yy, eps_zz and sigma_xx, sigma_yy,
sigma_zz at C (mid-surface) evaluated in every element over time. FNMC as in the paper,
TN1 and TN2, and TNL/SNQ beside them. GeneralizedAlpha rho_inf 0.9, h = 1e-3 s, T = 1 s
(quick: 0.2 s).

    python validation/continuity.py [--quick]
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

ELEMENTS = ["FNMC", "TN1", "TN2", "TNL", "SNQ"]
LABELS = ["eps_xx", "eps_yy", "eps_zz", "sigma_xx", "sigma_yy", "sigma_zz"]


def per_element_sensors(body, P):
    out = {}
    for e in body.elements_at(P["C"]):
        out[f"x_strain_e{e}"] = body.add_strain_sensor(P["C"], element=e)
        out[f"x_stress_e{e}"] = body.add_strain_sensor(P["C"], element=e, quantity="stress")
    return out


def run_case(params):
    return _study.run_pendulum_case(params, extra_sensors=per_element_sensors)


def element_values(case) -> np.ndarray:
    """(8 elements, time, 6 quantities) at C."""
    keys = sorted(k for k in case if k.startswith("x_strain_e"))
    out = []
    for k in keys:
        e = k.split("_e")[-1]
        out.append(np.c_[np.asarray(case[k])[:, :3], np.asarray(case[f"x_stress_e{e}"])[:, :3]])
    return np.array(out)


def plot(summary: dict, cases: dict) -> dict:
    """The figures (FNMC, SNQ: each element's values at C over time) from a summary and its
    cases: {file name: Figure}."""
    T, h, res = summary["end_time"], summary["step"], cases
    spread = {r["element"]: r["max_relative_spread"] for r in summary["rows"]}
    plt = pyplot()
    figs = {}
    for e in ("FNMC", "SNQ"):
        v = element_values(res[e])
        t = np.asarray(res[e]["t"])
        fig, axs = plt.subplots(2, 3, figsize=(14, 6.5))
        for j, ax in enumerate(axs.ravel()):
            for k in range(v.shape[0]):
                ax.plot(t, v[k, :, j], lw=1.0, ls=["-", "--", ":", "-."][k % 4], label=f"element {k + 1}")
            ax.set(xlabel="t [s]", ylabel=LABELS[j] + (" [Pa]" if "sigma" in LABELS[j] else ""))
        axs[0, 0].legend(fontsize=7, ncol=2)
        fig.suptitle(f"{e}: strain and stress at C from each of the 8 elements (paper Figs. 26-31 for FNMC)")
        name = f"continuity_{e}.png"
        figs[name] = captioned(fig, f"Sec. 9.3 plate, 1 symmetric macro-element (8 {e} triangles); "
                               f"GeneralizedAlpha rho_inf 0.9, h = {h} s, T = {T} s; relative spread "
                               f"{spread[e]:.1e}")
    return figs


def main(argv=None):
    args = _study.parser("continuity", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    T, h = (0.2 if args.quick else 1.0), 1e-3
    cases = {e: dict(model="flexible", element=e, nm=1, pattern="symmetric", end_time=T, step=h,
                     spectral_radius=0.9, sensors=["B"]) for e in ELEMENTS}
    res = run_cases(args, cases, run_case, CaseStore(out))
    rows = []
    for e in ELEMENTS:
        v = element_values(res[e])                                  # (8, n_t, 6)
        mean = v.mean(axis=0)
        scale = np.abs(mean).max(axis=0)                            # per quantity
        spread = (v.max(axis=0) - v.min(axis=0)).max(axis=0) / scale
        rows.append(dict(element=e, n_elements_at_C=int(v.shape[0]),
                         relative_spread={q: float(s) for q, s in zip(LABELS, spread)},
                         max_relative_spread=float(spread.max()), peak={q: float(s) for q, s in zip(LABELS, scale)}))
    figs = {e: f"continuity_{e}.png" for e in ("FNMC", "SNQ")}
    summary = dict(study="continuity", quick=args.quick, rows=rows, figures=figs, end_time=T, step=h,
                   total_wall_time_s=sum(c["meta"]["case_wall_time_s"] for c in res.values()),
                   setup=dict(mesh="symmetric 1x1 (8 triangles)", solver="GeneralizedAlpha rho_inf 0.9", step=h,
                              end_time=T, spread="max over time of (max - min over the 8 elements) / max |mean|"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        print(f"{r['element']:5s} largest relative spread at C between the {r['n_elements_at_C']} elements: "
              f"{r['max_relative_spread']:.2e}")
    return summary


if __name__ == "__main__":
    main()
