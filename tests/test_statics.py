"""The kernels' own Newton statics (kernels/statics.py)."""
from exudyn_ancf_tri import (MeshKernels, SaintVenantKirchhoff, plate)
import numpy as np


# ------------------------------------------------ geometric stiffness sign
def test_newton_on_a_sagging_cantilever_converges_quadratically():
    """Mutant: geometric stiffness with the wrong sign (answers unchanged, Newton slower).
    The gravity sag of a soft TN1 cantilever (tip -0.2 m on 1 m, nonlinear) in 4 load steps
    takes 16 Newton iterations with the exact tangent (4 per step to 1e-10); the wrong sign
    took 26. numpy backend (fast to start; test_compiled ties the compiled one to it, and
    the FD tangent test at a deformed state, test_kernels, kills the compiled mutant too)."""
    from exudyn_ancf_tri.kernels.statics import solve_static
    mesh = plate("TN1", 1.0, 0.5, 0.05, nm=2, ny=1, pattern="symmetric")
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e8, 0.27, 7860), backend="numpy")
    clamped = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped])
    q, iterations = solve_static(kern, mesh.q0, fixed, kern.body_force([0, 0, -9.81]), load_steps=4)
    assert q[mesh.position_indices[mesh.node_at([1.0, 0.0, 0.0]), 2]] < -0.01
    assert iterations <= 17, iterations
