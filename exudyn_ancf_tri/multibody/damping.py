"""Structural damping laws, pure data (no exudyn): what ``add_plate(..., damping=...)`` takes.

Two laws, each a small frozen dataclass with its coefficients checked on creation:

* :class:`RayleighDamping` ``(alpha, beta)``: the constant matrix D = alpha M + beta K(q0)
  (K at the stress-free reference), generalized force f_d = -D q_t. Linear: it damps rigid
  rotations too (beta K(q0) does not vanish on a rotation velocity away from the reference).
* :class:`KelvinVoigtDamping` ``(eta)``: a viscous second Piola-Kirchhoff stress
  S_v = eta C0 : Edot added to the elastic one (C0 the law's tangent at the reference,
  Edot = sym(F^T Fdot) the Green-Lagrange strain rate), so f_d = -int B(q)^T S_v dV. Frame
  indifferent: any rigid-body velocity gives zero viscous force, at any deformation. At small
  strain it equals Rayleigh's stiffness-proportional part with beta = eta.

Modal damping ratio of a mode of circular frequency omega [rad/s] (small vibrations):
zeta = alpha / (2 omega) + beta omega / 2 (Rayleigh), eta omega / 2 (Kelvin-Voigt).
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
    """Rayleigh damping D = alpha M + beta K(q0), constant; f_d = -D q_t.

    alpha: mass-proportional coefficient [1/s] >= 0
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

    def matrix(self, mass_matrix, stiffness_matrix):
        """alpha M + beta K0 (same type as the inputs, e.g. scipy csr) [N s/m]."""
        return self.alpha * mass_matrix + self.beta * stiffness_matrix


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
