"""Structural damping laws, pure data (no exudyn): what ``add_plate(..., damping=...)`` takes.

Two laws, each a small frozen dataclass with its coefficients checked on creation:

* :class:`KelvinVoigtDamping` ``(eta)``: a viscous second Piola-Kirchhoff stress
  S_v = eta C0 : Edot added to the elastic one (C0 the law's tangent at the reference,
  Edot = sym(F^T Fdot) the Green-Lagrange strain rate), so f_d = -int B(q)^T S_v dV. Frame
  indifferent: any rigid-body velocity gives zero viscous force, at any deformation and rotation.
  Its velocity tangent -df_d/dq_t = eta int B(q)^T C0 B(q) dV is eta times the current material
  tangent; at the stress-free reference it is eta K(q0).
* :class:`RayleighDamping` ``(alpha, beta)``: alpha M + beta K. The mass-proportional part is the
  constant matrix alpha M, f = -alpha M q_t (it damps absolute velocities: rigid motion too, like
  a surrounding fluid). The stiffness-proportional part is the Kelvin-Voigt stress with
  eta = beta: beta K(q0) q_t at the reference (the classical Rayleigh term, the same modal ratios)
  and beta times the current material tangent away from it, so it does not damp rigid rotations.

Why not the constant beta K(q0) (the law before): on a thin plate K(q0) holds the membrane and
thickness stiffness, (L/h)^2 times the bending one, in the reference directions; once the plate
turns by about h/L, beta K(q0) q_t reads that rotation as a membrane strain rate. A steel
cantilever plate 0.5 x 0.2 x 0.002 m released from a tip deflection of 0.04 / 0.38 / 1.55 % of L
with beta set for 2 % at f1 decayed at 0.020 / 0.038 / 0.047 with the constant matrix, and at
0.0200 at all three with this law (tests/test_damping.py).

Modal damping ratio of a mode of circular frequency omega [rad/s] (small vibrations):
zeta = alpha / (2 omega) + beta omega / 2 (Rayleigh), eta omega / 2 (Kelvin-Voigt).
For large rigid motion (a spinning or flying body) use Kelvin-Voigt alone (or alpha = 0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _check_coefficient(name: str, value: float) -> float:
    v = float(value)
    if not np.isfinite(v) or v < 0:
        raise ValueError(f"damping coefficient {name} must be finite and >= 0, got {value!r}")
    return v


@dataclass(frozen=True)
class RayleighDamping:
    """Rayleigh damping alpha M + beta K: f_d = -alpha M q_t (constant) plus the Kelvin-Voigt
    stress with eta = beta (beta K(q0) q_t at the reference; frame indifferent: no force from
    rigid rotations). So ``RayleighDamping(0, beta)`` is ``KelvinVoigtDamping(beta)``; for a ratio
    zeta at frequency f: beta = zeta / (pi f).

    alpha: mass-proportional coefficient [1/s] >= 0 (damps rigid motion too)
    beta:  stiffness-proportional coefficient [s] >= 0
    """
    alpha: float = 0.0
    beta: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "alpha", _check_coefficient("alpha", self.alpha))
        object.__setattr__(self, "beta", _check_coefficient("beta", self.beta))

    def damping_ratio(self, omega: float) -> float:
        """Modal damping ratio zeta = alpha / (2 omega) + beta omega / 2 at omega [rad/s]."""
        return self.alpha / (2 * omega) + self.beta * omega / 2

    @classmethod
    def from_modal_ratios(cls, omega1: float, zeta1: float, omega2: float, zeta2: float) -> "RayleighDamping":
        """The (alpha, beta) giving damping ratios zeta1, zeta2 at omega1 != omega2 [rad/s]."""
        if not (omega1 > 0 and omega2 > 0 and omega1 != omega2):
            raise ValueError(f"need two different positive frequencies, got {omega1!r}, {omega2!r}")
        A = np.array([[1 / (2 * omega1), omega1 / 2], [1 / (2 * omega2), omega2 / 2]])
        alpha, beta = np.linalg.solve(A, [zeta1, zeta2])
        return cls(alpha, beta)

    @property
    def coefficients(self) -> tuple[float, float]:
        """(alpha [1/s], eta [s]): the mass-proportional coefficient and the viscosity of the
        Kelvin-Voigt stress that carries the stiffness-proportional part (eta = beta)."""
        return (self.alpha, self.beta)


@dataclass(frozen=True)
class KelvinVoigtDamping:
    """Kelvin-Voigt material damping: S_v = eta C0 : Edot added to the elastic stress.

    eta: retardation time [s] >= 0 (S_v / stress-per-strain-rate); modal ratio eta omega / 2.
    """
    eta: float

    def __post_init__(self):
        object.__setattr__(self, "eta", _check_coefficient("eta", self.eta))

    def damping_ratio(self, omega: float) -> float:
        """Small-strain modal damping ratio eta omega / 2 at omega [rad/s]."""
        return self.eta * omega / 2

    @property
    def coefficients(self) -> tuple[float, float]:
        """(alpha [1/s], eta [s]) = (0, eta): no mass-proportional part."""
        return (0.0, self.eta)


DAMPING_LAWS = (RayleighDamping, KelvinVoigtDamping)


def damping_laws(damping) -> tuple:
    """``damping`` (None, one law or a sequence of laws) as a tuple of laws; anything else
    is a TypeError naming what was given."""
    if damping is None:
        return ()
    laws = tuple(damping) if isinstance(damping, (list, tuple)) else (damping,)
    for law in laws:
        if not isinstance(law, DAMPING_LAWS):
            raise TypeError(f"damping must be RayleighDamping, KelvinVoigtDamping or a list of them, "
                            f"got {law!r}")
    return laws


def damping_coefficients(laws) -> tuple[float, float]:
    """(alpha [1/s], eta [s]) of a tuple of laws (from :func:`damping_laws`): the summed
    mass-proportional coefficient (f = -alpha M q_t) and the summed viscosity of the Kelvin-Voigt
    stress (Kelvin-Voigt's eta plus Rayleigh's beta)."""
    pairs = [law.coefficients for law in laws]
    return float(sum(a for a, _ in pairs)), float(sum(e for _, e in pairs))
