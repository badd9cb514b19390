"""Contact of a plate body with rigid obstacles (fixed in space or carried by a rigid body), as a
penalty force in Exudyn.

:func:`add_contact` adds the penalty contact force Q = W^T f of the contact points to the plate's
own ``forceUserFunction`` and ``fODE2 * K + fODE2_t * D`` with the analytic K = -dQ/dq,
D = -dQ/dq_t to its ``jacobianUserFunction`` (``PlateBody.force_hooks``;
:mod:`exudyn_ancf_tri.kernels.contact`: law, defaults; :mod:`~exudyn_ancf_tri.kernels.contact_points`;
:mod:`exudyn_ancf_tri.kernels.contact_surfaces`: Plane, Sphere, Cylinder, Box). An Exudyn object of its
own over the plate's nodes (the first design) cost 1.2-1.4x a step with no point touching: Exudyn
hands every object its coordinates as lists. It returns a :class:`Contact` with queries at the
current state (per-point forces, total force, penetration, number of active points) and a sensor
of the total contact force.

Example::

    body = add_plate(mbs, mesh, material, gravity=[0, 0, -9.81])
    floor = add_contact(body, Plane([0, 0, 0], [0, 0, 1]), friction=0.3)
    s = floor.add_force_sensor()                   # total contact force (3,) every output step
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.2, 1e-4))
    print(floor.total_force(), floor.max_penetration(), floor.n_active())

Bad input (an unknown obstacle, friction < 0, a non-positive stiffness or damping < 0, a
plate penetrating an obstacle at the start) raises before anything is added to the ``mbs``.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import contact as kc
from exudyn_ancf_tri.kernels.contact_surfaces import obstacle_list
from exudyn_ancf_tri.multibody.node_objects import node_coordinates, nodes_of_coordinates
from exudyn_ancf_tri.multibody.registry import register_contact
from exudyn_ancf_tri.multibody.rigid_obstacles import add_reaction_loads, check_rigid_body, rigid_pose


#: check_start lets through depths below START_TOLERANCE h (round-off of a touching point)
START_TOLERANCE = 1e-9
#: recommended_step's default: steps per contact period (under 0.2 % energy error per undamped impact)
STEPS_PER_CONTACT_PERIOD = 40


def add_contact(body, obstacles, *, friction: float = 0.0, stiffness: float | None = None,
                damping: float | None = None, points: str = "nodes", side: str = "both",
                onset: float | None = None, damping_depth: float | None = None, friction_velocity: float = kc.FRICTION_VELOCITY,
                rigid_body: int | None = None, name: str | None = None) -> "Contact":
    """Penalty contact of ``body`` (a PlateBody) with one obstacle or a list of them
    (:class:`~exudyn_ancf_tri.kernels.contact_surfaces.Plane`, ``Sphere``, ``Cylinder``, ``Box``).

    friction: Coulomb coefficient mu >= 0 (regularized below ``friction_velocity`` [m/s]).
    stiffness: areal penalty stiffness k_a [N/m^3] (a point's spring: k_a times its tributary
    area); default min(1e4 rho h g0 / h, E / L_e) (g0 = 9.81; E the law's modulus where it has
    one, L_e the mean edge length): the weight presses a point in by 1e-4 h and an impact lasts
    about half of ``contact_period()`` = 2 pi sqrt(h / (1e4 g0)) (see :mod:`~exudyn_ancf_tri.kernels.contact`). damping: areal damping
    c_a [N s/m^3], default half of critical for each point's mass on its spring, 2 * 0.5 *
    sqrt(k_a rho h). points: "nodes", "nodes+centroids", "nodes+midpoints" or "quadrature" (6 points of
    an area rule per triangle, 3 x 3 per quad, each with its weight's area: a uniform pressure loads
    the plate consistently, so a flat plate landing flat is not bent by its contact; the node sets
    load the nodal positions only); side: "both"
    (default), "bottom", "top" or "mid" (chi = -1 / +1 / 0). onset: depth of the C1 quadratic
    onset delta0 [m], default 1e-5 h; damping_depth: the depth delta_d [m] over which the damping
    ramps in, default 1e-5 h (the damping force is also capped at the elastic force, so that it does
    not jump in at first touch; :mod:`~exudyn_ancf_tri.kernels.contact`). rigid_body: None (the
    obstacles are fixed in space) or the object number of an Exudyn rigid body that carries them,
    given in its body frame: they move with it and the reaction acts on it
    (:mod:`~exudyn_ancf_tri.multibody.rigid_obstacles`; the start is then not checked for
    penetration, the body's pose being known only after ``Assemble``). Returns a :class:`Contact`;
    the model's solves then use a Newton tolerance of its own
    (:mod:`~exudyn_ancf_tri.multibody.contact_tolerance`) and, in ``solve_dynamic``, a jacobian renewal
    rule of their own (:mod:`~exudyn_ancf_tri.multibody.jacobian_renewal`)."""
    name = _name(body, name)
    try:
        items = obstacle_list(obstacles)
    except (TypeError, ValueError) as exc:
        raise type(exc)(f"{name}: {exc}") from None
    mu = _number(friction, name, "friction", minimum=0.0)
    h = float(np.mean(body.mesh.thickness))
    mass_per_area = body.mass_properties()["mass"] / float(np.sum(_areas(body)))
    if stiffness is None:
        E = kc.law_modulus(body.kernels.material)              # None (a laminate): no cap
        defaults = kc.default_parameters(body.mesh, np.inf if E is None else E, mass_per_area)
    else:
        k = _number(stiffness, name, "stiffness", minimum=0.0, strict=True)
        defaults = {"stiffness": k, "damping": 2.0 * kc.DAMPING_RATIO * np.sqrt(k * mass_per_area),
                    "delta0": kc.ONSET_DEPTH * h, "delta_d": kc.DAMPING_DEPTH * h, "v_eps": kc.FRICTION_VELOCITY}
    c = defaults["damping"] if damping is None else _number(damping, name, "damping", minimum=0.0)
    delta0 = defaults["delta0"] if onset is None else _number(onset, name, "onset", minimum=0.0, strict=True)
    delta_d = defaults["delta_d"] if damping_depth is None else _number(damping_depth, name, "damping_depth",
                                                                          minimum=0.0, strict=True)
    v_eps = _number(friction_velocity, name, "friction_velocity", minimum=0.0, strict=True)
    try:
        cp = kc.contact_points(body.kernels, points, side)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None
    _, coords = object_coordinates(body, cp.W)
    if not len(coords):
        raise ValueError(f"{name}: every contact point sits on pinned nodes; nothing can move")
    law = kc.PenaltyContact(cp, items, defaults["stiffness"], c, mu, delta0, v_eps, columns=coords,
                            reference=body.q_ref, delta_d=delta_d)
    contact = Contact(body, name, law, coords)
    if rigid_body is None:
        contact.check_start()
    else:
        contact.rigid_body = check_rigid_body(body.mbs, rigid_body, name)
    # the contact rides in the plate's own force and jacobian callbacks (PlateBody.force_hooks): an
    # ObjectGenericODE2 of its own over the plate's nodes cost 1.2-1.4x a step with no point touching
    # (Exudyn hands every object its coordinates as lists), benchmarks/contact_costs.py
    contact.object_number = body.object_number
    body.force_hooks.append(contact)
    if rigid_body is not None:
        contact.reaction_loads = add_reaction_loads(contact)
    register_contact(body.mbs, contact)
    return contact


class Contact:
    """A penalty contact of a plate with rigid obstacles (made by :func:`add_contact`).

    ``object_number``: the plate's ObjectGenericODE2, whose force and jacobian callbacks evaluate the
    contact (:meth:`add_force`, :meth:`active_jacobian`; ``force_callback`` / ``jacobian_callback``
    give the same on the contact's own coordinates); ``law``: the kernels'
    :class:`~exudyn_ancf_tri.kernels.contact.PenaltyContact` (``law.points``: the contact
    points, ``law.k`` / ``law.d``: their springs [N/m] and dampers [N s/m]); ``stiffness``,
    ``damping``: the areal values used. Queries read the body's current state (or the
    configuration given); the callbacks count their calls (``n_force``, ``n_jacobian``)."""

    def __init__(self, body, name: str, law: kc.PenaltyContact, coordinates: np.ndarray):
        self.body, self.name, self.law, self.coordinates = body, name, law, coordinates
        self.bodies = [body]
        self.rigid_body = None                                 # the Exudyn rigid body carrying the obstacles
        self.object_number = -1
        self.n_force = self.n_jacobian = 0
        area = law.points.area
        self.stiffness = float(law.k[0] / area[0])
        self.damping = float(law.d[0] / area[0])

    def __int__(self):
        return int(self.object_number)

    def __index__(self):
        return int(self.object_number)

    def __repr__(self):
        return (f"Contact({self.name!r}, object {self.object_number}, {len(self.law.points)} points, "
                f"{len(self.law.obstacles)} obstacle(s), k_a = {self.stiffness:.3g} N/m^3)")

    # ------------------------------------------------------------ Exudyn callbacks
    def force_callback(self, mbs, t, itemNumber, q, q_t):
        self.n_force += 1
        self._set_pose(exu.ConfigurationType.Current)
        f = self.law.force(np.asarray(q, float), np.asarray(q_t, float))
        if not np.isfinite(f.sum()):
            raise FloatingPointError(f"{self.name}: non-finite contact force at t = {t:.6g} s")
        return memoryview(f)

    def add_force(self, t, u, v, f) -> None:
        """Add the generalized contact force to the plate's force f (n,) [N] at its mesh
        displacement u (n,) and coordinate velocities v (n,) (the plate's force callback)."""
        self.n_force += 1
        self._set_pose(exu.ConfigurationType.Current)
        Q = self.law.force(u[self.coordinates], v[self.coordinates])
        if not np.isfinite(Q.sum()):
            raise FloatingPointError(f"{self.name}: non-finite contact force at t = {t:.6g} s")
        f[self.coordinates] += Q

    def active_jacobian(self, u, v, fODE2: float, fODE2_t: float):
        """fODE2 K + fODE2_t D of the contact on the plate's active coordinates (csr) at its mesh
        displacement u and velocities v (the plate's jacobian callback)."""
        self.n_jacobian += 1
        self._set_pose(exu.ConfigurationType.Current)
        Jc = self.law.jacobian(u[self.coordinates], v[self.coordinates], fODE2, fODE2_t)
        P = getattr(self, "_to_active", None)
        if P is None:                                          # contact coordinates -> active ones, once
            body = self.body
            pos = np.full(body.mesh.n_coordinates, -1)
            pos[body.active] = np.arange(len(body.active))
            rows = pos[self.coordinates]
            keep = np.flatnonzero(rows >= 0)
            P = self._to_active = sp.csr_matrix((np.ones(len(keep)), (rows[keep], keep)),
                                                shape=(len(body.active), len(self.coordinates)))
        return (P @ Jc @ P.T).tocsr()

    def jacobian_callback(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.n_jacobian += 1
        self._set_pose(exu.ConfigurationType.Current)
        return self.law.jacobian(np.asarray(q, float), np.asarray(q_t, float), fODE2, fODE2_t)

    # ------------------------------------------------------------ state
    def _set_pose(self, configuration):
        """The law's obstacle frame: the rigid body's pose in ``configuration`` (None: fixed)."""
        if self.rigid_body is not None:
            self.law.pose = rigid_pose(self.body.mbs, self.rigid_body, configuration)

    def _state(self, configuration):
        self._set_pose(configuration)
        u = self.body.coordinates(configuration) - self.body.q_ref
        v = self.body.velocities(configuration)
        return u[self.coordinates], v[self.coordinates]

    def point_positions(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Positions (P, 3) [m] of the contact points (order: ``law.points``)."""
        return self.law.positions(self._state(configuration)[0])

    def point_forces(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Contact force on every contact point (P, 3) [N] (order: ``law.points``)."""
        return self.law.point_forces(*self._state(configuration))

    def total_force(self, t=None, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Total force (3,) [N] of the obstacles on the plate (``t`` is ignored: the force
        depends on the state alone; it is there for use in a sensor)."""
        return self.point_forces(configuration).sum(axis=0)

    def penetration(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Penetration depth (P,) [m] of every contact point (deepest over the obstacles)."""
        return self.law.penetration(self._state(configuration)[0])

    def max_penetration(self, configuration=exu.ConfigurationType.Current) -> float:
        """The deepest penetration [m] over the contact points."""
        return float(self.penetration(configuration).max())

    def energy(self, configuration=exu.ConfigurationType.Current) -> float:
        """The elastic penalty energy [J] stored in the contact springs (the potential of the normal
        force; add it to ``body.energies()`` for an energy balance)."""
        return self.law.energy(self._state(configuration)[0])

    def contact_period(self) -> float:
        """T_c = 2 pi sqrt(m_p / k_p) [s]: the shortest period of a contact point's mass (its share of
        the plate's mass, by tributary area) on its penalty spring, undamped. An impact lasts about
        T_c / 2. See :meth:`recommended_step`."""
        mass_per_area = self.body.mass_properties()["mass"] / float(np.sum(_areas(self.body)))
        m_p = mass_per_area * self.law.points.area             # each face's areas sum to the plate's
        return float(np.min(2.0 * np.pi * np.sqrt(m_p / self.law.k)))

    def recommended_step(self, steps_per_period: float = STEPS_PER_CONTACT_PERIOD) -> float:
        """A time step [s] for impacts: contact_period() / steps_per_period (default 40). The
        undamped bounce of validation/contact.py (default law, T_c = 2.0 ms) gains 1.1 % of its energy
        per impact at 20 steps per T_c (h = 1e-4 s), 0.15 % at 40 (5e-5 s), 0.015 % at 100 (2e-5 s):
        the error falls as about h^3. A plate that only rests or slides needs no such step."""
        if not steps_per_period > 0:
            raise ValueError(f"{self.name}: steps_per_period must be > 0, got {steps_per_period!r}")
        return self.contact_period() / float(steps_per_period)

    def n_active(self, configuration=exu.ConfigurationType.Current) -> int:
        """Number of contact points carrying a force."""
        return int(np.count_nonzero(np.any(self.point_forces(configuration) != 0.0, axis=1)))

    def generalized_force(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """The contact force (n,) over all mesh coordinates (zero on pinned ones)."""
        f = np.zeros(self.body.mesh.n_coordinates)
        f[self.coordinates] = self.law.force(*self._state(configuration))
        return f

    def add_force_sensor(self) -> int:
        """A SensorUserFunction storing the total contact force (3,) [N] every output step
        (``mbs.GetSensorStoredData(s)``: columns t, Fx, Fy, Fz). Returns the sensor."""
        return self.body.add_user_sensor(
            lambda mbs, t, s, f, configuration: list(self.total_force(t, configuration)))

    def check_start(self) -> None:
        """Raise ValueError naming the points (nodes) that penetrate an obstacle in the
        body's initial configuration, with their depths; a depth below 1e-9 h (the round-off of
        interpolating a point that touches) is let through."""
        q = self.body.initial_coordinates()
        pen = self.law.penetration((q - self.body.q_ref)[self.coordinates])
        bad = np.flatnonzero(pen > START_TOLERANCE * float(np.mean(self.body.mesh.thickness)))
        if len(bad):
            labels = self.law.points.labels()
            order = bad[np.argsort(-pen[bad])]
            listed = ", ".join(f"{labels[i]} {pen[i]:.3g} m" for i in order[:8])
            more = f" and {len(bad) - 8} more" if len(bad) > 8 else ""
            raise ValueError(f"{self.name}: the plate penetrates an obstacle at the start: {listed}{more} "
                             f"(move the plate or the obstacle; a point may touch, g = 0)")


# ------------------------------------------------------------------ helpers
def _name(body, name) -> str:
    if name is None:
        return f"contact{body.mbs.systemData.NumberOfObjects()}"
    if not isinstance(name, str) or not name:
        raise ValueError(f"contact: name must be a non-empty string, got {name!r}")
    return name


def _number(value, name, what, minimum: float, strict: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {what} must be a number, got {value!r}") from None
    if not np.isfinite(v) or v < minimum or (strict and v == minimum):
        need = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise ValueError(f"{name}: {what} must be finite and {need}, got {value!r}")
    return v


def _areas(body) -> np.ndarray:
    v = body.mesh.corner_vertices()
    normal = np.cross(v[:, 1] - v[:, 0], v[:, -1] - v[:, 0])
    return np.linalg.norm(normal, axis=1) * (0.5 if body.mesh.element.cell == "triangle" else 1.0)


def object_coordinates(body, W) -> tuple[list[int], np.ndarray]:
    """Exudyn nodes of the mesh nodes whose coordinates W (3P, n) touches and the mesh coordinates
    they carry (:func:`~.node_objects.node_coordinates`)."""
    return node_coordinates(body, nodes_of_coordinates(body.mesh, np.unique(W.tocoo().col)))

