"""Sec. 9.3 convergence study (Tables 4-8, Figs. 17-24): the flexible pendulum on refined meshes.

Plate 1 x 1 x 0.1 m, E = 2.1e6 Pa, nu = 0.27, rho = 7860, gravity, spherical joints at
A1, A2, T = 1 s; symmetric macro-element meshes N_m = 4 ... 14 (TNL to 16) for the
triangles, 10 x 10, 12 x 12, 14 x 14 for the ANCF rectangle; beyond the paper FNMC-AS (the
assumed-strain variant of issue 12) on N_m = 2 ... 12. GeneralizedAlpha
(rho_inf = 0.9), h = 1e-3 s, outputs every 1e-3 s.

Errors: normalized RMS, sqrt(mean((y - y_ref)^2)) / (max(y_ref) - min(y_ref)) over the
whole history, of the vertical displacement of B and of eps_xx, eps_yy, eps_zz at C:
(a) each element against its own finest mesh (the paper's layout), (b) every element
against the finest FNMC mesh, (c) every element against the finest FNMC-AS mesh. Time-step study: FNMC N_m = 4 at h = 2e-3 ... 2.5e-4.

    python validation/convergence.py            # full: ~40 cases
    python validation/convergence.py --quick    # N_m = 1 ... 3, T = 0.1 s (CI)
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, normalized_rms, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json
from paper_data import REFERENCE_NM, TABLES

TRIANGLES = ["TNL", "SNQ", "TN1", "TN2", "FNMC"]
#: beyond the paper: the assumed-strain variant (issue 12), also a second common reference
ASSUMED = "FNMC-AS"
QUANTITIES = ["B_z", "eps_xx", "eps_yy", "eps_zz"]


def plan(quick: bool) -> dict:
    if quick:
        meshes = {e: [1, 2, 3] for e in TRIANGLES}
        meshes["RECT"] = [2, 3, 4]
        meshes[ASSUMED] = [1, 2, 3]
        T, steps = 0.1, [2e-3, 1e-3, 5e-4]
        ts_nm = 1
    else:
        meshes = {e: [4, 6, 8, 10, 12, 14] for e in TRIANGLES}
        meshes["TNL"] = meshes["TNL"] + [16]
        meshes["RECT"] = [10, 12, 14]
        meshes[ASSUMED] = [2, 4, 6, 8, 10, 12]
        T, steps = 1.0, [2e-3, 1e-3, 5e-4, 2.5e-4]
        ts_nm = 4
    return dict(meshes=meshes, T=T, h=1e-3, steps=steps, ts_nm=ts_nm, write_period=1e-3)


def case_params(element, nm, T, h, write_period):
    return dict(model="flexible", element=element, nm=nm, pattern="symmetric", end_time=T, step=h,
                write_period=write_period, spectral_radius=0.9, sensors=["B", "strain_C"])


def key(element, nm, h):
    return f"{element}-nm{nm:02d}-h{h:.1e}"


def series(case) -> dict:
    B = np.asarray(case["B"])
    E = np.asarray(case["strain_C"])
    return {"t": np.asarray(case["t"]), "B_z": B[:, 2] - B[0, 2],
            "eps_xx": E[:, 0], "eps_yy": E[:, 1], "eps_zz": E[:, 2]}


def errors(case, ref) -> dict:
    a, b = series(case), series(ref)
    return {q: normalized_rms(a[q], b[q], a["t"], b["t"]) for q in QUANTITIES}


def main(argv=None):
    args = _study.parser("convergence", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    p = plan(args.quick)
    cases, cost = {}, {}
    for element, nms in p["meshes"].items():
        for nm in nms:
            k = key(element, nm, p["h"])
            cases[k] = case_params(element, nm, p["T"], p["h"], p["write_period"])
            n_el = nm * nm if element == "RECT" else 8 * nm * nm
            cost[k] = n_el * (3 if element in ("SNQ",) else 2 if element == ASSUMED else 1) * p["T"] / p["h"]
    for h in p["steps"]:
        k = key("FNMC", p["ts_nm"], h)
        cases.setdefault(k, case_params("FNMC", p["ts_nm"], p["T"], h, p["write_period"]))
        cost[k] = 8 * p["ts_nm"] ** 2 * p["T"] / h
    res = run_cases(args, cases, _study.run_pendulum_case, CaseStore(out), cost)

    finest = {e: max(nms) for e, nms in p["meshes"].items()}
    common_ref = res[key("FNMC", finest["FNMC"], p["h"])]
    assumed_ref = res[key(ASSUMED, finest[ASSUMED], p["h"])]
    tables = {}
    for element, nms in p["meshes"].items():
        own = res[key(element, finest[element], p["h"])]
        rows = []
        for nm in nms:
            c = res[key(element, nm, p["h"])]
            m = c["meta"]
            row = dict(nm=nm, elements=m["elements"], coordinates=m["coordinates"],
                       wall_time_s=m["case_wall_time_s"], vs_common=errors(c, common_ref))
            if c is not assumed_ref:
                row["vs_assumed"] = errors(c, assumed_ref)
            if nm != finest[element]:
                row["vs_own"] = errors(c, own)
            rows.append(row)
        tables[element] = rows
    # time step study: against the smallest step; the spatial error of the same mesh for scale
    hs = sorted(p["steps"])
    ts_ref = res[key("FNMC", p["ts_nm"], hs[0])]
    timestep = [dict(h=h, vs_smallest_step=errors(res[key("FNMC", p["ts_nm"], h)], ts_ref)) for h in hs[1:]]
    spatial = errors(res[key("FNMC", p["ts_nm"], p["h"])], common_ref) if p["ts_nm"] != finest["FNMC"] else None

    rates = {el: fitted_rates([(r["elements"], r["vs_own"]) for r in rows if "vs_own" in r])
             for el, rows in tables.items()}
    paper_rates = {el: fitted_rates([(n, dict(zip(QUANTITIES, v))) for n, v in t.items()])
                   for el, t in TABLES.items() if t}
    figures = dict({q: f"history_{q}.png" for q in QUANTITIES}, errors="errors.png", timestep="timestep.png")
    summary = dict(study="convergence", quick=args.quick, plan={k: v for k, v in p.items()},
                   finest=finest, common_reference=f"FNMC N_m = {finest['FNMC']}",
                   second_reference=f"{ASSUMED} N_m = {finest[ASSUMED]}", tables=tables,
                   paper_tables={e: {str(n): v for n, v in t.items()} for e, t in TABLES.items()},
                   paper_reference_nm=REFERENCE_NM, rates=rates, paper_rates=paper_rates, timestep=timestep, timestep_nm=p["ts_nm"],
                   spatial_error_at_timestep_mesh=spatial, figures=figures,
                   total_wall_time_s=sum(c["meta"]["case_wall_time_s"] for c in res.values()),
                   study_wall_clock_s=_study.study_wall_time(out), jobs=args.jobs,
                   setup=dict(solver="GeneralizedAlpha, rho_inf = 0.9, modified Newton, EigenSparse",
                              step=p["h"], end_time=p["T"], pattern="symmetric"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    print_tables(summary)
    return summary


def fitted_rates(pairs) -> dict:
    """Slope p of error ~ (number of elements)^-p, least squares in log-log (np.polyfit)."""
    if len(pairs) < 2:
        return {}
    n = np.log([a for a, _ in pairs])
    return {q: float(-np.polyfit(n, np.log([max(b[q], 1e-300) for _, b in pairs]), 1)[0]) for q in QUANTITIES}


def plot(summary: dict, cases: dict) -> dict:
    """The figures (histories of the finest meshes, errors, time step) from a summary and its
    cases (as run, or ``_study.load_results``): {file name: Figure}."""
    p, res, finest, tables = summary["plan"], cases, summary["finest"], summary["tables"]
    timestep, spatial = summary["timestep"], summary["spatial_error_at_timestep_mesh"]
    plt = pyplot()
    figs = {}
    labels = {"B_z": "vertical displacement of B [m]", "eps_xx": "eps_xx at C", "eps_yy": "eps_yy at C",
              "eps_zz": "eps_zz at C"}
    paper_fig = {"B_z": "17/21", "eps_xx": "18/22", "eps_yy": "19/23", "eps_zz": "20/24"}
    for q in QUANTITIES:
        fig, ax = plt.subplots(figsize=(7, 4))
        for element in [e for e in ["TNL", "SNQ", "TN1", "TN2", "FNMC", ASSUMED, "RECT"] if e in finest]:
            c = res[key(element, finest[element], p["h"])]
            s = series(c)
            ax.plot(s["t"], s[q], label=f"{element} ({c['meta']['elements']} el)",
                    lw=1.6 if element == "FNMC" else 1.0)
        ax.set(xlabel="t [s]", ylabel=labels[q], title=f"Converged meshes (paper Figs. {paper_fig[q]})")
        ax.legend(fontsize=8)
        name = f"history_{q}.png"
        figs[name] = captioned(fig, f"Sec. 9.3 pendulum, symmetric meshes (RECT: square grid), finest mesh of "
                               f"each element; GeneralizedAlpha rho_inf 0.9, h = {p['h']} s, T = {p['T']} s")
    fig, axs = plt.subplots(1, 4, figsize=(18, 4))
    for element, rows in tables.items():
        own = [r for r in rows if "vs_own" in r]
        if own:
            axs[0].loglog([r["elements"] for r in own], [r["vs_own"]["B_z"] for r in own], "o-", label=element)
        rc = [r for r in rows if r["vs_common"]["B_z"] > 0]          # the reference itself is left out
        axs[1].loglog([r["coordinates"] for r in rc], [r["vs_common"]["B_z"] for r in rc], "o-", label=element)
        axs[2].loglog([r["wall_time_s"] for r in rc], [r["vs_common"]["B_z"] for r in rc], "o-", label=element)
        ra = [r for r in rows if "vs_assumed" in r]
        axs[3].loglog([r["coordinates"] for r in ra], [r["vs_assumed"]["B_z"] for r in ra], "o-", label=element)
    axs[3].set(xlabel="coordinates", title=f"against finest {ASSUMED} (N_m = {finest.get(ASSUMED)})")
    axs[0].set(xlabel="elements", ylabel="normalized RMS error of B_z", title="against own finest mesh")
    axs[1].set(xlabel="coordinates", title="against finest FNMC")
    axs[2].set(xlabel="wall time [s]", title="against finest FNMC")
    axs[0].legend(fontsize=8)
    figs["errors.png"] = captioned(fig, f"Normalized RMS error of the vertical displacement of B over 0..{p['T']} s; "
                                   f"GeneralizedAlpha rho_inf 0.9, h = {p['h']} s")
    fig, ax = plt.subplots(figsize=(6, 4))
    for q in QUANTITIES:
        ax.loglog([r["h"] for r in timestep], [r["vs_smallest_step"][q] for r in timestep], "o-", label=f"time error {q}")
        if spatial:
            ax.axhline(spatial[q], ls=":", color=ax.lines[-1].get_color())
    ax.set(xlabel="time step h [s]", ylabel="normalized RMS error", title=f"FNMC N_m = {p['ts_nm']}: time vs space")
    ax.legend(fontsize=7)
    figs["timestep.png"] = captioned(fig, "Solid: against the smallest step; dotted: spatial error of the same "
                                     "mesh against the finest FNMC at h = 1e-3 s")
    return figs


def print_tables(summary):
    for element, rows in summary["tables"].items():
        print(f"\n{element} (against own finest N_m = {summary['finest'][element]}; paper in brackets)")
        paper = summary["paper_tables"].get(element, {})
        for r in rows:
            if "vs_own" not in r:
                continue
            pp = paper.get(str(r["elements"]))
            ours = "  ".join(f"{r['vs_own'][q]:.3e}" + (f" [{pp[i]:.3e}]" if pp else "")
                             for i, q in enumerate(QUANTITIES))
            print(f"  {r['elements']:5d}  {ours}")


if __name__ == "__main__":
    main()
