"""Exudyn's memory-allocation check, without the allocations of this package's own callbacks.

Exudyn (``exudyn.solver.CheckSolverInfoStatistics``) warns of "a large amount of memory
allocations ... in every time step" when its C++ allocation counters (``exu.special.InfoStat``:
ResizableArray, Vector and Matrix news) grow by more than a threshold over a solve. Every call
of a Python user function makes a few small temporaries in Exudyn's wrappers, so a long run of
a plate body trips the warning with nothing wrong. :func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic`
turns Exudyn's check off for the call and runs :class:`AllocationCheck` instead: the same
test and wording, less an upper bound of the temporaries of the force, jacobian and sensor
callbacks of the plate bodies (:func:`allocations_of_our_callbacks`) and of the frame
connectors (:func:`allocations_of_connector_callbacks`), counted by their call counts.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

from exudyn_ancf_tri.multibody.registry import frame_connectors, plate_bodies
from exudyn_ancf_tri.multibody.solver_checks import EXPLICIT_SOLVERS


def allocations_of_our_callbacks(body, n_force: int, n_jacobian: int, n_sensor: int) -> np.ndarray:
    """Upper bound of the allocations Exudyn 1.13.6 counts in its C++ wrappers for ``n_force``
    force, ``n_jacobian`` jacobian and ``n_sensor`` user-sensor calls of ``body``, as
    [ResizableArray, Vector, Matrix] news (``exu.special.InfoStat`` entries 0, 2, 4).

    Measured (tests/test_newton_policy.py checks them): a forceUserFunction call costs two
    Vectors (``ObjectGenericODE2::ComputeODE2LHS`` makes a local ``Vector userForce`` and
    ``EvaluateUserFunctionForce`` casts the returned std::vector to a ``Vector``), whatever the
    callback returns (a new array, a list, the same buffer every call: all give 2); a
    SensorUserFunction evaluation one Vector; a sparse jacobian about log2(nnz) + 2 arrays while
    the csr is turned into triplets (19 at nnz 1.5e5; bounded here by 2 log2(nnz) + 8). None of
    them grows with the mesh in number: they are small per-call temporaries, which Exudyn's
    heuristic ("large amount of memory allocations ... in every time step") cannot tell
    from an allocation problem once a run makes more than 100 000 such calls.
    """
    nnz = max(int(getattr(body.kernels, "nnz", 1)), 1)
    per_jacobian = 2 * int(np.ceil(np.log2(nnz + 1))) + 8
    return np.array([per_jacobian * n_jacobian, 2 * n_force + n_sensor, 0])


def allocations_of_connector_callbacks(n_constraint: int, n_jacobian: int) -> np.ndarray:
    """Upper bound of Exudyn 1.13.6's [ResizableArray, Vector, Matrix] news for ``n_constraint``
    constraint and ``n_jacobian`` jacobian calls of the clamp / hinge / prescribed-motion
    connectors (``ObjectConnectorCoordinateVector`` with Python user functions, made by
    :mod:`~exudyn_ancf_tri.multibody.connections`). Measured on a blade clamped to a hub (6 connectors,
    tests/test_callback_costs.py): 4.0 Matrices per jacobian call and 4.1 Vectors per
    constraint call on average (the returned arrays cast to Exudyn's Vector / Matrix and the
    connector's own temporaries); bounded here by 5 and 5."""
    return np.array([0, 5 * n_constraint, 5 * n_jacobian])


def connector_counts(connectors) -> np.ndarray:
    """[constraint calls, jacobian calls] of the frame connectors ``connectors``, summed."""
    return np.array([sum(c.n_constraint for c in connectors), sum(c.n_jacobian for c in connectors)], np.int64)


def callback_counts(body) -> tuple:
    """(force, jacobian, user-sensor) call counts of a plate body so far."""
    return body.times.n_force, body.times.n_jacobian, body.times.n_sensor


def info_stat():
    """Exudyn's global allocation counters, or None where the module does not count them."""
    try:
        stat = np.asarray(exu.special.InfoStat(False), dtype=np.int64)
    except Exception:                     # pragma: no cover - e.g. a build without the counters
        return None
    return stat if stat.size >= 5 else None


def check_allocations(mbs, settings, stat0, bodies, before, threshold, connector_news=(0, 0, 0)) -> None:
    """Exudyn's CheckSolverInfoStatistics (exudyn/solver.py) less the allocations of our bodies'
    callbacks: the warning is printed, as Exudyn words it, only for allocations beyond them."""
    stat = info_stat() - stat0
    news = np.array([stat[0], stat[2], stat[4]]) - np.asarray(connector_news)
    for body, (nf, nj, ns) in zip(bodies, before):
        nf1, nj1, ns1 = callback_counts(body)
        news = news - allocations_of_our_callbacks(body, nf1 - nf, nj1 - nj, ns1 - ns)
    solver = mbs.sys.get("dynamicSolver")
    if solver is None:                    # storeSolver=False: nothing to count the steps by
        return
    if settings.timeIntegration.solverType in EXPLICIT_SOLVERS:
        evaluations = solver.it.currentStepIndex * solver.GetNumberOfStages()
    else:
        evaluations = solver.it.newtonStepsCount
    remaining = int(max(news.max(), 0))
    if remaining > threshold and remaining >= evaluations:
        exu.Print(f"WARNING: {solver.GetSolverName()} detected large amount ({remaining}) of memory allocations, "
                  "which seem to occur in every time step; this may be due to user functions; solver may be slow "
                  "(counted without the per-call temporaries of the exudyn_ancf_tri plate callbacks)")


class AllocationCheck:
    """Exudyn's allocation counters and the callback counts of a model's plate bodies and frame
    connectors, taken when made (just before a solve); :meth:`warn` after the solve prints
    Exudyn's warning if more was allocated than those callbacks account for. ``enabled`` is
    False where this exudyn build has no counters (then leave Exudyn's own check on)."""

    def __init__(self, mbs):
        self.bodies = plate_bodies(mbs)
        self.before = [callback_counts(b) for b in self.bodies]
        self.connectors = frame_connectors(mbs)
        self.before_connectors = connector_counts(self.connectors)
        self.stat0 = info_stat()

    @property
    def enabled(self) -> bool:
        return self.stat0 is not None

    def warn(self, mbs, settings, threshold) -> None:
        """Exudyn's test with ``threshold`` (its ``solverCheckMemoryAllocationsThreshold``) on the
        allocations since this check was made, less those of our callbacks since then."""
        check_allocations(mbs, settings, self.stat0, self.bodies, self.before, threshold,
                          allocations_of_connector_callbacks(*(connector_counts(self.connectors)
                                                               - self.before_connectors)))
