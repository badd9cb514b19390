"""Clamps, hinge lines, welds and prescribed motion (exudyn_ancf_tri.multibody.connections)."""
import exudyn as exu
import exudyn.itemInterface as ei
import exudyn.rigidBodyUtilities as rbu
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid, RigidBodyInertia

from exudyn_ancf_tri import (Mesh, MeshKernels, SaintVenantKirchhoff, add_clamp, add_hinge, add_plate,
                             add_prescribed_motion, add_weld, default_settings, map_reference, plate,
                             solve_dynamic, solve_static)
from exudyn_ancf_tri.core.rotations import rotation, rotation_and_derivative
from exudyn_ancf_tri.multibody.connections import _Frame, _FrameConnector

NODE_TYPES = {"RigidBodyEP": exu.NodeType.RotationEulerParameters,
              "RigidBodyRotVecLG": exu.NodeType.RotationRotationVector,
              "RigidBodyRxyz": exu.NodeType.RotationRxyz}
EXUDYN_R = {"RigidBodyEP": rbu.EulerParameters2RotationMatrix,
            "RigidBodyRotVecLG": rbu.RotationVector2RotationMatrix,
            "RigidBodyRxyz": rbu.RotXYZ2RotationMatrix}


def _theta(kind, rng):
    if kind == "RigidBodyEP":
        e = rng.normal(size=4)
        return e / np.linalg.norm(e)
    return rng.normal(size=3)


@pytest.mark.parametrize("kind", sorted(NODE_TYPES))
def test_rotation_parametrizations_match_exudyn_and_differentiate(kind):
    rng = np.random.default_rng(3)
    for _ in range(3):
        th = _theta(kind, rng)
        R, dR = rotation_and_derivative(kind, th)
        np.testing.assert_allclose(R, EXUDYN_R[kind](th), atol=1e-14)
        h = 1e-6
        for k in range(len(th)):
            e = np.zeros(len(th)); e[k] = h
            fd = (rotation(kind, th + e) - rotation(kind, th - e)) / (2 * h)
            np.testing.assert_allclose(dR[k], fd, atol=1e-8)
    if kind != "RigidBodyEP":          # the rotation vector's series branch at 0
        R, dR = rotation_and_derivative(kind, np.zeros(3))
        np.testing.assert_allclose(R, np.eye(3), atol=0)
        W = [np.cross(np.eye(3)[k], np.eye(3)) for k in range(3)]      # d R / d theta_k = skew(e_k) at 0
        np.testing.assert_allclose(dR, -np.array(W), atol=1e-14)


@pytest.mark.parametrize("kind", sorted(NODE_TYPES))
def test_frame_connector_jacobian_is_the_derivative(kind):
    """The constraint's jacobian (frame and node parts) against central differences."""
    rng = np.random.default_rng(7)
    mbs = exu.SystemContainer().AddSystem()
    n = 7 if kind == "RigidBodyEP" else 6
    frame = _Frame(mbs, kind, n, None, rng.normal(size=3), rotation(kind, _theta(kind, rng)))
    A = rng.normal(size=(6, 9))
    conn = _FrameConnector(frame, A, rng.normal(size=(2, 3)), with_position=True)
    q = np.r_[rng.normal(size=3), _theta(kind, rng), rng.normal(size=9)]
    J = conn.jacobian(mbs, 0.0, 0, q, q * 0, False)
    h = 1e-6
    fd = np.stack([(conn.constraint(mbs, 0, 0, q + h * e, q * 0, False) - conn.constraint(mbs, 0, 0, q - h * e, q * 0, False))
                   / (2 * h) for e in np.eye(len(q))], axis=1)
    np.testing.assert_allclose(J, fd, atol=1e-8)
    assert np.abs(J[:, :3]).max() > 0.5 and np.abs(J[:, 3:n]).max() > 0.1   # both blocks really tested


# ------------------------------------------------------------------ hub + plate
HUB_SIZE, HUB_RHO = [0.2, 0.2, 0.05], 7800.0


def _blade(E, nodal=1):
    mesh = plate("FNMC", 0.3, 0.1, 0.01, nm=nodal, ny=1, pattern="symmetric")
    mesh.straight[:, 0] += 0.1                       # root at the hub radius 0.1 m
    mesh.q0[mesh.position_indices[:, 0]] += 0.1
    return mesh, SaintVenantKirchhoff(E, 0.3, 7800)


def _hub_system(node_type, flexible, torque=5.0, E=2.1e12, R0=np.eye(3)):
    mbs = exu.SystemContainer().AddSystem()
    mesh, mat = _blade(E)
    inertia = InertiaCuboid(HUB_RHO, HUB_SIZE)
    if not flexible:                                 # one rigid body: hub + the blade's inertia
        mp = MeshKernels(mesh, mat).mass_properties()
        inertia = inertia + RigidBodyInertia(mass=mp["mass"], inertiaTensor=mp["inertia"],
                                             com=mp["centre_of_mass"], inertiaTensorAtCOM=True)
    hub = mbs.CreateRigidBody(inertia=inertia, referencePosition=[0, 0, 0], initialRotationMatrix=R0,
                              nodeType=node_type, returnDict=True)
    ground = mbs.AddObject(ei.ObjectGround())
    mbs.CreateRevoluteJoint(itemNumbers=[ground, hub["bodyNumber"]], position=[0, 0, 0], axis=[0, 0, 1])
    ramp = lambda t: np.sin(0.5 * np.pi * min(t / 0.05, 1.0)) ** 2     # smooth start: no shock to the blade
    mbs.CreateTorque(itemNumber=hub["bodyNumber"], loadVector=[0, 0, torque],
                     loadVectorUserFunction=lambda mbs, t, load: [0, 0, torque * ramp(t)])
    sensor = [mbs.AddSensor(ei.SensorNode(nodeNumber=hub["nodeNumber"], storeInternal=True, outputVariableType=v))
              for v in (exu.OutputVariableType.AngularVelocity, exu.OutputVariableType.Rotation)]
    body = None
    if flexible:
        body = add_plate(mbs, mesh, mat)
        add_clamp(body, np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.1)), to=hub["bodyNumber"])
    mbs.Assemble()
    return mbs, sensor, hub, body


@pytest.mark.parametrize("kind", ["RigidBodyEP", "RigidBodyRotVecLG"])
def test_stiff_plate_clamped_to_hub_moves_as_one_rigid_body(kind):
    """Hub + stiff blade driven by a torque: angular velocity and angle histories equal to one
    rigid body with the combined inertia, so the clamp transmits the moment."""
    hist = {}
    for flexible in (False, True):
        mbs, sensor, _, _ = _hub_system(NODE_TYPES[kind], flexible)
        solve_dynamic(mbs, default_settings(0.2, 5e-4, spectral_radius=0.9))
        hist[flexible] = [np.asarray(mbs.GetSensorStoredData(s))[:, 3] for s in sensor]
    (w_rigid, a_rigid), (w_flex, a_flex) = hist[False], hist[True]
    assert a_rigid[-1] > 0.1                          # rad
    # the stiff blade's own elastic lag: angle measured 1.3e-7 (EP) / 1.5e-7 (RotVecLG) relative,
    # angular velocity 4.0e-7 (EP) / 3.5e-5 (RotVecLG: its Lie-group step differs from the
    # rigid body's); bounds ~3x
    assert np.abs(a_flex - a_rigid).max() < 5e-7 * np.abs(a_rigid).max()
    assert w_rigid[-1] > 1.0                          # it spun up (rad/s)
    hub_only = 5.0 * (0.2 - 0.025) / InertiaCuboid(HUB_RHO, HUB_SIZE).Inertia()[2, 2]
    assert w_rigid[-1] < 0.5 * hub_only               # the blade's inertia matters (a lot)
    w_bound = {"RigidBodyEP": 1.5e-6, "RigidBodyRotVecLG": 1e-4}[kind]
    assert np.abs(w_flex - w_rigid).max() < w_bound * np.abs(w_rigid).max()


def test_clamped_nodes_follow_the_hub_exactly():
    """After a spin-up with a flexible blade: r = p + R x and g = R a at every clamped node, x and a
    taken in the hub frame at its initial rotation R0 (here not the identity)."""
    c, s_ = np.cos(0.4), np.sin(0.4)
    R0 = np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1.0]])          # about the spin axis: same joint
    mbs, _, hub, body = _hub_system(NODE_TYPES["RigidBodyEP"], True, torque=20.0, E=2.1e9, R0=R0)
    solve_dynamic(mbs, default_settings(0.1, 1e-3, spectral_radius=0.9))
    R = np.asarray(mbs.GetNodeOutput(hub["nodeNumber"], exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
    p = np.asarray(mbs.GetNodeOutput(hub["nodeNumber"], exu.OutputVariableType.Position))
    R = R @ R0.T                                      # rotation since the start
    assert np.arccos(R[0, 0]) > 0.05                  # it turned
    q, mesh = body.coordinates(), body.mesh
    root = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.1))
    tip = mesh.node_at([0.4, 0.0, 0.0])
    for k in root:
        ref = mesh.q0[mesh.node_coordinates(k)].reshape(-1, 3)
        cur = q[mesh.node_coordinates(k)].reshape(-1, 3)
        np.testing.assert_allclose(cur[0], p + R @ ref[0], atol=1e-10)
        np.testing.assert_allclose(cur[1:], ref[1:] @ R.T, atol=1e-10)
    # the blade itself deformed (bent back against the spin-up): the tip is off the rigid motion
    tip_ref = mesh.q0[mesh.position_indices[tip]]
    assert np.linalg.norm(q[mesh.position_indices[tip]] - (p + R @ tip_ref)) > 1e-5


# ------------------------------------------------------------------ welds
def _l_shape_points(n=2):
    """Two 1 x 0.5 panels folded at x = 1: A horizontal, B vertical (z up), (n+1) x 3 nodes each."""
    xs, ys = np.linspace(0, 1, n + 1), np.linspace(0, 0.5, 3)
    a = np.array([[x, y, 0.0] for y in ys for x in xs])
    zs = np.linspace(0, 0.5, n + 1)[1:]
    b = np.array([[1.0, y, z] for y in ys for z in zs])
    return a, b, xs, ys, zs


def _grid_cells(nx, ny, index):
    cells = []
    for j in range(ny):
        for i in range(nx):
            p00, p10, p11, p01 = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            cells += [[p00, p10, p11], [p00, p11, p01]]
    return np.array(cells)


def _static_tip(bodies, clamp_body, tip_body, tip_point):
    mbs = clamp_body.mbs
    X = clamp_body.mesh.straight
    add_clamp(clamp_body, np.flatnonzero(np.isclose(X[:, 0], 0.0)))
    mbs.Assemble()
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 2
    assert solve_static(mbs, s)
    k = tip_body.mesh.node_at(tip_point)
    return tip_body.coordinates()[tip_body.mesh.position_indices[k]]


@pytest.mark.parametrize("mapped", [False, True], ids=["faceted", "mapped-reference"])
def test_weld_equals_one_mesh_with_shared_fold_nodes(mapped):
    """An L-shaped fold under gravity, clamped at x = 0: two meshes welded along the fold give
    the same static answer as one mesh sharing the fold nodes (G = I for a faceted B; G = J0b
    for B meshed flat and folded by its reference map)."""
    a, b, xs, ys, zs = _l_shape_points()
    mat, g = SaintVenantKirchhoff(2.1e8, 0.3, 7800), [0, 0, -9.81]
    n = len(xs) - 1
    # one mesh: A's nodes, then B's above the fold
    pts = np.vstack([a, b])
    ia = lambda i, j: j * (n + 1) + i
    ib = lambda i, j: ia(n, j) if i == 0 else len(a) + j * n + (i - 1)
    cells = np.vstack([_grid_cells(n, 2, ia), _grid_cells(n, 2, lambda i, j: ib(i, j))])
    one = Mesh.from_arrays(pts, cells, "FNMC", 0.02)
    mbs1 = exu.SystemContainer().AddSystem()
    b1 = add_plate(mbs1, one, mat, gravity=g)
    tip_ref = _static_tip([b1], b1, b1, [1.0, 0.5, 0.5])
    # two meshes
    mA = Mesh.from_arrays(a, _grid_cells(n, 2, ia), "FNMC", 0.02)
    if mapped:      # B flat in 1 <= x <= 1.5, folded up by X(x, y) = (1, y, x - 1)
        bf = np.array([[1.0 + z, y, 0.0] for y in ys for z in np.r_[0.0, zs]])
        ibf = lambda i, j: j * (n + 1) + i
        mB = Mesh.from_arrays(bf, _grid_cells(n, 2, ibf), "FNMC", 0.02)
        one_ = np.ones(3)

        def fold(xy):
            x, y = xy[:, 0], xy[:, 1]
            X = np.stack([np.ones_like(x), y, x - 1.0], axis=-1)
            return X, np.tile([0.0, 0.0, 1.0], (len(x), 1)), np.tile([0.0, 1.0, 0.0], (len(x), 1))
        mB.q0 = map_reference(mB, fold)
        tip_b = [1.5, 0.5, 0.0]
        del one_
    else:
        bb = np.vstack([a[[ia(n, j) for j in range(3)]], b])
        ibb = lambda i, j: j if i == 0 else 3 + j * n + (i - 1)
        mB = Mesh.from_arrays(bb, _grid_cells(n, 2, ibb), "FNMC", 0.02)
        tip_b = [1.0, 0.5, 0.5]
    mbs2 = exu.SystemContainer().AddSystem()
    pA, pB = add_plate(mbs2, mA, mat, gravity=g), add_plate(mbs2, mB, mat, gravity=g)
    fold_nodes = np.flatnonzero(np.isclose(mA.straight[:, 0], 1.0))
    assert len(add_weld(pA, fold_nodes, pB)) == 2 * len(fold_nodes)
    tip = _static_tip([pA, pB], pA, pB, tip_b)
    sag = tip_ref - np.array([1.0, 0.5, 0.5])
    assert np.linalg.norm(sag) > 1e-3                    # it deformed (m)
    np.testing.assert_allclose(tip, tip_ref, atol=1e-8 * np.linalg.norm(sag))


# ------------------------------------------------------------------ hinges
def _hinged_plate(E=2.1e11, h=0.01, end_time=0.3):
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.4, 0.2, h, nm=1, ny=1, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E, 0.3, 7800), gravity=[0, 0, -9.81])
    edge = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.0))
    return mbs, mesh, body, edge


def test_hinge_to_ground_swings_like_a_rigid_compound_pendulum():
    """A stiff plate on a hinge line along y at x = 0 falls like the rigid plate on a revolute joint."""
    mbs, mesh, body, edge = _hinged_plate()
    add_hinge(body, edge, axis=[0, 1, 0])
    s_tip = body.add_position_sensor([0.4, 0.0, 0.0])
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.3, 5e-4, spectral_radius=0.9))
    tip = np.asarray(mbs.GetSensorStoredData(s_tip))
    # rigid reference: the same plate as ObjectRigidBody on a revolute joint about the y axis
    mbs2 = exu.SystemContainer().AddSystem()
    mp = body.kernels.mass_properties()
    rb = mbs2.CreateRigidBody(inertia=RigidBodyInertia(mass=mp["mass"], inertiaTensor=mp["inertia"],
                                                       com=[0, 0, 0], inertiaTensorAtCOM=True),
                              referencePosition=mp["centre_of_mass"], gravity=[0, 0, -9.81], returnDict=True)
    mbs2.CreateRevoluteJoint(itemNumbers=[mbs2.AddObject(ei.ObjectGround()), rb["bodyNumber"]],
                             position=[0, 0, 0], axis=[0, 1, 0])
    local = np.array([0.4, 0.0, 0.0]) - mp["centre_of_mass"]
    s2 = mbs2.AddSensor(ei.SensorBody(bodyNumber=rb["bodyNumber"], localPosition=list(local), storeInternal=True,
                                      outputVariableType=exu.OutputVariableType.Position))
    mbs2.Assemble()
    solve_dynamic(mbs2, default_settings(0.3, 5e-4, spectral_radius=0.9))
    ref = np.asarray(mbs2.GetSensorStoredData(s2))
    assert ref[-1, 3] < -0.15                         # it fell a long way (m)
    np.testing.assert_allclose(tip[:, 1:], ref[:, 1:], atol=2e-4 * 0.4)
    q = body.coordinates()
    np.testing.assert_allclose(q[mesh.position_indices[edge]], mesh.q0[mesh.position_indices[edge]], atol=1e-10)


def test_plate_to_plate_hinge_keeps_the_line_and_lets_the_panels_fold():
    """Two panels: A hinged to ground at x = 0, B hinged to A along x = 0.4. The hinge nodes stay
    together and B turns relative to A; energy is conserved (no numerical damping)."""
    mbs = exu.SystemContainer().AddSystem()
    mat = SaintVenantKirchhoff(2.1e9, 0.3, 7800)
    mA = plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1, pattern="symmetric")
    mB = plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1, pattern="symmetric")
    mB.straight[:, 0] += 0.4
    mB.q0[mB.position_indices[:, 0]] += 0.4
    A, B = add_plate(mbs, mA, mat, gravity=[0, 0, -9.81]), add_plate(mbs, mB, mat, gravity=[0, 0, -9.81])
    add_hinge(A, np.flatnonzero(np.isclose(mA.straight[:, 0], 0.0)), axis=[0, 1, 0])
    line = np.flatnonzero(np.isclose(mA.straight[:, 0], 0.4))
    add_hinge(A, line, B)
    eA, eB = A.add_energy_sensor(), B.add_energy_sensor()
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.3, 5e-4, spectral_radius=1.0))
    qA, qB = A.coordinates(), B.coordinates()
    partners = [mB.node_at(mA.straight[k]) for k in line]
    gap = np.linalg.norm(qA[mA.position_indices[line]] - qB[mB.position_indices[partners]], axis=1)
    assert gap.max() < 1e-10
    # relative rotation about the line: angle between the panels' normals at the hinge
    nA = qA[[mA.coordinate_index(line[0], "r_z", c) for c in "xyz"]]
    nB = qB[[mB.coordinate_index(partners[0], "r_z", c) for c in "xyz"]]
    fold = np.arccos(nA @ nB / np.linalg.norm(nA) / np.linalg.norm(nB))
    assert fold > 0.2                                   # rad: it folded
    en = np.asarray(mbs.GetSensorStoredData(eA))[:, 1:] + np.asarray(mbs.GetSensorStoredData(eB))[:, 1:]
    total = en.sum(axis=1)
    assert en[:, 0].max() > 1.0
    assert np.abs(total - total[0]).max() < 1e-5 * en[:, 0].max()     # time-step error, measured 2.4e-6


# ------------------------------------------------------------------ prescribed motion
def test_prescribed_rotation_drives_the_root_exactly():
    mbs, mesh, body, edge = _hinged_plate(E=2.1e9)
    phi = lambda t: 2.0 * t ** 2                      # rad, about the z axis through the origin
    Rz = lambda a: np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])
    add_prescribed_motion(body, edge, lambda t: (np.zeros(3), Rz(phi(t))), centre=[0, 0, 0])
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.2, 1e-3, spectral_radius=0.9))
    R, q = Rz(phi(0.2)), body.coordinates()
    for k in edge:
        ref = mesh.q0[mesh.node_coordinates(k)].reshape(-1, 3)
        np.testing.assert_allclose(q[mesh.node_coordinates(k)].reshape(-1, 3), ref @ R.T, atol=1e-10)
    tip = q[mesh.position_indices[mesh.node_at([0.4, 0.2, 0.0])]]
    assert np.arctan2(tip[1], tip[0]) > np.arctan2(0.2, 0.4) + 0.05   # the blade went round


# ------------------------------------------------------------------ bad input
def test_connections_refuse_bad_input():
    mbs, mesh, body, edge = _hinged_plate()
    with pytest.raises(ValueError, match="empty node set"):
        add_clamp(body, [])
    with pytest.raises(ValueError, match=r"node\(s\) \[999\] do not exist"):
        add_clamp(body, [999])
    with pytest.raises(ValueError, match="no node at"):
        add_clamp(body, np.array([[5.0, 5.0, 0.0]]))
    add_clamp(body, edge[:1])
    with pytest.raises(ValueError, match=f"node {edge[0]} is already connected by clamp"):
        add_hinge(body, edge, axis=[0, 1, 0])
    body.fix_coordinates([mesh.coordinate_index(edge[1], "r", "z")])
    with pytest.raises(ValueError, match=f"coordinates .* of node {edge[1]} are fixed by fix_coordinates"):
        add_clamp(body, edge[1:2])
    other = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.4))
    corner = [mesh.node_at([0.2, 0.1, 0.0]), mesh.node_at([0.4, 0.0, 0.0])]
    with pytest.raises(ValueError, match="off the hinge line"):
        add_hinge(body, corner + [mesh.node_at([0.4, 0.2, 0.0])])
    with pytest.raises(ValueError, match=r"motion\(0\) must be"):
        add_prescribed_motion(body, other, lambda t: (np.ones(3), np.eye(3)))
    with pytest.raises(ValueError, match="must return a finite displacement"):
        add_prescribed_motion(body, other, lambda t: (np.zeros(2), np.eye(3)))
    n2 = mbs.AddNode(ei.NodeRigidBody2D(referenceCoordinates=[0, 0, 0]))
    rb2 = mbs.AddObject(ei.ObjectRigidBody2D(nodeNumber=n2, mass=1.0, inertia=1.0))
    with pytest.raises(ValueError, match="RigidBody2D"):
        add_clamp(body, other, to=rb2)
    mesh2 = plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1)
    mesh2.straight[:, 2] += 1.0
    mesh2.q0[mesh2.position_indices[:, 2]] += 1.0
    far = add_plate(mbs, mesh2, SaintVenantKirchhoff(2.1e9, 0.3, 7800))
    with pytest.raises(ValueError, match="has no node of the other plate at its reference position"):
        add_weld(body, other, far)


def test_fold_read_from_a_file_is_welded_like_shared_nodes(tmp_path):
    """The same L-fold written to a VTU and read with faceted=True gives the one-mesh answer;
    without it the file is refused (not a graph over a plane) with a pointer to the option."""
    import meshio
    from exudyn_ancf_tri import read_mesh
    a, b, xs, ys, zs = _l_shape_points()
    n = len(xs) - 1
    ia = lambda i, j: j * (n + 1) + i
    ib = lambda i, j: ia(n, j) if i == 0 else len(a) + j * n + (i - 1)
    pts = np.vstack([a, b])
    cells = np.vstack([_grid_cells(n, 2, ia), _grid_cells(n, 2, ib)])
    path = tmp_path / "fold.vtu"
    meshio.write(str(path), meshio.Mesh(pts, [("triangle", cells)]))
    with pytest.raises(ValueError, match="faceted=True"):
        read_mesh(path, "FNMC", 0.02)
    mat, g, tips = SaintVenantKirchhoff(2.1e8, 0.3, 7800), [0, 0, -9.81], []
    for mesh in (read_mesh(path, "FNMC", 0.02, faceted=True), Mesh.from_arrays(pts, cells, "FNMC", 0.02)):
        mbs = exu.SystemContainer().AddSystem()
        body = add_plate(mbs, mesh, mat, gravity=g)
        tips.append(_static_tip([body], body, body, [1.0, 0.5, 0.5]))
    assert np.linalg.norm(tips[1] - [1.0, 0.5, 0.5]) > 1e-3
    np.testing.assert_allclose(tips[0], tips[1], atol=1e-12)


def test_spherical_joint_to_another_plate_and_to_a_rotated_rigid_body():
    """body= takes a PlateBody (was KeyError 'nodeNumber') and a rigid body whose initial rotation
    is not the identity (the joint starts closed, in the body frame)."""
    mbs = exu.SystemContainer().AddSystem()
    mat = SaintVenantKirchhoff(2.1e8, 0.3, 7800)
    A = add_plate(mbs, plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1), mat, gravity=[0, 0, -9.81])
    B = add_plate(mbs, plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1, origin=(0.4, 0, 0)), mat, gravity=[0, 0, -9.81])
    c, s_ = np.cos(0.7), np.sin(0.7)
    link = mbs.CreateRigidBody(inertia=InertiaCuboid(7800, [0.1, 0.1, 0.1]), referencePosition=[-0.1, 0.0, 0.0],
                               initialRotationMatrix=np.array([[c, 0, s_], [0, 1.0, 0], [-s_, 0, c]]),
                               gravity=[0, 0, -9.81])          # turned about the joint axis y
    mbs.CreateRevoluteJoint(itemNumbers=[mbs.CreateGround(), link], position=[-0.1, 0, 0], axis=[0, 1, 0])
    A.add_spherical_joint([0, 0, 0], body=link)
    A.add_spherical_joint([0, 0.2, 0], body=link)
    joints = [A.add_spherical_joint([0.4, 0.0, 0.0], body=B), A.add_spherical_joint([0.4, 0.2, 0.0], body=B)]
    with pytest.raises(ValueError, match="lies in no element of the straight mesh"):
        A.add_spherical_joint([0.2, 0.1, 0.0], body=B)
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.2, 1e-3, spectral_radius=0.9))
    qA, qB = A.coordinates(), B.coordinates()
    for p in ([0.4, 0.0, 0.0], [0.4, 0.2, 0.0]):
        rA = qA[A.mesh.position_indices[A.mesh.node_at(p)]]
        rB = qB[B.mesh.position_indices[B.mesh.node_at(p)]]
        assert np.linalg.norm(rA - rB) < 1e-10
    assert qB[B.mesh.position_indices[B.mesh.node_at([0.8, 0, 0])]][2] < -0.1     # it swung down
    rA0 = qA[A.mesh.position_indices[A.mesh.node_at([0, 0, 0])]]
    r_link = np.asarray(mbs.GetObjectOutputBody(link, exu.OutputVariableType.Position,
                                                list(np.array([[c, 0, -s_], [0, 1.0, 0], [s_, 0, c]]) @ [0.1, 0, 0])))
    assert np.linalg.norm(rA0 - r_link) < 1e-10 and len(joints) == 2


def test_a_held_corner_can_also_lead_a_plate_to_plate_hinge_and_refusals_leave_nothing_behind():
    """A's corner on the root hinge may lead the panel hinge to B (only B's partner must be free);
    a refused weld adds no items and leaves no claim, so the corrected call goes through."""
    mbs = exu.SystemContainer().AddSystem()
    mat = SaintVenantKirchhoff(2.1e9, 0.3, 7800)
    A = add_plate(mbs, plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1), mat, gravity=[0, 0, -9.81])
    B = add_plate(mbs, plate("FNMC", 0.4, 0.2, 0.01, nm=1, ny=1, origin=(0, 0.2, 0)), mat, gravity=[0, 0, -9.81])
    root = np.flatnonzero(np.isclose(A.mesh.straight[:, 0], 0.0))
    line = np.flatnonzero(np.isclose(A.mesh.straight[:, 1], 0.2))
    add_hinge(A, root, axis=[0, 1, 0])
    corner_B = B.mesh.node_at([0.4, 0.2, 0.0])
    add_clamp(B, [corner_B])
    count = lambda: (mbs.systemData.NumberOfObjects(), mbs.systemData.NumberOfNodes(), mbs.systemData.NumberOfMarkers())
    before = count()
    with pytest.raises(ValueError, match=f"node {corner_B} is already connected by clamp"):
        add_weld(A, line, B)
    with pytest.raises(ValueError, match="off the hinge line"):
        add_hinge(A, [A.mesh.node_at([0.2, 0.1, 0.0]), A.mesh.node_at([0.4, 0.0, 0.0]), A.mesh.node_at([0.4, 0.2, 0.0])])
    assert count() == before
    keep = [k for k in line if not np.allclose(A.mesh.straight[k], [0.4, 0.2, 0.0])]
    add_hinge(A, keep, B, axis=[1, 0, 0])               # includes the corner (0, 0.2) on the root hinge
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.1, 1e-3, spectral_radius=0.9))
    qA, qB = A.coordinates(), B.coordinates()
    for k in keep:
        j = B.mesh.node_at(A.mesh.straight[k])
        assert np.linalg.norm(qA[A.mesh.position_indices[k]] - qB[B.mesh.position_indices[j]]) < 1e-10


def _sheared(xy):
    """Flat but sheared stress-free reference X = (x + 0.3 y, y, 0): J0 is not orthogonal, so a
    line direction s and J0^-1 s differ (on J0 = I, the plates of the other tests, they agree)."""
    x, y = xy[:, 0], xy[:, 1]
    return np.c_[x + 0.3 * y, y, 0 * x], np.c_[1 + 0 * x, 0 * x, 0 * x], np.c_[0.3 + 0 * x, 1 + 0 * x, 0 * x]


def _connector_residuals(mbs, mesh, connectors, t, R, position):
    """Largest |residual| of the connectors' own constraint callbacks (frame connectors of
    connections.py: ground or prescribed frames, no frame coordinates) at time t when every
    connected node has the position ``position(X)`` (X: its reference position) and the
    gradient vectors g = R g0."""
    out = []
    for c in connectors:
        obj = mbs.GetObject(c)
        fn = obj["constraintUserFunction"]["function"]
        k = int(obj["name"].split("node ")[1].split()[0])
        block = mesh.q0[mesh.node_coordinates(k)].reshape(-1, 3)
        q = position(block[0]) if obj["name"].endswith("position") else (block[1:] @ R.T).ravel()
        out.append(np.asarray(fn(mbs, t, c, list(q), [0.0] * len(q), False)))
    return np.abs(np.concatenate(out)).max()


def test_hinge_line_lets_a_sheared_reference_turn_about_the_line():
    """Mutant conn-hinge-line-coefficients (hinge coefficients J0 s instead of J0^-1 s): a rigid
    rotation about the hinge line satisfies every hinge equation; a rotation about another axis
    does not. The equations are evaluated through the connectors' own callbacks at the rotated
    nodal coordinates (positions on the line unchanged, gradient vectors g -> R g); both are
    exact, so the tolerance is round-off."""
    from exudyn_ancf_tri import add_hinge
    from tests.conftest import rotation
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=1, reference=_sheared)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    line = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.0))
    cons = add_hinge(body, line)
    s = np.array([0.3, 1.0, 0.0]) / np.hypot(0.3, 1.0)             # the line in the reference
    same = lambda X: X                                             # the line's nodes stay
    assert _connector_residuals(mbs, mesh, cons, 0.0, rotation(s, 0.7), same) < 1e-12
    assert _connector_residuals(mbs, mesh, cons, 0.0, rotation([0, 0, 1], 0.7), same) > 0.1   # it can tell


def test_prescribed_motion_turns_the_nodes_about_their_centroid():
    """Mutant conn-prescribed-centre-dropped (the driven frame's origin d - R c instead of
    c + d - R c): with the default centre, the nodes' centroid c (here 0.41 m from the origin,
    where the existing test puts its centre), r = c + d(t) + R(t) (X - c) and g = R(t) g0 satisfy
    every connector exactly (round-off tolerance), and the frame about the origin does not."""
    from exudyn_ancf_tri import add_prescribed_motion
    from tests.conftest import rotation
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.4, 0.2, 0.01, nm=1, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    edge = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.4))
    c = mesh.straight[edge].mean(axis=0)
    motion = lambda t: (np.array([0.0, 0.02, 0.05]) * t, rotation([0.2, 0.1, 1.0], 0.8 * t))
    cons = add_prescribed_motion(body, edge, motion)
    d, R = motion(0.5)
    assert _connector_residuals(mbs, mesh, cons, 0.5, R, lambda X: c + d + R @ (X - c)) < 1e-12
    assert _connector_residuals(mbs, mesh, cons, 0.5, R, lambda X: d + R @ X) > 0.05      # it can tell


def _weld_residual(mbs, welds, A, B, R):
    """Largest |residual| of native linear weld connectors (Exudyn's form scalingMarker1 q1 -
    scalingMarker0 q0 - offset = 0, the connectors' own parameters) when both plates' nodes
    are turned rigidly: positions R X, gradients R g."""
    worst = 0.0
    for c in welds:
        obj = mbs.GetObject(c)
        a, b = (int(v) for v in obj["name"].split("node ")[1].split()[0:3:2])
        pos = obj["name"].endswith("position")
        qa = A.mesh.q0[A.mesh.node_coordinates(a)].reshape(-1, 3) @ R.T
        qb = B.mesh.q0[B.mesh.node_coordinates(b)].reshape(-1, 3) @ R.T
        qa, qb = (qa[0], qb[0]) if pos else (qa[1:].ravel(), qb[1:].ravel())
        res = (np.asarray(obj["scalingMarker1"]) @ qb - np.asarray(obj["scalingMarker0"]) @ qa
               - np.asarray(obj["offset"]))
        worst = max(worst, np.abs(res).max())
    return worst


def _welded_pair(gap=0.0):
    """Two FNMC plates on the sheared reference, B's straight mesh moved by (0.5 + gap, 0, 0),
    welded along their common edge x = 0.5."""
    from exudyn_ancf_tri import add_weld
    mbs = exu.SystemContainer().AddSystem()
    law = SaintVenantKirchhoff(2.1e9, 0.0, 7800.0)
    A = add_plate(mbs, plate("FNMC", 0.5, 0.4, 0.01, nm=1, reference=_sheared), law)
    B = add_plate(mbs, plate("FNMC", 0.5, 0.4, 0.01, nm=1, reference=_sheared, origin=(0.5 + gap, 0.0, 0.0)), law)
    edge = np.flatnonzero(np.isclose(A.mesh.straight[:, 0], 0.5))
    welds = add_weld(A, edge, B)
    assert len(welds) == 2 * len(edge)
    return mbs, A, B, welds


def test_weld_on_a_sheared_reference_holds_in_a_rigid_rotation():
    """Mutant conn-weld-map-transposed (the weld's gradient map G from J0a^T instead of J0a,
    the same where J0a is symmetric, e.g. on the global axes of the other tests): two plates
    on one sheared reference X = (x + 0.3 y, y, 0) welded along their common edge must satisfy
    every weld equation when both turn rigidly together. Exact, round-off tolerance."""
    from tests.conftest import rotation
    mbs, A, B, welds = _welded_pair()
    assert _weld_residual(mbs, welds, A, B, rotation([0.3, -0.5, 1.0], 0.9)) < 1e-12


def test_weld_between_nodes_a_hair_apart_starts_satisfied():
    """Mutant conn-linear-offset-sign (the linear connector's offset c = -(S0 q0 + S1 q1) of the
    reference with the wrong sign): partners are found within 1e-9 of the size, so two nodes
    3e-10 m apart are welded; the reference, and a rigid turn keeping the offset, must satisfy
    the equations exactly at the reference (the system starts consistent; round-off of 1 m
    sized coordinates: 1e-16). The mutant leaves 6e-10 m."""
    mbs, A, B, welds = _welded_pair(gap=3e-10)
    assert _weld_residual(mbs, welds, A, B, np.eye(3)) < 1e-13
