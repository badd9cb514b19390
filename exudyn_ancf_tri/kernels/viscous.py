"""Kelvin-Voigt damping in the kernels (part of :class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels`).

The viscous stress S_v = eta C0 : Edot with Edot = sym(F^T Fdot), Fdot = sum_a v_a G_a^T and C0 the
law's tangent at the reference; zero for every rigid velocity field. This numpy path is the
reference; laws with a constant tangent take the compiled one
(:mod:`~exudyn_ancf_tri.kernels.compiled_viscous`), as the elastic force does.
"""
from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.core.materials.hyperelastic import is_hyperelastic
from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress, voigt_strain, to_voigt


class KelvinVoigtMixin:
    """Viscous stress, viscoelastic force and its two tangents; needs the MeshKernels tables."""

    def _viscous_compiled(self) -> bool:
        """The compiled Kelvin-Voigt passes cover laws S = C E (one tangent per point); a hyperelastic
        law's damping runs on numpy (its elastic part is compiled)."""
        return not is_hyperelastic(self._law)

    @cached_property
    def reference_tangent(self) -> np.ndarray:
        """C0 (6, 6): the law's Voigt tangent dS/dE at the reference (zero strain), the
        modulus of the Kelvin-Voigt viscous stress S_v = eta C0 : Edot; (E, Q, 6, 6) for a law
        bound to the kernels' points (``reference_tangents``, e.g. a PointwiseVoigtLaw)."""
        per_point = getattr(self._law, "reference_tangents", None)
        if per_point is not None:
            C = np.asarray(per_point, float)
            if C.shape != self.dV.shape + (6, 6):
                raise ValueError(f"{type(self._law).__name__}: tangents at the kernels' {self.dV.shape} points "
                                 f"expected, got shape {C.shape}")
            return C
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
        C0, Ev = self.reference_tangent, voigt_strain(Edot)
        return from_voigt_stress(eta * (Ev @ C0.T if C0.ndim == 2 else np.einsum("eqvw,eqw->eqv", C0, Ev)))

    def viscoelastic_force(self, q=None, *, u=None, v, eta: float, out=None) -> np.ndarray:
        """Elastic plus Kelvin-Voigt viscous force -int B(q)^T (S(E) + eta C0 : Edot) dV, (n,) [N];
        q or the displacement u = q - q0 (n,), coordinate velocities v (n,), eta [s] >= 0.
        ``out``: optional float64 (n,) array the result is written into and returned. Compiled
        (:mod:`~exudyn_ancf_tri.kernels.compiled_viscous`) where the elastic force is."""
        if self._use_compiled() and self._viscous_compiled():
            from exudyn_ancf_tri.kernels.compiled_viscous import compiled_viscoelastic_force
            return compiled_viscoelastic_force(self, self._displacement(q, u), v, eta, out=out)
        F, E = self._state(q, u)
        S = self._law.stress(E) + self.viscous_stress(F, self._velocity_gradient(v), eta)
        Q = self._force_from_stress(F, S)
        Q = (Q + self._shear.viscoelastic_force(q, u=u, v=v, eta=eta)) if self._shear else Q
        if out is not None:
            out[...] = Q
            return out
        return Q

    def viscoelastic_force_and_tangents(self, q=None, *, u=None, v, eta: float, rate_tol: float = 0.0
                                        ) -> tuple[np.ndarray, sp.csr_matrix, sp.csr_matrix]:
        """(Q, K, D) of the elastic + Kelvin-Voigt force Q(q, v) of :meth:`viscoelastic_force`:
        K = -dQ/dq (csr, not symmetric when v != 0) and D = -dQ/dv (symmetric csr), same
        fixed pattern as :meth:`force_and_tangent`, one pass.

        With B(F) = dE_v/dq and Bdot = B(Fdot) = d(Edot_v)/dq, S_v = eta C0 Edot_v:
        D = eta int B^T C0 B dV (the material part of the tangent with the reference modulus),
        K = K_elastic + int G (S_v) G^T dV (x I3, geometric part of S_v) + eta int B^T C0 Bdot dV.
        Compiled (:mod:`~exudyn_ancf_tri.kernels.compiled_viscous`) where the elastic tangent is.
        ``rate_tol`` > 0 (numpy, for :meth:`viscoelastic_jacobian`'s reference): an element with
        eta max |Fdot| < rate_tol (over its points) leaves its rate term eta B^T C0 Bdot out of K.
        """
        if not rate_tol and self._use_compiled() and self._viscous_compiled():
            from exudyn_ancf_tri.kernels.compiled_viscous import compiled_viscoelastic_force_and_tangents
            return compiled_viscoelastic_force_and_tangents(self, self._displacement(q, u), v, eta)
        F, strain = self._state(q, u)
        Fdot = self._velocity_gradient(v)
        nE, nA, nQ = self.nE, self.nA, self.dV.shape[1]
        B = self._strain_operator(F)                                        # (E, 3A, 6Q)
        Bdot = self._strain_operator(Fdot)
        S = self._law.stress(strain) + self.viscous_stress(F, Fdot, eta)   # (E, Q, 3, 3) total
        force = -(B @ (to_voigt(S) * self.dV[..., None]).reshape(nE, nQ * 6, 1)).reshape(nE, nA, 3)
        C0 = self.reference_tangent                                         # (6, 6) or (E, Q, 6, 6)
        if C0.ndim == 2:                                                    # constant: one 2D gemm
            C0B = (B.reshape(-1, 6) @ C0).reshape(nE, 3 * nA, nQ, 6)
        else:
            C0B = np.einsum("emqv,eqvw->emqw", B.reshape(nE, 3 * nA, nQ, 6), C0)
        C0B *= self.dV[:, None, :, None]
        C0B = C0B.reshape(B.shape)                                          # (E, 3A, 6Q): B C0 dV
        Kv = B @ C0B.transpose(0, 2, 1)                                     # int B C0 B^T dV
        C = self._law.tangent_voigt(strain)
        if C.shape == C0.shape and np.array_equal(C, C0):                   # S = C E_v laws: K_mat = Kv
            Kmat = Kv
        else:
            CB = np.einsum("emqv,eqvw->emqw", B.reshape(nE, 3 * nA, nQ, 6),
                           np.broadcast_to(C, (nE, nQ, 6, 6))) * self.dV[:, None, :, None]
            Kmat = B @ CB.reshape(B.shape).transpose(0, 2, 1)
        SG = ((S * self.dV[..., None, None])[:, None] @ self._Gt[..., None])[..., 0]   # (E, A, Q, 3)
        Kgeo = self._Gt.reshape(nE, nA, nQ * 3) @ SG.reshape(nE, nA, nQ * 3).transpose(0, 2, 1)
        Kvel = eta * (C0B @ Bdot.transpose(0, 2, 1))                        # eta int B^T C0 Bdot dV
        if rate_tol:                                                        # Newton's matrix: slow elements
            Kvel *= (eta * np.abs(Fdot).max(axis=(1, 2, 3)) >= rate_tol)[:, None, None]
        Q = self._scatter(force)
        K = self._assemble(Kmat + Kvel + self._expand(Kgeo))
        D = self._assemble(eta * Kv)
        if self._shear:
            Qs, Ks, Ds = self._shear.viscoelastic_force_and_tangents(q, u=u, v=v, eta=eta, rate_tol=rate_tol)
            Q, K, D = Q + Qs, K + Ks, D + Ds
        return Q, K, D

    def viscoelastic_jacobian(self, q=None, *, u=None, v, eta: float, a: float, b: float,
                              rate_tol: float = 0.0) -> sp.csr_matrix:
        """J = a K + b D (csr, the fixed pattern of :meth:`force_and_tangent`) of
        :meth:`viscoelastic_force_and_tangents` (K = -dQ/dq, D = -dQ/dv): Exudyn's jacobian with
        a = fODE2, b = fODE2_t. Compiled (:mod:`~exudyn_ancf_tri.kernels.compiled_jacobian`: one element
        pass, one data array) where the elastic tangent is; here a K + b D, the reference.
        ``rate_tol`` > 0: an element with eta max |Fdot| < rate_tol (Fdot at its points) drops its rate
        term a eta B^T C0 Bdot (Newton's iteration matrix of a time step: the callbacks pass
        :data:`JACOBIAN_RATE_TOL`; the residual stays exact); 0: J exactly."""
        if self._use_compiled() and self._viscous_compiled():
            from exudyn_ancf_tri.kernels.compiled_jacobian import compiled_viscoelastic_jacobian
            return compiled_viscoelastic_jacobian(self, self._displacement(q, u), v, eta, a, b, rate_tol)
        _, K, D = self.viscoelastic_force_and_tangents(q, u=u, v=v, eta=eta, rate_tol=rate_tol)
        return combine_tangents(K, D, a, b)


#: the time-step callbacks' ``rate_tol`` of ``viscoelastic_jacobian``: an assumed-strain element whose
#: rate eta max |Fdot| is below it keeps the symmetric part of its Newton matrix only
#: (:mod:`~exudyn_ancf_tri.kernels.compiled_assumed_jacobian`); the residual stays exact
JACOBIAN_RATE_TOL = 1e-3


def combine_tangents(K, D, a: float, b: float) -> sp.csr_matrix:
    """a K + b D as csr: the data combined where K and D share a pattern (the kernels' fixed one), else
    scipy's sum."""
    if np.array_equal(K.indptr, D.indptr) and np.array_equal(K.indices, D.indices):
        return sp.csr_matrix((a * K.data + b * D.data, K.indices.copy(), K.indptr.copy()), shape=K.shape)
    return sp.csr_matrix(a * K + b * D)
