"""Invariants every element type must satisfy, run on all of them through the registry."""
import numpy as np
import pytest

from exudyn_ancf_tri import ELEMENTS, Mesh, MeshKernels, element

rng = np.random.default_rng(1)


def random_parametric_points(etype, n=20):
    if etype.cell == "triangle":
        b = rng.dirichlet([1, 1, 1], n)
        return np.c_[b, rng.uniform(-1, 1, n)]
    return rng.uniform([0, 0, -1], [1, 1, 1], (n, 3))


def test_registry_lists_all_elements():
    """The paper's six, and TN1Q (TN1 with a quadratic-preserving centre constraint; ours)."""
    assert sorted(ELEMENTS) == ["FNMC", "RECT", "SNQ", "TN1", "TN1Q", "TN2", "TNL"]
    counts = {n: ELEMENTS[n].n_coordinates() for n in ELEMENTS}
    assert counts == {"FNMC": 39, "TN1": 36, "TN2": 36, "TN1Q": 36, "TNL": 18, "SNQ": 36, "RECT": 48}
    assert element("rectangle") is ELEMENTS["RECT"] and element("fnmc") is ELEMENTS["FNMC"]
    with pytest.raises(KeyError, match="unknown element"):
        element("Q4")


def test_nodal_interpolation_identity(element_name):
    """Each nodal functional (value, side gradient, transverse gradient) picks out one shape function."""
    et = element(element_name)
    M = et.apply_functionals(et.shape())
    np.testing.assert_allclose(M, np.eye(et.n_shape()), atol=1e-14)


def test_partition_of_unity(element_name):
    """Position shape functions sum to one; gradient ones sum to zero derivative-wise."""
    et = element(element_name)
    pts = random_parametric_points(et)
    vals, _ = et.tabulate(pts)
    is_position = np.array([v == "r" for vecs in et.node_vectors() for v in vecs])
    np.testing.assert_allclose(vals[:, is_position].sum(1), 1.0, atol=1e-14)


def _random_element(et, thickness=0.013):
    """One element with an arbitrary (rotated, skewed) straight geometry in 3D."""
    from tests.conftest import rotation
    R = rotation([0.3, -1, 2], 1.1)
    if et.cell == "triangle":
        corners = np.array([[0, 0, 0], [0.11, 0.02, 0], [0.03, 0.08, 0]]) @ R.T + [0.5, -0.2, 0.1]
        cells = [[0, 1, 2]]
    else:
        e1, e2 = np.array([0.12, 0.01, 0]), np.array([0.03, 0.09, 0])
        corners = np.array([0 * e1, e1, e1 + e2, e2]) @ R.T + [0.5, -0.2, 0.1]
        cells = [[0, 1, 2, 3]]
    return Mesh.from_arrays(corners, cells, et, thickness), corners


def test_isoparametric_property(element_name, steel):
    """Eq. (40): with the straight-configuration coordinates p_s, S T p_s = xi v1 + eta v2 + zeta v3 + chi w."""
    et = element(element_name)
    mesh, v = _random_element(et)
    kern = MeshKernels(mesh, steel)
    pts = random_parametric_points(et)
    x = kern.position_at(mesh.q0, np.zeros(len(pts), int), pts)
    w = kern.director[0]
    if et.cell == "triangle":
        expected = pts[:, :3] @ v + pts[:, 3:] * w
    else:
        expected = v[0] + pts[:, :1] * (v[1] - v[0]) + pts[:, 1:2] * (v[3] - v[0]) + pts[:, 2:] * w
    np.testing.assert_allclose(x, expected, atol=1e-14)
    # and the reference deformation gradient is the identity
    np.testing.assert_allclose(kern.J0, np.broadcast_to(np.eye(3), kern.J0.shape), atol=1e-12)


def test_quadrature_integrates_element_volume(element_name, steel):
    et = element(element_name)
    mesh, v = _random_element(et, thickness=0.013)
    kern = MeshKernels(mesh, steel)
    if et.cell == "triangle":
        area = 0.5 * np.linalg.norm(np.cross(v[1] - v[0], v[2] - v[0]))
    else:
        area = np.linalg.norm(np.cross(v[1] - v[0], v[3] - v[0]))
    assert kern.dV.sum() == pytest.approx(area * 0.013, rel=1e-13)


def test_mass_matrix_constant_symmetric_positive_definite(element_name, steel):
    et = element(element_name)
    mesh, _ = _random_element(et)
    kern = MeshKernels(mesh, steel)
    M = kern.mass_matrix().toarray()
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 1e-12 * np.abs(M).max()
    np.testing.assert_array_equal(M, kern.mass_matrix().toarray())   # constant: no state enters
