"""Reactions (multibody/reactions.py): the force and moment a clamp, hinge, weld, prescribed motion or
spherical joint exerts on a plate, against statics, against the hub force of a spinning blade, and
the same after Exudyn's static and dynamic solvers (whose multipliers differ in sign)."""
import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid, InertiaCylinder

from exudyn_ancf_tri import (PlaneStressCorrectedSVK, add_clamp, add_hinge, add_plate, add_point_load,
                             add_prescribed_motion, add_reaction_sensor, add_weld, clamped_coordinates,
                             default_settings, nodes_on_segment, nodes_where, plate, reaction, solve_dynamic,
                             solve_static, start_from_static)

L, B, H = 0.5, 0.2, 0.01                 # steel cantilever plate, clamped at x = 0 (stiff: linear statics)
STEEL = PlaneStressCorrectedSVK(2.1e11, 0.3, 7800)
P = 1.0                                  # tip load [N], split over the two tip corners


def cantilever(hold, *, gravity=(0.0, 0.0, 0.0), tip_load=0.0):
    """(mbs, body, connection) of the plate held at its root edge by ``hold``, loaded, solved statically."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", L, B, H, nm=2, ny=1)
    body = add_plate(mbs, mesh, STEEL, gravity=gravity, locking_warning=False)
    root = nodes_on_segment(mesh, (0, 0, 0), (0, B, 0))
    if hold == "clamp":
        connection = add_clamp(body, root)
    elif hold == "fix_coordinates":
        connection = body.fix_coordinates(clamped_coordinates(mesh, root))
    elif hold == "prescribed":
        connection = add_prescribed_motion(body, root, lambda t: (np.zeros(3), np.eye(3)))
    else:                                                    # clamped to a rigid body held by a joint
        hub = mbs.CreateRigidBody(inertia=InertiaCuboid(1000.0, [0.1, 0.1, 0.1]), referencePosition=[-0.05, B / 2, 0],
                                  returnDict=True)["bodyNumber"]
        ground = mbs.AddObject(ei.ObjectGround())
        mbs.AddObject(ei.GenericJoint(markerNumbers=[
            mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=ground, localPosition=[-0.05, B / 2, 0])),
            mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=hub))], constrainedAxes=[1] * 6))
        connection = add_clamp(body, root, to=hub)
    if tip_load:
        for corner in ((L, 0, 0), (L, B, 0)):
            add_point_load(body, corner, [0, 0, -tip_load / 2])
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    return mbs, body, connection


@pytest.mark.parametrize("hold", ["clamp", "fix_coordinates", "prescribed", "rigid-body"])
def test_root_reaction_of_a_cantilever_under_a_tip_load_is_the_load_and_its_moment(hold):
    """F = (0, 0, P) and M = (0, -P L, 0) about the root centroid (the default point): measured
    relative errors 1e-15 and 3e-10 (the tip deflects by 1e-4 L)."""
    mbs, body, clamp = cantilever(hold, tip_load=P)
    F, M = reaction(mbs, clamp)
    np.testing.assert_allclose(F, [0, 0, P], rtol=0, atol=1e-9 * P)
    np.testing.assert_allclose(M, [0, -P * L, 0], rtol=0, atol=1e-7 * P * L)
    _, Mtip = reaction(mbs, clamp, about=body.coordinates()[body.mesh.position_indices[body.node_at((L, 0, 0))]])
    assert Mtip[1] == pytest.approx(0.0, abs=1e-6 * P * L)     # the moment arm is gone at the load


def test_root_reaction_of_a_cantilever_under_gravity_is_its_weight_and_q_l2_over_2():
    mbs, body, clamp = cantilever("clamp", gravity=(0, 0, -9.81))
    W = body.mass_properties()["mass"] * 9.81
    F, M = reaction(mbs, clamp)
    np.testing.assert_allclose(F, [0, 0, W], rtol=0, atol=1e-9 * W)
    assert M[1] == pytest.approx(-W * L / 2, rel=1e-6)        # measured 1.6e-7 (the sag shortens the arm)
    assert abs(M[0]) + abs(M[2]) < 1e-9 * W * L


def test_hinge_carries_no_moment_about_its_line_and_the_joints_share_the_weight():
    """A plate hinged at x = 0 and resting on a spherical joint at the tip middle: the two reactions
    sum to the weight, the hinge's moment about its own line is zero."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", L, B, H, nm=2, ny=1)
    body = add_plate(mbs, mesh, STEEL, gravity=[0, 0, -9.81], locking_warning=False)
    hinge = add_hinge(body, nodes_on_segment(mesh, (0, 0, 0), (0, B, 0)))
    joint = body.add_spherical_joint([L, B / 2, 0])
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    W = body.mass_properties()["mass"] * 9.81
    (Fh, Mh), (Fj, Mj) = reaction(mbs, hinge), reaction(mbs, joint)
    np.testing.assert_allclose(Fh + Fj, [0, 0, W], rtol=0, atol=1e-9 * W)
    assert Fh[2] == pytest.approx(W / 2, rel=1e-6) and Fj[2] == pytest.approx(W / 2, rel=1e-6)
    assert abs(Mh[1]) < 1e-9 * W * L                           # about the hinge line (its centroid on it)
    np.testing.assert_allclose(Mj, 0.0, atol=1e-12 * W * L)    # a joint about its own point
    # after SolveStatic Exudyn's joint force is the force on the plate (its marker 1)
    np.testing.assert_allclose(mbs.GetObjectOutput(joint, exu.OutputVariableType.Force), Fj, rtol=1e-12, atol=1e-12)


def test_revolute_support_reaction_and_about_a_point():
    """The paper's support (spherical joints at A1, A2) plus a tip joint: together the weight; the
    support's moment about its midpoint has no component along its axis."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", L, B, H, nm=2, ny=1)
    body = add_plate(mbs, mesh, STEEL, gravity=[0, 0, -9.81], locking_warning=False)
    support = body.add_revolute_support([0, 0, 0], [0, B, 0])
    tip = body.add_spherical_joint([L, B / 2, 0])
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    W = body.mass_properties()["mass"] * 9.81
    (Fs, Ms), (Ft, _) = reaction(mbs, support), reaction(mbs, tip)
    np.testing.assert_allclose(Fs + Ft, [0, 0, W], rtol=0, atol=1e-9 * W)
    assert abs(Ms[1]) < 1e-9 * W * L
    # about the far end: the support's force times the arm
    _, Mfar = reaction(mbs, support, about=[L, B / 2, 0])
    assert Mfar[1] == pytest.approx(Fs[2] * L, rel=1e-6)


def test_weld_between_two_plates_acts_opposite_on_each():
    """Plate a (clamped at x = 0) welded at x = L/2 to plate b, tip load P on b: the weld exerts
    (0, 0, P) and M_y = -P L / 2 on b (about the weld line), the opposite on a (the default side)."""
    mbs = exu.SystemContainer().AddSystem()
    ma, mb = plate("FNMC", L / 2, B, H, nm=1, ny=1), plate("FNMC", L / 2, B, H, nm=1, ny=1, origin=(L / 2, 0, 0))
    a = add_plate(mbs, ma, STEEL, locking_warning=False)
    b = add_plate(mbs, mb, STEEL, locking_warning=False)
    add_clamp(a, nodes_on_segment(ma, (0, 0, 0), (0, B, 0)))
    weld = add_weld(a, nodes_on_segment(ma, (L / 2, 0, 0), (L / 2, B, 0)), b)
    for corner in ((L, 0, 0), (L, B, 0)):
        add_point_load(b, corner, [0, 0, -P / 2])
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    (Fa, Ma), (Fb, Mb) = reaction(mbs, weld), reaction(mbs, weld, on=b)
    np.testing.assert_allclose(Fb, [0, 0, P], rtol=0, atol=1e-9 * P)
    np.testing.assert_allclose(Mb, [0, -P * L / 2, 0], rtol=0, atol=1e-7 * P * L)
    np.testing.assert_allclose(Fa, -Fb, rtol=0, atol=1e-12 * P)
    np.testing.assert_allclose(Ma, -Mb, rtol=0, atol=1e-12 * P * L)


def test_the_reaction_is_the_same_after_the_static_and_the_dynamic_solver():
    """Exudyn's multipliers change sign between SolveStatic and SolveDynamic (its joint force too);
    the reaction does not: a cantilever at rest at its static sag, run on, still carries its weight."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", L, B, H, nm=2, ny=1)
    body = add_plate(mbs, mesh, STEEL, gravity=[0, 0, -9.81], locking_warning=False)
    clamp = add_clamp(body, nodes_on_segment(mesh, (0, 0, 0), (0, B, 0)))
    joint = body.add_spherical_joint([L, B / 2, 0])
    sensor = add_reaction_sensor(mbs, clamp)
    mbs.Assemble()
    start_from_static(mbs, default_settings(1.0, 1.0))
    F0, M0 = reaction(mbs, clamp)
    raw = np.array(mbs.GetObjectOutput(joint, exu.OutputVariableType.Force))
    solve_dynamic(mbs, default_settings(0.01, 1e-3, solution_file=False))
    F1, M1 = reaction(mbs, clamp)
    np.testing.assert_allclose(F1, F0, rtol=1e-6, atol=1e-9 * np.abs(F0).max())
    np.testing.assert_allclose(M1, M0, rtol=1e-6, atol=1e-9 * np.abs(M0).max())
    np.testing.assert_allclose(mbs.GetObjectOutput(joint, exu.OutputVariableType.Force), -raw, rtol=1e-6,
                               atol=1e-9 * np.abs(raw).max())
    stored = mbs.GetSensorStoredData(sensor)
    assert stored.shape[1] == 7                                 # t, Fx, Fy, Fz, Mx, My, Mz
    np.testing.assert_allclose(stored[-1, 1:], [*F1, *M1], rtol=1e-9, atol=1e-12)
    assert F0[2] > 0                                            # it holds the plate up


def test_hub_force_of_a_spinning_blade_is_the_centripetal_force():
    """A blade clamped to a hub driven at a constant omega about z (no gravity): the clamp pulls the
    blade towards the axis with m omega^2 r_cm and needs no torque. Measured over the second half of
    0.1 s: 1.00005 of m omega^2 r_cm (the centrifugal stretch), spread 3e-4, tangential 0.007 N."""
    omega, r = 30.0, 0.1
    mbs = exu.SystemContainer().AddSystem()
    hub = mbs.CreateRigidBody(inertia=InertiaCylinder(7800.0, 0.02, r, axis=2), referencePosition=[0, 0, 0],
                              initialAngularVelocity=[0, 0, omega], nodeType=exu.NodeType.RotationRxyz,
                              returnDict=True)
    ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ei.NodePointGround()), coordinate=0))
    held = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=hub["nodeNumber"], coordinate=k)) for k in range(6)]
    for k in range(5):                                          # a revolute joint about z ...
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[ground, held[k]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[ground, held[5]],    # ... driven at omega
                                          offsetUserFunction=lambda mbs, t, item, offset: omega * t))
    mesh = plate("FNMC", 0.5, 0.2, 0.002, nm=2, ny=1, origin=(r, -0.1, 0))
    blade = add_plate(mbs, mesh, STEEL, locking_warning=False)
    clamp = add_clamp(blade, nodes_where(mesh, lambda X: np.isclose(X[:, 0], r)), to=hub["bodyNumber"])
    blade.set_rigid_body_velocity(omega0=[0, 0, omega])
    sensor = add_reaction_sensor(mbs, clamp, about=[0, 0, 0])
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.1, 5e-4, spectral_radius=0.8, solution_file=False))
    data = mbs.GetSensorStoredData(sensor)
    late = data[data[:, 0] >= 0.05]
    phi = omega * late[:, 0]
    radial = late[:, 1] * np.cos(phi) + late[:, 2] * np.sin(phi)
    tangential = -late[:, 1] * np.sin(phi) + late[:, 2] * np.cos(phi)
    mp = blade.mass_properties()
    centripetal = mp["mass"] * omega**2 * mp["centre_of_mass"][0]
    assert -radial.mean() == pytest.approx(centripetal, rel=0.01)
    assert radial.std() < 0.01 * centripetal
    assert abs(tangential.mean()) < 1e-3 * centripetal
    assert abs(late[:, 6].mean()) < 1e-3 * centripetal * r     # the torque about the axis


def test_what_is_not_a_connection_is_refused():
    mbs, body, clamp = cantilever("clamp", tip_load=P)
    with pytest.raises(ValueError, match="empty connection"):
        reaction(mbs, [])
    with pytest.raises(ValueError, match="does not exist"):
        reaction(mbs, [10**6])
    with pytest.raises(TypeError, match="object number"):
        reaction(mbs, "clamp")
    with pytest.raises(ValueError, match="reactions cover"):
        reaction(mbs, body.object_number)                       # the plate itself is no constraint
    with pytest.raises(ValueError, match="about must be a point"):
        reaction(mbs, clamp, about=[0, 0])
