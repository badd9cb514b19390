"""Newton's jacobian renewed when a stale one has cost more iterations than a new one costs.

Exudyn's modified Newton keeps its jacobian while each iteration shrinks the residual by more
than ``modifiedNewtonContractivity`` (``default_settings``: 4x) and renews it only then. A plate
settling on an obstacle is the case that rule misses: the friction's share of Newton's matrix
(mu F / v_eps, about 1.5 % of the mass term at h = 1e-4 s) is proportional to each point's
normal force F, so a jacobian taken while the plate still sinks into its springs stays off by a
few percent of that share. Every step then contracts by 1e-3 to 1e-2 per iteration: far better
than 4x, so Exudyn keeps the jacobian for good, but not the 1e-5 a step asks for (the plate's
thickness modes keep the first residual near 1e-3 of its weight), so every step takes 3
iterations instead of 1 (benchmarks/contact_costs.py: 4.0 force calls a step at rest against
2.0 once the jacobian is renewed at rest, 512 triangles).

A renewal is worth it once the iterations it saves exceed its own cost. :class:`JacobianRenewal`
counts, step by step, the Newton iterations beyond the first ("waste") since the last jacobian,
and when they reach the cost of a renewal in iterations it sets Exudyn's
``mbs.solverSignalJacobianUpdate``: the jacobian is then renewed at the next iteration. This is
the ski-rental rule: it never spends more on renewals than the iterations a stale jacobian has
cost, and a jacobian that goes on costing is renewed within that bound. The cost ratio is
measured during the run (the wall time between residual evaluations with and without a jacobian
in between; :data:`START_COST` until both are seen): at 512 triangles a renewal (jacobian and
Exudyn's sparse LU) costs about 30 iterations, at 32 about 10. Where the state moves on faster than
a jacobian pays (an impact, a plate still bouncing on its springs), a renewal that did not halve the
waste per step of the steps after it doubles the threshold for the next one ("backoff"), and one that
did halves it again (not below the cost itself).

Measured (benchmarks/contact_costs.py, 512 triangles, h = 1e-4 s): a plate at rest on the ground
4.0 -> 2.01 force calls a step; models/plate_drop.py 32356 -> 21745 Newton iterations over its 11952
steps, the same printed results; tests/test_jacobian_renewal.py.

:func:`jacobian_renewal` turns it on for one solve: :func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic`
does so for models with contacts and an implicit solver with modified Newton. The clock is the
first plate body's force and jacobian callbacks (each is called once per residual and once per
jacobian of the system).
"""
from __future__ import annotations

import time
from collections import deque
from contextlib import contextmanager

import numpy as np

from exudyn_ancf_tri.multibody.registry import contacts, plate_bodies

#: the cost of a renewal in Newton iterations assumed until the run has measured it
START_COST = 20.0
#: the measured cost is never taken below this many iterations (a cheap jacobian still costs its
#: own residual's worth of bookkeeping; keeps the rule from renewing at every wasted iteration)
MIN_COST = 4.0
#: timing samples kept for each kind of iteration (medians of these)
SAMPLES = 32


class JacobianRenewal:
    """The renewal rule of the module docstring for one ``mbs`` during one solve.

    ``residual(t)`` is called at each residual evaluation (``t`` the step's end time [s]),
    ``jacobian()`` at each jacobian evaluation. ``renewals`` counts the renewals it asked for;
    ``waste`` is the Newton iterations beyond one per step since the last jacobian."""

    def __init__(self, mbs, clock=time.perf_counter):
        self.mbs, self.clock = mbs, clock
        self.renewals = 0
        self.waste = 0.0
        self._t = None                     # the step being iterated
        self._calls = 0                    # residual evaluations in it
        self._fresh = False                # a jacobian was evaluated in it
        self._steps = 0                    # steps since the last jacobian
        self._signalled = False            # a renewal was asked for and not yet seen
        self._ours = False                 # the last jacobian was a renewal of this rule
        self._rate_before = 0.0            # waste per step before that renewal
        self.backoff = 1.0                 # the threshold is cost() times this
        self._last = None                  # perf_counter of the last residual evaluation
        self._jacobian_since = False       # a jacobian since that residual evaluation
        self._plain = deque(maxlen=SAMPLES)      # s between residuals without a jacobian between
        self._renewal = deque(maxlen=SAMPLES)    # s between residuals with one

    def cost(self) -> float:
        """A renewal's cost in Newton iterations (measured, or :data:`START_COST`)."""
        if not self._plain or not self._renewal:
            return START_COST
        plain = float(np.median(self._plain))
        return max(MIN_COST, (float(np.median(self._renewal)) - plain) / max(plain, 1e-12))

    def jacobian(self) -> None:
        self._fresh = self._jacobian_since = True

    def residual(self, t: float) -> None:
        now = self.clock()
        if t != self._t:                                      # a new step (or a retried shorter one)
            self._finish_step()
            self._t, self._calls, self._fresh = t, 0, False
        elif self._last is not None:                          # one Newton iteration since the last call
            (self._renewal if self._jacobian_since else self._plain).append(now - self._last)
        self._calls += 1
        self._last, self._jacobian_since = now, False

    def _finish_step(self) -> None:
        if self._t is None:
            return
        if self._fresh:                                       # the step had a jacobian of its own
            if not self._signalled:
                self._ours = False                            # Exudyn's own renewal
            self._signalled = False
            self.waste, self._steps = 0.0, 0
            return
        self.waste += max(0, self._calls - 2)                 # the first residual, one iteration: no waste
        self._steps += 1
        if self.waste < MIN_COST * self.backoff or self.waste < self.cost() * self.backoff:
            return                                            # (the first test spares the medians most steps)
        rate = self.waste / self._steps
        if self._ours:                                        # did the last renewal pay?
            self.backoff = self.backoff * 2.0 if rate > 0.5 * self._rate_before else max(1.0, self.backoff / 2.0)
        self.mbs.solverSignalJacobianUpdate = True            # renewed at the next step's first iteration
        self.renewals += 1
        self._ours, self._signalled, self._rate_before = True, True, rate
        self.waste, self._steps = 0.0, 0


#: mbs.sys entry: the rule of the running (or last) solve, for its counts
RULE_KEY = "exudyn_ancf_tri_jacobian_renewal"


def uses_renewal(mbs, settings, solver_type) -> bool:
    """Whether a dynamic solve of ``mbs`` with ``settings`` gets the rule: contacts in the model,
    an implicit solver, modified Newton without a jacobian every step."""
    import exudyn as exu
    newton = settings.timeIntegration.newton
    implicit = solver_type in (exu.DynamicSolverType.GeneralizedAlpha, exu.DynamicSolverType.TrapezoidalIndex2)
    return bool(contacts(mbs)) and bool(plate_bodies(mbs)) and implicit and bool(newton.useModifiedNewton) \
        and not newton.modifiedNewtonJacUpdatePerStep


@contextmanager
def jacobian_renewal(mbs, settings, solver_type):
    """Within the block, the first plate body of ``mbs`` drives a :class:`JacobianRenewal` (yielded,
    and kept in ``mbs.sys[RULE_KEY]`` after it; None where :func:`uses_renewal` says no)."""
    if not uses_renewal(mbs, settings, solver_type):
        yield None
        return
    body = plate_bodies(mbs)[0]
    rule = body.newton_monitor = mbs.sys[RULE_KEY] = JacobianRenewal(mbs)
    try:
        yield rule
    finally:
        body.newton_monitor = None
