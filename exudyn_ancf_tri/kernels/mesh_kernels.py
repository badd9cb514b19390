"""Mesh-level kernels: one vectorized code path for every element type.

Tabulated once per mesh (letters: E element, Q quadrature point, A/B element
shape function = nodal 3-vector, i/k Cartesian component, I/J material axis):

    N    (E, Q, A)     shape functions acting on the Cartesian coordinates p,
                       N = s^T T (Sec. 7.1: r = S T p, with T = kron(T_scalar, I3))
    G    (E, Q, A, 3)  dN/dX, gradients w.r.t. the stress-free reference position
                       X = r0: G = J0^-T dN/dx (Sec. 7: J = Je J0^-1), expressed in the
                       local shell frame (t1, t2, n) of the reference (= x, y, z for a
                       plate in the xy plane), so strains and stresses are in that frame
    dV   (E, Q)        w_q * V_e * |J0|: reference volume per point [m^3]

Per call: x (E, A, 3) -> F = sum_a x_a G_a^T (E, Q, 3, 3) -> Green-Lagrange
E = (F^T F - I)/2 -> S from the material law -> forces and tangent. No Python
loop over elements or points runs per call; sparse patterns are fixed at setup.

Kelvin-Voigt damping adds S_v = eta C0 : Edot (Edot = sym(F^T Fdot), Fdot = sum_a v_a G_a^T)
to S: ``viscoelastic_force`` and ``viscoelastic_force_and_tangents`` (force, -d/dq, -d/dv).

Sign conventions: ``elastic_force`` is Q_s = -dU/dq (Eq. 45); the tangent
``K = -dQ_s/dq = d2U/dq2`` is symmetric. Units: SI (m, kg, s, N, Pa, J).
"""
from __future__ import annotations

import os
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.core.materials.svk import TRANSVERSE_SHEAR, SaintVenantKirchhoff, VoigtPart
from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress, voigt_strain, to_voigt
from exudyn_ancf_tri.meshes.mesh import Mesh
from exudyn_ancf_tri.kernels.kinematics import (VOIGT_HALF, VOIGT_I, VOIGT_J, ElementInversionError,
                                                MaterialPoints, det3, green_lagrange, reference_metric,
                                                shape_gradients)
from exudyn_ancf_tri.core.quadrature import Rule


#: force / tangent implementations: "auto" (compiled where numba and the law allow, else numpy),
#: "numpy" (the reference), "compiled" (numba, :mod:`exudyn_ancf_tri.kernels.compiled`)
BACKENDS = ("auto", "numpy", "compiled")


class MeshKernels:
    """Mass, body force, elastic force, strain energy, tangent and strain of a mesh.

    mesh:     :class:`~exudyn_ancf_tri.meshes.mesh.Mesh`
    material: a law with ``stress(E)``, ``energy_density(E)``, ``tangent_voigt(E)`` and ``density``
    rule:     quadrature :class:`~exudyn_ancf_tri.core.quadrature.Rule`; default: the element's
    shear_rule: optional rule for the transverse shear energy (E_yz, E_xz in the local
              shell frame; selective reduced integration against shear locking), the rest
              on ``rule``.
    backend:  "auto" (default, or the environment variable EXUDYN_ANCF_TRI_BACKEND: the compiled kernels of :mod:`exudyn_ancf_tri.kernels.compiled` where
              numba is installed and the law has a constant Voigt tangent, e.g. SVK and
              PlaneStressCorrectedSVK; else numpy), "numpy" (the reference implementation the
              compiled one is tested against) or "compiled". Needs a law with a constant tangent that does not couple shear
              to the other strains (SVK, PlaneStressCorrectedSVK). Measured: TNL with a
              1-point shear rule, ``triangle_prism_rule(1, 2)``, no longer locks
              (validation/locking.py); it gives TN1/TN2 spurious zero modes.

    Example::

        mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1, pattern="asymmetric")
        kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860))
        M = kern.mass_matrix()                      # scipy csr, (n, n) [kg]
        f = kern.body_force([0, 0, -9.81])          # (n,) [N]
        Qs = kern.elastic_force(mesh.q0 + dq)       # (n,) [N]
    """

    #: the kernels of the assumed-strain variants (``mesh.element.assumed_strain``, e.g. "FNMC-AS"):
    #: the subclass declared with ``variant_kernels=True`` (AssumedStrainKernels, which the kernels
    #: package imports), so that this module need not import its own subclass
    _variant_kernels = None

    def __init_subclass__(cls, variant_kernels: bool = False, **kwargs):
        super().__init_subclass__(**kwargs)
        if variant_kernels:
            MeshKernels._variant_kernels = cls

    def __new__(cls, mesh=None, *args, **kwargs):
        """A mesh of an assumed-strain variant (``mesh.element.assumed_strain``, e.g. "FNMC-AS")
        gets :class:`~exudyn_ancf_tri.kernels.assumed_strain.AssumedStrainKernels` with that remedy."""
        if cls is MeshKernels and getattr(getattr(mesh, "element", None), "assumed_strain", None):
            cls = MeshKernels._variant_kernels
        return super().__new__(cls)

    def __init__(self, mesh: Mesh, material: SaintVenantKirchhoff, rule: Rule | None = None,
                 shear_rule: Rule | None = None, backend: str | None = None):
        if backend is None:
            backend = os.environ.get("EXUDYN_ANCF_TRI_BACKEND", "auto")
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        self.backend = backend
        self._compiled_ok = None                 # decided on first use (see _use_compiled)
        self.mesh = mesh
        self.material = material                 # the whole law: stress output
        self._law = material                     # the part integrated with self.rule
        self._shear = None                       # kernels of the shear part on shear_rule
        if shear_rule is not None:
            self._law = VoigtPart(material, tuple(1 - TRANSVERSE_SHEAR))
            self._shear = MeshKernels(mesh, VoigtPart(material, tuple(TRANSVERSE_SHEAR)), shear_rule, backend=backend)
        self.element = etype = mesh.element
        self.rule = rule or etype.default_rule()
        if self.rule.cell != etype.cell:
            raise ValueError(f"rule {self.rule.name!r} is for {self.rule.cell}s, {etype.name} needs {etype.cell}s")
        self.D, self.volume, self.T, self.director = etype.element_geometry(
            mesh.corner_vertices(), mesh.thickness)
        self.dofs = mesh.element_dofs                               # (E, 3A)
        self.nE, self.nA = mesh.n_elements, etype.n_shape()
        self.n = mesh.n_coordinates
        N, Gx = shape_gradients(etype, self.rule.points, self.D, self.T)
        x0 = self._element_vectors(mesh.q0)
        # F0 = R: the reference deformation gradient in the local frame, exactly orthonormal
        self.J0, det0, self.G, self.F0 = reference_metric(x0, Gx, self.director)
        self._flat = bool(np.all(self.F0 == np.eye(3)))
        self._F0T = np.ascontiguousarray(self.F0.swapaxes(-1, -2))
        self._GT = np.ascontiguousarray(self.G.transpose(0, 1, 3, 2))            # (E, Q, 3, A)
        bad = np.argwhere(det0 <= 0)
        if bad.size:
            e, p = bad[0]
            raise ValueError(f"reference configuration is inverted: det J0 = {det0[e, p]:.3g} "
                             f"in element {e} at quadrature point {p}")
        self.N = N
        self.dV = self.rule.weights[None] * self.volume[:, None] * det0     # (E, Q)
        # gradients in the layouts the tangent wants: (E, A, Q, 3) and picked Voigt axes (E, A, Q, 6)
        self._Gt = np.ascontiguousarray(self.G.transpose(0, 2, 1, 3))
        self._GI = np.ascontiguousarray(self._Gt[..., VOIGT_I])
        self._GJ = np.ascontiguousarray(self._Gt[..., VOIGT_J])
        self._pattern()

    # ------------------------------------------------------------ helpers
    def _element_vectors(self, q) -> np.ndarray:
        """Global q (n,) -> element nodal vectors (E, A, 3)."""
        q = np.asarray(q, float)
        if q.shape != (self.n,):
            raise ValueError(f"coordinate vector must have shape ({self.n},), got {q.shape}")
        return q[self.dofs].reshape(self.nE, self.nA, 3)

    def _scatter(self, fe: np.ndarray) -> np.ndarray:
        """Element vectors (E, A, 3) -> assembled global vector (n,)."""
        return np.bincount(self.dofs.ravel(), fe.reshape(-1), minlength=self.n)

    def _pattern(self):
        """Fixed CSR pattern of all (3A x 3A) element blocks and the scatter map into it."""
        rows = np.repeat(self.dofs, 3 * self.nA, axis=1).ravel()
        cols = np.tile(self.dofs, (1, 3 * self.nA)).ravel()
        key = rows.astype(np.int64) * self.n + cols
        uniq, self._csr_map = np.unique(key, return_inverse=True)
        r, c = np.divmod(uniq, self.n)
        self._indptr = np.r_[0, np.cumsum(np.bincount(r, minlength=self.n))]
        self._indices = c.astype(np.int32)
        self.nnz = len(uniq)

    def _assemble(self, Ke: np.ndarray) -> sp.csr_matrix:
        """Element matrices (E, 3A, 3A) -> global csr (n, n), same pattern every call."""
        data = np.bincount(self._csr_map, Ke.reshape(-1), minlength=self.nnz)
        # copies: a caller may edit the returned matrix in place (e.g. eliminate_zeros)
        return sp.csr_matrix((data, self._indices.copy(), self._indptr.copy()), shape=(self.n, self.n))

    def _expand(self, Ms: np.ndarray) -> np.ndarray:
        """Scalar element matrices (E, A, A) -> (E, 3A, 3A) = kron(Ms, I3)."""
        return np.einsum("eab,ik->eaibk", Ms, np.eye(3)).reshape(self.nE, 3 * self.nA, 3 * self.nA)

    # ------------------------------------------------------------ constant
    def mass_matrix(self) -> sp.csr_matrix:
        """M = sum_e T^T (int rho S^T S |J0| dV) T (Eq. 43), csr (n, n) [kg]."""
        Ms = np.einsum("eq,eqa,eqb->eab", self.material.density * self.dV, self.N, self.N)
        Ms = 0.5 * (Ms + Ms.transpose(0, 2, 1))      # exactly symmetric, not just to round-off
        M = self._assemble(self._expand(Ms))
        M.eliminate_zeros()                           # the x-y-z couplings are structurally zero
        return M

    def body_force(self, acceleration) -> np.ndarray:
        """Q_e = sum_e T^T int S^T rho g |J0| dV (Eq. 44) for a uniform field g (3,) [m/s^2]."""
        g = np.asarray(acceleration, float)
        if g.shape != (3,):
            raise ValueError(f"acceleration must have shape (3,), got {g.shape}")
        Na = np.einsum("eq,eqa->ea", self.material.density * self.dV, self.N)   # (E, A)
        return self._scatter(Na[:, :, None] * g)

    def mass_properties(self) -> dict:
        """Mass [kg], centre of mass (3,) [m] and inertia tensor about it (3, 3) [kg m^2]
        of the reference configuration, all from the mass matrix."""
        M = self.mass_matrix()
        X = self.mesh.q0.reshape(-1, 3)                     # (slots, 3)
        Ms = M[0::3, 0::3]                                  # scalar mass matrix (M = Ms x I3)
        trans = np.zeros(len(X))
        trans[self.mesh.offsets[:-1]] = 1.0                 # unit translation: positions only
        m = trans @ Ms @ trans
        first = trans @ Ms @ X                              # int rho r dV
        second = X.T @ Ms @ X                               # int rho r r^T dV
        com = first / m
        S = second - m * np.outer(com, com)
        return {"mass": float(m), "centre_of_mass": com,
                "inertia": np.trace(S) * np.eye(3) - S}

    def momentum(self, q, v) -> tuple[np.ndarray, np.ndarray]:
        """Linear momentum p = int rho v dV (3,) [kg m/s] and angular momentum about the
        origin L = int rho r x v dV (3,) [kg m^2/s] of the state (q (n,), v (n,)), exact
        for the interpolated fields (from the scalar mass matrix: M = Ms x I3)."""
        Ms = self.mass_matrix()[0::3, 0::3]
        R = np.asarray(q, float).reshape(-1, 3)                # (slots, 3) nodal vectors
        V = np.asarray(v, float).reshape(-1, 3)
        MV = Ms @ V                                            # (slots, 3)
        trans = np.zeros(len(R))
        trans[self.mesh.offsets[:-1]] = 1.0                    # unit translation: positions only
        return trans @ MV, np.cross(R, MV).sum(axis=0)

    # ------------------------------------------------------------ state
    def deformation_gradient(self, q=None, check: bool = True, *, u=None) -> np.ndarray:
        """F = Je J0^-1 R at every quadrature point (E, Q, 3, 3): dr/dX in the local
        shell frame R of the reference (R = I for a plate in the xy plane)."""
        return self._state(q, u, check)[0]

    def _state(self, q, u, check: bool = True):
        """(F, Green-Lagrange strain), both (E, Q, 3, 3), from q or the displacement u = q - q0.

        Built on the displacement gradient H = sum_a u_a G_a^T, F = R + H, E = sym(R^T H) +
        H^T H / 2: no cancellation against the reference, so a stiff body's small strains keep
        their relative precision (with (F^T F - I) / 2 they would carry an absolute error of
        about 1e-14, i.e. a force floor E * 1e-14 * volume / length that can stall Newton).
        Pass u (Exudyn's own displacement coordinates) to get all of it.
        """
        u = self._displacement(q, u)
        x = self._element_vectors(u)                                        # (E, A, 3)
        H = np.matmul(x.transpose(0, 2, 1)[:, None], self.G)               # (E, Q, 3, 3)
        Ht = np.matmul(self._GT, x[:, None])        # H^T, contiguous: a strided transpose is 3x slower
        F = self.F0 + H
        if check:
            self._check(F)
        strain = np.matmul(Ht, H)
        if self._flat:                                                      # R = I: a plate in the xy plane
            strain += H
            strain += Ht
        else:
            RH = np.matmul(self._F0T, H)
            strain += RH
            strain += RH.swapaxes(-1, -2)
        strain *= 0.5
        return F, strain

    def _check(self, F):
        with np.errstate(invalid="ignore"):
            det = det3(F)
        bad = ~(det > 0)                                     # catches NaN too
        if bad.any():
            e, p = np.argwhere(bad)[0]
            what = "non-finite state" if not np.isfinite(det[e, p]) else f"det F = {det[e, p]:.3g}"
            raise ElementInversionError(
                f"{self.element.name} element {e} inverted ({what}) at quadrature point {p} "
                f"(parametric {np.round(self.rule.points[p], 4).tolist()}); "
                f"{int(bad.sum())} point(s) in {len(np.unique(np.argwhere(bad)[:, 0]))} element(s)",
                element=int(e), point=int(p), det=float(det[e, p]))

    def strain_energy(self, q=None, *, u=None) -> float:
        """U(q) = int psi(E) |J0| dV [J]; q (n,) or the displacement u = q - q0 (n,)."""
        if self._use_compiled():                   # laws with psi = E_v . C E_v / 2 (else None)
            from exudyn_ancf_tri.kernels.compiled import compiled_strain_energy
            U = compiled_strain_energy(self, self._displacement(q, u))
            if U is not None:
                return U
        E = self._state(q, u)[1]
        U = float(np.sum(self.dV * self._law.energy_density(E)))
        return U + (self._shear.strain_energy(q, u=u) if self._shear else 0.0)

    # ------------------------------------------------------------ backend
    def _use_compiled(self) -> bool:
        """Whether force and tangent take the compiled path (:mod:`exudyn_ancf_tri.kernels.compiled`):
        backend "compiled" always (an error if numba is missing or the law is not supported),
        "auto" where numba imports and the law has a constant Voigt tangent, "numpy" never."""
        if self._compiled_ok is None:
            if self.backend == "numpy":
                self._compiled_ok = False
            else:
                from exudyn_ancf_tri.kernels import compiled
                try:
                    compiled.plan(self)                              # checks the law(s), sets up buffers
                    self._compiled_ok = True
                except (RuntimeError, TypeError):
                    if self.backend == "compiled":
                        raise
                    self._compiled_ok = False
        return self._compiled_ok

    def _displacement(self, q, u) -> np.ndarray:
        """u (n,) from the displacement or from q - q0 (shape-checked)."""
        if u is None:
            if q is None:
                raise TypeError("give the coordinates q or the displacement u")
            q = np.asarray(q, float)
            if q.shape != (self.n,):
                raise ValueError(f"coordinate vector must have shape ({self.n},), got {q.shape}")
            return q - self.mesh.q0
        return u

    def elastic_force(self, q=None, *, u=None, out=None) -> np.ndarray:
        """Q_s(q) = -dU/dq (Eq. 45), (n,) [N]; q (n,) or the displacement u = q - q0 (n,).
        ``out``: optional float64 (n,) array the result is written into and returned (the
        compiled path then allocates nothing that scales with the mesh)."""
        if self._use_compiled():
            from exudyn_ancf_tri.kernels.compiled import compiled_elastic_force
            return compiled_elastic_force(self, self._displacement(q, u), out=out)
        F, E = self._state(q, u)
        Q = self._force_from_stress(F, self._law.stress(E))
        Q = (Q + self._shear.elastic_force(q, u=u)) if self._shear else Q
        if out is not None:
            out[...] = Q
            return out
        return Q

    def _force_from_stress(self, F, S) -> np.ndarray:
        """-sum_e int B^T S dV = -int G (F S) dV, assembled (n,) [N]; F, S (E, Q, 3, 3)."""
        P = (F @ S) * self.dV[..., None, None]                              # (E, Q, i, J)
        nE, nA, nQ = self.nE, self.nA, self.dV.shape[1]
        P2 = P.transpose(0, 2, 1, 3).reshape(nE, 3, nQ * 3)                # (E, i, QJ)
        return -self._scatter(self._Gt.reshape(nE, nA, nQ * 3) @ P2.transpose(0, 2, 1))

    def force_and_tangent(self, q=None, *, u=None) -> tuple[np.ndarray, sp.csr_matrix]:
        """(Q_s (n,) [N], K = -dQ_s/dq csr (n, n) [N/m]) sharing one pass; q or u = q - q0."""
        if self._use_compiled():
            from exudyn_ancf_tri.kernels.compiled import compiled_force_and_tangent
            return compiled_force_and_tangent(self, self._displacement(q, u))
        F, strain = self._state(q, u)                                      # (E, Q, 3, 3) each
        S = self._law.stress(strain)                                       # (E, Q, 3, 3)
        nE, nA, nQ = self.nE, self.nA, self.dV.shape[1]
        B = self._strain_operator(F)                                        # (E, 3A, 6Q)
        Sv = to_voigt(S) * self.dV[..., None]                               # (E, Q, 6)
        force = -(B @ Sv.reshape(nE, nQ * 6, 1)).reshape(nE, nA, 3)
        C = self._law.tangent_voigt(strain)                                 # (6, 6) or (E, Q, 6, 6)
        if C.ndim == 2:                                                     # constant law: one 2D gemm
            CB = (B.reshape(-1, 6) @ C).reshape(nE, 3 * nA, nQ, 6)
        else:
            CB = np.einsum("emqv,eqvw->emqw", B.reshape(nE, 3 * nA, nQ, 6), C)
        CB *= self.dV[:, None, :, None]
        CB = CB.reshape(B.shape)
        Kmat = B @ CB.transpose(0, 2, 1)                                    # (E, 3A, 3A)
        SG = ((S * self.dV[..., None, None])[:, None] @ self._Gt[..., None])[..., 0]   # (E, A, Q, 3)
        Kgeo = self._Gt.reshape(nE, nA, nQ * 3) @ SG.reshape(nE, nA, nQ * 3).transpose(0, 2, 1)
        Q, K = self._scatter(force), self._assemble(Kmat + self._expand(Kgeo))
        if self._shear:
            Qs, Ks = self._shear.force_and_tangent(q, u=u)
            Q, K = Q + Qs, K + Ks
        return Q, K

    def tangent_stiffness(self, q=None, *, u=None) -> sp.csr_matrix:
        """K(q) = -dQ_s/dq, symmetric csr (n, n) with a fixed pattern [N/m]; q or u = q - q0."""
        return self.force_and_tangent(q, u=u)[1]

    def _strain_operator(self, F) -> np.ndarray:
        """B = dE_voigt/dx (E, 3A, 6Q) for the gradient F (E, Q, 3, 3) (engineering shears),
        laid out (E, A, i, Q, v) so that (E, 3A, 6Q) is a free reshape:
        B = (F_iI G_aJ + F_iJ G_aI) * (1/2 on normals). With Fdot in place of F it is
        d(Edot_voigt)/dx = d^2 E_voigt/dx^2 . x_t (E is quadratic in x)."""
        nE, nA, nQ = self.nE, self.nA, self.dV.shape[1]
        FI = np.ascontiguousarray((F[..., VOIGT_I] * VOIGT_HALF).transpose(0, 2, 1, 3))[:, None]   # (E, 1, 3, Q, 6)
        FJ = np.ascontiguousarray((F[..., VOIGT_J] * VOIGT_HALF).transpose(0, 2, 1, 3))[:, None]
        B = np.empty((nE, nA, 3, nQ, 6))
        np.multiply(FI, self._GJ[:, :, None], out=B)
        B += FJ * self._GI[:, :, None]                                      # (E, A, 3, Q, 6)
        return B.reshape(nE, 3 * nA, nQ * 6)

    # ------------------------------------------------ viscous stress (Kelvin-Voigt)
    @cached_property
    def reference_tangent(self) -> np.ndarray:
        """C0 (6, 6): the law's Voigt tangent dS/dE at the reference (zero strain), the
        modulus of the Kelvin-Voigt viscous stress S_v = eta C0 : Edot."""
        C = np.asarray(self._law.tangent_voigt(np.zeros((3, 3))), float)
        return C.reshape(6, 6)

    def _velocity_gradient(self, v) -> np.ndarray:
        """Fdot = sum_a v_a G_a^T (E, Q, 3, 3) from coordinate velocities v (n,) [1/s]."""
        x_t = self._element_vectors(v)                                      # (E, A, 3)
        return np.matmul(x_t.transpose(0, 2, 1)[:, None], self.G)

    def viscous_stress(self, F, Fdot, eta: float) -> np.ndarray:
        """Kelvin-Voigt stress S_v = eta C0 : Edot (E, Q, 3, 3) [Pa], Edot = sym(F^T Fdot):
        zero for any rigid velocity field (Fdot = W F, W skew) at any state F."""
        FtFd = F.swapaxes(-1, -2) @ Fdot
        Edot = 0.5 * (FtFd + FtFd.swapaxes(-1, -2))
        return from_voigt_stress(eta * (voigt_strain(Edot) @ self.reference_tangent.T))

    def viscoelastic_force(self, q=None, *, u=None, v, eta: float) -> np.ndarray:
        """Elastic plus Kelvin-Voigt viscous force -int B(q)^T (S(E) + eta C0 : Edot) dV, (n,) [N];
        q or the displacement u = q - q0 (n,), coordinate velocities v (n,), eta [s] >= 0."""
        F, E = self._state(q, u)
        S = self._law.stress(E) + self.viscous_stress(F, self._velocity_gradient(v), eta)
        Q = self._force_from_stress(F, S)
        return (Q + self._shear.viscoelastic_force(q, u=u, v=v, eta=eta)) if self._shear else Q

    def viscoelastic_force_and_tangents(self, q=None, *, u=None, v, eta: float
                                        ) -> tuple[np.ndarray, sp.csr_matrix, sp.csr_matrix]:
        """(Q, K, D) of the elastic + Kelvin-Voigt force Q(q, v) of :meth:`viscoelastic_force`:
        K = -dQ/dq (csr, not symmetric when v != 0) and D = -dQ/dv (symmetric csr), same
        fixed pattern as :meth:`force_and_tangent`, one pass.

        With B(F) = dE_v/dq and Bdot = B(Fdot) = d(Edot_v)/dq, S_v = eta C0 Edot_v:
        D = eta int B^T C0 B dV (the material part of the tangent with the reference modulus),
        K = K_elastic + int G (S_v) G^T dV (x I3, geometric part of S_v) + eta int B^T C0 Bdot dV.
        """
        F, strain = self._state(q, u)
        Fdot = self._velocity_gradient(v)
        nE, nA, nQ = self.nE, self.nA, self.dV.shape[1]
        B = self._strain_operator(F)                                        # (E, 3A, 6Q)
        Bdot = self._strain_operator(Fdot)
        S = self._law.stress(strain) + self.viscous_stress(F, Fdot, eta)   # (E, Q, 3, 3) total
        force = -(B @ (to_voigt(S) * self.dV[..., None]).reshape(nE, nQ * 6, 1)).reshape(nE, nA, 3)
        C0 = self.reference_tangent
        C0B = (B.reshape(-1, 6) @ C0).reshape(nE, 3 * nA, nQ, 6) * self.dV[:, None, :, None]
        C0B = C0B.reshape(B.shape)                                          # (E, 3A, 6Q): B C0 dV
        Kv = B @ C0B.transpose(0, 2, 1)                                     # int B C0 B^T dV
        C = self._law.tangent_voigt(strain)
        if C.ndim == 2 and np.array_equal(C, C0):                           # SVK-type law: K_mat = Kv
            Kmat = Kv
        else:
            CB = np.einsum("emqv,eqvw->emqw", B.reshape(nE, 3 * nA, nQ, 6),
                           np.broadcast_to(C, (nE, nQ, 6, 6))) * self.dV[:, None, :, None]
            Kmat = B @ CB.reshape(B.shape).transpose(0, 2, 1)
        SG = ((S * self.dV[..., None, None])[:, None] @ self._Gt[..., None])[..., 0]   # (E, A, Q, 3)
        Kgeo = self._Gt.reshape(nE, nA, nQ * 3) @ SG.reshape(nE, nA, nQ * 3).transpose(0, 2, 1)
        Kvel = eta * (C0B @ Bdot.transpose(0, 2, 1))                        # eta int B^T C0 Bdot dV
        Q = self._scatter(force)
        K = self._assemble(Kmat + Kvel + self._expand(Kgeo))
        D = self._assemble(eta * Kv)
        if self._shear:
            Qs, Ks, Ds = self._shear.viscoelastic_force_and_tangents(q, u=u, v=v, eta=eta)
            Q, K, D = Q + Qs, K + Ks, D + Ds
        return Q, K, D

    # ------------------------------------------------ strain and stress output
    def material_points(self, elements, points) -> "MaterialPoints":
        """Tabulate material points once: elements (P,) and parametric (volume)
        coordinates points (P, nvars), e.g. (xi, eta, zeta, chi) for triangles."""
        el = np.atleast_1d(np.asarray(elements, int))
        pts = np.atleast_2d(np.asarray(points, float))
        if pts.shape != (len(el), self.element.nvars()):
            raise ValueError(f"points must have shape ({len(el)}, {self.element.nvars()}), got {pts.shape}")
        if np.any((el < 0) | (el >= self.nE)):
            raise ValueError(f"element index out of range 0..{self.nE - 1}: {el.tolist()}")
        x0 = self._element_vectors(self.mesh.q0)
        N, G = [], []
        for e, p in zip(el, pts):           # setup only: one tabulation per point
            Ne, Gx = shape_gradients(self.element, p[None], self.D[e:e + 1], self.T[e:e + 1])
            N.append(Ne[0, 0])
            G.append(reference_metric(x0[e:e + 1], Gx, self.director[e:e + 1])[2][0, 0])   # (A, 3)
        return MaterialPoints(el, np.array(N), np.array(G))

    def position_at(self, q, elements, points=None) -> np.ndarray:
        """Positions r = S T p (P, 3) [m] of material points: ``(elements, points)`` or
        a :class:`MaterialPoints` from :meth:`material_points`."""
        mp = self._points(elements, points)
        return np.einsum("pa,pai->pi", mp.N, self._element_vectors(q)[mp.elements])

    def strain_at(self, q, elements, points=None) -> np.ndarray:
        """Green-Lagrange strain (P, 3, 3) at material points (as in :meth:`position_at`), in the
        local shell frame of the reference (global x, y, z for a plate in the xy plane)."""
        mp = self._points(elements, points)
        return green_lagrange(np.einsum("pai,paj->pij", self._element_vectors(q)[mp.elements], mp.G))

    def stress_at(self, q, elements, points=None) -> np.ndarray:
        """Second Piola-Kirchhoff stress (P, 3, 3) [Pa] at material points."""
        return self.material.stress(self.strain_at(q, elements, points))

    def _points(self, elements, points) -> "MaterialPoints":
        return elements if isinstance(elements, MaterialPoints) else self.material_points(elements, points)

    def nodal_strain(self, q, chi: float = 0.0) -> np.ndarray:
        """Strain (E, n_nodes_per_element, 3, 3) at each element's nodes, layer ``chi``, in the
        local shell frame of the reference (see :func:`shell_frame`).

        ANCF elements give the same value at a shared node from every element;
        conventional elements need not.
        """
        pts = self.element.node_points().copy()
        pts[:, -1] = chi
        _, Gx = shape_gradients(self.element, pts, self.D, self.T)        # all elements at once
        G = reference_metric(self._element_vectors(self.mesh.q0), Gx, self.director)[2]
        F = np.matmul(self._element_vectors(q).transpose(0, 2, 1)[:, None], G)
        return green_lagrange(F)

    def nodal_stress(self, q, chi: float = 0.0) -> np.ndarray:
        """Second Piola-Kirchhoff stress (E, n_nodes_per_element, 3, 3) [Pa] at each element's nodes."""
        return self.material.stress(self.nodal_strain(q, chi))

    def locate(self, point, chi: float = 0.0) -> list[tuple[int, np.ndarray]]:
        """Elements of the straight mesh containing ``point`` (x, y, z) [m] and its
        parametric coordinates in each (all elements when it lies on a shared edge or node)."""
        p = np.asarray(point, float)
        verts = self.mesh.corner_vertices()
        out = []
        if self.element.cell == "triangle":
            from exudyn_ancf_tri.core.geometry import volume_coordinates
            vc = volume_coordinates(np.broadcast_to(p, (self.nE, 3)), verts, self.mesh.thickness)
            inside = np.all(vc[:, :3] >= -1e-10, axis=1) & (np.abs(vc[:, 3]) < 1e-8)
            for e in np.flatnonzero(inside):
                out.append((int(e), np.r_[vc[e, :3], chi]))
        else:
            u = np.einsum("eij,ej->ei", self.D, p - verts[:, 0])
            inside = np.all((u[:, :2] >= -1e-10) & (u[:, :2] <= 1 + 1e-10), axis=1) & (np.abs(u[:, 2]) < 1e-8)
            for e in np.flatnonzero(inside):
                out.append((int(e), np.r_[u[e, :2], chi]))
        if not out:
            raise ValueError(f"point {p.tolist()} lies in no element of the straight mesh")
        return out
