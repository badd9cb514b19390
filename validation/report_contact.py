"""REPORT.md section of the contact study (validation/contact.py, issue 25): reference against ours
for the bounce, the incline, the weight at rest, the drape and the undamped bounce's energy."""
from __future__ import annotations


def _pc(x):
    return "-" if x is None else f"{100 * x:+.2f} %"


def contact(s, folder):
    st = s["setup"]
    law = st["contact"]
    drop = "\n".join(
        f"| E = {r['E']:.0e} Pa | {r.get('points', 'nodes')} | {r['step']:g} | {1e3 * r['rise_ref']:.4f} | {1e3 * r['rise']:.4f} | "
        f"{_pc(r['rise_error'])} | {1e3 * r['duration_ref']:.4f} | {1e3 * r['duration']:.4f} | {_pc(r['duration_error'])} |"
        for r in sorted(s["drop"], key=lambda r: (r["E"], r.get("points", "nodes"))))
    slide = "\n".join(
        f"| {r['mu']:g} | {r['time']:g} | {r['step']:g} | {r['coulomb']:.5f} | {r['regularized']:.5f} | {r['distance']:.5f} | "
        f"{_pc(r['vs_coulomb'])} | {_pc(r['vs_regularized'])} | "
        + ("-" if r["creep_bound"] is None else f"{1e3 * r['creep_bound']:.3f} mm ({r['distance'] / r['creep_bound']:.3f} of it)")
        + " |" for r in sorted(s["slide"], key=lambda r: r["mu"]))
    rest = "\n".join(f"| {r['triangles']} | {r['stiffness']:.3g} | {r['force_vs_weight']:.1e} | {r['lateral']:.1e} | "
                     f"{100 * r['penetration_over_h']:.4f} % | {r['n_active']} |" for r in sorted(s["rest"], key=lambda r: r["nm"]))
    d = s["drape"]
    drape = "\n".join(
        f"| {r['nm']} x 1 ({r['elements']}) | {d['theta_elastica_deg']:.2f} | {r['theta_deg']:.2f} | {_pc(r['vs_elastica'])} | "
        f"{_pc(r['vs_finest'])} | {r['resolution_deg']:.1f} | {100 * r['tip_vs_elastica']:.2f} % | {100 * r['tip_vs_finest']:.2f} % | "
        f"{100 * r['penetration_over_h']:.3f} % |" for r in d["rows"])
    energy = "\n".join(
        f"| {r['step']:g} | {len(r['impacts'])} | {r['impacts'][0]['steps_in_contact'] if r['impacts'] else '-'} | "
        + ", ".join(_pc(x["loss"]) for x in r["impacts"]) + f" | {_pc(r['drift_in_contact'])} |"
        for r in sorted(s["energy"], key=lambda r: -r["step"]))
    figs = "" if folder is None else "\n".join(f"![{k}]({folder}/{v})" for k, v in s["figures"].items())
    sh = st["sheet"]
    return f"""## 18. Penalty contact with rigid obstacles (issue 25, ours)

Plate: FNMC {st['plate']['L']} x {st['plate']['L']} x {st['plate']['h']} m, {st['plate']['nm']} x {st['plate']['nm']}
macro-elements (32 triangles), PlaneStressCorrectedSVK E = {st['plate']['E']:g} Pa, nu = {st['plate']['nu']}, rho = 1000;
`add_contact` with its points (mesh nodes, both faces; (a): also `points="quadrature"`) and law: k_a = {law['stiffness']:.3g} N/m^3, c_a = {law['damping']:.3g}
N s/m^3, onset {law['delta0']:g} m, damping ramp {law['delta_d']:g} m, v_eps = {law['v_eps']:g} m/s (the defaults of the
E = 1e8 plate); Exudyn GeneralizedAlpha (`default_settings`: spectral radius 1, modified Newton), step reduction off.

**(a) Stiff plate against a rigid body.** Dropped flat from touching at {st['v_drop']:.3f} m/s, the contact points
the mesh nodes (equal shares of each element's area) or `points="quadrature"` (6 points of a degree-4 area rule per
triangle with their weights' areas: a uniform pressure's consistent load). Reference: the rigid
plate, m z'' = -m g + sum of the same per-point law over the same points (solve_ivp Radau, rtol 1e-11). Bounce:
rise of the centre of mass above the start (ballistic after separation) [mm]; contact duration: first to last step
with a non-zero force [ms] (resolution one step) against the reference's exact one:

| plate | points | step [s] | rise, rigid | rise, ours | error | duration, rigid | ours | error |
|---|---|---|---|---|---|---|---|---|
{drop}

**(b) Incline** ({st['slope_deg']:g} deg, tan a = 0.577; distance of the centre of mass along the slope [m]; references:
Coulomb (g sin a - mu g cos a) t^2 / 2, and the rigid 1-DOF ODE with the regularized friction; mu > tan a: the creep
bound v_c t, v_c = v_eps r / sqrt(1 - r^2), r = tan a / mu):

| mu | t [s] | step [s] | Coulomb | regularized ODE | ours | vs Coulomb | vs regularized | creep bound |
|---|---|---|---|---|---|---|---|---|
{slide}

**(c) At rest** (in-plane rigid motions held, dynamic settling 5 ms, then Exudyn's static solve; default stiffness):

| triangles | k_a [N/m^3] | F_z / weight - 1 | lateral / weight | deepest penetration / h | active points |
|---|---|---|---|---|---|
{rest}

**(d) Sheet draped over a cylinder** ({sh['L']} x {sh['W']} x {sh['h']} m, E = {sh['E']:g} Pa, nu = 0, radius {sh['R']} m,
gravity in {sh['load_steps']} load steps, Newton on the kernels with `PenaltyContact`). Reference: the inextensible
heavy elastica (lift-off where the hanging part's moment is E I / (R + h/2)); contact half angle theta_c [deg] from
the outermost bottom point carrying a force (resolution: the corner-node spacing L / (2 nm) over R); the free end's distance from the
elastica's and from the finest mesh's, over L/2:

| mesh (triangles) | theta_c elastica | ours | vs elastica | vs finest | resolution [deg] | tip vs elastica | tip vs finest | penetration / h |
|---|---|---|---|---|---|---|---|---|
{drape}

**(e) Energy of an undamped bounce** (the base plate E = 1e8, damping = 0, no friction; total = kinetic + gravity +
strain + penalty energy; loss per impact = 1 - E_after / E_before, negative = gained; drift: the largest |E / E(0) - 1|
up to the end of the first impact; spectral radius 1, the setting with no numerical damping):

| step [s] | impacts | steps in contact | loss per impact | drift in contact |
|---|---|---|---|---|
{energy}

{figs}

**Difference.** Where a check misses its 1 % goal the table says by how much. (a) With the nodes as contact
points the E x 1000 plate is not yet rigid against this contact spring: the contact frequency sqrt(k_a A / m) =
3.1e3 rad/s (the default k_a = 1e4 rho h g / h = 9.8e7 N/m^3) lies near its lowest free-free bending frequencies,
and the nodal point forces (equal area shares) are not the consistent load of a uniform pressure (they load the
nodal positions only, none of the slopes), so the impact excites bending: the rise is 0.96 % high and the force
ends 8.2 % later (with the earlier law, no damping cap and a 1e-2 h ramp: 2.1 % and 34 %). The quadrature points
load it consistently (tests/test_contact.py: sum A_p W_p^T n = int S^T n dA to 1e-14 on FNMC, TN2, SNQ and the
rectangle), a flat impact then decelerates every point alike and the E x 1000 plate bounces as the rigid body:
+0.00 % rise, -0.04 % duration (one step), as E x 1e4 and 1e5 do. (b) Sliding: the regularized friction is below Coulomb while |v_t| is comparable
to v_eps, which leaves a distance excess that decays as 2 mu g cos a v_eps / (a'^2 t) (a' the Coulomb
acceleration; 0.66 % at 0.5 s): ours meets the regularized ODE to 0.01 % and Coulomb to 0.5 % at 0.5 s (1 % is
reached from about 0.3 s on). Sticking is a creep at v_c, 10 mm/s at the default v_eps = 1e-2 m/s (0.994 of the
bound v_c t at 0.5 s): a smaller friction_velocity lowers it in proportion. (c) The weight is carried to 1.3e-13
with the deepest point 0.02 % of h in (the default stiffness: 1e-4 h from the weight; the onset, 1e-5 h, is
passed). (d) The
coarse sheets are stiffer in this large-deflection bending (their tips lie 26 % and 2.3 % of L/2 off the
elastica's at 10 and 20 elements; 10 x 1 does not wrap at all), and a stiffer sheet wraps less; at 40 x 1 and
finer the tip lies within a fraction of a percent of the elastica's, and theta_c within a point spacing (it is
read off the outermost loaded point: the lift-off carries a concentrated force, which the next point beyond the
exact angle takes). (e) Spectral radius 1 removes no energy, but the trapezoidal rule conserves a linear
spring's energy, not that of the penalty switching on and off within a step: at h = 1e-4 s an impact
spans 12 steps (0.79 ms: about half the contact period 2 pi sqrt(rho h / k_a) = 2.0 ms), 20 steps per contact
period, and the first impact gains 1.5 % (later ones, with the plate vibrating and landing unevenly, change
it by up to 1.8 %). The library's step for impacts, `Contact.recommended_step()` = T_c / 40 (5.02e-5 s here;
models/plate_drop.py's default), meets 1 %: 0.37 % at the first impact and at most 0.51 % over the five
impacts of 0.4 s; 2e-5 s: 0.035 %, 1e-5 s: 0.009 % (about h^2).
"""
