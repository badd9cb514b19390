"""Constitutive laws, kept apart from the kernels.

A law maps the Green-Lagrange strain E (..., 3, 3) to the second Piola-Kirchhoff
stress S (..., 3, 3), gives the strain-energy density psi(E) [J/m^3] and the
material tangent dS/dE in Voigt form (6 x 6, or one per point for a strain-dependent
law; order xx, yy, zz, yz, xz, xy, engineering shear strains). The kernels use only these three methods, so another
hyperelastic law needs only a new class with the same methods.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.core.materials.voigt import VOIGT, from_voigt_stress, to_voigt, voigt_strain

def check_positive(**values) -> None:
    for name, v in values.items():
        if not np.isfinite(v) or v <= 0:
            raise ValueError(f"{name} must be positive and finite, got {v!r}")


#: Poisson ratio from which the 3D law warns (volumetric locking; (1-nu)^2/(1-2nu) = 3.0 at 0.45)
NEARLY_INCOMPRESSIBLE = 0.45


@dataclass(frozen=True)
class SaintVenantKirchhoff:
    """Saint Venant-Kirchhoff law S = lambda tr(E) I + 2 mu E.

    youngs_modulus E [Pa] > 0, poisson_ratio nu in (-1, 0.5), density rho [kg/m^3] > 0.
    nu >= :data:`NEARLY_INCOMPRESSIBLE` warns: this 3D law locks volumetrically in the thin
    direction of a shell (bending up to (1-nu)^2/(1-2nu) times too stiff: 125 at nu = 0.499);
    PlaneStressCorrectedSVK does not.
    """
    youngs_modulus: float
    poisson_ratio: float
    density: float

    def __post_init__(self):
        check_positive(youngs_modulus=self.youngs_modulus, density=self.density)
        nu = self.poisson_ratio
        if not (np.isfinite(nu) and -1.0 < nu < 0.5):
            raise ValueError(f"poisson_ratio must lie in (-1, 0.5), got {nu!r}")
        if type(self) is SaintVenantKirchhoff and nu >= NEARLY_INCOMPRESSIBLE:
            import warnings
            from exudyn_ancf_tri.core.materials.poisson import poisson_stiffening, poisson_strip_ratio
            w_svk, w_corr = poisson_strip_ratio(nu)
            warnings.warn(f"poisson_ratio {nu!r} is nearly incompressible for the 3D SaintVenantKirchhoff law "
                          f"(lambda/mu = {2 * nu / (1 - 2 * nu):.3g}): shells lock volumetrically through the "
                          f"thickness, bending {1 / w_svk:.2f} times too stiff on the cantilever strip of "
                          f"validation/locking.py (w/w_beam {w_svk:.2f}) and up to (1-nu)^2/(1-2nu) = "
                          f"{poisson_stiffening(nu):.3g} times where the thickness strain is held; use "
                          f"PlaneStressCorrectedSVK(E, nu, rho) (w/w_beam {w_corr:.2f})", stacklevel=3)

    @property
    def lame(self) -> tuple[float, float]:
        """(lambda, mu) [Pa]."""
        E, nu = self.youngs_modulus, self.poisson_ratio
        return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))

    def stress(self, strain: np.ndarray) -> np.ndarray:
        """Second Piola-Kirchhoff stress (..., 3, 3) from Green-Lagrange strain (..., 3, 3)."""
        lam, mu = self.lame
        tr = np.trace(strain, axis1=-2, axis2=-1)
        return lam * tr[..., None, None] * np.eye(3) + 2 * mu * strain

    def energy_density(self, strain: np.ndarray) -> np.ndarray:
        """psi = lambda/2 tr(E)^2 + mu E:E  [J/m^3], shape (...)."""
        lam, mu = self.lame
        tr = np.trace(strain, axis1=-2, axis2=-1)
        return 0.5 * lam * tr**2 + mu * np.einsum("...ij,...ij->...", strain, strain)

    def tangent_voigt(self, strain: np.ndarray | None = None) -> np.ndarray:
        """dS/dE in Voigt form (engineering shear strains). SVK: a constant 6 x 6 matrix
        whatever the strain; a strain-dependent law returns (..., 6, 6) for strain (..., 3, 3)."""
        lam, mu = self.lame
        C = np.zeros((6, 6))
        C[:3, :3] = lam
        C[np.arange(3), np.arange(3)] += 2 * mu
        C[np.arange(3, 6), np.arange(3, 6)] = mu
        return C


class ConstantVoigtLaw:
    """Stress and energy of a law given by its constant Voigt tangent C:
    S_v = C E_v, psi = E_v . C E_v / 2 (E_v with engineering shears)."""

    def stress(self, strain: np.ndarray) -> np.ndarray:
        return from_voigt_stress(voigt_strain(strain) @ self.tangent_voigt())

    def energy_density(self, strain: np.ndarray) -> np.ndarray:
        Ev = voigt_strain(strain)
        return 0.5 * np.einsum("...i,ij,...j->...", Ev, self.tangent_voigt(), Ev)


@dataclass(frozen=True)
class PlaneStressCorrectedSVK(ConstantVoigtLaw, SaintVenantKirchhoff):
    """SVK with the in-plane/transverse normal coupling removed, against Poisson thickness
    locking of fully parameterized plates (transverse gradient linear in the thickness).

    In-plane normal stresses use the plane-stress moduli, S_xx = E/(1 - nu^2) (E_xx + nu E_yy),
    the transverse normal stress is uncoupled, S_zz = E E_zz, shears are 2 mu E_ij. The
    kernels hand strains over in the local shell frame of the reference (third axis = the
    reference normal), so z is the thickness direction on curved shells too.
    Still hyperelastic (psi = E_v . C E_v / 2), frame indifferent and with a constant tangent.
    """

    def tangent_voigt(self, strain: np.ndarray | None = None) -> np.ndarray:
        E, nu = self.youngs_modulus, self.poisson_ratio
        mu = E / (2 * (1 + nu))
        C = np.zeros((6, 6))
        C[:2, :2] = E / (1 - nu**2) * np.array([[1, nu], [nu, 1]])
        C[2, 2] = E
        C[np.arange(3, 6), np.arange(3, 6)] = mu
        return C


#: Voigt masks: transverse shear (yz, xz) and the rest, in the local shell frame
TRANSVERSE_SHEAR = np.array([0, 0, 0, 1, 1, 0], float)


@dataclass(frozen=True)
class VoigtPart(ConstantVoigtLaw):
    """The part of a law with a constant tangent C that acts on some Voigt strain components:
    psi_part = E_v . (m C m) E_v / 2 with the 0/1 mask m (6,). Used to integrate the
    transverse shear energy with its own (reduced) quadrature rule; the parts of a law whose
    C does not couple the masked components to the others sum to the law exactly.
    """
    base: SaintVenantKirchhoff
    mask: tuple

    def __post_init__(self):
        m = np.asarray(self.mask, float)
        C = self.base.tangent_voigt()
        if C.ndim != 2:
            raise ValueError(f"{type(self.base).__name__} has a strain-dependent tangent; it cannot be split")
        inside, outside = m > 0, m == 0
        if np.any(C[np.ix_(inside, outside)] != 0):
            raise ValueError(f"{type(self.base).__name__} couples the components {np.flatnonzero(inside).tolist()} "
                             "to the others; it cannot be split")

    @property
    def density(self) -> float:
        return self.base.density

    def tangent_voigt(self, strain: np.ndarray | None = None) -> np.ndarray:
        m = np.asarray(self.mask, float)
        return self.base.tangent_voigt() * np.outer(m, m)
