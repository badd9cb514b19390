"""Eigen-analysis of a clamped plate: exudyn_ancf_tri.multibody.modes.plate_modes (Exudyn's sparse
solver with the clamp as constrainedCoordinates) against Exudyn's dense route with the clamp
as constraints (``ComputeODE2Eigenvalues()`` default: dense eigh after a nullspace projection
by a dense SVD of the constraint jacobian; no mode shapes).

Model: the gmsh plate with a hole (models/meshes/plate_with_hole.msh, 1 x 1 m, 223 triangles),
thickness 0.01 m, steel, clamped on the x = 0 edge (all coordinates of its nodes fixed with
PlateBody.fix_coordinates). Also: the first frequency against the dense scipy eigh of the
plate's own K, M on the free coordinates. Writes the "modes" section of benchmarks/RESULTS.md
and benchmarks/modes.json.

    python benchmarks/modes.py [--element FNMC] [--modes 6] [--skip-dense]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _results import machine, write_section  # noqa: E402

MESH = Path(__file__).resolve().parents[1] / "models" / "meshes" / "plate_with_hole.msh"


def build(element: str, thickness: float = 0.01):
    import exudyn as exu

    from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, clamped_coordinates, nodes_where, read_mesh
    mesh = read_mesh(MESH, element, thickness)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7850.0), locking_warning=False)
    clamp = clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9))
    body.fix_coordinates(clamp)
    mbs.Assemble()
    return mbs, body, mesh, clamp


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--element", default="FNMC")
    ap.add_argument("--modes", type=int, default=6)
    ap.add_argument("--skip-dense", action="store_true", help="skip Exudyn's dense route (tens of seconds)")
    args = ap.parse_args(argv)
    from exudyn_ancf_tri import default_settings, plate_modes
    mbs, body, mesh, clamp = build(args.element)
    t0 = time.perf_counter()
    modes = plate_modes(mbs, args.modes)          # first call: includes compiling the kernels (numba)
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    modes = plate_modes(mbs, args.modes)
    t_sparse = time.perf_counter() - t0
    out = dict(machine=machine(), element=args.element, triangles=mesh.n_elements, coordinates=mesh.n_coordinates,
               constraints=len(clamp), sparse_first_call_seconds=t_first, sparse_seconds=t_sparse,
               sparse_hz=modes.frequencies.tolist())
    import scipy.linalg as sl
    free = np.setdiff1d(np.arange(mesh.n_coordinates), clamp)
    K = body.kernels.tangent_stiffness(mesh.q0).toarray()[np.ix_(free, free)]
    M = body.mass_matrix.toarray()[np.ix_(free, free)]
    t0 = time.perf_counter()
    w2 = sl.eigh(K, M, eigvals_only=True, subset_by_index=[0, args.modes - 1])
    out["scipy_dense_seconds"] = time.perf_counter() - t0
    out["scipy_hz"] = (np.sqrt(np.abs(w2)) / (2 * np.pi)).tolist()
    if not args.skip_dense:
        t0 = time.perf_counter()
        w2e = mbs.ComputeODE2Eigenvalues(simulationSettings=default_settings(1.0, 1.0), useSparseSolver=False)[0]
        out["exudyn_dense_seconds"] = time.perf_counter() - t0
        w2e = np.sort(np.abs(np.asarray(w2e)))[:args.modes]      # (the projection removes the constrained ones)
        out["exudyn_dense_hz"] = (np.sqrt(w2e) / (2 * np.pi)).tolist()
    here = Path(__file__).with_name("modes.json")
    from exudyn_ancf_tri.results.files import write_json
    write_json(here, out, indent=1)
    rows = [f"| sparse (plate_modes, constrainedCoordinates; first call {t_first:.2f} s with the kernels' compilation) | {t_sparse:.2f} | "
            f"{', '.join(f'{f:.3f}' for f in out['sparse_hz'])} |",
            f"| scipy eigh on the free coordinates (dense, our K, M) | {out['scipy_dense_seconds']:.2f} | "
            f"{', '.join(f'{f:.3f}' for f in out['scipy_hz'])} |"]
    if "exudyn_dense_seconds" in out:
        rows.append(f"| Exudyn dense with the clamp as constraints | {out['exudyn_dense_seconds']:.2f} | "
                    f"{', '.join(f'{f:.3f}' for f in out['exudyn_dense_hz'])} |")
    write_section("modes", f"## Eigen-analysis (benchmarks/modes.py)\n\n{machine()}; {args.element}, "
                  f"{mesh.n_elements} triangles (gmsh plate with a hole), {mesh.n_coordinates} coordinates, "
                  f"{len(clamp)} clamped.\n\n| route | wall time [s] | lowest frequencies [Hz] |\n|---|---|---|\n"
                  + "\n".join(rows) + "\n")
    print(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
