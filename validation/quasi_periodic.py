"""Sec. 9.5 quasi-periodic motion (Figs. 32-35): the stiffer pendulum over 10 s.

Sec. 9.3 plate with E = 2.1e7 Pa, one symmetric macro-element of 8 FNMC (and TN1, TN2)
triangles, T = 10 s (quick: 1 s); vertical displacement of B and strains at C, their
amplitude spectra (Hann window), and the energy balance (kinetic + gravity potential +
strain). GeneralizedAlpha with rho_inf = 1 (no numerical damping), h = 1e-3 s.

    python validation/quasi_periodic.py [--quick]
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

ELEMENTS = ["FNMC", "TN1", "TN2"]


def spectrum(t, y):
    """Amplitude spectrum (f [Hz], |Y|) of y(t) sampled uniformly, mean removed, Hann window."""
    y = np.asarray(y) - np.mean(y)
    w = np.hanning(len(y))
    Y = np.abs(np.fft.rfft(y * w)) * 2 / w.sum()
    return np.fft.rfftfreq(len(y), t[1] - t[0]), Y


def peaks(f, Y, count=4, floor=0.02):
    """The ``count`` largest local maxima above ``floor`` x the largest, as (f, amplitude)."""
    i = np.flatnonzero((Y[1:-1] > Y[:-2]) & (Y[1:-1] >= Y[2:])) + 1
    i = i[Y[i] > floor * Y.max()]
    i = i[np.argsort(-Y[i])][:count]
    return sorted((float(f[k]), float(Y[k])) for k in i)


NAMES = ["B_z [m]", "eps_xx at C", "eps_yy at C", "eps_zz at C"]


def signals(case: dict):
    """(t [s], [B_z - B_z(0) [m], eps_xx, eps_yy, eps_zz at C]) of one case."""
    t = np.asarray(case["t"])
    B, E = np.asarray(case["B"]), np.asarray(case["strain_C"])
    return t, [B[:, 2] - B[0, 2], E[:, 0], E[:, 1], E[:, 2]]


def plot(summary: dict, cases: dict) -> dict:
    """The figures (histories and spectra, energy balance) from a summary and its cases:
    {file name: Figure}."""
    T, h, res = summary["end_time"], summary["step"], cases
    elements = [r["element"] for r in summary["rows"]]
    plt = pyplot()
    fig, axs = plt.subplots(4, 2, figsize=(13, 11))
    for e in elements:
        t, sig = signals(res[e])
        for j, (name, y) in enumerate(zip(NAMES, sig)):
            axs[j, 0].plot(t, y, lw=0.8, label=e)
            f, Y = spectrum(t, y)
            axs[j, 1].semilogy(f, Y + 1e-30, lw=0.8, label=e)
            axs[j, 0].set(xlabel="t [s]", ylabel=name)
            axs[j, 1].set(xlabel="frequency [Hz]", ylabel="amplitude", xlim=(0, 12))
    axs[0, 0].legend(fontsize=8)
    axs[0, 0].set_title("time histories (paper Figs. 32-35: FNMC)")
    axs[0, 1].set_title("amplitude spectra")
    figs = {"quasi_periodic.png": captioned(fig, f"Sec. 9.5: 1 x 1 x 0.1 m, E = 2.1e7 Pa, 1 symmetric macro-element "
                                                 f"(8 triangles); GeneralizedAlpha rho_inf 1, h = {h} s, T = {T} s")}
    fig, ax = plt.subplots(figsize=(7, 4))
    for e in elements:
        en = np.asarray(res[e]["energy"])
        ax.plot(res[e]["t"], en.sum(axis=1) - en.sum(axis=1)[0], label=e)
    ax.set(xlabel="t [s]", ylabel="total energy - initial [J]", title="energy balance")
    ax.legend()
    figs["energy.png"] = captioned(fig, f"kinetic + gravity potential + strain energy; GeneralizedAlpha rho_inf 1, "
                                        f"h = {h} s")
    return figs


def main(argv=None):
    args = _study.parser("quasi_periodic", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    T, h = (1.0 if args.quick else 10.0), 1e-3
    cases = {e: dict(model="flexible", element=e, nm=1, pattern="symmetric", youngs_modulus=2.1e7,
                     end_time=T, step=h, spectral_radius=1.0, sensors=["B", "strain_C", "energy"])
             for e in ELEMENTS}
    res = run_cases(args, cases, _study.run_pendulum_case, CaseStore(out))
    rows = []
    for e in ELEMENTS:
        c = res[e]
        t, sig = signals(c)
        en = np.asarray(c["energy"])
        total = en.sum(axis=1)
        row = dict(element=e, energy_drift_J=float(np.abs(total - total[0]).max()),
                   kinetic_max_J=float(en[:, 0].max()),
                   relative_energy_drift=float(np.abs(total - total[0]).max() / en[:, 0].max()),
                   wall_time_s=c["meta"]["case_wall_time_s"], peaks={})
        for name, y in zip(NAMES, sig):
            f, Y = spectrum(t, y)
            row["peaks"][name] = peaks(f, Y)
            base = row["peaks"][name][0][0] if row["peaks"][name] else f[1]
            high = f > 2.5 * base                        # above the swing and its first harmonic
            row.setdefault("elastic_peaks", {})[name] = peaks(f[high], Y[high], count=3, floor=0.0)
            row.setdefault("elastic_over_swing", {})[name] = [p_[0] / base for p_ in row["elastic_peaks"][name]]
        rows.append(row)
    figs = {"histories": "quasi_periodic.png", "energy": "energy.png"}
    summary = dict(study="quasi_periodic", quick=args.quick, rows=rows, figures=figs, end_time=T, step=h,
                   total_wall_time_s=sum(c["meta"]["case_wall_time_s"] for c in res.values()),
                   setup=dict(mesh="symmetric 1x1 (8 triangles)", solver="GeneralizedAlpha rho_inf 1.0", step=h,
                              end_time=T, E=2.1e7))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        pk = ", ".join(f"{f:.2f}" for f, _ in r["peaks"]["B_z [m]"])
        el = ", ".join(f"{f:.2f}" for f, _ in r["elastic_peaks"]["eps_xx at C"])
        print(f"{r['element']:5s} energy drift {r['relative_energy_drift']:.1e} of max kinetic; B_z peaks at {pk} Hz; "
              f"eps_xx elastic lines at {el} Hz")
    return summary


if __name__ == "__main__":
    main()
