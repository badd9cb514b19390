"""Strain output of the assumed-strain kernels at arbitrary material points (sensors, VTU fields,
``shell_results``): the compatible strain, then each strategy of the remedy sets its components
(:meth:`~.fields.Strategy.strain`); at the rule's points this is the strain the energy integrates.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.core.materials.voigt import voigt_strain
from exudyn_ancf_tri.kernels.assumed.fields import PointStrains
from exudyn_ancf_tri.kernels.kinematics import MaterialPoints


@dataclass(frozen=True)
class AssumedMaterialPoints(MaterialPoints):
    """:class:`~exudyn_ancf_tri.kernels.kinematics.MaterialPoints` plus parametric points (P, 4) and the
    material points of the same in-plane points on the layers +c, -c (2P)."""
    points: np.ndarray = None
    layers: MaterialPoints = None


def layer_points(points: np.ndarray, c: float) -> np.ndarray:
    """(2P, 4): the parametric points (P, 4) moved to the layers chi = +c, then -c."""
    pts = np.atleast_2d(np.asarray(points, float))
    return np.r_[np.c_[pts[:, :-1], 0 * pts[:, -1] + c], np.c_[pts[:, :-1], 0 * pts[:, -1] - c]]


def point_strains(kern, mp: AssumedMaterialPoints, x: np.ndarray, xu: np.ndarray) -> PointStrains:
    """The working set of :class:`~.fields.PointStrains` at the material points ``mp``, from the
    element vectors x (E, A, 3) of the state and xu (e, A, 3) of its displacement on the points'
    elements (np.unique of mp.elements; small strains from the displacement are exact)."""
    def compatible(m):
        F = np.einsum("pai,paj->pij", x[m.elements], m.G)
        return voigt_strain(0.5 * (F.swapaxes(-1, -2) @ F - np.eye(3)))
    n = len(mp.elements)
    lay = compatible(mp.layers)
    els, inv = np.unique(mp.elements, return_inverse=True)                 # only the points' elements
    H = np.einsum("eai,ekaJ->ekiJ", xu, kern.G_all[els])
    RH = kern.F0_all[els].swapaxes(-1, -2) @ H
    Eall = voigt_strain(0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H))   # (e, K, 6)
    return PointStrains(E=compatible(mp), Ep=lay[:n], Em=lay[n:], points=mp.points, elements=mp.elements,
                        c=kern.rule.points[0, -1], Eall=Eall, els=els, inv=inv, nQ=kern.dV.shape[1])
