"""Time the elastic force and the tangent per element for every element type.

Mesh: the 1 x 1 x 0.1 m plate of Sec. 9.3 as 8 * 12^2 = 1152 triangles (symmetric
macro-elements, N_m = 12); the rectangle on the 24 x 24 grid with the same node
spacing (576 quads). State: a strongly bent and twisted configuration.
Writes the "kernels" section of benchmarks/RESULTS.md.

    python benchmarks/kernels.py [--repeat 5] [--nm 12]
"""
from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

from exudyn_ancf_tri import ELEMENTS, MeshKernels, SaintVenantKirchhoff, plate, transform_coordinates

try:
    from _results import machine, write_section
except ImportError:        # run as a module
    from benchmarks._results import machine, write_section


def bent_state(mesh):
    def phi(X):
        x, y, z = X[:, 0], X[:, 1], X[:, 2]
        return np.stack([(1 - z) * np.sin(x), y + 0.2 * x * y, 1 - (1 - z) * np.cos(x)], axis=-1)

    def dphi(X):
        x, y, z = X[:, 0], X[:, 1], X[:, 2]
        J = np.zeros((len(X), 3, 3))
        J[:, 0, 0], J[:, 0, 2] = (1 - z) * np.cos(x), -np.sin(x)
        J[:, 1, 0], J[:, 1, 1] = 0.2 * y, 1 + 0.2 * x
        J[:, 2, 0], J[:, 2, 2] = (1 - z) * np.sin(x), np.cos(x)
        return J
    return transform_coordinates(mesh, mesh.q0, phi, dphi)


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, default=12, help="macro-elements per side (default 12)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-write", action="store_true", help="print only, leave RESULTS.md alone")
    a = ap.parse_args(argv)
    mat = SaintVenantKirchhoff(2.1e6, 0.27, 7860)
    rows = []
    for name in ["FNMC", "TN1", "TN2", "TNL", "SNQ", "RECT"]:
        nm = 2 * a.nm if ELEMENTS[name].cell == "quad" else a.nm
        mesh = plate(name, 1.0, 1.0, 0.1, nm=nm, pattern="symmetric")
        t0 = time.perf_counter()
        kern = MeshKernels(mesh, mat)
        setup = time.perf_counter() - t0
        q = bent_state(mesh)
        kern.force_and_tangent(q)            # warm up
        tf = best_of(lambda: kern.elastic_force(q), a.repeat)
        tk = best_of(lambda: kern.force_and_tangent(q), a.repeat)
        tracemalloc.start()
        kern.force_and_tangent(q)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        E = mesh.n_elements
        rows.append((name, E, mesh.n_coordinates, kern.rule.npoints, 1e6 * tf / E, 1e6 * tk / E,
                     1e3 * tf, 1e3 * tk, peak / 2**20, setup, kern.nnz))
        print(f"{name:5s} E={E:5d} n={mesh.n_coordinates:6d} force {1e6*tf/E:6.1f} us/el  "
              f"force+tangent {1e6*tk/E:7.1f} us/el  peak {peak/2**20:6.1f} MiB")
    lines = ["## Mesh kernels (`python benchmarks/kernels.py`)", "",
             f"Machine: {machine()}. Plate 1 x 1 x 0.1 m, N_m = {a.nm} symmetric macro-elements "
             f"(rectangle: {2*a.nm} x {2*a.nm} grid), bent state, best of {a.repeat}.",
             "Peak memory: numpy allocations during one force-and-tangent call (tracemalloc).", "",
             "| element | elements | coordinates | points/el | force us/el | force+tangent us/el "
             "| force ms | force+tangent ms | peak MiB | setup s | nnz(K) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]:.1f} | {r[5]:.1f} | {r[6]:.1f} | {r[7]:.1f} "
              f"| {r[8]:.0f} | {r[9]:.2f} | {r[10]} |" for r in rows]
    lines += ["", "For scale: Exudyn's native C++ ObjectANCFThinPlate takes about 44 us per element "
              "per force evaluation (full integration; ../shared/EXUDYN_NOTES.md)."]
    if not a.no_write:
        write_section("kernels", "\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
