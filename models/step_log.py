"""How often Exudyn's step reduction stepped in: the contact models' step-attempt log (not part of
the package; solve_dynamic does not report it)."""
from __future__ import annotations

import numpy as np

#: standard gravity of the contact models [m/s^2]
G = 9.81


class StepLog:
    """Exudyn's step attempts, seen by a ``PreStepUserFunction``: (t_end, h) of every attempt.

    A step whose Newton fails is retried with a smaller step (``adaptiveStep``): the retry's
    t_end is below the failed attempt's. :meth:`summary` counts the steps that needed such a
    reduction (consecutive retries of one step count once) against the nominal number of steps,
    and adds the solver's own counts (Newton iterations, jacobians, modified-Newton restarts)."""

    def __init__(self, mbs):
        self.mbs, self.t, self.h = mbs, [], []
        previous = mbs.GetPreStepUserFunction()

        def pre_step(mbs_, t):
            solver = mbs_.sys.get("dynamicSolver")
            self.t.append(t)
            self.h.append(solver.it.currentStepSize if solver is not None else np.nan)
            return previous(mbs_, t) if previous else True
        mbs.SetPreStepUserFunction(pre_step)

    def summary(self, step: float, end_time: float) -> dict:
        t = np.asarray(self.t)
        retry = np.flatnonzero(np.diff(t) < -1e-12 * max(end_time, 1.0)) + 1 if len(t) > 1 else np.zeros(0, int)
        first_retries = retry[np.r_[True, np.diff(retry) > 1]] if len(retry) else retry
        nominal = int(round(end_time / step))
        solver = self.mbs.sys.get("dynamicSolver")
        it = solver.it if solver is not None else None
        return dict(nominal_steps=nominal, attempts=len(t), retries=len(retry),
                    steps_reduced=len(first_retries),
                    reduced_fraction=len(first_retries) / max(nominal, 1),
                    reduced_at_t=[float(t[k - 1]) for k in first_retries[:20]],
                    smallest_step=float(np.nanmin(self.h)) if self.h else float("nan"),
                    steps_taken=int(it.currentStepIndex) if it else None,
                    newton_iterations=int(it.newtonStepsCount) if it else None,
                    jacobians=int(it.newtonJacobiCount) if it else None,
                    modified_newton_restarts=int(it.rejectedModifiedNewtonSteps) if it else None)
