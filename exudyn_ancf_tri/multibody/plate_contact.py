"""Penalty contact between two plate bodies, or of one plate with itself, in Exudyn.

:func:`add_plate_contact` adds one ``ObjectGenericODE2`` over the (non-pinned) nodes of both
bodies (body A's nodes first, then B's; Exudyn orders the object's q and jacobian by its
``nodeNumbers``, each node's coordinates in turn), with an all-zero mass matrix, the force of
:class:`~exudyn_ancf_tri.kernels.contact_pairs.PlatePairs` (A's contact points against B's
faces and B's against A's; one body: against its own, away from each point's element ring) and
its analytic jacobian ``fODE2 * K + fODE2_t * D``. It returns a :class:`PlateContact`: forces
on each body (they sum to zero), penetration, active points and a force sensor.

Example::

    a = add_plate(mbs, big, law); add_clamp(a, nodes_on_segment(big, [0, 0, 0], [0, 1, 0]))
    b = add_plate(mbs, small, law, gravity=[0, 0, -9.81])
    c = add_plate_contact(b, a)                      # symmetric: either order
    s = c.add_force_sensor()                         # force on body_a (3,) every output step
"""
from __future__ import annotations

import exudyn as exu
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import contact as kc
from exudyn_ancf_tri.kernels.contact_pairs import PlatePairs
from exudyn_ancf_tri.multibody.contact import object_coordinates
from exudyn_ancf_tri.multibody.node_objects import add_node_object
from exudyn_ancf_tri.multibody.registry import register_contact


def add_plate_contact(body_a, body_b=None, *, friction: float = 0.0, stiffness: float | None = None,
                      damping: float | None = None, points: str = "nodes", name: str | None = None) -> "PlateContact":
    """Penalty contact of plate ``body_a`` with ``body_b`` (None: self-contact of body_a).

    Contact points on both faces of each plate (``points``: "nodes", "nodes+centroids",
    "nodes+midpoints"). stiffness: areal k_a [N/m^3], default the smaller of the two bodies'
    :func:`~exudyn_ancf_tri.kernels.contact.default_parameters`; damping: areal c_a
    [N s/m^3], default half of critical for the reduced mass per area m_A m_B / (m_A + m_B)
    on k_a (self-contact: m / 2); friction: Coulomb mu >= 0. Onset 1e-5 h, damping ramp
    1e-5 h (h the smaller thickness) and capped at the elastic force, friction regularization 1e-2 m/s."""
    bodies = [body_a] if body_b is None or body_b is body_a else [body_a, body_b]
    if name is None:
        name = f"plate_contact{body_a.mbs.systemData.NumberOfObjects()}"
    if len(bodies) == 2 and bodies[1].mbs is not body_a.mbs:
        raise ValueError(f"{name}: the two bodies are in different systems")
    mu = float(friction)
    if not np.isfinite(mu) or mu < 0:
        raise ValueError(f"{name}: friction must be finite and >= 0, got {friction!r}")
    cps = [kc.contact_points(b.kernels, points, "both") for b in bodies]
    m_area = [b.mass_properties()["mass"] / float(cp.area[cp.chi == -1].sum()) for b, cp in zip(bodies, cps)]
    reduced = m_area[0] / 2 if len(bodies) == 1 else m_area[0] * m_area[1] / (m_area[0] + m_area[1])
    h = min(float(np.min(b.mesh.thickness)) for b in bodies)
    if stiffness is None:
        k = []
        for b, m in zip(bodies, m_area):
            E = kc.law_modulus(b.kernels.material)              # None (a laminate): no cap
            k.append(kc.default_parameters(b.mesh, np.inf if E is None else E, m)["stiffness"])
        k = min(k)
    else:
        k = float(stiffness)
        if not np.isfinite(k) or k <= 0:
            raise ValueError(f"{name}: stiffness must be finite and > 0, got {stiffness!r}")
    c = 2.0 * kc.DAMPING_RATIO * np.sqrt(k * reduced) if damping is None else float(damping)
    if not np.isfinite(c) or c < 0:
        raise ValueError(f"{name}: damping must be finite and >= 0, got {damping!r}")
    # the object's coordinates: every node a contact point or a facet corner touches
    nodes, columns, offset = [], [], 0
    for b in bodies:
        nb, cb = object_coordinates(b, sp.identity(b.mesh.n_coordinates, format="csr"))
        nodes += nb
        columns.append(offset + cb)
        offset += b.mesh.n_coordinates
    columns = np.concatenate(columns)
    if not len(columns):
        raise ValueError(f"{name}: every node is pinned; nothing can move")
    reference = np.concatenate([b.q_ref for b in bodies])
    law = PlatePairs([(b.mesh, cp) for b, cp in zip(bodies, cps)], k, c, mu, kc.ONSET_DEPTH * h,
                     kc.FRICTION_VELOCITY, columns=columns, reference=reference, delta_d=kc.DAMPING_DEPTH * h)
    contact = PlateContact(bodies, name, law, columns, k, c)
    contact.check_start()
    contact.object_number = add_node_object(body_a.mbs, name, nodes, len(columns), contact.force_callback,
                                            contact.jacobian_callback)
    register_contact(body_a.mbs, contact)
    return contact


class PlateContact:
    """A penalty contact between plates (made by :func:`add_plate_contact`): ``bodies`` (one or
    two), ``law`` (:class:`~exudyn_ancf_tri.kernels.contact_pairs.PlatePairs`), ``stiffness`` /
    ``damping`` (areal values used), ``object_number``; queries read the bodies' current state."""

    def __init__(self, bodies, name, law: PlatePairs, columns, stiffness: float, damping: float):
        self.bodies, self.name, self.law, self.columns = bodies, name, law, columns
        self.stiffness, self.damping = stiffness, damping
        self.object_number = -1
        self.n_force = self.n_jacobian = 0

    def __int__(self):
        return int(self.object_number)

    def __index__(self):
        return int(self.object_number)

    def __repr__(self):
        kind = "self-contact" if len(self.bodies) == 1 else "2 plates"
        return f"PlateContact({self.name!r}, object {self.object_number}, {kind}, k_a = {self.stiffness:.3g} N/m^3)"

    # ------------------------------------------------------------ Exudyn callbacks
    def force_callback(self, mbs, t, itemNumber, q, q_t):
        self.n_force += 1
        f = self.law.force(np.asarray(q, float), np.asarray(q_t, float))
        if not np.isfinite(f.sum()):
            raise FloatingPointError(f"{self.name}: non-finite contact force at t = {t:.6g} s")
        return memoryview(f)

    def jacobian_callback(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.n_jacobian += 1
        _, K, D = self.law.force_and_jacobian(np.asarray(q, float), np.asarray(q_t, float))
        return (fODE2 * K + fODE2_t * D).tocsr()

    # ------------------------------------------------------------ state
    def _state(self, configuration):
        u = np.concatenate([b.coordinates(configuration) - b.q_ref for b in self.bodies])
        v = np.concatenate([b.velocities(configuration) for b in self.bodies])
        return u[self.columns], v[self.columns]

    def forces(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Total contact force on each body (n_bodies, 3) [N]: body_a, then body_b (they
        sum to zero; self-contact: one row, zero)."""
        return self.law.plate_forces(*self._state(configuration))

    def total_force(self, t=None, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Contact force (3,) [N] on body_a (``t`` ignored; for sensors). Self-contact: the
        force on the contact points alone (the reactions on the facets cancel it)."""
        if len(self.bodies) == 2:
            return self.forces(configuration)[0]
        return self.point_forces(configuration).sum(axis=0)

    def point_forces(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Force on every contact point (P_all, 3) [N] (body_a's points, then body_b's)."""
        return self.law.point_forces(*self._state(configuration))

    def penetration(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Penetration depth (P_all,) [m] of every contact point."""
        return self.law.penetration(self._state(configuration)[0])

    def max_penetration(self, configuration=exu.ConfigurationType.Current) -> float:
        """The deepest penetration [m]."""
        return float(self.penetration(configuration).max())

    def n_active(self, configuration=exu.ConfigurationType.Current) -> int:
        """Number of contact points carrying a force."""
        return int(np.count_nonzero(np.any(self.point_forces(configuration) != 0.0, axis=1)))

    def add_force_sensor(self) -> int:
        """A SensorUserFunction storing :meth:`total_force` (3,) [N] every output step."""
        return self.bodies[0].add_user_sensor(
            lambda mbs, t, s, f, configuration: list(self.total_force(t, configuration)))

    def check_start(self) -> None:
        """Raise ValueError if a contact point penetrates a plate in the initial configuration."""
        u = np.concatenate([b.initial_coordinates() - b.q_ref for b in self.bodies])[self.columns]
        pen = self.law.penetration(u)
        if np.any(pen > 0):
            i = int(np.argmax(pen))
            raise ValueError(f"{self.name}: {np.count_nonzero(pen)} contact point(s) penetrate a plate at the start "
                             f"(deepest: point {i}, {pen[i]:.3g} m); move the plates apart")
