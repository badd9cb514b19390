"""Initial accelerations for Exudyn's implicit solvers that a thin plate can start from.

Exudyn's GeneralizedAlpha and TrapezoidalIndex2 start, by default
(``timeIntegration.generalizedAlpha.computeInitialAccelerations``), from the exact
accelerations of the constrained system at the start time t0,

    [M    C_q^T] [a0    ]   [f(q0, v0, t0)]
    [C_q  0    ] [lambda] = [0            ]

with f the whole right-hand side (elastic, damping, gravity, loads). Measured (a clamped FNMC
plate 0.5 x 0.2 x 0.002 m, 64 triangles, a 5 N corner load, h = 1e-3 s): Exudyn's a0 equals
this solve to 1e-14, the clamp holds (a0 = 0 on its coordinates) and the jacobian callback is
not called. The trouble is what a0 holds: 80 % of it (M-norm squared) lies in modes with
omega h > 20 (the membrane, shear and thickness modes of the thin element, up to omega h = 8800)
that carry 1e-5 of the static response. The step cannot follow them: the trapezoidal rule
(rho_inf = 1) keeps them in an undamped oscillation at the step's Nyquist frequency, a = +-a0 at
every step (1.19e6, -1.17e6, 1.14e6, ... 1/s^2 on the loaded corner's r_y[z]), and every step's
Newton predictor q + h v + h^2 / 4 a lands far off (a fibre tilt of 0.30 where the converged step
has 0.004): modified Newton's kept jacobian diverges and an iterate inverts (t = 0.002 s). No
spectral radius helps: rho_inf = 0.9, 0.8, 0.6, 0.3 and 0 all invert at t = 0.002 s.

:func:`step_consistent_initial_accelerations` (``solve_dynamic``'s default,
``initial_accelerations="step"``) makes Exudyn solve the same system with each plate body's M
replaced by M + J, J = beta h^2 K + gamma h D (the jacobian callback's matrix at the start: K,
D the tangent stiffness and damping, beta, gamma Newmark's of the scheme):

    [M + J  C_q^T] [a0    ]   [f(q0, v0, t0)]
    [C_q    0    ] [lambda] = [0            ]

Mode by mode (a clamped plate) a0_i = f_i / (1 + beta (omega_i h)^2 + ...): the exact
acceleration of each mode the step resolves and about 0 for each it does not, which then starts
at its quasi-static state, as under a load rising in a time short against h but long against
those modes' periods; every constraint holds at acceleration level, as in Exudyn's. (Keeping
Exudyn's exact values on the coordinates of joints and hinges instead fed their stiff content
into the plates: stiff hinged panels 3.7e-5 m off the rigid triple pendulum, against 6.6e-7 m.)
Accuracy (the 64-triangle plate, tip deflection against h = 5e-6 s): 3.2 % of its range over
10 ms at h = 1e-3 s, where Exudyn's exact start with full Newton gives 3.4 % and a zero start
(``computeInitialAccelerations = False``) 9.6 % (tests/test_initial_accelerations.py).

Accelerations in Exudyn's ODE2 order [m/s^2, 1/s^2], arrays (n_ODE2,); times [s].
"""
from __future__ import annotations

import copy
from contextlib import contextmanager

import exudyn as exu
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.multibody.registry import plate_bodies

#: values of ``solve_dynamic(..., initial_accelerations=...)``: "step" (step-consistent, the
#: default) or "exact" (Exudyn's own); ``computeInitialAccelerations = False`` starts from zero
MODES = ("step", "exact")
#: the solvers whose start these accelerations are for (Exudyn's MainSolverImplicitSecondOrder)
IMPLICIT_SOLVERS = (exu.DynamicSolverType.GeneralizedAlpha, exu.DynamicSolverType.TrapezoidalIndex2)


def newmark_parameters(settings, solver_type=None) -> tuple[float, float]:
    """Newmark's (beta, gamma) of the implicit scheme ``settings`` set up: generalized-alpha's
    from its spectral radius rho (alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1),
    gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4, as Exudyn computes them), or
    the settings' newmarkBeta / newmarkGamma for Newmark and TrapezoidalIndex2."""
    ga = settings.timeIntegration.generalizedAlpha
    solver_type = settings.timeIntegration.solverType if solver_type is None else solver_type
    if ga.useNewmark or solver_type == exu.DynamicSolverType.TrapezoidalIndex2:
        return float(ga.newmarkBeta), float(ga.newmarkGamma)
    rho = float(ga.spectralRadius)
    alpha_m, alpha_f = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
    gamma = 0.5 + alpha_f - alpha_m
    return 0.25 * (gamma + 0.5) ** 2, gamma


def nominal_step(settings) -> float:
    """The run's step size h [s]: (endTime - startTime) / numberOfSteps."""
    ti = settings.timeIntegration
    return (ti.endTime - ti.startTime) / max(int(ti.numberOfSteps), 1)


def exact_initial_accelerations(mbs, settings) -> np.ndarray:
    """Exudyn's own initial accelerations (n_ODE2,) of the assembled ``mbs`` at its initial
    state and ``settings``' start time: the constrained M^-1 f above, computed by an Exudyn
    solver that is initialized (no files, no sensors) and finalized without taking a step."""
    s = copy.deepcopy(settings)
    s.timeIntegration.generalizedAlpha.computeInitialAccelerations = True
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.verboseModeFile = 0
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.show.computationTime = False
    s.show.statistics = False
    probe = exu.MainSolverImplicitSecondOrder()
    if not probe.InitializeSolver(mbs, s):
        raise RuntimeError("Exudyn could not initialize the implicit solver for the initial accelerations")
    try:
        return np.array(mbs.systemData.GetODE2Coordinates_tt(exu.ConfigurationType.Current), float)
    finally:
        probe.FinalizeSolver(mbs, s)


def step_consistent_initial_accelerations(mbs, settings, solver_type=None) -> np.ndarray:
    """Initial accelerations (n_ODE2,) [m/s^2, 1/s^2] consistent with the step h of ``settings``:
    :func:`exact_initial_accelerations` of ``mbs`` with each plate body's mass matrix M (n_active,
    n_active) [kg] replaced, for that solve only, by M + beta h^2 K(q0, v0) + gamma h D(q0, v0)
    (:meth:`~exudyn_ancf_tri.multibody.callbacks.PlateCallbacks.jacobian_matrix` at the initial
    state, with the scheme's :func:`newmark_parameters`). Costs one jacobian per plate body, one
    force evaluation and one factorization of the system, about one Newton iteration with a new
    jacobian; the bodies' mass matrices are restored, also on an error."""
    beta, gamma = newmark_parameters(settings, solver_type)
    h = nominal_step(settings)
    sd, initial = mbs.systemData, exu.ConfigurationType.Initial
    q = np.asarray(sd.GetODE2Coordinates(initial), float)
    v = np.asarray(sd.GetODE2Coordinates_t(initial), float)
    swapped = []                                               # (object, its own mass matrix)
    try:
        for body in plate_bodies(mbs):
            idx = body.ode2_indices()                          # (n_active,) Exudyn's ODE2 indices
            J = body.jacobian_matrix(list(q[idx]), list(v[idx]), beta * h * h, gamma * h,
                                     settings.timeIntegration.startTime)
            M = body.mass_matrix if body.all_active else body.mass_matrix[body.active][:, body.active]
            swapped.append((body.object_number, mbs.GetObjectParameter(body.object_number, "massMatrix")))
            mbs.SetObjectParameter(body.object_number, "massMatrix", exu.MatrixContainer(sp.csr_matrix(M + J)))
        return exact_initial_accelerations(mbs, settings)
    finally:
        for number, matrix in reversed(swapped):
            mbs.SetObjectParameter(number, "massMatrix", matrix)


@contextmanager
def initial_accelerations(mbs, settings, mode: str = "step", solver_type=None, restore: bool = True):
    """Run the ``with`` block (an Exudyn dynamic solve) from the initial accelerations ``mode``:

    - "step": :func:`step_consistent_initial_accelerations`, written into Exudyn's initial
      configuration, with ``computeInitialAccelerations`` and ``resetAccelerations`` off for the
      block so that the solver starts from them (Exudyn 1.13.6 then takes the initial state's
      accelerations as they are); the settings are restored after the block, and so are the
      initial accelerations if ``restore`` (False: a solve with ``updateInitialValues`` keeps
      what it wrote);
    - "exact": Exudyn's own (the settings as they are).

    Nothing changes where the settings already have ``computeInitialAccelerations = False``
    (Exudyn's zero start), for solvers other than GeneralizedAlpha / TrapezoidalIndex2, or for
    a model without plate bodies. Yields the start in effect: "step", "exact", "zero", or None
    (not an implicit solver)."""
    if mode not in MODES:
        raise ValueError(f"initial_accelerations must be one of {MODES}, got {mode!r}")
    ga = settings.timeIntegration.generalizedAlpha
    solver_type = settings.timeIntegration.solverType if solver_type is None else solver_type
    if solver_type not in IMPLICIT_SOLVERS:
        yield None
        return
    if not ga.computeInitialAccelerations:
        yield "zero"
        return
    if mode == "exact" or not plate_bodies(mbs) or not mbs.systemIsConsistent:
        yield "exact"
        return
    sd, initial = mbs.systemData, exu.ConfigurationType.Initial
    before = list(sd.GetODE2Coordinates_tt(initial))
    a = step_consistent_initial_accelerations(mbs, settings, solver_type)
    reset = ga.resetAccelerations
    sd.SetODE2Coordinates_tt(list(a), configuration=initial)
    ga.computeInitialAccelerations, ga.resetAccelerations = False, False
    try:
        yield "step"
    finally:
        ga.computeInitialAccelerations, ga.resetAccelerations = True, reset
        if restore and len(before) == len(a):
            sd.SetODE2Coordinates_tt(before, configuration=initial)
