"""Poisson thickness locking of the 3D Saint-Venant-Kirchhoff law, as measured (the law warns with it)."""
from __future__ import annotations

import numpy as np

#: Poisson thickness locking measured on the same strip (FNMC, L/h = 100): (nu, w/w_beam with plain
#: SVK, with PlaneStressCorrectedSVK); locking.run_case with nu = 0.45, 0.499 added to the study's 0.3
POISSON_MEASURED = ((0.0, 1.0, 1.0), (0.3, 0.884, 0.986), (0.45, 0.710, 0.969), (0.499, 0.603, 0.961))


def poisson_strip_ratio(nu: float) -> tuple[float, float]:
    """(w/w_beam with SVK, with PlaneStressCorrectedSVK) of the locking strip at ``nu`` (interpolated)."""
    x = np.array(POISSON_MEASURED)
    return float(np.interp(nu, x[:, 0], x[:, 1])), float(np.interp(nu, x[:, 0], x[:, 2]))


def poisson_stiffening(nu: float) -> float:
    """(1 - nu)^2 / (1 - 2 nu): the in-plane modulus of the 3D law with the thickness strain held
    (E (1 - nu) / ((1 + nu)(1 - 2 nu))) over the plane-stress one (E / (1 - nu^2)); the bound of
    the bending stiffening by Poisson thickness locking (1.23 at nu = 0.3, 125 at 0.499)."""
    return (1.0 - nu) ** 2 / (1.0 - 2.0 * nu)
