"""Assumed strains against the locking of the curved ANCF triangles (issue 12).

Measured first (validation/obstacle_course.py, energy split of the plain solutions): on the
pinched hemisphere at 4 x 4, 88 % of FNMC's strain energy is in the thickness strain E_zz
(curvature thickness locking: the fibre r_z is interpolated linearly between nodal fibres of a
curved reference, so a pure rotation of the nodal fibres stretches the fibre between the
nodes), while 80 % of SNQ's is in the membrane strain (membrane locking). Two assumed-strain
fields, each a fixed linear map of compatible Green-Lagrange strains, used alone or together:

* ``thickness_tying`` (ANS, Bischoff-Ramm / Betsch-Stein): E_zz at a point is the linear
  interpolation (barycentric L_a) of E_zz at the three corner nodes, tied separately on each
  thickness layer chi = +-c of the rule: E*_zz(p, c) = sum_a L_a(p) E_zz(corner a, c).
* ``kirchhoff_bending`` (a rejected candidate, FNMC / TN1Q only): the bending strain from the
  mid-surface curvature, E*_ab = E_ab - z (d_b g_a + d_a g_b) / 2 with the shear g fitted by P2;
  non-conforming (misses the exact pure-bending state, diverges on refinement).
* ``kirchhoff_bending="dkt"`` (candidate "kt", FNMC / TN1Q): the same correction with g~ the P2
  interpolant of the shear tied at the corners and (tangentially) at the edge midpoints, as
  covariant components on the straight triangle; g~ is continuous between elements, so the
  corrected rotation is conforming: pure bending stays exact, and in a flat plate the curvature
  is DKT's of the cubic mid-surface (linear per element), whatever the director.
  ``dkt_shear`` s: the transverse shear from g~ too, beside the fraction s of the P1 shear.
* ``membrane_tying`` (a rejected candidate): the thickness mean of the membrane strain replaced by
  its P1 Regge interpolant (tangential strains at the edges' Gauss points, element means; after
  Neunteufel and Schoeberl 2021); spurious zero-energy modes on FNMC and TN1Q.
* ``membrane_degree`` d (a Hu-Washizu membrane strain, discontinuous polynomial of degree d
  per element, condensed): on the rule's in-plane points p x two layers +-c,
  E_m(p) = (E(p, +c) + E(p, -c)) / 2 (thickness mean), E_b(p) = (E(p, +c) - E(p, -c)) / 2,
  E*(p, +-c) = (P_e E_m)(p) +- E_b(p) on xx, yy, xy (and the shears yz, xz with
  ``project_shear``), P_e = Phi (Phi^T W Phi)^-1 Phi^T W the L2 projection onto the monomials
  of degree <= d with the weights W_e(p) = dV(p, +c) + dV(p, -c). d = 0 gives spurious modes.
* ``higher_order_fraction`` f (with d = 1, "st"): a stabilized P0 field, the element mean at
  full stiffness plus f x (P1 fit - mean), E*_m = P0 E_m + f (P1 - P0) E_m (membrane, and the
  shears with ``project_shear``). Relieves the locking that a P1 field keeps (pinched cylinder
  8 x 8 FNMC 0.848 -> 0.897, hemisphere 0.963 -> 0.992) with no zero-energy mode (f > 0); the
  patch test is untouched (constant strains have P1 = P0). A fixed f, not t^2 / h^2: that
  ratio made the thin hemisphere's coarse meshes 25 % too soft.

Kept: E* = M E(points + tying points) with a fixed M per element, so a rigid motion (E = 0
everywhere) gives E* = 0 and zero force exactly under any finite rotation; U = sum dV psi(E*)
is frame indifferent; mass matrix and nodal coordinates are untouched; force and tangent are
the exact derivatives of U (B and S~ on the extended point set):

    Q = -sum_k B_k^T S~_k,   S~_k = sum_q M[q, k] dV_q S(E*_q)        (per Voigt component)
    K = sum_q B*_q^T (dV_q C) B*_q + sum_k S~_k : d2E_k/dx2,  B*_q = sum_k M[q, k] B_k

Laws with a constant Voigt tangent only (SVK, PlaneStressCorrectedSVK). Force and strain energy
also compiled (numba, :mod:`~exudyn_ancf_tri.kernels.compiled_assumed`, tested against this numpy path);
and tangent too; damping and strain output numpy. Strain and
stress outputs (strain_at, stress_at, nodal_strain, and so the Exudyn strain / stress sensors) give
the assumed strain at any material point: the P1 membrane (+ shear) field plus the compatible
bending part, chi / c (E(+c) - E(-c)) / 2, and E_zz interpolated from the tied corner values
(equal to :meth:`AssumedStrainKernels.assumed_strain` at the rule's points; the compatible strain
of an assumed-strain solution carries unpenalized higher-order membrane parts, e.g. 7x the plain
element's strain at the Sec. 9.3 pendulum's point C). ``shell_results`` (VTU surface fields,
resultants) takes this assumed strain too.

Example::

    kern = AssumedStrainKernels(mesh, PlaneStressCorrectedSVK(E, nu, rho), thickness_tying=True)
    u = solve_linear(kern, fixed, f)
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from dataclasses import dataclass

from exudyn_ancf_tri.kernels.kinematics import (MaterialPoints, VOIGT_HALF, VOIGT_I, VOIGT_J,
                                                reference_metric, shape_gradients)
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress, voigt_strain

#: degree of the per-element fit of the transverse shear whose gradient corrects the bending strain
KB_DEGREE = 2
#: Voigt components (xx, yy, zz, yz, xz, xy)
MEMBRANE, SHEAR, THICKNESS = (0, 1, 5), (3, 4), 2


def _monomials(points: np.ndarray, degree: int) -> np.ndarray:
    """Phi (P, m): monomials xi^i eta^j, i + j <= degree, at parametric points (P, >= 2)."""
    xi, eta = points[:, 0], points[:, 1]
    return np.stack([xi**i * eta**j for i in range(degree + 1) for j in range(degree + 1 - i)], axis=1)


class AssumedStrainKernels(MeshKernels, variant_kernels=True):
    """:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels` with the assumed strains above.

    remedy:          a name of :data:`REMEDIES` ("ansz-ams1", ...) instead of the three options;
                     default: the mesh element's ``assumed_strain`` (variants "FNMC-AS", ...),
                     for a plain element none (the options below)
    membrane_degree: degree of the assumed membrane strain per element (None: compatible)
    project_shear:   project the transverse shears with the membrane strain
    thickness_tying: E_zz tied at the corner nodes (ANS)
    higher_order_fraction: f in (0, 1]: the membrane (+ projected shear) P1 field's deviation
                     from its element mean enters at this fraction (needs membrane_degree=1)
    shear_degree, shear_stabilization: a transverse shear of its own degree; stabilized P0
                     with beta = t^2 / (t^2 + alpha h^2) (candidate "sst")
    shear_tying:     MITC3-like tied transverse shear, True or a compatible fraction in [0, 1)
                     (a rejected candidate: spurious modes / inconsistent; no strain output)
    kirchhoff_bending: the rejected bending-from-curvature candidates: True ("kb"), "deviatoric"
                     ("kbd"), "dkt" ("kt": the DKT-like curvature, conforming)
    dkt_shear:       with "dkt": the transverse shear from the same tied interpolant, beside this
                     fraction in [0, 1) of the P1 shear (a candidate: no gain)
    membrane_tying:  Regge-interpolated membrane strain (a rejected candidate: spurious modes)
    Other arguments as MeshKernels (``rule``: a triangle rule of in-plane points x two
    symmetric thickness points, default the element's, Table 2; ``shear_rule`` must be None:
    the assumed strains replace it; ``backend``: "auto" (force and strain energy compiled where
    numba imports, :mod:`~exudyn_ancf_tri.kernels.compiled_assumed`, and the tangent), "compiled" or "numpy"). With no
    option the plain element comes back exactly. ``MeshKernels(mesh, ...)`` of a variant mesh
    returns this class.
    """

    def __init__(self, mesh, material, rule=None, shear_rule=None, backend=None, *, remedy: str | None = None,
                 membrane_degree: int | None = None, project_shear: bool = False, thickness_tying: bool = False,
                 kirchhoff_bending: bool | str = False, shear_degree: int | None = None,
                 shear_stabilization: float | None = None, higher_order_fraction: float | None = None,
                 shear_tying: bool | float = False, membrane_tying: bool = False,
                 dkt_shear: float | None = None):
        explicit = (membrane_degree is not None or project_shear or thickness_tying or kirchhoff_bending
                    or shear_degree is not None or shear_stabilization is not None
                    or higher_order_fraction is not None or bool(shear_tying) or membrane_tying)
        if remedy is None and not explicit:
            remedy = getattr(mesh.element, "assumed_strain", None)
        if remedy is not None:
            if explicit:
                raise ValueError(f"give either remedy={remedy!r} or membrane_degree / project_shear / "
                                 "thickness_tying, not both")
            if remedy not in REMEDIES:
                raise ValueError(f"unknown remedy {remedy!r}; known: {sorted(REMEDIES)}")
            opts = REMEDIES[remedy]
            membrane_degree = opts.get("membrane_degree")
            project_shear, thickness_tying = opts.get("project_shear", False), opts.get("thickness_tying", False)
            kirchhoff_bending = opts.get("kirchhoff_bending", False)
            shear_degree = opts.get("shear_degree")
            shear_stabilization = opts.get("shear_stabilization")
            higher_order_fraction = opts.get("higher_order_fraction")
            shear_tying = opts.get("shear_tying", False)
            membrane_tying = opts.get("membrane_tying", False)
            dkt_shear = opts.get("dkt_shear")
        if project_shear and shear_degree is not None:
            raise ValueError("give project_shear (the membrane's degree) or shear_degree, not both")
        if shear_tying and (project_shear or shear_degree is not None):
            raise ValueError("shear_tying replaces the transverse shear: no project_shear / shear_degree with it")
        if kirchhoff_bending not in (False, True, "deviatoric", "dkt"):
            raise ValueError(f"kirchhoff_bending must be False, True, 'deviatoric' or 'dkt', got {kirchhoff_bending!r}")
        if dkt_shear is not None and kirchhoff_bending != "dkt":
            raise ValueError("dkt_shear ties the shear to the DKT curvature's interpolant: it needs kirchhoff_bending='dkt'")
        if membrane_tying and (membrane_degree is not None or higher_order_fraction is not None):
            raise ValueError("membrane_tying replaces the membrane strain: no membrane_degree / "
                             "higher_order_fraction with it (shear_degree for the shear)")
        if shear_rule is not None:
            raise ValueError("AssumedStrainKernels takes no shear_rule (the assumed strains replace the "
                             "reduced shear integration); pass shear_rule=None")
        if backend not in (None, "auto", "numpy", "compiled"):
            raise ValueError(f"backend must be 'auto', 'numpy' or 'compiled', got {backend!r}")
        super().__init__(mesh, material, rule, backend="numpy")
        #: force and strain energy: "auto" / "compiled" (numba, exudyn_ancf_tri.kernels.compiled_assumed;
        #: "auto" falls back to numpy where numba is missing) or "numpy"; the tangent is numpy
        self.assumed_backend = backend or "auto"
        if self.assumed_backend == "compiled":
            from exudyn_ancf_tri.kernels import compiled
            if not compiled.available():
                raise RuntimeError("backend='compiled' needs numba, which is not installed")
        self.remedy = remedy
        C = np.asarray(self._law.tangent_voigt(np.zeros((3, 3))), float)
        if C.shape != (6, 6):
            raise TypeError("AssumedStrainKernels needs a law with a constant Voigt tangent (SVK, "
                            "PlaneStressCorrectedSVK)")
        if self.element.cell != "triangle":
            raise ValueError("assumed strains are set up for triangles")
        self.C = C
        self.membrane_degree, self.project_shear, self.thickness_tying = membrane_degree, project_shear, thickness_tying
        pts = self.rule.points
        nQ = len(pts)
        Qp = nQ // 2
        if nQ % 2 or not np.allclose(pts[:Qp, :-1], pts[Qp:, :-1]) or not np.allclose(pts[:Qp, -1], -pts[Qp:, -1]):
            raise ValueError(f"rule {self.rule.name!r} is not in-plane points x two symmetric thickness points")
        chi = pts[[0, Qp], -1]
        # tying points: the three corners on each layer, (xi, eta, zeta, chi), layer-major like the rule
        tie = np.array([[*np.eye(3)[a], c] for c in chi for a in range(3)]) if thickness_tying else np.zeros((0, 4))
        nT = len(tie)
        G, F0 = self.G, self.F0
        if nT:
            _, Gx = shape_gradients(self.element, tie, self.D, self.T)
            _, _, Gt, Rt = reference_metric(self._element_vectors(mesh.q0), Gx, self.director)
            G, F0 = np.concatenate([G, Gt], axis=1), np.concatenate([F0, Rt], axis=1)
        self._Gall = np.ascontiguousarray(G)                                  # (E, K, A, 3), K = Q + T
        self._F0all = np.ascontiguousarray(F0)                                # (E, K, 3, 3)
        nE, nK = self.nE, nQ + nT
        M = np.zeros((6, nE, nQ, nK))
        M[:, :, np.arange(nQ), np.arange(nQ)] = 1.0                           # compatible by default
        self.shear_degree = shear_degree if not project_shear else membrane_degree
        self._fits = {}                                                       # component -> (degree, fit)
        for degree, comps in ((membrane_degree, MEMBRANE + (SHEAR if project_shear else ())), (shear_degree, SHEAR)):
            if degree is None or (comps == SHEAR and project_shear):
                continue
            Phi = _monomials(pts[:Qp], int(degree))                           # (Qp, m)
            if Phi.shape[1] > Qp:
                raise ValueError(f"degree {degree} needs {Phi.shape[1]} in-plane points, the rule has {Qp}")
            W = self.dV[:, :Qp] + self.dV[:, Qp:]                             # (E, Qp)
            A = np.einsum("pm,ep,pn->emn", Phi, W, Phi)
            fit = np.linalg.solve(A, np.einsum("pm,ep->emp", Phi, W))         # (E, m, Qp) coefficients
            if comps == SHEAR and shear_stabilization is not None:
                self.shear_beta = self._shear_beta(float(shear_stabilization))
                fit = self._stabilized(fit, W, degree, self.shear_beta)
            elif comps != SHEAR and higher_order_fraction is not None:
                f = float(higher_order_fraction)
                if not 0.0 < f <= 1.0:
                    raise ValueError(f"higher_order_fraction must lie in (0, 1], got {f!r}")
                self.membrane_beta = np.full(self.nE, f)
                fit = self._stabilized(fit, W, degree, self.membrane_beta)
            P = Phi[None] @ fit                                               # (E, Qp, Qp)
            I = np.eye(Qp)
            Mm = np.block([[(P + I) / 2, (P - I) / 2], [(P - I) / 2, (P + I) / 2]])   # (E, Q, Q)
            for v in comps:
                M[v, :, :, :nQ] = Mm
                self._fits[v] = (int(degree), fit)
        if nT:
            L = pts[:Qp, :3]                                                  # barycentric = linear L_a
            M[THICKNESS] = 0.0
            M[THICKNESS, :, :Qp, nQ:nQ + 3] = L
            M[THICKNESS, :, Qp:, nQ + 3:] = L
        self.M = M                                                            # (6, E, Q, K)
        self.kirchhoff_bending = kirchhoff_bending
        if kirchhoff_bending and "full" not in self.element.node_kinds:
            raise ValueError(f"kirchhoff_bending is set up for the elements with a linear director field "
                             f"(FNMC, TN1Q); {self.element.name} has a quadratic one (with P1 shear it gets "
                             "spurious zero modes)")
        self._cross = (self._bending_from_shear_gradient(pts, Qp, nK)
                       if kirchhoff_bending and kirchhoff_bending != "dkt" else [])
        self.dkt_shear = dkt_shear
        if kirchhoff_bending == "dkt":
            self._bending_dkt(mesh, pts, Qp, chi)
        self.shear_tying = shear_tying
        if shear_tying:
            self._tie_shear(mesh, pts, Qp, chi, 0.0 if shear_tying is True else float(shear_tying))
        self.membrane_tying = membrane_tying
        if membrane_tying:
            self._tie_membrane(mesh, pts, Qp, chi, 1 if membrane_tying is True else int(membrane_tying))

    def _tie_shear(self, mesh, pts, Qp, chi, compatible: float) -> None:
        """MITC3-like transverse shear (a rejected candidate): per thickness layer, the rotated
        Raviart-Thomas field gamma*(p) = sum_k (t_k . gamma(m_k)) R90 phi_k(p) of the tangential
        shear at the three edge midpoints m_k (t_k: edge tangent, phi_k = |e_k| / (2A) (p - v_k):
        RT0 of the straight triangle in its own plane), mapped between the local shell frame
        (yz, xz) at each point and that plane; it reproduces constant and rotated-linear shears.
        ``compatible`` s in [0, 1): gamma* = (1 - s) gamma_tied + s gamma (s = 0: tying only).
        Appends the 6 tying points to the extended point set and the yz <-> xz cross terms."""
        if not 0.0 <= compatible < 1.0:
            raise ValueError(f"shear_tying must be True or a compatible fraction in [0, 1), got {compatible!r}")
        XZ, YZ = SHEAR[1], SHEAR[0]
        mids = np.array([[0, .5, .5], [.5, 0, .5], [.5, .5, 0]])         # edge k lies opposite corner k
        tie = np.array([[*mids[k], c] for c in chi for k in range(3)])    # (6, 4), layer-major
        _, Gx = shape_gradients(self.element, tie, self.D, self.T)
        J0t, _, Gt, Rt = reference_metric(self._element_vectors(mesh.q0), Gx, self.director)
        K0 = self._Gall.shape[1]
        self._Gall = np.ascontiguousarray(np.concatenate([self._Gall, Gt], axis=1))
        self._F0all = np.ascontiguousarray(np.concatenate([self._F0all, Rt], axis=1))
        nE, nQ = self.nE, len(pts)
        v = mesh.corner_vertices()                                        # (E, 3, 3)
        e1 = v[:, 1] - v[:, 0]
        e1 = e1 / np.linalg.norm(e1, axis=1)[:, None]
        nrm = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        area2 = np.linalg.norm(nrm, axis=1)
        E2 = np.stack([e1, np.cross(nrm / area2[:, None], e1)], axis=1)  # (E, 2, 3) the triangle's plane
        w = np.einsum("eij,eaj->eai", E2, v - v[:, :1])                   # (E, 3, 2) corners in it
        tk, lk = np.zeros((nE, 3, 2)), np.zeros((nE, 3))
        for k, (a, b) in enumerate([(1, 2), (2, 0), (0, 1)]):
            d = w[:, b] - w[:, a]
            lk[:, k] = np.linalg.norm(d, axis=1)
            nk = np.stack([d[:, 1], -d[:, 0]], axis=1) / lk[:, k:k + 1]
            nk[np.einsum("ei,ei->e", nk, w[:, a] - w[:, k]) < 0] *= -1    # outward
            tk[:, k] = np.stack([-nk[:, 1], nk[:, 0]], axis=1)            # R90 n_k
        # covariant components on the straight triangle, g_cov = T^T g_loc with T = R^T J0 E2^T (2 x 2;
        # E2 . R, as before 2026-12-15, mixed the straight plane with the curved frame: singular at 90 deg)
        Tq = np.einsum("epji,epjk,elk->epil", self.F0[..., :2], self.J0, E2)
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
        f = 1.0 - compatible
        M = np.zeros(self.M.shape[:3] + (K0 + 6,))
        M[..., :K0] = self.M
        for v_, i in ((XZ, 0), (YZ, 1)):
            M[v_] *= compatible
            M[v_, :, :, K0:] = f * B[..., i, i]
        self.M = M
        X01, X10 = np.zeros((nE, nQ, K0 + 6)), np.zeros((nE, nQ, K0 + 6))
        X01[..., K0:], X10[..., K0:] = f * B[..., 0, 1], f * B[..., 1, 0]
        self._cross = [(v_, s_, np.pad(X, ((0, 0), (0, 0), (0, K0 + 6 - X.shape[-1]))))
                       for v_, s_, X in self._cross] + [(XZ, YZ, X01), (YZ, XZ, X10)]

    def _append_points(self, mesh, tie):
        """Append tying points (T, 4) to the extended point set; pads M and the cross terms.
        Returns (K0, J0 (E, T, 3, 3), R (E, T, 3, 3)) at the new points."""
        _, Gx = shape_gradients(self.element, tie, self.D, self.T)
        J0t, _, Gt, Rt = reference_metric(self._element_vectors(mesh.q0), Gx, self.director)
        K0, nT = self._Gall.shape[1], len(tie)
        self._Gall = np.ascontiguousarray(np.concatenate([self._Gall, Gt], axis=1))
        self._F0all = np.ascontiguousarray(np.concatenate([self._F0all, Rt], axis=1))
        self.M = np.concatenate([self.M, np.zeros(self.M.shape[:3] + (nT,))], axis=-1)
        self._cross = [(v, s, np.pad(X, ((0, 0), (0, 0), (0, K0 + nT - X.shape[-1])))) for v, s, X in self._cross]
        return K0, J0t, Rt

    def _straight_frame(self, mesh):
        """Per element: E2 (E, 2, 3) an orthonormal frame of the straight triangle's plane, the
        corners w (E, 3, 2) in it and the barycentric gradients dL (E, 3, 2)."""
        v = mesh.corner_vertices()
        e1 = v[:, 1] - v[:, 0]
        e1 = e1 / np.linalg.norm(e1, axis=1)[:, None]
        nrm = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        E2 = np.stack([e1, np.cross(nrm / np.linalg.norm(nrm, axis=1)[:, None], e1)], axis=1)
        w = np.einsum("eij,eaj->eai", E2, v - v[:, :1])
        Jw = np.stack([w[:, 1] - w[:, 0], w[:, 2] - w[:, 0]], axis=1)          # (E, 2, 2) rows: L2, L3 directions
        inv = np.linalg.inv(Jw)                                               # d(L2, L3)/dw = inv columns
        dL23 = inv.swapaxes(-1, -2)                                           # (E, 2 [L2, L3], 2)
        dL = np.concatenate([-dL23.sum(axis=1, keepdims=True), dL23], axis=1)
        return E2, w, dL

    def _mid_surface_T(self, mesh, bary, E2) -> np.ndarray:
        """T = R^T J0 E2^T (E, P, 2, 2) on the mid-surface (chi = 0) at barycentric points (P, 3):
        the local shell frame's components of the straight plane's axes mapped onto the reference;
        covariant components on the straight triangle are g_cov = T^T g_loc, E_cov = T^T E_loc T.
        Taken on the mid-surface for both thickness layers: the layers' own T differ by 1 +- z / R,
        which would turn the thickness mean into a spurious bending part."""
        _, Gx = shape_gradients(self.element, np.c_[bary, np.zeros(len(bary))], self.D, self.T)
        J0, _, _, R = reference_metric(self._element_vectors(mesh.q0), Gx, self.director)
        return np.einsum("epji,epjk,elk->epil", R[..., :2], J0, E2)

    def _bending_dkt(self, mesh, pts, Qp, chi) -> None:
        """Bending strain with a DKT-like curvature (candidate "kt"): as ``kirchhoff_bending``,
        E*_ab = E_ab - z (d_b g~_a + d_a g~_b) / 2, but g~ is the P2 interpolant of the transverse
        shear (thickness mean) with the values at the corners and the tangential values at the
        edge midpoints (normal there: mean of the corners'), as covariant components on the
        straight triangle: g~ is continuous between elements (its edge values depend on the edge's
        coordinates only), so the corrected rotation is conforming; in a flat plate the curvature
        is DKT's of the cubic mid-surface (linear per element) whatever the director."""
        nE, nQ = self.nE, len(pts)
        edges = [(1, 2), (2, 0), (0, 1)]
        bary = np.array([*np.eye(3), *[(np.eye(3)[a] + np.eye(3)[b]) / 2 for a, b in edges]])   # (6, 3)
        tie = np.array([[*p, c] for c in chi for p in bary])                 # (12, 4), layer-major
        K0 = self._append_points(mesh, tie)[0]
        nK = self.M.shape[-1]
        E2, w, dL = self._straight_frame(mesh)
        Tt = np.tile(self._mid_surface_T(mesh, bary, E2), (1, 2, 1, 1))      # (E, 12, 2 loc, 2 straight)
        Tq = np.tile(self._mid_surface_T(mesh, pts[:Qp, :3], E2), (1, 2, 1, 1))   # (E, Q, 2, 2)
        tk = np.stack([w[:, b] - w[:, a] for a, b in edges], axis=1)
        tk = tk / np.linalg.norm(tk, axis=-1, keepdims=True)                  # (E, 3, 2)
        nk = np.stack([tk[..., 1], -tk[..., 0]], axis=-1)
        # nodal values g_n (E, 6 nodes, 2 straight comps) from the local shears (x: xz, y: yz) at the
        # 12 tying points: g_cov,i = sum_l T[l, i] g_loc,l; as a map Gn[e, node, i, l, K]
        gc = np.zeros((nE, 6, 2, 2, nK))
        for lay in range(2):
            for a in range(6):
                gc[:, a, :, :, K0 + 6 * lay + a] = Tt[:, 6 * lay + a].swapaxes(-1, -2) / 2
        Gn = gc[:, :3].copy()
        mid = []
        for k, (a, b) in enumerate(edges):
            P_t = np.einsum("ei,ej->eij", tk[:, k], tk[:, k])
            P_n = np.einsum("ei,ej->eij", nk[:, k], nk[:, k])
            mid.append(np.einsum("eij,ejlk->eilk", P_t, gc[:, 3 + k])
                       + np.einsum("eij,ejlk->eilk", P_n, (gc[:, a] + gc[:, b]) / 2))
        Gn = np.concatenate([Gn, np.stack(mid, axis=1)], axis=1)              # (E, 6, 2, 2, K)
        # gradients of the P2 basis at the rule points (straight plane) (E, Q, 6, 2)
        L = np.concatenate([pts[:Qp, :3], pts[:Qp, :3]])                      # (Q, 3)
        dN = np.zeros((nE, nQ, 6, 2))
        for a in range(3):
            dN[:, :, a] = (4 * L[:, a] - 1)[None, :, None] * dL[:, None, a]
        for k, (a, b) in enumerate(edges):
            dN[:, :, 3 + k] = 4 * (L[:, a][None, :, None] * dL[:, None, b] + L[:, b][None, :, None] * dL[:, None, a])
        self._dkt_maps = (Gn, dL, E2)                                         # for strain_at
        Gg = np.einsum("eqnj,enilk->eqijlk", dN, Gn)                          # d_j g~_i (E, Q, 2, 2, 2 src, K)
        Ti = np.linalg.inv(Tq)
        Kl = np.einsum("eqia,eqijlk,eqjb->eqablk", Ti, Gg, Ti)                # local (a, b), source comp l
        z = pts[:, -1][None] / np.linalg.norm(self.D[:, 3], axis=-1)[:, None]  # (E, Q)
        XZ, YZ, XX, YY, XY = 4, 3, 0, 1, 5
        src = {XZ: 0, YZ: 1}
        if self.dkt_shear is not None:
            # the transverse shear itself from g~ (tied at the corners and edge midpoints): thickness
            # mean g~, linear part compatible; fraction s of the element's P1 shear field beside it
            f = self._dkt_fraction()[:, None, None]
            Nv = np.zeros((nQ, 6))
            for a in range(3):
                Nv[:, a] = L[:, a] * (2 * L[:, a] - 1)
            for k, (a, b) in enumerate(edges):
                Nv[:, 3 + k] = 4 * L[:, a] * L[:, b]
            gq = np.einsum("qn,enilk->eqilk", Nv, Gn)                         # (E, Q, 2 straight, 2 src, K)
            gl = np.einsum("eqai,eqilk->eqalk", Ti.swapaxes(-1, -2), gq)     # local comps (T^-T g_cov)
            I = np.eye(Qp)
            lin = np.block([[I / 2, -I / 2], [-I / 2, I / 2]])
            for v_, a in src.items():
                Mold = self.M[v_].copy()
                self.M[v_] = (1 - f) * gl[:, :, a, a]
                self.M[v_, :, :, :nQ] += (1 - f) * lin + f * Mold[:, :, :nQ]
                s_ = XZ if v_ == YZ else YZ
                self._cross = self._cross + [(v_, s_, np.ascontiguousarray((1 - f) * gl[:, :, a, src[s_]]))]
        cross = []
        for v_, ab in ((XX, (0, 0)), (YY, (1, 1)), (XY, None)):
            for s_, l in src.items():
                X = Kl[:, :, 0, 1, l] + Kl[:, :, 1, 0, l] if ab is None else Kl[:, :, ab[0], ab[1], l]
                cross.append((v_, s_, np.ascontiguousarray(-z[:, :, None] * X)))
        self._cross = self._cross + cross

    def _tie_membrane(self, mesh, pts, Qp, chi, degree: int = 1) -> None:
        """Regge-interpolated membrane strain (Neunteufel and Schoeberl 2021's remedy of membrane
        locking, in ANCF's Green-Lagrange setting): the thickness mean E_m of the membrane strain,
        as covariant components on the straight triangle, E_cov = T^T E_loc T (T = R^T J0 E2^T: the
        local shell frame's components of the straight plane's axes), is replaced by the Regge
        field of ``degree`` k (P_k per element) with the same tangential strains t.E_cov.t at the
        k + 1 Gauss points of each edge and the same moments of E_cov against P_(k-1) (k = 1: the
        element means); bending part (E(+c) - E(-c)) / 2 compatible. The tangential strain along an
        edge depends only on that edge's coordinates, so neighbours share the edge constraints
        (k = 1: 1.5 x 2 + 3 per element against the element-wise P1's 9)."""
        nE, nQ, k = self.nE, len(pts), int(degree)
        if k not in (1, 2):
            raise ValueError(f"membrane_tying: Regge degree 1 or 2, got {degree!r}")
        g = (np.polynomial.legendre.leggauss(k + 1)[0] + 1) / 2
        edges = [(1, 2), (2, 0), (0, 1)]
        bary = np.array([(1 - s) * np.eye(3)[a] + s * np.eye(3)[b] for a, b in edges for s in g])   # (3(k+1), 3)
        nT = len(bary)
        tie = np.array([[*p, c] for c in chi for p in bary])                 # (2 nT, 4), layer-major
        K0 = self._append_points(mesh, tie)[0]
        E2, w, _ = self._straight_frame(mesh)
        Tq = np.tile(self._mid_surface_T(mesh, pts[:Qp, :3], E2), (1, 2, 1, 1))   # (E, Q, 2, 2)
        Tt = np.tile(self._mid_surface_T(mesh, bary, E2), (1, 2, 1, 1))      # (E, 2 nT, 2, 2)
        # Voigt (xx, yy, 2xy) of E_loc -> covariant components (i, j) through T: c[.., i, j, s]
        def cov(T):
            return np.stack([T[..., 0, :, None] * T[..., 0, None, :], T[..., 1, :, None] * T[..., 1, None, :],
                             (T[..., 0, :, None] * T[..., 1, None, :] + T[..., 1, :, None] * T[..., 0, None, :]) / 2],
                            axis=-1)                                          # (..., 2, 2, 3)
        Cq, Ct = cov(Tq), cov(Tt)
        tk = np.stack([w[:, b] - w[:, a] for a, b in edges], axis=1)          # (E, 3, 2)
        tk = tk / np.linalg.norm(tk, axis=-1, keepdims=True)
        S = np.zeros((3, 2, 2))
        S[0, 0, 0] = S[1, 1, 1] = 1.0
        S[2, 0, 1] = S[2, 1, 0] = 1.0
        W = self.dV[:, :Qp] + self.dV[:, Qp:]
        W = W / W.sum(axis=1, keepdims=True)                                  # (E, Qp)
        pick = [(0, 0), (1, 1), (0, 1)]
        Pk_t, Pk_q = _monomials(bary, k), _monomials(pts[:Qp], k)             # P_k at tying / rule points
        Pm_q = _monomials(pts[:Qp], k - 1)                                    # P_(k-1): the interior moments
        m, mi = Pk_q.shape[1], Pm_q.shape[1]
        n = 3 * m                                                             # psi_(m b) = phi_m S_b
        # A[i, j] = dof_i(psi_j) (straight-plane components)
        A = np.zeros((nE, n, n))
        tSt = np.einsum("eki,bij,ekj->ekb", tk, S, tk)                        # (E, 3 edges, 3 basis)
        for t in range(nT):
            A[:, t] = (Pk_t[t][:, None] * tSt[:, t // (k + 1)][:, None, :]).reshape(nE, n)
        for c, (i, j) in enumerate(pick):
            for r in range(mi):
                A[:, nT + mi * c + r] = np.einsum("ep,pm,b->emb", W * Pm_q[:, r], Pk_q, S[:, i, j]).reshape(nE, n)
        # dofs from the compatible strains: Dm[e, dof, source comp, point in K]
        nK = self.M.shape[-1]
        Dm = np.zeros((nE, n, 3, nK))
        ttC = np.einsum("eki,etijs,ekj->etks", tk, Ct, tk)                    # (E, 2 nT, 3 edges, 3)
        for t in range(nT):
            for lay in range(2):
                Dm[:, t, :, K0 + nT * lay + t] = ttC[:, nT * lay + t, t // (k + 1)] / 2   # thickness mean
        for c, (i, j) in enumerate(pick):
            for r in range(mi):
                wr = (W * Pm_q[:, r])[:, :, None]
                Dm[:, nT + mi * c + r, :, :Qp] = (wr * Cq[:, :Qp, i, j]).swapaxes(1, 2) / 2
                Dm[:, nT + mi * c + r, :, Qp:nQ] = (wr * Cq[:, Qp:, i, j]).swapaxes(1, 2) / 2
        coef = np.linalg.solve(A, Dm.reshape(nE, n, -1)).reshape(nE, m, 3, 3, nK)   # (E, m, b, s, K)
        self._regge = (k, coef, E2)                                           # for strain_at
        # field at the rule points, straight-plane tensor (E, Q, 2, 2, s, K), back to local Voigt
        Pall = np.concatenate([Pk_q, Pk_q])                                   # (Q, m)
        Ecov = np.einsum("qa,bij,eabsk->eqijsk", Pall, S, coef)
        Ti = np.linalg.inv(Tq)                                                # E_loc = T^-T E_cov T^-1
        Eloc = np.einsum("eqia,eqijsk,eqjb->eqabsk", Ti, Ecov, Ti)
        R = np.stack([Eloc[:, :, 0, 0], Eloc[:, :, 1, 1], 2 * Eloc[:, :, 0, 1]], axis=2)   # (E, Q, 3 out, 3 s, K)
        I = np.eye(Qp)
        bend = np.block([[I / 2, -I / 2], [-I / 2, I / 2]])                   # (Q, Q)
        self._fits = {v_: f for v_, f in self._fits.items() if v_ not in MEMBRANE}
        cross = [(v_, s_, X) for v_, s_, X in self._cross if v_ not in MEMBRANE or s_ not in MEMBRANE]
        for o, vo in enumerate(MEMBRANE):
            self.M[vo] = R[:, :, o, o]
            self.M[vo, :, :, :nQ] += bend
            for si, vs in enumerate(MEMBRANE):
                if si != o:
                    cross.append((vo, vs, np.ascontiguousarray(R[:, :, o, si])))
        self._cross = cross

    def _shear_beta(self, alpha: float) -> np.ndarray:
        """beta (E,) = t^2 / (t^2 + alpha h^2), h^2 = 2 x the straight triangle's area (sst)."""
        v = self.mesh.corner_vertices()
        h2 = np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=-1)   # 2 x area
        t2 = np.asarray(self.mesh.thickness, float) ** 2
        return t2 / (t2 + alpha * h2)

    def _stabilized(self, fit, W, degree, beta):
        """Stabilized P0 field (on the higher-order part only): the element mean at full
        stiffness plus beta (E,) x (P1 field - mean). sst (shear): beta = t^2 / (t^2 + alpha h^2),
        -> 1 as h -> 0 (consistent), > 0 (no spurious modes), Lyly-Stenberg-like; st (membrane
        and shear): a fixed fraction beta. In coefficients: beta fit + (1 - beta) (mean on the
        constant monomial)."""
        if degree != 1:
            raise ValueError(f"a stabilized field needs a P1 fit (degree 1), got degree {degree}")
        beta = np.asarray(beta, float)[:, None, None]
        mean = np.zeros_like(fit)
        mean[:, 0] = W / W.sum(axis=1, keepdims=True)                         # monomial 0 is the constant
        return beta * fit + (1 - beta) * mean

    def _bending_from_shear_gradient(self, pts, Qp, nK):
        """Cross terms (target v, source s, X (E, Q, K)) of E*_v += X E_s: the bending strain
        from the mid-surface curvature, E*_ab = E_ab - z (d_b g_a + d_a g_b) / 2, with the
        transverse shear g_a = 2 E_az, thickness mean fitted by a P2 field per element (L2),
        differentiated along the local in-plane axes; z = chi / |d chi / dx| (the identity
        r,a . r_z,b = d_b g_a - r,ab . r_z turns the director's gradient into the mid-surface's
        second derivative: curvature linear in FNMC / TN1Q instead of constant)."""
        nE, nQ = self.nE, len(pts)
        deg = KB_DEGREE
        Phi = _monomials(pts[:Qp], deg)                                        # (Qp, m)
        xi, eta = pts[:Qp, 0], pts[:Qp, 1]
        expo = [(i, j) for i in range(deg + 1) for j in range(deg + 1 - i)]
        dPhi = np.stack([np.stack([i * xi**max(i - 1, 0) * eta**j for i, j in expo], axis=1),
                         np.stack([j * xi**i * eta**max(j - 1, 0) for i, j in expo], axis=1)])   # (2, Qp, 6)
        W = self.dV[:, :Qp] + self.dV[:, Qp:]
        A = np.einsum("pm,ep,pn->emn", Phi, W, Phi)
        coef = np.linalg.solve(A, np.einsum("pm,ep->emp", Phi, W))            # (E, 6, Qp)
        gx = np.einsum("dpm,edj->epmj", dPhi, self.D[:, :2])                  # (E, Qp, 6, 3) d/dx (straight)
        gx = np.concatenate([gx, gx], axis=1)                                  # both layers (E, Q, 6, 3)
        gX = np.einsum("eqij,eqjk,eqmk->eqmi", self.F0.swapaxes(-1, -2), np.linalg.inv(self.J0).swapaxes(-1, -2), gx)
        grad = np.einsum("eqmb,emp->eqbp", gX[..., :2], coef)                 # (E, Q, 2, Qp) of the in-plane field
        z = pts[:, -1][None] / np.linalg.norm(self.D[:, 3], axis=-1)[:, None]  # (E, Q)
        if self.kirchhoff_bending == "deviatoric":
            # only the part of the curvature correction with zero mean (weights z^2 dV): a constant
            # moment does no work on it, so the constant curvature stays the director's (patch test)
            w = z**2 * self.dV
            grad = grad - np.einsum("eq,eqbp->ebp", w, grad)[:, None] / w.sum(axis=1)[:, None, None, None]
        Xd = np.zeros((nE, nQ, 2, nK))
        Xd[..., :Qp] = grad / 2                                               # thickness mean of g over +-c
        Xd[..., Qp:2 * Qp] = grad / 2
        Xd *= -z[:, :, None, None]
        XZ, YZ, XX, YY, XY = 4, 3, 0, 1, 5
        return [(XX, XZ, Xd[:, :, 0]), (YY, YZ, Xd[:, :, 1]), (XY, XZ, Xd[:, :, 1]), (XY, YZ, Xd[:, :, 0])]

    def _star(self, Ev):
        """E* (E, Q, 6) from the strains at all points Ev (E, K, 6)."""
        Es = np.einsum("veqk,ekv->eqv", self.M, Ev)
        for v, s, X in self._cross:
            Es[..., v] += np.einsum("eqk,ek->eq", X, Ev[..., s])
        return Es

    def _star_transpose(self, Sq):
        """The transpose of :meth:`_star`: (E, Q, 6) -> (E, K, 6)."""
        St = np.einsum("veqk,eqv->ekv", self.M, Sq)
        for v, s, X in self._cross:
            St[..., s] += np.einsum("eqk,eq->ek", X, Sq[..., v])
        return St

    def _star_operator(self, B):
        """B* = dE*/dx (E, 3A, Q, 6) from B (E, 3A, K, 6)."""
        Bs = np.einsum("veqk,emkv->emqv", self.M, B)
        for v, s, X in self._cross:
            Bs[..., v] += np.einsum("eqk,emk->emq", X, B[..., s])
        return Bs

    # ------------------------------------------------------------ strain output
    def material_points(self, elements, points) -> "AssumedMaterialPoints":
        """As MeshKernels', plus the points' parametric coordinates and the same in-plane points on
        the rule's two layers chi = +-c (for the bending part of :meth:`strain_at`)."""
        mp = super().material_points(elements, points)
        pts = np.atleast_2d(np.asarray(points, float))
        c = self.rule.points[0, -1]
        lay = super().material_points(np.r_[mp.elements, mp.elements], np.r_[np.c_[pts[:, :-1], 0 * pts[:, -1] + c],
                                                                            np.c_[pts[:, :-1], 0 * pts[:, -1] - c]])
        return AssumedMaterialPoints(mp.elements, mp.N, mp.G, pts, lay)

    def strain_at(self, q, elements, points=None) -> np.ndarray:
        """The assumed Green-Lagrange strain (P, 3, 3) at material points (``(elements, points)`` or
        :meth:`material_points`), local shell frame; see the module docstring."""
        if self.kirchhoff_bending and self.kirchhoff_bending != "dkt":
            raise NotImplementedError("strain output of the kirchhoff_bending candidate is not implemented")
        mp = elements if isinstance(elements, AssumedMaterialPoints) else self.material_points(elements, points)
        if self.shear_tying:
            raise NotImplementedError("strain output of the tied-shear candidate (shear_tying) is not "
                                      "implemented: it is a rejected candidate (spurious modes), for the study only")
        x = self._element_vectors(q)

        def compatible(m):
            F = np.einsum("pai,paj->pij", x[m.elements], m.G)
            return voigt_strain(0.5 * (F.swapaxes(-1, -2) @ F - np.eye(3)))
        Ev = compatible(mp)
        n = len(mp.elements)
        lay = compatible(mp.layers)
        Ep, Em = lay[:n], lay[n:]
        chi, c = mp.points[:, -1], self.rule.points[0, -1]
        els, inv = np.unique(mp.elements, return_inverse=True)                 # only the points' elements
        xu = self._element_vectors(self._displacement(q, None))[els]           # displacements: exact small strains
        H = np.einsum("eai,ekaJ->ekiJ", xu, self._Gall[els])
        RH = self._F0all[els].swapaxes(-1, -2) @ H
        Eall = voigt_strain(0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H))   # (e, K, 6)
        nQ = self.dV.shape[1]
        Qp = nQ // 2
        mean = (Eall[:, :Qp] + Eall[:, Qp:nQ]) / 2                             # (e, Qp, 6)
        for v, (degree, fit) in self._fits.items():
            coef = np.einsum("emp,ep->em", fit[els], mean[..., v])
            fitted = np.einsum("pm,pm->p", _monomials(mp.points, degree), coef[inv])
            Ev[:, v] = fitted + chi / c * (Ep[:, v] - Em[:, v]) / 2
        if self.kirchhoff_bending == "dkt":
            self._dkt_strain(Ev, Eall, els, inv, mp, fitted={v: Ev[:, v] - chi / c * (Ep[:, v] - Em[:, v]) / 2
                                                                for v in SHEAR})
        if self.membrane_tying:
            k, coef, E2 = self._regge
            S = np.zeros((3, 2, 2))
            S[0, 0, 0] = S[1, 1, 1] = 1.0
            S[2, 0, 1] = S[2, 1, 0] = 1.0
            Ecov = np.einsum("pm,bij,pmbsk,pks->pij", _monomials(mp.points, k), S, coef[els][inv],
                             Eall[inv][..., list(MEMBRANE)])
            Ti = np.linalg.inv(self._point_T(mp, E2))
            Eloc = np.einsum("pia,pij,pjb->pab", Ti, Ecov, Ti)
            for o, v in enumerate(MEMBRANE):
                a, b = ((0, 0), (1, 1), (0, 1))[o]
                Ev[:, v] = (2 if o == 2 else 1) * Eloc[:, a, b] + chi / c * (Ep[:, v] - Em[:, v]) / 2
        if self.thickness_tying:
            L = mp.points[:, :3]
            zp = np.einsum("pa,pa->p", L, Eall[inv, nQ:nQ + 3, THICKNESS])
            zm = np.einsum("pa,pa->p", L, Eall[inv, nQ + 3:nQ + 6, THICKNESS])
            Ev[:, THICKNESS] = (zp + zm) / 2 + chi / c * (zp - zm) / 2
        return from_voigt_stress(Ev * np.array([1, 1, 1, 0.5, 0.5, 0.5]))

    def _dkt_fraction(self) -> np.ndarray:
        """Per element (E,): the P1 shear's fraction ``dkt_shear`` beside the tied one."""
        f = float(self.dkt_shear)
        if not 0.0 <= f < 1.0:
            raise ValueError(f"dkt_shear must lie in [0, 1), got {self.dkt_shear!r}")
        return np.full(self.nE, f)

    def _point_T(self, mp, E2) -> np.ndarray:
        """:meth:`_mid_surface_T` (P, 2, 2) at material points (each of its own element)."""
        el = mp.elements
        _, ders = self.element.tabulate(np.c_[mp.points[:, :-1], np.zeros(len(el))])   # the mid-surface's
        Gx = np.einsum("pbj,pba->paj", np.einsum("vpb,pvj->pbj", ders, self.D[el]), self.T[el])
        J0, _, _, R = reference_metric(self._element_vectors(self.mesh.q0)[el], Gx[:, None], self.director[el])
        return np.einsum("pji,pjk,plk->pil", R[:, 0, :, :2], J0[:, 0], E2[el])

    def _dkt_strain(self, Ev, Eall, els, inv, mp, fitted) -> None:
        """Add the "dkt" bending correction (and the tied shear, with ``dkt_shear``) to the strain
        Ev (P, 6) at material points, in place; as :meth:`_bending_dkt` at the rule's points."""
        Gn, dL, E2 = self._dkt_maps
        el = mp.elements
        g = np.einsum("enilk,ekl->eni", Gn[els], Eall[..., [4, 3]])[inv]      # (P, 6, 2) straight comps
        L = mp.points[:, :3]
        dLp = dL[el]                                                          # (P, 3, 2)
        edges = [(1, 2), (2, 0), (0, 1)]
        dN = np.concatenate([(4 * L - 1)[:, :, None] * dLp,
                             np.stack([4 * (L[:, a, None] * dLp[:, b] + L[:, b, None] * dLp[:, a])
                                       for a, b in edges], axis=1)], axis=1)  # (P, 6, 2)
        Nv = np.concatenate([L * (2 * L - 1), np.stack([4 * L[:, a] * L[:, b] for a, b in edges], axis=1)], axis=1)
        Ti = np.linalg.inv(self._point_T(mp, E2))
        Kl = np.einsum("pia,pij,pjb->pab", Ti, np.einsum("pni,pnj->pij", g, dN), Ti)
        z = mp.points[:, -1] / np.linalg.norm(self.D[el, 3], axis=-1)
        Ev[:, 0] -= z * Kl[:, 0, 0]
        Ev[:, 1] -= z * Kl[:, 1, 1]
        Ev[:, 5] -= z * (Kl[:, 0, 1] + Kl[:, 1, 0])
        if self.dkt_shear is not None:
            f = self._dkt_fraction()[el]
            gl = np.einsum("pia,pi->pa", Ti, np.einsum("pn,pni->pi", Nv, g))  # local (x: xz, y: yz)
            for v, a in ((4, 0), (3, 1)):
                Ev[:, v] += (1 - f) * (gl[:, a] - fitted[v])

    def nodal_strain(self, q, chi: float = 0.0) -> np.ndarray:
        """The assumed strain (E, n_nodes_per_element, 3, 3) at each element's nodes, layer ``chi``
        (not continuous across elements: the P1 membrane field is element-wise)."""
        pts = self.element.node_points().copy()
        pts[:, -1] = chi
        el = np.repeat(np.arange(self.nE), len(pts))
        E = self.strain_at(q, el, np.tile(pts, (self.nE, 1)))
        return E.reshape(self.nE, len(pts), 3, 3)

    # ------------------------------------------------------------ extended points
    def _state_all(self, q, u):
        """F and Voigt strain (engineering shears) at the rule's and the tying points (E, K, ...)."""
        x = self._element_vectors(self._displacement(q, u))                    # (E, A, 3)
        H = np.einsum("eai,ekaJ->ekiJ", x, self._Gall)                         # (E, K, 3, 3)
        F = self._F0all + H
        self._check(F[:, :self.dV.shape[1]])                                   # names element and rule point
        RH = self._F0all.swapaxes(-1, -2) @ H
        E = 0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H)
        return F, voigt_strain(E)

    def _B_all(self, F):
        """dE_voigt/dx (E, 3A, K, 6) at all points."""
        B = (np.einsum("ekiv,ekav->eaikv", F[..., VOIGT_I], self._Gall[..., VOIGT_J])
             + np.einsum("ekiv,ekav->eaikv", F[..., VOIGT_J], self._Gall[..., VOIGT_I])) * VOIGT_HALF
        return B.reshape(self.nE, 3 * self.nA, *B.shape[3:])

    def assumed_strain(self, q=None, *, u=None) -> np.ndarray:
        """E* in Voigt form with engineering shears (E, Q, 6) at the rule's points."""
        return self._star(self._state_all(q, u)[1])

    def _compiled_force(self) -> bool:
        """Whether force and energy take the compiled pass (:mod:`exudyn_ancf_tri.kernels.compiled_assumed`)."""
        if self.assumed_backend == "numpy":
            return False
        from exudyn_ancf_tri.kernels import compiled
        return compiled.available()

    def strain_energy(self, q=None, *, u=None) -> float:
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_strain_energy
            return assumed_strain_energy(self, self._displacement(q, u))
        Ev = self.assumed_strain(q, u=u)
        return float(0.5 * np.einsum("eq,eqi,ij,eqj->", self.dV, Ev, self.C, Ev))

    def _stress_tilde(self, Ev, Edot=None, eta: float = 0.0):
        """S~ (E, K, 6) = sum_q M[q, k] dV_q S*_q with S* = C E* (+ eta C0 Edot*), Voigt."""
        Sq = self._star(Ev) @ self.C
        if Edot is not None:
            Sq = Sq + eta * (self._star(Edot) @ self.reference_tangent)
        return self._star_transpose(Sq * self.dV[..., None])

    def _force(self, F, Ev, Edot=None, eta: float = 0.0):
        St = self._stress_tilde(Ev, Edot, eta)                                 # (E, K, 6)
        B = self._B_all(F)
        return -np.einsum("emkv,ekv->em", B, St).reshape(self.nE, self.nA, 3), St, B

    def elastic_force(self, q=None, *, u=None, out=None) -> np.ndarray:
        """Q_s = -dU/dq (n,) [N] of the assumed-strain energy; ``out`` as in MeshKernels (the
        compiled pass then allocates nothing that scales with the mesh)."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_elastic_force
            return assumed_elastic_force(self, self._displacement(q, u), out=out)
        Q = self._scatter(self._force(*self._state_all(q, u))[0])
        if out is not None:
            out[...] = Q
            return out
        return Q

    def _tangent(self, force, St, B, Bdot=None, eta: float = 0.0):
        """(Q, K, D): material B*^T C B* dV, geometric S~ part, viscous eta B*^T C0 Bdot* dV and
        D = eta B*^T C0 B* dV (Bdot: strain operator of Fdot at all points, or None)."""
        Bs = self._star_operator(B)                                            # B* (E, 3A, Q, 6)
        CB = (Bs @ self.C) * self.dV[:, None, :, None]
        Kmat = np.einsum("emqv,enqv->emn", Bs, CB)
        S = from_voigt_stress(St)                                             # (E, K, 3, 3), dV in
        Kgeo = np.einsum("ekaI,ekIJ,ekbJ->eab", self._Gall, S, self._Gall)
        Ke = Kmat + self._expand(Kgeo)
        if Bdot is None:
            return self._scatter(force), self._assemble(Ke), None
        C0B = CB if np.array_equal(self.C, self.reference_tangent) else \
            (Bs @ self.reference_tangent) * self.dV[:, None, :, None]
        Bds = self._star_operator(Bdot)
        Ke = Ke + eta * np.einsum("emqv,enqv->emn", C0B, Bds)
        return self._scatter(force), self._assemble(Ke), self._assemble(eta * np.einsum("emqv,enqv->emn", Bs, C0B))

    def force_and_tangent(self, q=None, *, u=None) -> tuple[np.ndarray, sp.csr_matrix]:
        """(Q_s, K = -dQ_s/dq csr in the kernels' fixed pattern) of the assumed-strain energy."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_force_and_tangent
            return assumed_force_and_tangent(self, self._displacement(q, u))
        return self._tangent(*self._force(*self._state_all(q, u)))[:2]

    # ------------------------------------------------ Kelvin-Voigt damping on the assumed strains
    def _rates(self, F, v):
        """Fdot (E, K, 3, 3) and Edot = sym(F^T Fdot) in Voigt form (E, K, 6) from velocities v (n,)."""
        Fd = np.einsum("eai,ekaJ->ekiJ", self._element_vectors(v), self._Gall)
        FtFd = F.swapaxes(-1, -2) @ Fd
        return Fd, voigt_strain(0.5 * (FtFd + FtFd.swapaxes(-1, -2)))

    def viscoelastic_force(self, q=None, *, u=None, v, eta: float) -> np.ndarray:
        """Elastic plus Kelvin-Voigt force with the assumed strain rate Edot* = M Edot (the same
        fixed map as E*): S* = C E* + eta C0 Edot*, zero for any rigid velocity field."""
        F, Ev = self._state_all(q, u)
        return self._scatter(self._force(F, Ev, self._rates(F, v)[1], eta)[0])

    def viscoelastic_force_and_tangents(self, q=None, *, u=None, v, eta: float):
        """(Q, K = -dQ/dq, D = -dQ/dv) of :meth:`viscoelastic_force`, the kernels' fixed pattern."""
        F, Ev = self._state_all(q, u)
        Fd, Edot = self._rates(F, v)
        force, St, B = self._force(F, Ev, Edot, eta)
        return self._tangent(force, St, B, self._B_all(Fd), eta)


@dataclass(frozen=True)
class AssumedMaterialPoints(MaterialPoints):
    """:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MaterialPoints` plus parametric points (P, 4) and the
    material points of the same in-plane points on the layers +c, -c (2P)."""
    points: np.ndarray = None
    layers: MaterialPoints = None


#: remedy names for the studies: name -> keyword arguments of AssumedStrainKernels
REMEDIES = {
    "am1": dict(membrane_degree=1),
    "ams1": dict(membrane_degree=1, project_shear=True),
    "ansz": dict(thickness_tying=True),
    "ansz-am1": dict(thickness_tying=True, membrane_degree=1),
    "ansz-ams1": dict(thickness_tying=True, membrane_degree=1, project_shear=True),
    # rejected candidate (kept for the comparison in validation/obstacle_course.py): bending from the
    # mid-surface curvature; cylinder 8x8 FNMC 0.905, but non-conforming (pure-bending energy 0.81,
    # Scordelis-Lo 16x16 1.143): do not use
    "ansz-kb": dict(thickness_tying=True, kirchhoff_bending=True),
    "ansz-ams1-kb": dict(thickness_tying=True, membrane_degree=1, project_shear=True, kirchhoff_bending=True),
    # candidate: only the zero-mean (higher-order) part of the curvature from the mid-surface
    "ansz-kbd": dict(thickness_tying=True, kirchhoff_bending="deviatoric"),
    "ansz-ams1-kbd": dict(thickness_tying=True, membrane_degree=1, project_shear=True, kirchhoff_bending="deviatoric"),
    # candidate: P0 transverse shear (frees the cubic mid-surface from the linear director) with P1
    # membrane: spurious zero-energy modes (25 free / 19 supported on the patch mesh): do not use
    "ansz-am1-s0": dict(thickness_tying=True, membrane_degree=1, shear_degree=0),
    # candidate: P1 membrane, stabilized P0 shear (beta = t^2 / (t^2 + 0.1 h^2) on the P1 part)
    "ansz-am1-sst": dict(thickness_tying=True, membrane_degree=1, shear_degree=1, shear_stabilization=0.1),
    # stabilized P0 membrane and shear: the P1 fields' deviation from the element mean enters at a
    # fixed fraction 0.1 (FNMC cylinder 8x8 0.897, hemisphere 0.992, roof 1.008; fraction 0.2 / 0.05:
    # cylinder 0.887 / 0.906, twisted-out 4x4 1.013 / 1.021; SNQ: too soft, cylinder 8x8 1.27)
    "ansz-ams1-st": dict(thickness_tying=True, membrane_degree=1, project_shear=True, higher_order_fraction=0.1),
    # the same for SNQ (its quadratic director needs more of the P1 part): fraction 0.5 (SNQ 8x8 cylinder
    # 1.008, hemisphere 0.963, roof 1.006; 0.4 / 0.6: cylinder 1.027 / 0.992, hemisphere 0.976 / 0.950)
    "ansz-ams1-st5": dict(thickness_tying=True, membrane_degree=1, project_shear=True, higher_order_fraction=0.5),
    # rejected candidate: MITC3-like tied transverse shear (3 per element): spurious modes like P0
    # (25 free / 19 supported on the patch mesh); with 0.1 of the compatible shear stable, but soft
    "ansz-am1-mitc": dict(thickness_tying=True, membrane_degree=1, shear_tying=True),
    "ansz-am1-mitc1": dict(thickness_tying=True, membrane_degree=1, shear_tying=0.1),
    # Regge-interpolated membrane strain (the tangential strains at the edges' Gauss points and the
    # element means tied; Neunteufel-Schoeberl 2021), P1 shear: SNQ-RM's remedy (SNQ 8x8 cylinder 0.953,
    # hemisphere 0.969, roof 0.997); on FNMC / TN1Q spurious modes (FNMC 32 free / 26 supported on the
    # patch mesh: its centre-node bubbles; TN1Q 12 / 6) and no gain
    "ansz-rm-s1": dict(thickness_tying=True, shear_degree=1, membrane_tying=True),
    # the same with the degree-2 Regge field (Neunteufel-Schoeberl's order for cubic displacements):
    # stable on FNMC / TN1Q, but the -AS variants' numbers (cylinder 8x8 0.847 / 0.839)
    "ansz-rm2-s1": dict(thickness_tying=True, shear_degree=1, membrane_tying=2),
    # candidate: DKT-like curvature (the gradient of a tied P2 interpolant of the shear corrects the
    # director's bending strain: in a flat plate DKT's curvature of the cubic mid-surface); conforming,
    # pure bending exact, no spurious modes; cylinder 8x8 FNMC 0.848 -> 0.857, TN1Q 0.843 -> 0.850
    "ansz-ams1-kt": dict(thickness_tying=True, membrane_degree=1, project_shear=True, kirchhoff_bending="dkt"),
    # candidate: and the shear from the same tied interpolant (0.1 of the P1 shear beside it): no gain
    "ansz-ams1-ktt": dict(thickness_tying=True, membrane_degree=1, project_shear=True, kirchhoff_bending="dkt",
                          dkt_shear=0.1),
    # candidate: kt with the stabilized P0 shear (sst, alpha 0.3)
    "ansz-am1-sst3-kt": dict(thickness_tying=True, membrane_degree=1, shear_degree=1, shear_stabilization=0.3,
                             kirchhoff_bending="dkt"),
    # candidate: kt with the stabilized P0 membrane and shear at the fraction 0.05 (inverts an element
    # in the 1-s Sec. 9.3 pendulum at 0.11 s, as st does)
    "ansz-ams1-st05-kt": dict(thickness_tying=True, membrane_degree=1, project_shear=True, higher_order_fraction=0.05,
                              kirchhoff_bending="dkt"),
    # not a remedy, a bound: the fewest constraints of the projected fields (P0 membrane and P0 shear)
    # with the DKT curvature; spurious modes (FNMC: a mechanism)
    "ansz-am0-s0-kt": dict(thickness_tying=True, membrane_degree=0, shear_degree=0, kirchhoff_bending="dkt"),
}


def remedy_kernels(mesh, material, name: str, rule=None) -> AssumedStrainKernels:
    """Kernels of a named remedy (:data:`REMEDIES`)."""
    return AssumedStrainKernels(mesh, material, rule, remedy=name)
