"""The assumed-strain kernels' laws beyond one constant tangent: a laminate's ply-wise points and
strain-dependent (hyperelastic) laws, on the numpy path.

A remedy's assumed strain is built on the element's own rule, in-plane points x two layers
chi = +-c, and is linear in chi (a mid-surface field plus chi / c times a bending part, as the
strain output evaluates it at any point). A laminate keeps the element's in-plane points but takes
its own thickness points inside the plies (:func:`~exudyn_ancf_tri.kernels.layered.layered_rule`):
the map is built on the element's two-layer rule (through :class:`MapView`, which gives the
strategies that rule's tables) and carried to the laminate's points by the exact linear
interpolation in chi (:func:`thickness_interpolation`), E*(p, chi) = (1 + chi / c) / 2 E*(p, +c) +
(1 - chi / c) / 2 E*(p, -c). One ply with the element's two points is the element's own map.

:class:`AssumedLaw` evaluates S*_q, the energy density and the tangent at the rule's points for
the three kinds of law: "constant" (S = C E, one 6 x 6), "pointwise" (a laminate bound to the
points: one tangent C_q per point) and "strain" (a law such as NeoHookean / MooneyRivlin:
S*_q = law.stress(E*_q), tangent law.tangent_voigt(E*_q); det(I + 2 E*) <= 0 raises
MaterialInversionError naming the element and the point).
"""
from __future__ import annotations

import numpy as np

from exudyn_ancf_tri.core.materials.hyperelastic import MaterialInversionError
from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress, to_voigt
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError, det3, reference_metric, shape_gradients
from exudyn_ancf_tri.kernels.point_output import constant_tangent

#: Voigt strain (engineering shears) -> tensor components
_HALF_SHEAR = np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.5])


def strain_tensor(Ev: np.ndarray) -> np.ndarray:
    """Green-Lagrange tensors (..., 3, 3) from Voigt strains (..., 6) with engineering shears."""
    return from_voigt_stress(Ev * _HALF_SHEAR)


def apply_tangent(C: np.ndarray, X: np.ndarray) -> np.ndarray:
    """X C for Voigt rows X (E, Q, 6) or (E, m, Q, 6) and C (6, 6) or per point (E, Q, 6, 6); C symmetric."""
    if C.ndim == 2:
        return X @ C
    if X.ndim == 3:
        return np.einsum("eqw,eqvw->eqv", X, C)
    return np.einsum("emqw,eqvw->emqv", X, C)


class AssumedLaw:
    """The law at the assumed-strain kernels' rule points (E, Q): ``kind`` "constant" (``C`` (6, 6)),
    "pointwise" (``C`` (E, Q, 6, 6), e.g. a bound laminate) or "strain" (``C`` None: the tangent
    depends on E*). ``where(e, q)`` names a point for messages."""

    def __init__(self, law, shape: tuple, where):
        self.law, self.where = law, where
        per_point = getattr(law, "reference_tangents", None)
        if per_point is not None and hasattr(law, "index"):
            C = np.asarray(per_point, float)
            if C.shape != tuple(shape) + (6, 6):
                raise ValueError(f"{type(law).__name__}: tangents at the kernels' {tuple(shape)} points expected, "
                                 f"got shape {C.shape}")
            self.kind, self.C = "pointwise", C
            return
        C = constant_tangent(law)
        if C is not None:
            self.kind, self.C = "constant", C
            return
        for name in ("stress", "energy_density", "tangent_voigt"):
            if not callable(getattr(law, name, None)):
                raise TypeError(f"{type(law).__name__} is no material law for the assumed-strain kernels "
                                f"(needs {name}(E))")
        self.kind, self.C = "strain", None

    def _call(self, what: str, Ev: np.ndarray):
        try:
            return getattr(self.law, what)(strain_tensor(Ev))
        except MaterialInversionError as err:
            idx = err.index
            place = self.where(*idx[:2]) if len(idx) >= 2 else "a rule point"
            raise MaterialInversionError(
                f"{type(self.law).__name__} on the assumed strains: det C* = det(I + 2 E*) = {err.detC:.6g} <= 0 "
                f"(the assumed strain E* is no deformation: J* not positive) at {place}; "
                f"law's message: {err}", index=idx, detC=err.detC) from err

    def stress(self, Ev: np.ndarray) -> np.ndarray:
        """S* (E, Q, 6) Voigt tensor components [Pa] from E* (E, Q, 6) (engineering shears)."""
        if self.kind == "strain":
            return to_voigt(self._call("stress", Ev))
        return apply_tangent(self.C, Ev)

    def energy(self, Ev: np.ndarray, dV: np.ndarray) -> float:
        """sum_q dV_q psi(E*_q) [J]."""
        if self.kind == "strain":
            return float(np.sum(dV * self._call("energy_density", Ev)))
        return float(0.5 * np.sum(dV * np.einsum("eqv,eqv->eq", Ev, apply_tangent(self.C, Ev))))

    def tangent(self, Ev: np.ndarray) -> np.ndarray:
        """dS*/dE* (6, 6) or (E, Q, 6, 6) at E* (E, Q, 6)."""
        if self.kind == "strain":
            return np.asarray(self._call("tangent_voigt", Ev), float)
        return self.C


class MapView:
    """The kernels seen through another rule (the element's two-layer rule under a laminate's):
    ``rule``, ``G`` (E, Q, A, 3), ``F0`` (E, Q, 3, 3), ``dV`` (E, Q) at that rule's points; every
    other attribute is the kernels' own. What :class:`~.fields.FixedMap` and the strategies read."""

    def __init__(self, kern, rule):
        _, Gx = shape_gradients(kern.element, rule.points, kern.D, kern.T)
        _, det0, G, F0 = reference_metric(kern.x0, Gx, kern.director)
        self._kern, self.rule = kern, rule
        self.G, self.F0 = np.ascontiguousarray(G), np.ascontiguousarray(F0)
        self.dV = rule.weights[None] * kern.volume[:, None] * det0

    def __getattr__(self, name):
        return getattr(self._kern, name)


def thickness_interpolation(map_points: np.ndarray, points: np.ndarray) -> np.ndarray:
    """P (Q, Q2): the assumed strain at ``points`` (Q, nvars) from the one at the two-layer rule's
    ``map_points`` (Q2, nvars), linear in chi between the layers +-c at the same in-plane point."""
    map_points, points = np.asarray(map_points, float), np.asarray(points, float)
    P = np.zeros((len(points), len(map_points)))
    for i, p in enumerate(points):
        same = np.flatnonzero(np.all(np.abs(map_points[:, :-1] - p[:-1]) <= 1e-12, axis=1))
        if len(same) != 2 or not np.isclose(map_points[same[0], -1], -map_points[same[1], -1], rtol=1e-12):
            raise ValueError(f"point {p.tolist()} has no in-plane point of the two-layer rule under it")
        for j in same:
            c = map_points[j, -1]
            P[i, j] = 0.5 * (1.0 + p[-1] * c / (c * c))
    return P


def laminate_map(M: np.ndarray, cross: list, P: np.ndarray):
    """(M (6, E, Q, K), cross) at the laminate's points from the two-layer map's M (6, E, Q2, K) and
    cross terms [(v, s, X (E, Q2, K))] through :func:`thickness_interpolation`'s P (Q, Q2)."""
    Ml = np.ascontiguousarray(np.einsum("lq,veqk->velk", P, M))
    return Ml, [(v, s, np.ascontiguousarray(np.einsum("lq,eqk->elk", P, X))) for v, s, X in cross]


def check_points(kern, F: np.ndarray, rule) -> None:
    """ElementInversionError (naming element and point of ``rule``) where det F <= 0 or F is not
    finite, F (E, Q, 3, 3) at ``rule``'s points (the two-layer rule the map is built on)."""
    with np.errstate(invalid="ignore"):
        det = det3(F)
    bad = ~(det > 0)
    if bad.any():
        e, p = np.argwhere(bad)[0]
        what = "non-finite state" if not np.isfinite(det[e, p]) else f"det F = {det[e, p]:.3g}"
        raise ElementInversionError(
            f"{kern.element.name} element {e} inverted ({what}) at point {p} of the assumed-strain map's rule "
            f"(parametric {np.round(rule.points[p], 4).tolist()}); "
            f"{int(bad.sum())} point(s) in {len(np.unique(np.argwhere(bad)[:, 0]))} element(s)",
            element=int(e), point=int(p), det=float(det[e, p]))
