"""Sec. 9.2 patch test: an irregular 10-triangle mesh of the rectangular plate.

Plate 0.1 x 0.1 x 0.01 m, E = 2.1e9 Pa, nu = 0.27, rho = 7860 (Sec. 9.1 data). Modal
analysis at the reference, free-free and with the minimal supports at A1 and A2
(r at A1, the x and z components of r at A2, r_z[x] at A1): eigenvalue table and count of
zero or spurious modes; and the constant-strain displacement patch test (a homogeneous,
traction-free finite strain imposed on the boundary, interior solved by Newton). The
rectangle uses an uneven 3 x 3 grid, since it needs parallelograms.

    python validation/patch_test.py [--quick]
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import captioned, pyplot, results_dir, save_figures
from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, patch_mesh as _patch_mesh, patch_triangulation
from exudyn_ancf_tri.results.files import write_json
from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues, patch_test

ELEMENTS = ["TNL", "SNQ", "TN1", "TN2", "FNMC", "RECT"]
L = H = 0.1
W = 0.01


def patch_mesh(name):
    return _patch_mesh(name, L, H, W)


def plot(summary: dict, cases: dict | None = None) -> dict:
    """The figure from a summary (this study stores no cases): the mesh and the supported
    frequencies. {file name: Figure}."""
    rows = summary["rows"]
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    pts, tris = patch_triangulation(L, H)
    ax[0].triplot(pts[:, 0], pts[:, 1], tris, color="k")
    for i, t in enumerate(tris):
        c = pts[t].mean(0)
        ax[0].text(c[0], c[1], str(i), ha="center", va="center", fontsize=8)
    ax[0].plot([0, 0], [0, H], "ro")
    ax[0].text(0.002, 0.002, "A1", color="r")
    ax[0].text(0.002, H - 0.006, "A2", color="r")
    ax[0].set(aspect="equal", title="patch-test mesh (10 triangles)", xlabel="x [m]", ylabel="y [m]")
    for r in rows:
        ax[1].semilogy(range(1, 11), r["first_supported_hz"], "o-", label=r["element"], ms=3)
    ax[1].set(xlabel="mode", ylabel="frequency [Hz]", title="supported plate: lowest 10 modes")
    ax[1].legend(fontsize=8)
    return {"patch_test.png": captioned(fig, "Sec. 9.2: irregular 10-triangle mesh (RECT: uneven 3x3 grid), "
                                        "0.1 x 0.1 x 0.01 m, E = 2.1e9 Pa; M and K at the reference, scipy eigh")}


def main(argv=None):
    args = _study.parser("patch_test", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    mat = SaintVenantKirchhoff(2.1e9, 0.27, 7860)
    rows = []
    for k, name in enumerate(ELEMENTS):
        t0 = time.perf_counter()
        mesh = patch_mesh(name)
        kern = MeshKernels(mesh, mat)
        free = generalized_eigenvalues(kern)
        supported = generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, H, 0]))
        pt = patch_test(kern)
        hz = lambda lam: (np.sqrt(np.abs(lam)) / (2 * np.pi)).tolist()
        rows.append(dict(element=name, elements=mesh.n_elements, coordinates=mesh.n_coordinates,
                         zero_modes_free=count_zero_modes(free), zero_modes_supported=count_zero_modes(supported),
                         first_free_elastic_hz=hz(free[6:16]), first_supported_hz=hz(supported[:10]),
                         rigid_mode_hz=hz(free[:6]),
                         patch_residual=pt["residual"], patch_coordinate_error=pt["coordinate_error"],
                         patch_strain_error=pt["strain_error"], patch_strain=pt["strain"].tolist()))
        _study.say(f"  {name}: {time.perf_counter() - t0:.1f} s  ({k + 1}/{len(ELEMENTS)} cases)")
    summary = dict(study="patch_test", quick=args.quick, rows=rows, figures={"patch": "patch_test.png"},
                   setup=dict(mesh="patch_triangulation (9 nodes, 10 triangles)", solver="dense generalized eigh",
                              zero_threshold_hz=1.0))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary), out)
    for r in rows:
        print(f"{r['element']:5s} zero modes free {r['zero_modes_free']}, supported {r['zero_modes_supported']}; "
              f"first supported {r['first_supported_hz'][0]:.1f} Hz; patch strain error {r['patch_strain_error']:.1e}")
    return summary


if __name__ == "__main__":
    main()
