"""Tests written against bugs that once passed the whole suite (issue 14's mutant table).

Each test names the bug it guards; each was run against that bug applied by hand and failed:
gravity on position coordinates only, strain sensor returning stress, seam nodal fields from one
side, moved thickness Gauss points, a jacobian callback ignoring Exudyn's factor, and mass matrix
/ body force checked against an independent quadrature of the shape functions instead of
against themselves.
"""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import (ELEMENTS, MeshKernels, SaintVenantKirchhoff, add_plate, plate,
                             transform_coordinates)
from exudyn_ancf_tri.core.quadrature import collapsed_gauss_triangle, gauss_legendre
from tests.conftest import affine_map

L, W, H, RHO = 1.0, 0.5, 0.02, 7000.0
# elements whose shape functions contain every quadratic in x, y (the others, TN1, TN2
# (incomplete cubics) and TNL (linear), interpolate x^2 only approximately)
QUADRATIC_COMPLETE = ["FNMC", "TN1Q", "SNQ", "RECT"]


def field(mesh, phi, dphi):
    """Nodal coordinates (n,) of the vector field phi(X) (positions phi, gradients dphi g)."""
    return transform_coordinates(mesh, mesh.q0, phi, dphi)


def bend_x2(mesh):
    """dr = (0, 0, x^2) as nodal coordinates (r_x -> (0, 0, 2x), r_y, r_z -> 0)."""
    def dphi(X):
        J = np.zeros((len(X), 3, 3))
        J[:, 2, 0] = 2 * X[:, 0]
        return J
    return field(mesh, lambda X: np.c_[0 * X[:, 0], 0 * X[:, 0], X[:, 0] ** 2], dphi)


def independent_points(mesh, n=6):
    """Elements (P,), parametric points (P, nvars) and volume weights dV (P,) [m^3] of a
    conical-product (triangles) or Gauss (quads) rule of n points per direction, area from the
    corner coordinates (flat straight mesh = reference), not from the kernels' own rule."""
    x, w = gauss_legendre(n)
    chi, wc = x, w                                          # chi in [-1, 1]
    v = mesh.corner_vertices()
    if mesh.element.cell == "triangle":
        bary, wa = collapsed_gauss_triangle(n)              # weights sum to 1/2
        area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
        pts = np.array([[*b, c] for c in chi for b in bary])
        wts = np.array([2 * a * 0.5 * cw for cw in wc for a in wa])   # 2 area x dchi/2
    else:
        u, wu = (x + 1) / 2, w / 2
        area = np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 3] - v[:, 0]), axis=1)
        pts = np.array([[a, b, c] for c in chi for b in u for a in u])
        wts = np.array([wa * wb * 0.5 * cw for cw in wc for wb in wu for wa in wu])
    E = mesh.n_elements
    el = np.repeat(np.arange(E), len(wts))
    dV = (area[:, None] * mesh.thickness[:, None] * wts[None]).ravel()
    return el, np.tile(pts, (E, 1)), dV


# ------------------------------------------------------------------ gravity
@pytest.mark.parametrize("name", sorted(ELEMENTS))
def test_body_force_does_virtual_work_of_a_bending_field(name):
    """Mutant: gravity on position coordinates only. f . dq = int rho g . dr dV for the
    non-rigid dr = (0, 0, x^2): exactly rho g_z h W L^3 / 3 where the element contains x^2, and
    for every element equal to an independent quadrature of its own interpolated dr."""
    mesh = plate(name, L, W, H, nm=2, pattern="asymmetric")
    kern = MeshKernels(mesh, SaintVenantKirchhoff(1e9, 0.3, RHO))
    g = np.array([0.3, -1.1, -9.81])
    dq = bend_x2(mesh)
    work = kern.body_force(g) @ dq
    el, pts, dV = independent_points(mesh, n=4)
    dr = kern.position_at(dq, el, pts)                      # the element's own interpolation
    np.testing.assert_allclose(work, RHO * np.sum(dV * (dr @ g)), rtol=1e-12)
    if name in QUADRATIC_COMPLETE:
        assert work == pytest.approx(RHO * g[2] * H * W * L**3 / 3, rel=1e-12)


@pytest.mark.parametrize("name", sorted(ELEMENTS))
def test_mass_matrix_equals_independent_quadrature(name):
    """M = int rho N^T N dV by a separate quadrature of the tabulated shape functions (not the
    kernels' rule, not a symmetry or repeat-call check)."""
    mesh = plate(name, 0.3, 0.2, 0.01, nm=1, pattern="asymmetric")
    kern = MeshKernels(mesh, SaintVenantKirchhoff(1e9, 0.3, RHO))
    el, pts, dV = independent_points(mesh, n=5)
    N = kern.material_points(el, pts).N                     # (P, A)
    slots = mesh.element_slots[el]                          # (P, A)
    ns = int(mesh.offsets[-1])
    Ms = np.zeros((ns, ns))
    np.add.at(Ms, (slots[:, :, None], slots[:, None, :]), RHO * dV[:, None, None] * N[:, :, None] * N[:, None, :])
    M = kern.mass_matrix().toarray()
    np.testing.assert_allclose(M[0::3, 0::3], Ms, atol=1e-13 * np.abs(Ms).max())
    np.testing.assert_array_equal(M[0::3, 1::3], 0)         # no x-y coupling


# --------------------------------------------------------- thickness points
@pytest.mark.parametrize("name", QUADRATIC_COMPLETE)
def test_pure_bending_energy_is_h3_over_12(name):
    """Mutant: thickness Gauss points moved (x 0.9). The linear bending field u = (kappa x z, 0,
    -kappa x^2 / 2) has eps_xx = kappa z only; its energy (1/2) dq K0 dq is
    (lambda + 2 mu) kappa^2 (h^3 / 12) A / 2 (3D SVK, the other strains zero), integrated
    exactly by 2 Gauss points through the thickness and by nothing else."""
    kappa = 0.7
    mesh = plate(name, L, W, H, nm=2, pattern="asymmetric")
    mat = SaintVenantKirchhoff(2.1e9, 0.27, RHO)
    kern = MeshKernels(mesh, mat, backend="numpy")

    def dphi(X):
        J = np.zeros((len(X), 3, 3))
        J[:, 0, 2] = kappa * X[:, 0]
        J[:, 2, 0] = -kappa * X[:, 0]
        return J
    dq = field(mesh, lambda X: np.c_[kappa * X[:, 0] * X[:, 2], 0 * X[:, 0], -kappa * X[:, 0] ** 2 / 2], dphi)
    K0 = kern.tangent_stiffness(mesh.q0)
    lam, mu = 2.1e9 * 0.27 / (1.27 * (1 - 0.54)), 2.1e9 / 2.54
    exact = 0.5 * (lam + 2 * mu) * kappa**2 * H**3 / 12 * L * W
    assert 0.5 * dq @ (K0 @ dq) == pytest.approx(exact, rel=1e-10)


# ------------------------------------------------------------ strain sensor
def test_strain_and_stress_sensors_give_the_analytic_homogeneous_state():
    """Mutant: strain sensor returns stress (and vice versa). Homogeneous deformation x = F X:
    strain sensor = (F^T F - I) / 2, stress sensor = lambda tr(E) I + 2 mu E (E, nu given),
    both as [xx, yy, zz, yz, xz, xy]."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1, pattern="asymmetric")
    E_mod, nu = 2.1e9, 0.27
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E_mod, nu, 7860))
    s_strain = body.add_strain_sensor([0.03, 0.02, 0.0])
    s_stress = body.add_strain_sensor([0.03, 0.02, 0.0], quantity="stress")
    mbs.Assemble()
    F = np.array([[1.01, 0.002, 0.0], [0.0, 0.98, 0.003], [0.001, 0.0, 1.005]])
    body.set_initial_coordinates(field(mesh, *affine_map(F, [0.01, 0.0, 0.0])))
    E = 0.5 * (F.T @ F - np.eye(3))
    lam = E_mod * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E_mod / (2 * (1 + nu))
    S = lam * np.trace(E) * np.eye(3) + 2 * mu * E
    voigt = lambda T: np.array([T[0, 0], T[1, 1], T[2, 2], T[1, 2], T[0, 2], T[0, 1]])
    init = exu.ConfigurationType.Initial
    np.testing.assert_allclose(mbs.GetSensorValues(s_strain, configuration=init), voigt(E), rtol=0, atol=1e-13)
    np.testing.assert_allclose(mbs.GetSensorValues(s_stress, configuration=init), voigt(S), rtol=0,
                               atol=1e-12 * np.abs(S).max())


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
    """Mutant: fODE2_t ignored (or used for the stiffness part). With Rayleigh damping
    D = alpha M + beta K0, J(a, b) = a K(q) + b D on the active coordinates."""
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
    D = (alpha * body.kernels.mass_matrix() + beta * body.kernels.tangent_stiffness(mesh.q0))[act][:, act].toarray()
    for a, b in ((2.77e-7, 5.53e-4), (1.0, 0.0), (0.0, 1.0)):
        J = body._jacobian(mbs, 0.0, 0, u, 0 * u, a, b)
        J = J.toarray() if hasattr(J, "toarray") else np.asarray(J)
        np.testing.assert_allclose(J, a * K + b * D, rtol=0, atol=1e-12 * np.abs(a * K + b * D).max())


# ------------------------------------------------------- seam nodal fields
@pytest.mark.parametrize("name", ["SNQ", "FNMC"])
def test_seam_nodal_fields_average_over_both_sides(name, steel):
    """Mutant: seam nodal fields from one side. At every corner node, nodal_fields equals the
    mean of the element-wise nodal strain (stress) over every element corner at that material
    point: the node and its tied copy on the other side of the seam (SNQ: sides differ)."""
    from exudyn_ancf_tri import tube
    from exudyn_ancf_tri.results.vtu import nodal_fields
    from exudyn_ancf_tri.core.materials.voigt import to_voigt
    from tests.conftest import large_deformation
    mesh = tube(name, 0.05, 0.2, 0.005, 4, 1)
    kern = MeshKernels(mesh, steel)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.2))
    out = nodal_fields(kern, q)
    nc = mesh.element.n_corners()
    E = to_voigt(kern.nodal_strain(q)[:, :nc])                   # (E, corners, 6)
    corner_ties = mesh.ties[np.all(mesh.ties < mesh.n_corner_nodes, axis=1)]
    assert len(corner_ties) == 3
    partner = {int(a): int(b) for a, b in corner_ties} | {int(b): int(a) for a, b in corner_ties}
    conn = mesh.connectivity[:, :nc]
    seam_differs = 0.0
    for node in range(mesh.n_corner_nodes):
        group = [node] + ([partner[node]] if node in partner else [])
        mask = np.isin(conn, group)
        expect = E[mask].mean(axis=0)
        np.testing.assert_allclose(out["green_lagrange_strain"][node], expect, rtol=0,
                                   atol=1e-12 * np.abs(E).max(), err_msg=f"node {node}")
        np.testing.assert_allclose(out["pk2_stress"][node], to_voigt(steel.stress(
            kern.nodal_strain(q)[:, :nc][mask])).mean(axis=0), rtol=1e-12, atol=1e-6)
        if node in partner:
            one = E[np.isin(conn, [node])].mean(axis=0)
            seam_differs = max(seam_differs, np.abs(one - expect).max())
    if name == "SNQ":                                             # the test can see a one-sided mean
        assert seam_differs > 1e-6 * np.abs(E).max()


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


# ---------------------------------------------------------------- cofactors
def test_volume_coordinates_are_area_ratios_and_thickness_fraction():
    """Eqs. (8)-(9) by another route than inv(V) V = I: xi, eta, zeta of a point are the areas
    of the sub-triangles opposite each corner over the whole area, chi = 2 (distance from the
    mid-surface along the normal) / W, for random triangles in space."""
    from exudyn_ancf_tri.core.geometry import volume_coordinates
    rng = np.random.default_rng(7)
    v = rng.standard_normal((6, 3, 3))
    W = rng.uniform(0.01, 0.1, 6)
    b = rng.dirichlet([1, 1, 1], 6)
    c = rng.uniform(-1, 1, 6)
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    p = np.einsum("ek,eki->ei", b, v)                       # on the mid-surface
    x = p + (c * W / 2)[:, None] * n

    def area(a, bb, cc):                                    # signed, along n
        return 0.5 * np.einsum("ei,ei->e", np.cross(bb - a, cc - a), n)
    whole = area(v[:, 0], v[:, 1], v[:, 2])
    ratios = np.c_[area(p, v[:, 1], v[:, 2]), area(v[:, 0], p, v[:, 2]), area(v[:, 0], v[:, 1], p)] / whole[:, None]
    chi = 2 * np.einsum("ei,ei->e", x - v[:, 0], n) / W
    np.testing.assert_allclose(volume_coordinates(x, v, W), np.c_[ratios, chi], atol=1e-12)
