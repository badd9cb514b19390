"""Mass matrix, gravity and bending energy of every element against independent quadrature and
closed forms (not the kernels' own tables)."""
from exudyn_ancf_tri import (ELEMENTS, MeshKernels, SaintVenantKirchhoff, plate, transform_coordinates)
from exudyn_ancf_tri.core.quadrature import collapsed_gauss_triangle, gauss_legendre
import numpy as np
import pytest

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
