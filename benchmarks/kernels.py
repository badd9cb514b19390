"""Time the elastic force and the tangent per element for every element type: the numpy path
(MeshKernels) against the compiled kernels (exudyn_ancf_tri.kernels.compiled), in the same run on the
same mesh and state.

Mesh: the 1 x 1 x 0.1 m plate of Sec. 9.3 as 8 * 12^2 = 1152 triangles (symmetric
macro-elements, N_m = 12); the rectangle on the 24 x 24 grid with the same node
spacing (576 quads). State: a strongly bent and twisted configuration.
Also: the compiled path's two scatters and one thread against all, and its first-call time
with an empty and with a filled compile cache (fresh processes).
Writes the "kernels" section of benchmarks/RESULTS.md.

    python benchmarks/kernels.py [--repeat 5] [--nm 12]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np

from exudyn_ancf_tri import ELEMENTS, MeshKernels, SaintVenantKirchhoff, plate, transform_coordinates
from exudyn_ancf_tri.kernels import compiled

try:
    from _results import write_section
except ImportError:        # run as a module
    from benchmarks._results import write_section

VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512bw", "avx512vl",
                "avx512_fp16", "amx_tile")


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


def best_of(fn, repeat, budget=20.0):
    """Best wall time [s] of ``repeat`` calls (fewer once ``budget`` seconds are spent)."""
    times, start = [], time.perf_counter()
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
        if t - start > budget:
            break
    return min(times)


def peak_mib(fn) -> float:
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def machine_details() -> str:
    """CPU model, clock, vector extensions, cores (from /proc/cpuinfo), versions, threads, load."""
    model, mhz, flags, n = platform.processor() or platform.machine(), None, set(), os.cpu_count()
    try:
        with open("/proc/cpuinfo") as f:
            info = [line.split(":", 1) for line in f if ":" in line]
        get = lambda key: [v.strip() for k, v in info if k.strip() == key]   # noqa: E731
        model = get("model name")[0] if get("model name") else model
        mhz = float(get("cpu MHz")[0]) if get("cpu MHz") else None
        flags = set(get("flags")[0].split()) if get("flags") else set()
        n = len(get("processor")) or n
    except OSError:
        pass
    vec = " ".join(f for f in VECTOR_FLAGS if f in flags) or "unknown"
    clock = f"{mhz / 1000:.2f} GHz" if mhz else "clock unknown"
    text = f"{model}, {clock}, {n} cores, vector extensions: {vec}; Python {platform.python_version()}; numpy {np.__version__}"
    if compiled.available():
        import numba
        layer = numba.threading_layer() if _threads_started() else "not started"
        text += (f"; numba {numba.__version__} ({numba.get_num_threads()} threads, layer {layer}, "
                 f"OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY', 'unset')})")
    return text


def _threads_started() -> bool:
    import numba
    try:
        numba.threading_layer()
        return True
    except ValueError:
        return False


FIRST_CALL = r"""
import json, time, sys
t0 = time.perf_counter()
import numpy as np
from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate
from exudyn_ancf_tri.kernels import compiled
t1 = time.perf_counter()
kern = MeshKernels(plate("FNMC", 1.0, 1.0, 0.1, nm=2), SaintVenantKirchhoff(2.1e6, 0.27, 7860))
u = np.full(kern.n, 1e-3)
t2 = time.perf_counter(); compiled.compiled_elastic_force(kern, u)
t3 = time.perf_counter(); compiled.compiled_force_and_tangent(kern, u)
t4 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "force": t3 - t2, "tangent": t4 - t3}))
"""


def first_call_times() -> dict:
    """First-call times [s] in fresh processes: with an empty compile cache (cold), then with
    the cache the first one wrote (warm)."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for which in ("cold", "warm"):
            res = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True,
                                 check=True)
            out[which] = json.loads(res.stdout.strip().splitlines()[-1])
    return out


ELEMENT_NAMES = ["FNMC", "TN1", "TN2", "TNL", "SNQ", "RECT"]
MATERIAL = SaintVenantKirchhoff(2.1e6, 0.27, 7860)
SINGLE_BLAS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def benchmark_mesh(name, nm):
    return plate(name, 1.0, 1.0, 0.1, nm=2 * nm if ELEMENTS[name].cell == "quad" else nm, pattern="symmetric")


def numpy_kernels(mesh) -> MeshKernels:
    """The numpy path, named explicitly: MeshKernels' default ("auto") is the compiled one."""
    return MeshKernels(mesh, MATERIAL, backend="numpy")


def numpy_times(name, nm, repeat) -> tuple[float, float]:
    """Best wall times [s] of the numpy force and force + tangent."""
    mesh = benchmark_mesh(name, nm)
    kern = numpy_kernels(mesh)
    u = bent_state(mesh) - mesh.q0
    kern.force_and_tangent(u=u)            # warm up
    return best_of(lambda: kern.elastic_force(u=u), repeat), best_of(lambda: kern.force_and_tangent(u=u), repeat)


def numpy_single_blas(nm, repeat) -> dict:
    """numpy_times for every element in a fresh process whose BLAS runs on one thread (the
    batched small matmuls of the numpy tangent lose badly to BLAS threading on a busy machine)."""
    code = ("import json, sys; sys.path.insert(0, %r); import kernels as b; "
            "print(json.dumps({n: b.numpy_times(n, %d, %d) for n in b.ELEMENT_NAMES}))"
            % (os.path.dirname(os.path.abspath(__file__)), nm, repeat))
    res = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **SINGLE_BLAS),
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, default=12, help="macro-elements per side (default 12)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-write", action="store_true", help="print only, leave RESULTS.md alone")
    a = ap.parse_args(argv)
    if not compiled.available():
        raise SystemExit("numba is missing: pip install -e . installs it")
    import numba
    load0 = os.getloadavg()
    first = first_call_times()
    single = numpy_single_blas(a.nm, a.repeat)
    rows, detail = [], []
    for name in ELEMENT_NAMES:
        mesh = benchmark_mesh(name, a.nm)
        t0 = time.perf_counter()
        kern = numpy_kernels(mesh)           # kern.* on numpy, compiled.compiled_*(kern, ...) compiled
        setup = time.perf_counter() - t0
        u = bent_state(mesh) - mesh.q0
        kern.force_and_tangent(u=u)            # warm up
        t0 = time.perf_counter()
        compiled.compiled_force_and_tangent(kern, u)          # plan: colouring, scatter map, buffers
        plan_s = time.perf_counter() - t0
        cf = best_of(lambda: compiled.compiled_elastic_force(kern, u), 4 * a.repeat)
        ck = best_of(lambda: compiled.compiled_force_and_tangent(kern, u), 2 * a.repeat)
        tf = best_of(lambda: kern.elastic_force(u=u), a.repeat)
        tk = best_of(lambda: kern.force_and_tangent(u=u), a.repeat)
        peak = peak_mib(lambda: kern.force_and_tangent(u=u))
        cpeak = peak_mib(lambda: compiled.compiled_force_and_tangent(kern, u))
        sf, sk = single[name]
        bf, bk = min(tf, sf), min(tk, sk)                     # numpy at its best of the two
        E = mesh.n_elements
        us = lambda t: 1e6 * t / E                                          # noqa: E731
        rows.append(dict(name=name, E=E, n=mesh.n_coordinates, Q=kern.rule.npoints, tf=us(tf), tk=us(tk),
                         sf=us(sf), sk=us(sk), cf=us(cf), ck=us(ck), rf=bf / cf, rk=bk / ck,
                         peak=peak, cpeak=cpeak, setup=setup, plan=plan_s, nnz=kern.nnz))
        print(f"{name:5s} E={E:5d} numpy force {us(tf):6.1f} ({us(sf):6.1f} 1-thread BLAS) tangent {us(tk):7.1f} "
              f"({us(sk):7.1f}) us/el | compiled {us(cf):5.2f} {us(ck):6.2f} us/el | ratio {bf / cf:5.1f} "
              f"{bk / ck:5.1f}", flush=True)
        if name == "FNMC":                     # the scatters, and one thread against all
            threads = numba.get_num_threads()
            for nt in sorted({1, threads}):
                numba.set_num_threads(nt)
                for sc in compiled.SCATTERS:
                    df = best_of(lambda: compiled.compiled_elastic_force(kern, u, scatter=sc), 4 * a.repeat)
                    dk = best_of(lambda: compiled.compiled_force_and_tangent(kern, u, scatter=sc), 2 * a.repeat)
                    detail.append((nt, sc, us(df), us(dk)))
                    print(f"      threads {nt} scatter {sc:6s}: force {us(df):5.2f} tangent {us(dk):6.2f} us/el")
            numba.set_num_threads(threads)
            n_colours = compiled.plan(kern).n_colours
    load1 = os.getloadavg()
    fn = rows[0]
    lines = ["## Mesh kernels (`python benchmarks/kernels.py`)", "",
             f"Machine: {machine_details()}. Load average (1 min) {load0[0]:.1f} at the start, "
             f"{load1[0]:.1f} at the end (the machine is shared: from a load near 2 on, the second core "
             "is taken and the compiled path runs as on one thread, see the thread table); every number "
             "below comes from this one run, the same meshes and states.",
             f"Plate 1 x 1 x 0.1 m, N_m = {a.nm} symmetric macro-elements (rectangle: {2*a.nm} x {2*a.nm} grid), "
             f"bent state, SVK; best of {a.repeat} (numpy) and {4 * a.repeat} / {2 * a.repeat} (compiled force / "
             "force + tangent) wall times. Numpy: MeshKernels(..., backend='numpy').elastic_force / force_and_tangent(u=...), in this "
             "process (BLAS threads as installed) and in a child process with one BLAS thread "
             "(OPENBLAS_NUM_THREADS=1); the ratio is against the faster of the two. Compiled: "
             f"exudyn_ancf_tri.kernels.compiled (numba; default scatters {compiled.DEFAULT_SCATTER}), equal to numpy to "
             "1e-12 (tests/test_compiled.py).",
             "Peak: Python-side allocations during one force-and-tangent call (tracemalloc; the compiled "
             "call allocates only its outputs). Plan: the compiled path's one-time setup per mesh.", "",
             f"**FNMC, {fn['E']} triangles: compiled force {fn['rf']:.1f}x and force + tangent {fn['rk']:.1f}x "
             f"faster than the numpy path ({min(fn['tf'], fn['sf']):.1f} -> {fn['cf']:.2f} and "
             f"{min(fn['tk'], fn['sk']):.1f} -> {fn['ck']:.1f} us/element).**", "",
             "| element | elements | coordinates | points/el | numpy force us/el (1 BLAS thread) "
             "| numpy force+tangent us/el (1 BLAS thread) | compiled force us/el | compiled force+tangent us/el "
             "| force ratio | force+tangent ratio | numpy peak MiB | compiled peak MiB | setup s | plan s | nnz(K) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['name']} | {r['E']} | {r['n']} | {r['Q']} | {r['tf']:.1f} ({r['sf']:.1f}) "
              f"| {r['tk']:.1f} ({r['sk']:.1f}) | {r['cf']:.2f} | {r['ck']:.1f} | {r['rf']:.1f} | {r['rk']:.1f} "
              f"| {r['peak']:.0f} | {r['cpeak']:.0f} | {r['setup']:.2f} | {r['plan']:.2f} | {r['nnz']} |"
              for r in rows]
    lines += ["", f"Compiled FNMC by scatter and thread count (us/element; the mesh takes {n_colours} colours):", "",
              "| threads | scatter | force | force+tangent |", "|---|---|---|---|"]
    lines += [f"| {d[0]} | {d[1]} | {d[2]:.2f} | {d[3]:.1f} |" for d in detail]
    c, w = first["cold"], first["warm"]
    lines += ["", "First calls in a fresh process (FNMC, 32 triangles): with an empty numba cache "
              f"(compiling) force {c['force']:.1f} s, then force + tangent {c['tangent']:.2f} s; with the cache "
              f"that run wrote: force {w['force']:.2f} s, force + tangent {w['tangent']:.2f} s "
              f"(package import {w['import']:.1f} s).",
              "", "For scale: Exudyn's native C++ ObjectANCFThinPlate takes about 44 us per element "
              "per force evaluation (full integration; ../shared/EXUDYN_NOTES.md)."]
    if not a.no_write:
        write_section("kernels", "\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
