"""Force of the assumed-strain variants (issue 12): numpy path against the compiled pass.

Plate 1 x 1 x 0.1 m on N_m x N_m symmetric macro-elements, the bent state of benchmarks/kernels.py,
PlaneStressCorrectedSVK; FNMC-AS, TN1Q-AS, SNQ-AS (ansz-ams1), SNQ-ST (ansz-ams1-st5) and SNQ-RM (ansz-rm-s1). Numpy:
``AssumedStrainKernels(..., backend="numpy").elastic_force`` / ``force_and_tangent``; compiled: the default kernels
(exudyn_ancf_tri.kernels.compiled_assumed), equal to numpy to 1e-12 (tests/test_assumed_strain.py); the
plain FNMC compiled force beside them for scale; force + tangent numpy against compiled.
Best wall times, in this process; writes the "assumed_kernels" section of benchmarks/RESULTS.md.

    python benchmarks/assumed_kernels.py [--nm 4 12] [--repeat 5] [--no-write]
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

from exudyn_ancf_tri import MeshKernels, PlaneStressCorrectedSVK, plate
from exudyn_ancf_tri.kernels import compiled

try:
    from _results import write_section
    from kernels import bent_state, best_of, machine_details
except ImportError:
    from benchmarks._results import write_section
    from benchmarks.kernels import bent_state, best_of, machine_details

VARIANTS = ("FNMC-AS", "TN1Q-AS", "SNQ-AS", "SNQ-ST", "SNQ-RM")
MATERIAL = PlaneStressCorrectedSVK(2.1e6, 0.27, 7860.0)


def measure(name: str, nm: int, repeat: int) -> dict:
    mesh = plate(name, 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
    u = bent_state(mesh) - mesh.q0
    fast = MeshKernels(mesh, MATERIAL)
    ref = MeshKernels(mesh, MATERIAL, backend="numpy")
    out = np.zeros(mesh.n_coordinates)
    fast.elastic_force(u=u, out=out)                     # warm: compilation / cache load, plan
    err = np.abs(out - ref.elastic_force(u=u)).max() / np.abs(out).max()
    tn = best_of(lambda: ref.elastic_force(u=u), repeat)
    tc = best_of(lambda: fast.elastic_force(u=u, out=out), 4 * repeat)
    tk = best_of(lambda: ref.force_and_tangent(u=u), max(2, repeat // 2))
    fast.force_and_tangent(u=u)
    tkc = best_of(lambda: fast.force_and_tangent(u=u), repeat)
    E = mesh.n_elements
    return dict(name=name, nm=nm, E=E, n=mesh.n_coordinates, numpy_ms=1e3 * tn, compiled_ms=1e3 * tc,
                ratio=tn / tc, us_el=1e6 * tc / E, tangent_ms=1e3 * tk, tangent_compiled_ms=1e3 * tkc,
                tangent_ratio=tk / tkc, rel_diff=float(err),
                remedy=fast.remedy)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, nargs="+", default=[4, 12])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-write", action="store_true", help="print only, leave RESULTS.md alone")
    a = ap.parse_args(argv)
    if not compiled.available():
        raise SystemExit("numba is missing: pip install -e . installs it")
    load0 = os.getloadavg()
    rows = []
    for nm in a.nm:
        plain = plate("FNMC", 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
        k = MeshKernels(plain, MATERIAL)
        u = bent_state(plain) - plain.q0
        out = np.zeros(plain.n_coordinates)
        k.elastic_force(u=u, out=out)
        plain_ms = 1e3 * best_of(lambda: k.elastic_force(u=u, out=out), 4 * a.repeat)
        for name in VARIANTS:
            r = measure(name, nm, a.repeat)
            r["plain_ms"] = plain_ms
            rows.append(r)
            print(f"{name:8s} nm {nm:2d} ({r['E']} tri): numpy {r['numpy_ms']:8.2f} ms, compiled {r['compiled_ms']:6.2f} ms "
                  f"({r['ratio']:.1f}x), plain FNMC compiled {plain_ms:.2f} ms; numpy force + tangent "
                  f"{r['tangent_ms']:.0f} -> {r['tangent_compiled_ms']:.1f} ms compiled; max rel. difference {r['rel_diff']:.1e}",
                  flush=True)
    load1 = os.getloadavg()
    lines = ["## Assumed-strain variants: compiled force and tangent (`python benchmarks/assumed_kernels.py`)", "",
             f"Machine: {machine_details()}. Load average (1 min) {load0[0]:.1f} at the start, {load1[0]:.1f} "
             "at the end (shared machine). Plate 1 x 1 x 0.1 m, symmetric macro-elements, bent state, "
             f"PlaneStressCorrectedSVK; best of {a.repeat} (numpy) and {4 * a.repeat} (compiled) calls of "
             "elastic_force; numba's default threads (one below compiled.SERIAL_BELOW elements x points).", "",
             "| variant (remedy) | N_m | triangles | coordinates | numpy force [ms] | compiled force [ms] | ratio "
             "| compiled us/element | plain FNMC compiled [ms] | force + tangent numpy / compiled [ms] | ratio "
             "| max rel. difference (force) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['name']} ({r['remedy']}) | {r['nm']} | {r['E']} | {r['n']} | {r['numpy_ms']:.2f} | "
              f"{r['compiled_ms']:.2f} | {r['ratio']:.1f} | {r['us_el']:.1f} | {r['plain_ms']:.2f} | "
              f"{r['tangent_ms']:.0f} / {r['tangent_compiled_ms']:.1f} | {r['tangent_ratio']:.1f} | {r['rel_diff']:.1e} |"
              for r in rows]
    lines += ["", "A jacobian is rare under modified Newton on the pendulum (4-14 in the 1-s Sec. 9.3 pendulum "
              "against some 3500 force calls) but about 2 per step on the clamped spinning blade, where the "
              "compiled tangent pays (models/spinning_blade.py --element FNMC-AS --end-time 0.3: 15.7 s with "
              "the numpy tangent, 8.1 s with the first compiled pass, 5.5 s with this one (plain FNMC 4.2 s in the same "
              "session), each measured once on this machine)."]
    if not a.no_write:
        write_section("assumed_kernels", "\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
