"""Solving a model of plate bodies: simulation settings that suit them, and wrappers of
Exudyn's ``SolveDynamic`` / ``SolveStatic`` with the checks these bodies need.

- :func:`default_settings`: sparse linear solver, sensors every step, Exudyn's solution file,
  and a modified-Newton policy measured on thin shells (the reasons in its docstring);
- :func:`solve_dynamic`, :func:`solve_static`: the checks of
  :mod:`~exudyn_ancf_tri.multibody.solver_checks` first; an element inversion or non-finite
  force raised inside a callback comes out as the original error (Exudyn wraps it); the
  dynamic solve runs Exudyn's allocation check without our callbacks' temporaries
  (:mod:`~exudyn_ancf_tri.multibody.allocations`);
- :func:`start_from_static`: a static solution (prestress included) as the start of the dynamics.

Times in [s]; Exudyn's settings object is returned and taken as it is.
"""
from __future__ import annotations

import exudyn as exu
import exudyn.solver as xsolver
import numpy as np

from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.multibody.allocations import AllocationCheck
from exudyn_ancf_tri.multibody.solver_checks import check_explicit_solver, check_loads, check_static_supports


#: default of :func:`default_settings`'s ``renew_jacobian_at`` (Exudyn's own: 0.5)
RENEW_JACOBIAN_AT = 0.25


def default_settings(end_time: float, step: float, *, spectral_radius: float = 1.0,
                     solver=exu.DynamicSolverType.GeneralizedAlpha, write_period: float | None = None,
                     modified_newton: bool = True, newton_tolerance: float | None = None,
                     renew_jacobian_at: float = RENEW_JACOBIAN_AT, solution_file: bool | str = True,
                     solution_period: float | None = None) -> exu.SimulationSettings:
    """Simulation settings that suit these bodies: sparse linear solver, sensors stored every
    ``write_period`` (default: every step), Exudyn's solution file for its ``SolutionViewer``
    (below), and this Newton policy for the implicit solvers:

    - modified Newton (``modified_newton``): the jacobian is kept across iterations and steps;
    - it is renewed when an iteration from the third on shrinks the residual by less than a
      factor 1 / ``renew_jacobian_at`` (default 0.25, i.e. 4x; Exudyn's own is 0.5, 2x:
      ``renew_jacobian_at=0.5`` gives the behaviour before this policy). Exudyn's
      ``newton.modifiedNewtonContractivity``;
    - converged by Exudyn's residual test: ``newton_tolerance`` (default Exudyn's 1e-8)
      relative to the first residual of the step, absolute 1e-10.

    Why (benchmarks/thin_plate.py, benchmarks/newton_policy.py; tests/test_newton_policy.py):
    on stiff thin shells a jacobian is stale within a step or two (the membrane, shear and
    thickness stiffness turns with the plate), and a jacobian that contracts by less than 4x
    per iteration is not worth keeping: renewing it then costs fewer iterations, and on a
    rotating shell it avoids Exudyn's restarts (an iteration that grows the residual more than
    2x starts the step over): the clamped 30 rad/s blade needs 15 % fewer force calls and
    13 % fewer jacobians, the Sec. 9.3 pendulum 10 % fewer force calls, the steel cantilever
    15 % fewer force calls for 25 % more jacobians (the same time), all at unchanged accuracy.
    Solution file: ``solution_file=True`` (default) writes Exudyn's binary
    ``solution/coordinatesSolution.sol`` (relative to the working directory; a str names the
    file, False writes none) every ``solution_period`` [s] (default end_time / 100, at least one
    step): the system's coordinates, which ``mbs.SolutionViewer()`` replays with each plate's
    triangle mesh, and :func:`~exudyn_ancf_tri.meshes.reading.animate_solution` turns into a gif.

    The tolerance stays Exudyn's: no looser setting kept every case within 1e-4 of the tip's
    range (the blade drifts by 1e-4 at relative 1e-6, the stiff hub blade by 5e-4 at 1e-4), and
    a test on the Newton correction instead of the residual (Exudyn's ``residualMode = 1``)
    lets the hub drift by 1e-3: a small correction from a stale jacobian is not a small
    residual. The tolerance is a per-model choice: models/common.py uses 1e-5 for the pendulum
    models (z_B within 4e-6 of its range).
    """
    if not 0 < renew_jacobian_at < 1:
        raise ValueError(f"renew_jacobian_at must lie in (0, 1), got {renew_jacobian_at!r}")
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = end_time
    s.timeIntegration.numberOfSteps = int(round(end_time / step))
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    s.timeIntegration.newton.useModifiedNewton = modified_newton
    s.timeIntegration.newton.modifiedNewtonContractivity = float(renew_jacobian_at)
    if newton_tolerance is not None:
        s.timeIntegration.newton.relativeTolerance = float(newton_tolerance)
    s.timeIntegration.solverType = solver
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.verboseMode = 0
    s.solution.sensors.writePeriod = write_period or step
    # Exudyn's solution file (replayed by mbs.SolutionViewer(), or fileio.animate_solution): binary,
    # coordinates only (no velocities/accelerations), about 100 frames per run
    s.solution.file.write = bool(solution_file)
    if solution_file:
        if isinstance(solution_file, str):
            s.solution.file.name = solution_file
        s.solution.file.binary = True
        s.solution.file.export.velocities = False
        s.solution.file.export.accelerations = False
        s.solution.file.writePeriod = float(solution_period or max(step, end_time / 100))
    return s


def _root_cause(exc: BaseException) -> BaseException:
    """The first element-inversion or non-finite-force error in the exception chain, else exc."""
    seen = exc
    while seen is not None:
        if isinstance(seen, (ElementInversionError, FloatingPointError)):
            return seen
        seen = seen.__cause__ or seen.__context__
    return exc


def solve_dynamic(mbs, settings, **kwargs) -> bool:
    """``mbs.SolveDynamic`` with the checks these bodies need: refuses explicit solvers
    on constrained systems, re-raises an element inversion or non-finite force from
    inside a callback as the original error (element, point and time in its message), and
    runs Exudyn's memory-allocation check without the allocations Exudyn itself makes for
    these bodies' callbacks (see
    :func:`~exudyn_ancf_tri.multibody.allocations.allocations_of_our_callbacks`)."""
    check_explicit_solver(mbs, settings)
    check_loads(mbs)
    allocations = AllocationCheck(mbs)
    threshold = xsolver.solverCheckMemoryAllocationsThreshold
    if allocations.enabled:               # Exudyn's check off for this call: ours runs below
        xsolver.solverCheckMemoryAllocationsThreshold = float("inf")
    try:
        ok = mbs.SolveDynamic(settings, **kwargs)
    except Exception as exc:          # exudyn wraps callback errors in its ModelError
        cause = _root_cause(exc)
        if isinstance(cause, (ElementInversionError, FloatingPointError)) and cause is not exc:
            raise cause from None
        raise
    finally:
        xsolver.solverCheckMemoryAllocationsThreshold = threshold
    if allocations.enabled:
        allocations.warn(mbs, settings, threshold)
    return ok


def start_from_static(mbs, settings, **kwargs) -> None:
    """Solve static equilibrium and make it the start of the next dynamic solve, in one call.

    Runs :func:`solve_static` (``mbs.SolveStatic`` with ``settings``) and copies the whole
    static state of the system, every body, rigid bodies and joints included (ODE2 coordinates
    with zero velocities, ODE1, algebraic: the Lagrange multipliers of joints and coordinate
    constraints, data), into Exudyn's initial configuration; the nodes' initial coordinates
    and velocities are set to it too, so that a later ``mbs.Assemble()`` keeps this start.
    A plate sagging under gravity then stays at rest in SolveDynamic (prestressed start).
    Raises RuntimeError if SolveStatic does not converge (the initial state is then unchanged).
    """
    if not solve_static(mbs, settings, **kwargs):
        raise RuntimeError("SolveStatic did not converge: the initial state is left unchanged")
    sd, initial = mbs.systemData, exu.ConfigurationType.Initial
    state = [np.array(x, float) for x in sd.GetSystemState(exu.ConfigurationType.Current)]
    state[1][:] = 0.0                                        # ODE2 velocities: at rest
    sd.SetSystemState([list(x) for x in state], configuration=initial)
    ode2, ode1 = state[0], state[2]
    for node in range(sd.NumberOfNodes()):
        params = mbs.GetNode(node)
        for ltg, values, vel_keys in ((sd.GetNodeLTGODE2(node), ode2, ("initialVelocities", "initialCoordinates_t")),
                                      (sd.GetNodeLTGODE1(node), ode1, ())):
            if len(ltg) and len(np.atleast_1d(params.get("initialCoordinates", []))) == len(ltg):
                mbs.SetNodeParameter(node, "initialCoordinates", list(values[ltg]))
                for key in vel_keys:
                    if key in params:
                        mbs.SetNodeParameter(node, key, [0.0] * len(ltg))


def solve_static(mbs, settings, *, check_supports: bool = True, **kwargs) -> bool:
    """``mbs.SolveStatic`` with the same error translation as :func:`solve_dynamic`, after
    :func:`check_static_supports` (``check_supports=False`` skips it)."""
    check_loads(mbs)
    if check_supports:
        check_static_supports(mbs, settings)
    try:
        return mbs.SolveStatic(settings, **kwargs)
    except Exception as exc:
        cause = _root_cause(exc)
        if isinstance(cause, (ElementInversionError, FloatingPointError)) and cause is not exc:
            raise cause from None
        raise
