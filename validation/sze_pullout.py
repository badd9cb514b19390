"""Nonlinear static shell benchmark 3.5 of Sze, Liu and Lo (2004): pull-out of an open-ended
cylinder, through its snap-through, under displacement control.

Cylinder R = 4.953, L = 10.35, h = 0.094, E = 10.5e6, nu = 0.3125, axis along y, pulled apart by
two opposite radial forces P at mid-length; P_max = 40000. One octant is modelled: the
(arc length, y) rectangle [0, pi R / 2] x [0, L / 2] in symmetric macro-elements, mapped onto
the cylinder X = (R sin t, y, R cos t), t = s / R (``cylindrical_panel(R, axis_z=0)``, curved
stress-free reference). Symmetry
planes x = 0 (t = 0), z = 0 (t = pi/2) and y = L/2 (mid-length) by
``Mesh.symmetry_coordinates``; y = 0 is the free end. The radial displacement w_A of the load
point A = (0, L/2, R) is prescribed (CoordinateConstraint whose offset grows with Exudyn's
SolveStatic load factor), and P = 4 x the constraint force (the octant carries P/4).
Output: P / P_max against w_A, -u_B at B = (R, L/2, 0) and -u_C at C = (R, 0, 0) (radial
displacements, inward positive for B and C), beside Sze et al.'s reference curve (S4R, 24 x 36).

    python validation/sze_pullout.py [--quick]
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

RADIUS, LENGTH, THICKNESS = 4.953, 10.35, 0.094
YOUNGS, POISSON, P_MAX = 10.5e6, 0.3125, 40000.0
#: Sze, Liu and Lo (2004), benchmark 3.5 reference (ABAQUS S4R, 24 x 36 octant mesh), as
#: tabulated in MBDyn's tests/plates/sze2004/sze35/sze35_ref.dat: P/P_max, w_A, -u_B, -u_C
REFERENCE = np.array([
    [0.000, 0.000, 0.000, 0.000], [0.025, 0.819, 0.864, 0.872], [0.050, 1.260, 1.471, 1.493],
    [0.075, 1.527, 1.901, 1.946], [0.100, 1.707, 2.217, 2.293], [0.150, 1.936, 2.641, 2.792],
    [0.200, 2.079, 2.904, 3.106], [0.250, 2.180, 3.087, 3.310], [0.300, 2.257, 3.227, 3.452],
    [0.350, 2.321, 3.342, 3.556], [0.400, 2.376, 3.443, 3.632], [0.450, 2.425, 3.539, 3.688],
    [0.500, 2.473, 3.653, 3.718], [0.525, 2.543, 4.061, 3.580], [0.550, 2.577, 4.171, 3.518],
    [0.600, 2.618, 4.274, 3.452], [0.650, 2.648, 4.338, 3.410], [0.700, 2.672, 4.385, 3.378],
    [0.750, 2.692, 4.423, 3.353], [0.800, 2.710, 4.455, 3.332], [0.850, 2.726, 4.483, 3.313],
    [0.900, 2.741, 4.508, 3.297], [0.950, 2.755, 4.530, 3.283], [1.000, 2.768, 4.551, 3.269]])
TABLE_LEVELS = (0.1, 0.25, 0.5, 0.75, 1.0)
QUANTITIES = ("wA", "minus_uB", "minus_uC")


def cylinder_octant(element, n_arc, n_axial):
    """Octant mesh: ``n_arc`` x ``n_axial`` symmetric macro-elements, curved reference; arc
    length s from the top (0, y, R) (s = 0, plane x = 0) to (R, y, 0) (s = pi R / 2, plane z = 0)."""
    from exudyn_ancf_tri import Mesh, cylindrical_panel, rectangle_triangulation
    pts, tris = rectangle_triangulation(np.pi * RADIUS / 2, LENGTH / 2, n_arc, n_axial, "symmetric")
    return Mesh.from_arrays(pts, tris, element, THICKNESS, reference=cylindrical_panel(RADIUS, axis_z=0.0))


def run_case(p: dict) -> dict:
    import exudyn as exu
    import exudyn.itemInterface as ei
    from exudyn_ancf_tri import PlaneStressCorrectedSVK, SaintVenantKirchhoff, add_plate
    law = (PlaneStressCorrectedSVK if p["law"] == "corrected" else SaintVenantKirchhoff)(YOUNGS, POISSON, 1.0)
    mesh = cylinder_octant(p["element"], p["n_arc"], p["n_axial"])
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, law, shear_rule=_study.shear_rule(p))
    s_, y_ = mesh.straight[:, 0], mesh.straight[:, 1]
    planes = [(np.isclose(s_, 0.0), "x"), (np.isclose(s_, np.pi * RADIUS / 2), "z"), (np.isclose(y_, LENGTH / 2), "y")]
    body.fix_coordinates(np.unique(np.concatenate([mesh.symmetry_coordinates(np.flatnonzero(on), axis)
                                                   for on, axis in planes])))
    A = mesh.node_at([0.0, LENGTH / 2, 0.0])                   # straight (arc length, y, 0)
    B = mesh.node_at([np.pi * RADIUS / 2, LENGTH / 2, 0.0])
    C = mesh.node_at([np.pi * RADIUS / 2, 0.0, 0.0])
    # displacement control: NodePoint coordinates are displacements; t is the load factor 0..1
    w_max = p["w_max"]
    ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ei.NodePointGround()), coordinate=0))
    at_A = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=body.point_nodes[A], coordinate=2))
    pull = mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[ground, at_A],
                                                 offsetUserFunction=lambda mbs, t, item, offset: w_max * t))
    s_force = mbs.AddSensor(ei.SensorObject(objectNumber=pull, storeInternal=True,
                                            outputVariableType=exu.OutputVariableType.Force))
    s_disp = [mbs.AddSensor(ei.SensorNode(nodeNumber=body.point_nodes[k], storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Displacement)) for k in (A, B, C)]
    mbs.Assemble()
    status, wall = _study.solve_in_load_steps(mbs, p["load_steps"])
    force = np.asarray(mbs.GetSensorStoredData(s_force))
    dA, dB, dC = (np.asarray(mbs.GetSensorStoredData(x)) for x in s_disp)
    return dict(params=p, load_factor=force[:, 0], P_ratio=4 * force[:, 1] / P_MAX, wA=dA[:, 3],
                minus_uB=-dB[:, 1], minus_uC=-dC[:, 1], elements=mesh.n_elements,
                coordinates=mesh.n_coordinates, wall_time_s=wall, status=status)


def at_load(P_ratio, values, level):
    """``values`` where the path last crosses P/P_max = ``level`` (linear between load steps;
    the last crossing picks the post-snap branch), or None if the path never gets there."""
    P, v = np.asarray(P_ratio), np.asarray(values)
    hits = np.flatnonzero((P[:-1] - level) * (P[1:] - level) <= 0)
    if not hits.size:
        return None
    i = hits[-1]
    f = 0.0 if P[i + 1] == P[i] else (level - P[i]) / (P[i + 1] - P[i])
    return float(v[i] + f * (v[i + 1] - v[i]))


def table_row(c) -> dict:
    p = c["params"]
    row = dict(element=_study.case_label(p), law=p["law"], mesh=f"{p['n_arc']} x {p['n_axial']}", elements=c["elements"],
               coordinates=c["coordinates"], wall_time_s=c["wall_time_s"], status=c["status"],
               P_ratio_reached=float(np.max(c["P_ratio"])), wA_reached=float(c["wA"][-1]))
    for level in TABLE_LEVELS:
        ref = REFERENCE[np.isclose(REFERENCE[:, 0], level)][0]
        entry = {}
        for q, r in zip(QUANTITIES, ref[1:]):
            v = at_load(c["P_ratio"], c[q], level)
            entry[q] = v
            entry[f"error_{q}"] = None if v is None else v / r - 1
        row[f"P{level}"] = entry
    return row


def plot(summary: dict, cases: dict) -> dict:
    """The load-displacement curves of every case against Sze et al.'s from a summary and its cases:
    {file name: Figure}."""
    res = cases
    steps = next(iter(res.values()))["params"]["load_steps"]
    plt = pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5), sharey=True)
    for k, c in res.items():
        for a, q in zip(ax, QUANTITIES):
            a.plot(c[q], c["P_ratio"], "-", lw=1.2, label=k)
    for a, q, col, name in zip(ax, QUANTITIES, (1, 2, 3), ("w_A", "-u_B", "-u_C")):
        a.plot(REFERENCE[:, col], REFERENCE[:, 0], "k*", ms=6, label="Sze et al. (S4R 24 x 36)")
        a.set(xlabel=name, ylim=(0, 1.2), title=f"Sze 3.5 pull-out: {name}")
    ax[0].set_ylabel("P / P_max")
    ax[0].legend(fontsize=6)
    return {"load_displacement.png": captioned(
        fig, f"R = 4.953, L = 10.35, h = 0.094, E = 10.5e6, nu = 0.3125; octant, "
             f"(arc x axial) symmetric macro-elements; w_A prescribed, Exudyn SolveStatic, {steps} steps")}


def main(argv=None):
    args = _study.parser("sze_pullout", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    if args.quick:
        plan = [("FNMC", 3, 2, "corrected", 12, 1.5)]
    else:
        plan = ([("FNMC", n, m, "corrected", 60, 2.9) for n, m in ((6, 4), (12, 8), (16, 12), (24, 16))]
                + [(e, 12, 8, "corrected", 60, 2.9) for e in ("TN1", "TN2", "SNQ", "TNL", "TN1Q")]
                + [("FNMC", 12, 8, "svk", 60, 2.9)])
    cases = {f"{e}-{law}-{n}x{m}": dict(element=e, n_arc=n, n_axial=m, law=law, load_steps=k, w_max=w)
             for e, n, m, law, k, w in plan}
    if not args.quick:
        cases["TNL-rs-corrected-12x8"] = dict(element="TNL", n_arc=12, n_axial=8, law="corrected", load_steps=60,
                                              w_max=2.9, reduced_shear=True)
    cost = {k: p["n_arc"] * p["n_axial"] * (3 if p["element"] == "SNQ" else 1) for k, p in cases.items()}
    res = run_cases(args, cases, run_case, CaseStore(out), cost)
    rows = [table_row(c) for c in res.values()]
    steps = plan[0][4]
    summary = dict(study="sze_pullout", quick=args.quick, rows=rows, figures={"curves": "load_displacement.png"},
                   reference=REFERENCE.tolist(), table_levels=list(TABLE_LEVELS),
                   total_wall_time_s=sum(c["wall_time_s"] for c in res.values()),
                   setup=dict(mesh="octant, (arc x axial) symmetric macro-elements mapped onto the cylinder",
                              solver=f"SolveStatic, displacement control of w_A in {steps} equal steps"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    for r in rows:
        at1 = r["P1.0"]
        vals = ", ".join(f"{q} {at1[q]:.3f}" if at1[q] is not None else f"{q} -" for q in QUANTITIES)
        print(f"{r['element']:5s} {r['law']:9s} {r['mesh']:7s} {r['elements']:5d} triangles: at P_max {vals} "
              f"(ref 2.768, 4.551, 3.269); {r['status']}, {r['wall_time_s']:.0f} s")
    return summary


if __name__ == "__main__":
    main()
