"""Rigid against flexible bodies in Exudyn: the stiff pendulum, energy, inertia, statics,
eigenvalues, the rigid-flexible double pendulum, loud failures and explicit integration."""
import json

import exudyn as exu
import numpy as np
import pytest
import scipy.linalg as sla

from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, default_settings, plate, solve_dynamic,
                             solve_static)
from exudyn_ancf_tri.kernels.statics import solve_static as newton_static
from models import common, flexible_pendulum, rigid_flexible_pendulum, rigid_pendulum

SEC91_ARGS = ["--length", "0.1", "--width", "0.1", "--thickness", "0.01", "--youngs-modulus", "2.1e9",
              "--pattern", "asymmetric", "--nm", "1"]


def args_for(*extra, **defaults):
    return common.parser("test", **defaults).parse_args(list(extra))


@pytest.fixture(scope="module")
def rigid_91():
    args = args_for(*SEC91_ARGS, "--end-time", "0.25", "--step", "1e-3")
    return common.simulate(rigid_pendulum.build(args), args)


@pytest.mark.parametrize("element", ["FNMC", "TN1", "TN2", "TNL", "SNQ", "RECT"])
def test_stiff_pendulum_follows_rigid_body(element, rigid_91):
    """Sec. 9.1: vertical displacement of B follows the rigid model over 0.25 s. The difference is
    the plate's own elastic deflection (E = 2.1e9; same integrator and step for both), measured
    4.7e-6 m (TNL) .. 6.7e-6 m (TN2) max; bound 2e-5 m (3x; the paper's 0.5 % of L would be 5e-4)."""
    args = args_for(*SEC91_ARGS, "--element", element, "--end-time", "0.25", "--step", "1e-3")
    res = common.simulate(flexible_pendulum.build(args), args)
    assert len(res["t"]) == 251                         # every output step recorded
    dz = np.abs(res["B"][:, 2] - rigid_91["B"][:, 2])
    assert rigid_91["B"][:, 2].min() < -0.08             # it really swung down (L = 0.1)
    assert dz.max() < 2e-5, f"max deviation {dz.max():.2e} m"


def test_energy_conserved_undamped():
    """spectral radius 1 (no numerical damping): total energy drift against the energy exchanged is
    time-step error, measured 9.9e-6 at h = 1e-3 and 2.6e-6 at h = 5e-4 (O(h^2)); bound 3e-5 (3x)."""
    args = args_for("--nm", "1", "--end-time", "0.3", "--step", "1e-3", "--spectral-radius", "1.0")
    res = common.simulate(flexible_pendulum.build(args), args)
    en = np.asarray(res["energy"])
    total = en.sum(axis=1)
    exchanged = en[:, 0].max()                           # kinetic energy reached [J]
    assert exchanged > 100.0
    assert np.abs(total - total[0]).max() < 3e-5 * exchanged


def test_exudyn_body_inertia_equals_rigid_body():
    args = args_for(*SEC91_ARGS)
    flex = flexible_pendulum.build(args)
    M = flex.mbs.GetObjectParameter(flex.body.object_number, "massMatrix").Convert2DenseMatrix()
    mesh = flex.body.mesh
    X = mesh.q0.reshape(-1, 3)
    trans = np.zeros(len(X))
    trans[mesh.offsets[:-1]] = 1
    Ms = M[0::3, 0::3]
    m = trans @ Ms @ trans
    com = trans @ Ms @ X / m
    S = X.T @ Ms @ X - m * np.outer(com, com)
    I_flex = np.trace(S) * np.eye(3) - S
    rig = rigid_pendulum.build(args)
    obj = rig.mbs.GetObject(rig.body)
    assert m == pytest.approx(obj["mass"], rel=1e-12)
    ref = np.asarray(rig.mbs.GetNodeParameter(obj["nodeNumber"], "referenceCoordinates"))[:3]
    np.testing.assert_allclose(com, ref + np.asarray(obj["centerOfMass"]), atol=1e-15)
    inertia6 = np.asarray(obj["inertia"])                  # xx, yy, zz, yz, xz, xy
    I_rig = np.array([[inertia6[0], inertia6[5], inertia6[4]], [inertia6[5], inertia6[1], inertia6[3]],
                      [inertia6[4], inertia6[3], inertia6[2]]])
    np.testing.assert_allclose(I_flex, I_rig, rtol=1e-12, atol=1e-16)


def cantilever(mbs, element="TN1", nm=2, E=2.1e8):
    mesh = plate(element, 1.0, 0.5, 0.05, nm=nm, ny=1, pattern="symmetric")
    mat = SaintVenantKirchhoff(E, 0.27, 7860)
    body = add_plate(mbs, mesh, mat, gravity=[0, 0, -9.81])
    clamped = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped])
    body.fix_coordinates(fixed)
    mbs.Assemble()
    return body, fixed


def test_static_sag_equals_kernel_newton():
    mbs = exu.SystemContainer().AddSystem()
    body, fixed = cantilever(mbs)
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 4
    assert solve_static(mbs, s)
    q_exu = body.coordinates()
    q_ref, _ = newton_static(body.kernels, body.mesh.q0, fixed, body.gravity_force, load_steps=4)
    tip = body.mesh.node_at([1.0, 0.0, 0.0])
    sag = q_ref[body.mesh.position_indices[tip, 2]]
    assert sag < -0.01                                       # a real, nonlinear sag (m)
    np.testing.assert_allclose(q_exu, q_ref, atol=1e-9 * abs(sag))


def test_eigenvalues_equal_scipy():
    mbs = exu.SystemContainer().AddSystem()
    body, fixed = cantilever(mbs, element="FNMC", nm=1)
    ev, _ = mbs.ComputeODE2Eigenvalues(default_settings(1.0, 1.0), useSparseSolver=False)
    free = np.setdiff1d(np.arange(body.mesh.n_coordinates), fixed)
    M = body.kernels.mass_matrix().toarray()[np.ix_(free, free)]
    K = body.kernels.tangent_stiffness(body.mesh.q0).toarray()[np.ix_(free, free)]
    lam = sla.eigh(0.5 * (K + K.T), M, eigvals_only=True)
    ev = np.sort(np.asarray(ev))
    ev = ev[ev > 1e-3 * lam.min()][:10]      # Exudyn lists the constrained coordinates as zeros
    np.testing.assert_allclose(ev, lam[:10], rtol=1e-7)


def test_rigid_flexible_double_pendulum_keeps_joints_and_energy():
    ap = common.parser("test", nm=1, end_time=0.3, spectral_radius=1.0)
    ap.add_argument("--link-length", type=float, default=0.5)
    args = ap.parse_args([])
    run = rigid_flexible_pendulum.build(args)
    res = common.simulate(run, args)
    mbs = run.mbs
    q = run.body.coordinates()
    for a in ("A1", "A2"):
        node = run.body.mesh.node_at(common.points(args)[a])
        r_plate = q[run.body.mesh.position_indices[node]]
        local = np.array(common.points(args)[a]) - np.array([-0.25, 0.5, 0.0])
        r_link = np.asarray(mbs.GetObjectOutputBody(run.link, exu.OutputVariableType.Position, list(local)))
        assert np.linalg.norm(r_plate - r_link) < 1e-8
    en = np.asarray(res["energy"])
    total = en.sum(axis=1)
    assert en[:, 0].max() > 100
    assert np.abs(total - total[0]).max() < 1.5e-5 * en[:, 0].max()     # time-step error, measured 4.4e-6
    # both bodies moved: the link swung and the plate bent relative to it
    assert np.asarray(res["energy_link"])[-1, 0] > 1.0 and np.asarray(res["strain_C"])[:, 0].max() > 1e-4


def test_inversion_stops_run_with_element_point_time_and_complete_file(tmp_path):
    """A far too soft plate collapses: the run stops with a named error and a readable JSON."""
    out = tmp_path / "soft.json"
    args = args_for("--nm", "1", "--youngs-modulus", "20", "--end-time", "2", "--step", "1e-2",
                    "--out", str(out))
    with pytest.raises(Exception, match=r"at t = [0-9.e+-]+ s: FNMC element \d+ inverted .* at quadrature point \d+"):
        common.simulate(flexible_pendulum.build(args), args)
    data = json.loads(out.read_text())
    assert data["meta"]["status"].startswith("failed: at t =")
    assert 0 < len(data["t"]) < 201 and len(data["B"]) == len(data["t"])


def test_explicit_solver_with_joints_is_refused():
    args = args_for("--nm", "1", "--end-time", "0.01", "--step", "1e-4")
    run = flexible_pendulum.build(args)        # implicit build: joints
    s = default_settings(0.01, 1e-4, solver=exu.DynamicSolverType.RK44)
    with pytest.raises(ValueError, match="explicit solver .*JointSpherical.* pin supports by elimination"):
        solve_dynamic(run.mbs, s)


def test_explicit_with_eliminated_supports_matches_implicit():
    """The paper's route: fixed coordinates eliminated at preprocessing; RK44 agrees with GeneralizedAlpha."""
    common_args = ["--nm", "1", "--end-time", "0.1", "--youngs-modulus", "2.1e6"]
    a_exp = args_for(*common_args, "--solver", "RK44", "--step", "2e-5")
    a_imp = args_for(*common_args, "--step", "2e-5", "--spectral-radius", "1.0")
    r_exp = common.simulate(flexible_pendulum.build(a_exp), a_exp)
    r_imp = common.simulate(flexible_pendulum.build(a_imp), a_imp)
    assert r_exp["meta"]["supports"].startswith("eliminated")
    np.testing.assert_allclose(r_exp["B"][-1], r_imp["B"][-1], atol=1e-6)
    assert r_imp["B"][-1][2] < -0.04


def test_joint_at_material_point_between_nodes():
    """A weighted marker joins a point that is not a node; the exact field stays close to it."""
    import exudyn.itemInterface as ei
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("TN1", 1.0, 1.0, 0.1, nm=1, pattern="asymmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e7, 0.27, 7860), gravity=[0, 0, -9.81])
    body.add_spherical_joint([0, 0, 0])
    point = [0.0, 0.6, 0.0]                          # on the edge A1-A2, not a node
    body.add_spherical_joint(point)
    s_marker = mbs.AddSensor(ei.SensorMarker(markerNumber=body.marker(point), storeInternal=True,
                                             outputVariableType=exu.OutputVariableType.Position))
    s_exact = body.add_position_sensor(point)        # the element field at that material point
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.2, 1e-3))
    marker = np.asarray(mbs.GetSensorStoredData(s_marker))[:, 1:]
    exact = np.asarray(mbs.GetSensorStoredData(s_exact))[:, 1:]
    np.testing.assert_allclose(marker, np.tile(point, (len(marker), 1)), atol=1e-10)
    tip = body.coordinates()[mesh.position_indices[mesh.node_at([1, 0, 0])]]
    assert tip[2] < -0.1                              # it swung
    assert np.abs(exact - marker).max() < 1e-2        # linear weights vs cubic field: close, not equal


def test_tube_cantilever_model_matches_beam_theory(tmp_path):
    """A closed tube (seam tied) clamped at one end: Exudyn's f1 and the swing's mid-point
    against Euler-Bernoulli (coarse 4 x 5 mesh: FNMC's volume is 5 % short there, h^2)."""
    from models import tube_cantilever
    out = tmp_path / "tube.json"
    res = tube_cantilever.main(["--n-around", "4", "--n-along", "5", "--end-time", "0.012", "--out", str(out)])
    m = res["meta"]
    assert m["status"] == "completed" and out.exists()
    # discretization error of this coarse mesh: f1 measured +1.84 %, sag -5.06 % from beam theory;
    # bounds +-0.5 / +-1 points around them (a regression shows; rel=0.03 / 0.08 was 1.6x the error)
    assert m["eigenfrequencies_hz"][0] / m["beam"]["f1_hz"] - 1 == pytest.approx(0.0184, abs=0.005)
    assert m["eigenfrequencies_hz"][1] == pytest.approx(m["eigenfrequencies_hz"][0], rel=1e-6)   # the other plane
    assert m["sag_estimate_m"] / m["beam"]["sag_m"] - 1 == pytest.approx(-0.0506, abs=0.01)
