"""Rigid vs flexible plate pendulum (Sec. 9.3 data) side by side, as a gif for the README.

Both plates (1 x 1 x 0.1 m, E = 2.1 MPa, rho = 7860 kg/m^3) start horizontal and swing about
the y axis under gravity: the rigid one (models/rigid_pendulum.py, an ObjectRigidBody on a
revolute joint) and the flexible one (models/flexible_pendulum.py, FNMC plate on spherical
joints at A1, A2). Each run writes Exudyn's solution file; the frames are read back from it
(exudyn_ancf_tri.solution_frames, as Exudyn's SolutionViewer replays them), the rigid pendulum
drawn 2.2 m further along x, and written with exudyn_ancf_tri.results.pictures.animate.

    python models/pendulum_animation.py [--out docs/rigid_vs_flexible_pendulum.gif] [--end-time 1.0]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

from exudyn_ancf_tri import animate, default_settings, solution_frames, solve_dynamic
from models import common, flexible_pendulum, rigid_pendulum

ROOT = Path(__file__).resolve().parents[1]


def run(module, args, folder: Path, name: str, period: float):
    r = module.build(args)
    settings = default_settings(args.end_time, args.step, spectral_radius=args.spectral_radius,
                                newton_tolerance=args.newton_tolerance, solution_file=str(folder / f"{name}.sol"),
                                solution_period=period)
    solve_dynamic(r.mbs, settings)
    return solution_frames(r.mbs, field="von_mises_top")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "rigid_vs_flexible_pendulum.gif"))
    ap.add_argument("--end-time", type=float, default=1.0)
    ap.add_argument("--nm", type=int, default=4)
    ap.add_argument("--fps", type=int, default=12)
    ap.add_argument("--period", type=float, default=0.025, help="frame period [s]")
    a = ap.parse_args(argv)
    args = common.parser("pendulum", nm=a.nm, end_time=a.end_time).parse_args([])
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        times, flexible = run(flexible_pendulum, args, Path(tmp), "flexible", a.period)
        _, rigid = run(rigid_pendulum, args, Path(tmp), "rigid", a.period)
    shift = np.array([2.2, 0.0, 0.0])
    frames = []
    for f_parts, r_parts in zip(flexible, rigid):
        moved = [dict(p, points=p["points"] + shift, ref=p["ref"] + shift, label="rigid") for p in r_parts]
        frames.append([dict(p, label="flexible (FNMC)") for p in f_parts] + moved)
    out = animate(a.out, frames, times, title="flexible (left) and rigid (right) plate pendulum, Sec. 9.3 data",
                  fps=a.fps, dpi=80, view=(28, -40), z_scale=1, size=(7.0, 4.0), zoom=1.5)
    print(f"{len(frames)} frames, {out.stat().st_size / 1e6:.2f} MB -> {out} ({time.perf_counter() - t0:.1f} s)")
    return out


if __name__ == "__main__":
    common.run_script(main)
