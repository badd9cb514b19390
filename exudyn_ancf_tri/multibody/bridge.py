"""The Exudyn bridge: a plate mesh as one Exudyn body. The only module importing exudyn.

Each mesh node becomes a ``NodePoint`` (its position r, so that Exudyn's markers,
joints and sensors reach it) followed, for nodes with gradients, by a
``NodeGenericODE2`` holding r_x, r_y, r_z (9 coordinates) or the director slope
r_z (3). One ``ObjectGenericODE2`` per mesh carries the constant sparse mass
matrix, a force callback (elastic + gravity + optional damping, one vectorized
kernel call) and an analytic sparse jacobian callback honouring Exudyn's factors
(fODE2 on -df/dq, fODE2_t on the damping's -df/dq_t), so that GeneralizedAlpha,
SolveStatic and ComputeODE2Eigenvalues run without numerical differentiation.

Damping: ``add_plate(..., damping=RayleighDamping(alpha, beta))`` or
``KelvinVoigtDamping(eta)`` (:mod:`exudyn_ancf_tri.multibody.damping`). Initial conditions, one
call each: ``PlateBody.set_rigid_body_velocity``, ``set_initial_velocities`` (a field
or a vector), ``set_initial_coordinates``, and :func:`start_from_static` (a static
solution, prestress included, as the start of the dynamics).

Exudyn passes displacements from the reference to the callbacks; the body adds
its reference coordinates. Nodes listed in ``pinned`` get a ``NodePointGround``
instead of a ``NodePoint``: their positions leave the model (the paper's
elimination of the fixed coordinates at preprocessing), which is exact and is
the route that Exudyn's explicit solvers handle correctly.

Example::

    import exudyn as exu
    from exudyn_ancf_tri import plate, SaintVenantKirchhoff
    from exudyn_ancf_tri.multibody.bridge import add_plate, default_settings, solve_dynamic

    SC = exu.SystemContainer(); mbs = SC.AddSystem()
    mesh = plate("FNMC", 1.0, 1.0, 0.1, nm=2)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])           # spherical joints at A1, A2
    sB = body.add_position_sensor([1, 0, 0])
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(end_time=0.2, step=1e-3))
    tip = mbs.GetSensorStoredData(sB)                          # t, x, y, z per step
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.multibody import initial_conditions
from exudyn_ancf_tri.multibody.damping import KelvinVoigtDamping, RayleighDamping, damping_laws
from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.core.materials.voigt import to_voigt
from exudyn_ancf_tri.meshes.mesh import Mesh

EXPLICIT_SOLVERS = {getattr(exu.DynamicSolverType, name) for name in
                    ("ExplicitEuler", "ExplicitMidpoint", "RK33", "RK44", "RK67", "ODE23", "DOPRI5", "DVERK6")
                    if hasattr(exu.DynamicSolverType, name)}


@dataclass
class CallbackTimes:
    """Wall time [s] and counts of the force and jacobian callbacks, and the number of this
    body's user-sensor evaluations (for benchmarks and :func:`solve_dynamic`'s allocation check)."""
    force: float = 0.0
    jacobian: float = 0.0
    n_force: int = 0
    n_jacobian: int = 0
    n_sensor: int = 0


@dataclass
class PlateBody:
    """A mesh living in an Exudyn ``mbs``; returned by :func:`add_plate`.

    Attributes: ``object_number`` (the ObjectGenericODE2), ``point_nodes`` (N,
    Exudyn node of each mesh node's position; a NodePointGround where pinned),
    ``gradient_nodes`` (N, NodeGenericODE2 or None), ``kernels``
    (:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels`), ``active`` (indices of the
    mesh coordinates Exudyn integrates), ``q_ref`` (n,) reference coordinates,
    ``damping`` (the damping laws given to :func:`add_plate`), ``damping_matrix`` (the
    Rayleigh matrix alpha M + beta K(q0) on the active coordinates, csr, or None),
    ``viscosity`` (the Kelvin-Voigt eta [s], 0 without).
    """
    mbs: exu.MainSystem
    mesh: Mesh
    kernels: MeshKernels
    gravity_force: np.ndarray
    mass_matrix: object          # scipy csr (n, n), all mesh coordinates
    q_ref: np.ndarray
    active: np.ndarray
    object_number: int = -1
    point_nodes: list = field(default_factory=list)
    gradient_nodes: list = field(default_factory=list)
    times: CallbackTimes = field(default_factory=CallbackTimes)
    _local_point_index: dict = field(default_factory=dict)
    _ltg: np.ndarray | None = None
    tie_constraints: list = field(default_factory=list)  # CoordinateConstraints of mesh.ties
    _fixed: set = field(default_factory=set)           # mesh coordinates fixed to ground
    _tied: dict = field(default_factory=dict)          # tied mesh coordinate -> its partner
    damping: tuple = ()                                # damping laws (RayleighDamping, KelvinVoigtDamping)
    damping_matrix: object = None                      # Rayleigh alpha M + beta K(q0), csr on the active coordinates
    viscosity: float = 0.0                             # Kelvin-Voigt eta [s]
    _buffers: dict = field(default_factory=dict)       # force-callback work arrays, made on first call
    _scalar_mass: object = None                        # Ms (slots, slots), M = Ms x I3, for the energy sensor

    # ------------------------------------------------------------ state
    @property
    def all_active(self) -> bool:
        return len(self.active) == self.mesh.n_coordinates

    def full_coordinates(self, displacement) -> np.ndarray:
        """Absolute mesh coordinates (n,) from Exudyn's displacement vector of the active ones."""
        q = self.q_ref.copy()
        q[self.active] += np.asarray(displacement, float)
        return q

    def full_displacement(self, displacement) -> np.ndarray:
        """Mesh displacement u = q - q0 (n,) from Exudyn's displacement vector of the active
        coordinates (zero on pinned ones); the kernels take it without forming q, which
        keeps a stiff body's small strains exact to their own precision."""
        if self.all_active:
            return np.asarray(displacement, float)
        u = np.zeros(self.mesh.n_coordinates)
        u[self.active] = np.asarray(displacement, float)
        return u

    def full_velocity(self, velocity) -> np.ndarray:
        """Mesh coordinate velocities (n,) from Exudyn's velocities of the active coordinates."""
        return self.full_displacement(velocity)

    def coordinates(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Current absolute mesh coordinates q (n,) read from the ``mbs`` [m, -]."""
        return self.full_coordinates(self._ode2(self.mbs.systemData.GetODE2Coordinates(configuration)))

    def velocities(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """Mesh coordinate velocities (n,), zero on pinned coordinates."""
        v = np.zeros(self.mesh.n_coordinates)
        v[self.active] = self._ode2(self.mbs.systemData.GetODE2Coordinates_t(configuration))
        return v

    def _ode2(self, values) -> np.ndarray:
        return np.asarray(values)[self.ode2_indices()]

    def ode2_indices(self) -> np.ndarray:
        """Exudyn's global ODE2 indices of the active mesh coordinates (after Assemble)."""
        if self._ltg is None:
            self._ltg = np.asarray(self.mbs.systemData.GetObjectLTGODE2(self.object_number), int)
        return self._ltg

    def energies(self, configuration=exu.ConfigurationType.Current) -> np.ndarray:
        """[kinetic, gravity potential (zero at the reference), strain] [J]."""
        u = self.full_displacement(self._ode2(self.mbs.systemData.GetODE2Coordinates(configuration)))
        V = self.velocities(configuration).reshape(-1, 3)            # nodal 3-vectors
        if self._scalar_mass is None:                                # M = Ms x I3: 1/3 of the work
            self._scalar_mass = sp.csr_matrix(self.mass_matrix[0::3, 0::3])
        kinetic = 0.5 * np.vdot(V, self._scalar_mass @ V)
        # from Exudyn's displacements directly (q - q0 would round a stiff body's small strains)
        return np.array([kinetic, -self.gravity_force @ u, self.kernels.strain_energy(u=u)])

    def mass_properties(self) -> dict:
        """Mass [kg], centre of mass [m] and inertia about it [kg m^2] of the reference."""
        return self.kernels.mass_properties()

    def momentum(self, configuration=exu.ConfigurationType.Current) -> tuple[np.ndarray, np.ndarray]:
        """Linear momentum (3,) [kg m/s] and angular momentum about the origin (3,) [kg m^2/s]."""
        return self.kernels.momentum(self.coordinates(configuration), self.velocities(configuration))

    # ------------------------------------------------------------ initial conditions
    # (the work is in initial_conditions.py; these are the one-call entry points)
    def initial_coordinates(self) -> np.ndarray:
        """Absolute mesh coordinates (n,) the next SolveDynamic starts from."""
        return initial_conditions.initial_coordinates(self)

    def set_initial_coordinates(self, q) -> None:
        """Start from the absolute mesh coordinates ``q`` (n,): see
        :func:`~exudyn_ancf_tri.multibody.initial_conditions.set_initial_coordinates`."""
        initial_conditions.set_initial_coordinates(self, q)

    def set_rigid_body_velocity(self, v0=(0.0, 0.0, 0.0), omega0=(0.0, 0.0, 0.0), about=(0.0, 0.0, 0.0)) -> np.ndarray:
        """Initial velocities of a rigid-body motion, r_t = v0 + omega0 x (r - about), g_t = omega0 x g:
        see :func:`~exudyn_ancf_tri.multibody.initial_conditions.set_rigid_body_velocity`."""
        return initial_conditions.set_rigid_body_velocity(self, v0, omega0, about)

    def set_initial_velocities(self, velocities, gradient=None) -> np.ndarray:
        """Initial velocities from a full vector (n,) or a velocity field v(x): see
        :func:`~exudyn_ancf_tri.multibody.initial_conditions.set_initial_velocities`."""
        return initial_conditions.set_initial_velocities(self, velocities, gradient)

    # ------------------------------------------------------------ markers
    def node_at(self, point) -> int:
        return self.mesh.node_at(point)

    def marker(self, point) -> int:
        """Position marker at ``point`` (3,) of the straight mesh.

        At a mesh node: ``MarkerNodePosition`` on its NodePoint (exact). Elsewhere: a
        ``MarkerSuperElementPosition`` weighting the enclosing element's corner
        NodePoints with the point's linear (barycentric or bilinear) coordinates:
        exact for a flat reference and its rigid motions, an approximation of the
        cubic field under deformation (and of a curved reference); put a node at a
        point that needs an exact joint.
        """
        node, corners, w = self._marker_weights(point)
        if node is not None:
            return self.mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=self.point_nodes[node]))
        import warnings
        warnings.warn(f"point {np.round(_as_point(point, 'point'), 9).tolist()} is not a mesh node: its marker weights "
                      f"the corner nodes {corners.tolist()} linearly (exact in rigid motion, approximate under "
                      "deformation); put a node there for an exact joint or load", stacklevel=3)
        local = [self._local_point_index[k] for k in corners]
        return self.mbs.AddMarker(ei.MarkerSuperElementPosition(
            bodyNumber=self.object_number, meshNodeNumbers=local, weightingFactors=list(w)))

    def _marker_weights(self, point):
        """(node, None, None) at a node, else (None, corner nodes, linear weights)."""
        point = _as_point(point, "point")
        try:
            return self.mesh.node_at(point), None, None
        except ValueError:
            pass
        e, p = self.kernels.locate(point)[0]
        corners = self.mesh.connectivity[e, :self.mesh.element.n_corners()]
        if self.mesh.element.cell == "triangle":
            w = p[:3]
        else:
            u, v = p[0], p[1]
            w = np.array([(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v])
        if any(self.pinned_node(k) for k in corners):
            raise ValueError(f"point {list(point)} lies next to a pinned node; Exudyn's weighted "
                             "markers cannot use ground nodes")
        return None, corners, w

    def marker_reference_position(self, point) -> np.ndarray:
        """Reference position [m] of the marker :meth:`marker` makes for ``point``."""
        node, corners, w = self._marker_weights(point)
        X = self.mesh.positions(self.mesh.q0)
        return X[node] if node is not None else w @ X[corners]

    def pinned_node(self, node: int) -> bool:
        return not np.isin(3 * self.mesh.offsets[node], self.active)

    # ------------------------------------------------------------ joints
    def add_spherical_joint(self, point, body=None, local_position=None) -> int:
        """Spherical joint between the plate at ``point`` (straight mesh coordinates) and
        ground (``body=None`` or an ObjectGround), a rigid ``body`` at ``local_position``
        (default: the marker's reference position in the body frame at the body's initial
        position and rotation, so that the joint starts closed), or another PlateBody at its
        straight-mesh point ``local_position`` (default: the same point). Returns the joint's
        ObjectIndex. (A clamp or hinge line: :mod:`exudyn_ancf_tri.multibody.connections`.)"""
        point = _as_point(point, "spherical joint point")
        if not (body is None or isinstance(body, PlateBody) or _is_index(body)):
            raise ValueError(f"add_spherical_joint: body must be None (ground), an object index (ground or a rigid "
                             f"body) or a PlateBody, got {type(body).__name__} {str(body)[:80]}")
        from exudyn_ancf_tri.multibody.connections import _check_free, _record
        claim = self._marker_weights(point)[0]
        if claim is not None and self.pinned_node(claim):
            claim = None                                 # a pinned node joined to a body: nothing to claim
        label = f"spherical joint at {np.round(point, 9).tolist()}"
        if claim is not None:                            # a clamp, hinge or joint there already: redundant
            _check_free(self, [claim], label)
        m_plate = self.marker(point)
        at = self.marker_reference_position(point)
        if body is None:
            g = self.mbs.AddObject(ei.ObjectGround(referencePosition=list(at)))
            m_other = self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=g))
        elif isinstance(body, PlateBody):
            other = np.asarray(at if local_position is None else local_position, float)
            if local_position is None and np.linalg.norm(body.marker_reference_position(other) - at) > 1e-9:
                raise ValueError(f"point {np.round(at, 9).tolist()} of the other plate is not where this plate's is; "
                                 "give local_position (a straight-mesh point of the other plate)")
            m_other = body.marker(other)
        else:
            obj = self.mbs.GetObject(body)
            if str(obj["objectType"]) == "Ground":
                local = at - np.asarray(obj["referencePosition"], float)
            elif "nodeNumber" not in obj:
                raise ValueError(f"object {int(body)} ({obj['objectType']}) is neither ground, a rigid body "
                                 "nor a PlateBody")
            elif local_position is None:
                from exudyn_ancf_tri.core.rotations import rotation
                node = obj["nodeNumber"]
                c = (np.asarray(self.mbs.GetNodeParameter(node, "referenceCoordinates"), float)
                     + np.asarray(self.mbs.GetNodeParameter(node, "initialCoordinates"), float))
                kind = str(self.mbs.GetNode(node)["nodeType"])
                R0 = rotation(kind, c[3:]) if len(c) > 3 else np.eye(3)
                local = R0.T @ (at - c[:3])
            else:
                local = np.asarray(local_position, float)
            m_other = self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=body, localPosition=list(local)))
        if claim is not None:
            _record(self, [claim], label)
        return self.mbs.AddObject(ei.ObjectJointSpherical(markerNumbers=[m_other, m_plate]))

    def fix_coordinates(self, coordinates) -> list[int]:
        """Fix mesh coordinates (global indices, e.g. from ``mesh.coordinate_index``) at their
        reference values with CoordinateConstraints to a ground node. Returns the constraints.
        (For explicit solvers pin positions with ``add_plate(..., pinned=...)`` instead.)
        An index outside 0..n-1 (negative ones included) is a ValueError naming it."""
        coordinates = _coordinate_indices(coordinates, self.mesh.n_coordinates, "fix_coordinates")
        if not hasattr(self, "_ground_node"):
            self._ground_node = self.mbs.AddNode(ei.NodePointGround())
            self._ground_coordinate = self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=self._ground_node,
                                                                                 coordinate=0))
        out = []
        for c in np.atleast_1d(coordinates):
            c = int(c)
            if c in self._fixed or self._tied.get(c) in self._fixed:
                continue                           # already fixed, directly or through a tie: no redundancy
            m = self._coordinate_marker(c)
            if m is not None:                                 # None: a pinned (eliminated) position
                out.append(self.mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[self._ground_coordinate, m])))
                self._fixed.add(c)
        return out

    def _coordinate_marker(self, c: int) -> int | None:
        """MarkerNodeCoordinate of global mesh coordinate ``c``; None if it is pinned."""
        node = int(np.searchsorted(self.mesh.offsets, c // 3, side="right") - 1)
        local = int(c - 3 * self.mesh.offsets[node])
        if self.pinned_node(node) and local < 3:
            return None
        exu_node, k = (self.point_nodes[node], local) if local < 3 else (self.gradient_nodes[node], local - 3)
        return self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=exu_node, coordinate=k))

    def tie_nodes(self, pairs) -> list[int]:
        """Make each pair of nodes (a, b) one material point: all their coordinates equal,
        by CoordinateConstraints (the seam of a closed surface, ``mesh.ties``; add_plate
        ties those itself). Both nodes must carry the same reference coordinates. Fixing a
        tied coordinate later fixes its partner too (no redundant constraint is added)."""
        out = []
        for a, b in np.atleast_2d(np.asarray(pairs, int)).reshape(-1, 2):
            sa, sb = self.mesh.node_coordinates(a), self.mesh.node_coordinates(b)
            if self.mesh.node_kinds[a] != self.mesh.node_kinds[b] or not np.allclose(
                    self.mesh.q0[sa], self.mesh.q0[sb], rtol=0, atol=1e-9 * max(1.0, np.abs(self.mesh.q0[sa]).max())):
                raise ValueError(f"nodes {a} and {b} cannot be tied: different kinds or reference coordinates")
            if self.pinned_node(a) != self.pinned_node(b):
                raise ValueError(f"tied nodes {a} and {b}: pin both or neither")
            for ca, cb in zip(range(sa.start, sa.stop), range(sb.start, sb.stop)):
                if ca in self._fixed and cb in self._fixed:
                    continue                       # both fixed already: a tie would be redundant
                ma, mb = self._coordinate_marker(ca), self._coordinate_marker(cb)
                if ma is not None:
                    out.append(self.mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[ma, mb])))
                    self._tied[ca], self._tied[cb] = cb, ca
        return out

    def add_revolute_support(self, a1, a2, body=None) -> list[int]:
        """The paper's revolute-type support (Sec. 9.1): spherical joints at A1 and A2,
        to ground or to a rigid ``body``. Returns the two joints. A1 == A2 is a ValueError."""
        p1, p2 = _as_point(a1, "revolute support A1"), _as_point(a2, "revolute support A2")
        if np.linalg.norm(p1 - p2) <= 1e-9 * max(1.0, np.ptp(self.mesh.straight, axis=0).max()):
            raise ValueError(f"revolute support: A1 and A2 are the same point {p1.tolist()}; the hinge axis "
                             "runs from A1 to A2, give two distinct points")
        return [self.add_spherical_joint(p1, body), self.add_spherical_joint(p2, body)]

    # ------------------------------------------------------------ sensors
    def _locate_points(self, point, chi, average, element=None):
        point = _as_point(point, "sensor point")
        hits = self.kernels.locate(point, chi=chi)
        if element is not None:
            hits = [h for h in hits if h[0] == element]
            if not hits:
                raise ValueError(f"element {element} does not contain point {list(point)}")
        if not average:
            hits = hits[:1]
        return np.array([h[0] for h in hits]), np.array([h[1] for h in hits])

    def add_position_sensor(self, point, chi: float = 0.0) -> int:
        """Sensor of the current position of a material point [m], stored every output step.
        A node on the mid-surface uses Exudyn's SensorNode; other points evaluate the
        element's field exactly."""
        point = _as_point(point, "sensor point")
        if chi == 0.0:
            try:
                node = self.mesh.node_at(point)
                return self.mbs.AddSensor(ei.SensorNode(nodeNumber=self.point_nodes[node], storeInternal=True,
                                                        outputVariableType=exu.OutputVariableType.Position))
            except ValueError:
                pass
        mp = self.kernels.material_points(*self._locate_points(point, chi, average=False))

        def position(mbs, t, sensorNumbers, factors, configuration):
            return list(self.kernels.position_at(self.coordinates(configuration), mp)[0])
        return self._user_sensor(position)

    def add_strain_sensor(self, point, chi: float = 0.0, quantity: str = "strain", average: bool = True,
                          element: int | None = None) -> int:
        """Sensor of a shell result at the mid-surface point ``point`` (3,) of the straight mesh,
        in the local shell frame of the reference (x, y, z for a plate in the xy plane):

        - ``"strain"``: Green-Lagrange strain, ``"stress"``: 2nd Piola-Kirchhoff stress [Pa],
          both as [xx, yy, zz, yz, xz, xy] tensor components, at thickness coordinate ``chi``;
        - ``"von_mises"``: [von Mises stress] [Pa] at ``chi``;
        - ``"resultants"``: [N_xx, N_yy, N_xy, M_xx, M_yy, M_xy, Q_x, Q_y] per unit length
          (N/m, N m/m, N/m), integrated through the thickness (3-point Gauss in chi; ``chi``
          is ignored).

        ``chi`` in [-1, 1]: +1 is the top surface (the side the reference normal points to,
        +z for a counter-clockwise mesh in the xy plane), 0 the mid-surface, -1 the bottom;
        the point lies chi h / 2 from the mid-surface (:mod:`~exudyn_ancf_tri.results.through_thickness`).
        ``average``: mean over all elements containing the point (the same for ANCF elements,
        which are continuous there; TNL/SNQ are not); ``element``: evaluate in that element only."""
        quantities = ("strain", "stress", "von_mises", "resultants")
        if quantity not in quantities:
            raise ValueError(f"quantity must be one of {quantities}, got {quantity!r}")
        if not -1.0 <= float(chi) <= 1.0:
            raise ValueError(f"chi must lie in [-1, 1] (+1 top, -1 bottom surface), got {chi!r}")
        if quantity == "resultants":
            from exudyn_ancf_tri.results.through_thickness import (point_resultant_points,
                                                                   resultants_from_stress)
            el, pts = self._locate_points(point, 0.0, average, element)
            el_g, pts_g, gp, gw = point_resultant_points(el, pts)
            mp = self.kernels.material_points(el_g, pts_g)
            h = self.mesh.thickness[el]

            def sensor(mbs, t, sensorNumbers, factors, configuration):
                S = self.kernels.stress_at(self.coordinates(configuration), mp).reshape(len(el), len(gp), 3, 3)
                return list(resultants_from_stress(S, gp, gw, h).mean(axis=0))
            return self._user_sensor(sensor)
        mp = self.kernels.material_points(*self._locate_points(point, chi, average, element))
        if quantity == "von_mises":
            from exudyn_ancf_tri.results.through_thickness import von_mises

            def sensor(mbs, t, sensorNumbers, factors, configuration):
                return [float(von_mises(self.kernels.stress_at(self.coordinates(configuration), mp)).mean())]
            return self._user_sensor(sensor)
        fn = self.kernels.strain_at if quantity == "strain" else self.kernels.stress_at

        def sensor(mbs, t, sensorNumbers, factors, configuration):
            return list(to_voigt(fn(self.coordinates(configuration), mp)).mean(axis=0))
        return self._user_sensor(sensor)

    def elements_at(self, point) -> list[int]:
        """Elements of the straight mesh that contain ``point``."""
        return [h[0] for h in self.kernels.locate(point)]

    def show_field(self, field: str = "von_mises_top", component: int = 0, limits=None, cmap: str = "viridis") -> None:
        """Colour Exudyn's own drawing of this plate (renderer and ``SolutionViewer``) by a nodal
        shell field of :func:`~exudyn_ancf_tri.meshes.reading.nodal_fields` (``component`` of a
        multi-component one, Voigt 0..5 for strain/stress), at the drawn (Visualization) state:
        a ``graphicsDataUserFunction`` draws the corner-node triangles (those at pinned nodes
        too) with per-node colours of matplotlib's ``cmap`` over ``limits`` (lo, hi) (default:
        each frame's range, written beside the plate) and replaces the plain ``triangleMesh``."""
        import matplotlib
        import exudyn.graphics as graphics
        from exudyn_ancf_tri.results.vtu import nodal_fields
        values = nodal_fields(self.kernels, self.mesh.q0)
        if field not in values:
            raise ValueError(f"field must be one of {sorted(values)}, got {field!r}")
        if not 0 <= component < values[field].shape[1]:
            raise ValueError(f"component of {field!r} must lie in 0..{values[field].shape[1] - 1}, got {component!r}")
        colormap = matplotlib.colormaps[cmap]
        nc = self.mesh.n_corner_nodes
        c = self.mesh.connectivity[:, :self.mesh.element.n_corners()]
        tris = c if c.shape[1] == 3 else np.r_[c[:, [0, 1, 2]], c[:, [0, 2, 3]]]
        edges = np.unique(np.sort(np.stack([tris, np.roll(tris, -1, axis=1)], axis=2).reshape(-1, 2), axis=1), axis=0)
        vis = exu.ConfigurationType.Visualization

        def draw(mbs, itemNumber):
            q = self.coordinates(vis)
            x = self.mesh.positions(q)[:nc]
            v = nodal_fields(self.kernels, q)[field][:, component]
            lo, hi = limits if limits is not None else (float(v.min()), float(v.max()))
            colors = colormap(np.clip((v - lo) / (hi - lo if hi > lo else 1.0), 0.0, 1.0))
            corner = x[np.argmin(x[:, 0] + x[:, 1])] + [0.0, 0.0, 0.15 * np.ptp(x, axis=0).max()]
            label = graphics.Text(point=list(corner), color=[0, 0, 0, 1],
                                  text=f"{field}[{component}]: {lo:.3g} .. {hi:.3g}")
            return [{"type": "TriangleList", "points": x, "colors": colors, "triangles": tris,
                     "edges": edges, "edgeColor": np.array([0.15, 0.15, 0.15, 1.0])}, label]
        self.field_drawing = draw                      # (mbs, itemNumber) -> graphics data list
        self.mbs.SetObjectParameter(self.object_number, "VgraphicsDataUserFunction", draw)
        self.mbs.SetObjectParameter(self.object_number, "VtriangleMesh", [])

    def add_energy_sensor(self) -> int:
        """Sensor of [kinetic, gravity potential, strain] energy [J] of this body."""
        return self._user_sensor(lambda mbs, t, s, f, configuration: list(self.energies(configuration)))

    def add_vtu_output(self, folder, name: str = "plate", period: float = 0.0) -> int:
        """Write the deformed mesh with strain and stress fields as a VTU series for ParaView
        (``folder/name.pvd``), at the sensor output steps at least ``period`` [s] apart
        (0: every output step). Returns the sensor (its value: frames written so far)."""
        from exudyn_ancf_tri.results.vtu import VTUSeries
        series = VTUSeries(folder, name)

        def frame(mbs, t, sensorNumbers, factors, configuration):
            if not series.frames or t >= series.frames[-1][0] + period - 1e-9 and t > series.frames[-1][0]:
                series.write(t, self.mesh, self.coordinates(configuration), self.kernels)
            return [float(len(series.frames))]
        self.vtu_series = series
        return self._user_sensor(frame)

    def _user_sensor(self, fn) -> int:
        times = self.times

        def counted(mbs, t, sensorNumbers, factors, configuration):
            times.n_sensor += 1                      # for solve_dynamic's allocation check
            return fn(mbs, t, sensorNumbers, factors, configuration)
        return self.mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=counted,
                                                        storeInternal=True, writeToFile=False))

    # ------------------------------------------------------------ callbacks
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
        b = self._buffers or self._make_buffers()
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
                v = np.asarray(q_t, float)
                if self.viscosity and v.any():
                    f = self.kernels.viscoelastic_force(u=u.copy(), v=self.full_velocity(v), eta=self.viscosity)
                else:
                    f = self.kernels.elastic_force(u=u.copy())
            elif b["out"]:
                f = self.kernels.elastic_force(u=u, out=b["f"])
            else:                                             # a kernel class without out=
                f = self.kernels.elastic_force(u=u.copy())
        except ElementInversionError as e:
            raise ElementInversionError(f"at t = {t:.6g} s: {e}", e.element, e.point, e.det) from None
        f += self.gravity_force
        if self.damping_matrix is not None:                 # Rayleigh: f_d = -D q_t (active coordinates)
            if self.all_active:
                f -= self.damping_matrix @ v
            else:
                f[self.active] -= self.damping_matrix @ v
        if not np.isfinite(f.sum()):                          # NaN/inf anywhere makes the sum so
            bad = np.flatnonzero(~np.isfinite(f))
            where = f"at mesh coordinate {int(bad[0])}" if bad.size else "(its sum overflows)"
            raise FloatingPointError(f"at t = {t:.6g} s: non-finite generalized force {where}")
        if not self.all_active:
            f = np.take(f, self.active, out=b["fa"], mode="clip")     # "raise" would buffer a copy
        self.times.force += time.perf_counter() - t0
        self.times.n_force += 1
        return f

    def _make_buffers(self) -> dict:
        """Work arrays of the force callback, sized once (mesh coordinates n, active ones)."""
        import inspect
        n = self.mesh.n_coordinates
        self._buffers.update(u=np.zeros(n), f=np.zeros(n), qa=np.zeros(len(self.active)),
                             fa=np.zeros(len(self.active)),
                             out="out" in inspect.signature(self.kernels.elastic_force).parameters)
        return self._buffers

    def _jacobian(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        """fODE2 (-df/dq) + fODE2_t (-df/dq_t) (Exudyn's convention, see EXUDYN_NOTES.md)."""
        t0 = time.perf_counter()
        D = None                                              # -df/dq_t of the Kelvin-Voigt stress
        v = np.asarray(q_t, float) if self.viscosity else None
        if self.viscosity and (v.any() or fODE2_t):
            _, K, D = self.kernels.viscoelastic_force_and_tangents(u=self.full_displacement(q),
                                                                   v=self.full_velocity(v), eta=self.viscosity)
        else:
            K = self.kernels.tangent_stiffness(u=self.full_displacement(q))
        if not self.all_active:
            K = K[self.active][:, self.active]
            D = None if D is None else D[self.active][:, self.active]
        J = K * fODE2
        if fODE2_t:
            if D is not None:
                J = J + D * fODE2_t
            if self.damping_matrix is not None:
                J = J + self.damping_matrix * fODE2_t
        self.times.jacobian += time.perf_counter() - t0
        self.times.n_jacobian += 1
        return J


def _is_index(item) -> bool:
    """An Exudyn ObjectIndex or an integer (not a bool, not a float)."""
    return (type(item).__name__ == "ObjectIndex" or isinstance(item, (int, np.integer))) and not isinstance(item, bool)


def _as_point(point, name: str) -> np.ndarray:
    """A finite point (3,) [m] of the straight mesh, or a ValueError naming ``name`` and the value."""
    try:
        p = np.asarray(point, float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a point [x, y, z], got {point!r}") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        hint = " (a 2-D [x, y]: add z, e.g. [x, y, 0.0])" if p.shape == (2,) else ""
        raise ValueError(f"{name} must be a finite point [x, y, z] of shape (3,), got {np.asarray(point).tolist()}{hint}")
    return p


def _coordinate_indices(coordinates, n: int, name: str) -> np.ndarray:
    """Mesh coordinate indices (K,) checked to be integers in 0..n-1 (no negative wrap-around)."""
    c = np.atleast_1d(np.asarray(coordinates))
    if c.size and (c.dtype.kind not in "iu" and not (c.dtype.kind == "f" and np.all(np.mod(c, 1) == 0))):
        raise ValueError(f"{name}: coordinates must be integer mesh coordinate indices, got {c.ravel()[:10].tolist()}")
    c = c.astype(np.int64).ravel()
    bad = c[(c < 0) | (c >= n)]
    if bad.size:
        raise ValueError(f"{name}: coordinate index {bad[:10].tolist()} out of range: the mesh has "
                         f"coordinates 0..{n - 1} (negative indices are not accepted)")
    return c


def add_plate(mbs, mesh: Mesh, material, *, gravity=(0.0, 0.0, 0.0), pinned=(), rule=None,
              shear_rule=None, damping=None, color=(0.2, 0.5, 0.9, 1.0), show_nodes: bool = False,
              strain: str | None = None, locking_warning: bool = True) -> PlateBody:
    """Add ``mesh`` to ``mbs`` as Exudyn nodes and one ObjectGenericODE2.

    mesh:     :class:`~exudyn_ancf_tri.meshes.mesh.Mesh` (any element type)
    material: e.g. :class:`~exudyn_ancf_tri.core.materials.svk.SaintVenantKirchhoff`
    gravity:  uniform acceleration (3,) [m/s^2], applied as a consistent body force
    pinned:   points (3,) whose node positions are fixed to ground by elimination
              (exact; needed for explicit solvers, optional otherwise)
    rule:     quadrature rule, default the element's
    shear_rule: optional reduced rule for the transverse shear energy (see
              :class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels`; for TNL against shear locking)
    damping:  None, :class:`~exudyn_ancf_tri.multibody.damping.RayleighDamping` ``(alpha, beta)``
              (D = alpha M + beta K(q0), computed once), :class:`~exudyn_ancf_tri.multibody.damping.KelvinVoigtDamping`
              ``(eta)`` (viscous stress eta C0 : Edot, frame indifferent) or a list of them;
              both act in the force callback with their velocity jacobian in the jacobian callback
    strain:   None (the element's own strains; an assumed-strain variant such as "FNMC-AS" brings
              its remedy) or a remedy of :data:`exudyn_ancf_tri.kernels.assumed_strain.REMEDIES`, e.g.
              "ansz-ams1" (E_zz tied at the corners, P1 membrane + shear strain: against locking on
              curved shells, validation/obstacle_course.py) or "ansz-ams1-st" / "ansz-ams1-st5" (the
              same, stabilized P0 membrane + shear: softer on coarse curved meshes; FNMC / TN1Q take
              st, SNQ st5, like the "-ST" variants); numpy kernels, no ``shear_rule``
    locking_warning: warn (once, here) when the element locks at this thickness / element size
              (TN1, TN2, TNL; factor from validation/locking.py) or the plain SaintVenantKirchhoff
              law with nu > 0 stiffens bending (Poisson thickness locking), or a curved triangle mesh
              is too coarse for its curvature and thickness (sagitta / thickness against the shell
              obstacle course's measurements, input_checks.curved_locking_warning), naming the
              alternative; False: the element and law as they are (e.g. the paper's), without the warning
    The mesh's ``ties`` (seam of a closed surface) become coordinate constraints.
    Returns a :class:`PlateBody` with the node and object numbers.
    """
    laws = damping_laws(damping)                 # TypeError / ValueError before anything is added
    g = np.asarray(gravity, float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be a finite vector [gx, gy, gz] of shape (3,), got {np.asarray(gravity).tolist()}")
    if strain is None:
        kernels = MeshKernels(mesh, material, rule, shear_rule)
    else:
        from exudyn_ancf_tri.kernels.assumed_strain import AssumedStrainKernels
        kernels = AssumedStrainKernels(mesh, material, rule, shear_rule, remedy=strain)
    if locking_warning:
        from exudyn_ancf_tri.kernels.diagnostics import LockingWarning, locking_warning as _locking_message
        message = _locking_message(mesh, material, shear_rule, element_remedy=strain is not None, kernels=kernels)
        if message:
            import warnings
            warnings.warn(message, LockingWarning, stacklevel=2)
    n = mesh.n_coordinates
    pinned_nodes = sorted({mesh.node_at(p) for p in pinned})
    fixed = np.zeros(n, bool)
    for k in pinned_nodes:
        fixed[3 * mesh.offsets[k]: 3 * mesh.offsets[k] + 3] = True
    active = np.flatnonzero(~fixed)
    M = kernels.mass_matrix()
    body = PlateBody(mbs, mesh, kernels, kernels.body_force(gravity), M, mesh.q0.copy(), active)
    node_numbers, local = [], {}
    for k, kind in enumerate(mesh.node_kinds):
        sl = mesh.node_coordinates(k)
        ref = mesh.q0[sl]
        if k in pinned_nodes:
            nP = mbs.AddNode(ei.NodePointGround(referenceCoordinates=list(ref[:3])))
        else:
            local[k] = len(node_numbers)
            nP = mbs.AddNode(ei.NodePoint(referenceCoordinates=list(ref[:3])))
        node_numbers.append(nP)
        body.point_nodes.append(nP)
        if len(NODE_VECTORS[kind]) > 1:
            nG = mbs.AddNode(ei.NodeGenericODE2(numberOfODE2Coordinates=len(ref) - 3,
                                                referenceCoordinates=list(ref[3:]),
                                                initialCoordinates=[0.0] * (len(ref) - 3),
                                                initialCoordinates_t=[0.0] * (len(ref) - 3)))
            node_numbers.append(nG)
            body.gradient_nodes.append(nG)
        else:
            body.gradient_nodes.append(None)
    # local index (into nodeNumbers) of every NodePoint, for markers and the drawing
    body._local_point_index = {k: node_numbers.index(body.point_nodes[k]) for k in range(mesh.n_nodes)}
    body.damping = laws
    body.viscosity = float(sum(law.eta for law in laws if isinstance(law, KelvinVoigtDamping)))
    rayleigh = [law for law in laws if isinstance(law, RayleighDamping)]
    if rayleigh:
        alpha, beta = sum(law.alpha for law in rayleigh), sum(law.beta for law in rayleigh)
        K0 = kernels.tangent_stiffness(u=np.zeros(n)) if beta else sp.csr_matrix(M.shape)   # K at the reference
        D = RayleighDamping(alpha, beta).matrix(M, K0)
        body.damping_matrix = sp.csr_matrix(D[active][:, active] if len(active) < n else D)
    if len(active) < n:
        M = M[active][:, active]
    body.object_number = mbs.AddObject(ei.ObjectGenericODE2(
        nodeNumbers=node_numbers,
        massMatrix=exu.MatrixContainer(sp.csr_matrix(M)),
        forceUserFunction=body._force_for_exudyn,
        jacobianUserFunction=body._jacobian,
        visualization=ei.VObjectGenericODE2(triangleMesh=_drawing_triangles(body, pinned_nodes),
                                            color=list(color), showNodes=show_nodes)))
    body.tie_constraints = body.tie_nodes(mesh.ties)
    mbs.sys.setdefault(_BODIES_KEY, []).append(body)      # for solve_dynamic's allocation check
    return body


def _drawing_triangles(body: PlateBody, pinned_nodes) -> list[list[int]]:
    """Triangles over NodePoints (local indices) for Exudyn's renderer; quads split in two.
    Triangles touching a pinned (ground) node are left out of the drawing."""
    c = body.mesh.connectivity[:, :body.mesh.element.n_corners()]
    tris = c if c.shape[1] == 3 else np.r_[c[:, [0, 1, 2]], c[:, [0, 2, 3]]]
    keep = ~np.isin(tris, pinned_nodes).any(axis=1)
    return [[body._local_point_index[k] for k in t] for t in tris[keep]]


# ---------------------------------------------------------------- output of a whole model
def plate_bodies(mbs) -> list:
    """The :class:`PlateBody` objects :func:`add_plate` added to ``mbs``, in order."""
    return list(mbs.sys.get(_BODIES_KEY, []))


def rigid_bodies(mbs) -> list[int]:
    """Object numbers of the rigid bodies and mass points of ``mbs``."""
    return [i for i in range(mbs.systemData.NumberOfObjects())
            if any(w in str(mbs.GetObject(i)["objectType"]) for w in ("RigidBody", "MassPoint"))]


def rigid_body_shape(mbs, obj: int, frame_size: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shape of rigid body ``obj`` in its body frame: points (N, 3) [m], triangles (T, 3), lines (S, 2).
    The triangles of its ``TriangleList`` graphics (e.g. ``graphics.Brick``) where it has some, else
    its frame: three axis lines of length ``frame_size`` [m] from the reference point."""
    data = mbs.GetObject(obj, addGraphicsData=True).get("VgraphicsData", [])
    pts, tris = [], []
    for g in data if isinstance(data, list) else []:
        if isinstance(g, dict) and g.get("type") == "TriangleList":
            tris.append(np.asarray(g["triangles"], np.int64).reshape(-1, 3) + sum(len(x) for x in pts))
            pts.append(np.asarray(g["points"], float).reshape(-1, 3))
    if pts:
        return np.vstack(pts), np.vstack(tris), np.zeros((0, 2), np.int64)
    return np.r_[np.zeros((1, 3)), frame_size * np.eye(3)], np.zeros((0, 3), np.int64), np.array([[0, 1], [0, 2], [0, 3]])


def add_vtu_output(mbs, folder, name: str = "model", period: float = 0.0, bodies=None, rigid=None,
                   frame_size: float | None = None) -> int:
    """One ParaView series for the whole model: ``folder/name.pvd`` with, per output step, a VTU
    per plate body (deformed mesh with the shell results of :func:`~exudyn_ancf_tri.meshes.reading.write_vtu`)
    and per rigid body (its triangle graphics moved to its current pose, else its frame as three
    axis lines, point data ``axis`` 0 = origin, 1..3 = x, y, z), at the sensor output steps at least
    ``period`` [s] apart (0: every output step).

    bodies: PlateBodies (default: all of ``mbs``); rigid: rigid-body / mass-point object numbers
    (default: all; ``[]`` for none); frame_size: length of a frame's axes [m] (default a tenth of
    the largest plate). Call before ``mbs.Assemble()``. Returns the sensor (value: frames written).
    (One body alone: :meth:`PlateBody.add_vtu_output`.)"""
    from exudyn_ancf_tri.results.vtu import ModelSeries, write_shape_vtu, write_vtu
    bodies = plate_bodies(mbs) if bodies is None else list(bodies)
    rigid = rigid_bodies(mbs) if rigid is None else [int(r) for r in rigid]
    if frame_size is None:
        sizes = [np.ptp(b.mesh.positions(b.mesh.q0), axis=0).max() for b in bodies]
        frame_size = 0.1 * max(sizes, default=1.0)
    shapes = {r: rigid_body_shape(mbs, r, frame_size) for r in rigid}
    series = ModelSeries(folder, name)
    cur = exu.ConfigurationType.Current

    def plate_writer(body, configuration):
        return lambda path: write_vtu(path, body.mesh, body.coordinates(configuration), body.kernels)

    def rigid_writer(r, configuration):
        local, tris, lines = shapes[r]
        x = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.Position, [0.0, 0.0, 0.0], configuration))
        R = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.RotationMatrix, [0.0, 0.0, 0.0],
                                               configuration)).reshape(3, 3)
        data = {"axis": np.arange(len(local), dtype=float)[:, None]} if len(lines) else {}
        return lambda path: write_shape_vtu(path, x + local @ R.T, tris, lines, data)

    def frame(mbs_, t, sensorNumbers, factors, configuration=cur):
        if bodies:
            bodies[0].times.n_sensor += 1                # for solve_dynamic's allocation check
        if not series.times or t >= series.times[-1] + period - 1e-9 and t > series.times[-1]:
            parts = [(f"plate{k}", plate_writer(b, configuration)) for k, b in enumerate(bodies)]
            parts += [(f"rigid{r}", rigid_writer(r, configuration)) for r in rigid]
            series.write(t, parts)
        return [float(len(series.times))]
    mbs.sys.setdefault("exudyn_ancf_tri_series", []).append(series)
    return mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=frame,
                                               storeInternal=True, writeToFile=False))


def model_parts(mbs, configuration=exu.ConfigurationType.Current, bodies=None, rigid=None,
                field: str | None = "von_mises_top", component: int = 0, frame_size: float | None = None) -> list:
    """Picture parts (:mod:`~exudyn_ancf_tri.results.pictures`) of every plate body (coloured by the nodal
    ``field``, None: by displacement) and rigid body (its triangle graphics, else its frame) of
    ``mbs`` in ``configuration``; for :func:`~exudyn_ancf_tri.results.pictures.render_png` / ``animate``."""
    from exudyn_ancf_tri.results.pictures import mesh_part
    bodies = plate_bodies(mbs) if bodies is None else list(bodies)
    rigid = rigid_bodies(mbs) if rigid is None else [int(r) for r in rigid]
    if frame_size is None:
        frame_size = 0.1 * max((np.ptp(b.mesh.positions(b.mesh.q0), axis=0).max() for b in bodies), default=1.0)
    parts = [mesh_part(b.mesh, b.coordinates(configuration), b.kernels if field else None, field or "", component,
                       label=f"plate {k}") for k, b in enumerate(bodies)]
    for r in rigid:
        local, tris, lines = rigid_body_shape(mbs, r, frame_size)
        x = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.Position, [0.0, 0.0, 0.0], configuration))
        R = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.RotationMatrix, [0.0, 0.0, 0.0],
                                               configuration)).reshape(3, 3)
        pts = x + local @ R.T
        parts.append(dict(points=pts, ref=pts, triangles=tris, lines=lines, values=None, label=f"rigid body {r}"))
    return parts


def solution_frames(mbs, solution=None, every: int = 1, **kwargs) -> tuple[np.ndarray, list]:
    """Times (F,) [s] and picture parts of every ``every``-th row of Exudyn's solution file, as
    ``mbs.SolutionViewer`` replays it (each row set as the Visualization state; the mbs must be
    the model that wrote it). solution: a dict of ``exudyn.utilities.LoadSolutionFile``, a file
    name, or None for the file of the last solve (``mbs.sys['simulationSettings']``). kwargs: as
    :func:`model_parts`. For :func:`~exudyn_ancf_tri.results.pictures.animate`."""
    from exudyn.utilities import LoadSolutionFile, SetSolutionState
    if solution is None:
        sims = mbs.sys.get("simulationSettings")
        if sims is None or not sims.solution.file.write:
            raise ValueError("solution_frames: no solution file of a previous solve (solution file off?)")
        name = sims.solution.file.name
        solution = name if "." in Path(name).name else name + (".sol" if sims.solution.file.binary else ".txt")
    if isinstance(solution, (str, Path)):
        solution = LoadSolutionFile(str(solution), verbose=False)
    vis = exu.ConfigurationType.Visualization
    rows = range(0, int(solution["nRows"]), max(int(every), 1))
    frames = []
    for row in rows:
        SetSolutionState(mbs, solution, row, vis)
        frames.append(model_parts(mbs, vis, **kwargs))
    return np.asarray(solution["data"])[list(rows), 0], frames


def save_exudyn_image(SC, path, mbs=None, *, state=exu.ConfigurationType.Current, view=(30.0, -35.0),
                      size=(800, 600), show_connectors: bool = False, show_nodes: bool = False) -> Path:
    """Open Exudyn's renderer (it needs a display: a desktop or Xvfb), draw ``mbs`` (default the
    container's first system) in configuration ``state`` (copied into the Visualization state;
    None: draw the Visualization state as it is, e.g. after SetSolutionState), from elevation /
    azimuth ``view`` [deg] with z up, zoomed to fit, save it as PNG ``path`` and close the
    renderer. ``show_connectors``/``show_nodes``: Exudyn's constraint and node symbols (off: a
    clamp is 12 coordinate constraints per node, each drawn as a circle). Returns the file."""
    from exudyn.utilities import RotationMatrixX, RotationMatrixZ
    mbs = SC.GetSystem(0) if mbs is None else mbs
    if state is not None:
        mbs.systemData.SetSystemState(mbs.systemData.GetSystemState(state), configuration=exu.ConfigurationType.Visualization)
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise ValueError(f"save_exudyn_image writes PNG: path must end in .png, got {path.name!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    vs = SC.visualizationSettings
    vs.view0.window.renderWindowSize = [int(size[0]), int(size[1])]
    elev, azim = np.radians(view)                  # screen = S model; Exudyn takes S^T
    vs.openGL.initialModelRotation = (RotationMatrixX(elev - np.pi / 2) @ RotationMatrixZ(azim)).T.tolist()
    vs.connectors.show = show_connectors
    vs.nodes.show = show_nodes
    vs.exportImages.saveImageFileName = str(path.with_suffix(""))
    vs.exportImages.saveImageSingleFile = True
    vs.exportImages.saveImageFormat = "PNG"
    if not SC.renderer.Start():
        raise RuntimeError("Exudyn's renderer did not start (no display? run under xvfb-run)")
    try:
        SC.renderer.DoIdleTasks(waitSeconds=0.2)
        SC.renderer.ZoomAll()
        SC.renderer.DoIdleTasks(waitSeconds=0.2)
        SC.renderer.RedrawAndSaveImage()
    finally:
        SC.renderer.Stop()
    return path


# ---------------------------------------------------------------- solving
#: default of :func:`default_settings`'s ``renew_jacobian_at`` (Exudyn's own: 0.5)
RENEW_JACOBIAN_AT = 0.25


def default_settings(end_time: float, step: float, *, spectral_radius: float = 1.0,
                     solver=exu.DynamicSolverType.GeneralizedAlpha, write_period: float | None = None,
                     modified_newton: bool = True, newton_tolerance: float | None = None,
                     renew_jacobian_at: float = RENEW_JACOBIAN_AT, solution_file: bool | str = True,
                     solution_period: float | None = None) -> exu.SimulationSettings:
    """Simulation settings that suit these bodies: sparse linear solver, sensors stored every
    ``write_period`` (default: every step), Exudyn's solution file for its ``SolutionViewer``
    (below), and this Newton policy for the implicit solvers:

    - modified Newton (``modified_newton``): the jacobian is kept across iterations and steps;
    - it is renewed when an iteration from the third on shrinks the residual by less than a
      factor 1 / ``renew_jacobian_at`` (default 0.25, i.e. 4x; Exudyn's own is 0.5, 2x:
      ``renew_jacobian_at=0.5`` gives the behaviour before this policy). Exudyn's
      ``newton.modifiedNewtonContractivity``;
    - converged by Exudyn's residual test: ``newton_tolerance`` (default Exudyn's 1e-8)
      relative to the first residual of the step, absolute 1e-10.

    Why (benchmarks/thin_plate.py, benchmarks/newton_policy.py; tests/test_newton_policy.py):
    on stiff thin shells a jacobian is stale within a step or two (the membrane, shear and
    thickness stiffness turns with the plate), and a jacobian that contracts by less than 4x
    per iteration is not worth keeping: renewing it then costs fewer iterations, and on a
    rotating shell it avoids Exudyn's restarts (an iteration that grows the residual more than
    2x starts the step over): the clamped 30 rad/s blade needs 15 % fewer force calls and
    13 % fewer jacobians, the Sec. 9.3 pendulum 10 % fewer force calls, the steel cantilever
    15 % fewer force calls for 25 % more jacobians (the same time), all at unchanged accuracy.
    Solution file: ``solution_file=True`` (default) writes Exudyn's binary
    ``solution/coordinatesSolution.sol`` (relative to the working directory; a str names the
    file, False writes none) every ``solution_period`` [s] (default end_time / 100, at least one
    step): the system's coordinates, which ``mbs.SolutionViewer()`` replays with each plate's
    triangle mesh, and :func:`~exudyn_ancf_tri.meshes.reading.animate_solution` turns into a gif.

    The tolerance stays Exudyn's: no looser setting kept every case within 1e-4 of the tip's
    range (the blade drifts by 1e-4 at relative 1e-6, the stiff hub blade by 5e-4 at 1e-4), and
    a test on the Newton correction instead of the residual (Exudyn's ``residualMode = 1``)
    lets the hub drift by 1e-3: a small correction from a stale jacobian is not a small
    residual. The tolerance is a per-model choice: models/common.py uses 1e-5 for the pendulum
    models (z_B within 4e-6 of its range).
    """
    if not 0 < renew_jacobian_at < 1:
        raise ValueError(f"renew_jacobian_at must lie in (0, 1), got {renew_jacobian_at!r}")
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = end_time
    s.timeIntegration.numberOfSteps = int(round(end_time / step))
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    s.timeIntegration.newton.useModifiedNewton = modified_newton
    s.timeIntegration.newton.modifiedNewtonContractivity = float(renew_jacobian_at)
    if newton_tolerance is not None:
        s.timeIntegration.newton.relativeTolerance = float(newton_tolerance)
    s.timeIntegration.solverType = solver
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.verboseMode = 0
    s.solution.sensors.writePeriod = write_period or step
    # Exudyn's solution file (replayed by mbs.SolutionViewer(), or fileio.animate_solution): binary,
    # coordinates only (no velocities/accelerations), about 100 frames per run
    s.solution.file.write = bool(solution_file)
    if solution_file:
        if isinstance(solution_file, str):
            s.solution.file.name = solution_file
        s.solution.file.binary = True
        s.solution.file.export.velocities = False
        s.solution.file.export.accelerations = False
        s.solution.file.writePeriod = float(solution_period or max(step, end_time / 100))
    return s


def constraint_objects(mbs) -> list[int]:
    """Objects of ``mbs`` that add algebraic equations (Lagrange multipliers): joints,
    CoordinateConstraints (``fix_coordinates``, seam ties, ground clamps), ConnectorCoordinateVector
    (clamps, hinges, welds, prescribed motion), whatever their type name. Asked of Exudyn after
    ``Assemble`` (each object's algebraic coordinates, ``GetObjectLTGAE``; Euler-parameter nodes'
    own equation is a node's, not an object's); before it, by type name: Joint, Constraint and
    Connector objects other than springs and dampers."""
    sd = mbs.systemData
    if mbs.systemIsConsistent:
        return [i for i in range(sd.NumberOfObjects()) if len(sd.GetObjectLTGAE(i))]
    def algebraic(kind: str) -> bool:
        return ("Joint" in kind or "Constraint" in kind
                or kind in ("ConnectorCoordinate", "ConnectorCoordinateVector", "ConnectorDistance"))
    return [i for i in range(sd.NumberOfObjects()) if algebraic(str(mbs.GetObject(i)["objectType"]))]


def check_explicit_solver(mbs, settings) -> None:
    """Refuse an explicit solver on a system with constraints (Exudyn's explicit
    solvers ignore joints and mishandle CoordinateConstraints with a consistent mass
    matrix). Pin supports with ``add_plate(..., pinned=...)`` instead."""
    if settings.timeIntegration.solverType not in EXPLICIT_SOLVERS:
        return
    constraints = constraint_objects(mbs)
    if constraints:
        names = sorted({str(mbs.GetObject(i)["objectType"]) for i in constraints})
        raise ValueError(f"explicit solver {settings.timeIntegration.solverType} with constraint objects "
                         f"{names} (objects {constraints[:5]}): Exudyn's explicit solvers ignore joints and "
                         "give wrong answers for coordinate constraints with a consistent mass matrix. "
                         "Use an implicit solver, or pin supports by elimination: add_plate(..., pinned=[...]).")


def _root_cause(exc: BaseException) -> BaseException:
    """The first element-inversion or non-finite-force error in the exception chain, else exc."""
    seen = exc
    while seen is not None:
        if isinstance(seen, (ElementInversionError, FloatingPointError)):
            return seen
        seen = seen.__cause__ or seen.__context__
    return exc


def solve_dynamic(mbs, settings, **kwargs) -> bool:
    """``mbs.SolveDynamic`` with the checks these bodies need: refuses explicit solvers
    on constrained systems, re-raises an element inversion or non-finite force from
    inside a callback as the original error (element, point and time in its message), and
    runs Exudyn's memory-allocation check without the allocations Exudyn itself makes for
    these bodies' callbacks (see :func:`allocations_of_our_callbacks`)."""
    check_explicit_solver(mbs, settings)
    check_loads(mbs)
    bodies = list(mbs.sys.get(_BODIES_KEY, []))
    before = [_callback_counts(b) for b in bodies]
    connectors = list(mbs.sys.get(_CONNECTORS_KEY, []))
    before_connectors = _connector_counts(connectors)
    stat0 = _info_stat()
    import exudyn.solver as xsolver
    threshold = xsolver.solverCheckMemoryAllocationsThreshold
    if stat0 is not None:                 # Exudyn's check off for this call: ours runs below
        xsolver.solverCheckMemoryAllocationsThreshold = float("inf")
    try:
        ok = mbs.SolveDynamic(settings, **kwargs)
    except Exception as exc:          # exudyn wraps callback errors in its ModelError
        cause = _root_cause(exc)
        if isinstance(cause, (ElementInversionError, FloatingPointError)) and cause is not exc:
            raise cause from None
        raise
    finally:
        xsolver.solverCheckMemoryAllocationsThreshold = threshold
    if stat0 is not None:
        _check_allocations(mbs, settings, stat0, bodies, before, threshold,
                           allocations_of_connector_callbacks(*(_connector_counts(connectors) - before_connectors)))
    return ok


# ---------------------------------------------------------------- Exudyn's allocation check
_BODIES_KEY = "exudyn_ancf_tri_bodies"        # mbs.sys entry: the PlateBodies of this mbs


def allocations_of_our_callbacks(body: PlateBody, n_force: int, n_jacobian: int, n_sensor: int) -> np.ndarray:
    """Upper bound of the allocations Exudyn 1.13.6 counts in its C++ wrappers for ``n_force``
    force, ``n_jacobian`` jacobian and ``n_sensor`` user-sensor calls of ``body``, as
    [ResizableArray, Vector, Matrix] news (``exu.special.InfoStat`` entries 0, 2, 4).

    Measured (tests/test_newton_policy.py checks them): a forceUserFunction call costs two
    Vectors (``ObjectGenericODE2::ComputeODE2LHS`` makes a local ``Vector userForce`` and
    ``EvaluateUserFunctionForce`` casts the returned std::vector to a ``Vector``), whatever the
    callback returns (a new array, a list, the same buffer every call: all give 2); a
    SensorUserFunction evaluation one Vector; a sparse jacobian about log2(nnz) + 2 arrays while
    the csr is turned into triplets (19 at nnz 1.5e5; bounded here by 2 log2(nnz) + 8). None of
    them grows with the mesh in number: they are small per-call temporaries, which Exudyn's
    heuristic ("large amount of memory allocations ... in every time step") cannot tell
    from an allocation problem once a run makes more than 100 000 such calls.
    """
    nnz = max(int(getattr(body.kernels, "nnz", 1)), 1)
    per_jacobian = 2 * int(np.ceil(np.log2(nnz + 1))) + 8
    return np.array([per_jacobian * n_jacobian, 2 * n_force + n_sensor, 0])


_CONNECTORS_KEY = "exudyn_ancf_tri_frame_connectors"   # = connections.CONNECTORS_KEY (no import cycle)


def allocations_of_connector_callbacks(n_constraint: int, n_jacobian: int) -> np.ndarray:
    """Upper bound of Exudyn 1.13.6's [ResizableArray, Vector, Matrix] news for ``n_constraint``
    constraint and ``n_jacobian`` jacobian calls of the clamp / hinge / prescribed-motion
    connectors (``ObjectConnectorCoordinateVector`` with Python user functions, made by
    :mod:`~exudyn_ancf_tri.multibody.connections`). Measured on a blade clamped to a hub (6 connectors,
    tests/test_callback_costs.py): 4.0 Matrices per jacobian call and 4.1 Vectors per
    constraint call on average (the returned arrays cast to Exudyn's Vector / Matrix and the
    connector's own temporaries); bounded here by 5 and 5."""
    return np.array([0, 5 * n_constraint, 5 * n_jacobian])


def _connector_counts(connectors) -> np.ndarray:
    return np.array([sum(c.n_constraint for c in connectors), sum(c.n_jacobian for c in connectors)], np.int64)


def _callback_counts(body: PlateBody) -> tuple:
    return body.times.n_force, body.times.n_jacobian, body.times.n_sensor


def _info_stat():
    """Exudyn's global allocation counters, or None where the module does not count them."""
    try:
        stat = np.asarray(exu.special.InfoStat(False), dtype=np.int64)
    except Exception:                     # pragma: no cover - e.g. a build without the counters
        return None
    return stat if stat.size >= 5 else None


def _check_allocations(mbs, settings, stat0, bodies, before, threshold, connector_news=(0, 0, 0)) -> None:
    """Exudyn's CheckSolverInfoStatistics (exudyn/solver.py) less the allocations of our bodies'
    callbacks: the warning is printed, as Exudyn words it, only for allocations beyond them."""
    stat = _info_stat() - stat0
    news = np.array([stat[0], stat[2], stat[4]]) - np.asarray(connector_news)
    for body, (nf, nj, ns) in zip(bodies, before):
        nf1, nj1, ns1 = _callback_counts(body)
        news = news - allocations_of_our_callbacks(body, nf1 - nf, nj1 - nj, ns1 - ns)
    solver = mbs.sys.get("dynamicSolver")
    if solver is None:                    # storeSolver=False: nothing to count the steps by
        return
    if settings.timeIntegration.solverType in EXPLICIT_SOLVERS:
        evaluations = solver.it.currentStepIndex * solver.GetNumberOfStages()
    else:
        evaluations = solver.it.newtonStepsCount
    remaining = int(max(news.max(), 0))
    if remaining > threshold and remaining >= evaluations:
        exu.Print(f"WARNING: {solver.GetSolverName()} detected large amount ({remaining}) of memory allocations, "
                  "which seem to occur in every time step; this may be due to user functions; solver may be slow "
                  "(counted without the per-call temporaries of the exudyn_ancf_tri plate callbacks)")


def start_from_static(mbs, settings, **kwargs) -> None:
    """Solve static equilibrium and make it the start of the next dynamic solve, in one call.

    Runs :func:`solve_static` (``mbs.SolveStatic`` with ``settings``) and copies the whole
    static state of the system, every body, rigid bodies and joints included (ODE2 coordinates
    with zero velocities, ODE1, algebraic: the Lagrange multipliers of joints and coordinate
    constraints, data), into Exudyn's initial configuration; the nodes' initial coordinates
    and velocities are set to it too, so that a later ``mbs.Assemble()`` keeps this start.
    A plate sagging under gravity then stays at rest in SolveDynamic (prestressed start).
    Raises RuntimeError if SolveStatic does not converge (the initial state is then unchanged).
    """
    if not solve_static(mbs, settings, **kwargs):
        raise RuntimeError("SolveStatic did not converge: the initial state is left unchanged")
    sd, initial = mbs.systemData, exu.ConfigurationType.Initial
    state = [np.array(x, float) for x in sd.GetSystemState(exu.ConfigurationType.Current)]
    state[1][:] = 0.0                                        # ODE2 velocities: at rest
    sd.SetSystemState([list(x) for x in state], configuration=initial)
    ode2, ode1 = state[0], state[2]
    for node in range(sd.NumberOfNodes()):
        params = mbs.GetNode(node)
        for ltg, values, vel_keys in ((sd.GetNodeLTGODE2(node), ode2, ("initialVelocities", "initialCoordinates_t")),
                                      (sd.GetNodeLTGODE1(node), ode1, ())):
            if len(ltg) and len(np.atleast_1d(params.get("initialCoordinates", []))) == len(ltg):
                mbs.SetNodeParameter(node, "initialCoordinates", list(values[ltg]))
                for key in vel_keys:
                    if key in params:
                        mbs.SetNodeParameter(node, key, [0.0] * len(ltg))


def solve_static(mbs, settings, *, check_supports: bool = True, **kwargs) -> bool:
    """``mbs.SolveStatic`` with the same error translation as :func:`solve_dynamic`, after
    :func:`check_static_supports` (``check_supports=False`` skips it)."""
    check_loads(mbs)
    if check_supports:
        check_static_supports(mbs, settings)
    try:
        return mbs.SolveStatic(settings, **kwargs)
    except Exception as exc:
        cause = _root_cause(exc)
        if isinstance(cause, (ElementInversionError, FloatingPointError)) and cause is not exc:
            raise cause from None
        raise


def check_loads(mbs) -> None:
    """Raise ValueError naming each Exudyn load of ``mbs`` whose constant load vector (or
    scalar load) is not finite (Exudyn's own message is 'SolveStatic terminated due to errors')."""
    bad = []
    for i in range(mbs.systemData.NumberOfLoads()):
        load = mbs.GetLoad(i)
        for key in ("loadVector", "load"):
            if key in load and not np.all(np.isfinite(np.asarray(load[key], float))):
                bad.append(f"load {i} ({load.get('name', '')}, {load['loadType']}) {key} "
                           f"{np.asarray(load[key]).tolist()} on marker {load.get('markerNumber')}")
    if bad:
        raise ValueError("non-finite load values: " + "; ".join(bad[:5]))


def check_static_supports(mbs, settings) -> None:
    """Raise ValueError if a rigid-body motion of the plate bodies of ``mbs`` (each alone or
    several together) is held by no constraint: SolveStatic would "converge" on the singular
    stiffness (a free plate under gravity: 6.5e6 m). Each body's 6 rigid motions are applied to
    its coordinates and Exudyn's algebraic equations (joints, coordinate constraints, clamps,
    welds, ...; position level) are evaluated at +-1e-6 of the body size; a combination that
    changes none of them, and moves no pinned node, is free. Rigid bodies are not moved, so a
    plate held only by an unsupported rigid body passes; a model with elastic connectors (springs,
    no algebraic equations) is not checked (their stiffness may hold what no constraint does).
    Needs ``mbs.Assemble()`` first."""
    bodies = [b for b in mbs.sys.get(_BODIES_KEY, []) if b.mbs is mbs]
    if not bodies or not mbs.systemIsConsistent:
        return
    sd = mbs.systemData
    if any(("Connector" in str(mbs.GetObject(i)["objectType"]) or "Spring" in str(mbs.GetObject(i)["objectType"]))
           and not len(sd.GetObjectLTGAE(i)) for i in range(sd.NumberOfObjects())):
        return
    from exudyn_ancf_tri.kernels.diagnostics import describe_motion, free_motions, rigid_body_motions
    cur = exu.ConfigurationType.Current
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, settings)
    n2, n1 = solver.GetODE2size(), solver.GetODE1size()
    q_saved = np.array(sd.GetODE2Coordinates(cur), float)

    def ae(q):
        sd.SetODE2Coordinates(list(q), configuration=cur)
        solver.ComputeAlgebraicEquations(mbs, False)
        return np.array(solver.GetSystemResidual(), float)[n2 + n1:]

    columns, pinned_rows, frames = [], [], []
    try:
        for b in bodies:
            V, c, L = rigid_body_motions(b.mesh, b.q_ref + b.full_displacement(q_saved[b.ode2_indices()]))
            frames.append((c, L))
            idx = b.ode2_indices()
            held = np.setdiff1d(np.arange(b.mesh.n_coordinates), b.active)      # pinned (eliminated) coordinates
            pinned_rows.append(V[held])
            eps = 1e-6 * L
            for j in range(6):
                dq = np.zeros(n2)
                dq[idx] = eps * V[b.active, j]
                columns.append((ae(q_saved + dq) - ae(q_saved - dq)) / (2 * eps))
    finally:
        sd.SetODE2Coordinates(list(q_saved), configuration=cur)
    G = np.column_stack(columns) if columns else np.zeros((0, 6 * len(bodies)))
    P = np.zeros((sum(len(r) for r in pinned_rows), 6 * len(bodies)))
    row = 0
    for i, r in enumerate(pinned_rows):
        P[row:row + len(r), 6 * i:6 * i + 6] = r
        row += len(r)
    modes = free_motions(np.vstack([G, P]))
    if not modes.shape[1]:
        return
    words = []
    for a in modes.T:
        parts = [f"plate body {i} (object {bodies[i].object_number}): "
                 f"{describe_motion(a[6 * i:6 * i + 6], *frames[i])}"
                 for i in range(len(bodies)) if np.abs(a[6 * i:6 * i + 6]).max() > 1e-8 * np.abs(a).max()]
        words.append(" with ".join(parts))
    raise ValueError(f"SolveStatic: {modes.shape[1]} rigid-body motion(s) are held by no support: "
                     f"{'; '.join(words)}. A static solution needs supports that hold every rigid motion "
                     "(fix_coordinates, add_clamp, add_hinge, joints, pinned=); solve_static(..., "
                     "check_supports=False) skips this check")
