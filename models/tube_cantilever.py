"""A thin-walled tube (a closed shell) as a cantilever: Exudyn eigenfrequencies and a swing
under gravity, against Euler-Bernoulli beam theory.

Tube: mid-surface radius R, wall thickness h, length L, axis along y, clamped at y = 0 (all
coordinates of the end ring's nodes fixed), gravity -z. The mesh is ``tube(...)``: the
(arc length, y) rectangle wrapped round, its seam tied by coordinate constraints (closed
surfaces need those; explicit solvers therefore refuse this model). The run: the lowest
eigenfrequencies (Exudyn's ComputeODE2Eigenvalues, dense) and a release from the straight
position under gravity; the free end oscillates about the static sag at f1.
Beam theory: f1 = 1.8751^2 / (2 pi) sqrt(E I / (rho A L^4)), sag = rho A g L^4 / (8 E I),
I = pi R^3 h, A = 2 pi R h (thin wall).

    python models/tube_cantilever.py [--element SNQ] [--n-around 8] [--out tube.json --plot tube.png]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np
import exudyn as exu

from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, tube
from exudyn_ancf_tri.results.files import write_json
from models import common


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC", help="FNMC, TN1, TN2, TNL or SNQ")
    ap.add_argument("--radius", type=float, default=0.05, help="mid-surface radius R [m]")
    ap.add_argument("--length", type=float, default=1.0, help="L [m]")
    ap.add_argument("--thickness", type=float, default=0.002, help="wall thickness h [m]")
    ap.add_argument("--n-around", type=int, default=6, help="macro-elements around")
    ap.add_argument("--n-along", type=int, default=5, help="macro-elements along")
    ap.add_argument("--youngs-modulus", type=float, default=70e9, help="E [Pa] (aluminium)")
    ap.add_argument("--poisson", type=float, default=0.3, help="nu [-]")
    ap.add_argument("--density", type=float, default=2700.0, help="rho [kg/m^3]")
    ap.add_argument("--end-time", type=float, default=0.04, help="T [s]")
    ap.add_argument("--step", type=float, default=2e-4, help="time step h [s]")
    ap.add_argument("--spectral-radius", type=float, default=1.0, help="generalized-alpha rho_inf")
    ap.add_argument("--write-period", type=float, default=None)
    ap.add_argument("--newton-tolerance", type=float, default=1e-8)
    ap.add_argument("--solver", default="GeneralizedAlpha")
    ap.add_argument("--no-eigen", action="store_true", help="skip the eigenvalue analysis")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def beam_theory(args) -> dict:
    R, h, L = args.radius, args.thickness, args.length
    I, A = np.pi * R**3 * h, 2 * np.pi * R * h
    EI, mu = args.youngs_modulus * I, args.density * A
    return dict(f1_hz=1.87510407**2 / (2 * np.pi) * np.sqrt(EI / (mu * L**4)), sag_m=mu * 9.81 * L**4 / (8 * EI))


def build(args, mbs=None) -> common.Run:
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    mesh = tube(args.element, args.radius, args.length, args.thickness, args.n_around, args.n_along)
    law = SaintVenantKirchhoff(args.youngs_modulus, args.poisson, args.density)
    body = add_plate(mbs, mesh, law, gravity=common.GRAVITY)
    X = mesh.positions(mesh.q0)
    clamped = np.flatnonzero(np.isclose(X[:, 1], 0.0))
    body.fix_coordinates(np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped]))
    # the free end's node at arc length 0, (R, L, 0): on the neutral axis's level, moving in z
    tip = mesh.node_at([0.0, args.length, 0.0])
    sensors = {"tip": body.add_position_sensor(mesh.straight[tip]), "energy": body.add_energy_sensor()}
    mbs.Assemble()
    meta = dict(model="tube_cantilever", element=mesh.element.name,
                mesh=f"tube {args.n_around} x {args.n_along} symmetric macro-elements, {mesh.n_elements} triangles, "
                     f"{len(mesh.ties)} tied seam nodes", elements=mesh.n_elements, coordinates=mesh.n_coordinates,
                solver=args.solver,
                step=args.step, spectral_radius=args.spectral_radius, end_time=args.end_time,
                mass_kg=body.mass_properties()["mass"], beam=beam_theory(args))
    return common.Run(mbs, sensors, meta)


def eigenfrequencies(mbs, n: int = 6) -> np.ndarray:
    """Lowest ``n`` eigenfrequencies [Hz] of the constrained system (Exudyn, dense)."""
    ev, _ = mbs.ComputeODE2Eigenvalues(default_settings(1.0, 1.0), useSparseSolver=False)
    ev = np.sort(np.asarray(ev))
    return np.sqrt(ev[ev > 1e-12 * ev.max()])[:n] / (2 * np.pi)  # drop zeros Exudyn may list for constraints


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    freqs = None
    if not args.no_eigen:            # on a system of its own: SolveDynamic after the eigen solver fails
        t0 = time.perf_counter()
        freqs = eigenfrequencies(build(args).mbs)
        eigen_wall = time.perf_counter() - t0
    run = build(args)
    if freqs is not None:
        run.meta["eigen_wall_time_s"] = eigen_wall
    results = common.simulate(run, argparse.Namespace(**{**vars(args), "out": None, "plot": None}))
    t, z = np.asarray(results["t"]), np.asarray(results["tip"])[:, 2]
    w = z - z[0]
    results["meta"]["eigenfrequencies_hz"] = None if freqs is None else freqs.tolist()
    # released from the straight shape, the tip swings between 0 and twice the static sag
    results["meta"]["sag_estimate_m"] = float(-(w.max() + w.min()) / 2) if len(w) else None
    beam = run.meta["beam"]
    if args.out:
        write_json(args.out, results)
    if args.plot and len(t):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 3.8))
        fig.subplots_adjust(bottom=0.2)
        ax.plot(t, w, label=f"{run.meta['element']} tip")
        ax.axhline(-beam["sag_m"], color="k", ls="--", label="static sag, beam theory")
        ax.set(xlabel="t [s]", ylabel="vertical tip displacement [m]")
        ax.legend(fontsize=8)
        fig.text(0.01, 0.01, f"{run.meta['mesh']}; {args.solver}, h = {args.step} s", fontsize=7)
        from exudyn_ancf_tri.results.files import atomic_path
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
        plt.close(fig)
    f1 = "-" if freqs is None else f"{freqs[0]:.2f} Hz"
    print(f"{run.meta['mesh']}: f1 {f1} (beam theory {beam['f1_hz']:.2f} Hz); static sag (mid-swing) "
          f"{results['meta']['sag_estimate_m']:.3e} m (static sag, beam theory {beam['sag_m']:.3e} m); "
          f"{results['meta']['status']}, {results['meta']['wall_time_s']:.1f} s")
    return results


if __name__ == "__main__":
    common.run_script(main)
