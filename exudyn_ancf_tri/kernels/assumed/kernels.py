"""AssumedStrainKernels: MeshKernels whose strain energy integrates the assumed strain E* = M E of
a remedy (a fixed linear map per element, built by the remedy's strategies; see the package
docstring), force and tangent its exact derivatives, numpy here and compiled in
:mod:`~exudyn_ancf_tri.kernels.compiled_assumed`."""
from __future__ import annotations

import functools
import os

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress, voigt_strain
from exudyn_ancf_tri.kernels.assumed.fields import FixedMap
from exudyn_ancf_tri.kernels.assumed.materials import (AssumedLaw, MapView, apply_tangent, check_points, laminate_map,
                                                       thickness_interpolation)
from exudyn_ancf_tri.kernels.assumed.remedies import Remedy, resolve_remedy
from exudyn_ancf_tri.kernels.assumed.strain_output import (AssumedMaterialPoints, PointsCache, assumed_material_points,
                                                           point_strains)
from exudyn_ancf_tri.kernels.kinematics import VOIGT_HALF, VOIGT_I, VOIGT_J
from exudyn_ancf_tri.kernels.layered import is_layered
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels


class AssumedStrainKernels(MeshKernels, variant_kernels=True):
    """:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels` with the assumed strains of a remedy.

    remedy:  a name of :data:`~.remedies.REMEDIES` ("ansz-ams1", ...) or a :class:`~.remedies.Remedy`;
             default: the mesh element's ``assumed_strain`` (variants "FNMC-AS", ...), for a plain
             element none (the plain element comes back exactly)
    rule:    a triangle rule of in-plane points x two symmetric thickness points, default the
             element's (Table 2); ``shear_rule`` must be None (the assumed strains replace it)
    backend: "auto" (force, strain energy and tangent compiled where numba imports,
             :mod:`~exudyn_ancf_tri.kernels.compiled_assumed`), "compiled" or "numpy"

    Laws: a constant Voigt tangent (SVK, PlaneStressCorrectedSVK: compiled where numba is); a laminate
    (its ply-wise thickness points become ``rule``, the map built on ``map_rule``, the element's two
    layers, is carried to them linearly in chi; one rotated ply tangent per point) and strain-dependent
    laws (NeoHookean, MooneyRivlin: S* = law.stress(E*), det(I + 2 E*) <= 0 raises
    MaterialInversionError naming element and point) on numpy, Kelvin-Voigt damping included
    (:mod:`~.materials`). ``MeshKernels(mesh, ...)`` of a variant mesh returns this class. Built:
    ``G_all`` (E, K, A, 3), ``F0_all`` (E, K, 3, 3) at the map rule's and the tying points, ``M``
    (6, E, Q, K), ``cross`` [(v, s, X (E, Q, K))], ``parts`` [(strategy, its data)]; ``remedy`` the
    name, ``definition`` the Remedy; ``assumed_law`` the law at the points, ``C`` its constant
    tangent (None for the others).
    """

    def __init__(self, mesh, material, rule=None, shear_rule=None, backend=None, *, remedy: str | Remedy | None = None):
        if remedy is None:
            remedy = getattr(mesh.element, "assumed_strain", None)
        definition = resolve_remedy(remedy)
        layered = is_layered(material, shear_rule)
        if layered and not set().union(*(p.components for p in definition.parts)) >= set(range(6)):
            raise TypeError(f"{type(material).__name__} on {mesh.element.name} (remedy {definition.name!r}): the "
                            "laminate's thickness points take an assumed strain on all six components (linear "
                            "in chi); this remedy leaves some compatible: take the plain element")
        if shear_rule is not None:
            raise ValueError("AssumedStrainKernels takes no shear_rule (the assumed strains replace the "
                             "reduced shear integration); pass shear_rule=None")
        if backend not in (None, "auto", "numpy", "compiled"):
            raise ValueError(f"backend must be 'auto', 'numpy' or 'compiled', got {backend!r}")
        if mesh.element.cell != "triangle":
            raise ValueError("assumed strains are set up for triangles")
        #: the rule the fixed map is built on: the element's in-plane points x two layers (under a
        #: laminate, whose own points are ``rule``, the map is carried to them linearly in chi)
        self.map_rule = rule or mesh.element.default_rule()
        super().__init__(mesh, material, rule, backend="numpy")
        #: force, strain energy and tangent: "auto" / "compiled" (numba; "auto" falls back to numpy
        #: where numba is missing) or "numpy"; default the environment's EXUDYN_ANCF_TRI_BACKEND, as MeshKernels
        self.assumed_backend = backend or os.environ.get("EXUDYN_ANCF_TRI_BACKEND", "auto")
        if self.assumed_backend == "compiled":
            from exudyn_ancf_tri.kernels import compiled
            if not compiled.available():
                raise RuntimeError("backend='compiled' needs numba, which is not installed")
        self.definition, self.remedy = definition, definition.name
        #: the law at the rule's points: constant C, one C per point (a laminate) or strain-dependent
        self.assumed_law = AssumedLaw(self._law, self.dV.shape, self._where)
        self.C = self.assumed_law.C if self.assumed_law.kind == "constant" else None
        self.x0 = self._element_vectors(mesh.q0)                              # (E, A, 3) reference
        source = MapView(self, self.map_rule) if layered else self
        if not layered:
            self.map_rule = self.rule
        fmap = FixedMap(source, self.x0)
        self.parts = tuple((part, part.build(source, fmap)) for part in definition.parts)
        self.G_all, self.F0_all = np.ascontiguousarray(fmap.G), np.ascontiguousarray(fmap.F0)
        self.M, self.cross = fmap.M, fmap.cross                               # (6, E, Q, K), [(v, s, X)]
        if layered:                                                           # to the laminate's points
            self.M, self.cross = laminate_map(fmap.M, fmap.cross, thickness_interpolation(self.map_rule.points,
                                                                                           self.rule.points))

    def _where(self, e, q) -> str:
        """Names point q of element e of the rule (messages)."""
        return (f"{self.element.name} element {int(e)}, quadrature point {int(q)} "
                f"(parametric {np.round(self.rule.points[int(q)], 4).tolist()})")

    # ------------------------------------------------------------ the fixed map
    def star(self, Ev):
        """E* (E, Q, 6) from the strains at all points Ev (E, K, 6)."""
        Es = np.einsum("veqk,ekv->eqv", self.M, Ev)
        for v, s, X in self.cross:
            Es[..., v] += np.einsum("eqk,ek->eq", X, Ev[..., s])
        return Es

    def star_transpose(self, Sq):
        """The transpose of :meth:`star`: (E, Q, 6) -> (E, K, 6)."""
        St = np.einsum("veqk,eqv->ekv", self.M, Sq)
        for v, s, X in self.cross:
            St[..., s] += np.einsum("eqk,eq->ek", X, Sq[..., v])
        return St

    def star_operator(self, B):
        """B* = dE*/dx (E, 3A, Q, 6) from B (E, 3A, K, 6)."""
        Bs = np.einsum("veqk,emkv->emqv", self.M, B)
        for v, s, X in self.cross:
            Bs[..., v] += np.einsum("eqk,emk->emq", X, B[..., s])
        return Bs

    # ------------------------------------------------------------ strain output
    def material_points(self, elements, points) -> AssumedMaterialPoints:
        """As MeshKernels', plus the points' parametric coordinates and their in-plane points on
        the rule's two layers chi = +-c (for the bending part of :meth:`strain_at`). Tabulated once
        per (elements, points): the last few are kept (:attr:`points_cache`), read-only."""
        el = np.atleast_1d(np.asarray(elements, int))
        pts = np.atleast_2d(np.asarray(points, float))
        tabulate = super().material_points
        return self.points_cache.get(el, pts, lambda: assumed_material_points(self, tabulate(el, pts), pts.copy(),
                                                                             tabulate))

    @functools.cached_property
    def points_cache(self) -> PointsCache:
        """The material points :meth:`material_points` tabulated last (the results layer asks for
        the same points every frame)."""
        return PointsCache()

    def strain_at(self, q, elements, points=None) -> np.ndarray:
        """The assumed Green-Lagrange strain (P, 3, 3) at material points (``(elements, points)`` or
        :meth:`material_points`), local shell frame: each strategy's field (e.g. the P1 membrane
        and shear fit plus the compatible bending part chi / c (E(+c) - E(-c)) / 2, E_zz from the
        tied corners); equal to :meth:`assumed_strain` at the rule's points."""
        mp = elements if isinstance(elements, AssumedMaterialPoints) else self.material_points(elements, points)
        ps = point_strains(self, mp, self._element_vectors(q), self._element_vectors(self._displacement(q, None)))
        for part, data in self.parts:
            part.strain(self, data, ps)
        return from_voigt_stress(ps.E * np.array([1, 1, 1, 0.5, 0.5, 0.5]))

    def nodal_strain(self, q, chi: float = 0.0) -> np.ndarray:
        """The assumed strain (E, n_nodes_per_element, 3, 3) at each element's nodes, layer ``chi``
        (not continuous across elements: the P1 membrane field is element-wise)."""
        pts = self.element.node_points().copy()
        pts[:, -1] = chi
        el = np.repeat(np.arange(self.nE), len(pts))
        E = self.strain_at(q, el, np.tile(pts, (self.nE, 1)))
        return E.reshape(self.nE, len(pts), 3, 3)

    # ------------------------------------------------------------ extended points
    def state_all(self, q, u):
        """F and Voigt strain (engineering shears) at the rule's and the tying points (E, K, ...)."""
        x = self._element_vectors(self._displacement(q, u))                    # (E, A, 3)
        H = np.einsum("eai,ekaJ->ekiJ", x, self.G_all)                         # (E, K, 3, 3)
        F = self.F0_all + H
        nQ = len(self.map_rule.points)                                         # the map's own rule points
        if self.map_rule is self.rule:
            self._check(F[:, :nQ])                                             # names element and rule point
        else:
            check_points(self, F[:, :nQ], self.map_rule)
        RH = self.F0_all.swapaxes(-1, -2) @ H
        E = 0.5 * (RH + RH.swapaxes(-1, -2) + H.swapaxes(-1, -2) @ H)
        return F, voigt_strain(E)

    def _B_all(self, F):
        """dE_voigt/dx (E, 3A, K, 6) at all points."""
        B = (np.einsum("ekiv,ekav->eaikv", F[..., VOIGT_I], self.G_all[..., VOIGT_J])
             + np.einsum("ekiv,ekav->eaikv", F[..., VOIGT_J], self.G_all[..., VOIGT_I])) * VOIGT_HALF
        return B.reshape(self.nE, 3 * self.nA, *B.shape[3:])

    def assumed_strain(self, q=None, *, u=None) -> np.ndarray:
        """E* in Voigt form with engineering shears (E, Q, 6) at the rule's points."""
        return self.star(self.state_all(q, u)[1])

    def _compiled_force(self) -> bool:
        """Whether force, energy, tangent and the Kelvin-Voigt force and jacobian take the compiled passes
        (:mod:`exudyn_ancf_tri.kernels.compiled_assumed`): a law S = C E with one constant tangent or one per
        point (a laminate) and numba; strain-dependent laws run on numpy, whatever the backend."""
        if self.assumed_backend == "numpy" or self.assumed_law.kind == "strain":
            return False
        from exudyn_ancf_tri.kernels import compiled
        return compiled.available()

    def strain_energy(self, q=None, *, u=None) -> float:
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_strain_energy
            return assumed_strain_energy(self, self._displacement(q, u))
        if self.assumed_law.kind == "constant":
            Ev = self.assumed_strain(q, u=u)
            return float(0.5 * np.einsum("eq,eqi,ij,eqj->", self.dV, Ev, self.C, Ev))
        return self.assumed_law.energy(self.assumed_strain(q, u=u), self.dV)

    def _stress_tilde(self, Es, Edot=None, eta: float = 0.0):
        """S~ (E, K, 6) = sum_q M[q, k] dV_q S*_q with S* = S(E*) (+ eta C0 Edot*), Voigt; Es = E* (E, Q, 6)."""
        Sq = self.assumed_law.stress(Es)
        if Edot is not None:
            Sq = Sq + eta * apply_tangent(self.reference_tangent, self.star(Edot))
        return self.star_transpose(Sq * self.dV[..., None])

    def _force(self, F, Ev, Edot=None, eta: float = 0.0):
        """(element forces (E, A, 3), S~ (E, K, 6), B (E, 3A, K, 6), E* (E, Q, 6))."""
        Es = self.star(Ev)
        St = self._stress_tilde(Es, Edot, eta)                                 # (E, K, 6)
        B = self._B_all(F)
        return -np.einsum("emkv,ekv->em", B, St).reshape(self.nE, self.nA, 3), St, B, Es

    def elastic_force(self, q=None, *, u=None, out=None) -> np.ndarray:
        """Q_s = -dU/dq (n,) [N] of the assumed-strain energy; ``out`` as in MeshKernels (the
        compiled pass then allocates nothing that scales with the mesh)."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_elastic_force
            return assumed_elastic_force(self, self._displacement(q, u), out=out)
        Q = self._scatter(self._force(*self.state_all(q, u))[0])
        if out is not None:
            out[...] = Q
            return out
        return Q

    def _tangent(self, force, St, B, Es, Bdot=None, eta: float = 0.0):
        """(Q, K, D): material B*^T C(E*) B* dV, geometric S~ part, viscous eta B*^T C0 Bdot* dV and
        D = eta B*^T C0 B* dV (Bdot: strain operator of Fdot at all points, or None)."""
        Bs = self.star_operator(B)                                             # B* (E, 3A, Q, 6)
        C = self.assumed_law.tangent(Es)                                       # (6, 6) or (E, Q, 6, 6)
        CB = apply_tangent(C, Bs) * self.dV[:, None, :, None]
        Kmat = np.einsum("emqv,enqv->emn", Bs, CB)
        S = from_voigt_stress(St)                                             # (E, K, 3, 3), dV in
        Kgeo = np.einsum("ekaI,ekIJ,ekbJ->eab", self.G_all, S, self.G_all)
        Ke = Kmat + self._expand(Kgeo)
        if Bdot is None:
            return self._scatter(force), self._assemble(Ke), None
        C0 = self.reference_tangent
        C0B = CB if C.shape == C0.shape and np.array_equal(C, C0) else apply_tangent(C0, Bs) * self.dV[:, None, :, None]
        Bds = self.star_operator(Bdot)
        Ke = Ke + eta * np.einsum("emqv,enqv->emn", C0B, Bds)
        return self._scatter(force), self._assemble(Ke), self._assemble(eta * np.einsum("emqv,enqv->emn", Bs, C0B))

    def force_and_tangent(self, q=None, *, u=None) -> tuple[np.ndarray, sp.csr_matrix]:
        """(Q_s, K = -dQ_s/dq csr in the kernels' fixed pattern) of the assumed-strain energy."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed import assumed_force_and_tangent
            return assumed_force_and_tangent(self, self._displacement(q, u))
        return self._tangent(*self._force(*self.state_all(q, u)))[:2]

    # ------------------------------------------------ Kelvin-Voigt damping on the assumed strains
    def _rates(self, F, v):
        """Fdot (E, K, 3, 3) and Edot = sym(F^T Fdot) in Voigt form (E, K, 6) from velocities v (n,)."""
        Fd = np.einsum("eai,ekaJ->ekiJ", self._element_vectors(v), self.G_all)
        FtFd = F.swapaxes(-1, -2) @ Fd
        return Fd, voigt_strain(0.5 * (FtFd + FtFd.swapaxes(-1, -2)))

    def viscoelastic_force(self, q=None, *, u=None, v, eta: float, out=None) -> np.ndarray:
        """Elastic plus Kelvin-Voigt force (n,) [N] with the assumed strain rate Edot* = M Edot (the
        same fixed map as E*): S* = C E* + eta C0 Edot*, zero for any rigid velocity field; v (n,)
        coordinate velocities, eta [s]. ``out``: a float64 (n,) array written into and returned.
        Compiled (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_viscous`) where the force is."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed_viscous import assumed_viscoelastic_force
            return assumed_viscoelastic_force(self, self._displacement(q, u), v, eta, out=out)
        F, Ev = self.state_all(q, u)
        Q = self._scatter(self._force(F, Ev, self._rates(F, v)[1], eta)[0])
        if out is not None:
            out[...] = Q
            return out
        return Q

    def viscoelastic_force_and_tangents(self, q=None, *, u=None, v, eta: float):
        """(Q (n,), K = -dQ/dq, D = -dQ/dv csr (n, n)) of :meth:`viscoelastic_force`, the kernels'
        fixed pattern; compiled where the force is."""
        if self._compiled_force() and self.assumed_law.kind == "constant":     # (laminates: numpy here)
            from exudyn_ancf_tri.kernels.compiled_assumed_viscous import assumed_viscoelastic_force_and_tangents
            return assumed_viscoelastic_force_and_tangents(self, self._displacement(q, u), v, eta)
        F, Ev = self.state_all(q, u)
        Fd, Edot = self._rates(F, v)
        force, St, B, Es = self._force(F, Ev, Edot, eta)
        return self._tangent(force, St, B, Es, self._B_all(Fd), eta)

    def viscoelastic_jacobian(self, q=None, *, u=None, v, eta: float, a: float, b: float,
                              rate_tol: float = 0.0) -> sp.csr_matrix:
        """J = a K + b D (csr, the kernels' fixed pattern) of :meth:`viscoelastic_force_and_tangents`:
        Exudyn's jacobian with a = fODE2, b = fODE2_t; compiled in one element pass
        (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_jacobian`) where the force is. ``rate_tol`` > 0:
        an element with eta max |Fdot| < rate_tol (Fdot at its points) drops its rate terms a eta
        B*^T C Bdot* (a Newton iteration matrix for the time step: compiled_assumed_jacobian's docstring)."""
        if self._compiled_force():
            from exudyn_ancf_tri.kernels.compiled_assumed_jacobian import assumed_viscoelastic_jacobian
            return assumed_viscoelastic_jacobian(self, self._displacement(q, u), v, eta, a, b, rate_tol)
        from exudyn_ancf_tri.kernels.viscous import combine_tangents
        F, Ev = self.state_all(q, u)
        Fd, Edot = self._rates(F, v)
        force, *state = self._force(F, Ev, Edot, eta)
        rate = np.abs(Fd).max(axis=(1, 2, 3))
        keep = (rate > 0) & (eta * rate >= rate_tol)                       # elements that keep their rate terms
        Bdot = self._B_all(Fd)
        Bdot = Bdot * keep.reshape((-1,) + (1,) * (Bdot.ndim - 1))
        _, K, D = self._tangent(force, *state, Bdot, eta)
        return combine_tangents(K, D, a, b)


def remedy_kernels(mesh, material, name: str | Remedy, rule=None, backend=None) -> AssumedStrainKernels:
    """Kernels of a remedy (a name of :data:`~.remedies.REMEDIES` or a Remedy)."""
    return AssumedStrainKernels(mesh, material, rule, backend=backend, remedy=name)
