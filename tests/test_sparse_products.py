"""kernels.sparse_products: the allocation-free sparse operations of the callbacks, against scipy."""
import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri import SaintVenantKirchhoff, plate
from exudyn_ancf_tri.kernels import MeshKernels
from exudyn_ancf_tri.kernels.sparse_products import SubPattern, subtract_product


def _kernels():
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    return MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860))


def test_sub_pattern_equals_scipy_slicing():
    kern = _kernels()
    rng = np.random.default_rng(1)
    K = kern.tangent_stiffness(u=1e-3 * rng.standard_normal(kern.n))
    keep = np.sort(rng.choice(kern.n, kern.n - 9, replace=False))
    sub = SubPattern(*kern.csr_pattern[:2], keep)
    assert sub.matches(K)
    A = sub.matrix(sub.take(K.data))
    ref = K[keep][:, keep]
    assert A.shape == ref.shape
    assert np.array_equal(A.toarray(), ref.toarray())
    M = kern.mass_matrix()[keep][:, keep]                         # the mass pattern lies in K's
    assert np.array_equal(sub.matrix(sub.aligned(M)).toarray(), M.toarray())
    pattern = sub.matrix(np.ones(len(sub.select))).toarray()
    i, j = np.argwhere(pattern == 0)[0]                            # a coordinate pair no element couples
    assert sub.aligned(sp.csr_matrix(([1.0], ([i], [j])), shape=M.shape)) is None
    other = K.copy()
    other.data[0] = 0.0
    other.eliminate_zeros()
    assert not sub.matches(other)


def test_subtract_product_in_place():
    rng = np.random.default_rng(2)
    A = sp.random(40, 30, density=0.2, random_state=3, format="csr")
    x, out = rng.standard_normal(30), rng.standard_normal(40)
    ref = out - A @ x
    res = subtract_product(A, x, out)
    assert res is out
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-14)
