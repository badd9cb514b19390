"""Strain output of the assumed-strain kernels at arbitrary material points (sensors, VTU fields,
``shell_results``): the compatible strain, then each strategy of the remedy sets its components
(:meth:`~.fields.Strategy.strain`); at the rule's points this is the strain the energy integrates.

What depends only on the mesh and the points is tabulated once: :class:`PointsCache` keeps the
last few :class:`AssumedMaterialPoints` per kernels object (keyed by the elements and points, so
the results layer's every-frame calls with the same points tabulate nothing), and each of them
keeps the strategies' per-point tables (``tables``: name -> array, filled on first use).

Per call, the strategies evaluate their fields once per distinct (element, in-plane point) pair
and expand them over the thickness coordinate (a field of the pair plus chi / c times a bending
part of the pair): the results layer asks for six layers of every in-plane point. The strains at
the extended points of all elements and the compatible strains on the two layers are one compiled
pass each (:func:`extended_strains`, :func:`layer_strains`) where numba imports and the kernels'
``assumed_backend`` is not "numpy"; the numpy formulas (:func:`extended_strains_numpy`,
:func:`compatible_strain`) are the reference they are tested against.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from exudyn_ancf_tri.core.materials.voigt import voigt_strain
from exudyn_ancf_tri.kernels.assumed.fields import PointStrains
from exudyn_ancf_tri.kernels.compiled_passes import available, njit
from exudyn_ancf_tri.kernels.kinematics import MaterialPoints


@dataclass(frozen=True, eq=False)
class AssumedMaterialPoints(MaterialPoints):
    """:class:`~exudyn_ancf_tri.kernels.kinematics.MaterialPoints` plus parametric points (P, 4), the
    material points ``layers`` (2U) of the U distinct (element, in-plane point) pairs on the layers
    +c, then -c, ``layer_index`` (P,) each point's pair, ``pairs`` (U, 4) the pairs' parametric
    points (chi = 0; their elements: ``layers.elements[:U]``) and ``tables`` (name -> array) the
    strategies' tabulations of these points (:meth:`~.fields.PointStrains.table`)."""
    points: np.ndarray = None
    layers: MaterialPoints = None
    layer_index: np.ndarray = None
    pairs: np.ndarray = None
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
    lay = tabulate(np.r_[el, el], layer_points(pts, map_rule(kern).points[0, -1]))
    for a in (mp.elements, mp.N, mp.G, points, lay.elements, lay.N, lay.G, index, pts):
        a.flags.writeable = False
    return AssumedMaterialPoints(mp.elements, mp.N, mp.G, mp.law, points=points, layers=lay, layer_index=index,
                                 pairs=pts)


def map_rule(kern):
    """The rule the kernels' fixed map is built on: in-plane points x the two layers +-c (the
    element's own, also under a laminate, whose ply-wise points are ``kern.rule``; the extended
    points begin with its points)."""
    return getattr(kern, "map_rule", None) or kern.rule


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


def compiled_output(kern) -> bool:
    """Whether the strain output takes the compiled passes: numba imported and the kernels'
    ``assumed_backend`` not "numpy"."""
    return available() and getattr(kern, "assumed_backend", "numpy") != "numpy"


def compatible_strain(x: np.ndarray, m: MaterialPoints, n: int) -> np.ndarray:
    """Voigt Green-Lagrange strain (P, 6) at material points ``m`` from the element vectors x
    (E, A, 3); n: :func:`element_blocks` of m.elements (n > 0: no gather)."""
    if n:
        F = np.einsum("eai,epaj->epij", x, m.G.reshape(len(x), n, *m.G.shape[1:]), optimize=True).reshape(-1, 3, 3)
    else:
        F = np.einsum("pai,paj->pij", x[m.elements], m.G)
    return voigt_strain(0.5 * (F.swapaxes(-1, -2) @ F - np.eye(3)))


def extended_strains_numpy(xu: np.ndarray, G: np.ndarray, F0: np.ndarray) -> np.ndarray:
    """Voigt strain (e, K, 6) (engineering shears) at the extended points from the displacement's
    element vectors xu (e, A, 3), the gradients G (e, K, A, 3) and frames F0 (e, K, 3, 3) there:
    E = sym(F0^T H) + H^T H / 2, H = xu^T G (exact; small strains from the displacement)."""
    H = np.einsum("eai,ekaJ->ekiJ", xu, G, optimize=True)                  # (e, K, 3, 3)
    RH = F0.swapaxes(-1, -2) @ H
    return voigt_strain(0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H))


_VI = np.array([0, 1, 2, 1, 0, 0])
_VJ = np.array([0, 1, 2, 2, 2, 1])


@njit(fastmath={"reassoc", "contract"})
def extended_strains(xu, G, F0, rows, out):
    """:func:`extended_strains_numpy` of the elements ``rows`` (e,) of xu (E, A, 3), G (E, K, A, 3),
    F0 (E, K, 3, 3) into out (e, K, 6)."""
    K, A = G.shape[1], G.shape[2]
    H = np.empty((3, 3))
    for r in range(len(rows)):
        e = rows[r]
        for k in range(K):
            H[:] = 0.0
            for a in range(A):
                for i in range(3):
                    xi = xu[e, a, i]
                    for J in range(3):
                        H[i, J] += xi * G[e, k, a, J]
            for m in range(6):
                I, J = _VI[m], _VJ[m]
                s = 0.0
                for i in range(3):
                    s += F0[e, k, i, I] * H[i, J] + F0[e, k, i, J] * H[i, I] + H[i, I] * H[i, J]
                out[r, k, m] = 0.5 * s if m < 3 else s


@njit(fastmath={"reassoc", "contract"})
def layer_strains(x, G, elements, out):
    """:func:`compatible_strain` into out (P, 6): F = x[elements]^T G, E = (F^T F - I) / 2 (Voigt,
    engineering shears) from x (E, A, 3), G (P, A, 3), elements (P,)."""
    P, A = G.shape[0], G.shape[1]
    F = np.empty((3, 3))
    for p in range(P):
        e = elements[p]
        F[:] = 0.0
        for a in range(A):
            for i in range(3):
                xi = x[e, a, i]
                for J in range(3):
                    F[i, J] += xi * G[p, a, J]
        for m in range(6):
            I, J = _VI[m], _VJ[m]
            s = F[0, I] * F[0, J] + F[1, I] * F[1, J] + F[2, I] * F[2, J]
            out[p, m] = 0.5 * (s - 1.0) if m < 3 else s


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
        t["pair inv"] = np.searchsorted(els, mp.layers.elements[:len(mp.pairs)])
        t["layer G"] = np.ascontiguousarray(mp.layers.G, float)
    els, inv = t["els"], t["inv"]
    if compiled_output(kern):
        lay = np.empty((len(mp.layers.elements), 6))
        layer_strains(np.ascontiguousarray(x, float), t["layer G"], mp.layers.elements, lay)
        Eall = np.empty((len(els), kern.G_all.shape[1], 6))
        extended_strains(np.ascontiguousarray(xu, float), kern.G_all, kern.F0_all, els, Eall)
    else:
        lay = compatible_strain(x, mp.layers, t["layer blocks"])
        Eall = (extended_strains_numpy(xu, kern.G_all, kern.F0_all) if t["all"]
                else extended_strains_numpy(xu[els], kern.G_all[els], kern.F0_all[els]))
    u = len(lay) // 2
    # the compatible strain at the points only where a component is left to it (the remedies' own
    # parts set all six: their fields need the compatible strain on the two layers alone)
    own = set().union(*(part.components for part, _ in kern.parts))
    E = np.zeros((len(mp.elements), 6)) if own >= set(range(6)) else compatible_strain(x, mp, t["blocks"])
    rule = map_rule(kern)
    return PointStrains(E=E, Ep=lay[:u], Em=lay[u:], points=mp.points, elements=mp.elements, c=rule.points[0, -1],
                        Eall=Eall, els=els, inv=inv, nQ=len(rule.points), tables=t, index=mp.layer_index,
                        pairs=mp.pairs, pair_inv=t["pair inv"])
