"""Straight-triangle geometry of the paper (core/geometry.py): volume coordinates."""
import numpy as np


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
