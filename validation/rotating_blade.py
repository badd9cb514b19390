"""Centrifugal stiffening of a blade clamped to a driven hub, against rotating-beam theory.

models/spinning_blade.py (steel blade 0.5 x 0.2 x 0.002 m, hub radius 0.1 m, FNMC 5 x 2
symmetric macro-elements = 80 triangles, PlaneStressCorrectedSVK, prescribed hub speed ramped
over 0.5 s, GeneralizedAlpha rho_inf 0.9, h = 1e-3 s, 1.5 s) at hub speeds Omega = 0, 15, 30,
45 rad/s. Per run: the tip's flap frequency omega_f and mean gravity sag, fitted over the last
1 s. Against the rotating Euler-Bernoulli cantilever (EI = E h^3 c / (12 (1 - nu^2)), the
centrifugal tension of the spinning blade, 40 Hermite elements: models.spinning_blade.rotating_beam):
omega_f / beam, sag / beam, the same against the beam calibrated to the plate's own non-rotating
flap frequency (EI_eff = D c (omega_f(0) / omega_beam(0))^2: a 0.2 x 0.5 plate lies between the wide
plate D c and the narrow beam E h^3 c / 12), and the Southwell coefficient K = (omega_f^2 - omega_f(0)^2) / Omega^2
measured from the plate runs (it does not depend on EI) against the beam's (1.193 + 1.571 r / L).
Quick: 3 x 1 macro-elements, Omega = 0 and 30, 0.6 s (spin-up 0.2 s, fit over the last 0.35 s).

    python validation/rotating_blade.py [--quick]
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


def case_args(p: dict):
    from models import spinning_blade
    return spinning_blade.parser().parse_args(
        ["--omega", str(p["omega"]), "--nm", str(p["nm"]), "--end-time", str(p["end_time"]),
         "--spin-up", str(p["spin_up"]), "--fit-window", str(p["window"]), "--step", str(p["step"])])


def run_case(p: dict) -> dict:
    from models import spinning_blade
    t0 = time.perf_counter()
    res = spinning_blade.main(["--omega", str(p["omega"]), "--nm", str(p["nm"]), "--end-time", str(p["end_time"]),
                               "--spin-up", str(p["spin_up"]), "--fit-window", str(p["window"]),
                               "--step", str(p["step"])])
    m = res["meta"]
    return dict(params=p, flap_frequency=m["fit"]["flap_frequency"], sag=m["fit"]["sag"],
                beam=m.get("beam_theory"), mesh=m["mesh"], elements=m["elements"], status=m["status"],
                t=np.asarray(res["t"])[::5].tolist(), tip_z=np.asarray(res["tip"])[::5, 2].tolist(),
                wall_time_s=time.perf_counter() - t0)


def cases(quick: bool) -> dict:
    if quick:
        base = dict(nm=3, end_time=0.6, spin_up=0.2, window=0.35, step=1e-3)
        omegas = [0.0, 30.0]
    else:
        base = dict(nm=5, end_time=1.5, spin_up=0.5, window=1.0, step=1e-3)
        omegas = [0.0, 15.0, 30.0, 45.0]
    return {f"omega{w:g}": dict(base, omega=w) for w in omegas}


def summarize(results: dict) -> dict:
    from models import spinning_blade
    runs = sorted(results.values(), key=lambda r: r["params"]["omega"])
    base = runs[0]
    assert base["params"]["omega"] == 0.0
    args0 = case_args(base["params"])
    beam0 = spinning_blade.beam_of(args0, omega=0.0)
    # the beam calibrated to the plate's own non-rotating flap frequency: EI_eff = D c (w0 / w0_beam)^2
    c, h, E, nu = args0.width, args0.thickness, args0.youngs_modulus, args0.poisson
    EI_eff = E * h**3 * c / (12 * (1 - nu**2)) * (base["flap_frequency"] / beam0["flap_frequency"]) ** 2
    rows = []
    for r in runs:
        w = r["params"]["omega"]
        beam = spinning_blade.beam_of(args0, omega=w)
        cal = spinning_blade.rotating_beam(args0.length, args0.hub_radius, EI_eff, args0.density * c * h, w)
        row = dict(omega=w, flap_frequency=r["flap_frequency"], beam_flap_frequency=beam["flap_frequency"],
                   ratio_flap=r["flap_frequency"] / beam["flap_frequency"], sag=r["sag"], beam_sag=beam["sag"],
                   ratio_sag=r["sag"] / beam["sag"], stiffening_sag=r["sag"] / base["sag"],
                   beam_stiffening_sag=beam["sag"] / beam0["sag"],
                   calibrated_flap_frequency=cal["flap_frequency"], ratio_flap_calibrated=r["flap_frequency"] / cal["flap_frequency"],
                   calibrated_sag=cal["sag"], ratio_sag_calibrated=r["sag"] / cal["sag"],
                   wall_time_s=r["wall_time_s"])
        if w > 0:
            row["southwell"] = (r["flap_frequency"] ** 2 - base["flap_frequency"] ** 2) / w ** 2
            row["beam_southwell"] = beam["southwell"]
        rows.append(row)
    EI_Dc = E * h**3 * c / (12 * (1 - nu**2))
    return dict(EI_plate_over_Dc=EI_eff / EI_Dc,
                beam=dict(length=args0.length, hub_radius=args0.hub_radius, mass_per_length=args0.density * c * h,
                          EI_Dc=EI_Dc, EI_calibrated=EI_eff),
                setup=dict(mesh=base["mesh"], elements=base["elements"], element="FNMC",
                           law="PlaneStressCorrectedSVK", solver="GeneralizedAlpha rho_inf 0.9",
                           step=base["params"]["step"], end_time=base["params"]["end_time"],
                           spin_up=base["params"]["spin_up"], fit_window=base["params"]["window"]),
                rows=rows)


def plot(summary: dict, cases: dict | None = None) -> dict:
    """The figure (flap frequency and sag against hub speed, plate and rotating beam) from a
    summary (the cases are not needed): {file name: Figure}."""
    from models import spinning_blade
    plt = pyplot()
    rows = summary["rows"]
    om = np.array([r["omega"] for r in rows])
    geo = summary["beam"]
    grid = np.linspace(0.0, om.max(), 46)
    curves = {label: [spinning_blade.rotating_beam(geo["length"], geo["hub_radius"], EI, geo["mass_per_length"], w)
                      for w in grid]
              for label, EI in (("rotating beam, EI = D c", geo["EI_Dc"]),
                                ("rotating beam, calibrated EI", geo["EI_calibrated"]))}
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    fig.subplots_adjust(bottom=0.25, wspace=0.3)
    for (label, c), ls in zip(curves.items(), ("k--", "k-")):
        ax[0].plot(grid, [b["flap_frequency"] for b in c], ls, lw=1, label=label)
        ax[1].plot(grid, [1e3 * b["sag"] for b in c], ls, lw=1, label=label)
    ax[0].plot(om, [r["flap_frequency"] for r in rows], "o", label="plate (fit)")
    ax[1].plot(om, np.array([r["sag"] for r in rows]) * 1e3, "o", label="plate (mean tip z)")
    ax[0].set(xlabel="hub speed [rad/s]", ylabel="flap frequency [rad/s]")
    ax[1].set(xlabel="hub speed [rad/s]", ylabel="gravity sag of the tip [mm]")
    for a in ax:
        a.legend(fontsize=8)
    s = summary["setup"]
    return {"stiffening.png": captioned(
        fig, f"spinning blade: {s['element']} {s['mesh']}, {s['law']}; {s['solver']}, h = {s['step']} s, "
             f"T = {s['end_time']} s, fit over the last {s['fit_window']} s")}


def main(argv=None) -> dict:
    ap = _study.parser("rotating_blade", __doc__.split("\n")[0])
    args = ap.parse_args(argv)
    folder = results_dir(args)
    store = CaseStore(folder)
    results = run_cases(args, cases(args.quick), run_case, store)
    summary = summarize(results)
    summary.update(study="rotating_blade", quick=args.quick, figures={"stiffening": "stiffening.png"})
    write_json(folder / "summary.json", summary)
    save_figures(plot(summary), folder)
    for r in summary["rows"]:
        k = f", Southwell {r['southwell']:.3f} (beam {r['beam_southwell']:.3f})" if "southwell" in r else ""
        print(f"Omega {r['omega']:5.1f} rad/s: flap {r['flap_frequency']:.3f} rad/s ({r['ratio_flap']:.4f} of beam), "
              f"sag {r['sag']:.4e} m ({r['ratio_sag']:.4f} of beam); calibrated beam: flap {r['ratio_flap_calibrated']:.4f}, "
              f"sag {r['ratio_sag_calibrated']:.4f}{k}")
    return summary


if __name__ == "__main__":
    main()
