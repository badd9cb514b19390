"""Cost of contact per time step (issue 25, goal 5: a 512-triangle plate in contact at most 2x per step
of the same plate without contact).

Plate: FNMC 0.4 x 0.4 x 0.01 m, E 1e8, nu 0.3, rho 1000 (the issue's plate), symmetric macro-elements
(4 x 4 = 128 triangles, 8 x 8 = 512), gravity, GeneralizedAlpha at ``default_settings`` (h = 1e-4 s,
``--steps`` steps), our kernels compiled on one thread (NUMBA_NUM_THREADS=1 set before numba loads).
Rows, each the same plate and start:

* ``free``: no contact object; the plate starts 1 mm above z = 0 and falls the whole run;
* ``contact, far``: a ground ``Plane`` 1 m below: the contact object and its callbacks, no contact;
* ``contact, landing``: the ground at z = 0 (default stiffness and damping, friction 0.3, points on
  both faces at the nodes): the plate lands within the run (1 mm fall: 14 ms) and lies on it;
* ``contact, resting``: the plate's bottom face starts on the ground, at rest (every bottom point
  touches through the run): it sinks into its contact springs (1e-4 h) and settles within the run;
* ``free, later``: ``free`` timed over steps ``--settle`` to ``--settle`` + ``--steps`` of its run, the
  reference of the two rows below (a whole run's time includes the solve's start: the first jacobian and
  its factorization, about 0.7 ms a step at 512 triangles over 200 steps);
* ``contact, settled``: the resting start, timed over the ``--steps`` steps after ``--settle`` steps
  (default 400, 40 ms) of one run: the plate at rest on the ground, with the jacobian renewal rule
  (:mod:`~exudyn_ancf_tri.multibody.jacobian_renewal`) as it stands by then;
* ``contact, sliding``: as ``settled``, the plate set sliding at 0.5 m/s along x at the start (friction
  0.3 slows it by 2.9 m/s^2: it slides through the run).

ms / step: wall time of ``solve_dynamic`` / steps, the fastest of ``--repeat`` interleaved runs after a
warm-up run of each; x: over ``free`` of the same size (``free, later`` for the rows timed after
``--settle`` steps); f / J: the plate's force / jacobian callbacks
per step; ms / Newton iteration: ms / step over f; contact ms: time in the contact law's force and
jacobian per step (measured around them here).
Writes the "contact_costs" section of benchmarks/RESULTS.md with the machine and the load.

    python benchmarks/contact_costs.py [--sizes 128 512] [--steps 200] [--repeat 3] [--spectral-radius 1]
                                       [--settle 400] [--step 1e-4] [--section contact_costs] [--no-write]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

try:
    from _results import machine, write_section
except ImportError:
    from benchmarks._results import machine, write_section

SIZES = {128: 4, 512: 8}
L, H, H_STEP = 0.4, 0.01, 1e-4
ROWS = ("free", "contact, far", "contact, landing", "contact, resting", "free, later", "contact, settled",
        "contact, sliding")
WINDOWED = ("free, later", "contact, settled", "contact, sliding")   # timed after --settle steps of the run
SLIDE = 0.5                                                 # m/s, the sliding row's start


def build(row: str, triangles: int, steps: int, rho: float = 1.0):
    """(mbs, settings, body, contact or None, timer [s]) of one row's model."""
    import exudyn as exu
    from exudyn_ancf_tri import Plane, PlaneStressCorrectedSVK, add_contact, add_plate, default_settings, plate
    nm = SIZES[triangles]
    z = 0.5 * H + (0.0 if row in ("contact, resting",) + WINDOWED else 1e-3)   # mid-surface height
    mesh = plate("FNMC", L, L, H, nm=nm, ny=nm, pattern="symmetric", origin=(0.0, 0.0, z))
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(1e8, 0.3, 1000.0), gravity=[0, 0, -9.81],
                     locking_warning=False)
    if row == "contact, sliding":
        body.set_rigid_body_velocity(v0=(SLIDE, 0.0, 0.0))
    contact, timer = None, [0.0]
    if not row.startswith("free"):
        ground = Plane([0, 0, -1.0 if row == "contact, far" else 0.0], [0, 0, 1])
        contact = add_contact(body, ground, friction=0.3)
        law = contact.law
        for attr in ("force", "force_and_jacobian"):             # the callbacks' work, timed
            fn = getattr(law, attr)

            def timed(*args, _fn=fn, **kwargs):
                t0 = time.perf_counter()
                try:
                    return _fn(*args, **kwargs)
                finally:
                    timer[0] += time.perf_counter() - t0
            setattr(law, attr, timed)
    mbs.Assemble()
    return mbs, default_settings(steps * H_STEP, H_STEP, solution_file=False, spectral_radius=rho), body, contact, timer


def window(mbs, body, timer, start: float) -> dict:
    """Records (perf_counter, force / jacobian calls, contact time) when the run reaches t = ``start``
    [s], by a PreStepUserFunction (solve_dynamic chains its own progress lines after it)."""
    mark = {}

    def pre_step(mbs_, t):
        if not mark and t >= start - 0.5 * H_STEP:
            mark.update(t0=time.perf_counter(), f=body.times.n_force, J=body.times.n_jacobian, c=timer[0])
        return True
    mbs.SetPreStepUserFunction(pre_step)
    return mark


def measure(sizes, steps: int, repeat: int, rho: float = 1.0, settle: int = 400) -> list[dict]:
    import numba
    numba.set_num_threads(1)
    from exudyn_ancf_tri import solve_dynamic
    best = {}
    for triangles in sizes:
        for row in ROWS[:4]:                                      # warm-up: compile, first calls
            mbs, settings, *_ = build(row, triangles, 5, rho)
            solve_dynamic(mbs, settings, progress=False)
        for _ in range(repeat):
            for row in ROWS:
                first = settle if row in WINDOWED else 0
                mbs, settings, body, contact, timer = build(row, triangles, first + steps, rho)
                mark = window(mbs, body, timer, first * H_STEP) if first else {}
                t0 = time.perf_counter()
                solve_dynamic(mbs, settings, progress=False)
                end = time.perf_counter()
                t0, f0, J0, c0 = (mark["t0"], mark["f"], mark["J"], mark["c"]) if first else (t0, 0, 0, 0.0)
                r = dict(row=row, triangles=triangles, ms=1e3 * (end - t0) / steps,
                         f=(body.times.n_force - f0) / steps, J=(body.times.n_jacobian - J0) / steps,
                         contact_ms=1e3 * (timer[0] - c0) / steps,
                         active=contact.n_active() if contact is not None else 0,
                         points=len(contact.law.points) if contact is not None else 0)
                if (row, triangles) not in best or r["ms"] < best[row, triangles]["ms"]:
                    best[row, triangles] = r
            print(f"  round done: {triangles} triangles", file=sys.stderr, flush=True)
    return [best[row, t] for t in sizes for row in ROWS]


def table(rows, steps: int, repeat: int, rho: float = 1.0, settle: int = 400) -> str:
    load = os.getloadavg()
    out = [f"Per-step cost of contact (`python benchmarks/contact_costs.py --steps {steps} --repeat {repeat}"
           f"{'' if rho == 1.0 else f' --spectral-radius {rho:g}'}{'' if settle == 400 else f' --settle {settle}'}"
           f"{'' if H_STEP == 1e-4 else f' --step {H_STEP:g}'}`), "
           f"fastest of {repeat} interleaved runs after a warm-up, one thread. Machine: {machine()}; load average "
           f"{load[0]:.1f} (1 min) at the end.",
           f"FNMC plate {L} x {L} x {H} m, E 1e8, rho 1000, gravity, GeneralizedAlpha default_settings (spectral radius "
           f"{rho:g}), h = {H_STEP} s; "
           "ground Plane, default penalty stiffness and damping, friction 0.3, points on both faces at the nodes; "
           f"'settled', 'sliding' ({SLIDE} m/s at the start): steps {settle} to {settle + steps} of one run from the "
           "resting start.",
           "", "| triangles | row | ms / step | x free | f / J | ms / Newton iteration | x free | contact ms / step | "
               "points (active at the end) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ref = "free, later" if r["row"] in WINDOWED else "free"      # the same steps of a run
        free = next(x for x in rows if x["triangles"] == r["triangles"] and x["row"] == ref)
        it, it0 = r["ms"] / r["f"], free["ms"] / free["f"]
        out.append(f"| {r['triangles']} | {r['row']} | {r['ms']:.2f} | {r['ms'] / free['ms']:.2f} | "
                   f"{r['f']:.2f} / {r['J']:.2f} | {it:.2f} | {it / it0:.2f} | {r['contact_ms']:.2f} | "
                   f"{r['points']} ({r['active']}) |")
    out += ["", "f: force callbacks per step = Newton iterations (and the residual checks); a plate in free fall "
            "needs the fewest (its motion is what the predictor extrapolates), one resting on contact springs more "
            "(it vibrates on them): 'x free' per step is both effects, per Newton iteration the cost of the "
            "contact evaluation itself."]
    return "\n".join(out)


def main(argv=None):
    global H_STEP
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=sorted(SIZES), choices=sorted(SIZES))
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--spectral-radius", type=float, default=1.0, help="GeneralizedAlpha rho_inf of every row")
    ap.add_argument("--settle", type=int, default=400, help="steps before the 'settled' row's timed ones")
    ap.add_argument("--step", type=float, default=H_STEP, help="time step h [s] of every row")
    ap.add_argument("--section", default="contact_costs", help="the RESULTS.md section written")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    rho = args.spectral_radius
    H_STEP = args.step
    text = table(measure(args.sizes, args.steps, args.repeat, rho, args.settle), args.steps, args.repeat, rho,
                 args.settle)
    print(text)
    if not args.no_write:
        write_section(args.section, text)


if __name__ == "__main__":
    main()
