"""Strain output of the assumed-strain kernels at arbitrary material points (sensors, VTU fields,
``shell_results``): the compatible strain, then each strategy of the remedy sets its components
(:meth:`~.fields.Strategy.strain`); at the rule's points this is the strain the energy integrates.

What depends only on the mesh and the points is tabulated once: :class:`PointsCache` keeps the
last few :class:`AssumedMaterialPoints` per kernels object (keyed by the elements and points, so
the results layer's every-frame calls with the same points tabulate nothing), and each of them
keeps the strategies' per-point tables (``tables``: name -> array, filled on first use).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from exudyn_ancf_tri.core.materials.voigt import voigt_strain
from exudyn_ancf_tri.kernels.assumed.fields import PointStrains
from exudyn_ancf_tri.kernels.kinematics import MaterialPoints


@dataclass(frozen=True, eq=False)
class AssumedMaterialPoints(MaterialPoints):
    """:class:`~exudyn_ancf_tri.kernels.kinematics.MaterialPoints` plus parametric points (P, 4), the
    material points ``layers`` (2U) of the U distinct (element, in-plane point) pairs on the layers
    +c, then -c, ``layer_index`` (P,) each point's pair, and ``tables`` (name -> array) the
    strategies' per-point tabulations of these points (:meth:`~.fields.PointStrains.table`)."""
    points: np.ndarray = None
    layers: MaterialPoints = None
    layer_index: np.ndarray = None
    tables: dict = field(default_factory=dict, repr=False)


def layer_points(points: np.ndarray, c: float) -> np.ndarray:
    """(2P, 4): the parametric points (P, 4) moved to the layers chi = +c, then -c."""
    pts = np.atleast_2d(np.asarray(points, float))
    return np.r_[np.c_[pts[:, :-1], 0 * pts[:, -1] + c], np.c_[pts[:, :-1], 0 * pts[:, -1] - c]]


def in_plane_pairs(elements: np.ndarray, points: np.ndarray):
    """The distinct (element, in-plane point) pairs of material points (elements (P,), parametric
    points (P, 4)): (elements (U,), points (U, 4) with chi = 0, index (P,) of each point's pair)."""
    rows = np.c_[elements, points[:, :-1]]
    uniq, index = np.unique(rows, axis=0, return_inverse=True)
    return uniq[:, 0].astype(int), np.c_[uniq[:, 1:], np.zeros(len(uniq))], index.reshape(-1)


def assumed_material_points(kern, mp: MaterialPoints, points: np.ndarray, tabulate) -> AssumedMaterialPoints:
    """:class:`AssumedMaterialPoints` of ``mp`` (MeshKernels' material points at ``points`` (P, 4));
    ``tabulate(elements, points)`` gives MeshKernels' material points of the layer points. The
    arrays come back read-only (they may be shared through :class:`PointsCache`)."""
    el, pts, index = in_plane_pairs(mp.elements, points)
    lay = tabulate(np.r_[el, el], layer_points(pts, kern.rule.points[0, -1]))
    for a in (mp.elements, mp.N, mp.G, points, lay.elements, lay.N, lay.G, index):
        a.flags.writeable = False
    return AssumedMaterialPoints(mp.elements, mp.N, mp.G, points, lay, index)


class PointsCache:
    """The last ``size`` tabulations of material points, keyed by (elements (P,), points (P, nvars))."""

    def __init__(self, size: int = 6):
        self.size, self.entries = int(size), {}

    def get(self, elements: np.ndarray, points: np.ndarray, build):
        """The cached tabulation of these elements and points, else ``build()`` (kept, oldest dropped)."""
        key = (elements.shape, points.shape, elements.tobytes(), points.tobytes())
        hit = self.entries.pop(key, None)
        if hit is None:
            hit = build()
            while len(self.entries) >= self.size:
                self.entries.pop(next(iter(self.entries)))
        self.entries[key] = hit                                          # most recent last
        return hit


def element_blocks(elements: np.ndarray, nE: int) -> int:
    """n where ``elements`` (P,) is every element of 0..nE-1 in turn, n points each (the results
    layer's points: P = nE n), else 0."""
    n = len(elements) // nE if nE else 0
    return n if n and len(elements) == n * nE and np.array_equal(elements, np.repeat(np.arange(nE), n)) else 0


def compatible_strain(x: np.ndarray, m: MaterialPoints, n: int) -> np.ndarray:
    """Voigt Green-Lagrange strain (P, 6) at material points ``m`` from the element vectors x
    (E, A, 3); n: :func:`element_blocks` of m.elements (n > 0: no gather)."""
    if n:
        F = np.einsum("eai,epaj->epij", x, m.G.reshape(len(x), n, *m.G.shape[1:]), optimize=True).reshape(-1, 3, 3)
    else:
        F = np.einsum("pai,paj->pij", x[m.elements], m.G)
    return voigt_strain(0.5 * (F.swapaxes(-1, -2) @ F - np.eye(3)))


def point_strains(kern, mp: AssumedMaterialPoints, x: np.ndarray, xu: np.ndarray) -> PointStrains:
    """The working set of :class:`~.fields.PointStrains` at the material points ``mp``, from the
    element vectors x (E, A, 3) of the state and xu (E, A, 3) of its displacement (the strains at
    the extended points of the points' elements from it: small strains from the displacement are
    exact). The points' element structure is tabulated once in ``mp.tables``; ``kern.parts``: the
    remedy's (strategy, data)."""
    nE, t = len(x), mp.tables
    if "els" not in t:
        els, inv = np.unique(mp.elements, return_inverse=True)           # only the points' elements
        t["els"], t["inv"] = els, inv.reshape(-1)
        t["all"] = len(els) == nE
        t["blocks"], t["layer blocks"] = element_blocks(mp.elements, nE), element_blocks(mp.layers.elements, nE)
    els, inv = t["els"], t["inv"]
    lay = compatible_strain(x, mp.layers, t["layer blocks"])
    u = len(lay) // 2
    H = (np.einsum("eai,ekaJ->ekiJ", xu, kern.G_all, optimize=True) if t["all"]           # (e, K, 3, 3)
         else np.einsum("eai,ekaJ->ekiJ", xu[els], kern.G_all[els]))
    F0 = kern.F0_all if t["all"] else kern.F0_all[els]
    RH = F0.swapaxes(-1, -2) @ H
    Eall = voigt_strain(0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H))   # (e, K, 6)
    # the compatible strain at the points only where a component is left to it (the remedies' own
    # parts set all six: their fields need the compatible strain on the two layers alone)
    own = set().union(*(part.components for part, _ in kern.parts))
    E = np.zeros((len(mp.elements), 6)) if own >= set(range(6)) else compatible_strain(x, mp, t["blocks"])
    return PointStrains(E=E, Ep=lay[:u][mp.layer_index],
                        Em=lay[u:][mp.layer_index], points=mp.points, elements=mp.elements, c=kern.rule.points[0, -1],
                        Eall=Eall, els=els, inv=inv, nQ=kern.dV.shape[1], tables=t)
