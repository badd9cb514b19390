"""Solving a model of plate bodies: simulation settings that suit them, and wrappers of
Exudyn's ``SolveDynamic`` / ``SolveStatic`` with the checks these bodies need.

- :func:`default_settings`: sparse linear solver, sensors every step, Exudyn's solution file,
  and a modified-Newton policy measured on thin shells (the reasons in its docstring);
- :func:`solve_dynamic`, :func:`solve_static`: the checks of
  :mod:`~exudyn_ancf_tri.multibody.solver_checks` first; an element inversion or non-finite
  force raised inside a callback comes out as the original error (Exudyn wraps it); the
  dynamic solve runs Exudyn's allocation check without our callbacks' temporaries
  (:mod:`~exudyn_ancf_tri.multibody.allocations`), starts from step-consistent initial
  accelerations (:mod:`~exudyn_ancf_tri.multibody.initial_accelerations`) and says, with an
  element inversion, in which step it happened and what to try;
- :func:`start_from_static`: a static solution (prestress included) as the start of the dynamics;
- progress: :func:`solve_dynamic` prints a line every 5 s of wall time (``progress=False``: none;
  :mod:`~exudyn_ancf_tri.multibody.progress`).

Times in [s]; Exudyn's settings object is returned and taken as it is.
"""
from __future__ import annotations

import exudyn as exu
import exudyn.solver as xsolver
import numpy as np

from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.multibody.allocations import AllocationCheck
from exudyn_ancf_tri.multibody.contact_tolerance import contact_tolerances
from exudyn_ancf_tri.multibody.initial_accelerations import initial_accelerations as start_accelerations
from exudyn_ancf_tri.multibody.initial_accelerations import nominal_step
from exudyn_ancf_tri.multibody.jacobian_renewal import jacobian_renewal
from exudyn_ancf_tri.multibody.progress import progress_lines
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
    (below), Exudyn's one static load step (``staticSolver.numberOfLoadSteps = 1``: ``step`` does
    not set it; set it for load stepping with loads such as ``lambda t: p * t``), and this
    Newton policy for the implicit solvers:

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
    triangle mesh, and :func:`~exudyn_ancf_tri.multibody.model_output.solution_frames` with :func:`~exudyn_ancf_tri.results.pictures.animate` turn into a gif.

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
    s.timeIntegration.verboseMode = 0         # Exudyn's own output off: solve_dynamic prints progress lines
    s.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    s.timeIntegration.newton.useModifiedNewton = modified_newton
    s.timeIntegration.newton.modifiedNewtonContractivity = float(renew_jacobian_at)
    if newton_tolerance is not None:
        s.timeIntegration.newton.relativeTolerance = float(newton_tolerance)
    s.timeIntegration.solverType = solver
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.verboseMode = 0
    s.solution.sensors.writePeriod = write_period or step
    # Exudyn's solution file (replayed by mbs.SolutionViewer(), or solution_frames + animate): binary,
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


def solve_dynamic(mbs, settings, progress=True, initial_accelerations: str = "step", **kwargs) -> bool:
    """``mbs.SolveDynamic`` with the checks these bodies need: refuses explicit solvers
    on constrained systems, re-raises an element inversion or non-finite force from
    inside a callback as the original error (element, point and time in its message), and
    runs Exudyn's memory-allocation check without the allocations Exudyn itself makes for
    these bodies' callbacks (see
    :func:`~exudyn_ancf_tri.multibody.allocations.allocations_of_our_callbacks`).

    progress: True (default) prints a line of simulated time, wall time and time to go every
    :data:`~exudyn_ancf_tri.multibody.progress.PROGRESS_INTERVAL` (5) s of wall time, so a run
    shorter than that prints nothing; a number: every that many seconds; False: no lines
    (:mod:`~exudyn_ancf_tri.multibody.progress`). kwargs go to ``mbs.SolveDynamic``.

    initial_accelerations: where GeneralizedAlpha / TrapezoidalIndex2 start, with the settings'
    ``computeInitialAccelerations`` on (Exudyn's default): "step" (default) the accelerations
    consistent with the step, exact for the modes it resolves and about zero for the stiff
    membrane / thickness modes it cannot (these start quasi-static); "exact" Exudyn's own
    constrained M^-1 f, which throws thin plates off when a load or a damped velocity is
    present at the start (:mod:`~exudyn_ancf_tri.multibody.initial_accelerations`). With
    ``computeInitialAccelerations = False`` the run starts from zero accelerations, as Exudyn's.
    An element inversion comes with what to try: the step used, and the start in the first steps.
    With contacts in the model (``add_contact``, ``add_plate_contact``) and Exudyn's default absolute
    tolerance 1e-10 N in ``settings``, Newton's absolute tolerance is 1e-7 of the contacting plates'
    weight during the solve (:mod:`~exudyn_ancf_tri.multibody.contact_tolerance`: a plate at rest on
    an obstacle is held by the absolute goal, and the default lay under the residual's round-off),
    and with an implicit solver and modified Newton the jacobian is also renewed once a stale one has
    cost more Newton iterations than a renewal (:mod:`~exudyn_ancf_tri.multibody.jacobian_renewal`: a
    plate settling on an obstacle otherwise keeps the jacobian of its transient for good)."""
    check_explicit_solver(mbs, settings)
    check_loads(mbs)
    threshold = xsolver.solverCheckMemoryAllocationsThreshold
    solver_type, start = kwargs.get("solverType") or settings.timeIntegration.solverType, [None]
    previous = mbs.sys.get("dynamicSolver")          # Exudyn stores this run's solver there
    try:
        with start_accelerations(mbs, settings, initial_accelerations, solver_type,
                                 restore=not kwargs.get("updateInitialValues", False)) as start[0], \
                progress_lines(mbs, settings, progress), contact_tolerances(mbs, settings.timeIntegration.newton), \
                jacobian_renewal(mbs, settings, solver_type):
            allocations = AllocationCheck(mbs)        # after the start's own solve: the run's alone
            if allocations.enabled:           # Exudyn's check off for this call: ours runs below
                xsolver.solverCheckMemoryAllocationsThreshold = float("inf")
            ok = mbs.SolveDynamic(settings, **kwargs)
    except Exception as exc:          # exudyn wraps callback errors in its ModelError
        cause = _root_cause(exc)
        if isinstance(cause, ElementInversionError):
            solver = mbs.sys.get("dynamicSolver")
            advice = _inversion_advice(mbs, settings, start[0], None if solver is previous else solver)
            raise ElementInversionError(f"{cause}{advice}", cause.element, cause.point, cause.det) from None
        if isinstance(cause, FloatingPointError) and cause is not exc:
            raise cause from None
        raise
    finally:
        xsolver.solverCheckMemoryAllocationsThreshold = threshold
    if allocations.enabled:
        allocations.warn(mbs, settings, threshold)
    return ok


def _inversion_advice(mbs, settings, start, solver) -> str:
    """What to try after an element inverted in a dynamic run, appended to the error: the
    step (number, size) it happened in and, in the first three steps, the start it came from
    (``start``: "step", "exact", "zero" or None, as :func:`solve_dynamic` ran; ``solver``: the
    run's Exudyn solver, None if it failed before Exudyn's solve began)."""
    h = nominal_step(settings)
    k = int(solver.it.currentStepIndex) if solver is not None else 0
    if k == 0:
        return (" -- in the initial state, before the first step: check the initial coordinates "
                "(set_initial_coordinates, start_from_static)")
    used = float(solver.it.currentStepSize)
    size = f"h = {used:.3g} s" + (f", reduced from {h:.3g} s" if used < 0.999 * h else "")
    text = (f" -- in step {k} of the run ({size}, {mbs.systemData.GetTime() - settings.timeIntegration.startTime:.3g} s "
            f"after its start): the step may be too large for this load or motion; try a smaller one "
            f"(e.g. h = {h / 4:.3g} s)")
    if k <= 3:
        text += {"exact": "; in the first steps, from Exudyn's exact initial accelerations (initial_accelerations="
                          "'exact'), which throw a thin plate's stiff modes off: try the default 'step'",
                 "zero": "; in the first steps, from zero initial accelerations (computeInitialAccelerations = "
                         "False): try it True, for solve_dynamic's step-consistent start",
                 "step": "; in the first steps, from step-consistent initial accelerations: a load or velocity "
                         "this sudden needs a smaller step"}.get(start, "; in the first steps: check the start")
    return text


def start_from_static(mbs, settings, **kwargs) -> None:
    """Solve static equilibrium and make it the start of the next dynamic solve, in one call.

    Runs :func:`solve_static` (``mbs.SolveStatic`` with ``settings``) and copies the whole
    static state of the system, every body, rigid bodies and joints included (ODE2 coordinates
    with zero velocities, ODE1, algebraic: the Lagrange multipliers of joints and coordinate
    constraints, data), into Exudyn's initial configuration; the nodes' initial coordinates
    and velocities are set to it too, so that a later ``mbs.Assemble()`` keeps this start.
    A plate sagging under gravity then stays at rest in SolveDynamic (prestressed start).
    Raises RuntimeError if SolveStatic does not converge (the initial state is then unchanged).

    VTU series (``add_vtu_output``, of the model or a body) see the static solve as a run of its
    own (its load factor as time): the dynamic solve that follows starts ``name.pvd`` again, from
    its t = 0, the static equilibrium, in simulated time [s]; the static frames stay in
    ``name_run0.pvd`` (:mod:`~exudyn_ancf_tri.results.vtu`).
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
    :func:`check_static_supports` (``check_supports=False`` skips it); with contacts in the model,
    Newton's absolute tolerance as in :func:`solve_dynamic`."""
    check_loads(mbs)
    if check_supports:
        check_static_supports(mbs, settings)
    try:
        with contact_tolerances(mbs, settings.staticSolver.newton):
            return mbs.SolveStatic(settings, **kwargs)
    except Exception as exc:
        cause = _root_cause(exc)
        if isinstance(cause, (ElementInversionError, FloatingPointError)) and cause is not exc:
            raise cause from None
        raise
