"""An L-section cantilever made of two plate meshes welded along the fold: static sag and
Exudyn eigenfrequencies against thin-walled beam theory.

Geometry (mid-surfaces): flange A horizontal, 0 <= x <= L, 0 <= y <= b_A, z = 0; flange B
vertical, 0 <= x <= L, y = 0, 0 <= z <= b_B; wall thickness h; the fold is the line y = z = 0.
Each flange is its own mesh (``plate(...)``; B's points turned into the plane y = 0) and its
own PlateBody; the fold nodes are joined by ``add_weld`` (position and one deformation
gradient per node pair: a rigid 90-degree fold). Both flanges are clamped at x = 0
(``add_clamp`` to ground: every coordinate of the end nodes). Load: gravity -z (default), or
``--load tip``: a shear force F (-z) spread uniformly over flange B's free end edge
(``loads.add_line_load``).

Hand estimate (thin-walled Euler-Bernoulli beam, midline dimensions, linear):
- the section's area A = h (b_A + b_B) and its centroidal second moments
  J = [[J_yy, J_yz], [J_yz, J_zz]] (J_yy = int (y - y_c)^2 dA, J_yz = int (y - y_c)(z - z_c) dA,
  flange thickness terms b h^3 / 12 kept, the double-counted corner square h^2/4 ignored);
  unsymmetric bending: E J u'''' = q for the displacement u = (v, w) of the shear centre,
  which for an L-section is the fold line (the corner);
- static: the fold line's tip displacement u(L) = L^4/(8E) J^-1 q for gravity
  (q = rho g A per length) and L^3/(3E) J^-1 F for the tip force; both loads leave the
  shear-centre displacements uncoupled from the twist (the tip force acts in the plane of
  flange B, through the corner: no torque at all); gravity, acting at the centroid, twists the
  section by the torque m = -rho g A y_c per length about the corner: the tip twist from the
  torsion equation below (closed form, ``vlasov_tip_twist``);
- f_bending = 1.8751^2/(2 pi) sqrt(E I_min / (rho A L^4)), I_min the smaller principal
  moment of J. For equal legs the mode moves along the symmetry axis, through both the
  centroid and the shear centre, so it is exactly uncoupled from torsion; for unequal legs
  it is coupled and the estimate is approximate;
- torsion about the corner: E Gamma theta_xxxx - G J_t theta_xx + rho I_S theta_tt = m,
  J_t = (b_A + b_B) h^3 / 3 (St. Venant), I_S the polar moment about the corner, and
  E Gamma = D (b_A^3 + b_B^3) / 3 (D = E h^3 / (12 (1 - nu^2))): each flange turning rigidly
  about the fold, w = s theta(x), bends along x (an L-section's own sectorial warping is
  negligible: its walls meet in one line). The clamp holds theta and theta_x (the flanges'
  w and w_x); that boundary layer, sqrt(E Gamma / G J_t) long (5 cm here), raises f_t1 by
  5 % over St. Venant's (2n - 1)/(4L) sqrt(G J_t / (rho I_S)) (also reported). The thin-wall
  J_t leaves out the free-edge correction, about -0.63 h/b per flange (-3 % in J_t, -1.6 % in f).
What the hand estimate leaves out and the shell keeps: transverse shear (O(E I/(G A L^2)),
under 1 % here), the clamp's local restraint of the flanges (Poisson, shear lag) and the
coupling of the higher bending mode with torsion.

    python models/folded_plate.py [--nm 20 --ny 1] [--load tip] [--out fold.json --plot fold.png]
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu
import numpy as np

from exudyn_ancf_tri import (Mesh, SaintVenantKirchhoff, add_clamp, add_plate, add_weld, default_settings,
                             plate, solve_static)
from exudyn_ancf_tri.results.files import atomic_path, write_json
from models import common

C1 = 1.87510407            # first root of cos(x) cosh(x) = -1 (cantilever)


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--element", default="FNMC", help="FNMC, TN1, TN1Q, TN2 or RECT (TNL/SNQ director "
                    "nodes cannot carry a 90-degree weld: add_weld refuses them)")
    ap.add_argument("--length", type=float, default=1.0, help="L [m]")
    ap.add_argument("--width", type=float, default=0.1, help="flange A's width b_A (horizontal) [m]")
    ap.add_argument("--width-b", type=float, default=None, help="flange B's width b_B (vertical) [m] "
                    "(default: b_A; equal legs keep the bending mode uncoupled from torsion)")
    ap.add_argument("--thickness", type=float, default=0.005, help="wall thickness h [m]")
    ap.add_argument("--nm", type=int, default=20, help="macro-elements along the length")
    ap.add_argument("--ny", type=int, default=1, help="macro-elements across each flange")
    ap.add_argument("--pattern", default="symmetric", choices=["symmetric", "asymmetric"])
    ap.add_argument("--youngs-modulus", type=float, default=70e9, help="E [Pa] (aluminium)")
    ap.add_argument("--poisson", type=float, default=0.3, help="nu [-]")
    ap.add_argument("--density", type=float, default=2700.0, help="rho [kg/m^3]")
    ap.add_argument("--load", default="gravity", choices=["gravity", "tip"],
                    help="static load: gravity -z, or a tip shear force on flange B's end edge")
    ap.add_argument("--tip-force", type=float, default=100.0, help="tip force F (acting -z) [N] (--load tip)")
    ap.add_argument("--modes", type=int, default=12, help="eigenfrequencies reported")
    ap.add_argument("--no-eigen", action="store_true", help="skip the eigenvalue analysis")
    ap.add_argument("--out", default=None, help="results JSON file")
    ap.add_argument("--plot", default=None, help="figure PNG file")
    return ap


def _width_b(args) -> float:
    return args.width if args.width_b is None else args.width_b


# ------------------------------------------------------------------ hand estimate
def beam_theory(args) -> dict:
    """Thin-walled beam estimate (see the module docstring); lengths [m], forces [N]."""
    bA, bB, h, L = args.width, _width_b(args), args.thickness, args.length
    E, nu, rho, g = args.youngs_modulus, args.poisson, args.density, 9.81
    A = h * (bA + bB)
    yc, zc = h * bA**2 / 2 / A, h * bB**2 / 2 / A
    Iyy0 = h * bA**3 / 3 + bB * h**3 / 12          # int y^2 dA about the corner
    Izz0 = h * bB**3 / 3 + bA * h**3 / 12          # int z^2 dA
    J = np.array([[Iyy0 - A * yc**2, -A * yc * zc], [-A * yc * zc, Izz0 - A * zc**2]])
    Ip, Pv = np.linalg.eigh(J)                     # principal moments, ascending; directions in columns
    G = E / (2 * (1 + nu))
    Jt = (bA + bB) * h**3 / 3
    IS = Iyy0 + Izz0                               # polar moment about the corner (shear centre)
    # each flange turning rigidly about the fold, w = s theta(x), bends along x: E Gamma = D b^3 / 3
    EGamma = E * h**3 / (12 * (1 - nu**2)) * (bA**3 + bB**3) / 3
    if args.load == "gravity":
        q = np.array([0.0, -rho * g * A])          # per length, (y, z), acting at the centroid
        tip = L**4 / (8 * E) * np.linalg.solve(J, q)
        resultant = q * L
        twist = vlasov_tip_twist(yc * q[1] - zc * q[0], G * Jt, EGamma, L)   # torque about the corner
    else:
        F = np.array([0.0, -args.tip_force])
        tip = L**3 / (3 * E) * np.linalg.solve(J, F)
        resultant = F
        twist = 0.0                                # F acts in flange B's plane, through the corner
    f_sv = [(2 * n - 1) / (4 * L) * np.sqrt(G * Jt / (rho * IS)) for n in (1, 2, 3)]
    f_t = vlasov_torsion_frequencies(G * Jt, EGamma, rho * IS, L, 3)
    f_b = [C1**2 / (2 * np.pi) * np.sqrt(E * I / (rho * A * L**4)) for I in Ip]
    return dict(area_m2=A, centroid_yz_m=[yc, zc], J_m4=J.tolist(), principal_moments_m4=Ip.tolist(),
                bending_direction_yz=Pv[:, 0].tolist(), torsion_constant_m4=Jt, polar_moment_corner_m4=IS,
                load=args.load, load_resultant_yz_N=resultant.tolist(), tip_displacement_yz_m=tip.tolist(),
                tip_twist_rad=twist,
                warping_stiffness_Nm4=EGamma, f_bending_hz=f_b, f_torsion_hz=f_t, f_torsion_st_venant_hz=f_sv,
                assumes="thin-walled Euler-Bernoulli bending + torsion with the flanges' bending stiffness "
                        "(E Gamma = D (b_A^3 + b_B^3)/3, both clamped at x = 0), midline dimensions, linear; "
                        "shear-centre displacements uncoupled from twist; f_bending[0] exact in beam theory "
                        "only for equal legs")


def vlasov_tip_twist(m: float, GJ: float, EGamma: float, L: float) -> float:
    """Free-end twist [rad] of a cantilever under a uniform torque m [N m/m] (closed form):
    GJ theta_xx - E Gamma theta_xxxx = -m, theta = theta_x = 0 at x = 0 (clamped, warping held),
    theta_xx = 0 and GJ theta_x - E Gamma theta_xxx = 0 at x = L. With k^2 = GJ / E Gamma:
    theta(L) = m L^2/(2 GJ) + m/(GJ k^2) (1 - sech kL) - m L tanh(kL)/(GJ k)."""
    k = np.sqrt(GJ / EGamma)
    sech = 2 * np.exp(-k * L) / (1 + np.exp(-2 * k * L))
    return float(m * L**2 / (2 * GJ) + m / (GJ * k**2) * (1 - sech) - m * L * np.tanh(k * L) / (GJ * k))


def vlasov_torsion_frequencies(GJ: float, EGamma: float, rhoI: float, L: float, n: int = 3) -> list[float]:
    """Lowest ``n`` torsional frequencies [Hz] of a cantilever with St. Venant (GJ [N m^2]) and
    warping (E Gamma [N m^4]) stiffness, polar inertia rhoI [kg m]: E Gamma theta_xxxx - GJ theta_xx
    + rhoI theta_tt = 0; theta = theta_x = 0 at x = 0 (clamped, warping held), theta_xx = 0 and
    GJ theta_x - E Gamma theta_xxx = 0 at x = L (free). Roots of the 4 x 4 determinant."""
    from scipy.optimize import brentq

    def det(w):
        disc = np.sqrt(GJ**2 + 4 * EGamma * rhoI * w**2)
        a, b = np.sqrt((GJ + disc) / (2 * EGamma)), np.sqrt((disc - GJ) / (2 * EGamma))
        sech, th = 2 * np.exp(-a * L) / (1 + np.exp(-2 * a * L)), np.tanh(a * L)
        c, s = np.cos(b * L), np.sin(b * L)
        # theta = A1 cosh(ax) + A2 sinh(ax) + A3 cos(bx) + A4 sin(bx); hyperbolic columns scaled by 1/cosh(aL)
        M = np.array([[sech, 0, 1, 0],
                      [0, a * sech, 0, b],
                      [a**2, a**2 * th, -b**2 * c, -b**2 * s],
                      [a * (GJ - EGamma * a**2) * th, a * (GJ - EGamma * a**2),
                       -b * (GJ + EGamma * b**2) * s, b * (GJ + EGamma * b**2) * c]])
        M /= np.abs(M).max(axis=1, keepdims=True)
        return np.linalg.det(M)

    w_sv = np.pi / (2 * L) * np.sqrt(GJ / rhoI)            # St. Venant's first root: the scale
    grid = np.linspace(0.05, 2 * n + 2, 400 * (n + 1)) * w_sv
    d = np.array([det(w) for w in grid])
    roots = [brentq(det, grid[i], grid[i + 1]) for i in np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))]
    return [w / (2 * np.pi) for w in roots[:n]]


# ------------------------------------------------------------------ model
def flange_meshes(args) -> tuple[Mesh, Mesh]:
    """Flange A in z = 0 (0 <= y <= b_A); flange B in y = 0 (0 <= z <= b_B), faceted (its points
    given in 3D), so that both share the fold nodes' reference positions for the weld."""
    mA = plate(args.element, args.length, args.width, args.thickness, nm=args.nm, ny=args.ny, pattern=args.pattern)
    flat = plate(args.element, args.length, _width_b(args), args.thickness, nm=args.nm, ny=args.ny,
                 pattern=args.pattern)
    corners = flat.connectivity[:, :flat.element.n_corners()]
    used = np.unique(corners)
    pts = flat.straight[used]
    # (x, s) -> (x, 0, s): the fold y = 0 of A is s = 0 of B. The normal e_x x e_z = -e_y.
    pts3 = np.c_[pts[:, 0], np.zeros(len(pts)), pts[:, 1]]
    remap = -np.ones(flat.n_nodes, int)
    remap[used] = np.arange(len(used))
    mB = Mesh.from_arrays(pts3, remap[corners], args.element, args.thickness)
    return mA, mB


@dataclass
class FoldRun(common.Run):
    flanges: tuple = field(default_factory=tuple)     # (PlateBody A, PlateBody B)


def build(args, mbs=None, load: bool = True, weld: str = "weld") -> FoldRun:
    """The assembled system. ``load``: add the static load (gravity or the tip force);
    ``weld``: "weld" (the model), or "hinge" (the fold free to open: only for checks)."""
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    law = SaintVenantKirchhoff(args.youngs_modulus, args.poisson, args.density)
    mA, mB = flange_meshes(args)
    grav = common.GRAVITY if (load and args.load == "gravity") else (0.0, 0.0, 0.0)
    A = add_plate(mbs, mA, law, gravity=grav)
    B = add_plate(mbs, mB, law, gravity=grav, color=(0.9, 0.5, 0.2, 1.0))
    # the fold nodes but the clamped one at x = 0 (both flanges' copies are held there)
    fold = np.flatnonzero(np.isclose(mA.straight[:, 1], 0.0) & ~np.isclose(mA.straight[:, 0], 0.0))
    if weld == "weld":
        connectors = add_weld(A, fold, B)
    elif weld == "hinge":
        from exudyn_ancf_tri import add_hinge
        connectors = add_hinge(A, fold, B, axis=[1, 0, 0])
    else:
        raise ValueError(f"weld must be 'weld' or 'hinge', got {weld!r}")
    # clamp x = 0: every end node of both flanges to ground
    add_clamp(A, np.flatnonzero(np.isclose(mA.straight[:, 0], 0.0)))
    add_clamp(B, np.flatnonzero(np.isclose(mB.straight[:, 0], 0.0)))
    bB = _width_b(args)
    if load and args.load == "tip":
        from exudyn_ancf_tri import add_line_load
        add_line_load(B, [[args.length, 0.0, 0.0], [args.length, 0.0, bB]], [0.0, 0.0, -args.tip_force / bB])
    mbs.Assemble()
    meta = dict(model="folded_plate", element=mA.element.name,
                mesh=f"L-section, 2 welded flanges of {args.nm} x {args.ny} "
                     f"{'elements' if mA.element.cell == 'quad' else args.pattern + ' macro-elements'}, "
                     f"{mA.n_elements + mB.n_elements} elements",
                elements=mA.n_elements + mB.n_elements, coordinates=mA.n_coordinates + mB.n_coordinates,
                fold=weld, fold_nodes=len(fold), connectors=len(connectors),
                clamp="x = 0, every coordinate of both flanges' end nodes (add_clamp to ground)",
                solver="SolveStatic (Newton, analytic tangent); ComputeODE2Eigenvalues dense, constraints "
                       "projected by Exudyn's SVD null space",
                step="static", length=args.length, width_a=args.width, width_b=bB, thickness=args.thickness,
                mass_kg=A.mass_properties()["mass"] + B.mass_properties()["mass"], beam=beam_theory(args))
    return FoldRun(mbs, {}, meta, flanges=(A, B))


def fold_line(run: FoldRun, q=None) -> tuple[np.ndarray, np.ndarray]:
    """(x (K,), displacement (K, 3)) of flange A's fold nodes y = z = 0, sorted by x.
    ``q``: flange A's mesh coordinates (default: its current state)."""
    A = run.flanges[0]
    mesh = A.mesh
    q = A.coordinates() if q is None else q
    k = np.flatnonzero(np.isclose(mesh.straight[:, 1], 0.0))
    k = k[np.argsort(mesh.straight[k, 0])]
    pos = mesh.position_indices[k]
    return mesh.straight[k, 0], q[pos] - mesh.q0[pos]


def static_solution(args, weld: str = "weld") -> dict:
    """Static equilibrium under the load; the fold line's tip displacement against the estimate."""
    run = build(args, weld=weld)
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 1
    t0 = time.perf_counter()
    ok = solve_static(run.mbs, s)
    wall = time.perf_counter() - t0
    x, u = fold_line(run)
    beam = run.meta["beam"]
    hand = np.asarray(beam["tip_displacement_yz_m"])
    tip = u[-1, 1:]
    section = tip_section_motion(run, [b.coordinates() - b.mesh.q0 for b in run.flanges])
    twist = dict(tip_twist_rad=section["twist"], tip_distortion_m=section["distortion"])
    if beam["tip_twist_rad"]:
        twist["twist_ratio"] = section["twist"] / beam["tip_twist_rad"]
    return dict(converged=bool(ok), wall_time_s=wall, x=x, fold_displacement=u, tip_displacement_yz_m=tip, **twist,
                ratio_along_hand=float(tip @ hand / (hand @ hand)),          # projection on the estimate
                off_hand_direction=float(np.linalg.norm(tip - (tip @ hand / (hand @ hand)) * hand)
                                         / np.linalg.norm(hand)),
                run=run)


def tip_section_motion(run: FoldRun, displacements) -> dict:
    """The free end's cross-section motion from both flanges' end nodes x = L: a least-squares
    rigid in-plane motion u_y = v_y - theta z, u_z = v_z + theta y (translation (v_y, v_z) [m] of
    the corner, twist theta [rad] about +x), the largest axial displacement and the largest
    residual of the fit (section distortion) [m]. ``displacements``: one mesh displacement
    vector (n,) per flange."""
    L = run.meta["length"]
    U, P = [], []
    for body, u in zip(run.flanges, displacements):
        mesh = body.mesh
        k = np.flatnonzero(np.isclose(mesh.straight[:, 0], L))
        U.append(u[mesh.position_indices[k]])
        P.append(mesh.q0[mesh.position_indices[k]])
    U, P = np.vstack(U), np.vstack(P)
    n = len(P)
    M = np.zeros((2 * n, 3))
    M[0::2, 0], M[1::2, 1] = 1.0, 1.0
    M[0::2, 2], M[1::2, 2] = -P[:, 2], P[:, 1]
    rhs = np.empty(2 * n)
    rhs[0::2], rhs[1::2] = U[:, 1], U[:, 2]
    c, *_ = np.linalg.lstsq(M, rhs, rcond=None)
    return dict(translation_yz=c[:2], twist=float(c[2]), axial=float(np.abs(U[:, 0]).max()),
                distortion=float(np.abs(rhs - M @ c).max()))


def classify_modes(run: FoldRun, vectors: np.ndarray) -> list[dict]:
    """Each mode (columns of ``vectors``, Exudyn's ODE2 coordinates) by the free end's section
    motion (:func:`tip_section_motion`): kind 'bending' (translation largest), 'torsion'
    (twist times the larger flange width largest), 'axial' or 'local' (distortion largest)."""
    scale = max(run.meta["width_a"], run.meta["width_b"])
    ltg = [np.asarray(run.mbs.systemData.GetObjectLTGODE2(b.object_number), int) for b in run.flanges]
    out = []
    for j in range(vectors.shape[1]):
        us = []
        for body, rows in zip(run.flanges, ltg):
            u = np.zeros(body.mesh.n_coordinates)
            u[body.active] = vectors[rows, j]
            us.append(u)
        m = tip_section_motion(run, us)
        v = m["translation_yz"]
        parts = dict(translation=float(np.linalg.norm(v)), twist=abs(m["twist"]) * scale, axial=m["axial"],
                     distortion=m["distortion"])
        kind = max(parts, key=parts.get)
        kind = {"translation": "bending", "twist": "torsion", "distortion": "local"}.get(kind, kind)
        out.append(dict(kind=kind, direction_yz=(v / (np.linalg.norm(v) or 1.0)).tolist(), **parts))
    return out


def eigen_analysis(args, n: int | None = None, weld: str = "weld") -> dict:
    """Lowest ``n`` eigenfrequencies [Hz] of the unloaded clamped section (Exudyn's
    ComputeODE2Eigenvalues, dense, the welds projected out by its null-space method), the
    kind of each mode, and the first torsion and bending modes against the estimate."""
    n = args.modes if n is None else n
    run = build(args, load=False, weld=weld)
    t0 = time.perf_counter()
    ev, vec = run.mbs.ComputeODE2Eigenvalues(default_settings(1.0, 1.0), useSparseSolver=False)
    wall = time.perf_counter() - t0
    ev, vec = np.asarray(ev), np.asarray(vec)
    keep = np.flatnonzero(ev > 1e-9 * ev.max())       # (none expected: the clamp removes rigid motion)
    freqs = np.sqrt(ev[keep]) / (2 * np.pi)
    kinds = classify_modes(run, vec[:, keep[:max(n, 60)]])
    beam = run.meta["beam"]
    first = {}
    for f, k in zip(freqs, kinds):
        first.setdefault(k["kind"], (float(f), k))
    res = dict(wall_time_s=wall, frequencies_hz=freqs[:n].tolist(), kinds=[k["kind"] for k in kinds[:n]],
               zero_modes=int(len(ev) - len(keep)))
    if "torsion" in first:
        res["f_torsion1_hz"] = first["torsion"][0]
        res["f_torsion1_ratio"] = first["torsion"][0] / beam["f_torsion_hz"][0]
    if "bending" in first:
        f, k = first["bending"]
        res["f_bending1_hz"] = f
        res["f_bending1_ratio"] = f / beam["f_bending_hz"][0]
        res["f_bending1_direction_yz"] = k["direction_yz"]
        res["f_bending1_direction_cos"] = float(abs(np.dot(k["direction_yz"], beam["bending_direction_yz"])))
        res["f_bending1_mode_number"] = int(np.flatnonzero(freqs == f)[0]) + 1
    return res


def plot(results: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m, st = results["meta"], results["static"]
    beam = m["beam"]
    fig, ax = plt.subplots(1, 2, figsize=(12, 4))
    fig.subplots_adjust(bottom=0.2)
    x, u = np.asarray(st["x"]), np.asarray(st["fold_displacement"])
    L, E = m["length"], m["youngs_modulus"]
    J = np.asarray(beam["J_m4"])
    xi = np.linspace(0, L, 100)
    R = np.asarray(beam["load_resultant_yz_N"])
    if beam["load"] == "gravity":       # uniform load: u(x) = q x^2 (6L^2 - 4Lx + x^2) / (24 E J)
        shape = xi**2 * (6 * L**2 - 4 * L * xi + xi**2) / (24 * E) / L
    else:                               # tip force: u(x) = F x^2 (3L - x) / (6 E J)
        shape = xi**2 * (3 * L - xi) / (6 * E)
    ub = np.outer(shape, np.linalg.solve(J, R))
    for c, lab in ((1, "y"), (2, "z")):
        ax[0].plot(x, u[:, c], "o", ms=4, label=f"shell, fold line u_{lab}")
        ax[0].plot(xi, ub[:, c - 1], "-", lw=1, label=f"beam theory u_{lab}")
    ax[0].set(xlabel="x [m]", ylabel="displacement of the fold line [m]", title=f"static, {beam['load']}")
    ax[0].legend(fontsize=8)
    if "eigen" in results:
        ei_ = results["eigen"]
        f = np.asarray(ei_["frequencies_hz"])
        colors = {"torsion": "C0", "bending": "C3", "axial": "C2", "local": "C7"}
        for i, (fi, k) in enumerate(zip(f, ei_["kinds"])):
            ax[1].plot(i + 1, fi, "o", color=colors.get(k, "k"), label=k)
        for ft in beam["f_torsion_hz"]:
            ax[1].axhline(ft, color="C0", ls=":", lw=0.8)
        ax[1].axhline(beam["f_bending_hz"][0], color="C3", ls="--", lw=0.8)
        h, lab = ax[1].get_legend_handles_labels()
        uniq = dict(zip(lab, h))
        ax[1].legend(uniq.values(), uniq.keys(), fontsize=8)
        ax[1].set(xlabel="mode", ylabel="f [Hz]", yscale="log",
                  title="eigenfrequencies (dotted: torsion, dashed: bending, beam theory)")
    fig.text(0.01, 0.01, f"{m['element']} {m['mesh']}; {m['coordinates']} coordinates", fontsize=7)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def main(argv=None) -> dict:
    args = parser().parse_args(argv)
    t0 = time.perf_counter()
    st = static_solution(args)
    run = st.pop("run")
    meta = dict(run.meta, youngs_modulus=args.youngs_modulus, status="completed" if st["converged"] else
                "failed: SolveStatic did not converge")
    results = dict(static=st, meta=meta)
    if not args.no_eigen:
        results["eigen"] = eigen_analysis(args)
    meta["wall_time_s"] = time.perf_counter() - t0
    meta["ratios"] = dict(tip_displacement=st["ratio_along_hand"], tip_twist=st.get("twist_ratio"),
                          f_bending1=results.get("eigen", {}).get("f_bending1_ratio"),
                          f_torsion1=results.get("eigen", {}).get("f_torsion1_ratio"))
    if args.out:
        write_json(args.out, results)
    if args.plot:
        plot(results, args.plot)
    beam, e = meta["beam"], results.get("eigen", {})
    fb = f"{e['f_bending1_hz']:.2f} Hz (mode {e['f_bending1_mode_number']}, /beam {e['f_bending1_ratio']:.4f})" \
        if "f_bending1_hz" in e else "-"
    ft = f"{e['f_torsion1_hz']:.3f} Hz (/beam {e['f_torsion1_ratio']:.4f})" if "f_torsion1_hz" in e else "-"
    tw = f", twist {st['tip_twist_rad']:.3e} rad (/beam {st['twist_ratio']:.4f})" if "twist_ratio" in st else ""
    print(f"{meta['element']} {meta['mesh']}: tip {beam['load']} deflection (y, z) "
          f"{np.round(st['tip_displacement_yz_m'], 9).tolist()} m, /beam {st['ratio_along_hand']:.4f}{tw}; "
          f"f_bending1 {fb}; f_torsion1 {ft}; {meta['status']}, {meta['wall_time_s']:.1f} s")
    return results


if __name__ == "__main__":
    common.run_script(main)
