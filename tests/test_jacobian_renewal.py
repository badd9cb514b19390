"""Newton's jacobian renewal rule of contact models (exudyn_ancf_tri.multibody.jacobian_renewal):
the rule on a scripted sequence of residual and jacobian calls (when it asks Exudyn for a renewal,
what resets it, its measured cost, its back-off), and in Exudyn a plate settling on the ground with
the rule and without it: the same motion with fewer force calls."""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import Plane, PlaneStressCorrectedSVK, add_contact, add_plate, default_settings, plate, solve_dynamic
from exudyn_ancf_tri.multibody import jacobian_renewal as jr

H = 1e-4


class _System:
    """What the rule touches of an Exudyn MainSystem."""
    solverSignalJacobianUpdate = False


class _Clock:
    """A clock the script advances: a plain Newton iteration takes 1 s, a renewal 31 s more."""
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def _step(rule, clock, k, calls, jacobian_at=None):
    """Step k of a scripted solve: ``calls`` residual evaluations, a jacobian before the
    ``jacobian_at``-th one (None: no jacobian); like Exudyn, a signalled renewal comes at once."""
    if rule.mbs.solverSignalJacobianUpdate and jacobian_at is None:
        jacobian_at = 1
    for i in range(calls):
        clock.now += 1.0
        if i == jacobian_at:
            rule.jacobian()
            rule.mbs.solverSignalJacobianUpdate = False
            clock.now += 31.0
        rule.residual(k * H)


def _rule():
    clock = _Clock()
    return jr.JacobianRenewal(_System(), clock=clock), clock


def test_renews_when_the_wasted_iterations_reach_the_measured_cost():
    """3 iterations a step with an old jacobian waste 2 each; the cost measured from the clock is 31
    iterations, so the 16th such step asks for a renewal (waste 32 >= 31), not the 15th (30)."""
    rule, clock = _rule()
    _step(rule, clock, 0, 4, jacobian_at=1)                   # the solve's first jacobian: a sample of its cost
    for k in range(1, 16):
        _step(rule, clock, k, 4)
        assert not rule.mbs.solverSignalJacobianUpdate, k
    assert rule.cost() == pytest.approx(31.0)
    _step(rule, clock, 16, 4)                                 # its first residual closes step 15: waste 30
    assert not rule.mbs.solverSignalJacobianUpdate
    _step(rule, clock, 17, 2)                                 # closes step 16: waste 32
    assert rule.mbs.solverSignalJacobianUpdate and rule.renewals == 1
    assert rule.waste == 0.0


def test_steps_of_one_iteration_waste_nothing_and_a_jacobian_resets_the_count():
    rule, clock = _rule()
    _step(rule, clock, 0, 2, jacobian_at=1)
    for k in range(1, 200):
        _step(rule, clock, k, 2)                              # predictor residual + one iteration
    assert rule.waste == 0 and rule.renewals == 0
    for k in range(200, 210):
        _step(rule, clock, k, 5)
    assert rule.waste == 27                                   # 9 closed steps of 3 wasted iterations
    _step(rule, clock, 210, 5, jacobian_at=3)                 # Exudyn's own renewal (bad contraction)
    _step(rule, clock, 211, 2)
    assert rule.waste == 0 and rule.renewals == 0


def test_backs_off_while_renewals_do_not_pay():
    """A jacobian that is stale again at once (every step wastes 2 iterations, renewed or not):
    each renewal that did not halve the waste rate doubles the threshold."""
    rule, clock = _rule()
    _step(rule, clock, 0, 4, jacobian_at=1)
    k, seen = 1, []
    while rule.renewals < 4:
        _step(rule, clock, k, 4)
        if rule.mbs.solverSignalJacobianUpdate:
            seen.append((k, rule.backoff))
        k += 1
    assert [b for _, b in seen] == [1.0, 2.0, 4.0, 8.0]
    gaps = np.diff([k for k, _ in seen])
    assert np.all(gaps[1:] >= 1.8 * gaps[:-1])                 # the steps between renewals double


def test_backs_off_no_further_once_a_renewal_pays():
    rule, clock = _rule()
    _step(rule, clock, 0, 4, jacobian_at=1)
    rule.backoff = 4.0
    k = 1
    while rule.renewals < 1:                                  # stale: 2 wasted a step
        _step(rule, clock, k, 4)
        k += 1
    for _ in range(300):                                      # the new jacobian: 1 wasted every 2nd step
        _step(rule, clock, k, 3 if k % 2 == 0 else 2)
        k += 1
    assert rule.renewals == 2 and rule.backoff == 2.0


def test_cost_before_measurement_and_its_floor():
    rule, clock = _rule()
    assert rule.cost() == jr.START_COST
    _step(rule, clock, 0, 3, jacobian_at=1)
    rule._renewal.clear()
    rule._renewal.extend([1.5] * 4)                          # a jacobian hardly dearer than an iteration
    assert rule.cost() == jr.MIN_COST


def _settling_plate():
    """32 FNMC triangles resting on the ground from their first touch (they sink 1e-4 h into the
    springs and settle), friction 0.3: the case the rule is for."""
    mesh = plate("FNMC", 0.4, 0.4, 0.01, nm=2, ny=2, pattern="symmetric", origin=(0.0, 0.0, 0.005))
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(1e8, 0.3, 1000.0), gravity=[0, 0, -9.81],
                     locking_warning=False)
    add_contact(body, Plane([0, 0, 0], [0, 0, 1]), friction=0.3)
    mbs.Assemble()
    return mbs, body


def test_a_settling_plate_needs_fewer_force_calls_with_the_rule(monkeypatch):
    runs = {}
    for rule_on in (False, True):
        if not rule_on:
            monkeypatch.setattr(jr, "uses_renewal", lambda *a: False)
        else:
            monkeypatch.undo()
        mbs, body = _settling_plate()
        assert solve_dynamic(mbs, default_settings(0.04, H, solution_file=False), progress=False)
        runs[rule_on] = (body.times.n_force, np.array(mbs.systemData.GetODE2Coordinates()), body, mbs)
    (calls_off, q_off, *_), (calls_on, q_on, body, mbs) = runs[False], runs[True]
    rule = mbs.sys[jr.RULE_KEY]
    assert rule.renewals >= 1 and body.newton_monitor is None   # the rule ran, and is gone after the solve
    assert calls_on < 0.8 * calls_off, (calls_on, calls_off)
    sink = q_off[2::3].min() - 0.005                            # the same motion, to Newton's tolerance
    np.testing.assert_allclose(q_on, q_off, rtol=0, atol=1e-3 * abs(sink) + 1e-12)


def test_only_implicit_modified_newton_models_with_contact_get_the_rule():
    mbs, body = _settling_plate()
    s = default_settings(0.001, H, solution_file=False)
    assert jr.uses_renewal(mbs, s, exu.DynamicSolverType.GeneralizedAlpha)
    assert not jr.uses_renewal(mbs, s, exu.DynamicSolverType.ExplicitMidpoint)
    s.timeIntegration.newton.useModifiedNewton = False
    assert not jr.uses_renewal(mbs, s, exu.DynamicSolverType.GeneralizedAlpha)
    free = exu.SystemContainer().AddSystem()
    add_plate(free, plate("FNMC", 0.4, 0.4, 0.01, nm=1), PlaneStressCorrectedSVK(1e8, 0.3, 1000.0),
              locking_warning=False)
    assert not jr.uses_renewal(free, default_settings(0.001, H, solution_file=False),
                               exu.DynamicSolverType.GeneralizedAlpha)
