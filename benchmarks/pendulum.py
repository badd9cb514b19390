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
sys.path.insert(0, str(Path(__file__).resolve().parent))

import exudyn as exu
import numpy as np

from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic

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


#: the README's main job before issue 11: numpy kernels, Exudyn's Newton tolerance 1e-8
MAIN_JOB = {"before (numpy kernels, Newton relative 1e-8, jacobian renewed below 2x)": (
                {"EXUDYN_ANCF_TRI_BACKEND": "numpy"}, ["--newton-tolerance", "1e-8", "--renew-jacobian-at", "0.5"]),
            "now (defaults: compiled kernels, relative 1e-5, renewed below 4x)": ({}, [])}


def main_job(repeat: int, folder: Path) -> dict:
    """``python models/flexible_pendulum.py`` (its defaults: 1 s, JSON + figure) as a user runs it,
    before/now alternating ``repeat`` times each; process wall time and the model's own solve
    time, best of the repeats; B's history compared with the first 'before' run."""
    import json
    import os
    import subprocess
    script = Path(__file__).resolve().parents[1] / "models" / "flexible_pendulum.py"
    out = {name: dict(process=[], solve=[]) for name in MAIN_JOB}
    for k in range(repeat):
        for name, (env, extra) in MAIN_JOB.items():
            tag = "before" if name.startswith("before") else "now"
            js, png = folder / f"main_{tag}_{k}.json", folder / f"main_{tag}_{k}.png"
            t0 = time.perf_counter()
            subprocess.run([sys.executable, str(script), "--out", str(js), "--plot", str(png), *extra],
                           env={**os.environ, **env}, check=True, capture_output=True)
            out[name]["process"].append(time.perf_counter() - t0)
            data = json.loads(js.read_text())
            out[name]["solve"].append(data["meta"]["wall_time_s"])
            out[name].setdefault("B", np.asarray(data["B"]))
            out[name].setdefault("energy", np.asarray(data["energy"]))
            out[name].setdefault("callbacks", data["meta"].get("callbacks"))
    return out


def write_main_job(rows: dict, repeat: int) -> str:
    (before, b), (now, n) = rows.items()
    B0, B1 = b["B"], n["B"]
    span = np.ptp(B0, axis=0)
    err = np.abs(B1 - B0).max(axis=0) / np.where(span > 0, span, 1.0)
    e0, e1 = b["energy"].sum(axis=1), n["energy"].sum(axis=1)
    lines = ["## The README's main job (`python benchmarks/pendulum.py --main-job`)", "",
             f"Machine: {machine_text()}; exudyn {exu.__version__}. `python models/flexible_pendulum.py` (Sec. 9.3 "
             "pendulum, FNMC 4 x 4 macro-elements = 128 triangles, 1 s at h = 1e-3 s, GA rho_inf 0.9, sensors B, "
             "strain and stress at C, energy; writes its JSON and figure) in a fresh process each, the two versions "
             f"alternating, best of {repeat}.", "",
             "| version | process wall [s] | solve [s] | force calls / step | jacobians | user-sensor calls |",
             "|---|---|---|---|---|---|"]
    for name, r in rows.items():
        cb = r["callbacks"] or {}
        lines.append(f"| {name} | {min(r['process']):.2f} | {min(r['solve']):.2f} | "
                     f"{cb.get('force_calls', 0) / 1000:.2f} | {cb.get('jacobian_calls', '-')} | {cb.get('sensor_calls', '-')} |")
    lines += ["", f"**{min(b['process']) / min(n['process']):.2f}x faster as a process, "
              f"{min(b['solve']) / min(n['solve']):.2f}x in the solve.** Same answer: B's history (x, y, z) differs by "
              f"{err[0]:.1e}, {err[1]:.1e}, {err[2]:.1e} of its range; the total energy's history by "
              f"{np.abs(e1 - e0).max():.2e} J (kinetic energy reached {b['energy'][:, 0].max():.0f} J).", "",
             "Where it came from: the compiled kernels (issue 11 item 2); the Newton settings (models/common.py: the "
             "pendulum models' relative tolerance 1e-5 instead of Exudyn's 1e-8; default_settings: a jacobian renewed "
             "below 4x contraction; benchmarks/newton_policy.py has each alone); the force "
             "callback without per-call arrays (multibody.callbacks: buffers, no list-to-array temporary, finite check on "
             "the sum); the energy sensor on the compiled strain energy (compiled.compiled_strain_energy) and the "
             "scalar mass matrix."]
    return "\n".join(lines)


def machine_text() -> str:
    try:
        from kernels import machine_details
        return machine_details()
    except ImportError:
        return machine()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--end-time", type=float, default=0.2, help="simulated time per case [s]")
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 8, 12])
    ap.add_argument("--main-job", action="store_true", help="time the README's main job before/now instead")
    ap.add_argument("--repeat", type=int, default=2, help="--main-job: runs of each version")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    if a.main_job:
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            rows = main_job(a.repeat, Path(tmp))
        text = write_main_job(rows, a.repeat)
        if not a.no_write:
            write_section("main_job", text)
        print(text)
        return rows
    rows = []
    for nm in a.nm:
        r = run_case(nm, a.end_time, a.step)
        rows.append(r)
        print(f"N_m={nm:2d} {r['elements']:5d} el {r['coordinates']:6d} coords: {r['per_sim_s']:7.1f} s per "
              f"simulated s, {r['per_step_ms']:6.1f} ms/step; force {r['force']:.2f} s ({r['n_force']} calls), "
              f"jacobian {r['jac']:.2f} s ({r['n_jac']}), solver+rest {r['solver']:.2f} s")
    lines = ["## Flexible pendulum in Exudyn (`python benchmarks/pendulum.py`)", "",
             f"Machine: {machine_text()}; exudyn {exu.__version__}. Sec. 9.3 plate, FNMC, symmetric meshes, "
             f"GeneralizedAlpha rho_inf = 0.9 with modified Newton (multibody.solve.default_settings), h = {a.step} s, EigenSparse; "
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
