"""Newton settings: what default_settings and the pendulum models set, and that the pendulum
models' looser tolerance keeps their answer (benchmarks/newton_policy.py and thin_plate.py hold
the full measurements)."""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import default_settings, solve_dynamic
from exudyn_ancf_tri.multibody.solve import RENEW_JACOBIAN_AT
from models import common, flexible_pendulum, spinning_blade


def test_default_settings_newton_policy():
    """Modified Newton, jacobian renewed below 4x contraction, Exudyn's residual test at 1e-8;
    renew_jacobian_at=0.5 is Exudyn's own renewal (the behaviour before)."""
    n = default_settings(0.1, 1e-3).timeIntegration.newton
    assert n.useModifiedNewton and n.residualMode == 0 and not n.weightTolerancePerCoordinate
    assert n.modifiedNewtonContractivity == RENEW_JACOBIAN_AT == 0.25
    assert n.relativeTolerance == 1e-8 and n.absoluteTolerance == 1e-10
    assert default_settings(0.1, 1e-3, renew_jacobian_at=0.5).timeIntegration.newton.modifiedNewtonContractivity == 0.5
    assert default_settings(0.1, 1e-3, newton_tolerance=3e-6).timeIntegration.newton.relativeTolerance == 3e-6
    assert not default_settings(0.1, 1e-3, modified_newton=False).timeIntegration.newton.useModifiedNewton
    with pytest.raises(ValueError, match="renew_jacobian_at"):
        default_settings(0.1, 1e-3, renew_jacobian_at=1.5)


def _spinning_blade(renew, T=0.06, **newton):
    """The clamped blade of models/spinning_blade.py, coarse (16 triangles), hub at 30 rad/s after 0.02 s."""
    args = spinning_blade.parser().parse_args(["--nm", "2", "--end-time", str(T), "--spin-up", "0.02"])
    mbs = exu.SystemContainer().AddSystem()
    run = spinning_blade.build(args, mbs)
    s = default_settings(T, 1e-3, spectral_radius=0.9, renew_jacobian_at=renew)
    for key, value in newton.items():
        setattr(s.timeIntegration.newton, key, value)
    solve_dynamic(mbs, s)
    body = mbs.sys["exudyn_ancf_tri_bodies"][0]
    return np.asarray(mbs.GetSensorStoredData(run.sensors["tip"]))[:, 3], body.times


def test_earlier_jacobian_renewal_saves_calls_on_a_spinning_blade():
    """On a shell turning 0.03 rad per step a stale jacobian soon diverges and Exudyn restarts the
    step; renewing it below 4x contraction needs fewer force calls and no more jacobians than
    Exudyn's 2x, with the tip history unchanged (1e-5 of its range against a tight run)."""
    z_ref, _ = _spinning_blade(0.25, relativeTolerance=1e-10, modifiedNewtonJacUpdatePerStep=True)
    z_old, old = _spinning_blade(0.5)
    z_new, new = _spinning_blade(RENEW_JACOBIAN_AT)
    span = np.ptp(z_ref)
    assert np.abs(z_old - z_ref).max() < 1e-5 * span and np.abs(z_new - z_ref).max() < 1e-5 * span
    assert new.n_force < 0.95 * old.n_force and new.n_jacobian <= old.n_jacobian


def test_pendulum_models_tolerance_reaches_the_settings():
    args = common.parser("t").parse_args([])
    assert args.newton_tolerance == common.NEWTON_TOLERANCE == 1e-5
    assert common.settings(args).timeIntegration.newton.relativeTolerance == 1e-5
    old = common.parser("t").parse_args(["--newton-tolerance", "1e-8"])       # the behaviour before
    assert common.settings(old).timeIntegration.newton.relativeTolerance == 1e-8
    exudyn_renewal = common.parser("t").parse_args(["--renew-jacobian-at", "0.5"])
    assert common.settings(exudyn_renewal).timeIntegration.newton.modifiedNewtonContractivity == 0.5
    assert common.settings(args).timeIntegration.newton.modifiedNewtonContractivity == RENEW_JACOBIAN_AT


def _tip_history(tolerance, end_time=0.3):
    args = common.parser("t").parse_args(["--nm", "1", "--end-time", str(end_time), "--newton-tolerance",
                                          str(tolerance)])
    run = flexible_pendulum.build(args)
    res = common.simulate(run, args)
    return np.asarray(res["B"])[:, 2], run.body.times.n_force


def test_pendulum_tolerance_keeps_the_answer_with_fewer_force_calls():
    """Sec. 9.3 pendulum (8 triangles, 0.3 s): at the models' tolerance z_B stays within 1e-5 of its
    range of a tight run (the main job's criterion is 1e-4) with fewer force calls than at 1e-8."""
    z_tight, _ = _tip_history(1e-11)
    z_old, calls_old = _tip_history(1e-8)
    z, calls = _tip_history(common.NEWTON_TOLERANCE)
    span = np.ptp(z_tight)
    assert span > 0.2                                            # it swung
    assert np.abs(z_old - z_tight).max() < 1e-6 * span
    assert np.abs(z - z_tight).max() < 1e-5 * span
    assert calls < 0.8 * calls_old


@pytest.mark.parametrize("tolerance", [1e-2])
def test_a_too_loose_tolerance_is_seen(tolerance):
    """The check above can fail: at 1e-2 the same history is off by more than 1e-5 of its range."""
    z_tight, _ = _tip_history(1e-11)
    z, _ = _tip_history(tolerance)
    assert np.abs(z - z_tight).max() > 1e-5 * np.ptp(z_tight)
