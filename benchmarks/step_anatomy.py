"""Where a thin steel plate's time step goes: Exudyn's own timers against our callbacks.

Exudyn's implicit solver times its parts (``show.computationTime``; ``mbs.sys["dynamicSolver"].timer``):
ODE2RHS (the residual: our force callback inside), totalJacobian (our jacobian callback inside),
factorization (its sparse LU of the Newton matrix), newtonIncrement (the solves with that LU),
AERHS (the constraint equations), the rest. This script splits ODE2RHS and totalJacobian into our
callbacks' own time (``body.times``) and Exudyn's share (the list <-> array conversion, the
assembly of the object's vector and matrix into the system's), for the model of
benchmarks/feature_costs.py (steel cantilever 0.5 x 0.2 x 0.002 m, clamped, gravity,
GeneralizedAlpha rho_inf 0.8, h = 1e-3 s) and the Sec. 9.3 pendulum (FNMC-AS 2 x 2, 32 triangles).

Variants, each one change:

- ``threads 2``: Exudyn's ``parallel.numberOfThreads = 2`` (our kernels stay on one thread);
- ``two plates``: two cantilevers side by side as two bodies (two callbacks), against
- ``one body``: the same two plates as one mesh (one callback for both).

One process, one thread for our kernels, a warm-up run first; ms per step. Writes the
"step_anatomy" section of benchmarks/RESULTS.md.

    python benchmarks/step_anatomy.py [--steps 100] [--no-write]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

TIMERS = ("ODE2RHS", "totalJacobian", "factorization", "newtonIncrement", "AERHS", "massMatrix",
          "reactionForces", "writeSolution")


def cantilevers(element: str, nm: int, ny: int, copies: int, one_body: bool, steps: int):
    """``copies`` cantilevers 0.5 x 0.2 x 0.002 m side by side (y offset 0.3 m), clamped at x = 0."""
    import exudyn as exu
    from exudyn_ancf_tri import (Mesh, PlaneStressCorrectedSVK, add_plate, clamped_coordinates, default_settings,
                                 nodes_where, plate)
    from exudyn_ancf_tri.meshes.generators import rectangle_triangulation
    mbs = exu.SystemContainer().AddSystem()
    steel = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800.0)
    if one_body:
        pts, cells = rectangle_triangulation(0.5, 0.2, nm, ny, "symmetric")
        pts = np.c_[pts, np.zeros(len(pts))] if pts.shape[1] == 2 else pts
        P = np.concatenate([pts + [0, 0.3 * c, 0] for c in range(copies)])
        T = np.concatenate([cells + c * len(pts) for c in range(copies)])
        meshes = [Mesh.from_arrays(P, T, element, 0.002)]
    else:
        meshes = [plate(element, 0.5, 0.2, 0.002, nm=nm, ny=ny, pattern="symmetric", origin=(0, 0.3 * c, 0))
                  for c in range(copies)]
    bodies = []
    for k, mesh in enumerate(meshes):
        body = add_plate(mbs, mesh, steel, gravity=[0, 0, -9.81], locking_warning=False)
        body.fix_coordinates(clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.isclose(p[:, 0], 0.0))))
        for c in (range(copies) if one_body else [k]):
            body.add_position_sensor([0.5, 0.3 * c, 0.0])                  # each plate's tip
        bodies.append(body)
    mbs.Assemble()
    return mbs, default_settings(steps * 1e-3, 1e-3, spectral_radius=0.8), bodies


def pendulum(steps: int):
    """The Sec. 9.3 pendulum, FNMC-AS on 2 x 2 macro-elements (benchmarks/time_to_accuracy.py's model)."""
    import exudyn as exu
    from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC-AS", 1.0, 1.0, 0.1, nm=2, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    return mbs, default_settings(steps * 1e-3, 1e-3, spectral_radius=0.9), [body]


CASES = {
    "cantilever FNMC 64": lambda s: cantilevers("FNMC", 4, 2, 1, False, s),
    "cantilever FNMC 64, threads 2": lambda s: cantilevers("FNMC", 4, 2, 1, False, s),
    "cantilever FNMC 512": lambda s: cantilevers("FNMC", 16, 4, 1, False, s),
    "cantilever FNMC 512, threads 2": lambda s: cantilevers("FNMC", 16, 4, 1, False, s),
    "cantilever FNMC-AS 64": lambda s: cantilevers("FNMC-AS", 4, 2, 1, False, s),
    "cantilever FNMC-AS 512": lambda s: cantilevers("FNMC-AS", 16, 4, 1, False, s),
    "two plates, 2 x 64, two bodies": lambda s: cantilevers("FNMC", 4, 2, 2, False, s),
    "two plates, 2 x 64, one body": lambda s: cantilevers("FNMC", 4, 2, 2, True, s),
    "pendulum FNMC-AS 32": pendulum,
}


def measure(name: str, steps: int) -> dict:
    from exudyn_ancf_tri import solve_dynamic
    threads = 2 if "threads 2" in name else 1
    for n_steps in (5, steps):                                  # warm-up, then the timed run
        mbs, s, bodies = CASES[name](n_steps)
        s.show.computationTime = True
        s.parallel.numberOfThreads = threads
        t0 = time.perf_counter()
        solve_dynamic(mbs, s, progress=False)
        wall = time.perf_counter() - t0
    timer = mbs.sys["dynamicSolver"].timer
    row = dict(case=name, wall=1e3 * wall / steps, total=1e3 * timer.total / steps,
               force=1e3 * sum(b.times.force for b in bodies) / steps,
               jacobian=1e3 * sum(b.times.jacobian for b in bodies) / steps,
               n_force=sum(b.times.n_force for b in bodies) / steps / len(bodies),
               n_jacobian=sum(b.times.n_jacobian for b in bodies) / steps / len(bodies),
               coordinates=sum(b.mesh.n_coordinates for b in bodies))
    for t in TIMERS:
        row[t] = 1e3 * getattr(timer, t) / steps
    return row


def table(rows, machine: str, steps: int) -> str:
    out = [f"Anatomy of a time step (`python benchmarks/step_anatomy.py --steps {steps}`), ms per step, one "
           f"process, our kernels compiled on one thread, after a warm-up run. Machine: {machine}.",
           "Exudyn's timers: RHS = ODE2RHS (our force callbacks inside: 'ours'), jac = totalJacobian (our "
           "jacobian callback inside), LU = factorization, solve = newtonIncrement, AE = constraints' AERHS; "
           "f / J = force / jacobian callbacks per step and body.", "",
           "| case | coords | wall | Exudyn total | RHS (ours) | jac (ours) | LU | solve | AE | other | f / J |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        named = r["ODE2RHS"] + r["totalJacobian"] + r["factorization"] + r["newtonIncrement"] + r["AERHS"]
        out.append(f"| {r['case']} | {r['coordinates']} | {r['wall']:.2f} | {r['total']:.2f} | "
                   f"{r['ODE2RHS']:.2f} ({r['force']:.2f}) | {r['totalJacobian']:.2f} ({r['jacobian']:.2f}) | "
                   f"{r['factorization']:.2f} | {r['newtonIncrement']:.2f} | {r['AERHS']:.2f} | "
                   f"{r['total'] - named:.2f} | {r['n_force']:.2f} / {r['n_jacobian']:.2f} |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    rows = [measure(c, args.steps) for c in args.cases]
    from _results import machine, write_section
    text = table(rows, machine(), args.steps)
    print(text)
    if not args.no_write:
        write_section("step_anatomy", text)


if __name__ == "__main__":
    main()
