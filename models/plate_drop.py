"""A plate dropped onto the ground plane: impact, bounces and coming to rest (penalty contact).

Plate ``--length`` x ``--length`` x ``--thickness`` (default FNMC, 0.4 x 0.4 x 0.01 m, 2 x 2
symmetric macro-elements = 32 triangles, PlaneStressCorrectedSVK E 1e8, nu 0.3, rho 1000),
released at rest with its lowest point ``--height`` above the plane z = 0, flat (default) or
tilted by ``--angle`` degrees about the horizontal x axis through its centre (a rigid rotation
of the flat reference: the start is stress-free; the low edge is the one at y = 0). Gravity -z.
Contact: :func:`~exudyn_ancf_tri.multibody.contact.add_contact` with the library's default
stiffness and damping, Coulomb friction ``--friction``. The plate carries Rayleigh damping
(``--beta``, stiffness-proportional) so that its bending vibration dies out and it comes to rest.

Recorded every output step: ``centre`` (x, y, z of the mid-surface centre) [m], ``force`` (the
total contact force, ``Contact.add_force_sensor``) [N], ``contact`` ([max penetration [m], number
of active contact points]). Newton statistics from Exudyn's solver and a per-step log
(:class:`StepLog`): how many steps needed Exudyn's step reduction (a failed Newton, retried
with half the step).

Printed: bounce height of the centre (its highest point between the first separation and the
next touch, above its resting height) against the drop (a flat drop's restitution; a tilted plate
still turns and falls after its edge leaves the ground, so there it is not a rebound), the time to
rest (the centre within 1 % of h of its final height from then on), the contact force over the
last 20 ms against the weight, the deepest penetration / thickness, the step reductions.

    python models/plate_drop.py                                  # flat, 0.6 s
    python models/plate_drop.py --angle 30 --out drop30.json --plot drop30.png

JSON keys: ``t``, ``centre``, ``force``, ``contact``, ``meta`` (``summary``, ``newton``,
``first_contact``: the points touching at the first output step with contact).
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

from exudyn_ancf_tri import (Plane, PlaneStressCorrectedSVK, RayleighDamping, add_contact, add_plate,
                             default_settings, plate, solve_dynamic, transform_coordinates)
from exudyn_ancf_tri.kernels.contact import contact_points
from exudyn_ancf_tri.results.files import atomic_path, write_json
from models.step_log import G, StepLog



def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC", help="element name (FNMC, FNMC-AS, SNQ, ...)")
    ap.add_argument("--nm", type=int, default=2, help="symmetric macro-elements per side (8 triangles each)")
    ap.add_argument("--length", type=float, default=0.4, help="side of the square plate [m]")
    ap.add_argument("--thickness", type=float, default=0.01, help="h [m]")
    ap.add_argument("--youngs-modulus", type=float, default=1e8, help="E [Pa]")
    ap.add_argument("--poisson", type=float, default=0.3)
    ap.add_argument("--density", type=float, default=1000.0, help="rho [kg/m^3]")
    ap.add_argument("--height", type=float, default=0.045, help="drop height of the lowest point [m]")
    ap.add_argument("--angle", type=float, default=0.0, help="tilt about the horizontal x axis [deg]")
    ap.add_argument("--friction", type=float, default=0.3, help="Coulomb coefficient")
    ap.add_argument("--stiffness", type=float, default=None, help="areal contact stiffness [N/m^3] (default: library's)")
    ap.add_argument("--beta", type=float, default=2e-3,
                    help="Rayleigh stiffness-proportional damping of the plate [s] (zeta = beta omega / 2)")
    ap.add_argument("--end-time", type=float, default=0.6, help="T [s]")
    ap.add_argument("--step", type=float, default=None,
                    help="time step h [s] (default: the contact's recommended_step(), T_c / 40: 5.0e-5 s here)")
    ap.add_argument("--write-period", type=float, default=None, help="output period [s] (default: every step; an impact lasts about 1 ms)")
    ap.add_argument("--no-step-reduction", action="store_true",
                    help="Exudyn's adaptiveStep off: a failed Newton stops the run")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def tilted_start(body, angle_deg: float, height: float) -> np.ndarray:
    """Absolute coordinates (n,) of the plate rotated rigidly by ``angle_deg`` about the x axis
    through its centre and lifted so that its lowest face point (over the contact points,
    both faces) is ``height`` above z = 0."""
    mesh = body.mesh
    a = np.radians(angle_deg)
    R = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    c = body.mass_properties()["centre_of_mass"]
    q = transform_coordinates(mesh, mesh.q0, lambda X: (X - c) @ R.T + c,
                              lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    z_low = contact_points(body.kernels, "nodes", "both").positions(q)[:, 2].min()
    q[mesh.position_indices[:, 2]] += height - z_low
    return q


def build(args):
    """mbs, body, contact, sensors, step log; assembled."""
    mbs = exu.SystemContainer().AddSystem()
    h = args.thickness
    law = PlaneStressCorrectedSVK(args.youngs_modulus, args.poisson, args.density)
    mesh = plate(args.element, args.length, args.length, h, nm=args.nm, pattern="symmetric")
    body = add_plate(mbs, mesh, law, gravity=[0, 0, -G], locking_warning=False,
                     damping=RayleighDamping(beta=args.beta) if args.beta > 0 else None)
    body.set_initial_coordinates(tilted_start(body, args.angle, args.height))
    floor = add_contact(body, Plane([0, 0, 0], [0, 0, 1]), friction=args.friction, stiffness=args.stiffness)
    centre = [args.length / 2, args.length / 2, 0.0]
    first = {}

    def contact_state(mbs_, t, sensorNumbers, factors, configuration):
        f = floor.point_forces(configuration)
        active = np.flatnonzero(np.any(f != 0.0, axis=1))
        if len(active) and not first:        # the points of the first contact, where they are then
            u = body.coordinates(configuration) - body.q_ref
            x = floor.law.positions(u[floor.coordinates])
            first.update(t=float(t), points=x[active], nodes=floor.law.points.nodes[active],
                         labels=[floor.law.points.labels()[k] for k in active])
        return [floor.max_penetration(configuration), float(len(active))]

    sensors = {"centre": body.add_position_sensor(centre), "force": floor.add_force_sensor(),
               "contact": body.add_user_sensor(contact_state)}
    log = StepLog(mbs)
    mbs.Assemble()
    return mbs, body, floor, sensors, log, first


def time_to_rest(t, z, band: float) -> float:
    """First time after which z stays within ``band`` of its final value (nan: never)."""
    outside = np.flatnonzero(np.abs(z - z[-1]) > band)
    if not len(outside):
        return float(t[0])
    return float(t[outside[-1] + 1]) if outside[-1] + 1 < len(t) else float("nan")


def summarize(t, centre, force, contact, weight, h, drop) -> dict:
    """Bounce, rest and penetration numbers from the recorded series (see the module docstring)."""
    z, Fz = centre[:, 2], force[:, 2]
    on = Fz > 0
    out = dict(weight_N=weight, peak_force_N=float(Fz.max()) if len(Fz) else 0.0,
               max_penetration_m=float(contact[:, 0].max()) if len(t) else 0.0)
    out["max_penetration_over_h"] = out["max_penetration_m"] / h
    if on.any():
        k0 = int(np.argmax(on))
        out["first_contact_t"] = float(t[k0])
        off = np.flatnonzero(~on[k0:])
        z_rest = float(z[-1])
        if len(off):                                     # first flight: from separation to the next touch
            k1 = k0 + int(off[0])
            again = np.flatnonzero(on[k1:])
            k2 = k1 + int(again[0]) if len(again) else len(t)
            out["bounce_height_m"] = float(z[k1:k2].max() - z_rest)
        else:
            out["bounce_height_m"] = 0.0
        out["bounce_ratio"] = out["bounce_height_m"] / drop
        out["time_to_rest_s"] = time_to_rest(t, z, 0.01 * h)
        tail = t >= t[-1] - 0.02
        out["resting_force_over_weight"] = float(Fz[tail].mean() / weight)
        out["final_force_over_weight"] = float(Fz[-1] / weight)
        out["final_tangential_force_N"] = float(np.hypot(force[-1, 0], force[-1, 1]))
        out["final_penetration_over_h"] = float(contact[-1, 0] / h)
        out["final_active_points"] = int(contact[-1, 1])
    return out


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m, t = results["meta"], np.asarray(results["t"])
    c, F, k = (np.asarray(results[n]) for n in ("centre", "force", "contact"))
    h, s = m["thickness"], m["summary"]
    fig, ax = plt.subplots(1, 3, figsize=(14, 3.9))
    fig.subplots_adjust(bottom=0.22, wspace=0.35, left=0.06, right=0.98)
    ax[0].plot(t, 1e3 * c[:, 2])
    ax[0].set(xlabel="t [s]", ylabel="centre height [mm]")
    ax[1].plot(t, F[:, 2] / s["weight_N"], label="normal (z)")
    ax[1].plot(t, np.hypot(F[:, 0], F[:, 1]) / s["weight_N"], label="tangential")
    ax[1].set(xlabel="t [s]", ylabel="contact force / weight", yscale="symlog")
    ax[1].legend(fontsize=8)
    ax[2].plot(t, 100 * k[:, 0] / h)
    ax[2].set(xlabel="t [s]", ylabel="max penetration [% of h]")
    n = m["newton"]
    fig.text(0.01, 0.01, f"{m['element']} {m['triangles']} triangles, tilt {m['angle_deg']} deg, mu {m['friction']}, "
             f"k_a {m['contact_stiffness']:.3g} N/m^3; h = {m['step']} s: {n['steps_reduced']} of {n['nominal_steps']} "
             f"steps reduced, {n['newton_iterations']} Newton iterations; wall {m['wall_time_s']:.1f} s", fontsize=7)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    mbs, body, floor, sensors, log, first = build(args)
    if args.step is None:                    # the impacts' step: under 0.2 % energy error per undamped bounce
        args.step = float(f"{floor.recommended_step():.3g}")
    st = default_settings(args.end_time, args.step, write_period=args.write_period, solution_file=False)
    st.timeIntegration.adaptiveStep = not args.no_step_reduction
    t0, status, error = time.perf_counter(), "completed", None
    try:
        solve_dynamic(mbs, st, progress=False)
    except Exception as exc:                  # the data recorded so far are still written
        status, error = f"failed: {exc}", exc
    wall = time.perf_counter() - t0
    data = {k: np.asarray(mbs.GetSensorStoredData(s)) for k, s in sensors.items()}
    t = data["centre"][:, 0] if data["centre"].ndim == 2 else np.zeros(0)
    series = {k: (v[:, 1:] if v.ndim == 2 else np.zeros((0, 3))) for k, v in data.items()}
    weight = body.mass_properties()["mass"] * G
    centre_rest_drop = args.height        # the centre falls (about) as far as the lowest point
    summary = summarize(t, series["centre"], series["force"], series["contact"], weight, args.thickness,
                        centre_rest_drop) if len(t) else {}
    meta = dict(model="plate_drop", element=body.mesh.element.name, triangles=body.mesh.n_elements,
                coordinates=body.mesh.n_coordinates, length=args.length, thickness=args.thickness,
                youngs_modulus=args.youngs_modulus, density=args.density, angle_deg=args.angle, height=args.height,
                friction=args.friction, beta=args.beta, contact_stiffness=floor.stiffness,
                contact_damping=floor.damping, step=args.step, end_time=args.end_time,
                step_reduction=not args.no_step_reduction, wall_time_s=wall, status=status,
                contact_calls=dict(force=floor.n_force, jacobian=floor.n_jacobian),
                newton=log.summary(args.step, args.end_time), summary=summary,
                first_contact=first)
    results = dict(t=t, **series, meta=meta)
    if args.out:
        write_json(args.out, results)
    if args.plot and len(t):
        plot(results, args.plot)
    if error is not None:
        raise error
    s, n = summary, meta["newton"]
    print(f"{meta['element']} {meta['triangles']} triangles, tilt {args.angle:g} deg, drop {1e3 * args.height:.1f} mm: "
          f"bounce {1e3 * s.get('bounce_height_m', 0):.1f} mm ({100 * s.get('bounce_ratio', 0):.0f} %), "
          f"rest at t = {s.get('time_to_rest_s', float('nan')):.3f} s, resting force / weight "
          f"{s.get('resting_force_over_weight', float('nan')):.6f}, max penetration "
          f"{100 * s['max_penetration_over_h']:.3f} % of h (at rest {100 * s.get('final_penetration_over_h', 0):.4f} %); "
          f"{n['steps_reduced']} of {n['nominal_steps']} steps needed step reduction ({n['retries']} retries), "
          f"{n['newton_iterations']} Newton iterations, {n['jacobians']} jacobians; {status}, {wall:.1f} s")
    return results


if __name__ == "__main__":
    main()
