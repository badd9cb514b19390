"""Checks of a model before Exudyn solves it, each a ValueError that says what is wrong and
what to do instead of Exudyn's silent wrong answer or terse error:

- :func:`check_explicit_solver`: an explicit solver on a constrained system (Exudyn's explicit
  solvers ignore joints and mishandle coordinate constraints with a consistent mass matrix);
- :func:`check_loads`: a non-finite load vector;
- :func:`check_static_supports`: a rigid-body motion of the plates that no support holds
  (SolveStatic would "converge" on the singular stiffness).

:data:`EXPLICIT_SOLVERS` is the set of Exudyn's explicit ``DynamicSolverType`` s.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

from exudyn_ancf_tri.kernels.diagnostics import describe_motion, free_motions, rigid_body_motions
from exudyn_ancf_tri.multibody.registry import constraint_objects, plate_bodies

EXPLICIT_SOLVERS = {getattr(exu.DynamicSolverType, name) for name in
                    ("ExplicitEuler", "ExplicitMidpoint", "RK33", "RK44", "RK67", "ODE23", "DOPRI5", "DVERK6")
                    if hasattr(exu.DynamicSolverType, name)}


def check_explicit_solver(mbs, settings) -> None:
    """Refuse an explicit solver on a system with constraints (Exudyn's explicit
    solvers ignore joints and mishandle CoordinateConstraints with a consistent mass
    matrix). Pin supports with ``add_plate(..., pinned=...)`` instead."""
    if settings.timeIntegration.solverType not in EXPLICIT_SOLVERS:
        return
    constraints = constraint_objects(mbs)
    if constraints:
        names = sorted({str(mbs.GetObject(i)["objectType"]) for i in constraints})
        raise ValueError(f"explicit solver {settings.timeIntegration.solverType} with constraint objects "
                         f"{names} (objects {constraints[:5]}): Exudyn's explicit solvers ignore joints and "
                         "give wrong answers for coordinate constraints with a consistent mass matrix. "
                         "Use an implicit solver, or pin supports by elimination: add_plate(..., pinned=[...]).")


def check_loads(mbs) -> None:
    """Raise ValueError naming each Exudyn load of ``mbs`` whose constant load vector (or
    scalar load) is not finite (Exudyn's own message is 'SolveStatic terminated due to errors')."""
    bad = []
    for i in range(mbs.systemData.NumberOfLoads()):
        load = mbs.GetLoad(i)
        for key in ("loadVector", "load"):
            if key in load and not np.all(np.isfinite(np.asarray(load[key], float))):
                bad.append(f"load {i} ({load.get('name', '')}, {load['loadType']}) {key} "
                           f"{np.asarray(load[key]).tolist()} on marker {load.get('markerNumber')}")
    if bad:
        raise ValueError("non-finite load values: " + "; ".join(bad[:5]))


def check_static_supports(mbs, settings) -> None:
    """Raise ValueError if a rigid-body motion of the plate bodies of ``mbs`` (each alone or
    several together) is held by no constraint: SolveStatic would "converge" on the singular
    stiffness (a free plate under gravity: 6.5e6 m). Each body's 6 rigid motions are applied to
    its coordinates and Exudyn's algebraic equations (joints, coordinate constraints, clamps,
    welds, ...; position level) are evaluated at +-1e-6 of the body size; a combination that
    changes none of them, and moves no pinned node, is free. Rigid bodies are not moved, so a
    plate held only by an unsupported rigid body passes; a model with elastic connectors (springs,
    no algebraic equations) is not checked (their stiffness may hold what no constraint does).
    Needs ``mbs.Assemble()`` first."""
    bodies = [b for b in plate_bodies(mbs) if b.mbs is mbs]
    if not bodies or not mbs.systemIsConsistent:
        return
    sd = mbs.systemData
    if any(("Connector" in str(mbs.GetObject(i)["objectType"]) or "Spring" in str(mbs.GetObject(i)["objectType"]))
           and not len(sd.GetObjectLTGAE(i)) for i in range(sd.NumberOfObjects())):
        return
    cur = exu.ConfigurationType.Current
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, settings)
    n2, n1 = solver.GetODE2size(), solver.GetODE1size()
    q_saved = np.array(sd.GetODE2Coordinates(cur), float)

    def ae(q):
        sd.SetODE2Coordinates(list(q), configuration=cur)
        solver.ComputeAlgebraicEquations(mbs, False)
        return np.array(solver.GetSystemResidual(), float)[n2 + n1:]

    columns, pinned_rows, frames = [], [], []
    try:
        for b in bodies:
            V, c, L = rigid_body_motions(b.mesh, b.q_ref + b.full_displacement(q_saved[b.ode2_indices()]))
            frames.append((c, L))
            idx = b.ode2_indices()
            held = np.setdiff1d(np.arange(b.mesh.n_coordinates), b.active)      # pinned (eliminated) coordinates
            pinned_rows.append(V[held])
            eps = 1e-6 * L
            for j in range(6):
                dq = np.zeros(n2)
                dq[idx] = eps * V[b.active, j]
                columns.append((ae(q_saved + dq) - ae(q_saved - dq)) / (2 * eps))
    finally:
        sd.SetODE2Coordinates(list(q_saved), configuration=cur)
    G = np.column_stack(columns) if columns else np.zeros((0, 6 * len(bodies)))
    P = np.zeros((sum(len(r) for r in pinned_rows), 6 * len(bodies)))
    row = 0
    for i, r in enumerate(pinned_rows):
        P[row:row + len(r), 6 * i:6 * i + 6] = r
        row += len(r)
    modes = free_motions(np.vstack([G, P]))
    if not modes.shape[1]:
        return
    words = []
    for a in modes.T:
        parts = [f"plate body {i} (object {bodies[i].object_number}): "
                 f"{describe_motion(a[6 * i:6 * i + 6], *frames[i])}"
                 for i in range(len(bodies)) if np.abs(a[6 * i:6 * i + 6]).max() > 1e-8 * np.abs(a).max()]
        words.append(" with ".join(parts))
    raise ValueError(f"SolveStatic: {modes.shape[1]} rigid-body motion(s) are held by no support: "
                     f"{'; '.join(words)}. A static solution needs supports that hold every rigid motion "
                     "(fix_coordinates, add_clamp, add_hinge, joints, pinned=); solve_static(..., "
                     "check_supports=False) skips this check")
