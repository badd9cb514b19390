"""The building blocks of an assumed-strain remedy: the fixed map under construction, the strategy
interface, E_zz tied at the corners and the per-element L2 projection (stabilized or not).

Letters: E element, Q rule point (Qp in-plane points x two layers chi = +-c, layer-major),
K point of the extended set (the rule's, then each strategy's tying points), P material point,
m monomial, v Voigt component (xx, yy, zz, yz, xz, xy; engineering shears).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.kernels.kinematics import reference_metric, shape_gradients

#: Voigt components (xx, yy, zz, yz, xz, xy)
MEMBRANE, SHEAR, THICKNESS = (0, 1, 5), (3, 4), 2


def monomials(points: np.ndarray, degree: int) -> np.ndarray:
    """Phi (P, m): monomials xi^i eta^j, i + j <= degree, at parametric points (P, >= 2)."""
    xi, eta = points[:, 0], points[:, 1]
    return np.stack([xi**i * eta**j for i in range(degree + 1) for j in range(degree + 1 - i)], axis=1)


def layer_bending(nQ: int) -> np.ndarray:
    """(Q, Q): the compatible bending part (E(+c) - E(-c)) / 2 at +-c of the rule's points."""
    I = np.eye(nQ // 2)
    return np.block([[I / 2, -I / 2], [-I / 2, I / 2]])


class FixedMap:
    """The fixed linear map E* = M E (+ cross terms) of one kernel, while the strategies build it.

    G (E, K, A, 3), F0 (E, K, 3, 3): shape-function gradients and reference frames at the extended
    points; M (6, E, Q, K): per Voigt component, the assumed strain at the rule's points from the
    compatible one at all points (identity on the rule's points: compatible by default);
    cross: [(target v, source s, X (E, Q, K))], E*_v += X E_s. ``x0`` (E, A, 3): reference nodal
    vectors. Raises ValueError for a rule that is not in-plane points x two symmetric layers."""

    def __init__(self, kern, x0: np.ndarray):
        pts = kern.rule.points
        nQ = len(pts)
        Qp = nQ // 2
        if nQ % 2 or not np.allclose(pts[:Qp, :-1], pts[Qp:, :-1]) or not np.allclose(pts[:Qp, -1], -pts[Qp:, -1]):
            raise ValueError(f"rule {kern.rule.name!r} is not in-plane points x two symmetric thickness points")
        self.kern, self.x0, self.pts, self.nQ, self.Qp = kern, x0, pts, nQ, Qp
        self.chi = pts[[0, Qp], -1]                                          # the two layers
        self.G, self.F0 = kern.G, kern.F0
        self.M = np.zeros((6, kern.nE, nQ, nQ))
        self.M[:, :, np.arange(nQ), np.arange(nQ)] = 1.0
        self.cross: list = []

    @property
    def nK(self) -> int:
        return self.M.shape[-1]

    def weights(self) -> np.ndarray:
        """W (E, Qp) = dV(p, +c) + dV(p, -c): the in-plane points' weights of a thickness mean."""
        dV = self.kern.dV
        return dV[:, :self.Qp] + dV[:, self.Qp:]

    def append_points(self, tie: np.ndarray):
        """Append tying points (T, 4) to the extended set; pads M and the cross terms with zeros.
        Returns (K0: index of the first new point, J0 (E, T, 3, 3), R (E, T, 3, 3) there)."""
        kern = self.kern
        _, Gx = shape_gradients(kern.element, tie, kern.D, kern.T)
        J0t, _, Gt, Rt = reference_metric(self.x0, Gx, kern.director)
        K0, nT = self.nK, len(tie)
        self.G = np.ascontiguousarray(np.concatenate([self.G, Gt], axis=1))
        self.F0 = np.ascontiguousarray(np.concatenate([self.F0, Rt], axis=1))
        self.M = np.concatenate([self.M, np.zeros(self.M.shape[:3] + (nT,))], axis=-1)
        self.cross = [(v, s, np.pad(X, ((0, 0), (0, 0), (0, K0 + nT - X.shape[-1])))) for v, s, X in self.cross]
        return K0, J0t, Rt


@dataclass
class PointStrains:
    """The strain output's working set at P material points, which the strategies complete in place.

    E (P, 6): Voigt strain (engineering shears), the compatible one until a strategy sets its
    components; the points' distinct (element, in-plane point) pairs: ``pairs`` (U, 4) parametric
    (chi = 0), ``index`` (P,) each point's pair, ``pair_inv`` (U,) each pair's row of ``els``;
    Ep, Em (U, 6): the compatible strain at the pairs on the layers +c, -c; points (P, 4)
    parametric (the last chi); elements (P,); Eall (e, K, 6): strains (exact small strains from
    the displacement) at the extended points of the points' elements ``els`` (e,), ``inv`` (P,)
    maps each point to its row there; nQ: the rule's points; tables: the points' tabulations kept
    between calls (:meth:`table`; None: none kept). A field that does not depend on chi is
    evaluated at the pairs and expanded (:meth:`expand`)."""
    E: np.ndarray
    Ep: np.ndarray
    Em: np.ndarray
    points: np.ndarray
    elements: np.ndarray
    c: float
    Eall: np.ndarray
    els: np.ndarray
    inv: np.ndarray
    nQ: int
    tables: dict | None = None
    index: np.ndarray = None
    pairs: np.ndarray = None
    pair_inv: np.ndarray = None

    def table(self, key, build) -> np.ndarray:
        """A tabulation at these points that depends on the mesh only: ``build()`` on first use,
        then kept with the material points under ``key`` (a strategy's name and its data's id)."""
        if self.tables is None:
            return build()
        if key not in self.tables:
            self.tables[key] = build()
        return self.tables[key]

    def expand(self, mid, slope=None) -> np.ndarray:
        """(P, ...): a field of the pairs (U, ...) at the points, plus chi / c times ``slope`` (U, ...)."""
        out = mid[self.index]
        if slope is not None:
            scale = self.points[:, -1] / self.c
            out += scale.reshape(-1, *(1,) * (out.ndim - 1)) * slope[self.index]
        return out

    def bending(self, v) -> np.ndarray:
        """(P,): the compatible bending part chi / c (E(+c) - E(-c)) / 2 of component v; (P, k)
        for a list of k components."""
        scale = self.points[:, -1] / self.c
        if np.ndim(v):
            scale = scale[:, None]
        return scale * ((self.Ep[:, v] - self.Em[:, v]) / 2)[self.index]

    def mean(self) -> np.ndarray:
        """(e, Qp, 6): the thickness mean of Eall at the rule's in-plane points."""
        Qp = self.nQ // 2
        return (self.Eall[:, :Qp] + self.Eall[:, Qp:self.nQ]) / 2


class Strategy:
    """One part of a remedy (a frozen dataclass): builds its rows of the fixed map and evaluates its
    part of the strain output at any material point. ``components``: the Voigt components whose
    assumed strain it sets (no two parts of a remedy may set the same one)."""

    components: tuple = ()

    def build(self, kern, fmap: FixedMap):
        """Add this part to ``fmap`` (tying points, rows of M, cross terms); returns what
        :meth:`strain` needs of this kernel (or None)."""
        raise NotImplementedError

    def strain(self, kern, data, ps: PointStrains) -> None:
        """Set (or correct) this part's components of ``ps.E`` in place."""
        raise NotImplementedError


@dataclass(frozen=True)
class ThicknessTying(Strategy):
    """E_zz tied at the corner nodes (ANS, Bischoff-Ramm / Betsch-Stein), per thickness layer
    chi = +-c: E*_zz(p, c) = sum_a L_a(p) E_zz(corner a, c), L_a barycentric."""

    @property
    def components(self) -> tuple:
        return (THICKNESS,)

    def build(self, kern, fmap: FixedMap) -> int:
        tie = np.array([[*np.eye(3)[a], c] for c in fmap.chi for a in range(3)])   # (6, 4), layer-major
        K0 = fmap.append_points(tie)[0]
        Qp, L = fmap.Qp, fmap.pts[:fmap.Qp, :3]                               # barycentric = linear L_a
        fmap.M[THICKNESS] = 0.0
        fmap.M[THICKNESS, :, :Qp, K0:K0 + 3] = L
        fmap.M[THICKNESS, :, Qp:, K0 + 3:K0 + 6] = L
        return K0

    def strain(self, kern, K0: int, ps: PointStrains) -> None:
        L = ps.pairs[:, :3]                                                   # once per in-plane point
        zp = np.einsum("ua,ua->u", L, ps.Eall[ps.pair_inv, K0:K0 + 3, THICKNESS])
        zm = np.einsum("ua,ua->u", L, ps.Eall[ps.pair_inv, K0 + 3:K0 + 6, THICKNESS])
        ps.E[:, THICKNESS] = ps.expand((zp + zm) / 2, (zp - zm) / 2)


@dataclass(frozen=True, eq=False)
class ProjectionData:
    """A built projection: degree, fit (E, m, Qp) coefficients from the thickness means at the
    in-plane points, beta (E,) its stabilization (None: the plain L2 projection)."""
    degree: int
    fit: np.ndarray
    beta: np.ndarray | None


@dataclass(frozen=True)
class Projection(Strategy):
    """A Hu-Washizu strain of ``degree`` d per element (discontinuous, condensed) on the Voigt
    ``components``: on the rule's in-plane points p x two layers +-c, E_m(p) = (E(p, +c) +
    E(p, -c)) / 2, E_b(p) = (E(p, +c) - E(p, -c)) / 2, E*(p, +-c) = (P_e E_m)(p) +- E_b(p), with
    P_e = Phi (Phi^T W Phi)^-1 Phi^T W the L2 projection onto the monomials of degree <= d, weights
    W_e(p) = dV(p, +c) + dV(p, -c). d = 0 gives spurious modes.

    ``fraction`` f in (0, 1] (d = 1 only, "st"): a stabilized P0 field, the element mean at full
    stiffness plus f x (P1 fit - mean). A fixed f, not t^2 / h^2: that ratio made the thin
    hemisphere's coarse meshes 25 % too soft; the patch test is untouched (P1 = P0 on constants)."""

    components: tuple = MEMBRANE + SHEAR
    degree: int = 1
    fraction: float | None = None

    def __post_init__(self):
        if self.fraction is not None and not 0.0 < float(self.fraction) <= 1.0:
            raise ValueError(f"fraction must lie in (0, 1], got {self.fraction!r}")

    def beta(self, kern) -> np.ndarray | None:
        """(E,) the P1 part's fraction per element, or None (the plain projection)."""
        return None if self.fraction is None else np.full(kern.nE, float(self.fraction))

    def stabilized(self, fit, W, beta):
        """Stabilized P0 field (on the higher-order part only): the element mean at full stiffness
        plus beta (E,) x (P1 field - mean). In coefficients: beta fit + (1 - beta) (the mean on the
        constant monomial)."""
        if self.degree != 1:
            raise ValueError(f"a stabilized field needs a P1 fit (degree 1), got degree {self.degree}")
        beta = np.asarray(beta, float)[:, None, None]
        mean = np.zeros_like(fit)
        mean[:, 0] = W / W.sum(axis=1, keepdims=True)                         # monomial 0 is the constant
        return beta * fit + (1 - beta) * mean

    def build(self, kern, fmap: FixedMap) -> ProjectionData:
        Qp, degree = fmap.Qp, int(self.degree)
        Phi = monomials(fmap.pts[:Qp], degree)                                # (Qp, m)
        if Phi.shape[1] > Qp:
            raise ValueError(f"degree {degree} needs {Phi.shape[1]} in-plane points, the rule has {Qp}")
        W = fmap.weights()                                                    # (E, Qp)
        A = np.einsum("pm,ep,pn->emn", Phi, W, Phi)
        fit = np.linalg.solve(A, np.einsum("pm,ep->emp", Phi, W))             # (E, m, Qp) coefficients
        beta = self.beta(kern)
        if beta is not None:
            fit = self.stabilized(fit, W, beta)
        P = Phi[None] @ fit                                                   # (E, Qp, Qp)
        I = np.eye(Qp)
        Mm = np.block([[(P + I) / 2, (P - I) / 2], [(P - I) / 2, (P + I) / 2]])   # (E, Q, Q)
        for v in self.components:
            fmap.M[v] = 0.0
            fmap.M[v, :, :, :fmap.nQ] = Mm
        return ProjectionData(degree, fit, beta)

    def strain(self, kern, data: ProjectionData, ps: PointStrains) -> None:
        v = list(self.components)
        coef = np.einsum("emp,epv->emv", data.fit[ps.els], ps.mean()[..., v])     # (e, m, k) per element
        phi = ps.table(("pair monomials", data.degree), lambda: monomials(ps.pairs, data.degree))   # (U, m)
        fitted = np.einsum("um,umv->uv", phi, coef[ps.pair_inv])
        ps.E[:, v] = ps.expand(fitted, (ps.Ep[:, v] - ps.Em[:, v]) / 2)


# ------------------------------------------------------------ the straight triangle's frame
def straight_frame(mesh):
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


def mid_surface_T(kern, bary, E2) -> np.ndarray:
    """T = R^T J0 E2^T (E, P, 2, 2) on the mid-surface (chi = 0) at barycentric points (P, 3):
    the local shell frame's components of the straight plane's axes mapped onto the reference;
    covariant components on the straight triangle are g_cov = T^T g_loc, E_cov = T^T E_loc T.
    Taken on the mid-surface for both thickness layers: the layers' own T differ by 1 +- z / R,
    which would turn the thickness mean into a spurious bending part."""
    _, Gx = shape_gradients(kern.element, np.c_[bary, np.zeros(len(bary))], kern.D, kern.T)
    J0, _, _, R = reference_metric(kern.x0, Gx, kern.director)
    return np.einsum("epji,epjk,elk->epil", R[..., :2], J0, E2)


def point_T(kern, elements, points, E2) -> np.ndarray:
    """:func:`mid_surface_T` (P, 2, 2) at material points (``elements`` (P,), parametric
    ``points`` (P, 4), each of its own element)."""
    el = elements
    _, ders = kern.element.tabulate(np.c_[points[:, :-1], np.zeros(len(el))])   # the mid-surface's
    Gx = np.einsum("pbj,pba->paj", np.einsum("vpb,pvj->pbj", ders, kern.D[el]), kern.T[el])
    J0, _, _, R = reference_metric(kern.x0[el], Gx[:, None], kern.director[el])
    return np.einsum("pji,pjk,plk->pil", R[:, 0, :, :2], J0[:, 0], E2[el])
