"""A deploying solar array: a rigid boom on a revolute joint carrying two flexible plate
panels joined by a hinge line, falling under gravity; joint gaps and energy balance.

Geometry (all horizontal, z = 0, and at rest at t = 0; gravity -z):
- boom: a rigid slender brick (``mbs.CreateRigidBody``, Euler-parameter node) 0 <= x <= l_b,
  square section s x s centred on the line y = H/2, z = 0; revolute joint to ground
  (``mbs.CreateRevoluteJoint``) about the y axis through (0, H/2, 0). The boom ends in a
  yoke: its frame carries the panel's root line x = l_b, 0 <= y <= H.
- panel 1: l_b <= x <= l_b + L, 0 <= y <= H; its root edge x = l_b joined to the boom by
  ``add_hinge(..., to=boom, axis=y)`` (``--root hinge``, default) or ``add_clamp(..., to=boom)``
  (``--root clamp``).
- panel 2 (``--layout inline``, default): l_b + L <= x <= l_b + 2L, 0 <= y <= H, hinged to
  panel 1 along x = l_b + L (``add_hinge(panel1, nodes, panel2)``; an accordion fold parallel
  to the boom's axis: a planar triple pendulum with flexible links); ``--layout side``:
  l_b <= x <= l_b + L, H <= y <= 2H, hinged along panel 1's edge y = H (a line along x,
  across the boom's axis: the motion is spatial, panel 2 unfolds sideways while the array
  swings down, twisting panel 1). The corner (l_b, H) that this line shares with the root
  line is joined by a spherical joint between the panels (connections.py refuses a second
  connection on a node already joined to the boom).

Outputs per output step: ``gap`` = [max distance over the node pairs of the panel-1 / panel-2
hinge line, max distance of panel 1's root nodes from the boom's material points they were
joined to (p + R X_local), distance of the boom's pivot from the joint's ground point] [m];
``energy`` = [kinetic, gravity potential (zero at t = 0), strain] [J] of the whole system
(and of each body: ``energy_panel1``, ``energy_panel2``, ``energy_boom``):
``PlateBody.add_energy_sensor`` for each panel plus the boom's 1/2 m v.v + 1/2 w.J w and
-m g.(x - x0) from Exudyn's body outputs; ``boom_angle`` (rotation about +y, positive: the
boom's tip going down; continuous) [rad]; ``tip``: x, y, z of panel 2's far free corner [m]. Undamped by
default (generalized-alpha rho_inf = 1), so that the total energy's drift measures the
integration and the joints, not numerical damping.

    python models/hinged_panels.py [--root clamp] [--layout inline] [--out panels.json --plot panels.png]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu
import exudyn.graphics as graphics
import exudyn.itemInterface as ei
import numpy as np
from exudyn.utilities import InertiaCuboid

from exudyn_ancf_tri import SaintVenantKirchhoff, add_clamp, add_hinge, add_plate, plate
from exudyn_ancf_tri.results.files import atomic_path, write_json
from models import common
from models.rigid_pendulum import rigid_energy_sensor


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC", help="FNMC, TN1, TN1Q, TN2, TNL, SNQ or RECT")
    ap.add_argument("--pattern", default="symmetric", choices=["symmetric", "asymmetric"])
    ap.add_argument("--nm", type=int, default=2, help="macro-elements per panel side (RECT: elements per side)")
    ap.add_argument("--panel-length", type=float, default=0.5, help="L, along x [m]")
    ap.add_argument("--panel-width", type=float, default=0.4, help="H, along y [m]")
    ap.add_argument("--thickness", type=float, default=0.003, help="panel thickness [m]")
    ap.add_argument("--youngs-modulus", type=float, default=70e9, help="E [Pa] (aluminium)")
    ap.add_argument("--poisson", type=float, default=0.3, help="nu [-]")
    ap.add_argument("--density", type=float, default=2700.0, help="rho of panels and boom [kg/m^3]")
    ap.add_argument("--boom-length", type=float, default=0.5, help="l_b [m]")
    ap.add_argument("--boom-section", type=float, default=0.04, help="s, side of the boom's square section [m]")
    ap.add_argument("--root", default="hinge", choices=["hinge", "clamp"], help="panel 1 to the boom")
    ap.add_argument("--layout", default="inline", choices=["inline", "side"],
                    help="panel 2 beyond panel 1 (hinge along y, planar motion) or beside it (hinge along x, "
                         "spatial motion)")
    ap.add_argument("--end-time", type=float, default=1.0, help="T [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="time step h [s]")
    ap.add_argument("--spectral-radius", type=float, default=1.0,
                    help="generalized-alpha rho_inf (1: no numerical damping)")
    ap.add_argument("--write-period", type=float, default=None, help="sensor output period [s] (default: every step)")
    ap.add_argument("--newton-tolerance", type=float, default=1e-8, help="Newton relative tolerance")
    ap.add_argument("--solver", default="GeneralizedAlpha", help="Exudyn DynamicSolverType name (implicit)")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def _shifted(mesh, dx: float, dy: float):
    """The mesh moved by (dx, dy) in its plane: straight points and reference positions."""
    mesh.straight[:, 0] += dx
    mesh.straight[:, 1] += dy
    mesh.q0[mesh.position_indices[:, 0]] += dx
    mesh.q0[mesh.position_indices[:, 1]] += dy
    return mesh


def _on(mesh, axis: int, value: float) -> np.ndarray:
    return np.flatnonzero(np.isclose(mesh.straight[:, axis], value))


def build(args, mbs=None) -> common.Run:
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    L, H, lb, s = args.panel_length, args.panel_width, args.boom_length, args.boom_section
    g = np.asarray(common.GRAVITY)
    # boom, EP node at its centre of mass; revolute joint at its root
    inertia = InertiaCuboid(density=args.density, sideLengths=[lb, s, s])
    centre = np.array([lb / 2, H / 2, 0.0])
    boom = mbs.CreateRigidBody(inertia=inertia, referencePosition=list(centre), gravity=list(g),
                               graphicsDataList=[graphics.Brick(size=[lb, s, s], color=graphics.color.red)],
                               returnDict=True)
    b_obj, b_node = boom["bodyNumber"], boom["nodeNumber"]
    pivot = np.array([0.0, H / 2, 0.0])
    ground = mbs.AddObject(ei.ObjectGround())
    mbs.CreateRevoluteJoint(itemNumbers=[ground, b_obj], position=list(pivot), axis=[0, 1, 0],
                            useGlobalFrame=True, axisRadius=s / 2, axisLength=1.2 * s)
    # panels
    law = SaintVenantKirchhoff(args.youngs_modulus, args.poisson, args.density)
    m1 = _shifted(plate(args.element, L, H, args.thickness, nm=args.nm, pattern=args.pattern), lb, 0.0)
    if args.layout == "side":
        m2 = _shifted(plate(args.element, L, H, args.thickness, nm=args.nm, pattern=args.pattern), lb, H)
        line, axis = _on(m1, 1, H), [1.0, 0.0, 0.0]
        tip_point = [lb + L, 2 * H, 0.0]
    else:
        m2 = _shifted(plate(args.element, L, H, args.thickness, nm=args.nm, pattern=args.pattern), lb + L, 0.0)
        line, axis = _on(m1, 0, lb + L), [0.0, 1.0, 0.0]
        tip_point = [lb + 2 * L, H, 0.0]
    p1 = add_plate(mbs, m1, law, gravity=g)
    p2 = add_plate(mbs, m2, law, gravity=g, color=(0.9, 0.6, 0.1, 1.0))
    root = _on(m1, 0, lb)
    if args.root == "hinge":
        root_items = add_hinge(p1, root, to=b_obj, axis=[0.0, 1.0, 0.0])
    else:
        root_items = add_clamp(p1, root, to=b_obj)
    # A node already joined to the boom cannot take a second connection in connections.py (its
    # registry refuses it as redundant, though a plate-to-plate hinge there constrains the other
    # panel's node only): the corner the two lines share in the side layout gets a spherical joint
    # between the panels' NodePoints instead (positions; the line's tangent is held at its other nodes).
    shared = np.intersect1d(line, root)
    line_items = add_hinge(p1, np.setdiff1d(line, shared), p2, axis=axis)
    for k in shared:
        X = m1.straight[k]
        line_items.append(mbs.AddObject(ei.ObjectJointSpherical(markerNumbers=[p1.marker(X), p2.marker(X)])))
    partners = np.array([m2.node_at(m1.straight[k]) for k in line])
    X_root = m1.q0[m1.position_indices[root]] - centre          # root nodes in the boom frame (R0 = I)

    def boom_state(configuration):
        p = np.asarray(mbs.GetNodeOutput(b_node, exu.OutputVariableType.Position, configuration))
        R = np.asarray(mbs.GetNodeOutput(b_node, exu.OutputVariableType.RotationMatrix, configuration)).reshape(3, 3)
        return p, R

    def gaps(mbs_, t, sensorNumbers, factors, configuration):
        q1, q2 = p1.coordinates(configuration), p2.coordinates(configuration)
        hinge = np.linalg.norm(q1[m1.position_indices[line]] - q2[m2.position_indices[partners]], axis=1).max()
        p, R = boom_state(configuration)
        rootgap = np.linalg.norm(q1[m1.position_indices[root]] - (p + X_root @ R.T), axis=1).max()
        pivotgap = np.linalg.norm(p + R @ (pivot - centre) - pivot)
        return [float(hinge), float(rootgap), float(pivotgap)]

    def angle(mbs_, t, sensorNumbers, factors, configuration):
        _, R = boom_state(configuration)
        return [float(np.arctan2(R[0, 2], R[0, 0]))]

    e1, e2 = p1.add_energy_sensor(), p2.add_energy_sensor()
    eb = rigid_energy_sensor(mbs, [(b_obj, inertia)])

    def total(mbs_, t, sensorNumbers, factors, configuration):
        return list(np.sum([mbs.GetSensorValues(k, configuration) for k in (e1, e2, eb)], axis=0))

    def user(fn):
        return mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=fn,
                                                   storeInternal=True, writeToFile=False))
    sensors = {"gap": user(gaps), "boom_angle": user(angle), "tip": p2.add_position_sensor(tip_point),
               "energy_panel1": e1, "energy_panel2": e2, "energy_boom": eb}
    sensors["energy"] = user(total)
    mbs.Assemble()
    masses = [p1.mass_properties()["mass"], p2.mass_properties()["mass"], inertia.Mass()]
    meta = dict(model="hinged_panels", element=m1.element.name,
                mesh=f"2 panels of {args.nm}x{args.nm} "
                     f"{'elements' if m1.element.cell == 'quad' else args.pattern + ' macro-elements'}, "
                     f"{m1.n_elements} elements each",
                elements=m1.n_elements + m2.n_elements, coordinates=m1.n_coordinates + m2.n_coordinates + 7,
                solver=args.solver, step=args.step, spectral_radius=args.spectral_radius, end_time=args.end_time,
                root=args.root, layout=args.layout, root_nodes=len(root), hinge_nodes=len(line),
                connectors=dict(root=len(root_items), hinge=len(line_items)),
                masses_kg=dict(panel1=masses[0], panel2=masses[1], boom=masses[2]),
                boom=dict(length=lb, section=s, node="RigidBodyEP", joint="revolute about y through "
                          f"{pivot.tolist()}"),
                gap_columns=["hinge line panel 1 / panel 2", "panel 1 root / boom", "boom pivot / ground"],
                energy_columns=["kinetic", "gravity potential", "strain"])
    return common.Run(mbs, sensors, meta)


def summarize(results: dict) -> dict:
    """Maximum gaps [m] and the energy balance: drift = max |E(t) - E(0)| over the run,
    relative to the peak kinetic energy."""
    gap = np.asarray(results["gap"])
    en = np.asarray(results["energy"])
    out = {}
    if len(gap):
        out.update(max_gap_hinge_m=float(gap[:, 0].max()), max_gap_root_m=float(gap[:, 1].max()),
                   max_gap_pivot_m=float(gap[:, 2].max()))
    if len(en):
        tot = en.sum(axis=1)
        drift = np.abs(tot - tot[0])
        out.update(peak_kinetic_J=float(en[:, 0].max()), peak_strain_J=float(en[:, 2].max()),
                   energy_drift_J=float(drift.max()), energy_drift_final_J=float(tot[-1] - tot[0]),
                   energy_drift_rel=float(drift.max() / max(en[:, 0].max(), 1e-300)))
    return out


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m, t = results["meta"], np.asarray(results["t"])
    fig, ax = plt.subplots(1, 4, figsize=(17, 3.9))
    fig.subplots_adjust(bottom=0.2, wspace=0.4, left=0.05, right=0.98)
    ax[0].plot(t, np.degrees(np.asarray(results["boom_angle"])[:, 0]))
    ax[0].set(xlabel="t [s]", ylabel="boom angle [deg] (0: horizontal, +: tip down)")
    gap = np.asarray(results["gap"])
    for k, lab in enumerate(m["gap_columns"]):
        ax[1].semilogy(t, np.maximum(gap[:, k], 1e-18), label=lab)
    ax[1].set(xlabel="t [s]", ylabel="joint gap [m]")
    ax[1].legend(fontsize=8)
    en = np.asarray(results["energy"])
    tot = en.sum(axis=1)
    for k, lab in enumerate(m["energy_columns"]):
        ax[2].plot(t, en[:, k], label=lab)
    ax[2].set(xlabel="t [s]", ylabel="energy, all bodies [J]")
    ax[2].legend(fontsize=8)
    ax[3].plot(t, tot - tot[0], "k")
    ax[3].set(xlabel="t [s]", ylabel="total energy - total(0) [J]")
    s = m.get("summary", {})
    fig.text(0.01, 0.01, f"{m['element']} {m['mesh']}; root {m['root']}, layout {m['layout']}; {m['solver']} "
             f"h = {m['step']} s, rho_inf = {m['spectral_radius']}; max gaps {s.get('max_gap_hinge_m', 0):.1e} / "
             f"{s.get('max_gap_root_m', 0):.1e} m, energy drift {s.get('energy_drift_rel', 0):.1e} of peak kinetic; "
             f"wall {m.get('wall_time_s', 0):.1f} s", fontsize=7)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    run = build(args)
    error = None
    try:
        results = common.simulate(run, argparse.Namespace(**{**vars(args), "out": None, "plot": None}))
    except Exception as exc:           # the data recorded so far are still written
        error = exc
        results = common.collect(run, float("nan"), f"failed: {exc}")
    if len(results["t"]):              # the sensor's angle lies in (-pi, pi]: made continuous
        results["boom_angle"] = np.unwrap(np.asarray(results["boom_angle"]), axis=0)
    results["meta"]["summary"] = summarize(results)
    if args.out:
        write_json(args.out, results)
    if args.plot and len(results["t"]):
        plot(results, args.plot)
    if error is not None:
        raise error
    m, s = results["meta"], results["meta"]["summary"]
    print(f"{m['element']} {m['mesh']}, root {m['root']}, layout {m['layout']}: max gap hinge "
          f"{s['max_gap_hinge_m']:.2e} m, root {s['max_gap_root_m']:.2e} m, pivot {s['max_gap_pivot_m']:.2e} m; "
          f"energy drift {s['energy_drift_J']:.2e} J = {s['energy_drift_rel']:.2e} of peak kinetic "
          f"{s['peak_kinetic_J']:.3g} J; boom angle {np.degrees(results['boom_angle'][-1, 0]):.1f} deg at "
          f"t = {results['t'][-1]:.3g} s; {m['status']}, {m['wall_time_s']:.1f} s")
    return results


if __name__ == "__main__":
    common.run_script(main)
