"""Obstacles carried by an Exudyn rigid body (add_contact(..., rigid_body=b),
exudyn_ancf_tri.multibody.rigid_obstacles): the law in a moving frame equals the law with the
obstacle placed there in global axes, its jacobian (with the turning frame's velocity term) equals
finite differences, and in Exudyn a plate hitting a free rigid body keeps the total momentum while
the body is pushed away."""
import exudyn as exu
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid

from exudyn_ancf_tri import (Box, MeshKernels, Plane, PlaneStressCorrectedSVK, add_contact, add_plate, default_settings,
                             plate, solve_dynamic)
from exudyn_ancf_tri.kernels.contact import PenaltyContact, Pose, contact_points

LAW = PlaneStressCorrectedSVK(1e8, 0.3, 1000.0)


def _rotation(a, b):
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    return np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, cb, -sb], [0, sb, cb]])


def test_law_in_a_moving_frame_equals_the_obstacle_placed_in_global_axes():
    """A plane given in a rotated, shifted, translating frame: the forces equal those of the same plane
    in global axes with the point velocities taken relative to the frame; with a turning frame the
    jacobian df/dx, df/dv equals finite differences of the force."""
    mesh = plate("FNMC", 0.2, 0.2, 0.005, nm=1, origin=(0, 0, 0.0025))
    cp = contact_points(MeshKernels(mesh, LAW), "nodes+centroids")
    R, p = _rotation(0.3, 0.05), np.array([0.05, -0.02, 0.001])
    n_local = np.array([0.0, 0.05, 1.0]) / np.linalg.norm([0.0, 0.05, 1.0])
    local = Plane([0.0, 0.0, 0.0], n_local)
    rng = np.random.default_rng(4)
    q = mesh.q0 + 1e-4 * rng.standard_normal(mesh.n_coordinates)
    v = 0.05 * rng.standard_normal(mesh.n_coordinates)
    vel = np.array([0.0, 0.1, -0.2])
    moving = PenaltyContact(cp, local, 1e9, 3e4, 0.3, 2e-7, 1e-2, delta_d=2e-7)
    moving.pose = Pose(p, R, vel, np.zeros(3))
    fixed = PenaltyContact(cp, Plane(p, R @ n_local), 1e9, 3e4, 0.3, 2e-7, 1e-2, delta_d=2e-7)
    f_moving = moving.point_forces(q, v)
    f_fixed = fixed.point_forces(q, v)                              # same points, velocity not yet relative
    assert np.count_nonzero(np.abs(f_moving).sum(axis=1)) > 3
    rel = PenaltyContact(cp, Plane(p, R @ n_local), 1e9, 3e4, 0.3, 2e-7, 1e-2, delta_d=2e-7)
    rel.velocities = lambda v_: (fixed.W @ v_).reshape(-1, 3) - vel                # v - v_frame
    np.testing.assert_allclose(f_moving, rel.point_forces(q, v), rtol=0, atol=1e-12 * np.abs(f_moving).max())
    assert not np.allclose(f_moving, f_fixed)                       # the frame's velocity matters (damping, friction)
    moving.pose = Pose(p, R, vel, np.array([0.5, -0.3, 2.0]))      # turning: the velocity term in df/dx
    f, A, B = moving.point_forces(q, v, jacobian=True)
    eps, dx = 1e-7, rng.standard_normal(mesh.n_coordinates)
    fd = (moving.point_forces(q + eps * dx, v) - moving.point_forces(q - eps * dx, v)) / (2 * eps)
    Wdx = (moving.W @ dx).reshape(-1, 3)
    np.testing.assert_allclose(np.einsum("pij,pj->pi", A, Wdx), fd, rtol=0, atol=1e-6 * np.abs(fd).max())
    fdv = (moving.point_forces(q, v + eps * dx) - moving.point_forces(q, v - eps * dx)) / (2 * eps)
    np.testing.assert_allclose(np.einsum("pij,pj->pi", B, Wdx), fdv, rtol=0, atol=1e-6 * np.abs(fdv).max())


def _momentum_z(mbs, body, box):
    mesh = body.mesh
    t = np.zeros(mesh.n_coordinates)
    t[3 * np.asarray(mesh.offsets[:-1]) + 2] = 1.0
    plate_p = t @ (body.mass_matrix @ body.velocities())
    v_box = mbs.GetObjectOutputBody(box, exu.OutputVariableType.Velocity, [0, 0, 0])
    return plate_p, 0.5 * v_box[2]


def test_plate_hitting_a_free_rigid_body_keeps_the_momentum():
    """No gravity: a plate (0.2 x 0.2 x 0.005 m, 0.2 kg) moving down at 1 m/s onto the top face of a
    free 0.5 kg box carried by an Exudyn rigid body: through the impact the total momentum stays
    0.2 kg m/s to 1e-6, the box moves off downwards, the plate bounces back, and every step converges
    without step reduction."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.2, 0.2, 0.005, nm=1, origin=(0, 0, 0.0025 + 0.0005))
    body = add_plate(mbs, mesh, LAW)
    body.set_rigid_body_velocity([0.0, 0.0, -1.0])
    box = mbs.CreateRigidBody(inertia=InertiaCuboid(0.5 / (0.4 * 0.4 * 0.1), [0.4, 0.4, 0.1]),
                              referencePosition=[0.1, 0.1, -0.05])
    c = add_contact(body, Box([0, 0, 0], [0.2, 0.2, 0.05]), rigid_body=box)
    mbs.Assemble()
    p0 = sum(_momentum_z(mbs, body, box))
    assert p0 == pytest.approx(-0.2 * (1000 * 0.2 * 0.2 * 0.005 / 0.2), rel=1e-9)
    step = c.recommended_step()
    s = default_settings(0.004, step, solution_file=False)
    s.timeIntegration.adaptiveStep = False
    assert solve_dynamic(mbs, s, progress=False)
    plate_p, box_p = _momentum_z(mbs, body, box)
    assert plate_p + box_p == pytest.approx(p0, rel=1e-6)
    assert box_p < -0.05 and plate_p > p0 / 2                        # the box pushed down, the plate slowed / bounced
    with pytest.raises(ValueError, match="rigid_body"):
        add_contact(body, Box([0, 0, 0], [0.2, 0.2, 0.05]), rigid_body=c.object_number)
