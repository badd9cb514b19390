"""The force and jacobian callbacks that Exudyn calls for a plate body, and their timings.

Exudyn's ``ObjectGenericODE2`` of a :class:`~exudyn_ancf_tri.multibody.body.PlateBody` calls

    forceUserFunction(mbs, t, itemNumber, q, q_t)                  -> f (n_active,) [N]
    jacobianUserFunction(mbs, t, itemNumber, q, q_t, fODE2, fODE2_t) -> csr (n_active, n_active)

with ``q``, ``q_t`` the displacements [m, -] and velocities of the body's active coordinates
(Python lists, measured from the reference). The force is elastic + gravity + damping, one
vectorized kernel call, plus the body's contacts (``force_hooks``: each ``add_force`` /
``active_jacobian``, :class:`~exudyn_ancf_tri.multibody.contact.Contact`); the jacobian is the analytic sparse fODE2 (-df/dq) + fODE2_t (-df/dq_t)
(Exudyn's factors: EXUDYN_NOTES.md), so that GeneralizedAlpha, SolveStatic and
ComputeODE2Eigenvalues run without numerical differentiation.

:class:`PlateCallbacks` is a mixin of PlateBody: it uses the body's ``mesh``, ``kernels``,
``active``, ``gravity_force``, ``damping_matrix``, ``viscosity``, ``times`` and ``_buffers``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.kernels.sparse_products import subtract_product
from exudyn_ancf_tri.kernels.viscous import JACOBIAN_RATE_TOL


@dataclass
class CallbackTimes:
    """Wall time [s] and counts of the force and jacobian callbacks, and the number of this
    body's user-sensor evaluations (for benchmarks and
    :func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic`'s allocation check)."""
    force: float = 0.0
    jacobian: float = 0.0
    n_force: int = 0
    n_jacobian: int = 0
    n_sensor: int = 0


class PlateCallbacks:
    """The force / jacobian callbacks of a PlateBody (a mixin; the state lives in PlateBody)."""

    def exudyn_user_functions(self) -> dict:
        """The ``forceUserFunction`` and ``jacobianUserFunction`` of this body's ObjectGenericODE2."""
        return dict(forceUserFunction=self._force_for_exudyn, jacobianUserFunction=self._jacobian)

    def _force(self, mbs, t, itemNumber, q, q_t) -> np.ndarray:
        """Generalized force on the active coordinates (elastic + gravity + damping) [N], a new
        array: Exudyn's forceUserFunction contract (Exudyn itself calls :meth:`_force_callback`,
        which returns the same numbers in a reused buffer)."""
        return self._force_callback(mbs, t, itemNumber, q, q_t).copy()

    def _force_for_exudyn(self, mbs, t, itemNumber, q, q_t) -> memoryview:
        """The forceUserFunction given to Exudyn: :meth:`_force_callback`'s buffer as a
        memoryview. Exudyn 1.13.6 reads the returned sequence item by item into a std::vector;
        from an ndarray each item becomes a numpy scalar, from a memoryview a plain float:
        measured 0.1 ms less per call at 1356 coordinates (benchmarks/RESULTS.md, main_job)."""
        return memoryview(self._force_callback(mbs, t, itemNumber, q, q_t))

    def _force_callback(self, mbs, t, itemNumber, q, q_t) -> np.ndarray:
        """The force behind :meth:`_force_for_exudyn`. ``q``, ``q_t``: Exudyn's displacements and
        velocities of the active coordinates (Python lists). Returns a buffer that the next call
        overwrites (Exudyn copies it at once): without damping a call allocates nothing that
        scales with the mesh (list -> buffer by item assignment, the kernel writes into the
        force buffer, gravity added in place, the finite check on a scalar sum)."""
        t0 = time.perf_counter()
        if self.newton_monitor is not None:                   # solve_dynamic's jacobian renewal rule
            self.newton_monitor.residual(t)
        b = self._buffers if "u" in self._buffers else self._make_buffers()
        damped = bool(self.viscosity) or self.damping_matrix is not None
        if self.all_active:
            u = b["u"]
            u[:] = q                                          # no temporary array of the list
        else:
            b["qa"][:] = q
            u = b["u"]
            u[self.active] = b["qa"]
        try:
            if damped:
                v = b["va"]
                v[:] = q_t
            if self.viscosity and v.any():                    # Kelvin-Voigt (and Rayleigh's beta)
                if not self.all_active:
                    b["v"][self.active] = v                   # pinned coordinates stay at rest
                vf = v if self.all_active else b["v"]
                if b["viscous_out"]:
                    f = self.kernels.viscoelastic_force(u=u, v=vf, eta=self.viscosity, out=b["f"])
                else:                                         # a kernel class without out=
                    f = self.kernels.viscoelastic_force(u=u.copy(), v=vf.copy(), eta=self.viscosity)
            elif b["out"]:
                f = self.kernels.elastic_force(u=u, out=b["f"])
            else:                                             # a kernel class without out=
                f = self.kernels.elastic_force(u=u.copy())
        except ElementInversionError as e:
            raise ElementInversionError(f"at t = {t:.6g} s: {e}", e.element, e.point, e.det) from None
        f += self.gravity_force
        if self.force_hooks:                                  # contacts (add_contact): in this call, no object of their own
            va = b["va"]
            if not damped:                                    # a damped call has copied them already
                va[:] = q_t
            vf = va if self.all_active else b["v"]
            if not self.all_active:
                vf[self.active] = va
            for hook in self.force_hooks:
                hook.add_force(t, u, vf, f)
        if not np.isfinite(f.sum()):                          # NaN/inf anywhere makes the sum so
            bad = np.flatnonzero(~np.isfinite(f))
            where = f"at mesh coordinate {int(bad[0])}" if bad.size else "(its sum overflows)"
            raise FloatingPointError(f"at t = {t:.6g} s: non-finite generalized force {where}")
        if not self.all_active:
            f = np.take(f, self.active, out=b["fa"], mode="clip")     # "raise" would buffer a copy
        if self.damping_matrix is not None:                 # Rayleigh's alpha M: f_d = -D q_t (active coordinates)
            subtract_product(self.damping_matrix, v, f)       # in place, no temporary
        self.times.force += time.perf_counter() - t0
        self.times.n_force += 1
        return f

    def _combined(self, K, D, fODE2: float, fODE2_t: float):
        """fODE2 K + fODE2_t (D + alpha M) on the active coordinates, csr (n_active, n_active) (K may be
        the kernels' whole a K + b D already, fODE2 = 1 and D None: then only Rayleigh's alpha M is added). K and D
        come in the kernels' fixed pattern: the active sub-pattern is found once
        (:class:`~exudyn_ancf_tri.kernels.sparse_products.SubPattern`) and a call gathers and adds data
        arrays; a matrix in another pattern takes scipy's slicing and sums."""
        sub = self._buffers.get("pattern")
        if sub is None:
            from exudyn_ancf_tri.kernels.sparse_products import SubPattern
            sub = self._buffers["pattern"] = SubPattern(*self.kernels.csr_pattern[:2], self.active)
            alpha_m = None if self.damping_matrix is None else sub.aligned(self.damping_matrix)
            self._buffers["alpha_m"] = alpha_m
        if sub.matches(K) and (D is None or not fODE2_t or sub.matches(D)) and \
                (self.damping_matrix is None or not fODE2_t or self._buffers["alpha_m"] is not None):
            data = sub.take(K.data) * fODE2
            if fODE2_t:
                if D is not None:
                    data += fODE2_t * sub.take(D.data)
                if self.damping_matrix is not None:
                    data += fODE2_t * self._buffers["alpha_m"]
            return sub.matrix(data)
        if not self.all_active:                               # another pattern: slice and sum
            K = K[self.active][:, self.active]
            D = None if D is None else D[self.active][:, self.active]
        J = K * fODE2
        if fODE2_t:
            if D is not None:
                J = J + D * fODE2_t
            if self.damping_matrix is not None:
                J = J + self.damping_matrix * fODE2_t
        return J

    def _make_buffers(self) -> dict:
        """Work arrays of the force callback, sized once (mesh coordinates n, active ones)."""
        import inspect
        n = self.mesh.n_coordinates
        self._buffers.update(u=np.zeros(n), f=np.zeros(n), qa=np.zeros(len(self.active)),
                             fa=np.zeros(len(self.active)), v=np.zeros(n), va=np.zeros(len(self.active)),
                             out="out" in inspect.signature(self.kernels.elastic_force).parameters,
                             viscous_out="out" in inspect.signature(self.kernels.viscoelastic_force).parameters)
        return self._buffers

    def jacobian_matrix(self, q, q_t, fODE2: float, fODE2_t: float, t: float = 0.0):
        """The jacobian callback's matrix fODE2 (-df/dq) + fODE2_t (-df/dq_t), csr (n_active,
        n_active) [fODE2 N/m + fODE2_t N s/m], at Exudyn's displacements ``q`` [m, -] and
        velocities ``q_t`` of the active coordinates at time ``t`` [s] (named in an inversion
        error), without counting as a callback call (for
        :mod:`~exudyn_ancf_tri.multibody.initial_accelerations`)."""
        counts = (self.times.jacobian, self.times.n_jacobian)
        try:
            return self._jacobian(self.mbs, t, self.object_number, q, q_t, fODE2, fODE2_t)
        except ElementInversionError as e:
            raise ElementInversionError(f"at t = {t:.6g} s: {e}", e.element, e.point, e.det) from None
        finally:
            self.times.jacobian, self.times.n_jacobian = counts

    def _jacobian(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        """fODE2 (-df/dq) + fODE2_t (-df/dq_t) (Exudyn's convention, see EXUDYN_NOTES.md)."""
        t0 = time.perf_counter()
        if self.newton_monitor is not None:
            self.newton_monitor.jacobian()
        D = None                                              # -df/dq_t of the Kelvin-Voigt stress
        v = np.asarray(q_t, float) if self.viscosity else None
        factor = fODE2                                        # what _combined scales K by
        u = self.full_displacement(q)
        if self.viscosity and (v.any() or fODE2_t):
            vf = self.full_velocity(v)
            if hasattr(self.kernels, "viscoelastic_jacobian"):    # fODE2 K + fODE2_t D in one pass
                K = self.kernels.viscoelastic_jacobian(u=u, v=vf, eta=self.viscosity, a=fODE2, b=fODE2_t,
                                                       rate_tol=JACOBIAN_RATE_TOL)    # Newton's matrix
                factor = 1.0
            else:
                _, K, D = self.kernels.viscoelastic_force_and_tangents(u=u, v=vf, eta=self.viscosity)
        else:
            K = self.kernels.tangent_stiffness(u=u)
        J = self._combined(K, D, factor, fODE2_t)
        if self.force_hooks:                                  # contacts' fODE2 K_c + fODE2_t D_c, on the active coordinates
            vf = self.full_velocity(np.asarray(q_t, float))
            for hook in self.force_hooks:
                J = J + hook.active_jacobian(u, vf, fODE2, fODE2_t)
        self.times.jacobian += time.perf_counter() - t0
        self.times.n_jacobian += 1
        return J
