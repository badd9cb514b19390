"""Cross-checks of the shape functions against the paper's independent forms:
the Bezier bases (Eqs. 21-22, 27; 33-34, 38), the TN1 derivation by eliminating
the FNMC centre node (Eq. 29), the transformations (Eqs. 18-20, 28) and the
cofactor derivatives (Eqs. 8-12). Coefficients here are typed from the paper,
not taken from the element code."""
import numpy as np
import pytest

from exudyn_ancf_tri.core.elements.fnmc import FNMC
from exudyn_ancf_tri.core.elements.tn1 import TN1
from exudyn_ancf_tri.core.elements.tn1q import TN1Q
from exudyn_ancf_tri.core.elements.tn2 import TN2
from exudyn_ancf_tri.core.geometry import (full_transformation, node_transformation,
                                           triangle_corner_directions, triangle_director, vertex_cofactors,
                                           vertex_matrix, volume_coordinates)
from exudyn_ancf_tri.core.polynomial import Polynomial

xi, eta, zeta, chi = Polynomial.variables(4)
rng = np.random.default_rng(7)
PTS = np.c_[rng.dirichlet([1, 1, 1], 30), rng.uniform(-1, 1, 30)]


def _same(p, q):
    np.testing.assert_allclose(p(PTS), q(PTS), atol=1e-14)


def fnmc_bezier():
    """Eq. (21), with g10 = 6 xi eta zeta (printed '6 xi eta xi')."""
    return [xi**3, eta**3, zeta**3, 3 * xi**2 * eta, 3 * xi * eta**2, 3 * eta**2 * zeta,
            3 * eta * zeta**2, 3 * xi**2 * zeta, 3 * xi * zeta**2, 6 * xi * eta * zeta,
            xi * chi, eta * chi, zeta * chi]


def test_fnmc_equals_bezier_form_eq27():
    g = [None] + fnmc_bezier()
    s = [None,
         g[1] + g[4] + g[8] - 7 / 6 * g[10], g[4] / 3 - g[10] / 6, g[8] / 3 - g[10] / 6, g[11],
         g[2] + g[5] + g[6] - 7 / 6 * g[10], g[6] / 3 - g[10] / 6, g[5] / 3 - g[10] / 6, g[12],
         g[3] + g[7] + g[9] - 7 / 6 * g[10], g[9] / 3 - g[10] / 6, g[7] / 3 - g[10] / 6, g[13],
         # printed '9/6 g10'; s13 = 27 xi eta zeta (Eq. 25) needs 27/6 g10 (extraction error)
         27 / 6 * g[10]]
    for mine, paper in zip(FNMC.shape(), s[1:]):
        _same(mine, paper)


def test_fnmc_control_point_relations_eq22():
    """Nodal coordinates of a random Bezier field (Eq. 21) follow Eq. (22)."""
    q = rng.standard_normal((13, 3))
    g = fnmc_bezier()
    # field coefficients in the FNMC shape basis: solve e from the nodal functionals
    e = FNMC.apply_functionals(g) @ q                        # (13 functionals, 3)
    Q = [None] + list(q)
    expected = [Q[1], 3 * (Q[4] - Q[1]), 3 * (Q[8] - Q[1]), Q[11],
                Q[2], 3 * (Q[6] - Q[2]), 3 * (Q[5] - Q[2]), Q[12],
                Q[3], 3 * (Q[9] - Q[3]), 3 * (Q[7] - Q[3]), Q[13],
                (Q[1] + Q[2] + Q[3] + 3 * sum(Q[4:10]) + 6 * Q[10]) / 27]
    np.testing.assert_allclose(e, np.array(expected), atol=1e-13)


def tn2_bezier():
    """Eq. (33), with h7 = 3 eta zeta^2 (ERRATA)."""
    return [xi, eta, zeta, 3 * xi**2 * eta, 3 * xi * eta**2, 3 * eta**2 * zeta, 3 * eta * zeta**2,
            3 * xi**2 * zeta, 3 * xi * zeta**2, xi * chi, eta * chi, zeta * chi]


def test_tn2_equals_bezier_form_eq38():
    h = [None] + tn2_bezier()
    s = [h[1] + (h[4] + h[8] - h[5] - h[9]) / 3, h[4] / 3, h[8] / 3, h[10],
         h[2] + (h[5] + h[6] - h[4] - h[7]) / 3, h[6] / 3, h[5] / 3, h[11],
         h[3] + (h[7] + h[9] - h[6] - h[8]) / 3, h[9] / 3, h[7] / 3, h[12]]
    for mine, paper in zip(TN2.shape(), s):
        _same(mine, paper)


def test_tn2_control_point_relations_eq34():
    q = rng.standard_normal((12, 3))
    e = TN2.apply_functionals(tn2_bezier()) @ q
    Q = [None] + list(q)
    expected = [Q[1], 3 * Q[4] + Q[2] - Q[1], 3 * Q[8] + Q[3] - Q[1], Q[10],
                Q[2], 3 * Q[6] + Q[3] - Q[2], 3 * Q[5] + Q[1] - Q[2], Q[11],
                Q[3], 3 * Q[9] + Q[1] - Q[3], 3 * Q[7] + Q[2] - Q[3], Q[12]]
    np.testing.assert_allclose(e, np.array(expected), atol=1e-13)


def test_tn1_is_fnmc_with_centre_node_eliminated_eq29():
    """r4 = (1/9) sum of the FNMC field at the 9 side points of Eq. (29) gives Eq. (32)."""
    side = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [2 / 3, 1 / 3, 0], [1 / 3, 2 / 3, 0],
                     [2 / 3, 0, 1 / 3], [1 / 3, 0, 2 / 3], [0, 2 / 3, 1 / 3], [0, 1 / 3, 2 / 3]])
    side = np.c_[side, np.zeros(9)]
    s = FNMC.shape()
    corner, centre = s[:12], s[12]
    weights = [sk(side).mean() for sk in corner]         # r4 = sum_k weights_k e_k
    for mine, sk, wk in zip(TN1.shape(), corner, weights):
        _same(mine, sk + wk * centre)


def test_cartesian_derivatives_by_cofactors_eq10():
    """d(xi..chi)/dx = N/V from the cofactors equals the inverse of the affine map."""
    v = rng.standard_normal((5, 3, 3))
    W = rng.uniform(0.01, 0.1, 5)
    det, C, L = vertex_cofactors(v, W)
    V = vertex_matrix(v, W)
    np.testing.assert_allclose(np.einsum("eij,ejk->eik", np.c_[C[:, :, None], L], V),
                               det[:, None, None] * np.eye(4), atol=1e-12)
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    np.testing.assert_allclose(np.abs(det), area * W, rtol=1e-12)     # V = A W
    # volume coordinates of x = xi v1 + eta v2 + zeta v3 + chi w come back
    b = rng.dirichlet([1, 1, 1], 5)
    c = rng.uniform(-1, 1, 5)
    w = triangle_director(v, W)
    x = np.einsum("ek,eki->ei", b, v) + c[:, None] * w
    np.testing.assert_allclose(volume_coordinates(x, v, W), np.c_[b, c], atol=1e-12)


def test_node_transformations_eq18_19_and_element_T():
    v = np.array([[[0.1, 0.2, 0.0], [1.3, 0.1, 0.2], [0.4, 0.9, -0.1]]])
    d = triangle_corner_directions(v, 0.05)[0]
    w = triangle_director(v, 0.05)[0]
    v1, v2, v3 = v[0]
    np.testing.assert_allclose(d[0], [v2 - v1, v3 - v1, w])     # T^1: a21 b21 c21 / a31 ... / w
    np.testing.assert_allclose(d[1], [v3 - v2, v1 - v2, w])     # T^2: a32 ... / a12 ...
    np.testing.assert_allclose(d[2], [v1 - v3, v2 - v3, w])     # T^3: a13 ... / a23 ...
    T1 = full_transformation(node_transformation(d[0]))         # the paper's 12 x 12 T^1
    assert T1.shape == (12, 12)
    np.testing.assert_allclose(T1[3:6, 3:6], (v2 - v1)[0] * np.eye(3))   # a21 I
    np.testing.assert_allclose(T1[3:6, 6:9], (v2 - v1)[1] * np.eye(3))   # b21 I
    np.testing.assert_allclose(T1[9:12, 9:12], w[2] * np.eye(3))          # w3 I
    # r_eta = r_x a21 + r_y b21 + r_z c21 (Eq. 16) for arbitrary Cartesian gradients
    p = rng.standard_normal(12)
    e = T1 @ p
    np.testing.assert_allclose(e[3:6], p[3:6] * 0 + (v2 - v1) @ p[3:12].reshape(3, 3))


def test_quadratic_completeness_of_the_printed_elements():
    """Pure bending (a quadratic field) from exact nodal data. FNMC (complete cubic) and SNQ
    (quadratic) reproduce it; TN1 and TN2 as printed (Eqs. 29/32 and 37) do not: for f = xi^2
    (value 1 and volume gradients -2 at node 1) TN1 gives xi^2 + (10/3) xi eta zeta (the centre
    node set to the mean of 9 boundary points, 19/81, instead of f(centroid) = 1/9), TN2 is
    off by 2/27 at the centroid. This is why TN1/TN2 are too stiff in bending on every mesh
    (validation/locking.py); it is the elements' definition, not a misprint we could mend."""
    from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, patch_mesh, transform_coordinates
    centre = np.array([[1 / 3, 1 / 3, 1 / 3, 0.0]])
    e = np.zeros(12)
    e[:3] = [1.0, -2.0, -2.0]
    assert TN1.tabulate(centre)[0][0] @ e - 1 / 9 == pytest.approx(10 / 81, abs=1e-15)
    assert TN2.tabulate(centre)[0][0] @ e - 1 / 9 == pytest.approx(2 / 27, abs=1e-15)

    def bend(X):                                   # w = x^2 + x y - y^2 / 2 over the patch
        x, y, z = X.T
        return np.c_[x, y, z + x**2 + x * y - y**2 / 2]

    def dbend(X):
        x, y, _ = X.T
        J = np.broadcast_to(np.eye(3), (len(X), 3, 3)).copy()
        J[:, 2, 0], J[:, 2, 1] = 2 * x + y, x - y
        return J
    law = SaintVenantKirchhoff(2.1e9, 0.3, 7860)
    rng = np.random.default_rng(0)
    error = {}
    for name in ("FNMC", "SNQ", "TN1Q", "TN1", "TN2"):
        mesh = patch_mesh(name, 1.0, 1.0, 0.05)
        kern = MeshKernels(mesh, law)
        el = np.repeat(np.arange(mesh.n_elements), 6)
        pts = np.c_[rng.dirichlet([1, 1, 1], size=len(el)), np.zeros(len(el))]
        q = transform_coordinates(mesh, mesh.q0, bend, dbend)
        error[name] = np.abs(kern.position_at(q, el, pts) - bend(kern.position_at(mesh.q0, el, pts))).max()
    assert error["FNMC"] < 1e-14 and error["SNQ"] < 1e-14 and error["TN1Q"] < 1e-14
    assert error["TN1"] > 1e-2 and error["TN2"] > 1e-2
    assert TN1Q.tabulate(centre)[0][0] @ e == pytest.approx(1 / 9, abs=1e-15)


def test_tn1q_is_fnmc_with_the_quadratic_preserving_centre_constraint():
    """TN1Q: r4 = 1/3 sum r_i + 1/18 sum of the corners' in-plane volume gradients, which is
    the centroid value of every quadratic (Taylor from each corner, averaged)."""
    s = FNMC.shape()
    weights = [1 / 3, 1 / 18, 1 / 18, 0] * 3
    for mine, sk, wk in zip(TN1Q.shape(), s[:12], weights):
        _same(mine, sk + wk * s[12])
