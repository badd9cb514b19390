"""Regenerate validation/REPORT.md from the studies' summary.json files (full runs).

    python validation/report.py [--results validation/results] [--quick]

Each section: what the paper reports, what we get (table, figure), the setup that made
it, and where and why the two differ.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from exudyn_ancf_tri.results.files import read_json, write_text
from report_materials import hyperelastic, laminate_abd, laminate_plate, laminate_twist  # noqa: F401  (sections, found by name)
from report_contact import contact  # noqa: F401  (section, found by name)

HERE = Path(__file__).resolve().parent
STUDIES = ["rigid_body_motion", "patch_test", "convergence", "continuity", "quasi_periodic", "shell_geometry",
           "sze_cantilever", "sze_annular", "sze_pullout", "locking", "closed_shells", "rotating_blade", "obstacle_course",
           "laminate_abd", "laminate_plate", "laminate_twist", "hyperelastic", "contact"]


def e(x):
    return f"{x:.3e}" if isinstance(x, (int, float)) else "-"


def fig(folder, name, alt):
    """Markdown image link; none for ``folder=None`` (the notebooks draw the figures themselves)."""
    return "" if folder is None else f"![{alt}]({folder}/{name})"


def rigid_body_motion(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['elements']} | {r['coordinates']} | {e(r['max_deviation_m'])} | "
                     f"{100 * r['max_deviation_over_L']:.4f} % | {e(r['rms_deviation_m'])} | {r['wall_time_s']:.1f} |"
                     for r in s["rows"])
    worst = max(r["max_deviation_over_L"] for r in s["rows"])
    return f"""## 1. Rigid-body motion (Sec. 9.1, Fig. 12)

**Paper.** The stiff pendulum (0.1 x 0.1 x 0.01 m, E = 2.1e9 Pa) meshed with one asymmetric
macro-element follows the rigid pendulum "in good agreement" over T = 1 s (figure only;
explicit Adams-Bashforth 4, dt = 5e-6 s).

**Ours.** Vertical position of B against the rigid model (ObjectRigidBody with the plate's
inertia on a revolute joint about A1-A2), T = {s['end_time']} s:

| element | elements | coordinates | max abs deviation [m] | max / L | RMS deviation [m] | wall [s] |
|---|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['tip'], 'tip displacement')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']}, h = {s['step']} s; supports: spherical joints at
A1 = (0, 0, 0) and A2 = (0, H, 0); B = (L, 0, 0). Total wall time {s['total_wall_time_s']:.0f} s.

**Difference.** The paper gives no numbers; every element stays within {100 * worst:.4f} % of L of the
rigid model. The residual deviation is the elastic sag of the E = 2.1e9 plate (it is the same for
all elements to within a factor 2), not a kinematic error: rigid motion gives zero strain to
round-off (tests/test_kernels.py). We integrate implicitly with h = 1e-3 s instead of
explicitly with 5e-6 s; the positions of A1, A2 and B are our definition (the figure is lost).
"""


def patch_test(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['coordinates']} | {r['zero_modes_free']} | {r['zero_modes_supported']} | "
                     f"{', '.join(f'{f:.1f}' for f in r['first_supported_hz'][:5])} | {e(r['patch_strain_error'])} | "
                     f"{e(r['patch_coordinate_error'])} |" for r in s["rows"])
    return f"""## 2. Patch test (Sec. 9.2)

**Paper.** A 10-triangle mesh of the rectangular plate (node table lost), supported with a
minimal set of displacement and gradient conditions at A1 and A2: "no zero spurious
eigenvalues were found", so constant strain states are captured.

**Ours.** Same count of modes below 1 Hz: 6 free-free (rigid-body modes), none supported; a
homogeneous finite strain (in-plane stretch and shear, traction-free faces, rotated by 0.8 rad)
imposed on the boundary nodes is reproduced inside by Newton's method:

| element | coordinates | zero modes, free | zero modes, supported | lowest supported frequencies [Hz] | max strain error | max coordinate error |
|---|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['patch'], 'patch test mesh and frequencies')}

**Setup.** {s['setup']['mesh']}, 0.1 x 0.1 x 0.01 m, E = 2.1e9 Pa, nu = 0.27, rho = 7860; supports: r at A1,
the x and z components of r at A2, r_z[x] at A1 (6 coordinates); {s['setup']['solver']}.

**Difference.** None in kind. Our mesh replaces the lost Table 3 (9 nodes, no two triangles
congruent); the ANCF rectangle cannot use triangles and takes an uneven 3 x 3 grid. The paper gives
no frequencies to compare with; ours differ between elements as their stiffness does (TNL is the
stiffest, locking in bending).
"""


def convergence(s, folder):
    out = [f"""## 3. Convergence (Sec. 9.3, Tables 4-8, Figs. 17-24)

**Paper.** The flexible pendulum (1 x 1 x 0.1 m, E = 2.1e6 Pa, T = 1 s, dt = 5e-5 s explicit) on
symmetric meshes of 128 ... 1568 triangles; normalized RMS errors against each element's own
finest mesh (TNL 16, SNQ, TN1, TN2 14, FNMC 12 macro-elements) decrease with refinement; TNL
converges slowest, TN1/TN2 like SNQ, FNMC fastest. Normalized RMS here and there:
sqrt(mean((y - y_ref)^2)) / (max(y_ref) - min(y_ref)) over the whole history.

**Ours.** Columns: displacement of B, eps_xx, eps_yy, eps_zz at C; ours, then the paper's
(Tables 4-7; Table 8, FNMC, did not survive the text extraction). Our reference is each element's
finest mesh: {', '.join(f'{k} N_m = {v}' for k, v in s['finest'].items())}.
"""]
    for element, rows in s["tables"].items():
        paper = s["paper_tables"].get(element, {})
        lines = [f"\n**{element}**\n", "| triangles | coordinates | wall [s] | B ours | B paper | eps_xx ours | eps_xx paper "
                 "| eps_yy ours | eps_yy paper | eps_zz ours | eps_zz paper |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            if "vs_own" not in r:
                lines.append(f"| {r['elements']} | {r['coordinates']} | {r['wall_time_s']:.0f} | reference | | | | | | | |")
                continue
            p = paper.get(str(r["elements"]))
            cells = []
            for i, q in enumerate(["B_z", "eps_xx", "eps_yy", "eps_zz"]):
                cells += [e(r["vs_own"][q]), e(p[i]) if p else "-"]
            lines.append(f"| {r['elements']} | {r['coordinates']} | {r['wall_time_s']:.0f} | " + " | ".join(cells) + " |")
        out.append("\n".join(lines))
    rates = "\n".join(f"| {el} | " + " | ".join(f"{r[q]:.2f}" for q in ["B_z", "eps_xx", "eps_yy", "eps_zz"]) + " | "
                      + (" | ".join(f"{s['paper_rates'][el][q]:.2f}" for q in ["B_z", "eps_xx", "eps_yy", "eps_zz"])
                         if el in s.get("paper_rates", {}) else " - | - | - | -") + " |"
                      for el, r in s.get("rates", {}).items() if r)
    out.append(f"""
**Rates.** Slope p of error ~ N_e^-p fitted over the rows above (log-log least squares; the
row next to the reference mesh exaggerates it, in the paper as here):

| element | B ours | eps_xx ours | eps_yy ours | eps_zz ours | B paper | eps_xx paper | eps_yy paper | eps_zz paper |
|---|---|---|---|---|---|---|---|---|
{rates}
""")
    common = "\n".join(f"| {el} | " + " | ".join(f"{r['elements']}: {e(r['vs_common']['B_z'])}" for r in rows) + " |"
                       for el, rows in s["tables"].items())
    ts = "\n".join(f"| {t['h']:.1e} | " + " | ".join(e(t['vs_smallest_step'][q]) for q in ["B_z", "eps_xx", "eps_yy", "eps_zz"]) + " |"
                   for t in s["timestep"])
    sp = s.get("spatial_error_at_timestep_mesh") or {}
    out.append(f"""
**Beyond the paper: one common reference ({s['common_reference']}).** Error of B (elements: error):

| element | meshes |
|---|---|
{common}

{second_reference(s)}

{fig(folder, s['figures']['errors'], 'errors against elements, coordinates and wall time')}

**Time step.** FNMC, N_m = {s['timestep_nm']}, against the smallest step (h = {min(s['plan']['steps']):.1e} s):

| h [s] | B | eps_xx | eps_yy | eps_zz |
|---|---|---|---|---|
{ts}

Spatial error of the same mesh against the finest FNMC (h = 1e-3 s): B {e(sp.get('B_z'))}, eps_xx
{e(sp.get('eps_xx'))}, eps_yy {e(sp.get('eps_yy'))}, eps_zz {e(sp.get('eps_zz'))}.

{fig(folder, s['figures']['timestep'], 'time step study')}

Histories at the finest meshes (Figs. 17-24 in kind):

{fig(folder, s['figures']['B_z'], 'B')} {fig(folder, s['figures']['eps_xx'], 'eps_xx')}
{fig(folder, s['figures']['eps_yy'], 'eps_yy')} {fig(folder, s['figures']['eps_zz'], 'eps_zz')}

**Setup.** {s['setup']['solver']}, h = {s['setup']['step']} s, T = {s['setup']['end_time']} s, symmetric pattern;
C = (0.5, 0.5, 0) is a node of every mesh (for TNL/SNQ the strain there is averaged over the
elements meeting at C, as the paper averages). Wall clock of the study:
{(s.get('study_wall_clock_s') or 0) / 60:.1f} min with 2 worker processes on 2 cores (the cases' own wall
times add up to {s['total_wall_time_s'] / 60:.0f} min; two ran at a time).

**Time against space.** At h = 1e-3 s the time-integration error of FNMC N_m = 4 (B
{e(s['timestep'][[t['h'] for t in s['timestep']].index(1e-3)]['vs_smallest_step']['B_z']) if any(t['h'] == 1e-3 for t in s['timestep']) else '-'},
strains up to {max(s['timestep'][[t['h'] for t in s['timestep']].index(1e-3)]['vs_smallest_step'][q] for q in ['eps_xx', 'eps_yy', 'eps_zz']) if any(t['h'] == 1e-3 for t in s['timestep']) else float('nan'):.1e})
lies below every spatial error in the tables above (the smallest: the meshes next to each
reference, strains 2.6e-3 and more), though within a factor of about 3 for the strains of the
finest meshes; halving h divides it by 4 to 5 (second order).

**Observations.** {observations(s)}

**Differences.** Our errors are against our own finest meshes, as in the paper, but with FNMC's
reference at N_m = 14 instead of 12. The paper's figures that define A1, A2, B, C were lost, so the
signals are not the paper's signals; an implicit GeneralizedAlpha (rho_inf = 0.9) replaces the
explicit Adams-Bashforth scheme. The paper's strain errors include its strain averaging for
TNL/SNQ, whose exact form is not given. The largest gap is SNQ: the paper's SNQ errors are 20 to
160 times smaller than ours and fall about twice as fast (its B rate is 2.0, ours 1.1), which
the text does not explain (strain averaging cannot affect the B error); the other triangles
agree with the paper within a factor of 1 to 4.
""")
    return "\n".join(out)


def second_reference(s) -> str:
    """The table and plain statements of the second common reference (FNMC-AS, issue 12), computed
    from the convergence summary; empty for a summary made before it existed."""
    name = s.get("second_reference")
    if not name:
        return ""
    el = name.split()[0]
    table = "\n".join(f"| {e_} | " + " | ".join(f"{r['elements']}: {e(r['vs_assumed']['B_z'])}" for r in rows if "vs_assumed" in r)
                      + " |" for e_, rows in s["tables"].items())
    own = [r for r in s["tables"][el] if "vs_own" in r]
    plain = {e_: [(r["elements"], r["vs_assumed"]) for r in rows if "vs_assumed" in r]
             for e_, rows in s["tables"].items() if e_ not in (el, "RECT")}
    import numpy as np                      # error ~ N_e^-p, log-log least squares (as convergence.fitted_rates)
    rates = {e_: float(-np.polyfit(np.log([n for n, _ in v]), np.log([max(x["B_z"], 1e-300) for _, x in v]), 1)[0])
             for e_, v in plain.items() if len(v) > 1}
    finest_plain = {e_: v[-1] for e_, v in plain.items() if v}
    levels = ", ".join(f"N_m = {r['nm']}: {e(r['vs_common']['B_z'])}" for r in s["tables"][el])
    return (f"""**A second common reference: {name}** (the assumed-strain variant, `strain="ansz-ams1"`,
Sec. 13). Error of B against it (elements: error):

| element | meshes |
|---|---|
{table}

Its own sequence converges fast ({el} on {own[-1]['elements']} triangles is {e(own[-1]['vs_own']['B_z'])} from
its finest) while every plain triangle's sequence approaches it slowly, at B rates (error ~ triangles^-p; p = 0.5 is
1 / N_m) of """ + ", ".join(f"{e_} {p:.1f}" for e_, p in rates.items()) + ", and is still "
            + ", ".join(f"{e_} {e(v[1]['B_z'])} ({v[0]} triangles)" for e_, v in finest_plain.items())
            + f" away at the finest meshes. Against the plain common reference ({s['common_reference']}) {el} "
            f"levels off instead of converging ({levels}): the plain elements converge (at about 1 / N_m) to the "
            f"history {el} reaches on coarse meshes, so the common reference above is itself some "
            f"{finest_plain.get('FNMC', (0, {'B_z': float('nan')}))[1]['B_z']:.0e} from the converged answer. "
            "benchmarks/time_to_accuracy.py reports against both.")


def observations(s) -> str:
    """Plain statements computed from the convergence summary."""
    at = {}
    for el, rows in s["tables"].items():
        r = [x for x in rows if x["elements"] == 1152 and el != "FNMC" and not el.endswith("-AS")]   # FNMC-AS: below
        if r:
            at[el] = r[0]["vs_common"]["B_z"]
    order = sorted(at, key=at.get)
    ratio = {}
    for el, table in s["paper_tables"].items():
        ours = {r["elements"]: r["vs_own"]["B_z"] for r in s["tables"].get(el, []) if "vs_own" in r}
        common = [ours[n] / v[0] for n, v in ((int(k), v) for k, v in table.items()) if n in ours]
        if common:
            ratio[el] = (min(common), max(common))
    tri = [el for el in s["rates"] if el != "RECT" and not el.endswith("-AS")]      # the paper's triangles
    lo_b, hi_b = (f(s["rates"][el]["B_z"] for el in tri) for f in (min, max))
    strains = [s["rates"][el][k] for el in tri for k in ("eps_xx", "eps_yy", "eps_zz")]
    lo_e, hi_e = min(strains), max(strains)
    text = ("Against the finest FNMC, at 1152 triangles the B error ranks " +
            ", ".join(f"{el} {at[el]:.1e}" for el in order) +
            ". Against each element's own finest mesh our B errors are "
            + "; ".join(f"{el} {lo:.1f} to {hi:.1f} times the paper's" for el, (lo, hi) in ratio.items()) +
            f". Our fitted rates are {lo_b:.1f} to {hi_b:.1f} for B and {lo_e:.1f} to {hi_e:.1f} for the strains over "
            f"the paper's triangles (RECT about {s['rates']['RECT']['B_z']:.1f} over its three grids"
            + "".join(f", {el} {r['B_z']:.1f} from 32 triangles on" for el, r in s["rates"].items() if el.endswith("-AS") and r)
            + f"): we do not see the paper's ordering (TNL slowest, FNMC fastest) in the rates; FNMC and SNQ "
            "reach a given error with the fewest triangles, TNL is clearly the least accurate per triangle.")
    return text


def continuity(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['n_elements_at_C']} | {e(r['max_relative_spread'])} | "
                     + " | ".join(e(r['relative_spread'][q]) for q in ["eps_xx", "eps_yy", "eps_zz", "sigma_xx", "sigma_yy", "sigma_zz"]) + " |"
                     for r in s["rows"])
    figs = " ".join(fig(folder, n, k) for k, n in s["figures"].items())
    return f"""## 4. Continuity (Sec. 9.4, Figs. 26-31)

**Paper.** One symmetric macro-element of 8 FNMC triangles: eps and sigma at C computed from
each of the 8 elements coincide over time ("clearly demonstrate the continuity").

**Ours.** Largest spread between the elements at C, max over time of (max - min) / max |mean|:

| element | elements at C | largest | eps_xx | eps_yy | eps_zz | sigma_xx | sigma_yy | sigma_zz |
|---|---|---|---|---|---|---|---|---|
{rows}

{figs}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']}, h = {s['step']} s, T = {s['end_time']} s. Total wall time {s['total_wall_time_s']:.0f} s.

**Difference.** None in kind: the ANCF elements agree to round-off (C is a node carrying the full
gradient, so every element evaluates F there from the same nodal vectors), TNL and SNQ do not.
"""


def quasi_periodic(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['wall_time_s']:.0f} | {e(r['energy_drift_J'])} | {e(r['relative_energy_drift'])} | "
                     + "; ".join(f"{f:.2f}" for f, _ in r["peaks"]["B_z [m]"]) + " | "
                     + "; ".join(f"{f:.2f} ({q:.2f})" for (f, _), q in zip(r["elastic_peaks"]["eps_xx at C"],
                                                                          r["elastic_over_swing"]["eps_xx at C"])) + " |"
                     for r in s["rows"])
    return f"""## 5. Quasi-periodic motion (Sec. 9.5, Figs. 32-35)

**Paper.** E = 2.1e7 Pa, T = 10 s, 8 FNMC triangles: B displacement and strains at C show the
expected quasi-periodic motion (figures only); TN1 and TN2 similar.

**Ours.** Histories and spectra (peaks: the largest local maxima of the amplitude spectra):

| element | wall [s] | max energy drift [J] | drift / max kinetic | B_z spectral peaks [Hz] | strongest eps_xx lines above 2.5 x the B_z line [Hz] (ratio to it) |
|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['histories'], 'histories and spectra')} {fig(folder, s['figures']['energy'], 'energy')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']}, h = {s['step']} s, T = {s['end_time']} s.

**Difference.** The paper gives no spectra or energies. B_z repeats at the swing line (B rises
and falls twice per swing period) and its harmonics; the strains add elastic lines at
non-integer ratios to it, the mark of quasi-periodic motion. With rho_inf = 1 the energy is kept
to the drift shown. Resolution of the spectra: 1/T.
"""


def shell_geometry(s, folder):
    rows = "\n".join(f"| {r['shell']} | {r['element']} | {e(r['position_error_m'])} -> {e(r['position_error_2x2_m'])} | "
                     f"{e(r['tangent_error'])} -> {e(r['tangent_error_2x2'])} | "
                     f"{r['volume_m3']:.5f} | " + (f"{e(r['dynamic']['energy_drift_J'])} of {r['dynamic']['kinetic_max_J']:.1f} J"
                                                  if r.get('dynamic') else "-") + " |" for r in s["rows"])
    return f"""## 6. Shell geometry (Sec. 7.2, Table 1)

**Paper.** Curved shells (Table 1, pictures lost) come from one element by changing only the
reference nodal coordinates; J = J_e J_0^-1 makes them stress free.

**Ours.**

Reference interpolated by the elements against the map, at the mid-surface quadrature points, on
1 x 1 -> 2 x 2 macro-elements (strain and force at the reference are zero by construction, u = q - q0,
so they check nothing; tests/test_generators.py checks every generator's rates):

| shell | element | position error [m] | tangent error | volume [m^3] | energy drift in the dynamic run |
|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['shells'], 'shells')}

**Setup.** {s['setup']['mesh']}; dynamic run {s['end_time']} s hanging from A1, A2 under gravity, {s['setup']['solver']},
h = {s['setup']['step']} s (FNMC).

**Difference.** None in kind. The volume of a strongly curved single element is off by the
in-plane linear interpolation of r_z (it converges as h^2, tests/test_mesh.py).
"""


def sze_cantilever(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['elements']} | {r['coordinates']} | {r['P0.5']['minus_u']:.3f} | {r['P0.5']['w']:.3f} | "
                     f"{r['P1.0']['minus_u']:.3f} | {r['P1.0']['w']:.3f} | {100 * r['P1.0']['error_w']:+.1f} % | {r['wall_time_s']:.1f} |"
                     for r in s["rows"])
    return f"""## 7. Nonlinear static shell benchmark: cantilever under end shear (Sze, Liu and Lo 2004, 3.1)

Not in the paper (its Sec. 1.3 motivates triangles for real geometry): L = 10, b = 1, h = 0.1,
E = 1.2e6, nu = 0, clamped, end shear P_max = 4. Reference tip displacements: P/P_max = 0.5:
-u = 1.604, w = 4.933; 1.0: -u = 3.286, w = 6.698.

| element | triangles | coordinates | -u (0.5) | w (0.5) | -u (1.0) | w (1.0) | w error (1.0) | wall [s] |
|---|---|---|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['curves'], 'load-displacement curves')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']} (Exudyn), dead load on the end nodes with
trapezoidal weights; all coordinates of the clamped nodes fixed (CoordinateConstraints).

**Observations.** Error of w at P_max by mesh: {'; '.join(f"{el}: " + ", ".join(f"{100 * r['P1.0']['error_w']:+.1f} %" for r in s['rows'] if r['element'] == el) for el in dict.fromkeys(r['element'] for r in s['rows']))}.
FNMC and SNQ match the reference to about 0.1 % from 160 triangles on; TN1 and TN2 are too
stiff on coarse meshes (transverse shear locking: their incomplete cubic mid-surface against a
linear in-plane transverse gradient) and catch up by 320 triangles; TNL, with constant
curvature per element, locks worst. "TNL rs" (transverse shear on a 1-point rule, section 8)
removes most of TNL's error: -16 % at 80 triangles, -0.1 % at 320. TN1Q (TN1 with a quadratic-preserving
centre constraint, section 8) matches FNMC: -0.5 % at 80 triangles, 0.0 % from 160 on.
Rows "nu 0.3": the same strip with nu = 0.3 (160 triangles), its error still against the nu = 0
reference (a narrow strip's w changes by far less than the wide-plate factor 1 - nu^2 = 0.91):
with SVK FNMC and SNQ fall to w -4.9 %, -u -10.7 % (Poisson thickness locking, as in section
8); the plane-stress-corrected law brings them back to w -0.9 %, -u -1.6 %.
"""


def _pct(x):
    return "-" if x is None else f"{100 * x:+.1f} %"


def sze_annular(s, folder):
    rows = "\n".join(f"| {r['element']} | {r['mesh']} | {r['elements']} | {r['coordinates']} | {r['wA_half']:.3f} | "
                     f"{r['wB_half']:.3f} | {r['wA']:.3f} ({_pct(r.get('error_wA'))}) | {r['wB']:.3f} ({_pct(r.get('error_wB'))}) | "
                     f"{r['load_reached']:.3f} | {r['wall_time_s']:.0f} | {r['status']} |" for r in s["rows"])
    return f"""## 7b. Slit annular plate under a lifting line force (Sze, Liu and Lo 2004, 3.3)

R_i = 6, R_o = 10, h = 0.03, E = 21e6, nu = 0; one slit edge clamped, a transverse line force of
up to 0.8 per unit length on the other. w at the inner (A) and outer (B) corners of the loaded
edge. Reference (Sze et al., ABAQUS S4R 10 x 80, as tabulated in MBDyn's
tests/plates/sze2004/sze33/sze33_ref.dat): P/P_max = 0.5: w_A = 10.468, w_B = 13.768;
1.0: w_A = 13.891, w_B = 17.528.

| element | mesh (r x theta macro) | triangles | coordinates | w_A (0.5) | w_B (0.5) | w_A (P reached, error) | w_B (P reached, error) | P/P_max reached | wall [s] | status |
|---|---|---|---|---|---|---|---|---|---|---|
{rows}

{fig(folder, s['figures']['curves'], 'slit annular plate')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']} (Exudyn), dead load.

**Observations.** FNMC converges from below towards the reference as the mesh is refined (errors
in the table) and SNQ lies close to FNMC on the same mesh, as does TN1Q (ours, section 8:
w_A 12.47 and 13.36 against FNMC's 12.49 and 13.37 on 2 x 24 and 3 x 36, without centre nodes); TN1 and TN2 are locked (w far
smaller) on this thin plate (R/h = 200 to 333, see section 8); TNL's SolveStatic failed in its
first load step (status column) and is left so. "TNL rs" (reduced shear rule, section 8)
converges through all load steps but stays far too stiff, and does not approach the reference
on these meshes (w_A 3.5, 3.1, 4.7 on 384, 1536, 4608 triangles against 13.9): the reduced
shear rule cures TNL's shear locking in the cantilever, not whatever stiffens it in this
large-deflection twisting of a thin plate (membrane locking is the likely candidate; not
diagnosed further).
"""


def sze_pullout(s, folder):
    levels = s["table_levels"]
    head = " | ".join(f"P/P_max {lv}: w_A, -u_B, -u_C" for lv in levels)
    ref = {round(r[0], 3): r[1:] for r in s["reference"]}
    lines = [f"| case | triangles | coordinates | {head} | P/P_max reached | wall [s] | status |",
             "|---|---|---|" + "---|" * len(levels) + "---|---|---|",
             "| Sze et al. (S4R 24 x 36) | | | " + " | ".join(", ".join(f"{v:.3f}" for v in ref[round(lv, 3)])
                                                       for lv in levels) + " | | | |"]
    for r in s["rows"]:
        cells = []
        for lv in levels:
            at = r[f"P{lv}"]
            cells.append(", ".join("-" if at[q] is None else f"{at[q]:.3f}" for q in ("wA", "minus_uB", "minus_uC")))
        lines.append(f"| {r['element']} {r['law']} {r['mesh']} | {r['elements']} | {r['coordinates']} | "
                     + " | ".join(cells) + f" | {r['P_ratio_reached']:.2f} | {r['wall_time_s']:.0f} | {r['status']} |")
    table = "\n".join(lines)
    return f"""## 7c. Pull-out of an open-ended cylinder (Sze, Liu and Lo 2004, 3.5)

R = 4.953, L = 10.35, h = 0.094, E = 10.5e6, nu = 0.3125, pulled apart at mid-length by two
radial forces P (P_max = 40000), through a snap-through of the free edge. One octant, three
symmetry planes; the radial displacement w_A of the load point is prescribed (displacement
control) and P is 4 x the constraint force. Reference: Sze et al. (ABAQUS S4R, 24 x 36), as
tabulated in MBDyn's tests/plates/sze2004/sze35/sze35_ref.dat. Values at a load level are
read where our path last crosses it (the post-snap branch). "corrected":
`PlaneStressCorrectedSVK` (applied in the local shell frame); "svk": Saint Venant-Kirchhoff.

{table}

{fig(folder, s['figures']['curves'], 'pull-out cylinder')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']} (Exudyn).

**Observations.** Errors at P_max (w_A, -u_B, -u_C) against the reference: {_pullout_errors(s)}.
FNMC converges towards the reference under refinement and SNQ lies close to it on the same
mesh, as does TN1Q (ours, section 8: within 0.2 % of FNMC on 12 x 8, in about half FNMC's
time); they pass the snap-through (the jump of -u_B near P/P_max = 0.5) at the reference's load.
TN1, TN2 and TNL are far too stiff on these meshes (R/h = 53: they lock, see section 8) and
snap later or not by P_max; TNL with the reduced shear rule ("TNL rs") moves half-way to the
reference (w_A 2.54 against 2.21 and 2.77) and passes the snap. With plain SVK instead of the plane-stress-corrected law FNMC on the
same 12 x 8 mesh is stiffer and further from the reference (Poisson thickness locking at
nu = 0.3125; compare the two FNMC 12 x 8 rows).
"""


def _pullout_errors(s):
    out = []
    for r in s["rows"]:
        at = r["P1.0"]
        errs = ", ".join(_pct(at[f"error_{q}"]) for q in ("wA", "minus_uB", "minus_uC"))
        out.append(f"{r['element']} {r['law']} {r['mesh']}: {errs}")
    return "; ".join(out)


def locking(s, folder):
    elements = list(dict.fromkeys(r["element"] for r in s["rows"]))
    cols = sorted({(r["slenderness"], r["law"], r["nu"]) for r in s["rows"]})
    head = " | ".join(f"L/h {sl}, {law}, nu {nu}" for sl, law, nu in cols)
    lines = [f"| element | {head} |", "|---|" + "---|" * len(cols)]
    for el in elements:
        vals = {(r["slenderness"], r["law"], r["nu"]): r["ratio"] for r in s["rows"] if r["element"] == el}
        lines.append(f"| {el} | " + " | ".join(f"{vals[c]:.3f}" if c in vals else "-" for c in cols) + " |")
    table = "\n".join(lines)
    return f"""## 8. Locking and its remedy (beyond the paper)

Tip deflection of a clamped strip (L = 10, b = 1, small end shear, linear regime) against
beam theory, w / w_beam; for nu = 0.3 the strip lies between the narrow beam (1) and the wide
plate (1 - nu^2 = 0.91). "svk": Saint Venant-Kirchhoff; "corrected":
`PlaneStressCorrectedSVK` (in-plane plane-stress moduli, transverse normal stress uncoupled);
"svk-reduced-shear": SVK with the transverse shear energy on a reduced rule
(`MeshKernels(..., shear_rule=triangle_prism_rule(d, 2))`, d = 1 for TNL, 2 for TN1/TN2).

{table}

{fig(folder, s['figures']['locking'], 'locking')}

**Setup.** {s['setup']['mesh']}; {s['setup']['solver']}.

**Observations.** Shear locking: FNMC and SNQ show none (1.000 at nu = 0 up to L/h = 1000); TN1 and
TN2 lose stiffness accuracy as the strip thins (0.90/0.92 at L/h = 100 down to 0.67/0.75 at
1000 on 160 triangles); TNL locks completely. Poisson thickness locking: with SVK and nu = 0.3,
FNMC and SNQ give 0.88, below the wide-plate bound 0.91 (too stiff: the linear transverse
gradient cannot carry the Poisson contraction's variation through the thickness); the
corrected law restores 0.98, inside the physical range, for every thickness. It leaves shear
locking alone. Against shear locking, the reduced transverse-shear rule cures TNL (see its
"svk-reduced-shear" column against "svk, nu 0.0") with no spurious modes (6 zero modes free-free,
none supported, patch test passed: tests/test_shear_rule.py); for TN1/TN2 a 1-point shear rule
adds spurious zero modes (13 on the patch mesh) and the 3-point rule, which does not, helps
only a little, so they keep their locking: their remedy would need an assumed-strain
interpolation of the transverse shear, which this package does not have.

**Why TN1 and TN2.** They are not quadratic-complete: from exact nodal data of a pure bending
field w = x^2 + x y - y^2 / 2 on the irregular patch mesh, FNMC and SNQ reproduce it to 1e-15,
TN1 and TN2 miss it by 4.0e-2 and 1.8e-2 (field range 1.6). For f = xi^2 TN1's interpolant is
xi^2 + (10/3) xi eta zeta: its centre node is set to the mean of 9 boundary points (19/81)
instead of f(centroid) = 1/9 (Eq. 29); TN2 is off by 2/27 at the centroid
(tests/test_paper_forms.py). Constant curvature is then not representable, which shows as
stiffness that grows with slenderness and slower convergence; it is the elements' definition
as printed, not something a quadrature or material option can mend. **TN1Q** (ours, not in the
paper) mends it at the element level: FNMC's centre node eliminated with the centroid value of
every quadratic, r4 = (r1 + r2 + r3)/3 + (corner in-plane volume gradients)/18. It keeps TN1's
36 coordinates, passes every invariant test, reproduces the bending field exactly, and its
column above shows no locking.
"""


def closed_shells(s, folder):
    lines = ["| case | element | macro-elements around x along | triangles | ratio | mass ratio |",
             "|---|---|---|---|---|---|"]
    for r in s["rows"]:
        mass = f"{r['mass_ratio']:.4f}" if "mass_ratio" in r else "-"
        lines.append(f"| {r['kind']} | {r['element']} | {r['n_around']} x {r.get('n_along', 1)} | {r['elements']} | "
                     f"{r['ratio']:.4f} | {mass} |")
    table = "\n".join(lines)
    return f"""## 9. Closed shells: tied seams (beyond the paper)

Closed surfaces are meshed on a (u, v) rectangle whose seam nodes are given twice and tied by
coordinate constraints (`tube(...)`, or `read_mesh(..., uv=...)` for files). Ring: a pinched
ring (R/h = 50), deflection under the load against thin-ring theory (pi/4 - 2/pi) P R^3 / (E I).
Tube: a clamped aluminium tube (L/R = 20), Exudyn's first eigenfrequency against
Euler-Bernoulli; "mass ratio": the mesh's mass against the exact 2 pi R h L rho.

{table}

{fig(folder, s['figures']['closed'], 'closed shells')}

**Setup.** ring: {s['setup']['ring']}; tube: {s['setup']['tube']}.

**Observations.** The tied seams carry bending like the rest of the shell: FNMC and SNQ converge
to thin-ring theory (1.003 and 1.004 at 64 macro-elements around). On coarse meshes the curved
elements are too stiff (the ring at 16 macro-elements: 0.80 FNMC, 0.82 SNQ): membrane locking,
which refinement removes. TN2 and TNL with the reduced shear rule lock far more (0.07 and 0.16
at 16) and come within 7 % and 4 % only at 64. The tube's f1 is within 2 % of Euler-Bernoulli
from the coarsest mesh on; SNQ settles at 0.988, near the Timoshenko estimate (about 0.986 for
this tube), FNMC reaches 0.999 at 8 x 10 with its mass still 1.3 % short (FNMC's mass converges
as h^2: its transverse gradient is interpolated linearly in-plane; SNQ's is within 1e-3 from 4
around).
"""


def rotating_blade(s, folder):
    def row(r):
        k = f"{r['southwell']:.3f} / {r['beam_southwell']:.3f}" if "southwell" in r else "-"
        return (f"| {r['omega']:g} | {r['flap_frequency']:.3f} | {r['ratio_flap']:.4f} | {r['ratio_flap_calibrated']:.4f} | "
                f"{1e3 * r['sag']:.4f} | {r['ratio_sag']:.4f} | {r['ratio_sag_calibrated']:.4f} | {r['stiffening_sag']:.4f} / "
                f"{r['beam_stiffening_sag']:.4f} | {k} | {r['wall_time_s']:.0f} |")
    rows = "\n".join(row(r) for r in s["rows"])
    st = s["setup"]
    return f"""## 12. A blade clamped to a driven hub: centrifugal stiffening (ours, not in the paper)

**Setup.** `models/spinning_blade.py`: a rigid hub on a revolute joint about z (gravity -z), its speed
prescribed and ramped smoothly over {st['spin_up']} s; a steel blade 0.5 x 0.2 x 0.002 m clamped to it
along its root edge at r = 0.1 m (positions and all gradient vectors of the root nodes follow the hub:
`connections.add_clamp`). {st['element']} {st['mesh']}, {st['law']}; {st['solver']}, h = {st['step']} s,
T = {st['end_time']} s. The tip's flap frequency and mean gravity sag are fitted over the last
{st['fit_window']} s. Reference: the rotating Euler-Bernoulli cantilever with the blade's centrifugal
tension (40 Hermite elements; its Southwell coefficient at r = 0 is 1.1934, the literature's 1.193),
with EI = D c = E h^3 c / (12 (1 - nu^2)) ("beam") and calibrated to the plate's own non-rotating flap
frequency ("calibrated": EI = {s['EI_plate_over_Dc']:.4f} D c; a 0.2 x 0.5 plate lies between the wide
plate, D c, and the narrow beam, 0.91 D c). Southwell K = (omega_f^2 - omega_f(0)^2) / Omega^2 from the
plate runs (independent of EI) against the beam's; sag stiffening = sag(Omega) / sag(0).

| Omega [rad/s] | flap [rad/s] | / beam | / calibrated | sag [mm] | / beam | / calibrated | sag stiffening plate / beam | Southwell plate / beam | wall [s] |
|---|---|---|---|---|---|---|---|---|---|
{rows}

{fig(folder, 'stiffening.png', 'flap frequency and sag against hub speed')}

**Observations.** The clamp carries the blade through the spin-up and its moment reaches the hub; the
centrifugal tension stiffens the blade as rotating-beam theory says: against the calibrated beam the
flap frequency is within 0.1 % and the sag within 0.5 % at every speed, and the Southwell coefficient
measured from the plate runs is within 0.3 % of the beam's (1.49-1.51 with the hub offset r / L = 0.2).
Against the uncalibrated D c beam the plate is 1.6 % lower in frequency and 3.6 % larger in sag at rest,
the plate-versus-beam difference, which the tension shrinks as it takes over the stiffness. The wall
times were measured on a shared 2-core machine (several runs at once).
"""


def obstacle_course(s, folder):
    rows = s["rows"]

    def v(bench, law, el, rem, n):
        hit = [r["ratio"] for r in rows if (r["benchmark"], r["law"], r["element"], r["remedy"], r["n"]) == (bench, law, el, rem, n)]
        return f"{hit[0]:.3f}" if hit else "-"

    costs = s.get("cost_us_per_element", {})

    def cost(rem):
        if rem is None:
            return " / ".join(f"{costs[k]:.0f}" for k in ("plain (compiled)", "plain (numpy)") if k in costs) + \
                " (compiled / numpy)" if costs else "-"
        return f"{costs[rem]:.0f}" if rem in costs else "-"
    bending = s.get("bending_fnmc", {})
    zm = s.get("zero_modes_fnmc", {})

    def ratio(base):
        r = [costs[k] / costs[base] for k in costs if not k.startswith("plain") and "compiled" not in k] if base in costs else []
        return f"{min(r):.0f}-{max(r):.0f}x" if r else "-"
    cand = ["| FNMC + candidate | hemisphere 8x8 | cylinder 8x8 | roof 4x4 / 8x8 / 16x16 | twisted in / out 8 | pure bending | "
            "zero modes free / supported | force + tangent [us / element] |", "|---|---|---|---|---|---|---|---|"]
    for rem in [None, "am1", "ansz", "ansz-am1", "ansz-ams1", "ansz-ams1-st", "ansz-am1-sst", "ansz-ams1-kb", "ansz-ams1-kbd",
                "ansz-am1-s0", "ansz-am1-mitc", "ansz-am1-mitc1", "ansz-rm-s1", "ansz-rm2-s1", "ansz-ams1-kt", "ansz-ams1-ktt",
                "ansz-am1-sst3-kt", "ansz-ams1-st05-kt", "ansz-am0-s0-kt"]:
        pb = bending.get(rem or "plain")
        z = zm.get(rem or "plain")
        cand.append(f"| {rem or 'plain'} | {v('hemisphere', 'corrected', 'FNMC', rem, 8)} | {v('cylinder', 'corrected', 'FNMC', rem, 8)} | "
                    f"{v('roof', 'svk', 'FNMC', rem, 4)} / {v('roof', 'svk', 'FNMC', rem, 8)} / {v('roof', 'svk', 'FNMC', rem, 16)} | "
                    f"{v('twisted-in', 'corrected', 'FNMC', rem, 8)} / {v('twisted-out', 'corrected', 'FNMC', rem, 8)} | "
                    f"{'-' if pb is None else f'{pb:.4f}'} | {'-' if z is None else f'{z[0]} / {z[1]}'} | {cost(rem)} |")
    cand = "\n".join(cand)
    from exudyn_ancf_tri import VARIANTS
    from exudyn_ancf_tri.kernels.assumed import REMEDIES
    registered = {}
    for name, variant in VARIANTS.items():
        registered.setdefault(variant.assumed_strain, []).append(name)
    elements = ("FNMC", "TN1Q", "SNQ")
    every = ["| remedy | in the product as | " + " | ".join(f"{el} cylinder / hemisphere 8x8" for el in elements) + " |",
             "|---|---|" + "---|" * len(elements)]
    for rem in dict.fromkeys(r["remedy"] for r in rows if r["remedy"]):
        product = ", ".join(registered.get(rem, [])) or ("add_plate(strain=)" if rem in REMEDIES else "- (study)")
        every.append(f"| {rem} | {product} | " + " | ".join(
            f"{v('cylinder', 'corrected', el, rem, 8)} / {v('hemisphere', 'corrected', el, rem, 8)}" for el in elements) + " |")
    every = "\n".join(every)
    return f"""## 13. Shell obstacle course: locking of the curved triangles (issue 12, ours)

**Setup.** `validation/obstacle_course.py`: Scordelis-Lo roof (R 25, L 50, 40 deg, h 0.25, E 4.32e8,
nu 0, weight 90/area; diaphragm holds u_x, u_z, free axial; ref. 0.3024, MacNeal-Harder's value for
these supports), pinched cylinder with rigid diaphragms (R 300, L 600, h 3, E 3e6, nu 0.3, P 1; octant,
P/4; ref. 1.8248e-5) and pinched hemisphere with 18 deg hole (R 10, h 0.04, E 6.825e7, nu 0.3, P 2;
quadrant, P/2 per load on the symmetry planes, u_z of one equator node fixed; ref. 0.094), on n x n
symmetric macro-elements (8 n^2 triangles), and MacNeal-Harder's twisted beam (L 12, width 1.1, h 0.32,
90 deg twist, E 29e6, nu 0.22, root clamped, unit tip load on the tip nodes along the tip's width
("twisted-in", ref. 5.424e-3) or normal to it ("twisted-out", ref. 1.754e-3), 3n x n/2 macro-elements:
n = 4 is their 12 x 2 mesh); exact curved reference, linear K(q0) u = f ({s['setup']['solver']}).
Remedies (the product's in `exudyn_ancf_tri.kernels.assumed`, the study's candidates in
`validation/assumed_candidates.py`): `ansz` ties E_zz at the corner nodes per thickness layer
(ANS); `am1` a P1 element-wise membrane strain (Hu-Washizu, L2 projection of the thickness mean,
bending at full integration); `ams1` the same with the transverse shears; rejected candidates: `kb`
takes the bending strain from the mid-surface curvature through the shear gradient, `kbd` only its
zero-mean part, `s0` a P0 transverse shear, `mitc` a MITC3-like tied transverse shear (the rotated
Raviart-Thomas field of the tangential shear at the three edge midpoints, per thickness layer;
`mitc1`: 0.9 of it plus 0.1 of the compatible shear); `sst` a stabilized P0 shear (the element mean at full
stiffness plus beta (P1 - mean), beta = t^2 / (t^2 + 0.1 h^2), h^2 = 2 x the triangle's area:
Lyly-Stenberg-like, beta -> 1 as h -> 0); `st` stabilized P0 membrane and transverse shear (`ansz-ams1`
with the P1 fields' deviation from their element mean at the fixed fraction 0.1; `st5`: at 0.5). **Selectable:**
the registered variants `FNMC-AS`, `TN1Q-AS`, `SNQ-AS` (`ansz-ams1`, the recommended ones), `SNQ-ST`
(`ansz-ams1-st5`) and `SNQ-RM` (`ansz-rm-s1`, the Regge membrane below) (`elements.VARIANTS`; `MeshKernels` of their meshes is `AssumedStrainKernels` with
that remedy, so the registry-wide invariant tests, the patch test and the modal checks run on them)
or `add_plate(..., strain="ansz-ams1")`; the paper's elements are unchanged. Strain and stress
output of the remedied kernels is the assumed strain.

{s['table']}

{fig(folder, s['figures']['obstacle_course'], 'obstacle course')}

The figure shows the registered elements and variants (corrected law, the roof SVK); every remedy at 8x8
on the two pinched shells, candidates included (all meshes: the table above):

{every}

**Candidates** (FNMC, corrected law except the roof; cost: force + tangent per element on the 8x8
cylinder, best of 3, on the shared 2-core machine; the remedies on numpy here; compiled
(`exudyn_ancf_tri.kernels.compiled_assumed`, the default) `ansz-ams1` takes {cost('ansz-ams1 (compiled)')} us, benchmarks/assumed_kernels.py):

{cand}

Ranked by the course: `ansz-ams1-st` > `ansz-am1-sst` > `ansz-ams1` (the -AS variants' remedy) > `ansz-am1` >
`ansz` >> `am1` = plain for FNMC and TN1Q. `st` is the best on the two pinched shells (FNMC 8x8: cylinder
{v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st', 8)}, hemisphere {v('hemisphere', 'corrected', 'FNMC', 'ansz-ams1-st', 8)}; 4x4:
{v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st', 4)} / {v('hemisphere', 'corrected', 'FNMC', 'ansz-ams1-st', 4)}
against ansz-ams1's {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 4)} / {v('hemisphere', 'corrected', 'FNMC', 'ansz-ams1', 4)}; TN1Q alike) and
converges from below or to within 0.3 % at 16x16; the price is a softer coarse mesh where nothing locks: roof 4x4
{v('roof', 'svk', 'FNMC', 'ansz-ams1-st', 4)} (8x8 {v('roof', 'svk', 'FNMC', 'ansz-ams1-st', 8)}, within 1 %),
twisted-out 4x4 {v('twisted-out', 'corrected', 'FNMC', 'ansz-ams1-st', 4)}, and, decisively, large strains: in the 1-s Sec. 9.3 pendulum
(checks below) FNMC and TN1Q with `st` turn an element inside out at t = 0.15 s (fractions 0.2 and 0.3 too, at
0.21 / 0.24 s; 0.5 runs; outside the committed runs): most likely the nearly P0 membrane and shear let
hourglass-like deformations grow. So there is no FNMC-ST / TN1Q-ST; `add_plate(..., strain="ansz-ams1-st")` is for linear
and small-strain analyses only. Its fraction 0.1 was picked by a scan
of 0.05 / 0.1 / 0.2 on these benchmarks (outside the committed runs; cylinder 8x8 0.906 / 0.897 / 0.887, twisted-out
4x4 1.021 / 1.016 / 1.013); beta = t^2 / (t^2 + 0.1 h^2), as in `sst`, made the thin hemisphere's 4x4 mesh 25 %
too soft. On SNQ 0.1 is inconsistent (cylinder 16x16 {v('cylinder', 'corrected', 'SNQ', 'ansz-ams1-st', 16)}, rising
with the mesh: the quadratic element's P0 membrane is nearly a mechanism); SNQ takes 0.5 (`st5`, scan 0.3 / 0.4 /
0.5 / 0.6 outside the committed runs: cylinder 8x8 1.052 / 1.027 / 1.008 / 0.992, hemisphere 0.988 / 0.976 / 0.963 /
0.950), and **SNQ-ST meets the course's goal at 8x8**: cylinder {v('cylinder', 'corrected', 'SNQ', 'ansz-ams1-st5', 8)},
hemisphere {v('hemisphere', 'corrected', 'SNQ', 'ansz-ams1-st5', 8)}, roof {v('roof', 'svk', 'SNQ', 'ansz-ams1-st5', 8)}
(4x4: {v('cylinder', 'corrected', 'SNQ', 'ansz-ams1-st5', 4)} / {v('hemisphere', 'corrected', 'SNQ', 'ansz-ams1-st5', 4)} /
{v('roof', 'svk', 'SNQ', 'ansz-ams1-st5', 4)} against plain SNQ's {v('cylinder', 'corrected', 'SNQ', None, 4)} /
{v('hemisphere', 'corrected', 'SNQ', None, 4)} / {v('roof', 'svk', 'SNQ', None, 4)}); its cylinder rises to
{v('cylinder', 'corrected', 'SNQ', 'ansz-ams1-st5', 16)} at 16x16 and stays there at 32x32 (1.020; SNQ-AS 32x32: 1.012;
99846 coordinates, one run of `obstacle_course.run_case` outside the committed results): these shear-deformable,
thickness-stretching elements converge 1-2 % above the thin-shell reference, SNQ-ST 0.8 % above SNQ-AS. But
SNQ-ST's error in the 1-s pendulum is 2.4x plain SNQ's (checks below): it passes the linear course and gets
large-strain dynamics worse, so the recommended variant stays SNQ-AS. On FNMC and TN1Q 0.5 relieves too
little (cylinder 8x8 {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st5', 8)}). `sst` is the best on the three curved benchmarks (FNMC 8x8: hemisphere
{v('hemisphere', 'corrected', 'FNMC', 'ansz-am1-sst', 8)}, cylinder {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-sst', 8)}; roof {v('roof', 'svk', 'FNMC', 'ansz-am1-sst', 4)} at 4x4), but its constant 0.1 was
picked by a scan of 0.1-0.5 on these same benchmarks (outside the committed runs; 0.5: cylinder 8x8 0.894, but 4x4 overshoots to
1.04 and the hemisphere to 1.008), and on SNQ it is too soft (cylinder 4x4 {v('cylinder', 'corrected', 'SNQ', 'ansz-am1-sst', 4)}, 8x8
{v('cylinder', 'corrected', 'SNQ', 'ansz-am1-sst', 8)}: its P0-like shear nearly a mechanism there), so the variants keep the
parameter-free `ansz-ams1`; `sst` stays study code (`validation/assumed_candidates.py`). Of the
parameter-free remedies, E_zz tying does nearly all of it on FNMC and the P1 shear adds 2-4 % at 4x4
on TN1Q; SNQ needs the P1 membrane + shear (`ansz-ams1`; E_zz tying alone does nothing there). All remedies
cost about the same, {ratio('plain (numpy)')} the plain numpy path and {ratio('plain (compiled)')} the compiled one;
`kb`, `kbd` and `s0` are rejected (below).

**Plain against remedied on the checks that must not get worse** (`-AS` = `ansz-ams1`; last column
`add_plate(strain="ansz-ams1-st")` on FNMC / TN1Q (1-s pendulum only) and SNQ-ST (`ansz-ams1-st5`); quick
sizes, and the whole 1-s pendulum on 4x4 macro-elements against the committed FNMC N_m = 14 history):

{s.get('check_table', '')}

SNQ-ST: pure bending exact, Sze 3.1 within 0.3 % and the ring within 1.1 %, the short pendulum's B_z closest
to nm 3, but over the whole 1-s pendulum its error is 2.4x plain SNQ's and its strain output at C is coarser
(eps_xx 0.17 against 0.03: the reported assumed membrane strain is mostly the element mean). FNMC and TN1Q
with `st` invert an element in the 1-s pendulum. The -AS variants get the 1-s pendulum better (FNMC 1.2e-2 ->
4.5e-3, TN1Q 1.5e-2 -> 1.1e-2, SNQ unchanged), and better than that: against the FNMC-AS N_m = 12 history
(in brackets; Sec. 3's second reference, which every plain element's sequence approaches) FNMC-AS on nm 4 is
3.0e-3 off and plain FNMC 1.7e-2; most of FNMC-AS's 4.5e-3 against FNMC N_m = 14 is the distance of that
reference itself from the converged history (4.9e-3). Against the converged history SNQ-ST is still the worst
of the SNQ family (2.2e-2 against 1.6e-2 for SNQ and SNQ-AS): the SNQ-ST verdict stands.

Not worse, except the strains at the pendulum's point C: pure bending stays exact, Sze 3.1 moves from
0.4-0.5 % low to 0.1-0.2 % high, the 16-element pinched ring (R/h = 50) goes from 0.80 to 1.00 (FNMC;
TN1Q 0.73 -> 0.95, SNQ 0.82 -> 0.94) and the pendulum's B_z comes closer to the nm 3 run; its strains
at C move away from plain FNMC nm 3 for FNMC-AS and SNQ-AS (eps_zz 0.11 -> 0.19: the tied E_zz is the
linear interpolation of the corner values, and C lies inside an element), closer for TN1Q-AS; plain
nm 3 is no converged reference for strains (the paper's Table 4-8 meshes are finer).

**Observations.** The plain elements reproduce the issue's table (FNMC hemisphere 0.079 / 0.567 at 4x4 /
8x8). The energy split shows what locks: on the 4x4 hemisphere FNMC carries 88 % of its energy in the
thickness strain E_zz (the fibre r_z is interpolated linearly between the nodal normals of a curved
reference, so turning fibres stretch between the nodes: curvature thickness locking), SNQ 80 % in
membrane strain. Hence E_zz tying lifts FNMC on the hemisphere and a membrane remedy alone does nothing
for it, while SNQ needs the membrane part. With `ansz-ams1` at 8x8: hemisphere FNMC
{v('hemisphere', 'corrected', 'FNMC', 'ansz-ams1', 8)}, TN1Q {v('hemisphere', 'corrected', 'TN1Q', 'ansz-ams1', 8)},
SNQ {v('hemisphere', 'corrected', 'SNQ', 'ansz-ams1', 8)}; roof FNMC {v('roof', 'svk', 'FNMC', 'ansz-ams1', 4)} at 4x4,
{v('roof', 'svk', 'FNMC', 'ansz-ams1', 8)} at 8x8 (within 1 % of 0.3024). The twisted beam does not lock
(plain FNMC 0.996 / 0.992 on the 12 x 2 mesh; the remedy changes it by < 0.3 %).

**Pinched cylinder: short of the goal for FNMC and TN1Q.** At 8x8 FNMC + ansz-ams1 gives
{v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 8)}, TN1Q {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1', 8)}, SNQ
{v('cylinder', 'corrected', 'SNQ', 'ansz-ams1', 8)}. Why FNMC stays there while SNQ reaches 0.95: against SNQ-AS at
16x16 (1.002, converged to 0.2 %) the 8x8 FNMC-AS solution misses energy mostly in circumferential
bending (0.37 of the reference energy against 0.46; membrane 0.36 against 0.38, transverse shear
0.015 against 0.017). Relaxing the membrane further (P2 instead of P1: 0.845) does nothing; E_zz is
tied. Most likely what is left is the transverse-shear coupling of FNMC's cubic mid-surface to its
linearly interpolated director r_z (SNQ's quadratic director matches its quadratic mid-surface):
P1 shear (6 constraints per element, `ams1`) barely helps (0.848 against 0.845 with the compatible
shear), and the one relaxation that would test it, P0 shear (`s0`, 2 per element), is unstable:
25 free / 19 supported zero-energy modes on the patch mesh, cylinder {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-s0', 8)}
at 8x8 (a mechanism; TN1Q + s0, 9 spurious supported modes, 0.875), so this is not shown
conclusively; the stable relaxation `sst` lifts FNMC to {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-sst', 8)} at 8x8
({v('cylinder', 'corrected', 'FNMC', 'ansz-am1-sst', 16)} at 16x16), i.e. the shear coupling explains part of the gap, not all of it.
The stabilized P0 membrane + shear (`st`) lifts it to {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st', 8)} at 8x8 and
{v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st', 16)} at 16x16: a nearly P0 membrane and shear per element, with
no spurious mode, and still short of 0.95. Its energy split at 8x8 (strain energy of the thickness
mean of xx, yy, xy / of their thickness difference / of the shears, measured outside the committed runs)
against plain FNMC 32x32 (0.995): membrane 0.83e-6 against 0.86e-6, bending 1.18e-6 against 1.39e-6,
shear 0.04e-6 against 0.02e-6: what is missing is bending energy, 15 % of it, not a stiff membrane.
(That the director's constant curvature per element is the cause, as this paragraph said before
2026-12-15, is refuted below: a linear curvature (`kt`) changes 1 %; the cause is the transverse-shear
mismatch of the cubic mid-surface and the linear director, which keeps the solution from bending; SNQ's
quadratic director has it 13x smaller (SNQ-AS 8x8 {v('cylinder', 'corrected', 'SNQ', 'ansz-ams1', 8)}).)
Per coordinate the gap is smaller than per macro-element: SNQ's 8x8 mesh has 6534 coordinates, FNMC's
5004 (16x16: 19212, where FNMC-AS gives {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 16)}). Putting the mid-surface's curvature
into the bending strain (`kb`: E_ab - z (d_b g_a + d_a g_b) / 2, the identity
r,a . r_z,b = d_b g_a - r,ab . r_z with a P2 fit of the shear g) reaches 0.905 at 8x8 but is
non-conforming (like the BCIZ plate): it misses the exact pure-bending state (energy 0.81) and
diverges on refinement (roof 16x16 {v('roof', 'svk', 'FNMC', 'ansz-ams1-kb', 16)}, cylinder
{v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-kb', 16)}); its conforming part (`kbd`, only the zero-mean curvature
correction: pure bending exact, no spurious modes) gives {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-kbd', 8)}, i.e.
nothing. The shear interpolation between P0 and P1, MITC3-like edge tying (`mitc`, 3 per element;
tests/test_assumed_strain_candidates.py checks that it reproduces constant and rotated-linear shears exactly), is
no better than P0: {zm.get('ansz-am1-mitc', ['-', '-'])[0]} free / {zm.get('ansz-am1-mitc', ['-', '-'])[1]} supported zero modes
on the patch mesh (cylinder 8x8 {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-mitc', 8)}: a mechanism); with 0.1 of the
compatible shear (`mitc1`) it is stable but does not converge to the reference (cylinder 16x16
{v('cylinder', 'corrected', 'FNMC', 'ansz-am1-mitc1', 16)}, twisted-out {v('twisted-out', 'corrected', 'FNMC', 'ansz-am1-mitc1', 4)} /
{v('twisted-out', 'corrected', 'FNMC', 'ansz-am1-mitc1', 8)} / {v('twisted-out', 'corrected', 'FNMC', 'ansz-am1-mitc1', 16)} at 4 / 8 / 16):
most likely because FNMC's transverse shear r_x . r_z (a cubic mid-surface with a linear director) is
not the Reissner-Mindlin shear that MITC3's tying is consistent for (not shown). (These `mitc` numbers
are with the tying's frame corrected on 2026-12-15: it took covariant components from the curved frame
projected onto the straight plane, singular where a cylinder has turned by 90 deg; now
T = R^T J0 E2^T; tests/test_assumed_strain_candidates.py.) EAS, strain smoothing and a richer director:
below.

**Candidates of 2026-12-15, and where the cylinder's gap is.** Measured on FNMC / TN1Q at 8x8 (corrected law):

- *Regge membrane* (`rm`, `ansz-rm-s1`; the MITC idea for the membrane, after Neunteufel and Schoeberl
  2021): the thickness mean of the membrane strain replaced by its P1 Regge interpolant (tangential
  strains at the two Gauss points of each edge, shared with the neighbour, and the element means: 6 + 3
  per element against P1's 9), P1 shear. It is exact for every linear strain. **On SNQ** (quadratic
  displacements: Neunteufel and Schoeberl's own pairing) it has no spurious mode and passes the course at
  8x8, parameter-free: cylinder {v('cylinder', 'corrected', 'SNQ', 'ansz-rm-s1', 8)}, hemisphere
  {v('hemisphere', 'corrected', 'SNQ', 'ansz-rm-s1', 8)}, roof {v('roof', 'svk', 'SNQ', 'ansz-rm-s1', 8)} (4x4:
  {v('cylinder', 'corrected', 'SNQ', 'ansz-rm-s1', 4)} / {v('hemisphere', 'corrected', 'SNQ', 'ansz-rm-s1', 4)} /
  {v('roof', 'svk', 'SNQ', 'ansz-rm-s1', 4)} against SNQ-AS's {v('cylinder', 'corrected', 'SNQ', 'ansz-ams1', 4)} /
  {v('hemisphere', 'corrected', 'SNQ', 'ansz-ams1', 4)} / {v('roof', 'svk', 'SNQ', 'ansz-ams1', 4)}; 16x16
  {v('cylinder', 'corrected', 'SNQ', 'ansz-rm-s1', 16)} / {v('hemisphere', 'corrected', 'SNQ', 'ansz-rm-s1', 16)} /
  {v('roof', 'svk', 'SNQ', 'ansz-rm-s1', 16)}; twisted-in / out 8x8 {v('twisted-in', 'corrected', 'SNQ', 'ansz-rm-s1', 8)} /
  {v('twisted-out', 'corrected', 'SNQ', 'ansz-rm-s1', 8)}): registered as **SNQ-RM**. Its 1-s pendulum error
  is 1.1x plain SNQ's (checks above; SNQ-ST: 1.4x against the converged history), so SNQ-AS stays the SNQ
  for thick plates in large rotation, SNQ-RM is the SNQ for curved shells. On FNMC / TN1Q P1 Regge does not
  see FNMC's centre-node bubbles nor enough of TN1Q's in-plane field: {zm.get('ansz-rm-s1', ['-', '-'])[0]} free /
  {zm.get('ansz-rm-s1', ['-', '-'])[1]} supported zero modes (FNMC; TN1Q 12 / 6), cylinder
  {v('cylinder', 'corrected', 'FNMC', 'ansz-rm-s1', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-rm-s1', 8)}; the degree-2 field
  (`rm2`, their pairing for cubic displacements: three Gauss points per edge, moments against P1) is
  stable ({zm.get('ansz-rm2-s1', ['-', '-'])[0]} / {zm.get('ansz-rm2-s1', ['-', '-'])[1]}) and gives the -AS numbers: cylinder
  {v('cylinder', 'corrected', 'FNMC', 'ansz-rm2-s1', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-rm2-s1', 8)}, hemisphere
  {v('hemisphere', 'corrected', 'FNMC', 'ansz-rm2-s1', 8)} / {v('hemisphere', 'corrected', 'TN1Q', 'ansz-rm2-s1', 8)}: FNMC's
  membrane does not lock on the cylinder.
- *DKT-like curvature* (`kt`, `ansz-ams1-kt`): the bending strain corrected by the gradient of a P2
  interpolant of the shear tied at the corners and (tangentially) at the edge midpoints, as covariant
  components on the straight triangle; it is continuous between elements, so the corrected rotation is
  conforming: pure bending exact ({bending.get('ansz-ams1-kt', float('nan')):.4f}), 6 free / 0 supported modes, and in a flat plate
  the curvature is DKT's of the cubic mid-surface (linear per element; the director's linear part does
  not enter it). Cylinder {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-kt', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1-kt', 8)}
  (-AS: {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1', 8)}):
  a linear curvature instead of the director's constant one is not what is missing. In the thick
  pendulum FNMC + kt is worse than FNMC-AS (below; TN1Q the same): most likely because the mid-surface's
  curvature counts the shear deformation's curvature as bending (not shown).
- *The shear tied to the same interpolant* (`ktt`, with 0.1 of the P1 shear; alone FNMC's bubbles are a
  mechanism): cylinder {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-ktt', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1-ktt', 8)}:
  DKT's tying (corner shear, tangential shear at the midpoints) constrains as much as the P1 shear.
- *kt with the stabilized fields*: `sst3-kt` (the P1 shear's deviation at t^2 / (t^2 + 0.3 h^2)) cylinder
  {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-sst3-kt', 8)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-am1-sst3-kt', 8)},
  4x4 {v('cylinder', 'corrected', 'FNMC', 'ansz-am1-sst3-kt', 4)} / {v('cylinder', 'corrected', 'TN1Q', 'ansz-am1-sst3-kt', 4)};
  `st05-kt` (membrane and shear at the fraction 0.05) {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1-st05-kt', 8)} /
  {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1-st05-kt', 8)}, but it inverts an element in the 1-s pendulum, as `st`
  does. With kt the scan of the fraction (outside the committed runs, FNMC cylinder 8x8) goes 0.910 /
  0.924 / 0.936 / 0.980 / 1.099 at 0.2 / 0.1 / 0.05 / 0.02 / 0.01 (4x4: 0.683 / 0.727 / 0.775 / 0.943 /
  1.335): it is the stabilization that decides, not the formulation; TN1Q levels off at 0.928 / 0.929
  (0.02 / 0.01).
- *Enhanced assumed strains* (EAS): with a constant-tangent law (SVK, the corrected law), condensing
  enhanced modes that are the same for every component is the same as projecting the strain onto the
  complement of those modes, so EAS of the membrane and shear is the projection family above (`am1` =
  enhancing by everything beyond P1). For the bending part, enhancing by the modes orthogonal to the
  element constants, i.e. projecting the thickness difference onto P0 (outside the committed runs, a
  temporary map; P1 alike), leaves FNMC / TN1Q at 0.8475 / 0.8426 on the 8x8 cylinder, 0.971 / 0.955 on
  the hemisphere: unchanged, the linear director's bending strain is nearly constant per element already.
  Strain smoothing (ES-FEM / NS-FEM: the strain averaged over edge- or node-based domains, which couples
  neighbouring elements and so is no per-element kernel) is measured below on the interpolant only: it
  keeps most of the spurious shear.
- *A richer director* (MITC3+'s idea, a change of the element, outside the committed runs: a temporary
  FNMC with a director at its centre node, the cubic bubble 27 xi eta zeta chi, corner slopes
  chi (xi - 9 xi eta zeta) so that the centre value is nodal; 3 more coordinates per element): no
  spurious mode, cylinder 8x8 0.842 compatible / 0.859 with `ams1` (FNMC: 0.818 / 0.848 with
  `ansz-ams1`), hemisphere 0.70 without E_zz tying: a bubble in the director is not what is missing either.
- *A bound* (`am0-s0-kt`, not a remedy): the fewest constraints a projected field can have, P0 membrane
  and P0 shear, with the DKT curvature. TN1Q: cylinder {v('cylinder', 'corrected', 'TN1Q', 'ansz-am0-s0-kt', 8)} at 8x8
  ({v('cylinder', 'corrected', 'TN1Q', 'ansz-am0-s0-kt', 16)} at 16x16) with spurious modes (27 free / 21 supported on the patch
  mesh, outside the committed runs) that make it softer still; FNMC: a mechanism
  ({v('cylinder', 'corrected', 'FNMC', 'ansz-am0-s0-kt', 8)}). An L2 projection onto a richer space that contains the
  constants keeps at least the P0 projection's energy of the projected parts (exactly so but for their
  coupling to the tied E_zz), so no remedy of this family brings TN1Q to 0.95 on this mesh.

Where the 8x8 solutions miss the displacement: the radial displacement (inward, over 1.8248e-5) along the
crown line (y from the load) and the midspan circumference (arc length s from the load), at nodes of the
8x8 mesh, against FNMC-AS on 32x32 ({v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 16)} at 16x16, 0.995 at 32x32):

{s.get('profile_table', '')}

FNMC-AS's 8x8 error sits at the load: 15 % there, 8 % one node spacing along the crown (18.75), 4.5 % two
spacings away, within 2.6 % from four spacings on, and exact at the first circumferential node; the dimple under the point load
is about sqrt(R h) = 30 wide, one or two node spacings of this mesh (18.75 along the axis, 29.5 around).
SNQ-AS resolves it better with its mid-side nodes (twice the node density). The relaxed fields lift the
dimple (st05-kt crown 18.75: 0.861) but overshoot its circumferential flank (s = 29.5: 0.672 against
0.634) and the far field (1-2 %): their RMS deviation is smaller, but they reach 0.93 at the load by being
softer everywhere, with spurious or near-spurious modes and an inverting pendulum.

Why the 8x8 space cannot follow the dimple: the converged solution (FNMC-AS 32x32) interpolated at the
8x8 mesh's nodes (the meshes are nested: each nodal vector the fine node's; a centre node the fine
position field) has the converged load displacement and the converged membrane energy, but under the
8x8 kernels hundreds of times the converged transverse-shear energy (energies over the fine solution's
strain energy; interpolant / solution):

{s.get('interpolant_table', '')}

So the membrane does not lock on this mesh; the transverse shear does: the cubic mid-surface,
interpolated from the nodal gradients, and the director, interpolated linearly from the nodal directors,
disagree inside each element by O(a^2) of the rotation's second derivative (a: the node spacing), and
in a dimple about one element wide that is O(1) of the rotation; with the shear stiffness G h against
the bending stiffness D / l^2 (l ~ sqrt(R h) = 30, h = 3 the thickness) the mismatch costs about
(l / h)^2 ~ 100 times the bending energy. The solution avoids it by staying stiff. The mismatch survives
the element mean (P0 shear, `am0-s0-kt`: still 3.2 of the fine energy in the interpolant's shear), so no
projection of the shear removes it, nor does smoothing the element means over edge- or node-based
domains (2.9 / 2.3, last column); SNQ's quadratic director follows the mid-surface (P1 shear 0.28, P0
0.025) and SNQ-AS reaches 0.95. What would remove it is a director field of the mid-surface's order (a change of the
element: quadratic, with mid-side directors) or bending and shear tied DKMT-like (Katili 1993: the
rotation's mid-side values from the edge's cubic and its shear), not a strain remedy on FNMC's / TN1Q's
coordinates.

The whole 1-s pendulum (nm 4) of the kt candidates, RMS of B_z against FNMC N_m = 14 [against the
converged FNMC-AS N_m = 12]:

{s.get('candidate_pendulum_table', '')}

**So the pinched-cylinder goal (0.95 at 8x8) is not met for FNMC and TN1Q** (FNMC-AS {v('cylinder', 'corrected', 'FNMC', 'ansz-ams1', 8)},
TN1Q-AS {v('cylinder', 'corrected', 'TN1Q', 'ansz-ams1', 8)}), and for TN1Q no projected-strain remedy can meet it on
this mesh (the bound above); what is left is the point load's dimple, narrower than two node spacings.
SNQ meets the whole course with SNQ-RM (parameter-free) and SNQ-ST. The recommended variants stay
FNMC-AS / TN1Q-AS / SNQ-AS, with SNQ-RM for curved shells under concentrated loads.

The selectable remedies (`ansz-ams1`, `ansz-ams1-st`; SNQ-RM's `ansz-rm-s1` through the registry-wide tests; the study's
`ansz-am1-sst` too, tests/test_assumed_strain_candidates.py) keep rigid motion force-free (2e-14), 6 free / 0 supported zero modes on the patch mesh,
the FD tangent (1e-9), the constant-strain patch test (3e-13) and pure bending exactly; the mass matrix
is the plain element's; `st` too (tests/test_assumed_strain.py). The remedies' force and strain energy are
compiled, and their tangent (equal to numpy to 1e-12, kb / mitc / kt / Regge cross terms included);
strain smoothing only as the interpolant's measure above.
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default=str(HERE / "results"))
    ap.add_argument("--quick", action="store_true", help="report the -quick results (for testing)")
    ap.add_argument("--out", default=str(HERE / "REPORT.md"))
    a = ap.parse_args(argv)
    text = render(a.results, a.quick, a.out)
    write_text(a.out, text)
    print(f"wrote {a.out}")
    return text


def render(results=HERE / "results", quick: bool = False, out=HERE / "REPORT.md") -> str:
    """The report's text from the summaries under ``results`` (the ``-quick`` ones with
    ``quick``), figure links relative to ``out``'s folder; writes nothing (tests compare it
    with the committed REPORT.md)."""
    base = Path(results)
    parts = ["# Validation report: Section 9 of the paper, reproduced with the Exudyn models",
             "", "Generated by `python validation/report.py` from the studies' `summary.json` "
             "(each study: `python validation/<study>.py`; `--quick` for the CI variant). Figures "
             "and per-case JSON live beside each summary.", ""]
    for name in STUDIES:
        folder = name + ("-quick" if quick else "")
        path = base / folder / "summary.json"
        if not path.exists():
            parts.append(f"## {name}\n\nNot run yet: `python validation/{name}.py`.\n")
            continue
        s = read_json(path)
        rel = os.path.relpath(base / folder, Path(out).parent)
        parts.append(globals()[name](s, rel))
    return "\n".join(parts)


if __name__ == "__main__":
    main()
