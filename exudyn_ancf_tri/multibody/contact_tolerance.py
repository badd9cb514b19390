"""Newton's absolute tolerance for models with contact, scaled to the weight the contact carries.

Exudyn's Newton converges when the residual falls below ``relativeTolerance`` (1e-8) times the
step's first residual or below ``absoluteTolerance`` (1e-10, in N). A plate coming to rest on an
obstacle starts each step almost in equilibrium: its first residual is small, the relative goal
then lies under the residual's round-off floor, and only the absolute one can end the iteration.
That floor grows with the plate's forces: the 0.5 mm polymer sheet of models/sheet_on_cylinder.py
(0.41 N of weight) stalls at 1.1-1.6e-10 N, just above 1e-10, and Exudyn then halves the step
(33 of its 500 steps; the static solve after it failed the same way). So while contacts are in
the model and the settings keep Exudyn's default absolute tolerance, :func:`contact_tolerances`
sets it to :data:`WEIGHT_FRACTION` (1e-7) of the weight of the plates in contact, never below
Exudyn's 1e-10; a model without gravity keeps 1e-10. Settings the user changed are left alone,
and the settings are restored after the solve.

Why 1e-7 (it was 1e-8, Exudyn's relative goal, in the first version): a plate at rest or sliding
keeps a first residual near 1e-3 of its weight in every step (its thickness modes ring at spectral
radius 1), and friction's share of Newton's matrix follows the normal forces, so a jacobian a few
steps old contracts by about 1e-3 an iteration: 1e-8 of the weight then took a second iteration in
most steps, 1e-7 one (benchmarks/contact_costs.py, 512 triangles: settling on the ground 2.86 ->
2.3 force calls a step, sliding 2.34 -> 2.04). What it changes: the 128-triangle plate sliding at
0.5 m/s for 40 ms ends 4e-10 m from a run at 1e-10 of its weight in any coordinate (4e-4 of its
penetration; 1e-11 at 1e-8); models/plate_drop.py and validation/contact.py print the same
numbers.
"""
from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from exudyn_ancf_tri.multibody.registry import contacts

#: the absolute tolerance is this fraction of the contacting plates' weight [N] (module docstring)
WEIGHT_FRACTION = 1e-7
#: Exudyn's default absolute tolerance (a setting equal to it counts as not set)
EXUDYN_ABSOLUTE_TOLERANCE = 1e-10


def weight(body) -> float:
    """|m g| [N] of a PlateBody: the norm of its gravity force's rigid-translation components."""
    mesh, F = body.mesh, np.asarray(body.gravity_force, float)
    first = 3 * np.asarray(mesh.offsets[:-1])                  # every node's position x
    return float(np.linalg.norm([F[first + i].sum() for i in range(3)]))


def contact_absolute_tolerance(mbs) -> float | None:
    """The absolute tolerance [N] for ``mbs`` (None: no contact in it)."""
    found = contacts(mbs)
    if not found:
        return None
    bodies = {id(b): b for c in found for b in c.bodies}
    total = sum(weight(b) for b in bodies.values())
    return max(EXUDYN_ABSOLUTE_TOLERANCE, WEIGHT_FRACTION * total)


@contextmanager
def contact_tolerances(mbs, newton):
    """Within the block, ``newton`` (a ``settings.timeIntegration.newton`` or
    ``settings.staticSolver.newton``) has the contact tolerance where the model has contacts and
    the setting is Exudyn's default; restored afterwards."""
    tol = contact_absolute_tolerance(mbs)
    previous = float(newton.absoluteTolerance)
    change = tol is not None and previous == EXUDYN_ABSOLUTE_TOLERANCE and tol != previous
    if change:
        newton.absoluteTolerance = tol
    try:
        yield
    finally:
        if change:
            newton.absoluteTolerance = previous
