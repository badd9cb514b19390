"""The assumed-strain candidates of the shell obstacle course (validation/obstacle_course.py, REPORT
Sec. 13) that the product does not carry: study code, strategies on top of the product's
(:mod:`exudyn_ancf_tri.kernels.assumed`), and the registry :data:`CANDIDATES` of every remedy name
the study ran besides the product's :data:`~exudyn_ancf_tri.kernels.assumed.REMEDIES`.

* :class:`KirchhoffBending` ("kb", rejected; FNMC / TN1Q only): the bending strain from the
  mid-surface curvature, E*_ab = E_ab - z (d_b g_a + d_a g_b) / 2 with the shear g fitted by P2;
  non-conforming (misses the exact pure-bending state, diverges on refinement); ``deviatoric``
  ("kbd"): only the zero-mean part of that correction.
* :class:`DKTBending` ("kt", FNMC / TN1Q): the same correction with g~ the P2 interpolant of the
  shear tied at the corners and (tangentially) at the edge midpoints, as covariant components on
  the straight triangle; g~ is continuous between elements, so the corrected rotation is
  conforming: pure bending stays exact, and in a flat plate the curvature is DKT's of the cubic
  mid-surface. ``shear_fraction`` s ("ktt"): the transverse shear from g~ too, beside the fraction
  s of the P1 shear (no gain).
* :class:`ShearTying` ("mitc", rejected): MITC3-like tied transverse shear; spurious modes like
  P0, with ``compatible`` = 0.1 of the compatible shear ("mitc1") stable but soft; no strain output.
* :class:`StabilizedShear` ("sst"): a P1 shear projection stabilized towards P0 with
  beta = t^2 / (t^2 + alpha h^2).
* the product's fields at rejected parameters: P0 projections ("am0", "s0": spurious modes), the
  Regge membrane of degree 2 ("rm2": stable on FNMC / TN1Q, but the -AS numbers), and the partial
  remedies "ansz", "am1", "ams1", "ansz-am1".

    kern = candidate_kernels(mesh, law, "ansz-ams1-kt")       # or any product remedy name
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.kernels.assumed import (MEMBRANE, REMEDIES, SHEAR, AssumedStrainKernels, Projection, ReggeMembrane,
                                             Remedy, Strategy, ThicknessTying)
from exudyn_ancf_tri.kernels.assumed.fields import (layer_bending, mid_surface_T, monomials, point_T,
                                                    straight_frame)

XX, YY, ZZ, YZ, XZ, XY = range(6)
#: degree of the per-element fit of the transverse shear whose gradient corrects the bending strain
KB_DEGREE = 2
EDGES = ((1, 2), (2, 0), (0, 1))


def _linear_director(kern) -> None:
    if "full" not in kern.element.node_kinds:
        raise ValueError(f"kirchhoff_bending is set up for the elements with a linear director field "
                         f"(FNMC, TN1Q); {kern.element.name} has a quadratic one (with P1 shear it gets "
                         "spurious zero modes)")


def _thickness_coordinate(kern, pts) -> np.ndarray:
    """z (E, Q) = chi / |d chi / dx| at the rule's points."""
    return pts[:, -1][None] / np.linalg.norm(kern.D[:, 3], axis=-1)[:, None]


@dataclass(frozen=True)
class KirchhoffBending(Strategy):
    """Cross terms E*_v += X E_s: the bending strain from the mid-surface curvature, E*_ab = E_ab -
    z (d_b g_a + d_a g_b) / 2, transverse shear g_a = 2 E_az, thickness mean fitted by a P2 field per
    element (L2), differentiated along the local in-plane axes; z = chi / |d chi / dx| (r,a . r_z,b =
    d_b g_a - r,ab . r_z turns the director's gradient into the mid-surface's second derivative)."""

    deviatoric: bool = False

    def build(self, kern, fmap) -> None:
        _linear_director(kern)
        pts, Qp, nK = fmap.pts, fmap.Qp, fmap.nK
        nE, nQ, deg = kern.nE, fmap.nQ, KB_DEGREE
        Phi = monomials(pts[:Qp], deg)                                         # (Qp, m)
        xi, eta = pts[:Qp, 0], pts[:Qp, 1]
        expo = [(i, j) for i in range(deg + 1) for j in range(deg + 1 - i)]
        dPhi = np.stack([np.stack([i * xi**max(i - 1, 0) * eta**j for i, j in expo], axis=1),
                         np.stack([j * xi**i * eta**max(j - 1, 0) for i, j in expo], axis=1)])   # (2, Qp, 6)
        W = fmap.weights()
        A = np.einsum("pm,ep,pn->emn", Phi, W, Phi)
        coef = np.linalg.solve(A, np.einsum("pm,ep->emp", Phi, W))            # (E, 6, Qp)
        gx = np.einsum("dpm,edj->epmj", dPhi, kern.D[:, :2])                  # (E, Qp, 6, 3) d/dx (straight)
        gx = np.concatenate([gx, gx], axis=1)                                  # both layers (E, Q, 6, 3)
        gX = np.einsum("eqij,eqjk,eqmk->eqmi", kern.F0.swapaxes(-1, -2), np.linalg.inv(kern.J0).swapaxes(-1, -2), gx)
        grad = np.einsum("eqmb,emp->eqbp", gX[..., :2], coef)                 # (E, Q, 2, Qp) of the in-plane field
        z = _thickness_coordinate(kern, pts)
        if self.deviatoric:
            # only the part of the curvature correction with zero mean (weights z^2 dV): a constant
            # moment does no work on it, so the constant curvature stays the director's (patch test)
            w = z**2 * kern.dV
            grad = grad - np.einsum("eq,eqbp->ebp", w, grad)[:, None] / w.sum(axis=1)[:, None, None, None]
        Xd = np.zeros((nE, nQ, 2, nK))
        Xd[..., :Qp] = grad / 2                                               # thickness mean of g over +-c
        Xd[..., Qp:2 * Qp] = grad / 2
        Xd *= -z[:, :, None, None]
        fmap.cross.extend([(XX, XZ, Xd[:, :, 0]), (YY, YZ, Xd[:, :, 1]), (XY, XZ, Xd[:, :, 1]), (XY, YZ, Xd[:, :, 0])])

    def strain(self, kern, data, ps) -> None:
        raise NotImplementedError("strain output of the kirchhoff_bending candidate is not implemented")


@dataclass(frozen=True)
class DKTBending(Strategy):
    """Bending strain with a DKT-like curvature ("kt"): E*_ab = E_ab - z (d_b g~_a + d_a g~_b) / 2,
    g~ the P2 interpolant of the transverse shear (thickness mean) with the values at the corners and
    the tangential values at the edge midpoints (normal there: mean of the corners'), as covariant
    components on the straight triangle; ``shear_fraction`` s in [0, 1): the transverse shear from
    g~ too (linear part compatible), beside the fraction s of the shear built before it."""

    shear_fraction: float | None = None

    def __post_init__(self):
        if self.shear_fraction is not None and not 0.0 <= float(self.shear_fraction) < 1.0:
            raise ValueError(f"dkt_shear must lie in [0, 1), got {self.shear_fraction!r}")

    def build(self, kern, fmap):
        _linear_director(kern)
        nE, nQ, Qp, pts = kern.nE, fmap.nQ, fmap.Qp, fmap.pts
        bary = np.array([*np.eye(3), *[(np.eye(3)[a] + np.eye(3)[b]) / 2 for a, b in EDGES]])   # (6, 3)
        tie = np.array([[*p, c] for c in fmap.chi for p in bary])            # (12, 4), layer-major
        K0 = fmap.append_points(tie)[0]
        nK = fmap.nK
        E2, w, dL = straight_frame(kern.mesh)
        Tt = np.tile(mid_surface_T(kern, bary, E2), (1, 2, 1, 1))            # (E, 12, 2 loc, 2 straight)
        Tq = np.tile(mid_surface_T(kern, pts[:Qp, :3], E2), (1, 2, 1, 1))    # (E, Q, 2, 2)
        tk = np.stack([w[:, b] - w[:, a] for a, b in EDGES], axis=1)
        tk = tk / np.linalg.norm(tk, axis=-1, keepdims=True)                  # (E, 3, 2)
        nk = np.stack([tk[..., 1], -tk[..., 0]], axis=-1)
        # nodal values g_n (E, 6 nodes, 2 straight comps) from the local shears (x: xz, y: yz) at the
        # 12 tying points: g_cov,i = sum_l T[l, i] g_loc,l; as a map Gn[e, node, i, l, K]
        gc = np.zeros((nE, 6, 2, 2, nK))
        for lay in range(2):
            for a in range(6):
                gc[:, a, :, :, K0 + 6 * lay + a] = Tt[:, 6 * lay + a].swapaxes(-1, -2) / 2
        mid = []
        for k, (a, b) in enumerate(EDGES):
            P_t = np.einsum("ei,ej->eij", tk[:, k], tk[:, k])
            P_n = np.einsum("ei,ej->eij", nk[:, k], nk[:, k])
            mid.append(np.einsum("eij,ejlk->eilk", P_t, gc[:, 3 + k])
                       + np.einsum("eij,ejlk->eilk", P_n, (gc[:, a] + gc[:, b]) / 2))
        Gn = np.concatenate([gc[:, :3], np.stack(mid, axis=1)], axis=1)        # (E, 6, 2, 2, K)
        # gradients of the P2 basis at the rule points (straight plane) (E, Q, 6, 2)
        L = np.concatenate([pts[:Qp, :3], pts[:Qp, :3]])                      # (Q, 3)
        dN = np.zeros((nE, nQ, 6, 2))
        for a in range(3):
            dN[:, :, a] = (4 * L[:, a] - 1)[None, :, None] * dL[:, None, a]
        for k, (a, b) in enumerate(EDGES):
            dN[:, :, 3 + k] = 4 * (L[:, a][None, :, None] * dL[:, None, b] + L[:, b][None, :, None] * dL[:, None, a])
        Gg = np.einsum("eqnj,enilk->eqijlk", dN, Gn)                          # d_j g~_i (E, Q, 2, 2, 2 src, K)
        Ti = np.linalg.inv(Tq)
        Kl = np.einsum("eqia,eqijlk,eqjb->eqablk", Ti, Gg, Ti)                # local (a, b), source comp l
        z = _thickness_coordinate(kern, pts)
        src = {XZ: 0, YZ: 1}
        if self.shear_fraction is not None:
            # the transverse shear itself from g~ (tied at the corners and edge midpoints): thickness
            # mean g~, linear part compatible; fraction s of the element's P1 shear field beside it
            f = np.full(nE, float(self.shear_fraction))[:, None, None]
            Nv = np.zeros((nQ, 6))
            for a in range(3):
                Nv[:, a] = L[:, a] * (2 * L[:, a] - 1)
            for k, (a, b) in enumerate(EDGES):
                Nv[:, 3 + k] = 4 * L[:, a] * L[:, b]
            gq = np.einsum("qn,enilk->eqilk", Nv, Gn)                         # (E, Q, 2 straight, 2 src, K)
            gl = np.einsum("eqai,eqilk->eqalk", Ti.swapaxes(-1, -2), gq)     # local comps (T^-T g_cov)
            lin = layer_bending(nQ)
            for v_, a in src.items():
                Mold = fmap.M[v_].copy()
                fmap.M[v_] = (1 - f) * gl[:, :, a, a]
                fmap.M[v_, :, :, :nQ] += (1 - f) * lin + f * Mold[:, :, :nQ]
                s_ = XZ if v_ == YZ else YZ
                fmap.cross.append((v_, s_, np.ascontiguousarray((1 - f) * gl[:, :, a, src[s_]])))
        cross = []
        for v_, ab in ((XX, (0, 0)), (YY, (1, 1)), (XY, None)):
            for s_, l in src.items():
                X = Kl[:, :, 0, 1, l] + Kl[:, :, 1, 0, l] if ab is None else Kl[:, :, ab[0], ab[1], l]
                cross.append((v_, s_, np.ascontiguousarray(-z[:, :, None] * X)))
        fmap.cross.extend(cross)
        return Gn, dL, E2

    def strain(self, kern, data, ps) -> None:
        """The bending correction (and the tied shear) at material points, as built at the rule's."""
        Gn, dL, E2 = data
        Ev, el = ps.E, ps.elements
        fitted = {v: Ev[:, v] - ps.bending(v) for v in SHEAR}
        g = np.einsum("enilk,ekl->eni", Gn[ps.els], ps.Eall[..., [4, 3]])[ps.inv]   # (P, 6, 2) straight comps
        L = ps.points[:, :3]
        dLp = dL[el]                                                          # (P, 3, 2)
        dN = np.concatenate([(4 * L - 1)[:, :, None] * dLp,
                             np.stack([4 * (L[:, a, None] * dLp[:, b] + L[:, b, None] * dLp[:, a])
                                       for a, b in EDGES], axis=1)], axis=1)  # (P, 6, 2)
        Nv = np.concatenate([L * (2 * L - 1), np.stack([4 * L[:, a] * L[:, b] for a, b in EDGES], axis=1)], axis=1)
        Ti = np.linalg.inv(point_T(kern, el, ps.points, E2))
        Kl = np.einsum("pia,pij,pjb->pab", Ti, np.einsum("pni,pnj->pij", g, dN), Ti)
        z = ps.points[:, -1] / np.linalg.norm(kern.D[el, 3], axis=-1)
        Ev[:, 0] -= z * Kl[:, 0, 0]
        Ev[:, 1] -= z * Kl[:, 1, 1]
        Ev[:, 5] -= z * (Kl[:, 0, 1] + Kl[:, 1, 0])
        if self.shear_fraction is not None:
            f = float(self.shear_fraction)
            gl = np.einsum("pia,pi->pa", Ti, np.einsum("pn,pni->pi", Nv, g))  # local (x: xz, y: yz)
            for v, a in ((4, 0), (3, 1)):
                Ev[:, v] += (1 - f) * (gl[:, a] - fitted[v])


@dataclass(frozen=True)
class ShearTying(Strategy):
    """MITC3-like transverse shear: per thickness layer, the rotated Raviart-Thomas field
    gamma*(p) = sum_k (t_k . gamma(m_k)) R90 phi_k(p) of the tangential shear at the three edge
    midpoints m_k (t_k: edge tangent, phi_k = |e_k| / (2A) (p - v_k): RT0 of the straight triangle
    in its own plane), mapped between the local shell frame (yz, xz) at each point and that plane;
    it reproduces constant and rotated-linear shears. ``compatible`` s in [0, 1): gamma* =
    (1 - s) gamma_tied + s gamma (s = 0: tying only)."""

    compatible: float = 0.0

    def __post_init__(self):
        if not 0.0 <= float(self.compatible) < 1.0:
            raise ValueError(f"shear_tying must be True or a compatible fraction in [0, 1), got {self.compatible!r}")

    @property
    def components(self) -> tuple:
        return SHEAR

    def build(self, kern, fmap) -> None:
        pts, Qp, nE, nQ = fmap.pts, fmap.Qp, kern.nE, fmap.nQ
        mids = np.array([[0, .5, .5], [.5, 0, .5], [.5, .5, 0]])         # edge k lies opposite corner k
        tie = np.array([[*mids[k], c] for c in fmap.chi for k in range(3)])   # (6, 4), layer-major
        K0, J0t, Rt = fmap.append_points(tie)
        v = kern.mesh.corner_vertices()                                   # (E, 3, 3)
        e1 = v[:, 1] - v[:, 0]
        e1 = e1 / np.linalg.norm(e1, axis=1)[:, None]
        nrm = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        area2 = np.linalg.norm(nrm, axis=1)
        E2 = np.stack([e1, np.cross(nrm / area2[:, None], e1)], axis=1)  # (E, 2, 3) the triangle's plane
        w = np.einsum("eij,eaj->eai", E2, v - v[:, :1])                   # (E, 3, 2) corners in it
        tk, lk = np.zeros((nE, 3, 2)), np.zeros((nE, 3))
        for k, (a, b) in enumerate(EDGES):
            d = w[:, b] - w[:, a]
            lk[:, k] = np.linalg.norm(d, axis=1)
            nk = np.stack([d[:, 1], -d[:, 0]], axis=1) / lk[:, k:k + 1]
            nk[np.einsum("ei,ei->e", nk, w[:, a] - w[:, k]) < 0] *= -1    # outward
            tk[:, k] = np.stack([-nk[:, 1], nk[:, 0]], axis=1)            # R90 n_k
        # covariant components on the straight triangle, g_cov = T^T g_loc with T = R^T J0 E2^T (2 x 2;
        # E2 . R, as before 2026-12-15, mixed the straight plane with the curved frame: singular at 90 deg)
        Tq = np.einsum("epji,epjk,elk->epil", kern.F0[..., :2], kern.J0, E2)
        Tk = np.einsum("epji,epjk,elk->epil", Rt[..., :2], J0t, E2)
        Pq = np.linalg.inv(Tq)                                             # (E, Q, 2, 2): g_loc = Pq^T g_cov
        Pk = Tk.swapaxes(-1, -2)                                           # (E, 6, 2, 2): t.g_cov = (Pk^T t).g_loc
        pq = np.einsum("pa,eai->epi", pts[:, :3], w)                       # (E, Q, 2)
        B = np.zeros((nE, nQ, 6, 2, 2))
        for q in range(nQ):
            for k in range(3):
                kk = 3 * (q >= Qp) + k                                     # the point's own layer
                phi = (lk[:, k] / area2)[:, None] * (pq[:, q] - w[:, k])
                psi = np.stack([-phi[:, 1], phi[:, 0]], axis=1)
                B[:, q, kk] = (np.einsum("eij,ei->ej", Pq[:, q], psi)[:, :, None]
                               * np.einsum("ei,eij->ej", tk[:, k], Pk[:, kk])[:, None, :])
        s, nK = float(self.compatible), fmap.nK
        for v_, i in ((XZ, 0), (YZ, 1)):
            fmap.M[v_] *= s
            fmap.M[v_, :, :, K0:] = (1.0 - s) * B[..., i, i]
        X01, X10 = np.zeros((nE, nQ, nK)), np.zeros((nE, nQ, nK))
        X01[..., K0:], X10[..., K0:] = (1.0 - s) * B[..., 0, 1], (1.0 - s) * B[..., 1, 0]
        fmap.cross.extend([(XZ, YZ, X01), (YZ, XZ, X10)])

    def strain(self, kern, data, ps) -> None:
        raise NotImplementedError("strain output of the tied-shear candidate (shear_tying) is not "
                                  "implemented: it is a rejected candidate (spurious modes), for the study only")


@dataclass(frozen=True)
class StabilizedShear(Projection):
    """The P1 shear projection stabilized towards P0: the element mean at full stiffness plus
    beta (P1 - mean), beta (E,) = t^2 / (t^2 + alpha h^2), h^2 = 2 x the straight triangle's area:
    -> 1 as h -> 0 (consistent), > 0 (no spurious modes), Lyly-Stenberg-like."""

    components: tuple = SHEAR
    alpha: float = 0.1

    def beta(self, kern) -> np.ndarray:
        v = kern.mesh.corner_vertices()
        h2 = np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=-1)   # 2 x area
        t2 = np.asarray(kern.mesh.thickness, float) ** 2
        return t2 / (t2 + float(self.alpha) * h2)


_T = ThicknessTying()
_AM1, _AMS1 = Projection(MEMBRANE, 1), Projection(MEMBRANE + SHEAR, 1)
#: name -> Remedy: the study's remedies that the product does not register (see the module docstring);
#: numbers in REPORT Sec. 13 (FNMC 8x8 pinched cylinder, unless said otherwise)
CANDIDATES = {r.name: r for r in (
    Remedy("am1", (_AM1,)),
    Remedy("ams1", (_AMS1,)),
    Remedy("ansz", (_T,)),
    Remedy("ansz-am1", (_T, _AM1)),
    # bending from the mid-surface curvature: 0.905, but non-conforming (pure-bending energy 0.81,
    # Scordelis-Lo 16x16 1.143); kbd: only the zero-mean part of the curvature from the mid-surface
    Remedy("ansz-kb", (_T, KirchhoffBending())),
    Remedy("ansz-ams1-kb", (_T, _AMS1, KirchhoffBending())),
    Remedy("ansz-kbd", (_T, KirchhoffBending(deviatoric=True))),
    Remedy("ansz-ams1-kbd", (_T, _AMS1, KirchhoffBending(deviatoric=True))),
    # P0 transverse shear with P1 membrane: spurious zero-energy modes (25 free / 19 supported on the patch mesh)
    Remedy("ansz-am1-s0", (_T, _AM1, Projection(SHEAR, 0))),
    # P1 membrane, stabilized P0 shear (beta = t^2 / (t^2 + 0.1 h^2) on the P1 part)
    Remedy("ansz-am1-sst", (_T, _AM1, StabilizedShear(SHEAR, 1, alpha=0.1))),
    # MITC3-like tied transverse shear: spurious modes like P0 (25 / 19); with 0.1 of the compatible shear stable, soft
    Remedy("ansz-am1-mitc", (_T, _AM1, ShearTying())),
    Remedy("ansz-am1-mitc1", (_T, _AM1, ShearTying(0.1))),
    # the degree-2 Regge field (Neunteufel-Schoeberl's order for cubic displacements): stable on FNMC /
    # TN1Q, but the -AS variants' numbers (0.847 / 0.839)
    Remedy("ansz-rm2-s1", (_T, Projection(SHEAR, 1), ReggeMembrane(2))),
    # DKT-like curvature: conforming, pure bending exact, no spurious modes; FNMC 0.848 -> 0.857, TN1Q 0.843 -> 0.850
    Remedy("ansz-ams1-kt", (_T, _AMS1, DKTBending())),
    # and the shear from the same tied interpolant (0.1 of the P1 shear beside it): no gain
    Remedy("ansz-ams1-ktt", (_T, _AMS1, DKTBending(shear_fraction=0.1))),
    # kt with the stabilized P0 shear (sst, alpha 0.3)
    Remedy("ansz-am1-sst3-kt", (_T, _AM1, StabilizedShear(SHEAR, 1, alpha=0.3), DKTBending())),
    # kt with the stabilized P0 membrane and shear at the fraction 0.05 (inverts an element in the
    # 1-s Sec. 9.3 pendulum at 0.11 s, as st does)
    Remedy("ansz-ams1-st05-kt", (_T, Projection(MEMBRANE + SHEAR, 1, fraction=0.05), DKTBending())),
    # not a remedy, a bound: the fewest constraints of the projected fields, with the DKT curvature;
    # spurious modes (FNMC: a mechanism)
    Remedy("ansz-am0-s0-kt", (_T, Projection(MEMBRANE, 0), Projection(SHEAR, 0), DKTBending())),
)}


def remedy(name) -> Remedy | None:
    """The Remedy of a product (:data:`REMEDIES`) or candidate (:data:`CANDIDATES`) name; a Remedy
    or None as it is."""
    if name is None or isinstance(name, Remedy):
        return name
    if name in REMEDIES:
        return REMEDIES[name]
    if name not in CANDIDATES:
        raise ValueError(f"unknown remedy {name!r}; known: {sorted(REMEDIES)} and the candidates {sorted(CANDIDATES)}")
    return CANDIDATES[name]


def candidate_kernels(mesh, material, name, rule=None, backend=None) -> AssumedStrainKernels:
    """AssumedStrainKernels of a product or candidate remedy name (or a Remedy)."""
    return AssumedStrainKernels(mesh, material, rule, backend=backend, remedy=remedy(name))
