"""A plate mesh living in an Exudyn ``mbs``: :func:`add_plate` builds it and returns a :class:`PlateBody`.

Each mesh node is a ``NodePoint`` (its position r [m], so that Exudyn's markers, joints and
sensors reach it) followed, for nodes with gradients, by a ``NodeGenericODE2`` holding r_x,
r_y, r_z (9 coordinates) or the director slope r_z (3); one ``ObjectGenericODE2`` carries the
constant sparse mass matrix and the force / jacobian callbacks
(:mod:`~exudyn_ancf_tri.multibody.callbacks`). Nodes pinned by ``add_plate(..., pinned=...)``
get a ``NodePointGround`` instead: their positions leave the model (the paper's elimination
of fixed coordinates, exact, and the route Exudyn's explicit solvers handle correctly), so
Exudyn integrates only the ``active`` mesh coordinates. Damping: ``add_plate(...,
damping=RayleighDamping(alpha, beta))`` or ``KelvinVoigtDamping(eta)``
(:mod:`~exudyn_ancf_tri.multibody.damping`).

Exudyn's coordinates are displacements from the reference; the body maps them to the mesh's
absolute coordinates q (n,) and back. This module holds the body's data, its state (q,
velocities, energies, momentum) and the one-call initial conditions
(:mod:`~exudyn_ancf_tri.multibody.initial_conditions` does the work); the rest of its
methods come from mixins, one concern each:

    markers.PlateMarkers     markers at points, fix_coordinates, tie_nodes
    joints.PlateJoints       add_spherical_joint, add_revolute_support
    sensors.PlateSensors     position / strain / energy / user sensors, add_vtu_output
    drawing.PlateDrawing     show_field (colours in Exudyn's renderer)
    callbacks.PlateCallbacks the force and jacobian callbacks Exudyn calls

Example::

    import exudyn as exu
    from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic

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

from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.core.elements.base import NODE_VECTORS
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.meshes.mesh import Mesh
from exudyn_ancf_tri.multibody import initial_conditions
from exudyn_ancf_tri.multibody.callbacks import CallbackTimes, PlateCallbacks
from exudyn_ancf_tri.multibody.damping import damping_coefficients, damping_laws
from exudyn_ancf_tri.multibody.drawing import PlateDrawing, drawing_triangles
from exudyn_ancf_tri.multibody.joints import PlateJoints
from exudyn_ancf_tri.multibody.markers import PlateMarkers
from exudyn_ancf_tri.multibody.registry import register_body
from exudyn_ancf_tri.multibody.sensors import PlateSensors


@dataclass
class PlateBody(PlateMarkers, PlateJoints, PlateSensors, PlateDrawing, PlateCallbacks):
    """A mesh living in an Exudyn ``mbs``; returned by :func:`add_plate`.

    Attributes: ``object_number`` (the ObjectGenericODE2), ``point_nodes`` (N,
    Exudyn node of each mesh node's position; a NodePointGround where pinned),
    ``gradient_nodes`` (N, NodeGenericODE2 or None), ``kernels``
    (:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels`), ``active`` (indices of the
    mesh coordinates Exudyn integrates), ``q_ref`` (n,) reference coordinates,
    ``damping`` (the damping laws given to :func:`add_plate`), ``damping_matrix`` (Rayleigh's
    mass-proportional part alpha M on the active coordinates, csr, or None), ``viscosity``
    (the Kelvin-Voigt eta [s] plus Rayleigh's beta, 0 without).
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
    damping_matrix: object = None                      # Rayleigh's alpha M, csr on the active coordinates
    viscosity: float = 0.0                             # Kelvin-Voigt eta + Rayleigh beta [s]
    _buffers: dict = field(default_factory=dict)       # force-callback work arrays, made on first call
    _scalar_mass: object = None                        # Ms (slots, slots), M = Ms x I3, for the energy sensor
    force_hooks: list = field(default_factory=list)    # contacts evaluated in this body's own callbacks
    newton_monitor: object = None                      # told of each residual / jacobian (jacobian_renewal)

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
              (alpha M, constant, plus the Kelvin-Voigt stress with eta = beta: beta K(q0) at the
              reference, no force from rigid rotations), :class:`~exudyn_ancf_tri.multibody.damping.KelvinVoigtDamping`
              ``(eta)`` (viscous stress eta C0 : Edot, frame indifferent) or a list of them;
              both act in the force callback with their exact jacobian in the jacobian callback
    strain:   None (the element's own strains; an assumed-strain variant such as "FNMC-AS" brings
              its remedy) or a remedy of :data:`exudyn_ancf_tri.kernels.assumed.remedies.REMEDIES`, e.g.
              "ansz-ams1" (E_zz tied at the corners, P1 membrane + shear strain: against locking on
              curved shells, validation/obstacle_course.py) or "ansz-ams1-st" / "ansz-ams1-st5" (the
              same, stabilized P0 membrane + shear: softer on coarse curved meshes; FNMC / TN1Q take
              st, SNQ st5, like the "-ST" variants); numpy kernels, no ``shear_rule``
    locking_warning: warn (once, here) when the element locks at this thickness / element size
              (TN1, TN2, TNL; factor from validation/locking.py) or the plain SaintVenantKirchhoff
              law with nu > 0 stiffens bending (Poisson thickness locking), or a curved triangle mesh
              is too coarse for its curvature and thickness (sagitta / thickness against the shell
              obstacle course's measurements, kernels.diagnostics.curved_locking_warning), naming the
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
        from exudyn_ancf_tri.kernels import AssumedStrainKernels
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
    alpha, body.viscosity = damping_coefficients(laws)   # Rayleigh's beta is a Kelvin-Voigt viscosity
    if alpha:
        body.damping_matrix = sp.csr_matrix(alpha * (M[active][:, active] if len(active) < n else M))
    if len(active) < n:
        M = M[active][:, active]
    body.object_number = mbs.AddObject(ei.ObjectGenericODE2(
        nodeNumbers=node_numbers,
        massMatrix=exu.MatrixContainer(sp.csr_matrix(M)),
        **body.exudyn_user_functions(),
        visualization=ei.VObjectGenericODE2(triangleMesh=drawing_triangles(mesh, body._local_point_index,
                                                                                 pinned_nodes),
                                            color=list(color), showNodes=show_nodes)))
    body.tie_constraints = body.tie_nodes(mesh.ties)
    register_body(mbs, body)                              # for solve_dynamic's allocation check
    return body
