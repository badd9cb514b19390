"""A thin sheet draped over a rigid cylinder under gravity: shape, contact arc and end sag.

Sheet 0 <= x <= ``--length``, 0 <= y <= ``--width``, thickness ``--thickness`` (default a polymer
(PET-like) sheet 0.6 x 0.1 x 0.5e-3 m, E 3 GPa, nu 0.35, rho 1400; element FNMC-AS, the README's
choice for thin plates, with PlaneStressCorrectedSVK, the law without Poisson thickness
locking: add_plate then gives no LockingWarning), ``--nm`` x 1 symmetric macro-elements. It starts
flat, its bottom face touching the top line of a rigid :class:`Cylinder` of radius ``--radius``
(0.2 m) whose axis runs along y under the sheet's middle x = L/2 (z = 0 there). Gravity -z.
Held only against its in-plane rigid motions (x of the nodes on the middle line x = L/2,
y of the middle node: a symmetry condition, no load), it drapes: a damped dynamic run
(mass-proportional Rayleigh ``--alpha`` [1/s], overdamping the draping so that it creeps to rest;
GeneralizedAlpha ``--spectral-radius``), then (``--static``, default on) Exudyn's static
solve from that state to remove what motion is left (the sheet's own gravity cannot be
load-stepped statically, so it cannot start there from the flat state).

Contact stiffness: the library's default (``--stiffness 0``, the default here): 1e4 rho h g0 / h =
1.4e8 N/m^3 (the weight presses 1e-4 h in). Measured with it on 32 triangles: the run completes, none
of the 500 steps needs Exudyn's step reduction (2151 Newton iterations) and the static solve converges.
Before solve_dynamic's contact tolerance (multibody/contact_tolerance.py: Newton's absolute goal 1e-7 of
the weight (1e-8 when this was measured) instead of Exudyn's 1e-10 N, under this sheet's residual round-off of 1.1-1.6e-10 N) Exudyn
halved 33-37 of the steps as the sheet came to rest, and the static solve failed in some runs. The
library's first default, E / L_e (4.2e10 N/m^3 here),
inverted an element in the first steps with default_settings' modified Newton (32 triangles, h = 2e-3 s:
step 14; 96 triangles, 6.9e10: step 20, and at h = 5e-4 s step 5); full Newton (``--newton full``) ran
there but costs a jacobian per iteration.

Why a polymer, not the 0.5 mm steel: a cantilever part of length a bends the sheet by q a^2 / (2 D)
at the cylinder; it wraps the cylinder only where that exceeds 1 / R. Steel 0.5 mm over 0.3 m:
0.7 1/m against 1 / R = 5 1/m (a line contact); the polymer sheet: 8.3 1/m, so it wraps an arc.
The small-slope estimate of the free length, a = sqrt(2 D / (q R)), gives the contact half angle
(L/2 - a) / R (a rough check: the real free part turns through large angles).

Printed and in ``meta.summary``: the contact half-angles on both sides [deg] (from the contact
points carrying a force: their angle from the top about the axis), the sag of the free ends below
the top of the sheet [m], the total contact force against the weight, Newton statistics. JSON:
``t``, ``end_sag`` (both ends, every output step) [m], ``force`` (total contact force) [N], ``shape``
(x, z of the middle-line nodes at the end) [m], ``contact_points`` (x, z, angle [deg], force [N]), ``meta``.

    python models/sheet_on_cylinder.py [--out sheet.json --plot sheet.png]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu
import numpy as np

from exudyn_ancf_tri import (Cylinder, PlaneStressCorrectedSVK, RayleighDamping, add_contact, add_plate,
                             default_settings, plate, solve_dynamic, solve_static)
from exudyn_ancf_tri.results.files import atomic_path, write_json
from models.step_log import G, StepLog


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC-AS")
    ap.add_argument("--nm", type=int, default=4, help="macro-elements along x (8 triangles each; 1 across)")
    ap.add_argument("--length", type=float, default=0.6, help="L [m]")
    ap.add_argument("--width", type=float, default=0.1, help="W [m]")
    ap.add_argument("--thickness", type=float, default=0.5e-3, help="h [m]")
    ap.add_argument("--youngs-modulus", type=float, default=3e9, help="E [Pa]")
    ap.add_argument("--poisson", type=float, default=0.35)
    ap.add_argument("--density", type=float, default=1400.0, help="rho [kg/m^3]")
    ap.add_argument("--radius", type=float, default=0.2, help="cylinder radius R [m]")
    ap.add_argument("--friction", type=float, default=0.0, help="Coulomb coefficient")
    ap.add_argument("--points", default="nodes+midpoints", help="contact point set (add_contact's points=)")
    ap.add_argument("--alpha", type=float, default=20.0, help="mass-proportional damping alpha [1/s]")
    ap.add_argument("--end-time", type=float, default=1.0, help="T of the damped run [s]")
    ap.add_argument("--step", type=float, default=2e-3, help="time step h [s]")
    ap.add_argument("--spectral-radius", type=float, default=0.8, help="generalized-alpha rho_inf")
    ap.add_argument("--newton", default="modified", choices=["full", "modified"],
                    help="default_settings' modified Newton or full Newton (see the module docstring)")
    ap.add_argument("--stiffness", type=float, default=0.0,
                    help="areal contact stiffness [N/m^3]; 0: the library's default (see the module docstring)")
    ap.add_argument("--static", action=argparse.BooleanOptionalAction, default=True,
                    help="a static solve from the end of the damped run")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def build(args):
    mbs = exu.SystemContainer().AddSystem()
    L, W, h, R = args.length, args.width, args.thickness, args.radius
    law = PlaneStressCorrectedSVK(args.youngs_modulus, args.poisson, args.density)
    # the bottom face 1 um above the cylinder's top line: touching, not penetrating, at the start
    mesh = plate(args.element, L, W, h, nm=args.nm, ny=1, pattern="symmetric", origin=(0.0, 0.0, R + h / 2 + 1e-6))
    body = add_plate(mbs, mesh, law, gravity=[0, 0, -G],
                     damping=RayleighDamping(alpha=args.alpha) if args.alpha > 0 else None)
    middle = np.flatnonzero(np.isclose(mesh.straight[:, 0], L / 2))
    centre = mesh.node_at([L / 2, W / 2, mesh.straight[0, 2]])
    body.fix_coordinates([mesh.coordinate_index(k, "r", "x") for k in middle]
                         + [mesh.coordinate_index(centre, "r", "y")])
    cyl = Cylinder([L / 2, 0.0, 0.0], [0.0, 1.0, 0.0], R)
    contact = add_contact(body, cyl, friction=args.friction, points=args.points, side="bottom",
                          stiffness=args.stiffness or None)
    line = np.flatnonzero(np.isclose(mesh.straight[:, 1], W / 2))
    line = line[np.argsort(mesh.straight[line, 0])]
    ends = [line[0], line[-1]]
    top = R + h / 2

    def end_sag(mbs_, t, sensorNumbers, factors, configuration):
        q = body.coordinates(configuration)
        return [float(top - q[mesh.position_indices[k, 2]]) for k in ends]

    sensors = {"end_sag": body.add_user_sensor(end_sag), "force": contact.add_force_sensor()}
    log = StepLog(mbs)
    mbs.Assemble()
    return mbs, body, contact, sensors, log, line


def contact_arc(body, contact, args) -> dict:
    """The contact points carrying a force now: positions, angle from the top about the axis
    (positive towards +x) [deg], force [N]; the half-angles of the arc on both sides [deg]."""
    u = body.coordinates() - body.q_ref
    x = contact.law.positions(u[contact.coordinates])            # (P, 3)
    f = contact.point_forces()
    on = np.flatnonzero(np.linalg.norm(f, axis=1) > 0.0)
    angle = np.degrees(np.arctan2(x[on, 0] - args.length / 2, x[on, 2]))
    pts = dict(x=x[on, 0], y=x[on, 1], z=x[on, 2], angle_deg=angle, force=np.linalg.norm(f[on], axis=1))
    half = dict(minus_x=float(-angle.min()) if len(on) else 0.0, plus_x=float(angle.max()) if len(on) else 0.0)
    return dict(points=pts, half_angle_deg=half)


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m = results["meta"]
    fig, ax = plt.subplots(1, 3, figsize=(14, 3.9))
    fig.subplots_adjust(bottom=0.22, wspace=0.35, left=0.06, right=0.98)
    R, xc = m["radius"], m["length"] / 2
    phi = np.linspace(0, 2 * np.pi, 200)
    ax[0].fill(xc + R * np.sin(phi), R * np.cos(phi), color="0.85", label="cylinder")
    sh, cp = results["shape"], results["contact_points"]
    ax[0].plot(sh["x"], sh["z"], "b.-", lw=1, label="middle line")
    ax[0].plot(cp["x"], cp["z"], "r.", ms=4, label="contact points")
    ax[0].set(xlabel="x [m]", ylabel="z [m]", aspect="equal", ylim=(min(sh["z"]) - 0.05, R + 0.05))
    ax[0].legend(fontsize=7)
    t, sag = np.asarray(results["t"]), np.asarray(results["end_sag"])
    ax[1].plot(t, 1e3 * sag[:, 0], label="end x = 0")
    ax[1].plot(t, 1e3 * sag[:, 1], "--", label="end x = L")
    ax[1].set(xlabel="t [s]", ylabel="end sag below the top [mm]")
    ax[1].legend(fontsize=8)
    F = np.asarray(results["force"])
    ax[2].plot(t, F[:, 2] / m["summary"]["weight_N"])
    ax[2].set(xlabel="t [s]", ylabel="vertical contact force / weight")
    s = m["summary"]
    fig.text(0.01, 0.01, f"{m['element']} {m['triangles']} triangles, h {m['thickness']} m, E {m['youngs_modulus']:g}, "
             f"R {R} m: contact half-angles {s['half_angle_deg']['minus_x']:.1f} / {s['half_angle_deg']['plus_x']:.1f}"
             f" deg (estimate {s['half_angle_estimate_deg']:.1f}), end sag {1e3 * s['end_sag_m'][0]:.1f} mm; "
             f"wall {m['wall_time_s']:.1f} s", fontsize=7)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    mbs, body, contact, sensors, log, line = build(args)
    st = default_settings(args.end_time, args.step, spectral_radius=args.spectral_radius, solution_file=False,
                          modified_newton=args.newton == "modified")
    t0, status, error = time.perf_counter(), "completed", None
    static_ok, data = None, None
    try:
        solve_dynamic(mbs, st, progress=False, updateInitialValues=args.static)
        data = {k: np.asarray(mbs.GetSensorStoredData(s)) for k, s in sensors.items()}    # SolveStatic overwrites them
        if args.static:
            sag_dynamic = [float(v) for v in mbs.GetSensorValues(sensors["end_sag"])]
            static_ok = bool(solve_static(mbs, st, check_supports=False))
    except Exception as exc:                  # the data recorded so far are still written
        status, error = f"failed: {exc}", exc
    wall = time.perf_counter() - t0
    if error is not None and data is None:
        data = {k: np.asarray(mbs.GetSensorStoredData(s)) for k, s in sensors.items()}
    t = data["force"][:, 0] if data["force"].ndim == 2 else np.zeros(0)
    series = {k: (v[:, 1:] if v.ndim == 2 else np.zeros((0, 3))) for k, v in data.items()}
    mesh, h, R, L = body.mesh, args.thickness, args.radius, args.length
    q = body.coordinates()
    shape = dict(x=q[mesh.position_indices[line, 0]], z=q[mesh.position_indices[line, 2]])
    arc = contact_arc(body, contact, args)
    weight = body.mass_properties()["mass"] * G
    D = args.youngs_modulus * h ** 3 / (12 * (1 - args.poisson ** 2))
    a = np.sqrt(2 * D / (args.density * h * G * R))           # small-slope free length [m]
    top = R + h / 2
    summary = dict(weight_N=weight, half_angle_deg=arc["half_angle_deg"],
                   half_angle_estimate_deg=float(np.degrees(max(L / 2 - a, 0.0) / R)),
                   end_sag_m=[float(top - shape["z"][0]), float(top - shape["z"][-1])],
                   contact_force_over_weight=float(contact.total_force()[2] / weight),
                   active_points=contact.n_active(), max_penetration_m=contact.max_penetration(),
                   static_converged=static_ok)
    if args.static and error is None:
        summary["end_sag_dynamic_m"] = sag_dynamic
    meta = dict(model="sheet_on_cylinder", element=mesh.element.name, triangles=mesh.n_elements,
                coordinates=mesh.n_coordinates, length=L, width=args.width, thickness=h,
                youngs_modulus=args.youngs_modulus, density=args.density, radius=R, friction=args.friction,
                alpha=args.alpha, contact_stiffness=contact.stiffness, step=args.step, end_time=args.end_time,
                spectral_radius=args.spectral_radius, newton_method=args.newton, wall_time_s=wall, status=status,
                newton=log.summary(args.step, args.end_time), summary=summary)
    results = dict(t=t, **series, shape=shape, contact_points=arc["points"], meta=meta)
    if args.out:
        write_json(args.out, results)
    if args.plot and len(t):
        plot(results, args.plot)
    if error is not None:
        raise error
    s, n = summary, meta["newton"]
    print(f"{meta['element']} {meta['triangles']} triangles, {1e3 * h:g} mm sheet on R = {R} m: contact half-angles "
          f"{s['half_angle_deg']['minus_x']:.2f} / {s['half_angle_deg']['plus_x']:.2f} deg (small-slope estimate "
          f"{s['half_angle_estimate_deg']:.1f}), {s['active_points']} points in contact; end sag "
          f"{1e3 * s['end_sag_m'][0]:.2f} / {1e3 * s['end_sag_m'][1]:.2f} mm below the top; contact force / weight "
          f"{s['contact_force_over_weight']:.6f}; static {static_ok}; {n['steps_reduced']} of {n['nominal_steps']} "
          f"steps reduced, {n['newton_iterations']} Newton iterations; {status}, {wall:.1f} s")
    return results


if __name__ == "__main__":
    main()
