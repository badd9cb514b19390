"""Per-frame cost of the output (VTU frames, pictures, shell results) for every element and
assumed-strain variant, against plain FNMC's (issue 23, goal 3: every variant within 3x).

The model: the plate 0.5 x 0.2 x 0.002 m of issue 23 on symmetric macro-elements (8 x 2 = 128
triangles, 16 x 4 = 512), PlaneStressCorrectedSVK(2.1e11, 0.3, 7800), in the bent state of
benchmarks/kernels.py (``bent_state``: bent about y with curvature 1 / m and stretched in y, so
every strain and stress component is non-zero). For each element of ``ELEMENTS`` and each variant
of ``VARIANTS`` (``MeshKernels(mesh, law)``: AssumedStrainKernels for a variant), best wall time of
at least ``--repeat`` calls after one first call, more for a cheap column (as many as fit in
``--window`` seconds, at most 100: on a shared machine a few-millisecond call needs many tries to
meet a quiet moment); the first frame's one-off tabulation is its own column. Every call takes
the same state, and nothing caches a result by the state (each call computes its strains):

    write_vtu      results.vtu.write_vtu: one VTU file, nodal fields and centroid cell data
    series frame   VTUSeries.write: one frame of a series and its PVD, the work of one
                   ``add_vtu_output`` frame (PlateBody's or the whole model's) without Exudyn
    nodal fields   results.vtu.nodal_fields: the shell results averaged at the corner nodes
    shell nodes    results.through_thickness.shell_fields(where="nodes"): strain, stress, von
                   Mises (top / mid / bottom) and the resultants N, M, Q per element node
    shell centroid shell_fields(where="centroid")
    render_png     results.pictures.render_png coloured by von_mises_top (matplotlib, Agg)

``x``: over plain FNMC's time of the same column and size; ``first``: the first write_vtu of a
fresh kernels object (caches filled then). Writes the "output_costs" section of
benchmarks/RESULTS.md with the machine and its load (``os.getloadavg``).

    python benchmarks/output_costs.py [--sizes 128 512] [--repeat 5] [--window 0.3]
                                      [--elements FNMC SNQ-RM ...] [--no-png] [--no-write]
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

from exudyn_ancf_tri import MeshKernels, PlaneStressCorrectedSVK, plate
from exudyn_ancf_tri.core.elements.base import ELEMENTS, VARIANTS

try:
    from _results import machine, write_section
    from kernels import bent_state, best_of
except ImportError:
    from benchmarks._results import machine, write_section
    from benchmarks.kernels import bent_state, best_of

SIZES = {128: (8, 2), 512: (16, 4)}                    # triangles -> symmetric macro-elements nm x ny
L, W, H = 0.5, 0.2, 0.002
MATERIAL = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800.0)
COLUMNS = ("write_vtu", "series frame", "nodal fields", "shell nodes", "shell centroid", "render_png")


def calls(fn, repeat: int, window: float) -> int:
    """How many timed calls: ``repeat``, or as many as fit in ``window`` [s] by one call's time
    (at most 100)."""
    t = time.perf_counter()
    fn()
    return max(int(repeat), min(100, int(window / max(time.perf_counter() - t, 1e-6))))


def measure(name: str, triangles: int, repeat: int, folder: Path, png: bool, window: float = 0.0) -> dict:
    """Times [s] of one element / variant on one mesh size: COLUMNS and ``first``."""
    from exudyn_ancf_tri.results.pictures import render_png
    from exudyn_ancf_tri.results.through_thickness import shell_fields
    from exudyn_ancf_tri.results.vtu import VTUSeries, nodal_fields, write_vtu
    nm, ny = SIZES[triangles]
    mesh = plate(name, L, W, H, nm=nm, ny=ny, pattern="symmetric")
    q = bent_state(mesh)
    kern = MeshKernels(mesh, MATERIAL)
    vtu = folder / f"{name}_{triangles}.vtu"
    t0 = time.perf_counter()
    write_vtu(vtu, mesh, q, kern)
    row = dict(element=name, triangles=triangles, cells=mesh.n_elements, first=time.perf_counter() - t0)
    series = VTUSeries(folder / f"{name}_{triangles}", "plate")
    frame = iter(range(10 ** 6))
    fns = {"write_vtu": lambda: write_vtu(vtu, mesh, q, kern),
           "series frame": lambda: series.write(1e-3 * next(frame), mesh, q, kern),
           "nodal fields": lambda: nodal_fields(kern, q),
           "shell nodes": lambda: shell_fields(kern, q, "nodes"),
           "shell centroid": lambda: shell_fields(kern, q, "centroid")}
    if png:
        fns["render_png"] = lambda: render_png(folder / f"{name}_{triangles}.png", mesh, q, kern,
                                               field="von_mises_top")
    for col, fn in fns.items():
        fn()
        row[col] = best_of(fn, calls(fn, repeat, window))
    return row


def table(rows, repeat: int, window: float) -> str:
    load = " / ".join(f"{x:.2f}" for x in os.getloadavg())
    cols = [c for c in COLUMNS if any(c in r for r in rows)]
    out = [f"Per-frame output cost (`python benchmarks/output_costs.py --repeat {repeat} --window {window:g}`): "
           f"best of at least {repeat} calls (as many as fit in {window:g} s, at most 100) after a first one, the same "
           f"state each call (no result is cached by the state), one process. Machine: {machine()}; load average "
           f"(1 / 5 / 15 min) at the end: {load}.",
           "Plate 0.5 x 0.2 x 0.002 m, symmetric macro-elements, the bent state of benchmarks/kernels.py. "
           "ms per call; x: over plain FNMC's of the same column and size (goal: every variant within 3x); "
           "first: the first write_vtu of a fresh kernels object (one-off tabulation included).", "",
           "| triangles | element | cells | first ms | " + " | ".join(f"{c} ms | x" for c in cols) + " |",
           "|---|---|---|---|" + "---|---|" * len(cols)]
    base = {r["triangles"]: r for r in rows if r["element"] == "FNMC"}
    for r in rows:
        b = base.get(r["triangles"])
        cells = [str(r["triangles"]), r["element"], str(r["cells"]), f"{1e3 * r['first']:.1f}"]
        for c in cols:
            cells += [f"{1e3 * r[c]:.1f}", f"{r[c] / b[c]:.2f}" if b and c in b else "-"] if c in r else ["-", "-"]
        out.append("| " + " | ".join(cells) + " |")
    worst = [(r[c] / base[r["triangles"]][c], r["element"], r["triangles"], c) for r in rows
             for c in cols if r["element"] in VARIANTS and c in r and r["triangles"] in base]
    if worst:
        x, el, tri, c = max(worst)
        out += ["", f"Largest variant ratio: {x:.2f} ({el}, {tri} triangles, {c})."]
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=sorted(SIZES), choices=sorted(SIZES))
    ap.add_argument("--repeat", type=int, default=5, help="timed calls at least")
    ap.add_argument("--window", type=float, default=0.3,
                    help="seconds a cheap column's timed calls may take (more calls, at most 100)")
    ap.add_argument("--elements", nargs="+", default=list(ELEMENTS) + list(VARIANTS),
                    choices=list(ELEMENTS) + list(VARIANTS))
    ap.add_argument("--no-png", action="store_true", help="skip render_png (matplotlib)")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    names = ["FNMC"] + [e for e in args.elements if e != "FNMC"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        measure("FNMC", min(args.sizes), 1, Path(tmp), not args.no_png)     # warm-up: imports, first calls
        for triangles in args.sizes:
            for name in names:
                rows.append(measure(name, triangles, args.repeat, Path(tmp), not args.no_png, args.window))
                print(f"  {triangles} {name}: write_vtu {1e3 * rows[-1]['write_vtu']:.1f} ms", file=sys.stderr,
                      flush=True)
    text = table(rows, args.repeat, args.window)
    print(text)
    if not args.no_write:
        write_section("output_costs", text)


if __name__ == "__main__":
    main()
