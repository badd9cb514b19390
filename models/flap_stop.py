"""A flexible flap on a motor-driven hub swinging into a rigid stop: the impact force history.

Hub: an ``ObjectRigidBody`` (steel disc, radius ``--hub-radius``, Tait-Bryan node) on a revolute
joint about the horizontal y axis through the origin (CoordinateConstraints hold its position and
its x, z rotations, as in models/spinning_blade.py), driven by a motor torque ``--torque`` [N m]
about +y (ramped in smoothly over ``--spin-up`` s; +y turns the flap's tip down). Flap: a plate
r <= x <= r + L, -c/2 <= y <= c/2, z = 0 (default aluminium 0.3 x 0.1 x 0.002 m, FNMC,
PlaneStressCorrectedSVK, Kelvin-Voigt damping ``--eta``), clamped to the hub along its root edge
x = r (``add_clamp(..., to=hub)``), horizontal and at rest at t = 0; gravity -z. Stop: a rigid
:class:`Box` bar across the flap's path (along y, wider than the flap) whose face meets the
flap's bottom face at radius ``--stop-radius`` (default r + 0.8 L) when the flap has turned by
``--stop-angle`` deg. Penalty contact, friction ``--friction``, areal stiffness ``--stiffness``
(default 0: the library's default, 1e4 rho h g0 / h = 2.6e8 N/m^3 here; measured with it: 0 of 1500
steps reduced, the first impact 8.6 % of h deep, peak 332 N). The library's first default, E / L_e
(2e12 N/m^3 for this aluminium flap), inverted an element in the impact step at h = 2e-4 and 1e-4 s;
1e10 at h = 2e-4 s inverts one too. Damping: the library's default for that stiffness. The peak force
of a penalty impact depends on the stiffness and the step (16 triangles: 1460 N at 1e10 / 1e-4 s, 640 N
at 1e9 / 2e-4 s): the impulse, not the peak, is the robust number.

Recorded every step: ``force`` (total contact force, ``Contact.add_force_sensor``) [N],
``contact`` ([max penetration [m], active points, contact moment about the hub axis against the drive [N m]]),
``hub_angle`` [rad], ``tip`` (x, y, z of the mid-chord tip) [m]. Printed: the hub angle and time at
first contact, the peak contact force and its time, the force before the impact (zero), the
final contact moment against the drive (torque + the flap's gravity moment), step reductions.

    python models/flap_stop.py [--out flap.json --plot flap.png]

JSON keys: ``t``, ``force``, ``contact``, ``hub_angle``, ``tip``, ``meta`` (``summary``, ``newton``).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
from exudyn.utilities import InertiaCylinder

from exudyn_ancf_tri import (Box, KelvinVoigtDamping, PlaneStressCorrectedSVK, add_clamp, add_contact, add_plate,
                             default_settings, plate, solve_dynamic)
from exudyn_ancf_tri.results.files import atomic_path, write_json
from models.step_log import G, StepLog
from models.spinning_blade import ramp

HUB_THICKNESS = 0.02          # m, steel disc
BAR = (0.025, 0.01)           # half sizes of the stop bar's section: along the span, along the normal [m]


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC")
    ap.add_argument("--nm", type=int, default=4, help="macro-elements along the span (chord: nm // 2, at least 1)")
    ap.add_argument("--length", type=float, default=0.3, help="span L [m]")
    ap.add_argument("--width", type=float, default=0.1, help="chord c [m]")
    ap.add_argument("--thickness", type=float, default=0.002, help="h [m]")
    ap.add_argument("--youngs-modulus", type=float, default=70e9, help="E [Pa] (aluminium)")
    ap.add_argument("--poisson", type=float, default=0.3)
    ap.add_argument("--density", type=float, default=2700.0, help="rho [kg/m^3]")
    ap.add_argument("--eta", type=float, default=1e-4, help="Kelvin-Voigt damping time eta [s]")
    ap.add_argument("--hub-radius", type=float, default=0.05, help="r [m]")
    ap.add_argument("--torque", type=float, default=0.2, help="motor torque about +y [N m]")
    ap.add_argument("--spin-up", type=float, default=0.02, help="ramp time of the torque [s]")
    ap.add_argument("--stop-angle", type=float, default=10.0, help="hub angle at which the flap meets the stop [deg]")
    ap.add_argument("--stop-radius", type=float, default=None, help="distance of the contact line from the axis [m]")
    ap.add_argument("--friction", type=float, default=0.2)
    ap.add_argument("--stiffness", type=float, default=0.0,
                    help="areal contact stiffness [N/m^3]; 0: the library's default (see the module docstring)")
    ap.add_argument("--end-time", type=float, default=0.15, help="T [s]")
    ap.add_argument("--step", type=float, default=1e-4, help="time step h [s]")
    ap.add_argument("--spectral-radius", type=float, default=0.9, help="generalized-alpha rho_inf")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def stop_box(args) -> Box:
    """The bar: its face normal to the flap at the stop angle phi (the flap's normal turned by
    phi about y), touching the flap's bottom face along the line at ``stop_radius``."""
    phi = np.radians(args.stop_angle)
    Ry = np.array([[np.cos(phi), 0, np.sin(phi)], [0, 1, 0], [-np.sin(phi), 0, np.cos(phi)]])
    rho = args.stop_radius if args.stop_radius is not None else args.hub_radius + 0.8 * args.length
    e_r, e_n = Ry[:, 0], Ry[:, 2]                          # the turned flap's span and normal
    centre = rho * e_r - (args.thickness / 2 + BAR[1]) * e_n
    return Box(centre, [BAR[0], 0.75 * args.width, BAR[1]], rotation=Ry)


def build(args):
    mbs = exu.SystemContainer().AddSystem()
    r, L, c = args.hub_radius, args.length, args.width
    hub_inertia = InertiaCylinder(7800.0, HUB_THICKNESS, r, axis=1)
    hub = mbs.CreateRigidBody(inertia=hub_inertia, referencePosition=[0, 0, 0], nodeType=exu.NodeType.RotationRxyz,
                              gravity=[0, 0, -G], returnDict=True)
    node = hub["nodeNumber"]
    ground = mbs.AddNode(ei.NodePointGround())
    m_ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for k in (0, 1, 2, 3, 5):              # revolute joint about y: position and the x, z rotations held
        m = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=k))
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[m_ground, m]))
    mbs.CreateTorque(itemNumber=hub["bodyNumber"], loadVector=[0, args.torque, 0],
                     loadVectorUserFunction=lambda mbs_, t, load: [0, args.torque * ramp(t, args.spin_up), 0])
    law = PlaneStressCorrectedSVK(args.youngs_modulus, args.poisson, args.density)
    mesh = plate(args.element, L, c, args.thickness, nm=args.nm, ny=max(1, args.nm // 2), pattern="symmetric",
                 origin=(r, -c / 2, 0.0))
    body = add_plate(mbs, mesh, law, gravity=[0, 0, -G],
                     damping=KelvinVoigtDamping(args.eta) if args.eta > 0 else None)
    add_clamp(body, np.flatnonzero(np.isclose(mesh.straight[:, 0], r)), to=hub["bodyNumber"])
    stop = stop_box(args)
    contact = add_contact(body, stop, friction=args.friction, stiffness=args.stiffness or None)

    def contact_state(mbs_, t, sensorNumbers, factors, configuration):
        u = body.coordinates(configuration) - body.q_ref
        x = contact.law.positions(u[contact.coordinates])
        f = contact.point_forces(configuration)
        moment = -float(np.cross(x, f).sum(axis=0)[1])     # against the drive, about the hub axis (y)
        return [contact.max_penetration(configuration), float(np.count_nonzero(np.any(f != 0, axis=1))), moment]

    sensors = {"force": contact.add_force_sensor(), "contact": body.add_user_sensor(contact_state),
               "hub_angle": mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                                        outputVariableType=exu.OutputVariableType.Coordinates)),
               "tip": body.add_position_sensor([r + L, 0.0, 0.0])}
    log = StepLog(mbs)
    mbs.Assemble()
    return mbs, body, contact, stop, sensors, log


def summarize(t, force, contact, hub_angle, args, gravity_moment) -> dict:
    F = np.linalg.norm(force, axis=1)
    on = contact[:, 1] > 0
    out = dict(peak_force_N=float(F.max()) if len(F) else 0.0,
               max_penetration_m=float(contact[:, 0].max()) if len(t) else 0.0)
    out["max_penetration_over_h"] = out["max_penetration_m"] / args.thickness
    if on.any():
        k0, kp = int(np.argmax(on)), int(np.argmax(F))
        out.update(first_contact_t=float(t[k0]), first_contact_hub_angle_deg=float(np.degrees(hub_angle[k0])),
                   force_before_contact_N=float(F[:k0].max()) if k0 else 0.0,
                   peak_force_t=float(t[kp]), peak_hub_angle_deg=float(np.degrees(hub_angle[kp])),
                   final_contact_moment_Nm=float(contact[-1, 2]),
                   drive_moment_Nm=float(args.torque + gravity_moment),
                   final_active_points=int(contact[-1, 1]))
        off = np.flatnonzero(~on[k0:])
        k1 = k0 + int(off[0]) if len(off) else len(t)
        out["first_separation_t"] = float(t[k1]) if k1 < len(t) else None
        out["first_impulse_Ns"] = float(np.sum(F[k0:k1] * np.diff(t)[k0 - 1:k1 - 1])) if k0 else 0.0
    return out


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m, t = results["meta"], np.asarray(results["t"])
    F, k, phi = (np.asarray(results[n]) for n in ("force", "contact", "hub_angle"))
    s = m["summary"]
    fig, ax = plt.subplots(1, 3, figsize=(14, 3.9))
    fig.subplots_adjust(bottom=0.22, wspace=0.35, left=0.06, right=0.98)
    ax[0].plot(t, np.degrees(phi), label="hub angle")
    ax[0].axhline(m["stop_angle_deg"], color="k", ls=":", label="stop angle")
    ax[0].set(xlabel="t [s]", ylabel="angle [deg]")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, np.linalg.norm(F, axis=1))
    ax[1].set(xlabel="t [s]", ylabel="|contact force| [N]")
    ax[2].plot(t, k[:, 2], label="contact moment against the drive")
    ax[2].axhline(s.get("drive_moment_Nm", 0), color="k", ls=":", label="torque + flap gravity moment")
    ax[2].set(xlabel="t [s]", ylabel="moment [N m]")
    ax[2].legend(fontsize=8)
    n = m["newton"]
    fig.text(0.01, 0.01, f"{m['element']} {m['triangles']} triangles, torque {m['torque']} N m, stop at "
             f"{m['stop_angle_deg']} deg; peak {s.get('peak_force_N', 0):.1f} N at t = {s.get('peak_force_t', 0):.4f} s; "
             f"h = {m['step']} s: {n['steps_reduced']} of {n['nominal_steps']} steps reduced; wall {m['wall_time_s']:.1f} s",
             fontsize=7)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    mbs, body, contact, stop, sensors, log = build(args)
    st = default_settings(args.end_time, args.step, spectral_radius=args.spectral_radius, solution_file=False)
    t0, status, error = time.perf_counter(), "completed", None
    try:
        solve_dynamic(mbs, st, progress=False)
    except Exception as exc:                  # the data recorded so far are still written
        status, error = f"failed: {exc}", exc
    wall = time.perf_counter() - t0
    data = {k: np.asarray(mbs.GetSensorStoredData(s)) for k, s in sensors.items()}
    t = data["force"][:, 0] if data["force"].ndim == 2 else np.zeros(0)
    series = {k: (v[:, 1:] if v.ndim == 2 else np.zeros((0, 3))) for k, v in data.items()}
    series["hub_angle"] = series["hub_angle"][:, 4] if len(t) else np.zeros(0)     # the rotation about y
    mp = body.mass_properties()
    gravity_moment = float(mp["mass"] * G * mp["centre_of_mass"][0])      # about +y at the horizontal start
    summary = summarize(t, series["force"], series["contact"], series["hub_angle"], args, gravity_moment) if len(t) else {}
    meta = dict(model="flap_stop", element=body.mesh.element.name, triangles=body.mesh.n_elements,
                coordinates=body.mesh.n_coordinates, length=args.length, width=args.width, thickness=args.thickness,
                youngs_modulus=args.youngs_modulus, torque=args.torque, spin_up=args.spin_up,
                stop_angle_deg=args.stop_angle, stop=repr(stop), friction=args.friction, eta=args.eta,
                contact_stiffness=contact.stiffness, step=args.step, end_time=args.end_time,
                flap_mass_kg=mp["mass"], gravity_moment_horizontal_Nm=gravity_moment,
                wall_time_s=wall, status=status, newton=log.summary(args.step, args.end_time), summary=summary)
    results = dict(t=t, **series, meta=meta)
    if args.out:
        write_json(args.out, results)
    if args.plot and len(t):
        plot(results, args.plot)
    if error is not None:
        raise error
    s, n = summary, meta["newton"]
    print(f"{meta['element']} {meta['triangles']} triangles, torque {args.torque} N m: first contact at t = "
          f"{s.get('first_contact_t', float('nan')):.4f} s, hub angle {s.get('first_contact_hub_angle_deg', float('nan')):.2f}"
          f" deg (stop {args.stop_angle} deg); force before 0 N: {s.get('force_before_contact_N', float('nan')):.3g} N; "
          f"peak {s['peak_force_N']:.1f} N at t = {s.get('peak_force_t', float('nan')):.4f} s; max penetration "
          f"{100 * s['max_penetration_over_h']:.2f} % of h; final contact moment {s.get('final_contact_moment_Nm', 0):.4f}"
          f" N m (torque + flap gravity at 0 deg: {s.get('drive_moment_Nm', 0):.4f}); {n['steps_reduced']} of "
          f"{n['nominal_steps']} steps reduced, {n['newton_iterations']} Newton iterations; {status}, {wall:.1f} s")
    return results


if __name__ == "__main__":
    main()
