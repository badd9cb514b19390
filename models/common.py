"""Shared options, runs and outputs of the pendulum models (not part of the package).

Geometry (the paper's figures are lost; the project's definition): plate
0 <= x <= L, 0 <= y <= H, mid-surface z = 0, horizontal and at rest at t = 0,
gravity -z; supports A1 = (0, 0, 0), A2 = (0, H, 0); tip B = (L, 0, 0);
centre C = (L/2, H/2, 0).
"""
from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri import SaintVenantKirchhoff, plate
from exudyn_ancf_tri.results.files import write_json

GRAVITY = (0.0, 0.0, -9.81)
# Sec. 9.3 flexible pendulum
SEC93 = dict(length=1.0, width=1.0, thickness=0.1, youngs_modulus=2.1e6, poisson=0.27, density=7860.0)
# Sec. 9.1 stiff pendulum
SEC91 = dict(length=0.1, width=0.1, thickness=0.01, youngs_modulus=2.1e9, poisson=0.27, density=7860.0)
# Newton's relative residual tolerance of these models (Exudyn's default: 1e-8). Measured with
# benchmarks/newton_policy.py (Sec. 9.3 pendulum, 1 s): z_B's history moves by 3.6e-6 of its range
# at 1e-5, by 3.5e-5 at 3e-5 and 9.8e-5 at 1e-4; force calls per step 6.8 at 1e-8, 4.6 at 1e-5
# (Exudyn's jacobian renewal) and 3.6 with default_settings' renewal. Not a library default: the
# clamped spinning blade moves by 2.6e-3 at 1e-5, a stiff blade on a driven hub by 4.5e-5.
NEWTON_TOLERANCE = 1e-5


def run_script(main) -> None:
    """Run a model's ``main()`` as a command, then hand the interpreter's shutdown nothing to
    collect: numba's compiler objects (some 10^5) make the final garbage collection of a process
    0.13-0.2 s of the main job's 4-5 s; gc.freeze() skips it (measured: exit 0.15 -> 0.02 s).
    Only for a process that ends right after; an importer calls main() itself."""
    import gc
    main()
    gc.freeze()


def points(args) -> dict:
    L, H = args.length, args.width
    return {"A1": (0.0, 0.0, 0.0), "A2": (0.0, H, 0.0), "B": (L, 0.0, 0.0), "C": (L / 2, H / 2, 0.0)}


def parser(description: str, **defaults) -> argparse.ArgumentParser:
    """The options every model shares; ``defaults`` override the Sec. 9.3 values."""
    d = dict(SEC93, element="FNMC", pattern="symmetric", nm=4, end_time=1.0, step=1e-3,
             spectral_radius=0.9)
    d.update(defaults)
    ap = argparse.ArgumentParser(description=description,
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default=d["element"],
                    help="FNMC, TN1, TN2, TNL, SNQ or RECT, or an assumed-strain variant (FNMC-AS, SNQ-ST, ...)")
    ap.add_argument("--strain", default=None,
                    help="assumed-strain remedy of exudyn_ancf_tri.kernels.assumed.REMEDIES for a plain triangle "
                         "(add_plate's strain=), e.g. ansz-ams1")
    ap.add_argument("--pattern", default=d["pattern"], choices=["symmetric", "asymmetric"])
    ap.add_argument("--nm", type=int, default=d["nm"], help="macro-elements per side (RECT: elements per side)")
    ap.add_argument("--length", type=float, default=d["length"], help="L [m]")
    ap.add_argument("--width", type=float, default=d["width"], help="H [m]")
    ap.add_argument("--thickness", type=float, default=d["thickness"], help="W [m]")
    ap.add_argument("--youngs-modulus", type=float, default=d["youngs_modulus"], help="E [Pa]")
    ap.add_argument("--poisson", type=float, default=d["poisson"], help="nu [-]")
    ap.add_argument("--density", type=float, default=d["density"], help="rho [kg/m^3]")
    ap.add_argument("--end-time", type=float, default=d["end_time"], help="T [s]")
    ap.add_argument("--step", type=float, default=d["step"], help="time step h [s]")
    ap.add_argument("--spectral-radius", type=float, default=d["spectral_radius"],
                    help="generalized-alpha rho_inf (1: no numerical damping)")
    ap.add_argument("--write-period", type=float, default=None, help="sensor output period [s] (default: every step)")
    ap.add_argument("--newton-tolerance", type=float, default=d.get("newton_tolerance", NEWTON_TOLERANCE),
                    help="Newton relative (residual) tolerance")
    ap.add_argument("--renew-jacobian-at", type=float, default=None,
                    help="Newton: renew the jacobian when an iteration contracts by less than this "
                         "(default multibody.solve.RENEW_JACOBIAN_AT, 0.25; Exudyn's own: 0.5)")
    ap.add_argument("--solver", default="GeneralizedAlpha",
                    help="Exudyn DynamicSolverType name (explicit ones need pinned supports)")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def material(args) -> SaintVenantKirchhoff:
    return SaintVenantKirchhoff(args.youngs_modulus, args.poisson, args.density)


def plate_mesh(args):
    return plate(args.element, args.length, args.width, args.thickness, nm=args.nm, pattern=args.pattern)


@dataclass
class Run:
    """What a model hands back: the system and the sensors to record."""
    mbs: object
    sensors: dict            # name -> Exudyn sensor index (B, strain_C, energy ...)
    meta: dict


def settings(args):
    import exudyn as exu
    from exudyn_ancf_tri import default_settings
    s = default_settings(args.end_time, args.step, spectral_radius=args.spectral_radius,
                         solver=getattr(exu.DynamicSolverType, args.solver), write_period=args.write_period,
                         newton_tolerance=getattr(args, "newton_tolerance", None),
                         **({"renew_jacobian_at": args.renew_jacobian_at}
                            if getattr(args, "renew_jacobian_at", None) is not None else {}))
    return s


def simulate(run: Run, args) -> dict:
    """Solve, then collect the stored sensor data into the results dictionary.

    On failure the data recorded so far are still written (meta.status says why)
    before the error propagates."""
    from exudyn_ancf_tri import solve_dynamic
    t0 = time.perf_counter()
    status, error = "completed", None
    try:
        solve_dynamic(run.mbs, settings(args))
    except Exception as exc:
        status, error = f"failed: {exc}", exc
    results = collect(run, time.perf_counter() - t0, status)
    if args.out:
        write_json(args.out, results)
    if args.plot and len(results["t"]):
        plot(results, args.plot)
    if error is not None:
        raise error
    return results


def collect(run: Run, wall: float, status: str) -> dict:
    mbs = run.mbs
    out = {}
    for name, s in run.sensors.items():
        data = np.asarray(mbs.GetSensorStoredData(s))
        if data.ndim == 2 and len(data):
            out["t"] = data[:, 0]
            out[name] = data[:, 1:]
        else:
            out.setdefault("t", np.zeros(0))
            out[name] = np.zeros((0, 3))
    out["meta"] = dict(run.meta, wall_time_s=wall, status=status)
    body = getattr(run, "body", None)
    if hasattr(body, "times"):            # a PlateBody: its callbacks' counts and wall time [s]
        t = body.times
        out["meta"]["callbacks"] = dict(force_calls=t.n_force, jacobian_calls=t.n_jacobian, sensor_calls=t.n_sensor,
                                        force_s=t.force, jacobian_s=t.jacobian)
    return out


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m = results["meta"]
    t = np.asarray(results["t"])
    B = np.asarray(results["B"])
    fig, ax = plt.subplots(1, 3 if "strain_C" in results else 2, figsize=(13, 3.8))
    ax[0].plot(t, B[:, 2] - B[0, 2])
    ax[0].set(xlabel="t [s]", ylabel="vertical displacement of B [m]")
    if "strain_C" in results:
        E = np.asarray(results["strain_C"])
        for k, lab in enumerate(["xx", "yy", "zz"]):
            ax[1].plot(t, E[:, k], label=f"eps_{lab}")
        ax[1].set(xlabel="t [s]", ylabel="Green-Lagrange strain at C")
        ax[1].legend()
    en = np.asarray(results["energy"])
    tot = en.sum(axis=1)
    ax[-1].plot(t, tot - tot[0], label="total - total(0)")
    ax[-1].set(xlabel="t [s]", ylabel="energy change [J]")
    ax[-1].legend()
    fig.suptitle(f"{m.get('model')}: {m.get('element')} {m.get('mesh')}, {m.get('coordinates')} coordinates; "
                 f"{m.get('solver')} h = {m.get('step')} s, wall {m.get('wall_time_s', 0):.1f} s", fontsize=9)
    fig.tight_layout()
    from exudyn_ancf_tri.results.files import atomic_path
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
