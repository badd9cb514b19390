"""Wrong inputs give clear errors or warnings that name the bad item (issue 13): silent wrong
answers (unsupported static models, mixed mesh files, nearly incompressible or locking
material/element choices, joints off the nodes, constraints under explicit solvers,
out-of-range coordinate indices), unclear errors, and the checks that were already there."""
import re
import warnings

import exudyn as exu
import exudyn.itemInterface as ei
import meshio
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid

from exudyn_ancf_tri import (LockingWarning, MeshKernels, SaintVenantKirchhoff, add_clamp, add_hinge,
                             add_plate, add_prescribed_motion, add_weld, default_settings, plate,
                             solve_dynamic, solve_static)
from exudyn_ancf_tri.kernels.statics import solve_static as kernel_static
from exudyn_ancf_tri.multibody.solver_checks import check_explicit_solver
from exudyn_ancf_tri import (ElementInversionError, Mesh, PlaneStressCorrectedSVK, add_point_load, read_mesh,
                             solve_linear, tube)

STEEL = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800)           # no locking warning with FNMC
SQUARE = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]


def _plate(mbs=None, element="FNMC", nm=1, material=STEEL, **kw):
    mbs = mbs or exu.SystemContainer().AddSystem()
    mesh = plate(element, 1.0, 1.0, 0.05, nm=nm)
    return mbs, mesh, add_plate(mbs, mesh, material, **kw)


def _edge(mesh, x=0.0):
    return np.flatnonzero(np.isclose(mesh.straight[:, 0], x))


# ------------------------------------------------------------------ silent wrong answers
def test_static_solve_of_an_unsupported_plate_names_the_free_motions():
    """Before: SolveStatic 'converged' to 6.5e6 m. Now the 6 free motions are named."""
    mbs, mesh, body = _plate(gravity=[0, 0, -9.81])
    mbs.Assemble()
    with pytest.raises(ValueError, match=r"6 rigid-body motion\(s\) are held by no support: plate body 0.*"
                                         r"translation along \[1\.0, 0\.0, 0\.0\].*rotation about the axis"):
        solve_static(mbs, default_settings(1.0, 1.0))


def test_static_solve_on_a_hinge_line_names_the_rotation_about_it():
    mbs, mesh, body = _plate(gravity=[0, 0, -9.81])
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    mbs.Assemble()
    with pytest.raises(ValueError, match=r"1 rigid-body motion\(s\).*rotation about the axis \[0\.0, 1\.0, 0\.0\] "
                                         r"through \[0\.0, 0\.5, 0\.0\]"):
        solve_static(mbs, default_settings(1.0, 1.0))


def test_static_solve_of_a_clamped_plate_passes_the_support_check():
    mbs, mesh, body = _plate(gravity=[0, 0, -9.81])
    add_clamp(body, _edge(mesh))
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))


def test_a_plate_on_springs_is_not_refused():
    """Springs hold without algebraic equations: the support check leaves such models alone."""
    mbs, mesh, body = _plate(gravity=[0, 0, -9.81])
    ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ei.NodePointGround()), coordinate=0))
    for c in range(mesh.n_coordinates):
        mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[ground, body._coordinate_marker(c)], stiffness=1e9))
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))


def test_kernel_statics_refuse_fixed_sets_that_leave_rigid_motions():
    mesh = plate("FNMC", 1.0, 1.0, 0.05, nm=1)
    kern = MeshKernels(mesh, STEEL)
    f = kern.body_force([0, 0, -9.81])
    with pytest.raises(ValueError, match=r"not supported against 6 rigid-body motion"):
        kernel_static(kern, mesh.q0, [], f)
    z_only = mesh.position_indices[_edge(mesh), 2]     # the edge's z: x, y, rotations about z and the edge free
    with pytest.raises(ValueError, match=r"not supported against 4 rigid-body motion\(s\): rotation about the axis "
                                         r"\[0\.0, 1\.0, 0\.0\] through \[0\.0, 0\.5, 0\.0\]; rotation about the axis "
                                         r"\[0\.0, 0\.0, 1\.0\].*translation along \[1\.0, 0\.0, 0\.0\]"):
        solve_linear(kern, z_only, f)
    clamped = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in _edge(mesh)])
    assert np.isfinite(solve_linear(kern, clamped, f)).all()


def _write(tmp_path, name, points, cells):
    path = tmp_path / name
    meshio.write(str(path), meshio.Mesh(np.asarray(points, float), cells))
    return path


POINTS6 = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]]


def test_mesh_file_with_triangles_and_quads_splits_the_quads_and_says_so(tmp_path):
    """Before: the quads were dropped (half the plate's mass)."""
    path = _write(tmp_path, "mixed.vtu", POINTS6, [("triangle", np.array([[0, 1, 4], [0, 4, 3]])),
                                                   ("quad", np.array([[1, 2, 5, 4]]))])
    with pytest.warns(UserWarning, match=r"mixed\.vtu: the file mixes 1 quad cells with the triangles; each quad is "
                                         r"split into two triangles"):
        mesh = read_mesh(path, "FNMC", 0.1)
    assert mesh.n_elements == 4
    assert MeshKernels(mesh, STEEL).mass_properties()["mass"] == pytest.approx(7800 * 2 * 0.1)
    with pytest.raises(ValueError, match=r"mixes 2 triangle cells with the quads; the RECT element"):
        read_mesh(path, "RECT", 0.1)


def test_nearly_incompressible_3d_law_warns_with_the_factor_and_the_alternative():
    with pytest.warns(UserWarning, match=r"poisson_ratio 0\.499 is nearly incompressible.*1\.66 times too stiff.*"
                                         r"PlaneStressCorrectedSVK"):
        SaintVenantKirchhoff(1e6, 0.499, 1000)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        PlaneStressCorrectedSVK(1e6, 0.499, 1000)              # the corrected law does not lock
        SaintVenantKirchhoff(1e6, 0.4, 1000)


@pytest.mark.parametrize("element, factor", [("TN1", "0.90"), ("TN2", "0.92"), ("TNL", "0.31")])
def test_locking_elements_on_thin_shells_warn_once_with_the_measured_factor(element, factor):
    """The locking study's strip (h/a = 0.1/0.5): the warning quotes its w/w_beam."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate(element, 10.0, 1.0, 0.1, nm=20, ny=1)
    with pytest.warns(LockingWarning, match=rf"{element} locks on thin shells: thickness / element size h/a = "
                                         rf"0\.1/0\.5 = 0\.2, where validation/locking\.py measured w/w_beam = "
                                         rf"{factor}.*TN1Q, FNMC or SNQ.*locking_warning=False") as record:
        add_plate(mbs, mesh, STEEL)
    assert len(record) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        add_plate(mbs, mesh, STEEL, locking_warning=False)     # the user wants the element as it is
        add_plate(mbs, plate(element, 10.0, 1.0, 2.0, nm=20, ny=1), STEEL)   # thick: safe


def test_coarse_curved_shell_warns_with_the_obstacle_course_measurement():
    """A curved panel with sagitta / thickness above the obstacle course's locking cases warns once,
    quoting the measured case and the -AS variants (the remedy's own measurements for -AS); a finer or
    a flat mesh does not, nor locking_warning=False."""
    from exudyn_ancf_tri import cylindrical_panel
    from exudyn_ancf_tri.kernels.diagnostics import sagitta_ratio
    coarse = plate("FNMC", 0.4, 0.3, 0.002, nm=2, reference=cylindrical_panel(0.5))
    fine = plate("FNMC", 0.4, 0.3, 0.002, nm=8, reference=cylindrical_panel(0.5))
    flat = plate("FNMC", 0.4, 0.3, 0.002, nm=2)
    x = [sagitta_ratio(MeshKernels(m, STEEL, backend="numpy")) for m in (coarse, fine, flat)]
    assert x[0] > 1.0 and 0 < x[1] < x[0] / 10 and x[2] == 0.0        # the sagitta falls as a^2: 4x finer, 16x less
    mbs = exu.SystemContainer().AddSystem()
    with pytest.warns(LockingWarning, match=r"FNMC on a curved shell this coarse: sagitta / thickness = 1\.\d+ .*"
                                         r"measured 0\.39 of the reference at this coarseness \(pinched cylinder 4x4.*FNMC-AS") as record:
        add_plate(mbs, coarse, STEEL)
    assert len(record) == 1
    with pytest.warns(LockingWarning, match=r"FNMC-AS with its assumed strains on a curved shell.*measured 0\.56"):
        add_plate(mbs, plate("FNMC-AS", 0.4, 0.3, 0.002, nm=2, reference=cylindrical_panel(0.5)), STEEL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        add_plate(mbs, fine, STEEL)
        add_plate(mbs, flat, STEEL)
        add_plate(mbs, coarse, STEEL, locking_warning=False)


def test_snq_rm_warns_with_its_own_obstacle_course_measurements():
    """SNQ-RM (and strain="ansz-rm-s1" on SNQ) quotes its own course: at the sagitta of the 8x8 pinched
    cylinder's mesh it measured 0.953 (no warning) where the -AS variants measured 0.84; coarser
    than 4x4, its 0.81 there. On FNMC the remedy has spurious modes, so FNMC keeps the -AS rows."""
    from exudyn_ancf_tri import cylindrical_panel
    from exudyn_ancf_tri.kernels.diagnostics import sagitta_ratio
    mid = lambda el: plate(el, 0.4, 0.3, 0.005, nm=4, reference=cylindrical_panel(0.5))
    assert 0.1204 < sagitta_ratio(MeshKernels(mid("SNQ"), STEEL, backend="numpy")) < 0.3482
    mbs = exu.SystemContainer().AddSystem()
    with pytest.warns(LockingWarning, match=r"SNQ-AS with its assumed strains .*measured 0\.84"):
        add_plate(mbs, mid("SNQ-AS"), STEEL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        add_plate(mbs, mid("SNQ-RM"), STEEL)
        add_plate(mbs, mid("SNQ"), STEEL, strain="ansz-rm-s1")
    with pytest.warns(LockingWarning, match=r"FNMC with its assumed strains .*measured 0\.84"):
        add_plate(mbs, mid("FNMC"), STEEL, strain="ansz-rm-s1")
    with pytest.warns(LockingWarning, match=r"SNQ-RM with its assumed strains .*measured 0\.81 .*pinched cylinder 4x4"):
        add_plate(mbs, plate("SNQ-RM", 0.4, 0.3, 0.002, nm=2, reference=cylindrical_panel(0.5)), STEEL)


def test_plain_svk_with_poisson_warns_and_the_corrected_law_does_not():
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 1.0, 0.05, nm=1)
    with pytest.warns(LockingWarning, match=r"SaintVenantKirchhoff with nu = 0\.3 on a shell: Poisson thickness locking.*"
                                         r"w/w_beam = 0\.884, 13% too stiff.*PlaneStressCorrectedSVK"):
        add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7800))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7800), locking_warning=False)
        add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.0, 7800))
        add_plate(mbs, mesh, STEEL)


def test_joint_at_a_point_that_is_not_a_node_warns():
    mbs, mesh, body = _plate()
    with pytest.warns(UserWarning, match=r"point \[0\.3, 0\.2, 0\.0\] is not a mesh node: its marker weights the "
                                         r"corner nodes \[.*\] linearly"):
        body.add_spherical_joint([0.3, 0.2, 0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        body.add_spherical_joint([1.0, 1.0, 0.0])                # a node: exact, no warning


def _rigid(mbs):
    return mbs.CreateRigidBody(inertia=InertiaCuboid(1000, [0.1, 0.1, 0.1]), referencePosition=[-0.05, 0.5, 0],
                               nodeType=exu.NodeType.RotationRotationVector, returnDict=False)


CONSTRAINT_WAYS = {
    "fix_coordinates": lambda mbs, mesh, b: b.fix_coordinates([0, 1, 2]),
    "clamp to ground": lambda mbs, mesh, b: add_clamp(b, _edge(mesh)),
    "clamp to a rigid body": lambda mbs, mesh, b: add_clamp(b, _edge(mesh), to=_rigid(mbs)),
    "hinge": lambda mbs, mesh, b: add_hinge(b, _edge(mesh)),
    "prescribed motion": lambda mbs, mesh, b: add_prescribed_motion(b, _edge(mesh), lambda t: (np.zeros(3), np.eye(3))),
    "weld to another plate": lambda mbs, mesh, b: add_weld(
        b, _edge(mesh, 1.0), add_plate(mbs, plate("FNMC", 1.0, 1.0, 0.05, nm=1, origin=(1, 0, 0)), STEEL)),
    "spherical joint": lambda mbs, mesh, b: b.add_spherical_joint([0, 0, 0]),
    "revolute support": lambda mbs, mesh, b: b.add_revolute_support([0, 0, 0], [0, 1, 0]),
    "joint of Exudyn": lambda mbs, mesh, b: mbs.CreateRevoluteJoint(
        itemNumbers=[mbs.CreateGround(), _rigid(mbs)], position=[0, 0, 0], axis=[0, 1, 0]),
}


@pytest.mark.parametrize("way", sorted(CONSTRAINT_WAYS))
@pytest.mark.parametrize("assembled", [True, False], ids=["assembled", "not-assembled"])
def test_explicit_solver_refuses_every_kind_of_constraint(way, assembled):
    """Before: ConnectorCoordinate (fix_coordinates, ties, ground clamps) and ConnectorCoordinateVector
    (clamps, hinges, welds, prescribed motion) ran under RK44 and gave wrong answers."""
    mbs, mesh, body = _plate()
    CONSTRAINT_WAYS[way](mbs, mesh, body)
    if assembled:
        mbs.Assemble()
    with pytest.raises(ValueError, match=r"explicit solver .* with constraint objects \[.*\].*pin supports by elimination"):
        check_explicit_solver(mbs, default_settings(0.01, 1e-4, solver=exu.DynamicSolverType.RK44))


def test_explicit_solver_refuses_seam_ties_and_accepts_eliminated_supports():
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, tube("FNMC", 0.2, 0.3, 0.01, 4, 1), STEEL)
    assert body.tie_constraints
    mbs.Assemble()
    rk44 = default_settings(0.01, 1e-4, solver=exu.DynamicSolverType.RK44)
    with pytest.raises(ValueError, match=r"explicit solver .*ConnectorCoordinate"):
        check_explicit_solver(mbs, rk44)
    mbs, mesh, body = _plate(pinned=[[0, 0, 0], [0, 1, 0]])      # elimination: no constraint object
    mbs.Assemble()
    check_explicit_solver(mbs, rk44)


def test_fix_coordinates_refuses_indices_out_of_range():
    """Before: index n and -1 added nothing, n + 5 raised a bare IndexError."""
    mbs, mesh, body = _plate()
    n = mesh.n_coordinates
    for bad in (n, -1, n + 5):
        with pytest.raises(ValueError, match=rf"fix_coordinates: coordinate index \[{bad}\] out of range: the mesh "
                                             rf"has coordinates 0\.\.{n - 1}"):
            body.fix_coordinates([0, bad])
    assert body._fixed == set()                                 # nothing half-done
    with pytest.raises(ValueError, match=r"fix_coordinates: coordinates must be integer"):
        body.fix_coordinates([0.5])


# ------------------------------------------------------------------ unclear errors
def test_thickness_array_of_the_wrong_length_names_both_lengths():
    with pytest.raises(ValueError, match=r"thickness must be a scalar or one value per element, shape \(2,\); "
                                         r"got shape \(3,\)"):
        Mesh.from_arrays(SQUARE, [[0, 1, 2], [0, 2, 3]], "FNMC", [0.1, 0.1, 0.1])
    Mesh.from_arrays(SQUARE, [[0, 1, 2], [0, 2, 3]], "FNMC", [0.1, 0.2])


def test_sensor_point_given_in_2d_is_named():
    mbs, mesh, body = _plate()
    for add in (body.add_position_sensor, body.add_strain_sensor):
        with pytest.raises(ValueError, match=r"sensor point must be a finite point \[x, y, z\] of shape \(3,\), "
                                             r"got \[0\.5, 0\.5\] \(a 2-D \[x, y\]: add z"):
            add([0.5, 0.5])


def test_nan_in_a_mesh_file_names_the_point(tmp_path):
    points = np.array(POINTS6, float)
    points[4, 1] = np.nan
    path = _write(tmp_path, "nan.vtu", points, [("triangle", np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]]))])
    with pytest.raises(ValueError, match=r"nan\.vtu: point\(s\) \[4\] \(file numbering\) have non-finite coordinates"):
        read_mesh(path, "FNMC", 0.1)


def test_nan_in_a_load_is_named():
    mbs, mesh, body = _plate()
    with pytest.raises(ValueError, match=r"must be finite"):
        add_point_load(body, [1, 1, 0], [0, np.nan, 1])
    with pytest.raises(ValueError, match=r"gravity must be a finite vector"):
        add_plate(mbs, mesh, STEEL, gravity=[0, 0, np.nan])
    add_clamp(body, _edge(mesh))
    load = mbs.AddLoad(ei.Force(markerNumber=body.marker([1.0, 1.0, 0.0]), loadVector=[0, np.nan, 1]))
    mbs.Assemble()
    with pytest.raises(ValueError, match=rf"non-finite load values: load {int(load)} .*loadVector \[0\.0, nan, 1\.0\]"):
        solve_static(mbs, default_settings(1.0, 1.0))
    with pytest.raises(ValueError, match=rf"non-finite load values: load {int(load)}"):
        solve_dynamic(mbs, default_settings(1e-3, 1e-3))


def test_revolute_support_with_a1_equal_a2_is_refused():
    mbs, mesh, body = _plate()
    with pytest.raises(ValueError, match=r"revolute support: A1 and A2 are the same point \[0\.0, 0\.0, 0\.0\]"):
        body.add_revolute_support([0, 0, 0], [0, 0, 0])


def test_spherical_joint_to_a_plate_body_works_and_a_wrong_body_is_named():
    mbs, mesh, a = _plate()
    b = add_plate(mbs, plate("FNMC", 1.0, 1.0, 0.05, nm=1, origin=(1, 0, 0)), STEEL)
    joint = a.add_spherical_joint([1.0, 0.0, 0.0], body=b)
    assert str(mbs.GetObject(joint)["objectType"]) == "JointSpherical"
    with pytest.raises(ValueError, match=r"add_spherical_joint: body must be None \(ground\), an object index .*"
                                         r"got Mesh"):
        a.add_spherical_joint([1.0, 1.0, 0.0], body=mesh)


def test_clamp_and_revolute_support_on_one_node_are_refused_as_redundant():
    """Before: Exudyn's generic 'STATIC SOLVER FAILED'."""
    mbs, mesh, body = _plate()
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    k = mesh.node_at([0, 0, 0])
    with pytest.raises(ValueError, match=rf"clamp \(ground\): node {k} is already connected by spherical joint at "
                                         r"\[0\.0, 0\.0, 0\.0\] \(redundant constraint\)"):
        add_clamp(body, _edge(mesh))
    mbs, mesh, body = _plate()
    add_clamp(body, _edge(mesh))
    with pytest.raises(ValueError, match=rf"spherical joint at \[0\.0, 0\.0, 0\.0\]: node {k} is already connected "
                                         r"by clamp"):
        body.add_revolute_support([0, 0, 0], [0, 1, 0])


def test_duplicated_triangle_is_reported_as_a_duplicate(tmp_path):
    """Before: reported as a non-manifold edge."""
    with pytest.raises(ValueError, match=r"element\(s\) \[0, 2\] are duplicates: the same nodes \[0, 1, 2\]"):
        Mesh.from_arrays(SQUARE, [[0, 1, 2], [0, 2, 3], [1, 2, 0]], "FNMC", 0.1)
    path = _write(tmp_path, "dup.vtu", POINTS6, [("triangle", np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4],
                                                                        [4, 0, 1]]))])
    with pytest.raises(ValueError, match=r"dup\.vtu: element\(s\) \[0, 4\] are duplicates"):
        read_mesh(path, "FNMC", 0.1)


# ------------------------------------------------------------------ already handled
def test_degenerate_and_clockwise_triangles_are_named():
    with pytest.raises(ValueError, match=r"element\(s\) \[1\] have zero area"):
        Mesh.from_arrays([[0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 2, 0]], [[0, 1, 2], [0, 2, 3]], "FNMC", 0.1)
    with pytest.raises(ValueError, match=r"element\(s\) \[1\] are ordered clockwise \(seen from \+z\)"):
        Mesh.from_arrays(SQUARE, [[0, 1, 2], [0, 3, 2]], "FNMC", 0.1)
    with pytest.raises(ValueError, match=r"element\(s\) \[0\] repeat a node"):
        Mesh.from_arrays(SQUARE, [[0, 1, 1], [0, 2, 3]], "FNMC", 0.1)


def test_non_positive_thickness_and_modulus_and_poisson_out_of_range_are_named():
    with pytest.raises(ValueError, match=r"thickness must be positive; element\(s\) \[1\] have \[-0\.1\]"):
        Mesh.from_arrays(SQUARE, [[0, 1, 2], [0, 2, 3]], "FNMC", [0.1, -0.1])
    with pytest.raises(ValueError, match=r"youngs_modulus must be positive and finite, got 0"):
        SaintVenantKirchhoff(0, 0.3, 1)
    with pytest.raises(ValueError, match=r"density must be positive and finite"):
        SaintVenantKirchhoff(1, 0.3, -1)
    with pytest.raises(ValueError, match=r"poisson_ratio must lie in \(-1, 0\.5\), got 0\.5"):
        PlaneStressCorrectedSVK(1, 0.5, 1)


def test_wrong_array_shapes_are_named():
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\) or \(N, 3\), got \(4, 4\)"):
        Mesh.from_arrays(np.zeros((4, 4)), [[0, 1, 2]], "FNMC", 0.1)
    with pytest.raises(ValueError, match=r"FNMC needs cells of shape \(E, 3\), got \(1, 4\)"):
        Mesh.from_arrays(SQUARE, [[0, 1, 2, 3]], "FNMC", 0.1)
    mbs, mesh, body = _plate()
    with pytest.raises(ValueError, match=rf"\({mesh.n_coordinates},\)"):
        body.set_initial_coordinates(np.zeros(5))


def test_element_inversion_during_a_run_names_the_element_and_the_time():
    mbs, mesh, body = _plate()
    add_clamp(body, _edge(mesh))
    q = mesh.q0.copy()
    k = mesh.node_at([1.0, 1.0, 0.0])
    sl = mesh.node_coordinates(k)
    q[sl.stop - 3:sl.stop] *= -1                               # the free corner's fibre r_z turned over
    body.set_initial_coordinates(q)
    mbs.Assemble()
    with pytest.raises(ElementInversionError, match=r"at t = [0-9.e+-]+ s: FNMC element \d+ inverted \(det F = "):
        solve_dynamic(mbs, default_settings(1e-3, 1e-3))


def test_locking_warnings_quote_a_bending_benchmark_not_this_models_error():
    """Issue 22.7: a coarse curved panel's warning quoted "19 % too stiff" as if it were the model's
    error, on a membrane-dominated panel within 0.1 % of the membrane solution. The warning stays,
    and says what its number is: a bending-dominated benchmark's error at this coarseness, which
    applies where loads bend the wall, not to membrane-dominated response; the advice is kept.
    The flat elements' and Poisson warnings say the same of their cantilever strip."""
    from exudyn_ancf_tri import cylindrical_panel
    mbs = exu.SystemContainer().AddSystem()
    with pytest.warns(LockingWarning) as record:
        add_plate(mbs, plate("FNMC", 0.4, 0.3, 0.005, nm=4, reference=cylindrical_panel(0.5)), STEEL)
    text = str(record[0].message)
    assert re.search(r"A bending-dominated benchmark of the shell obstacle course .*measured 0\.81 of the reference "
                     r"at this coarseness \(pinched cylinder 8x8", text)
    assert "no estimate of this model's" in text and "membrane-dominated response" in text
    assert "assumed-strain variant (FNMC-AS" in text                         # the advice stays
    with pytest.warns(LockingWarning) as record:
        add_plate(mbs, plate("TN1", 10.0, 1.0, 0.1, nm=20, ny=1), STEEL)
    assert re.search(r"the error of a bending-dominated benchmark \(a cantilever strip\) at this h/a, not an "
                     r"estimate of this model's.*use TN1Q, FNMC or SNQ", str(record[0].message))
    with pytest.warns(LockingWarning, match=r"bending-dominated response only, membrane response is not stiffened"):
        add_plate(mbs, plate("FNMC", 1.0, 1.0, 0.05, nm=1), SaintVenantKirchhoff(2.1e11, 0.3, 7800))
