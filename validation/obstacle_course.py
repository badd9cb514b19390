"""Shell obstacle course (MacNeal and Harder 1985; Belytschko et al. 1985): linear curved-shell
benchmarks on the symmetric part, n x n symmetric macro-elements (8 n^2 triangles), curved
reference exact from a surface map, K(q0) u = f solved with the kernels alone (no Exudyn).

Scordelis-Lo roof: cylinder R = 25 about the y axis, length 50, opening 2 x 40 deg, h = 0.25,
    E = 4.32e8, nu = 0, self weight 90 per unit (reference) area downwards. Quarter modelled:
    straight x = arc length from the crown (0 ... 25 * 40 deg), y from midspan (0) to the end
    (25). Crown line x = 0 and midspan y = 0 are symmetry planes; the end y = 25 is a rigid
    diaphragm (u_x = u_z = 0 along it and in the end curve's plane, axial u_y free); the
    longitudinal edge is free. Reference: vertical displacement of the free edge at midspan
    0.3024 (MacNeal-Harder; deep-shell value 0.3006).
Pinched cylinder with rigid end diaphragms: R = 300, L = 600, h = 3, E = 3e6, nu = 0.3, two
    diametrically opposite radial loads P = 1 at midspan. Octant: arc 0 ... 90 deg from the
    loaded crown, y from midspan (0) to the diaphragm (300); symmetry planes x = 0 (crown
    line), z = -R (the quarter point's plane) and y = 0; diaphragm at y = 300; load P / 4.
    Reference: radial displacement under the load 1.8248e-5 (Belytschko et al.).
Pinched hemisphere with an 18 deg hole: R = 10, h = 0.04, E = 6.825e7, nu = 0.3, four
    alternating radial loads P = 2 on the equator (outward along x, inward along y).
    Quadrant: polar angle 18 ... 90 deg, azimuth 0 ... 90 deg, surface map of the straight
    rectangle x = R (theta - 18 deg), y = R phi (:func:`hemisphere_map`); symmetry planes y = 0
    and x = 0 (each load lies on one: P / 2 = 1 applied), hole and equator free, u_z of one
    equator node fixed (the one rigid mode the planes leave). Reference: radial displacement
    under the load 0.094 (MacNeal-Harder).
Twisted beam (MacNeal-Harder): L = 12, width 1.1, h = 0.32, twisted 90 deg about its axis over the
    length, E = 29e6, nu = 0.22 (corrected law), root clamped, unit tip load on the tip edge's nodes
    along the tip's width ("twisted-in", ref. 5.424e-3) or normal to it ("twisted-out", ref.
    1.754e-3); 3n x n/2 macro-elements (n = 4: their 12 x 2 mesh); plain and ansz-ams1 only.
Side-by-side checks (:func:`run_check`, plain element against its "-AS" variant): pure bending of a
    flat plate (exact), the Sec. 9.3 pendulum, Sze 3.1 and the pinched ring, on quick sizes; and
    :func:`kernel_costs`, force + tangent per element.

Elements FNMC, TN1Q, SNQ; laws SVK and PlaneStressCorrectedSVK (the roof has nu = 0, where they
coincide: SVK only); meshes 4 x 4 and 8 x 8 (16 x 16 without --quick's limit via --sizes);
quick: FNMC at 4 x 4. Each case checks the solve (relative residual of K u = f) and that
the fixed set removes every rigid mode (the free K is factored without pivoting: a singular
one shows as a huge or non-finite displacement).

    python validation/obstacle_course.py [--quick] [--sizes 4 8 16] [--remedies am1 ansz ansz-am1 ansz-ams1 ansz-ams1-kb]

Remedies: the product's (exudyn_ancf_tri.kernels.assumed: E_zz tied at the corners, P1 membrane strain,
its stabilized and Regge forms) and the study's candidates (validation/assumed_candidates.py; kb, kt: the
Kirchhoff-bending candidates, not run on SNQ). The figure shows the registered elements and variants
(plain, -AS, SNQ-ST, SNQ-RM), the candidates' numbers are in the table (REPORT Sec. 13);
``--replot`` redraws it from the committed summary.json without running a case. Also (full runs): the pinched cylinder's displacement
profile at 8x8 against FNMC-AS 32x32 (:func:`cylinder_profile`), and the 1-s pendulum of the
:data:`PENDULUM_CANDIDATES`. The committed results:
--sizes 4 8 16 --remedies am1 ansz ansz-am1 ansz-ams1 ansz-ams1-kb ansz-ams1-kbd ansz-am1-s0 ansz-am1-sst
ansz-ams1-st ansz-ams1-st5 ansz-am1-mitc ansz-am1-mitc1 ansz-rm-s1 ansz-rm2-s1 ansz-ams1-kt ansz-ams1-ktt
ansz-am1-sst3-kt ansz-ams1-st05-kt ansz-am0-s0-kt
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

import _study
import assumed_candidates
from _study import CaseStore, captioned, pyplot, results_dir, run_cases, save_figures
from exudyn_ancf_tri.results.files import read_json, write_json

ROOF = dict(R=25.0, half_length=25.0, angle_deg=40.0, h=0.25, E=4.32e8, nu=0.0, weight=90.0, reference=0.3024,
            deep_reference=0.3006)
CYLINDER = dict(R=300.0, half_length=300.0, h=3.0, E=3e6, nu=0.3, P=1.0, reference=1.8248e-5)
HEMISPHERE = dict(R=10.0, hole_deg=18.0, h=0.04, E=6.825e7, nu=0.3, P=2.0, reference=0.094)
#: MacNeal and Harder (1985) twisted beam: L 12, width 1.1, thickness 0.32, 90 deg twist, E 29e6, nu 0.22,
#: unit tip load in the tip's plane (along its width) and normal to it; tip displacement along the load
TWISTED = dict(L=12.0, width=1.1, h=0.32, twist_deg=90.0, E=29e6, nu=0.22, P=1.0,
               reference={"in": 5.424e-3, "out": 1.754e-3})
BENCHMARKS = {"roof": ROOF, "cylinder": CYLINDER, "hemisphere": HEMISPHERE,
              "twisted-in": dict(TWISTED, load="in", reference=TWISTED["reference"]["in"]),
              "twisted-out": dict(TWISTED, load="out", reference=TWISTED["reference"]["out"])}
#: remedies run on the twisted beam (it does not lock: plain and the "-AS" variants' remedy)
TWISTED_REMEDIES = (None, "ansz-ams1", "ansz-ams1-st", "ansz-ams1-st5", "ansz-am1-mitc1", "ansz-rm-s1")
#: laws per benchmark (the roof has nu = 0, where SVK and the corrected law coincide)
BENCH_LAWS = {"roof": ["svk"], "twisted-in": ["corrected"], "twisted-out": ["corrected"]}
ELEMENTS = ["FNMC", "TN1Q", "SNQ"]
#: the issue's table (issue 12), value / reference at 4 x 4 and 8 x 8: the baseline a remedy must beat
ISSUE_TABLE = {("roof", "svk", "FNMC"): (0.950, 0.991),
               ("cylinder", "corrected", "FNMC"): (0.41, 0.82), ("cylinder", "corrected", "SNQ"): (0.51, 0.87),
               ("hemisphere", "corrected", "FNMC"): (0.08, 0.57), ("hemisphere", "corrected", "SNQ"): (0.17, 0.74),
               ("hemisphere", "corrected", "TN1Q"): (0.08, 0.55)}


def hemisphere_map(radius: float, theta0: float):
    """Map the straight (x, y) -> sphere of ``radius`` about the origin: polar angle
    theta = theta0 + x / radius (from +z), azimuth phi = y / radius (from +x); x is the
    meridian arc length, y the arc length on the equator. Valid up to the equator and past it
    (unlike :func:`~exudyn_ancf_tri.meshes.reference_surfaces.spherical_cap`, a graph over a plane); the normal
    X_x x X_y points outwards."""
    def surface(xy):
        th, ph = theta0 + xy[:, 0] / radius, xy[:, 1] / radius
        st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
        X = radius * np.c_[st * cp, st * sp, ct]
        Xx = np.c_[ct * cp, ct * sp, -st]
        Xy = np.c_[-st * sp, st * cp, 0 * st]
        return X, Xx, Xy
    return surface


def build(benchmark: str, element: str, n: int):
    """(mesh, fixed coordinates, load (n,), law parameters, probe(u) -> displacement, reference)."""
    from exudyn_ancf_tri import cylindrical_panel, nodes_on_segment, plate, rigid_diaphragm_coordinates
    b = BENCHMARKS[benchmark]
    if benchmark.startswith("twisted"):
        return build_twisted(element, n, b["load"])
    if benchmark in ("roof", "cylinder"):
        R, Ly = b["R"], b["half_length"]
        s = R * np.radians(b["angle_deg"]) if benchmark == "roof" else R * np.pi / 2
        mesh = plate(element, s, Ly, b["h"], nm=n, pattern="symmetric", reference=cylindrical_panel(R))
        on = lambda a, c: nodes_on_segment(mesh, a, c)
        fixed = [mesh.symmetry_coordinates(on((0, 0, 0), (0, Ly, 0)), "x"),            # crown line
                 mesh.symmetry_coordinates(on((0, 0, 0), (s, 0, 0)), "y"),             # midspan
                 rigid_diaphragm_coordinates(mesh, on((0, Ly, 0), (s, Ly, 0)), "y")]  # end diaphragm
        f = np.zeros(mesh.n_coordinates)
        if benchmark == "roof":
            probe_node, sign = mesh.node_at((s, 0, 0)), -1.0                            # free edge, midspan
        else:
            fixed.append(mesh.symmetry_coordinates(on((s, 0, 0), (s, Ly, 0)), "z"))    # quarter point's plane
            probe_node, sign = mesh.node_at((0, 0, 0)), -1.0
            f[mesh.position_indices[probe_node, 2]] = -b["P"] / 4
        probe = lambda u: sign * u[mesh.position_indices[probe_node, 2]]
    else:
        R, th0 = b["R"], np.radians(b["hole_deg"])
        sx, sy = R * (np.pi / 2 - th0), R * np.pi / 2
        mesh = plate(element, sx, sy, b["h"], nm=n, pattern="symmetric", reference=hemisphere_map(R, th0))
        on = lambda a, c: nodes_on_segment(mesh, a, c)
        a, c = mesh.node_at((sx, 0, 0)), mesh.node_at((sx, sy, 0))                   # equator on x, on y
        fixed = [mesh.symmetry_coordinates(on((0, 0, 0), (sx, 0, 0)), "y"),
                 mesh.symmetry_coordinates(on((0, sy, 0), (sx, sy, 0)), "x"),
                 [mesh.position_indices[a, 2]]]                                         # axial rigid motion
        f = np.zeros(mesh.n_coordinates)
        f[mesh.position_indices[a, 0]] = b["P"] / 2                                    # outward on x
        f[mesh.position_indices[c, 1]] = -b["P"] / 2                                   # inward on y
        probe = lambda u: u[mesh.position_indices[a, 0]]
    fixed = np.unique(np.concatenate([np.asarray(x, int) for x in fixed]))
    return mesh, fixed, f, probe, b["reference"]


def build_twisted(element: str, n: int, load: str):
    """MacNeal-Harder twisted beam on 3n x n/2 macro-elements (n = 4: their 12 x 2 mesh): the straight
    strip [0, 12] x [-0.55, 0.55] mapped by :func:`~exudyn_ancf_tri.meshes.reference_surfaces.twisted_plate` (90 deg about x
    over the length: the root's width lies along y, the tip's along z). Clamped root x = 0 (every
    coordinate of its nodes); a unit tip force on the tip edge's nodes (trapezoid weights of a uniform
    edge load, on positions), along z ("in": in the tip's plane) or y ("out": normal to it); probe:
    the tip nodes' displacement along the load, same weights. Returns what :func:`build` returns."""
    from exudyn_ancf_tri import nodes_on_segment, plate, twisted_plate
    b, w = TWISTED, TWISTED["width"] / 2
    mesh = plate(element, b["L"], b["width"], b["h"], nm=3 * n, ny=max(1, n // 2), pattern="symmetric",
                 origin=(0.0, -w, 0.0), reference=twisted_plate(np.radians(b["twist_deg"]) / b["L"]))
    root = nodes_on_segment(mesh, (0, -w, 0), (0, w, 0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in root])
    axis = 2 if load == "in" else 1
    tip = nodes_on_segment(mesh, (b["L"], -w, 0), (b["L"], w, 0))           # ordered along the edge
    dy = np.diff(mesh.straight[tip, 1])
    weight = np.r_[dy / 2, 0.0] + np.r_[0.0, dy / 2]
    weight /= weight.sum()
    idx = mesh.position_indices[tip, axis]
    f = np.zeros(mesh.n_coordinates)
    f[idx] = b["P"] * weight
    return mesh, fixed, f, (lambda u: float(weight @ u[idx])), b["reference"][load]


def pure_bending(element: str, remedy: str | None = None, kappa: float = 0.7) -> dict:
    """Pure bending of a flat plate, exact: on the irregular 10-triangle patch mesh (0.1 x 0.1 x 0.01,
    SVK E = 2.1e9, nu = 0: the state is then in equilibrium with traction-free faces), the linear
    field u = (kappa x z, 0, -kappa x^2 / 2) (E_xx = kappa z only) prescribed on the boundary nodes;
    K(q0) u = 0 solved for the interior. Returns the interior's largest error over the field's
    largest value and the energy (1/2) u K u over E kappa^2 (h^3 / 12) A / 2."""
    from exudyn_ancf_tri import SaintVenantKirchhoff, patch_mesh, transform_coordinates
    from exudyn_ancf_tri.kernels.verification import boundary_coordinates
    L, h, E = 0.1, 0.01, 2.1e9
    mesh = patch_mesh(element, L, L, h)
    kern = make_kernels(mesh, SaintVenantKirchhoff(E, 0.0, 7860.0), remedy)

    def dphi(X):
        J = np.broadcast_to(np.eye(3), (len(X), 3, 3)).copy()
        J[:, 0, 2] += kappa * X[:, 0]
        J[:, 2, 0] -= kappa * X[:, 0]
        J[:, 0, 0] += kappa * X[:, 2]
        return J
    phi = lambda X: X + np.c_[kappa * X[:, 0] * X[:, 2], 0 * X[:, 0], -kappa * X[:, 0] ** 2 / 2]
    exact = transform_coordinates(mesh, mesh.q0, phi, dphi) - mesh.q0        # nodal values of the field
    K = kern.tangent_stiffness(mesh.q0).tocsr()
    fixed = boundary_coordinates(mesh)
    free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
    import scipy.sparse.linalg as sla
    u = exact.copy()
    u[free] = sla.spsolve(K[free][:, free].tocsc(), -K[free][:, fixed] @ exact[fixed])
    return dict(element=element, remedy=remedy, error=float(np.abs(u - exact)[free].max() / np.abs(exact).max()),
                energy_ratio=float(0.5 * u @ (K @ u) / (0.5 * E * kappa**2 * h**3 / 12 * L * L)))


def law_of(benchmark: str, law: str):
    from exudyn_ancf_tri import PlaneStressCorrectedSVK, SaintVenantKirchhoff
    b = BENCHMARKS[benchmark]
    density = b["weight"] / b["h"] if benchmark == "roof" else 1.0          # self weight = rho h g, g = 1
    return (PlaneStressCorrectedSVK if law == "corrected" else SaintVenantKirchhoff)(b["E"], b["nu"], density)


def make_kernels(mesh, law, remedy: str | None = None):
    """The plain kernels, or those of a remedy: a product name (:mod:`exudyn_ancf_tri.kernels.assumed`)
    or a candidate's (:mod:`assumed_candidates`)."""
    from exudyn_ancf_tri import MeshKernels
    if not remedy:
        return MeshKernels(mesh, law)
    return assumed_candidates.candidate_kernels(mesh, law, remedy)


#: checks that must not get worse with the remedy, run side by side for element and its "-AS" variant
CHECKS = ("bending", "pendulum", "sze31", "ring", "pendulum1")
#: candidate remedies (FNMC, TN1Q) whose whole 1-s pendulum is run too (:func:`candidate_table`)
PENDULUM_CANDIDATES = ("ansz-ams1-kt", "ansz-am1-sst3-kt", "ansz-ams1-st05-kt")
#: the committed Sec. 9.3 reference history of the 1-s pendulum check (validation/convergence.py, FNMC N_m = 14)
PENDULUM_REFERENCE = Path(__file__).resolve().parent / "results" / "convergence" / "cases" / "FNMC-nm14-h1.0e-03.json"
#: the converged history (REPORT Sec. 3: every plain element's sequence approaches it; plain FNMC
#: N_m = 14 is 4.9e-3 from it): FNMC-AS on N_m = 12
CONVERGED_REFERENCE = PENDULUM_REFERENCE.parent / "FNMC-AS-nm12-h1.0e-03.json"


def run_check(p: dict) -> dict:
    """One side-by-side check (quick sizes) of ``p["element"]`` (plain name or "-AS" variant):
    bending: :func:`pure_bending` (exact: error 0, energy ratio 1);
    pendulum: Sec. 9.3 flexible pendulum (nm 2, T 0.1 s, h 1e-3 s), normalized RMS difference of B_z
        and of the strains at C from FNMC nm 3 (the quick study's finest);
    sze31: Sze, Liu and Lo 3.1 cantilever under end shear (nx 10, 10 load steps, SVK nu 0), tip w at
        P_max over 6.698 and -u over 3.286;
    ring: pinched ring (closed_shells, 16 macro-elements around), deflection over thin-ring theory;
    pendulum1: the whole Sec. 9.3 pendulum (nm 4, T 1 s, h 1e-3 s; with ``p["strain"]`` a remedy on a
        plain element), normalized RMS of B_z against FNMC N_m = 14 (:data:`PENDULUM_REFERENCE`) and
        against the converged FNMC-AS N_m = 12 (:data:`CONVERGED_REFERENCE`, when the convergence study
        has made it); an element that inverts gives ratio NaN and the message as ``failure``."""
    import _study
    e, t0 = p["element"], time.perf_counter()
    if p["check"] == "pendulum1":
        import convergence
        params = convergence.case_params(e, 4, 1.0, 1e-3, 1e-3)
        if p.get("strain"):
            params["strain"] = p["strain"]
        try:
            case = pendulum_case(params)
        except Exception as exc:                             # an inverted element: the answer to record
            return dict(ratio=float("nan"), failure=f"{type(exc).__name__}: {exc}", params=p,
                        wall_s=time.perf_counter() - t0)
        ref = json.loads(PENDULUM_REFERENCE.read_text())
        err = convergence.errors(case, ref)
        extra = {}
        if CONVERGED_REFERENCE.exists():
            extra["converged_errors"] = convergence.errors(case, json.loads(CONVERGED_REFERENCE.read_text()))
        return dict(ratio=err["B_z"], strain_errors=err, params=p, wall_s=time.perf_counter() - t0, **extra)
    if p["check"] == "bending":
        r = pure_bending(e)
        out = dict(error=r["error"], ratio=r["energy_ratio"])
    elif p["check"] == "pendulum":
        import convergence
        ref = _study.run_pendulum_case(convergence.case_params("FNMC", 3, 0.1, 1e-3, 1e-3))
        err = convergence.errors(_study.run_pendulum_case(convergence.case_params(e, 2, 0.1, 1e-3, 1e-3)), ref)
        out = dict(ratio=err["B_z"], strain_errors=err)
    elif p["check"] == "sze31":
        import sze_cantilever
        r = sze_cantilever.run_case(dict(element=e, nx=10, load_steps=10))
        w, u = sze_cantilever.REFERENCE[1.0][1], sze_cantilever.REFERENCE[1.0][0]
        out = dict(ratio=float(np.asarray(r["w"])[-1] / w), minus_u_ratio=float(np.asarray(r["minus_u"])[-1] / u))
    elif p["check"] == "ring":
        import closed_shells
        out = dict(ratio=closed_shells.run_case(dict(kind="ring", element=e, n_around=16))["ratio"])
    else:
        raise ValueError(f"unknown check {p['check']!r}; known: {CHECKS}")
    return dict(out, params=p, wall_s=time.perf_counter() - t0)


def pendulum_case(params: dict) -> dict:
    """:func:`_study.run_pendulum_case`; a candidate's remedy (no name of add_plate's) goes to
    add_plate as its Remedy object."""
    from exudyn_ancf_tri.kernels.assumed import REMEDIES
    strain = params.get("strain")
    if strain is None or strain in REMEDIES:
        return _study.run_pendulum_case(params)
    from models import common, flexible_pendulum
    args = _study.pendulum_args({k: v for k, v in params.items() if k != "strain"})
    args.strain = assumed_candidates.remedy(strain)
    run = flexible_pendulum.build(args)
    run.meta["strain"] = strain
    res = common.simulate(run, args)
    return {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v) for k, v in res.items()}


def check_table(checks) -> str:
    """Markdown: each check, plain against the "-AS" variant."""
    what = {"bending": "pure bending, energy / exact", "pendulum": "Sec. 9.3 pendulum nm 2, RMS of B_z / eps_xx / eps_zz at C vs FNMC nm 3",
            "sze31": "Sze 3.1 nx 10, w / 6.698", "ring": "pinched ring 16, / theory",
            "pendulum1": "Sec. 9.3 pendulum nm 4, 1 s, RMS of B_z / eps_xx / eps_zz at C vs FNMC nm 14 "
                         "[B_z vs the converged FNMC-AS nm 12]"}
    lines = ["| check | element | plain | + ansz-ams1 (-AS) | + ansz-ams1-st (FNMC, TN1Q) / SNQ-ST (st5) | SNQ-RM (rm-s1) |",
             "|---|---|---|---|---|---|"]

    def name(r):                                  # ansz-ams1-st on a plain element counts as its "-ST"
        strain = r["params"].get("strain")
        return r["params"]["element"] + ("-ST" if strain == "ansz-ams1-st" else f" + {strain}" if strain else "")

    def fmt(c, r):
        if r is None:
            return "-"
        if r.get("failure"):                      # e.g. "... at t = 0.151 s: FNMC element 0 inverted ..."
            at = r["failure"].split(":")[1].strip() if r["failure"].count(":") > 1 else ""
            return f"inverted ({at})" if "inverted" in r["failure"] else "failed"
        if c.startswith("pendulum"):
            x = r["strain_errors"]
            conv = f" [{r['converged_errors']['B_z']:.1e}]" if r.get("converged_errors") else ""
            return f"{x['B_z']:.1e} / {x['eps_xx']:.3f} / {x['eps_zz']:.3f}" + conv
        return f"{r['ratio']:.4f}"
    for c in CHECKS:
        rows = {name(r): r for r in checks if r["params"]["check"] == c}
        for e in dict.fromkeys(n.removesuffix("-AS").removesuffix("-ST").removesuffix("-RM") for n in rows
                               if " + " not in n):
            lines.append(f"| {what[c]} | {e} | {fmt(c, rows.get(e))} | {fmt(c, rows.get(e + '-AS'))} | "
                         f"{fmt(c, rows.get(e + '-ST'))} | {fmt(c, rows.get(e + '-RM'))} |")
    return "\n".join(lines)


def candidate_pendulum_table(checks) -> str:
    """Markdown: the whole 1-s pendulum (nm 4) of the :data:`PENDULUM_CANDIDATES` beside the -AS
    variant's: RMS of B_z against FNMC N_m = 14 and [against the converged FNMC-AS N_m = 12]."""
    lines = ["| element | " + " | ".join(("-AS (ansz-ams1)",) + PENDULUM_CANDIDATES) + " |",
             "|---|" + "---|" * (1 + len(PENDULUM_CANDIDATES))]
    rows = {(r["params"]["element"], r["params"].get("strain")): r for r in checks if r["params"]["check"] == "pendulum1"}

    def fmt(r):
        if r is None:
            return "-"
        if r.get("failure"):
            at = r["failure"].split(":")[1].strip() if r["failure"].count(":") > 1 else ""
            return f"inverted ({at})" if "inverted" in r["failure"] else "failed"
        conv = f" [{r['converged_errors']['B_z']:.1e}]" if r.get("converged_errors") else ""
        return f"{r['strain_errors']['B_z']:.1e}{conv}"
    for e in ("FNMC", "TN1Q"):
        if (e, PENDULUM_CANDIDATES[0]) in rows:
            lines.append(f"| {e} | {fmt(rows.get((e + '-AS', None)))} | "
                         + " | ".join(fmt(rows.get((e, rem))) for rem in PENDULUM_CANDIDATES) + " |")
    return "\n".join(lines)


def zero_modes(element: str, remedies) -> dict:
    """Zero-energy modes (below 1 Hz) on the Sec. 9.2 patch mesh, free and with the minimal supports,
    plain and per remedy: {name: [free, supported]}, [6, 0] without spurious modes."""
    from exudyn_ancf_tri import SaintVenantKirchhoff, patch_mesh
    from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues
    mesh = patch_mesh(element, 0.1, 0.1, 0.01)
    out = {}
    for rem in [None] + list(remedies):
        kern = make_kernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860.0), rem)
        out[rem or "plain"] = [count_zero_modes(generalized_eigenvalues(kern)),
                               count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0])))]
    return out


def kernel_costs(remedies, n: int = 8, repeat: int = 3) -> dict:
    """Force + tangent time per element [us] on the FNMC n x n pinched cylinder, best of ``repeat``:
    plain compiled (backend auto), plain numpy, each remedy (numpy) and ansz-ams1 compiled."""
    from exudyn_ancf_tri import MeshKernels
    mesh, *_ = build("cylinder", "FNMC", n)
    law = law_of("cylinder", "corrected")
    u = 1e-6 * np.random.default_rng(0).standard_normal(mesh.n_coordinates)
    from exudyn_ancf_tri import AssumedStrainKernels
    kerns = {"plain (compiled)": MeshKernels(mesh, law), "plain (numpy)": MeshKernels(mesh, law, backend="numpy")}
    kerns.update({rem: AssumedStrainKernels(mesh, law, remedy=assumed_candidates.remedy(rem), backend="numpy")
                  for rem in remedies})
    if "ansz-ams1" in remedies:
        kerns["ansz-ams1 (compiled)"] = AssumedStrainKernels(mesh, law, remedy="ansz-ams1")
    out = {}
    for name, k in kerns.items():
        k.force_and_tangent(u=u)                                  # warm (numba compilation)
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            k.force_and_tangent(u=u)
            best = min(best, time.perf_counter() - t0)
        out[name] = 1e6 * best / mesh.n_elements
    return out


#: stations of the pinched cylinder's profile (nodes of every n x n mesh with n a multiple of 8):
#: along the crown line from the load (y) and along the midspan circumference (arc length)
PROFILE_CROWN = (0.0, 18.75, 37.5, 75.0, 150.0)
PROFILE_CIRCUMFERENCE = (29.45243, 58.90486, 117.80972, 235.61945)
#: (element, remedy) of the profile diagnostic at 8x8 and the reference profile (FNMC-AS, 32x32)
PROFILE_CASES = (("FNMC", "ansz-ams1"), ("TN1Q", "ansz-ams1"), ("SNQ", "ansz-ams1"), ("SNQ", "ansz-rm-s1"),
                 ("FNMC", "ansz-ams1-kt"),
                 ("FNMC", "ansz-ams1-st"), ("FNMC", "ansz-ams1-st05-kt"), ("TN1Q", "ansz-ams1-st05-kt"),
                 ("TN1Q", "ansz-am0-s0-kt"))
PROFILE_REFERENCE = ("FNMC", "ansz-ams1", 32)


def cylinder_profile(element: str, remedy: str | None, n: int) -> dict:
    """Radial displacement of the pinched cylinder (inward positive, over the reference 1.8248e-5)
    at :data:`PROFILE_CROWN` (crown line, distance from the load) and :data:`PROFILE_CIRCUMFERENCE`
    (midspan, arc length from the load): where a mesh misses the displacement, under the load or
    everywhere. The stations must be nodes of the mesh (n a multiple of 8)."""
    from exudyn_ancf_tri import nodes_on_segment, solve_linear
    b = BENCHMARKS["cylinder"]
    mesh, fixed, f, probe, ref = build("cylinder", element, n)
    u = solve_linear(make_kernels(mesh, law_of("cylinder", "corrected"), remedy), fixed, f)
    R, s = b["R"], b["R"] * np.pi / 2
    out = {}
    for name, end, stations, axis in (("crown", (0, b["half_length"], 0), PROFILE_CROWN, 1),
                                      ("circumference", (s, 0, 0), PROFILE_CIRCUMFERENCE, 0)):
        nodes = nodes_on_segment(mesh, (0, 0, 0), end)
        at = mesh.straight[nodes, axis]
        vals = []
        for x in stations:
            k = int(np.argmin(np.abs(at - x)))
            if abs(at[k] - x) > 1e-6 * s:
                raise ValueError(f"station {x} of the {name} is no node of the {n}x{n} mesh (n a multiple of 8)")
            node = nodes[k]
            radial = mesh.q0[mesh.position_indices[node]] - [0.0, 0.0, -R]
            radial[1] = 0.0
            vals.append(float(-u[mesh.position_indices[node]] @ radial / np.linalg.norm(radial) / ref))
        out[name] = vals
    return dict(element=element, remedy=remedy, n=n, **out)


#: (element, remedy, n) of the interpolant diagnostic (:func:`interpolant_energy`)
INTERPOLANT_CASES = (("FNMC", "ansz-ams1", 8), ("FNMC", "ansz-ams1", 16), ("TN1Q", "ansz-ams1", 8),
                     ("SNQ", "ansz-ams1", 8), ("FNMC", "ansz-ams1-st05-kt", 8), ("TN1Q", "ansz-am0-s0-kt", 8))


def energy_split(kern, u) -> dict:
    """Strain energy [N mm-like units of the benchmark] of a state u (n,) split into the membrane part
    (thickness mean of xx, yy, xy), the bending part (their thickness difference) and the transverse
    shears (both parts), from the strain the energy integrates (assumed or compatible)."""
    from exudyn_ancf_tri.core.materials.voigt import voigt_strain
    dV, C = kern.dV, np.asarray(kern._law.tangent_voigt(np.zeros((3, 3))), float)
    if hasattr(kern, "assumed_strain"):
        Ev = kern.assumed_strain(u=u)
    else:
        F = kern.deformation_gradient(kern.mesh.q0 + u)
        Ev = voigt_strain(0.5 * (np.swapaxes(F, -1, -2) @ F - np.eye(3))).reshape(dV.shape + (6,))
    Qp = dV.shape[1] // 2
    W = dV[:, :Qp] + dV[:, Qp:]
    parts = {"membrane": ((Ev[:, :Qp] + Ev[:, Qp:]) / 2, [0, 1, 5]), "bending": ((Ev[:, :Qp] - Ev[:, Qp:]) / 2, [0, 1, 5])}

    def part(E, comps):
        Z = np.zeros_like(E)
        Z[..., comps] = E[..., comps]
        return float(0.5 * np.einsum("ep,epi,ij,epj->", W, Z, C, Z))
    out = {k: part(E, c) for k, (E, c) in parts.items()}
    out["shear"] = part((Ev[:, :Qp] + Ev[:, Qp:]) / 2, [3, 4]) + part((Ev[:, :Qp] - Ev[:, Qp:]) / 2, [3, 4])
    out["total"] = float(0.5 * np.einsum("eq,eqi,ij,eqj->", dV, Ev, C, Ev))
    return out


def interpolant_energy(element: str, remedy: str | None, n: int, fine: int = 32) -> dict:
    """Is there a good approximant of the converged pinched cylinder in the n x n space? The FNMC-AS
    solution on ``fine`` x ``fine`` interpolated at the n x n mesh's nodes (each nodal vector the fine
    node's at the same point: the meshes are nested; a centre node takes the fine position field),
    its energy split under the n x n kernels, beside the n x n solution's and the fine one's.
    Energies over the fine solution's total strain energy."""
    from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
    from exudyn_ancf_tri import solve_linear
    law = law_of("cylinder", "corrected")
    fmesh, ffixed, ff, _, ref = build("cylinder", "FNMC", fine)
    fk = make_kernels(fmesh, law, "ansz-ams1")
    uf = solve_linear(fk, ffixed, ff)
    mesh, fixed, f, probe, _ = build("cylinder", element, n)
    kern = make_kernels(mesh, law, remedy)
    uI = np.zeros(mesh.n_coordinates)
    for node in range(mesh.n_nodes):
        sl, X = mesh.node_coordinates(node), mesh.straight[node]
        names = NODE_VECTORS[mesh.node_kinds[node]]
        d = np.linalg.norm(fmesh.straight - X, axis=1)
        j = int(np.argmin(d))
        if d[j] < 1e-9 * np.ptp(fmesh.straight, axis=0).max():
            fnames = NODE_VECTORS[fmesh.node_kinds[j]]
            fs = fmesh.node_coordinates(j)
            for k, name in enumerate(names):
                i = fnames.index(name)
                uI[sl.start + 3 * k: sl.start + 3 * k + 3] = uf[fs.start + 3 * i: fs.start + 3 * i + 3]
        elif names == ("r",):
            e, p = fk.locate(X)[0]
            uI[sl] = fk.position_at(fmesh.q0 + uf, [e], [p])[0] - fk.position_at(fmesh.q0, [e], [p])[0]
        else:
            raise ValueError(f"node {node} of the {n}x{n} {element} mesh is no node of the fine mesh")
    uI[fixed] = 0.0
    uh = solve_linear(kern, fixed, f)
    total = energy_split(fk, uf)["total"]
    scale = lambda d: {k: v / total for k, v in d.items()}
    return dict(element=element, remedy=remedy, n=n, fine=fine, fine_split=scale(energy_split(fk, uf)),
                interpolant_split=scale(energy_split(kern, uI)), interpolant_load=float(probe(uI) / ref),
                solution_split=scale(energy_split(kern, uh)), solution_load=float(probe(uh) / ref),
                smoothed_shear=scale(smoothed_shear_energy(mesh, law, uI)))


def smoothed_shear_energy(mesh, law, u) -> dict:
    """Transverse-shear energy of u (n,) with the shear's element means (P0, the thickness mean) and
    with those means smoothed over edge-based (a third of each triangle beside an edge) and node-based
    (a third of each triangle at a corner) domains, as ES-FEM / NS-FEM would; local frames taken as one."""
    k = make_kernels(mesh, law, "ansz-am1-s0")
    Ev = k.assumed_strain(u=u)
    Qp = k.dV.shape[1] // 2
    g = ((Ev[:, :Qp] + Ev[:, Qp:]) / 2)[:, 0, 3:5]                          # (E, 2): constant per element
    A, G = k.dV.sum(axis=1), k.C[3, 3]
    out = {"P0": float(0.5 * G * np.sum(A * (g ** 2).sum(1)))}
    conn = mesh.connectivity[:, :3]
    domains = {"edge": {}, "node": {}}
    for e, tri in enumerate(conn):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            domains["edge"].setdefault(tuple(sorted((int(tri[a]), int(tri[b])))), []).append(e)
            domains["node"].setdefault(int(tri[a]), []).append(e)
    for name, dom in domains.items():
        energy = 0.0
        for els in dom.values():
            w = A[els] / 3
            gs = (w[:, None] * g[els]).sum(0) / w.sum()
            energy += 0.5 * G * w.sum() * (gs ** 2).sum()
        out[name] = float(energy)
    return out


def interpolant_table(rows) -> str:
    """Markdown: the interpolant's and the solution's energy split (over the fine solution's energy)."""
    lines = ["| element + remedy | mesh | load: interpolant / solution | membrane | bending | transverse shear | total "
             "| interpolant's shear: P0 / edge- / node-smoothed |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        a, b = r["interpolant_split"], r["solution_split"]
        sm = r.get("smoothed_shear", {})
        lines.append(f"| {r['element']} + {r['remedy']} | {r['n']}x{r['n']} | {r['interpolant_load']:.3f} / {r['solution_load']:.3f} | "
                     + " | ".join(f"{a[k]:.3f} / {b[k]:.3f}" for k in ("membrane", "bending", "shear", "total"))
                     + " | " + " / ".join(f"{sm[k]:.3f}" for k in ("P0", "edge", "node") if k in sm) + " |")
    if rows:
        fs = rows[0]["fine_split"]
        lines.append(f"| FNMC + ansz-ams1 (the fine solution) | {rows[0]['fine']}x{rows[0]['fine']} | 0.995 | "
                     + " | ".join(f"{fs[k]:.3f}" for k in ("membrane", "bending", "shear", "total")) + " | |")
    return "\n".join(lines)


def profile_table(profiles) -> str:
    """Markdown: the 8x8 profiles beside the reference profile (``profiles["reference"]``), and the
    RMS of their deviation from it at the stations away from the load (8 of the 9)."""
    ref = profiles["reference"]
    head = ("| element + remedy (8x8) | crown: y = " + " / ".join(f"{y:g}" for y in PROFILE_CROWN)
            + " | circumference: s = " + " / ".join(f"{x:.1f}" for x in PROFILE_CIRCUMFERENCE)
            + " | RMS deviation away from the load |")
    lines = [head, "|---|---|---|---|"]
    for p in profiles["cases"] + [ref]:
        dev = np.r_[np.subtract(p["crown"][1:], ref["crown"][1:]), np.subtract(p["circumference"], ref["circumference"])]
        name = f"{p['element']} + {p['remedy']}" + (f" ({p['n']}x{p['n']}: the reference)" if p is ref else "")
        lines.append(f"| {name} | " + " / ".join(f"{v:.3f}" for v in p["crown"]) + " | "
                     + " / ".join(f"{v:.3f}" for v in p["circumference"]) + f" | {np.sqrt(np.mean(dev ** 2)):.3f} |")
    return "\n".join(lines)


def run_case(p: dict) -> dict:
    if "check" in p:
        return run_check(p)
    if p.get("profile"):
        t0 = time.perf_counter()
        return dict(cylinder_profile(p["element"], p["remedy"], p["n"]), params=p, wall_s=time.perf_counter() - t0)
    if p.get("interpolant"):
        t0 = time.perf_counter()
        return dict(interpolant_energy(p["element"], p["remedy"], p["n"]), params=p, wall_s=time.perf_counter() - t0)
    from exudyn_ancf_tri import solve_linear
    mesh, fixed, f, probe, ref = build(p["benchmark"], p["element"], p["n"])
    law = law_of(p["benchmark"], p["law"])
    t0 = time.perf_counter()
    kern = make_kernels(mesh, law, p.get("remedy"))
    if p["benchmark"] == "roof":
        f = f + kern.body_force([0.0, 0.0, -1.0])
    t1 = time.perf_counter()
    K = kern.tangent_stiffness(mesh.q0)
    t2 = time.perf_counter()
    u = solve_linear(kern, fixed, f)
    t3 = time.perf_counter()
    free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
    residual = np.linalg.norm((K @ u - f)[free]) / np.linalg.norm(f[free])
    value = float(probe(u))
    return dict(params=p, value=value, reference=ref, ratio=value / ref, residual=float(residual),
                elements=mesh.n_elements, coordinates=mesh.n_coordinates, free=int(len(free)),
                setup_s=t1 - t0, tangent_s=t2 - t1, solve_s=t3 - t2,
                tangent_us_per_element=1e6 * (t2 - t1) / mesh.n_elements)


def cases_for(quick: bool, sizes, remedies=(None,)) -> dict:
    elements = ["FNMC"] if quick else ELEMENTS
    sizes = [4] if quick else sizes
    cases = {}
    for bench in BENCHMARKS:
        for law in BENCH_LAWS.get(bench, ["svk", "corrected"]):
            for e in elements:
                for n in sizes:
                    for rem in remedies:
                        if rem and ("kb" in rem or "kt" in rem) and e == "SNQ":
                            continue                 # kirchhoff_bending needs a linear director (refused)
                        if bench.startswith("twisted") and rem not in TWISTED_REMEDIES:
                            continue                 # nothing locks there: plain and the variants' remedy
                        key = f"{bench}-{law}-{e}-n{n}" + (f"-{rem}" if rem else "")
                        cases[key] = dict(benchmark=bench, law=law, element=e, n=n, remedy=rem)
    from exudyn_ancf_tri import VARIANTS
    for c in CHECKS:
        if quick and c == "pendulum1":
            continue                                 # 1 s of simulated time per element: full runs only
        for e in elements:
            for name in (e, e + "-AS") + tuple(e + x for x in ("-ST", "-RM") if e + x in VARIANTS):
                cases[f"check-{c}-{name}"] = dict(check=c, element=name)
            if c == "pendulum1" and e + "-ST" not in VARIANTS:           # the remedy without a variant
                cases[f"check-{c}-{e}-ansz-ams1-st"] = dict(check=c, element=e, strain="ansz-ams1-st")
                for rem in PENDULUM_CANDIDATES:
                    cases[f"check-{c}-{e}-{rem}"] = dict(check=c, element=e, strain=rem)
    if not quick:                                    # where the pinched cylinder's gap is (REPORT Sec. 13)
        for e, rem, n in [(e, rem, 8) for e, rem in PROFILE_CASES] + [PROFILE_REFERENCE]:
            cases[f"profile-cylinder-{e}-{rem}-n{n}"] = dict(profile=True, element=e, remedy=rem, n=n)
        for e, rem, n in INTERPOLANT_CASES:
            cases[f"interpolant-cylinder-{e}-{rem}-n{n}"] = dict(interpolant=True, element=e, remedy=rem, n=n)
    return cases


def table(rows) -> str:
    """Markdown table: benchmark, law, element (+ remedy), value / reference per mesh."""
    sizes = sorted({r["n"] for r in rows})
    head = "| benchmark | law | element | " + " | ".join(f"{n}x{n} ({8 * n * n} tri)" for n in sizes) + " | issue 4x4 / 8x8 |"
    lines = [head, "|" + "---|" * (len(sizes) + 4)]
    keys = dict.fromkeys((r["benchmark"], r["law"], r["element"], r["remedy"]) for r in rows)
    for b, law, e, rem in keys:
        vals = {r["n"]: r["ratio"] for r in rows if (r["benchmark"], r["law"], r["element"], r["remedy"]) == (b, law, e, rem)}
        issue = ISSUE_TABLE.get((b, law, e)) if not rem else None
        lines.append(f"| {b} | {law} | {e}{' + ' + rem if rem else ''} | "
                     + " | ".join(f"{vals[n]:.3f}" if n in vals else "" for n in sizes)
                     + f" | {' / '.join(map(str, issue)) if issue else ''} |")
    return "\n".join(lines)


#: line style per registered kind: the plain element and its variants' suffixes
PLOT_STYLE = {None: "o-", "AS": "s--", "ST": "^:", "RM": "D-."}


def registered_curves() -> list:
    """[(label, element, remedy, line style, colour)]: the plain elements and the registered variants
    (:data:`~exudyn_ancf_tri.core.elements.VARIANTS`: "FNMC-AS" is FNMC + its ``assumed_strain``)."""
    from exudyn_ancf_tri import VARIANTS
    colour = {e: f"C{i}" for i, e in enumerate(ELEMENTS)}
    curves = [(e, e, None, PLOT_STYLE[None], colour[e]) for e in ELEMENTS]
    for name, cls in VARIANTS.items():
        base, kind = name.rsplit("-", 1)
        if base in colour and cls.assumed_strain:
            curves.append((f"{name} ({cls.assumed_strain})", base, cls.assumed_strain, PLOT_STYLE.get(kind, "x-"), colour[base]))
    order = list(PLOT_STYLE.values())
    return sorted(curves, key=lambda c: (ELEMENTS.index(c[1]), order.index(c[3]) if c[3] in order else len(order)))


def plot(summary: dict, cases: dict | None) -> dict:
    """The displacement over the reference against mesh size, per benchmark, of the registered
    elements and variants (corrected law, the roof SVK), one legend beside the panels; from a
    summary alone (the cases are not needed): {file name: Figure}."""
    rows = summary["rows"]
    plt = pyplot()
    curves = registered_curves()
    fig, axs = plt.subplots(1, len(BENCHMARKS) + 1, figsize=(3.4 * len(BENCHMARKS) + 2.2, 4.4),
                            gridspec_kw=dict(width_ratios=[1] * len(BENCHMARKS) + [0.55]))
    for ax, bench in zip(axs, BENCHMARKS):
        laws = BENCH_LAWS.get(bench, ["svk", "corrected"])
        law = "corrected" if "corrected" in laws else laws[0]
        for label, element, remedy, style, colour in curves:
            rr = sorted((r for r in rows if (r["benchmark"], r["law"], r["element"], r["remedy"]) == (bench, law, element, remedy)),
                        key=lambda r: r["n"])
            if rr:
                ax.semilogx([r["elements"] for r in rr], [r["ratio"] for r in rr], style, color=colour, label=label, ms=4)
        ax.axhline(1.0, color="k", lw=0.8)
        sizes = sorted({r["elements"] for r in rows if r["benchmark"] == bench})
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.minorticks_off()
        ax.set(title=f"{bench} ({law}, ref. {BENCHMARKS[bench]['reference']:g})", xlabel="triangles (symmetric part)",
               ylim=(0, 1.15))
        ax.title.set_fontsize(9)
    axs[0].set(ylabel="displacement / reference")
    handles, labels = axs[1].get_legend_handles_labels()
    axs[-1].axis("off")
    axs[-1].legend(handles, labels, loc="center left", fontsize=8, frameon=False)
    return {"obstacle_course.png": captioned(
        fig, "linear K(q0) u = f on the symmetric part; n x n symmetric macro-elements (8 n^2 triangles); "
             "roof 0.3024, pinched cylinder 1.8248e-5, hemisphere 0.094, twisted beam 5.424e-3 / 1.754e-3; "
             "the registered elements and variants only (the candidates: REPORT Sec. 13's tables)")}


def main(argv=None):
    ap = _study.parser("obstacle_course", __doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[4, 8], help="macro-elements per side")
    ap.add_argument("--remedies", nargs="*", default=[], help="remedy names of exudyn_ancf_tri.kernels.assumed "
                    "(REMEDIES) or validation/assumed_candidates.py (CANDIDATES)")
    ap.add_argument("--replot", action="store_true", help="redraw the figure from the results folder's summary.json "
                    "(no case is run)")
    args = ap.parse_args(argv)
    out = results_dir(args)
    if args.replot:
        summary = read_json(out / "summary.json")
        save_figures(plot(summary, None), out)
        return summary
    cases = cases_for(args.quick, args.sizes, [None] + list(args.remedies))
    cost = {k: p["n"] ** 2 if "n" in p else 100 for k, p in cases.items()}
    res = run_cases(args, cases, run_case, CaseStore(out), cost)
    checks = [c for c in res.values() if "check" in c["params"]]
    profiles = [c for c in res.values() if c["params"].get("profile")]
    interpolants = [c for c in res.values() if c["params"].get("interpolant")]
    res = {k: c for k, c in res.items()
           if "check" not in c["params"] and not c["params"].get("profile") and not c["params"].get("interpolant")}
    ref = [p for p in profiles if (p["element"], p["remedy"], p["n"]) == PROFILE_REFERENCE]
    profiles = dict(cases=[p for p in profiles if p["n"] == 8], reference=ref[0]) if ref else None
    rows = [dict(benchmark=c["params"]["benchmark"], law=c["params"]["law"], element=c["params"]["element"],
                 remedy=c["params"].get("remedy"), n=c["params"]["n"], elements=c["elements"], ratio=c["ratio"],
                 value=c["value"], reference=c["reference"], residual=c["residual"],
                 tangent_us_per_element=c["tangent_us_per_element"], solve_s=c["solve_s"]) for c in res.values()]
    summary = dict(study="obstacle_course", quick=args.quick, rows=rows, table=table(rows),
                   checks=checks, check_table=check_table(checks),
                   candidate_pendulum_table=candidate_pendulum_table(checks),
                   cylinder_profiles=profiles, profile_table=profile_table(profiles) if profiles else "",
                   interpolants=interpolants, interpolant_table=interpolant_table(interpolants),
                   bending_fnmc={rem or "plain": pure_bending("FNMC", rem)["energy_ratio"] for rem in [None] + list(args.remedies)},
                   cost_us_per_element=kernel_costs(args.remedies, 4 if args.quick else 8),
                   zero_modes_fnmc=zero_modes("FNMC", args.remedies),
                   figures={"obstacle_course": "obstacle_course.png"},
                   setup=dict(benchmarks=BENCHMARKS, solver="statics.solve_linear (K(q0) u = f, MMD-ordered LU)"))
    write_json(out / "summary.json", summary, indent=1)
    save_figures(plot(summary, res), out)
    print(summary["table"])
    return summary


if __name__ == "__main__":
    main()
