"""Cost of the materials of issue 24 per call in the kernels: laminates of n plies against the
isotropic PlaneStressCorrectedSVK (goal 5: at most n times its force per element, compiled), and the
hyperelastic laws against SVK.

Mesh: the plate 0.5 x 0.2 x 0.002 m of benchmarks/kernels.py on symmetric macro-elements (8 x 2 = 128
triangles, 16 x 4 = 512), in its bent state (``bent_state``: every strain component non-zero). Laws:
PlaneStressCorrectedSVK(2.1e11, 0.3, 7800); Laminate of n = 1, 2, 4, 8 T300/5208 plies (angles 0, 45,
-45, 90, ... symmetric), 2 Gauss points per ply (an n-ply laminate has n times the isotropic element's
thickness points: the ratio per ply is what the goal bounds); NeoHookean.from_youngs(2.1e11, 0.3, 7800).
Columns: the elastic force and force + tangent, ms per call, fastest of ``--repeat`` calls after a
first call, compiled kernels (the numpy path where a law has no compiled one: said in the column
"path"), one thread (NUMBA_NUM_THREADS=1 is set by this script before numba loads); ``x`` = over the
isotropic law's time on the same mesh, ``x / ply`` = x / n. Writes the "material_costs" section of
benchmarks/RESULTS.md with the machine and the load.

    python benchmarks/material_costs.py [--sizes 128 512] [--repeat 20] [--elements FNMC FNMC-AS] [--no-write]
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from exudyn_ancf_tri import (Laminate, MeshKernels, NeoHookean, OrthotropicElastic, PlaneStressCorrectedSVK, Ply,
                             plate)

try:
    from _results import machine, write_section
    from kernels import bent_state, best_of
except ImportError:
    from benchmarks._results import machine, write_section
    from benchmarks.kernels import bent_state, best_of

SIZES = {128: (8, 2), 512: (16, 4)}
L, W, H = 0.5, 0.2, 0.002
ISOTROPIC = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800.0)
CFRP = OrthotropicElastic(181e9, 10.3e9, 7.17e9, 0.28, 7.17e9, 4.0e9, 1600.0)
ANGLES = {1: (0,), 2: (0, 90), 4: (0, 45, -45, 90), 8: (0, 45, -45, 90, 90, -45, 45, 0)}


def laws() -> dict:
    out = {"PlaneStressCorrectedSVK": (ISOTROPIC, 1)}
    for n, angles in ANGLES.items():
        out[f"Laminate, {n} ply" if n == 1 else f"Laminate, {n} plies"] = (Laminate([Ply(H / n, a, CFRP) for a in angles]), n)
    out["NeoHookean"] = (NeoHookean.from_youngs(2.1e11, 0.3, 7800.0), 1)
    return out


def measure(name, law, plies, triangles, repeat, element="FNMC") -> dict:
    nm, ny = SIZES[triangles]
    mesh = plate(element, L, W, H, nm=nm, ny=ny, pattern="symmetric")
    kern = MeshKernels(mesh, law)
    u = bent_state(mesh) - mesh.q0
    kern.elastic_force(u=u)
    kern.force_and_tangent(u=u)
    compiled_ = kern._compiled_force() if hasattr(kern, "_compiled_force") else kern._use_compiled()
    return dict(law=name, plies=plies, triangles=triangles, points=kern.rule.npoints, element=element,
                path="compiled" if compiled_ else "numpy",
                force=best_of(lambda: kern.elastic_force(u=u), repeat),
                tangent=best_of(lambda: kern.force_and_tangent(u=u), repeat))


def table(rows) -> str:
    load = os.getloadavg()
    out = [f"Machine: {machine()}; NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS')}; load average "
           f"{load[0]:.1f} (1 min) at the end. Plate {L} x {W} x {H} m, bent state; fastest of the calls; "
           "x over the isotropic law on the same element and mesh.",
           "", "| element | triangles | law | points per element | path | force [ms] | x | x / ply | force + tangent [ms] | x | x / ply |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]

    def ref(r):
        return next(x for x in rows if x["triangles"] == r["triangles"] and x["element"] == r["element"]
                    and x["law"] == "PlaneStressCorrectedSVK")
    for r in rows:
        xf, xt = r["force"] / ref(r)["force"], r["tangent"] / ref(r)["tangent"]
        out.append(f"| {r['element']} | {r['triangles']} | {r['law']} | {r['points']} | {r['path']} | {1e3 * r['force']:.3f} | "
                   f"{xf:.2f} | {xf / r['plies']:.2f} | {1e3 * r['tangent']:.2f} | {xt:.2f} | {xt / r['plies']:.2f} |")
    worst = max(x["force"] / ref(x)["force"] / x["plies"] for x in rows if x["law"].startswith("Laminate"))
    out += ["", f"Largest laminate force ratio per ply: {worst:.2f} (goal: at most 1)."]
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=sorted(SIZES), choices=sorted(SIZES))
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--elements", nargs="+", default=["FNMC", "FNMC-AS"])
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    rows = []
    for element in args.elements:
        for triangles in args.sizes:
            for name, (law, plies) in laws().items():
                rows.append(measure(name, law, plies, triangles, args.repeat, element))
                print(f"  {element} {triangles} {name}: force {1e3 * rows[-1]['force']:.3f} ms ({rows[-1]['path']})",
                      file=sys.stderr, flush=True)
    text = table(rows)
    print(text)
    if not args.no_write:
        write_section("material_costs", text)


if __name__ == "__main__":
    main()
