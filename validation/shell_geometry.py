"""Sec. 7.2 shell geometry (Table 1): curved stress-free shells made only by changing
the reference nodal coordinates.

A 1 x 1 m parameter square, thickness 0.05 m, mapped to a cylindrical panel (R = 1 m),
a twisted plate (0.8 rad/m) and a spherical cap (R = 2 m); one asymmetric macro-element
(2 triangles) of FNMC, TN1 and TN2 each, nodal gradients from the map. Checks: the reference
the elements interpolate against the map inside the elements (position and tangents at the
quadrature points of the mid-surface, on 1 x 1 and 2 x 2 macro-elements: it must converge;
strain and force at the reference are zero by construction, u = q - q0, and so are no check);
a rendered picture of the element fields; a short
dynamic run (0.5 s, quick 0.1 s) hanging from spherical joints at the mapped A1, A2 under
gravity, E = 2.1e6 Pa, GeneralizedAlpha rho_inf 1, h = 1e-3 s, with its energy balance.

    python validation/shell_geometry.py [--quick]
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import captioned, pyplot, results_dir, save_figures
from exudyn_ancf_tri import (MeshKernels, SaintVenantKirchhoff, cylindrical_panel, plate, spherical_cap,
                             twisted_plate)
from exudyn_ancf_tri.results.files import write_json

SHELLS = {"cylindrical panel (R = 1 m)": cylindrical_panel(1.0),
          "twisted plate (0.8 rad/m)": twisted_plate(0.8),
          "spherical cap (R = 2 m)": spherical_cap(2.0, (0.5, 0.5))}
ELEMENTS = ["FNMC", "TN1", "TN2"]
MAT = SaintVenantKirchhoff(2.1e6, 0.27, 7860)


def sample_surface(kern, q, n=12):
    """Mid-surface points of every element on a regular parametric grid: (P, 3), triangles."""
    pts, tris, base = [], [], 0
    grid = [(i / n, j / n) for i in range(n + 1) for j in range(n + 1 - i)]
    index = {g: k for k, g in enumerate(grid)}
    local = []
    for i in range(n):
        for j in range(n - i):
            local.append((index[(i / n, j / n)], index[((i + 1) / n, j / n)], index[(i / n, (j + 1) / n)]))
            if i + j < n - 1:
                local.append((index[((i + 1) / n, j / n)], index[((i + 1) / n, (j + 1) / n)], index[(i / n, (j + 1) / n)]))
    par = np.array([[1 - a - b, a, b, 0.0] for a, b in grid])
    for e in range(kern.nE):
        pts.append(kern.position_at(q, np.full(len(par), e), par))
        tris += [(a + base, b + base, c + base) for a, b, c in local]
        base += len(par)
    return np.vstack(pts), np.array(tris)


def reference_errors(mesh, surface) -> tuple[float, float]:
    """Max |r(q0) - X| [m] and max |dr/dx - X_x|, |dr/dy - X_y| [-] at the element rule's points
    moved to the mid-surface (chi = 0); X, X_x, X_y from the map at the straight point."""
    from exudyn_ancf_tri.kernels.kinematics import shape_gradients
    et = mesh.element
    rule = et.default_rule()
    pts = rule.points[rule.points[:, -1] == rule.points[0, -1]].copy()
    pts[:, -1] = 0.0
    D, _, T, _ = et.element_geometry(mesh.corner_vertices(), mesh.thickness)
    N, G = shape_gradients(et, pts, D, T)                       # (E, P, A), (E, P, A, 3)
    x0 = mesh.q0[mesh.element_dofs].reshape(mesh.n_elements, -1, 3)
    r = np.einsum("epa,eai->epi", N, x0).reshape(-1, 3)
    J = np.einsum("eai,epaj->epij", x0, G).reshape(-1, 3, 3)
    xy = np.einsum("pk,ekj->epj", pts[:, :3], mesh.corner_vertices()).reshape(-1, 3)[:, :2]
    X, Xx, Xy = surface(xy)
    return float(np.abs(r - X).max()), float(max(np.abs(J[:, :, 0] - Xx).max(), np.abs(J[:, :, 1] - Xy).max()))


def dynamic_run(mesh, T, h=1e-3):
    import exudyn as exu
    from exudyn_ancf_tri import add_plate, default_settings, solve_dynamic
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, MAT, gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])   # at the mapped positions of A1, A2
    sE = body.add_energy_sensor()
    sB = body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    t0 = time.perf_counter()
    solve_dynamic(mbs, default_settings(T, h, spectral_radius=1.0))
    en = np.asarray(mbs.GetSensorStoredData(sE))[:, 1:]
    B = np.asarray(mbs.GetSensorStoredData(sB))[:, 1:]
    total = en.sum(axis=1)
    return dict(wall_time_s=time.perf_counter() - t0, B_displacement_m=(B[-1] - B[0]).tolist(),
                energy_drift_J=float(np.abs(total - total[0]).max()), kinetic_max_J=float(en[:, 0].max()))


def plot(summary: dict | None = None, cases: dict | None = None) -> dict:
    """The figure: the reference configuration of each shell, drawn from the FNMC element field
    (the geometry is the study's input; this study stores no cases). {file name: Figure}."""
    plt = pyplot()
    fig = plt.figure(figsize=(14, 4.8))
    for k, (name, surface) in enumerate(SHELLS.items()):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        mesh = plate("FNMC", 1.0, 1.0, 0.05, nm=1, pattern="asymmetric", reference=surface)
        P, tri = sample_surface(MeshKernels(mesh, MAT), mesh.q0)
        ax.plot_trisurf(P[:, 0], P[:, 1], P[:, 2], triangles=tri, cmap="viridis", alpha=0.9, lw=0)
        nodes = mesh.positions(mesh.q0)[:mesh.n_corner_nodes]
        ax.scatter(*nodes.T, color="r", s=12)
        ax.set_title(f"{name}\n2 FNMC triangles", fontsize=9)
    return {"shells.png": captioned(fig, "Sec. 7.2: the reference configuration of one asymmetric macro-element "
                                         "(2 FNMC triangles) per shell, drawn from the element field; red: corner nodes")}


def main(argv=None):
    args = _study.parser("shell_geometry", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    T = 0.1 if args.quick else 0.5
    rows = []
    for name, surface in SHELLS.items():
        for element in ELEMENTS:
            t0 = time.perf_counter()
            mesh = plate(element, 1.0, 1.0, 0.05, nm=1, pattern="asymmetric", reference=surface)
            kern = MeshKernels(mesh, MAT)
            fine = plate(element, 1.0, 1.0, 0.05, nm=2, pattern="asymmetric", reference=surface)
            (p1, t1), (p2, t2) = reference_errors(mesh, surface), reference_errors(fine, surface)
            row = dict(shell=name, element=element, elements=mesh.n_elements,
                       position_error_m=p1, position_error_2x2_m=p2, tangent_error=t1, tangent_error_2x2=t2,
                       volume_m3=float(kern.dV.sum()))
            if element == "FNMC":
                row["dynamic"] = dynamic_run(mesh, T)
            rows.append(row)
            _study.say(f"  {name} {element}: {time.perf_counter() - t0:.1f} s  "
                       f"({len(rows)}/{len(SHELLS) * len(ELEMENTS)} cases)")
    summary = dict(study="shell_geometry", quick=args.quick, rows=rows, figures={"shells": "shells.png"},
                   end_time=T, setup=dict(mesh="asymmetric 1x1 (2 triangles), thickness 0.05 m",
                                          solver="GeneralizedAlpha rho_inf 1", step=1e-3, end_time=T))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary), out)
    for r in rows:
        dyn = r.get("dynamic")
        extra = (f"; {T} s run: energy drift {dyn['energy_drift_J']:.1e} J of {dyn['kinetic_max_J']:.1f} J kinetic"
                 if dyn else "")
        print(f"{r['shell']:28s} {r['element']:5s} reference error: position {r['position_error_m']:.1e} -> "
              f"{r['position_error_2x2_m']:.1e} m, tangent {r['tangent_error']:.1e} -> {r['tangent_error_2x2']:.1e}{extra}")
    return summary


if __name__ == "__main__":
    main()
