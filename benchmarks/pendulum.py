"""Wall time of the Sec. 9.3 flexible pendulum in Exudyn, split into callbacks and solver.

Plate 1 x 1 x 0.1 m, E = 2.1e6 Pa, nu = 0.27, rho = 7860 kg/m^3, spherical joints at
A1, A2, gravity; FNMC on symmetric meshes with 128, 512 and 1152 triangles (N_m = 4, 8,
12); GeneralizedAlpha (rho_inf = 0.9, modified Newton), h = 1e-3 s, EigenSparse. One
position sensor only. Writes the "pendulum" section of benchmarks/RESULTS.md.

    python benchmarks/pendulum.py [--end-time 0.2] [--nm 4 8 12]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu

from exudyn_ancf_tri import SaintVenantKirchhoff, plate
from exudyn_ancf_tri.exudyn_bridge import add_plate, default_settings, solve_dynamic

try:
    from _results import machine, write_section
except ImportError:
    from benchmarks._results import machine, write_section


def run_case(nm: int, end_time: float, step: float, element: str = "FNMC") -> dict:
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate(element, 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    sB = body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    s = default_settings(end_time, step, spectral_radius=0.9)
    t0 = time.perf_counter()
    solve_dynamic(mbs, s)
    wall = time.perf_counter() - t0
    steps = s.timeIntegration.numberOfSteps
    tm = body.times
    hist = mbs.GetSensorStoredData(sB)
    return dict(element=element, nm=nm, elements=mesh.n_elements, coordinates=mesh.n_coordinates,
                steps=steps, wall=wall, per_sim_s=wall / end_time, per_step_ms=1e3 * wall / steps,
                force=tm.force, n_force=tm.n_force, jac=tm.jacobian, n_jac=tm.n_jacobian,
                solver=wall - tm.force - tm.jacobian, zB=float(hist[-1, 3]), t=hist[:, 0], zB_history=hist[:, 3])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--end-time", type=float, default=0.2, help="simulated time per case [s]")
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 8, 12])
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    rows = []
    for nm in a.nm:
        r = run_case(nm, a.end_time, a.step)
        rows.append(r)
        print(f"N_m={nm:2d} {r['elements']:5d} el {r['coordinates']:6d} coords: {r['per_sim_s']:7.1f} s per "
              f"simulated s, {r['per_step_ms']:6.1f} ms/step; force {r['force']:.2f} s ({r['n_force']} calls), "
              f"jacobian {r['jac']:.2f} s ({r['n_jac']}), solver+rest {r['solver']:.2f} s")
    lines = ["## Flexible pendulum in Exudyn (`python benchmarks/pendulum.py`)", "",
             f"Machine: {machine()}; exudyn {exu.__version__}. Sec. 9.3 plate, FNMC, symmetric meshes, "
             f"GeneralizedAlpha rho_inf = 0.9 with modified Newton, h = {a.step} s, EigenSparse; "
             f"simulated {a.end_time} s per case and scaled to 1 s.", "",
             "| triangles | coordinates | wall s per simulated s | ms per step | force callback s (calls) "
             "| jacobian callback s (calls) | Exudyn solver and rest s | z_B(T) m |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['elements']} | {r['coordinates']} | {r['per_sim_s']:.1f} | {r['per_step_ms']:.1f} | "
              f"{r['force']:.2f} ({r['n_force']}) | {r['jac']:.2f} ({r['n_jac']}) | {r['solver']:.2f} | {r['zB']:.5f} |"
              for r in rows]
    lines += ["", "For scale (../shared/EXUDYN_NOTES.md): Exudyn's native C++ ObjectANCFThinPlate "
              "(rectangles) needs 4.5 s for 1 s on a 4 x 4 mesh and 24.9 s on 8 x 8, full integration."]
    if not a.no_write:
        write_section("pendulum", "\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
