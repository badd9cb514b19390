"""Penalty contact of plates with rigid obstacles (issue 25): a stiff plate's bounce against a rigid
body, sliding and sticking on an incline, the weight at rest, a sheet draped over a cylinder, and the
energy of an undamped bounce.

Plate (a, b, c, e): FNMC 0.4 x 0.4 x 0.01 m, 2 x 2 macro-elements (32 triangles; rest: also 4 x 4),
PlaneStressCorrectedSVK(E = 1e8 Pa, nu = 0.3, rho = 1000 kg/m^3), gravity 9.81 m/s^2, the contact
points and law of ``add_contact`` (mesh nodes, both faces; default stiffness k_a = 1e4 rho h g / h =
9.8e7 N/m^3 and damping c_a = 3.1e4 N s/m^3 of this plate unless stated), Exudyn GeneralizedAlpha
(``default_settings``: spectral radius 1, modified Newton), Exudyn's step reduction off.

(a) Drop: E x 1000 (1e11 Pa; also x 1e4, x 1e5), the base plate's contact law (k_a, c_a, onset, damping ramp) at
``points="quadrature"`` (and E x 1000 at the nodes), the
plate flat and touching (g = 0) at 0.94 m/s downwards (a 4.5 cm fall). Reference: the rigid plate,
a 1-DOF ODE m z'' = -m g + sum_p F_p(z, z') over the same points with
``kernels.contact.penalty_forces`` (solve_ivp Radau, rtol 1e-11, contact end as an event). Bounce
height: the rise of the centre of mass above its start, z + z'^2 / (2 g) after separation (its
flight is exactly ballistic); contact duration: first to last step with a non-zero total force
(resolution one step, against the reference's exact duration).
(b) Incline: the plate rotated rigidly onto Plane(normal (sin a, 0, cos a)), a = 30 deg, at rest;
distance of the centre of mass along the slope against the Coulomb formula (g sin a - mu g cos a)
t^2 / 2 (mu = 0.2 < tan a) and against the same 1-DOF ODE with the regularized friction
mu N v / sqrt(v^2 + v_eps^2) (v_eps = 1e-2 m/s, the default). mu = 0.8 > tan a sticks up to the
regularization's creep: the steady creep speed is v_c = v_eps r / sqrt(1 - r^2), r = tan a / mu
(10 mm/s here), so the bound on the displacement is v_c t.
(c) Rest: the plate laid on Plane(), in-plane rigid motions held, a short dynamic settling then
Exudyn's static solve: the total contact force against the weight, the deepest penetration against h.
(d) Drape: a sheet 0.4 x 0.02 x 0.0005 m, E = 1e8 Pa, nu = 0 (bending stiffness E h^3 / 12 per
width, no anticlastic coupling), rho = 1000, its centre on top of Cylinder(radius 0.05 m, axis y),
the centre line's x held; FNMC 10 / 20 / 30 / 40 / 60 x 1 macro-elements; gravity in 40 load steps, Newton on
the kernels (elastic force + ``PenaltyContact``, the law of ``add_contact``, no Exudyn). References:
the inextensible Euler-Bernoulli elastica (the sheet follows the cylinder at mid-surface radius
R + h/2 up to the lift-off angle theta_c, where the hanging part's moment is E I / (R + h/2);
shooting, brentq) and the finest mesh. Contact angle: polar angle of the outermost bottom point
carrying a force (resolution: one node spacing over R); tip: the free end's position.
(e) Energy: the base plate (E = 1e8) with damping = 0 and no friction dropped as in (a) (nodes), at the
default step ``Contact.recommended_step()`` = T_c / 40 = 5.02e-5 s; total energy = kinetic + gravity potential +
strain + penalty energy, before and after each impact, also at steps 1e-4 ... 1e-5 s.

Measured (the default law, k_a = 1e4 rho h g / h, damping capped at the elastic force): (a) quadrature points:
E x 1e3, 1e4 and 1e5 all +0.00 % rise, -0.04 % duration (one step); the nodes at E x 1e3: +0.96 %, +8.2 % (they
load the nodal positions only: the impact bends the plate). (b) mu 0.2 at 0.5 s: +0.5 % against Coulomb, -0.01 %
against the regularized ODE; mu 0.8: 5.18 mm, 0.994 of the creep bound. (c) F / weight - 1 = 1.3e-13, penetration
0.02 % of h. (d) 40 x 1: theta_c 45.6 deg against the elastica's 43.9 (one point spacing), tip within 0.15 % of
L/2; 10 x 1 does not wrap at all. (e) recommended_step 5.02e-5 s: at most 0.51 % per impact over 0.4 s (five
impacts); h = 1e-4 s (20 steps per contact period): 1.5 % gained at the first impact, up to 1.8 % later; 2e-5:
0.035 %.

    python validation/contact.py [--quick]
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import write_json

G0, RHO = 9.81, 1000.0
PLATE = dict(element="FNMC", L=0.4, h=0.01, E=1e8, nu=0.3, nm=2)
V_DROP = float(np.sqrt(2 * G0 * 0.045))
SLOPE = np.radians(30.0)
SHEET = dict(element="FNMC", L=0.4, W=0.02, h=5e-4, E=1e8, nu=0.0, R=0.05, load_steps=40)


# ------------------------------------------------------------------ models
def _law(E, nu=PLATE["nu"]):
    from exudyn_ancf_tri import PlaneStressCorrectedSVK
    return PlaneStressCorrectedSVK(E, nu, RHO)


def base_contact_law(nm=PLATE["nm"]) -> dict:
    """The default contact parameters of the base plate (E = 1e8): k_a, c_a, delta0, delta_d, v_eps."""
    from exudyn_ancf_tri import plate
    from exudyn_ancf_tri.kernels.contact import default_parameters
    mesh = plate(PLATE["element"], PLATE["L"], PLATE["L"], PLATE["h"], nm=nm)
    return default_parameters(mesh, PLATE["E"], RHO * PLATE["h"])


def _plate_model(E, nm=PLATE["nm"], rotation=None, obstacle=None, **contact):
    """(mbs, body, contact, mass matrix scalar part, translation vector): the plate touching
    ``obstacle`` (default the ground plane) with its bottom face, rotated by ``rotation`` (3, 3)."""
    import exudyn as exu
    from exudyn_ancf_tri import Plane, add_contact, add_plate, plate
    h = PLATE["h"]
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mesh = plate(PLATE["element"], PLATE["L"], PLATE["L"], h, nm=nm, origin=(0, 0, h / 2))
    body = add_plate(mbs, mesh, _law(E), gravity=[0, 0, -G0], locking_warning=False)
    if rotation is not None:                       # a rigid rotation of every nodal vector, then a lift against round-off
        q = (mesh.q0.reshape(-1, 3) @ rotation.T)
        q[mesh.offsets[:-1]] += 1e-10 * rotation[:, 2]
        body.set_initial_coordinates(q.ravel())
    c = add_contact(body, Plane() if obstacle is None else obstacle, **contact)
    Ms = body.mass_matrix[0::3, 0::3].tocsr()
    trans = np.zeros(mesh.n_coordinates // 3)
    trans[mesh.offsets[:-1]] = 1.0
    return SC, mbs, body, c, Ms, trans


def _history_sensor(body, c, Ms, trans):
    """A sensor storing [x_c (3), v_c (3), F (3), kinetic, potential, strain, penalty energy] [m, m/s, N, J]."""
    m = float(trans @ Ms @ trans)

    def values(mbs, t, s, f, cfg):
        q, v = body.coordinates(cfg), body.velocities(cfg)
        xc = trans @ (Ms @ q.reshape(-1, 3)) / m
        vc = trans @ (Ms @ v.reshape(-1, 3)) / m
        u = (q - body.q_ref)[c.coordinates]
        return [*xc, *vc, *c.total_force(t, cfg), *body.energies(cfg), c.law.energy(u)]
    return body.add_user_sensor(values)


def _run(mbs, end, step):
    from exudyn_ancf_tri import default_settings, solve_dynamic
    st = default_settings(end, step, solution_file=False)
    st.timeIntegration.adaptiveStep = False          # every step must converge as it is
    t0 = time.perf_counter()
    ok = solve_dynamic(mbs, st, progress=False)
    return ok, time.perf_counter() - t0


def _series(mbs, s) -> dict:
    d = np.asarray(mbs.GetSensorStoredData(s))
    keys = ["t", "x", "y", "z", "vx", "vy", "vz", "Fx", "Fy", "Fz", "kinetic", "potential", "strain", "penalty"]
    return {k: d[:, i].tolist() for i, k in enumerate(keys)}


# ------------------------------------------------------------------ (a), (e) drop
def rigid_drop(m, v0, k_a, c_a, delta0, delta_d, points_z, areas, end):
    """The rigid plate's drop from touching at v0 downwards: solve_ivp of m z'' = -m g + sum F_p.
    Returns duration [s], rise [m] (z + z'^2 / 2g at the contact's end) and the history."""
    from scipy.integrate import solve_ivp
    from exudyn_ancf_tri.kernels.contact import penalty_forces
    P = len(points_z)
    n, H, zeros = np.tile([0.0, 0.0, 1.0], (P, 1)), np.zeros((P, 3, 3)), np.zeros((P, 3))

    def force(z, zd):
        v = zeros.copy()
        v[:, 2] = zd
        return penalty_forces(points_z + z, n, H, v, k_a * areas, c_a * areas, 0.0, delta0, 1.0, delta_d=delta_d)[:, 2].sum()

    def rhs(t, y):
        return [y[1], force(y[0], y[1]) / m - G0]

    def raw(t, y):                                   # the unclipped normal force per area (same gap at every point)
        pen = max(-(points_z[0] + y[0]), 0.0)
        fe = 0.5 * k_a * pen ** 2 / delta0 if pen < delta0 else k_a * (pen - 0.5 * delta0)
        return fe - c_a * min(pen / delta_d, 1.0) * y[1] if t > 0 else 1.0
    raw.terminal, raw.direction = True, -1
    sol = solve_ivp(rhs, (0.0, end), [0.0, -v0], method="Radau", rtol=1e-11, atol=1e-14, events=raw,
                    dense_output=True, max_step=end / 200)
    te, (ze, vze) = sol.t[-1], sol.y[:, -1]
    t = np.linspace(0, te, 200)
    return dict(duration=float(te), rise=float(ze + vze ** 2 / (2 * G0)), t=t.tolist(), z=sol.sol(t)[0].tolist(),
                F=[float(force(*sol.sol(ti))) for ti in t])


def drop_case(p: dict) -> dict:
    law = base_contact_law()
    contact = dict(stiffness=law["stiffness"], damping=law["damping"] if p["damping"] is None else p["damping"],
                   points=p.get("points", "nodes"))
    SC, mbs, body, c, Ms, trans = _plate_model(PLATE["E"] * p["E_factor"], **contact)
    s = _history_sensor(body, c, Ms, trans)
    body.set_rigid_body_velocity([0.0, 0.0, -V_DROP])
    mbs.Assemble()
    ok, wall = _run(mbs, p["end"], p["step"])
    out = dict(params=p, completed=bool(ok), seconds=wall, series=_series(mbs, s), contact=contact,
               mass=body.mass_properties()["mass"])
    if p.get("rigid"):
        bottom = c.law.points.chi == -1
        x0 = c.law.points.positions(body.mesh.q0)
        out["rigid"] = rigid_drop(out["mass"], V_DROP, law["stiffness"], contact["damping"], law["delta0"], law["delta_d"],
                                  x0[bottom, 2], c.law.points.area[bottom], 10 * p["end"])
    return out


def impacts(series) -> list[tuple[int, int]]:
    """(first, last) sample index of every run of samples with a non-zero total force."""
    on = np.abs(np.asarray(series["Fz"])) > 0
    edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
    return list(zip(edges[0::2], edges[1::2] - 1))


def drop_summary(c: dict) -> dict:
    s = c["series"]
    t, z, vz = (np.asarray(s[k]) for k in ("t", "z", "vz"))
    (i0, i1), = impacts(s)[:1] or [(0, 0)]
    duration = float(t[i1] - t[i0])
    rise = float(z[-1] - z[0] + vz[-1] ** 2 / (2 * G0))
    r = c["rigid"]
    return dict(step=c["params"]["step"], E=PLATE["E"] * c["params"]["E_factor"], points=c["params"].get("points", "nodes"),
                completed=c["completed"],
                duration=duration, duration_ref=r["duration"], duration_error=duration / r["duration"] - 1,
                rise=rise, rise_ref=r["rise"], rise_error=rise / r["rise"] - 1, restitution=float(np.sqrt(r["rise"] / (V_DROP ** 2 / (2 * G0)))),
                separated=bool(i1 < len(t) - 1), seconds=c["seconds"])


def energy_summary(c: dict) -> dict:
    s = c["series"]
    E = sum(np.asarray(s[k]) for k in ("kinetic", "potential", "strain", "penalty"))
    rows = []
    for i0, i1 in impacts(s):
        if i0 == 0 or i1 + 1 >= len(E):
            continue                                 # the run must be closed on both sides
        before, after = E[i0 - 1], E[i1 + 1]
        rows.append(dict(t=s["t"][i0], before=float(before), after=float(after), loss=float(1 - after / before),
                         steps_in_contact=int(i1 - i0 + 1)))
    i_first = impacts(s)[0]
    return dict(step=c["params"]["step"], completed=c["completed"], impacts=rows, E0=float(E[0]),
                max_loss=max((abs(r["loss"]) for r in rows), default=None), seconds=c["seconds"],
                drift_in_contact=float(np.abs(E[: i_first[1] + 2] / E[0] - 1).max()))


# ------------------------------------------------------------------ (b) incline
def slide_reference(t, mu, v_eps, a=SLOPE):
    """Distance [m] along the slope at times t of the rigid plate with the regularized friction."""
    from scipy.integrate import solve_ivp
    rhs = lambda _, y: [y[1], G0 * np.sin(a) - mu * G0 * np.cos(a) * y[1] / np.sqrt(y[1] ** 2 + v_eps ** 2)]  # noqa: E731
    return solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, method="Radau", rtol=1e-11, atol=1e-14).y[0]


def slide_case(p: dict) -> dict:
    from exudyn_ancf_tri import Plane
    a = SLOPE
    R = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    SC, mbs, body, c, Ms, trans = _plate_model(PLATE["E"], rotation=R, obstacle=Plane([0, 0, 0], R[:, 2]),
                                               friction=p["mu"])
    s = _history_sensor(body, c, Ms, trans)
    mbs.Assemble()
    ok, wall = _run(mbs, p["end"], p["step"])
    ser = _series(mbs, s)
    x = np.c_[ser["x"], ser["y"], ser["z"]]
    dist = (x - x[0]) @ R[:, 0]                      # along the slope, downhill
    return dict(params=p, completed=bool(ok), seconds=wall, t=ser["t"], distance=dist.tolist(),
                v_eps=c.law.v_eps, normal=float(np.mean(np.asarray([ser["Fx"], ser["Fy"], ser["Fz"]]).T[-10:] @ R[:, 2])),
                mass=body.mass_properties()["mass"])


def slide_summary(c: dict) -> dict:
    p, t, d = c["params"], np.asarray(c["t"]), np.asarray(c["distance"])
    mu, v_eps = p["mu"], c["v_eps"]
    coulomb = max(G0 * (np.sin(SLOPE) - mu * np.cos(SLOPE)), 0.0) * t[-1] ** 2 / 2
    regular = float(slide_reference(t, mu, v_eps)[-1])
    r = np.tan(SLOPE) / mu
    creep = v_eps * r / np.sqrt(1 - r ** 2) * t[-1] if r < 1 else None
    return dict(mu=mu, time=float(t[-1]), step=p["step"], distance=float(d[-1]), coulomb=float(coulomb),
                regularized=regular, vs_coulomb=(float(d[-1] / coulomb - 1) if coulomb else None),
                vs_regularized=float(d[-1] / regular - 1), creep_bound=creep, completed=c["completed"],
                normal_vs_weight=c["normal"] / (c["mass"] * G0 * np.cos(SLOPE)) - 1, seconds=c["seconds"])


# ------------------------------------------------------------------ (c) rest
def rest_case(p: dict) -> dict:
    from exudyn_ancf_tri import default_settings, solve_dynamic, solve_static
    SC, mbs, body, c, Ms, trans = _plate_model(PLATE["E"], nm=p["nm"])
    mesh, h = body.mesh, PLATE["h"]
    n0, n1 = mesh.node_at([0, 0, h / 2]), mesh.node_at([PLATE["L"], 0, h / 2])
    body.fix_coordinates([mesh.coordinate_index(n0, "r", "x"), mesh.coordinate_index(n0, "r", "y"),
                          mesh.coordinate_index(n1, "r", "y")])      # the in-plane rigid motions only
    mbs.Assemble()
    st = default_settings(0.005, 1e-4, solution_file=False)
    t0 = time.perf_counter()
    solve_dynamic(mbs, st, progress=False, updateInitialValues=True)     # into contact ...
    ok = solve_static(mbs, st, check_supports=False)                      # ... and to rest
    weight = body.mass_properties()["mass"] * G0
    F = c.total_force()
    return dict(params=p, completed=bool(ok), seconds=time.perf_counter() - t0, force_vs_weight=float(F[2] / weight - 1),
                lateral=float(np.abs(F[:2]).max() / weight), penetration_over_h=c.max_penetration() / h,
                n_active=c.n_active(), stiffness=c.stiffness, triangles=mesh.n_elements)


# ------------------------------------------------------------------ (d) drape
def elastica_drape(B, Rm, half):
    """Lift-off angle theta_c [rad] and the free part's shape (x, z from the lift-off point) of the
    inextensible heavy elastica of bending stiffness / weight per length B = E I / q [m^3] on a cylinder
    of mid-surface radius Rm [m], half length ``half`` [m] (module docstring)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    def shoot(theta):
        ell = half - Rm * theta                      # y = [x, z, tangent angle below horizontal, M / q]
        f = lambda s, y: [np.cos(y[2]), -np.sin(y[2]), y[3] / B, -(ell - s) * np.cos(y[2])]  # noqa: E731
        return solve_ivp(f, (0, ell), [0, 0, theta, B / Rm], rtol=1e-12, atol=1e-14, dense_output=True)
    th = np.linspace(1e-3, half / Rm - 1e-3, 100)
    v = [shoot(x).y[3, -1] for x in th]
    j = np.flatnonzero(np.diff(np.sign(v)))[0]
    theta = brentq(lambda x: shoot(x).y[3, -1], th[j], th[j + 1], xtol=1e-14)
    sol = shoot(theta)
    s = np.linspace(0, sol.t[-1], 100)
    x, z = sol.sol(s)[:2]
    return float(theta), x, z


def sheet_reference() -> dict:
    """The elastica's theta_c, its centre-line shape (x from the centre, z) and tip."""
    L, h, R = SHEET["L"], SHEET["h"], SHEET["R"]
    Rm = R + h / 2
    theta, x, z = elastica_drape(SHEET["E"] * h ** 2 / (12 * RHO * G0), Rm, L / 2)
    arc = np.linspace(0, theta, 50)
    X = np.r_[Rm * np.sin(arc), Rm * np.sin(theta) + x]                 # the free part's x, z: from the lift-off point
    Z = np.r_[Rm * np.cos(arc), Rm * np.cos(theta) + z] - R             # z = 0 at the cylinder's top
    return dict(theta=theta, x=X.tolist(), z=Z.tolist(), tip=[float(X[-1]), float(Z[-1])])


def drape_case(p: dict) -> dict:
    import scipy.sparse.linalg as spla
    from exudyn_ancf_tri import Cylinder, MeshKernels, plate
    from exudyn_ancf_tri.kernels.contact import PenaltyContact, contact_points, default_parameters
    L, W, h, R = SHEET["L"], SHEET["W"], SHEET["h"], SHEET["R"]
    t0 = time.perf_counter()
    mesh = plate(SHEET["element"], L, W, h, nm=p["nm"], ny=1, origin=(-L / 2, 0, h / 2))
    kern = MeshKernels(mesh, _law(SHEET["E"], SHEET["nu"]))
    law = default_parameters(mesh, SHEET["E"], RHO * h)
    cyl = Cylinder([0, 0, -R], [0, 1, 0], R)
    pc = PenaltyContact(contact_points(kern), cyl, law["stiffness"], 0.0, 0.0, law["delta0"], law["v_eps"],
                        delta_d=law["delta_d"])
    X = mesh.straight
    centre = np.flatnonzero(np.isclose(X[:, 0], 0.0))
    fixed = np.r_[[mesh.coordinate_index(k, "r", "x") for k in centre], mesh.coordinate_index(centre[0], "r", "y")]
    free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
    fg = kern.body_force([0, 0, -G0])
    weight = -fg[mesh.position_indices[:, 2]].sum()
    q = mesh.q0.copy()
    q[mesh.position_indices[:, 2]] -= 2 * law["delta0"]   # pressed in: the onset's stiffness is zero at g = 0
    iterations, lam, dlam = 0, 0.0, 1.0 / p.get("load_steps", SHEET["load_steps"])
    while lam < 1.0:                                 # load steps, halved where Newton does not converge
        target, trial = min(lam + dlam, 1.0), q.copy()
        for it in range(25):
            Q, K = kern.force_and_tangent(trial)
            Qc, Kc, _ = pc.force_and_jacobian(trial)
            res = (Q + Qc + target * fg)[free]
            if it and np.linalg.norm(res) <= 1e-8 * weight:      # relative to the sheet's weight [N]
                break
            dq = spla.spsolve((K + Kc).tocsc()[free][:, free], res)
            trial[free] += dq
            iterations += 1
            if np.abs(dq).max() <= 1e-13 * np.abs(trial).max():
                break                                # correction at round-off: the residual's floor
        else:
            dlam /= 2
            if dlam < 1e-4:
                raise RuntimeError(f"drape nm {p['nm']}: no convergence at load {target:.4f} (|res| {np.linalg.norm(res):.2e})")
            continue
        q, lam = trial, target
    f = pc.point_forces(q)
    x = pc.points.positions(q)
    active = (pc.points.chi == -1) & np.any(f != 0, axis=1)
    angle = np.arctan2(x[active, 0], x[active, 2] + R)
    line = np.flatnonzero(np.isclose(X[:, 1], 0.0) & (np.arange(len(X)) < mesh.n_corner_nodes))
    pos = q[mesh.position_indices[line]]
    order = np.argsort(X[line, 0])
    tip = pos[order[-1]]
    return dict(params=p, seconds=time.perf_counter() - t0, iterations=iterations, elements=mesh.n_elements,
                theta=float(0.5 * (angle.max() - angle.min())),
                line_x=pos[order, 0].tolist(), line_z=pos[order, 2].tolist(), tip=[float(tip[0]), float(tip[2])],
                penetration_over_h=float(pc.penetration(q).max() / h),
                arc=[float(angle.min()), float(angle.max())])


def drape_summary(cases: dict) -> dict:
    ref = sheet_reference()
    rows = sorted((c for c in cases.values() if c["params"]["kind"] == "drape"), key=lambda c: c["params"]["nm"])
    fine = rows[-1]
    scale = SHEET["L"] / 2
    out = [dict(nm=c["params"]["nm"], elements=c["elements"], theta_deg=np.degrees(c["theta"]),
                vs_elastica=c["theta"] / ref["theta"] - 1, vs_finest=c["theta"] / fine["theta"] - 1,
                resolution_deg=np.degrees(SHEET["L"] / (2 * c["params"]["nm"]) / SHEET["R"]), tip=c["tip"],   # corner-node spacing
                tip_vs_elastica=float(np.hypot(*np.subtract(c["tip"], ref["tip"])) / scale),
                tip_vs_finest=float(np.hypot(*np.subtract(c["tip"], fine["tip"])) / scale),
                penetration_over_h=c["penetration_over_h"], seconds=c["seconds"]) for c in rows]
    return dict(theta_elastica_deg=np.degrees(ref["theta"]), tip_elastica=ref["tip"], rows=out)


# ------------------------------------------------------------------ study
def cases_of(quick: bool) -> dict:
    drop_step = 2e-6 if quick else 1e-6
    law = base_contact_law()
    default_step = 2 * np.pi * np.sqrt(RHO * PLATE["h"] / law["stiffness"]) / 40    # Contact.recommended_step()
    quad = "quadrature"
    cases = {"drop-stiff": dict(kind="drop", E_factor=1e3, step=drop_step, end=1.2e-3, damping=None, rigid=True, points=quad),
             "drop-stiff-nodes": dict(kind="drop", E_factor=1e3, step=drop_step, end=1.2e-3, damping=None, rigid=True),
             "drop-stiffer": dict(kind="drop", E_factor=1e5, step=drop_step, end=1.2e-3, damping=None, rigid=True, points=quad),
             "energy-1e-04": dict(kind="energy", E_factor=1.0, step=1e-4, end=0.003 if quick else 0.4, damping=0.0),
             "energy-default": dict(kind="energy", E_factor=1.0, step=float(f"{default_step:.3g}"),
                                    end=0.003 if quick else 0.4, damping=0.0),
             "energy-2e-05": dict(kind="energy", E_factor=1.0, step=2e-5, end=0.003, damping=0.0),
             "rest-2": dict(kind="rest", nm=2)}
    for mu in (0.2, 0.8):                            # h = 1e-3 inverts an element at 0.06 s (mu 0.2)
        cases[f"slide-{mu:g}"] = dict(kind="slide", mu=mu, step=5e-4, end=0.06 if quick else 0.5)
    if quick:
        cases["drape-16"] = dict(kind="drape", nm=16, load_steps=10)
        return cases
    cases["rest-4"] = dict(kind="rest", nm=4)
    cases["drop-stiff-1e4"] = dict(kind="drop", E_factor=1e4, step=drop_step, end=1.2e-3, damping=None, rigid=True,
                                   points=quad)
    for step in (5e-5, 1e-5):
        cases[f"energy-{step:.0e}"] = dict(kind="energy", E_factor=1.0, step=step, end=0.003, damping=0.0)
    for nm in (10, 20, 30, 40, 60):
        cases[f"drape-{nm}"] = dict(kind="drape", nm=nm)
    return cases


def run_case(p: dict) -> dict:
    return {"drop": drop_case, "energy": drop_case, "slide": slide_case, "rest": rest_case, "drape": drape_case}[p["kind"]](p)


def summarize(cases: dict) -> dict:
    kind = lambda k: [c for c in cases.values() if c["params"]["kind"] == k]  # noqa: E731
    return dict(drop=[drop_summary(c) for c in kind("drop")], energy=[energy_summary(c) for c in kind("energy")],
                slide=[slide_summary(c) for c in kind("slide")],
                rest=[{k: v for k, v in c.items() if k != "params"} | dict(nm=c["params"]["nm"]) for c in kind("rest")],
                drape=drape_summary(cases))


def plot(summary: dict, cases: dict) -> dict:
    plt = pyplot()
    figs = {}
    fig, ax = plt.subplots(1, 3, figsize=(13, 4.0))
    for c in cases.values():
        p = c["params"]
        if p["kind"] == "drop":
            s, r = c["series"], c["rigid"]
            ax[0].plot(1e3 * np.asarray(s["t"]), s["Fz"], "-", lw=1.5,
                       label=f"plate E x {p['E_factor']:g}, {p.get('points', 'nodes')}, h = {p['step']:g} s")
            if p["E_factor"] == 1e3 and p.get("points") == "quadrature":     # the rigid reference of those points
                ax[0].plot(1e3 * np.asarray(r["t"]), r["F"], "k--", lw=1, label="rigid 1-DOF (solve_ivp)")
        elif p["kind"] == "energy":
            s = c["series"]
            E = sum(np.asarray(s[k]) for k in ("kinetic", "potential", "strain", "penalty"))
            ax[2].plot(s["t"], E / E[0] - 1, "-", lw=1, label=f"total, h = {p['step']:g} s, damping 0")
        elif p["kind"] == "slide":
            t = np.asarray(c["t"])
            ax[1].plot(t, c["distance"], "-", lw=1.5, label=f"plate mu = {p['mu']:g}")
            a = max(G0 * (np.sin(SLOPE) - p["mu"] * np.cos(SLOPE)), 0.0)
            ax[1].plot(t, a * t ** 2 / 2, "k:", lw=1)
    ax[0].set(xlabel="t [ms]", ylabel="total contact force Fz [N]", title="(a) stiff plate vs rigid body")
    ax[1].set(xlabel="t [s]", ylabel="distance along the slope [m]", title="(b) incline 30 deg (dotted: Coulomb)")
    ax[2].set(xlabel="t [s]", ylabel="E / E(0) - 1", title="(e) energy, undamped bounce")
    for a in ax:
        a.legend(fontsize=7)
    figs["contact_dynamics.png"] = captioned(fig, "FNMC 0.4 x 0.4 x 0.01 m, 32 triangles, rho 1000, the contact law of "
                                             "add_contact (k_a 9.8e7 N/m^3 of the E = 1e8 plate), GeneralizedAlpha "
                                             "spectral radius 1, modified Newton; drop at 0.94 m/s from touching")
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ref = sheet_reference()
    R = SHEET["R"]
    phi = np.linspace(0, 2 * np.pi, 200)
    ax.fill(R * np.sin(phi), R * np.cos(phi) - R, color="0.85", label="cylinder")
    ax.plot(np.r_[-np.asarray(ref["x"])[::-1], ref["x"]], np.r_[ref["z"][::-1], ref["z"]], "k-", lw=1.2,
            label=f"elastica, theta_c = {np.degrees(ref['theta']):.1f} deg")
    drapes = sorted((c for c in cases.values() if c["params"]["kind"] == "drape"), key=lambda c: c["params"]["nm"])
    for i, c in enumerate(drapes):
        th, r_arc = c["theta"], R - 0.004 * (i + 1)        # each mesh's contact arc on its own radius inside
        ax.plot(c["line_x"], c["line_z"], "o-", ms=2, lw=0.7, color=f"C{i}", label=f"{c['params']['nm']} x 1 FNMC, theta_c = {np.degrees(th):.1f} deg")
        arc = np.linspace(-th, th, 50)
        ax.plot(r_arc * np.sin(arc), r_arc * np.cos(arc) - R, "-", lw=3, alpha=0.6, color=f"C{i}")
    ax.set(xlabel="x [m]", ylabel="z [m]", title="(d) sheet draped over a cylinder: centre line, contact arc (inside)")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="lower center")
    figs["contact_drape.png"] = captioned(fig, "Sheet 0.4 x 0.02 x 0.0005 m, E 1e8, nu 0, rho 1000, cylinder R = 0.05 m; "
                                          "kernels Newton, gravity in 40 load steps, default penalty law")
    return figs


def main(argv=None):
    args = _study.parser("contact", __doc__.split("\n")[0]).parse_args(argv)
    out = results_dir(args)
    cases_in = cases_of(args.quick)
    cost = {k: dict(drop=3, energy=4, slide=2, rest=1, drape=p.get("nm", 1) / 10)[p["kind"]] for k, p in cases_in.items()}
    cases = run_cases(args, cases_in, run_case, CaseStore(out), cost)
    summary = dict(study="contact", quick=args.quick, **summarize(cases),
                   figures={"dynamics": "contact_dynamics.png", "drape": "contact_drape.png"},
                   setup=dict(plate=PLATE, sheet=SHEET, v_drop=V_DROP, slope_deg=float(np.degrees(SLOPE)),
                              contact=base_contact_law()))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, cases), out)
    for r in summary["drop"]:
        print(f"(a) drop E {r['E']:.0e} h {r['step']:g}: rise {r['rise']:.5e} ref {r['rise_ref']:.5e} ({r['rise_error']:+.2%}); "
              f"duration {r['duration']:.4e} ref {r['duration_ref']:.4e} ({r['duration_error']:+.2%})")
    for r in summary["slide"]:
        print(f"(b) mu {r['mu']:g} t {r['time']:g}: distance {r['distance']:.5e} Coulomb {r['coulomb']:.5e} "
              f"regularized {r['regularized']:.5e} (vs regularized {r['vs_regularized']:+.2%}); creep bound {r['creep_bound']}")
    for r in summary["rest"]:
        print(f"(c) rest nm {r['nm']}: F/W - 1 {r['force_vs_weight']:.1e}, penetration {r['penetration_over_h']:.2%} of h")
    d = summary["drape"]
    for r in d["rows"]:
        print(f"(d) drape nm {r['nm']}: theta {r['theta_deg']:.2f} deg (elastica {d['theta_elastica_deg']:.2f}, "
              f"{r['vs_elastica']:+.2%}; vs finest {r['vs_finest']:+.2%}); tip off elastica {r['tip_vs_elastica']:.2%} of L/2")
    for r in summary["energy"]:
        losses = ", ".join(f"{x['loss']:+.2e}" for x in r["impacts"])
        print(f"(e) energy h {r['step']:g}: loss per impact {losses}")
    return summary


if __name__ == "__main__":
    main()
