"""Nonlinear static shell benchmark 3.3 of Sze, Liu and Lo (2004): slit annular plate under a
lifting line force.

Annulus R_i = 6, R_o = 10, h = 0.03, E = 21e6, nu = 0, slit along the positive x axis: the
radial edge at theta = 0 is clamped (all coordinates of its nodes), the edge at theta = 2 pi
carries a transverse line force of up to 0.8 per unit length (trapezoidal weights on its
nodes, dead load). Mesh: the (r, theta) rectangle [6, 10] x [0, 2 pi] in symmetric
macro-elements mapped to the annulus (straight chords; the two slit edges are distinct,
coincident nodes). Exudyn's SolveStatic with 80 equal load steps. Output: transverse
displacement w of the inner (A, r = 6) and outer (B, r = 10) corners of the loaded edge
against P / P_max, beside Sze et al.'s reference curve (S4R, 10 x 80 quads).

    python validation/sze_annular.py [--quick]
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

#: Sze, Liu and Lo (2004), benchmark 3.3 reference (ABAQUS S4R, 10 x 80 mesh), as tabulated
#: in MBDyn's tests/plates/sze2004/sze33/sze33_ref.dat: P/P_max, w_A, w_B
REFERENCE = np.array([
    [0.000, 0.000, 0.000], [0.025, 1.305, 1.789], [0.050, 2.455, 3.370], [0.075, 3.435, 4.720],
    [0.100, 4.277, 5.876], [0.125, 5.007, 6.872], [0.150, 5.649, 7.736], [0.200, 6.725, 9.160],
    [0.250, 7.602, 10.288], [0.300, 8.340, 11.213], [0.350, 8.974, 11.992], [0.400, 9.529, 12.661],
    [0.450, 10.023, 13.247], [0.500, 10.468, 13.768], [0.550, 10.876, 14.240], [0.600, 11.257, 14.674],
    [0.650, 11.620, 15.081], [0.700, 11.970, 15.469], [0.750, 12.310, 15.842], [0.800, 12.642, 16.202],
    [0.850, 12.966, 16.550], [0.900, 13.282, 16.886], [0.950, 13.590, 17.212], [1.000, 13.891, 17.528]])


def annulus_mesh(element, nr, nt, thickness=0.03):
    from exudyn_ancf_tri import Mesh, rectangle_triangulation
    pts, tris = rectangle_triangulation(4.0, 2 * np.pi, nr, nt, "symmetric")
    r, th = 6.0 + pts[:, 0], pts[:, 1]
    mesh = Mesh.from_arrays(np.c_[r * np.cos(th), r * np.sin(th), 0 * r], tris, element, thickness,
                            allow_coincident=True)
    return mesh, r, th


def run_case(p: dict) -> dict:
    import exudyn as exu
    import exudyn.itemInterface as ei
    from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate
    mesh, r, th = annulus_mesh(p["element"], p["nr"], p["nt"])
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(21e6, 0.0, 1.0), shear_rule=_study.shear_rule(p))
    clamped = set(np.flatnonzero(np.isclose(th, 0.0)).tolist())
    if "midside" in mesh.element.node_roles:          # SNQ: mid-side nodes of clamped edges too
        corners = mesh.connectivity[:, :3]
        for k, (a, b) in enumerate([(0, 1), (1, 2), (2, 0)]):
            on = np.isin(corners[:, a], list(clamped)) & np.isin(corners[:, b], list(clamped))
            clamped |= set(mesh.connectivity[on, 3 + k].tolist())
    body.fix_coordinates(np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped]))
    loaded = np.flatnonzero(np.isclose(th, 2 * np.pi))
    loaded = loaded[np.argsort(r[loaded])]
    w = np.zeros(len(loaded))
    dr = np.diff(r[loaded])
    w[:-1] += dr / 2
    w[1:] += dr / 2
    for k, wk in zip(loaded, w):
        marker = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k]))
        mbs.AddLoad(ei.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.8 * wk]))
    sA, sB = (mbs.AddSensor(ei.SensorNode(nodeNumber=body.point_nodes[k], storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Displacement))
              for k in (loaded[0], loaded[-1]))
    mbs.Assemble()
    status, wall = _study.solve_in_load_steps(mbs, p["load_steps"])
    dA, dB = (np.asarray(mbs.GetSensorStoredData(x)) for x in (sA, sB))
    return dict(params=p, load_factor=dA[:, 0], wA=dA[:, 3], wB=dB[:, 3], elements=mesh.n_elements,
                coordinates=mesh.n_coordinates, wall_time_s=wall, status=status)


def plot(summary: dict, cases: dict) -> dict:
    """The load-displacement curves of every case against Sze et al.'s from a summary and its cases:
    {file name: Figure}."""
    res = cases
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.3))
    for k, c in res.items():
        line, = ax.plot(c["wA"], c["load_factor"], "-", label=f"{k}: A")
        ax.plot(c["wB"], c["load_factor"], "--", color=line.get_color(), label=f"{k}: B")
    ax.plot(REFERENCE[:, 1], REFERENCE[:, 0], "k*", ms=6, label="Sze et al. (S4R 10 x 80): A")
    ax.plot(REFERENCE[:, 2], REFERENCE[:, 0], "kx", ms=6, label="Sze et al.: B")
    ax.set(xlabel="transverse displacement w", ylabel="P / P_max", title="Sze 3.3 slit annular plate")
    ax.legend(fontsize=6, ncol=2)
    return {"load_displacement.png": captioned(
        fig, "R_i = 6, R_o = 10, h = 0.03, E = 21e6, nu = 0; line force 0.8; "
             "Exudyn SolveStatic, 80 load steps; solid: inner corner A, dashed: outer corner B")}


def main(argv=None):
    args = _study.parser("sze_annular", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    if args.quick:
        plan = [("FNMC", 1, 12)]
    else:
        plan = ([(e, 2, 24) for e in ("FNMC", "TN1", "TN2", "SNQ", "TNL", "TN1Q")]
                + [("FNMC", 3, 36), ("FNMC", 4, 48), ("FNMC", 5, 60), ("TN1Q", 3, 36)])
    cases = {f"{e}-nr{nr}-nt{nt}": dict(element=e, nr=nr, nt=nt, load_steps=80) for e, nr, nt in plan}
    if not args.quick:
        cases.update({f"TNL-rs-nr{nr}-nt{nt}": dict(element="TNL", nr=nr, nt=nt, load_steps=80, reduced_shear=True)
                      for nr, nt in ((2, 24), (4, 48), (6, 96))})
    res = run_cases(args, cases, run_case, CaseStore(out), {k: p["nr"] * p["nt"] for k, p in cases.items()})
    rows = [dict(element=_study.case_label(c["params"]), mesh=f"{c['params']['nr']} x {c['params']['nt']}",
                 elements=c["elements"], coordinates=c["coordinates"], wA=float(c["wA"][-1]), wB=float(c["wB"][-1]),
                 wA_half=float(np.interp(0.5, c["load_factor"], c["wA"])),
                 wB_half=float(np.interp(0.5, c["load_factor"], c["wB"])), wall_time_s=c["wall_time_s"],
                 status=c["status"], load_reached=float(c["load_factor"][-1]))
            for c in res.values()]
    for r in rows:                                   # against the reference, where the load was reached
        for key, level, col in (("wA_half", 0.5, 1), ("wB_half", 0.5, 2), ("wA", 1.0, 1), ("wB", 1.0, 2)):
            ref = REFERENCE[np.isclose(REFERENCE[:, 0], level), col][0]
            r[f"error_{key}"] = float(r[key] / ref - 1) if r["load_reached"] >= level - 1e-9 else None
    summary = dict(study="sze_annular", quick=args.quick, rows=rows, figures={"curves": "load_displacement.png"},
                   reference=REFERENCE.tolist(),
                   total_wall_time_s=sum(c["wall_time_s"] for c in res.values()),
                   setup=dict(mesh="(r, theta) rectangle in symmetric macro-elements (nr x nt), mapped",
                              solver="SolveStatic, 80 load steps"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        print(f"{r['element']:5s} {r['mesh']:8s} {r['elements']:4d} triangles: w_A {r['wA']:.3f}, w_B {r['wB']:.3f} "
              f"at P/P_max = {r['load_reached']:.3f} (ref 13.891, 17.528; {r['status']}, {r['wall_time_s']:.0f} s)")
    return summary


if __name__ == "__main__":
    main()
