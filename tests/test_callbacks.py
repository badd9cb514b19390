"""The force and jacobian callbacks Exudyn calls: their scaling with Exudyn's factors."""
from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, plate)
import exudyn as exu
import numpy as np


# --------------------------------------------------------- jacobian factor
def test_jacobian_callback_scales_with_exudyns_factors():
    """Mutant: jacobian callback ignoring fODE2 (ComputeODE2Eigenvalues calls it with (1, 0), so
    the eigenvalue test cannot see it). J(a, 0) = a K(q) on the active coordinates, K the
    kernels' tangent at that state."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("TN1", 0.2, 0.1, 0.01, nm=1, pattern="asymmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e8, 0.27, 7860))
    body.add_spherical_joint([0, 0, 0])
    mbs.Assemble()
    rng = np.random.default_rng(4)
    u = 1e-3 * rng.standard_normal(len(body.active))
    K = body.kernels.tangent_stiffness(u=body.full_displacement(u))[body.active][:, body.active].toarray()
    for a in (2.77e-7, -1.0, 3.5):
        J = body._jacobian(mbs, 0.0, 0, u, 0 * u, a, 0.0)
        J = J.toarray() if hasattr(J, "toarray") else np.asarray(J)
        np.testing.assert_allclose(J, a * K, rtol=0, atol=1e-12 * abs(a) * np.abs(K).max())


def test_jacobian_callback_scales_the_damping_part_with_fODE2_t():
    """Mutant: fODE2_t ignored (or used for the stiffness part). With Rayleigh damping (alpha M
    plus the Kelvin-Voigt stress with eta = beta) at rest, J(a, b) = a K(q) + b D(q) on the active
    coordinates, D(q) = alpha M + beta int B(q)^T C0 B(q) dV (the numpy path's Kelvin-Voigt tangent)."""
    from exudyn_ancf_tri import RayleighDamping
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("TN1", 0.2, 0.1, 0.01, nm=1, pattern="asymmetric")
    alpha, beta = 3.0, 2e-4
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e8, 0.27, 7860), damping=RayleighDamping(alpha, beta))
    body.add_spherical_joint([0, 0, 0])
    mbs.Assemble()
    act = body.active
    u = 1e-3 * np.random.default_rng(5).standard_normal(len(act))
    K = body.kernels.tangent_stiffness(u=body.full_displacement(u))[act][:, act].toarray()
    from exudyn_ancf_tri import MeshKernels
    numpy_path = MeshKernels(mesh, SaintVenantKirchhoff(2.1e8, 0.27, 7860), backend="numpy")
    Dv = numpy_path.viscoelastic_force_and_tangents(u=body.full_displacement(u), v=np.zeros(mesh.n_coordinates),
                                                    eta=beta)[2]
    D = (alpha * body.kernels.mass_matrix() + Dv)[act][:, act].toarray()
    for a, b in ((2.77e-7, 5.53e-4), (1.0, 0.0), (0.0, 1.0)):
        J = body._jacobian(mbs, 0.0, 0, u, 0 * u, a, b)
        J = J.toarray() if hasattr(J, "toarray") else np.asarray(J)
        np.testing.assert_allclose(J, a * K + b * D, rtol=0, atol=1e-12 * np.abs(a * K + b * D).max())
