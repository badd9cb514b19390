"""Curved-reference generators against their analytic surfaces, inside the elements.

The kernels work on u = q - q0, so a wrong reference is stress free by construction: a test at
q = q0 cannot see it. What can be wrong is the reference geometry itself, so this checks, at
every element's mid-surface quadrature points, the interpolated reference position r(q0)
against the analytic surface X(x, y) (typed here, not taken from the generator) and the
reference gradients dr/dx, dr/dy against the surface's tangents (central differences of that
X), on a mesh and its refinement: errors must fall at the interpolation's rate.

Measured rates (error(n) / error(2n), n = 2 -> 4, cylinder / twisted / cap; positions, tangents):
FNMC, RECT ~16 / ~8 (h^4 / h^3, bicubic-complete), TN1Q, SNQ ~8 / ~4 (h^3 / h^2), TN1, TN2, TNL
~4 / ~2 (h^2 / h). A generator's gradient scaled by 0.8 (issue 14) leaves O(1) tangent errors
(no convergence) and O(h) position errors.
"""
import numpy as np
import pytest

from exudyn_ancf_tri import (cylindrical_panel, plate, rectangle_triangulation, spherical_cap, tube,
                             twisted_plate)
from exudyn_ancf_tri.kernels.kinematics import shape_gradients

#: (position, tangent) convergence orders of the reference interpolation, measured (see above)
ORDERS = {"FNMC": (4, 3), "RECT": (4, 3), "TN1Q": (3, 2), "SNQ": (3, 2), "TN1": (2, 1), "TN2": (2, 1), "TNL": (2, 1)}
R_CYL, TWIST, R_CAP, CAP_CENTRE = 0.8, 1.5, 2.0, (0.5, 0.5)


def cylinder_X(xy, R=R_CYL, axis_z=-R_CYL):
    a = xy[:, 0] / R
    return np.c_[R * np.sin(a), xy[:, 1], axis_z + R * np.cos(a)]


def twisted_X(xy, k=TWIST):
    return np.c_[xy[:, 0], xy[:, 1] * np.cos(k * xy[:, 0]), xy[:, 1] * np.sin(k * xy[:, 0])]


def cap_X(xy, R=R_CAP, c=CAP_CENTRE):
    return np.c_[xy, np.sqrt(R**2 - (xy[:, 0] - c[0]) ** 2 - (xy[:, 1] - c[1]) ** 2) - R]


def tangents(X, xy, h=1e-6):
    """Central differences of the analytic X (error ~h^2 X''' ~ 1e-12)."""
    ex, ey = np.array([h, 0.0]), np.array([0.0, h])
    return (X(xy + ex) - X(xy - ex)) / (2 * h), (X(xy + ey) - X(xy - ey)) / (2 * h)


def reference_errors(mesh, X):
    """Max |r(q0) - X| and max |dr/dx - X_x|, |dr/dy - X_y| at the element's quadrature points
    moved to the mid-surface (chi = 0), straight point from the corners (affine triangle /
    parallelogram map)."""
    et = mesh.element
    rule = et.default_rule()
    pts = rule.points[rule.points[:, -1] == rule.points[0, -1]].copy()
    pts[:, -1] = 0.0
    D, _, T, _ = et.element_geometry(mesh.corner_vertices(), mesh.thickness)
    N, G = shape_gradients(et, pts, D, T)                      # (E, P, A), (E, P, A, 3)
    x0 = mesh.q0[mesh.element_dofs].reshape(mesh.n_elements, -1, 3)
    r = np.einsum("epa,eai->epi", N, x0).reshape(-1, 3)
    J = np.einsum("eai,epaj->epij", x0, G).reshape(-1, 3, 3)
    v = mesh.corner_vertices()
    if et.cell == "triangle":
        xs = np.einsum("pk,ekj->epj", pts[:, :3], v)
    else:
        xs = v[:, None, 0] + pts[None, :, :1] * (v[:, None, 1] - v[:, None, 0]) \
            + pts[None, :, 1:2] * (v[:, None, 3] - v[:, None, 0])
    xy = xs.reshape(-1, 3)[:, :2]
    Xx, Xy = tangents(X, xy)
    return np.abs(r - X(xy)).max(), max(np.abs(J[:, :, 0] - Xx).max(), np.abs(J[:, :, 1] - Xy).max())


def assert_converges(name, coarse, fine, scale):
    """Error ratio coarse / fine at least 2^(order - 0.5) for positions and tangents, and the
    fine tangent error small against the surface's own scale."""
    for what, c, f, p in zip(("position", "tangent"), coarse, fine, ORDERS[name]):
        assert c / f > 2 ** (p - 0.5), f"{name} {what} error {c:.3g} -> {f:.3g} (rate {np.log2(c / f):.2f} < {p})"
    bound = 0.1 if ORDERS[name][1] > 1 else 0.3                  # TNL's linear field: 0.19 measured
    assert fine[1] < bound * scale, f"{name} tangent error {fine[1]:.3g} at the fine mesh"


SURFACES = {"cylinder": (cylindrical_panel(R_CYL), cylinder_X),
            "twisted": (twisted_plate(TWIST), twisted_X),
            "cap": (spherical_cap(R_CAP, CAP_CENTRE), cap_X)}


@pytest.mark.parametrize("surface", sorted(SURFACES))
@pytest.mark.parametrize("name", sorted(ORDERS))
def test_mapped_plate_reference_follows_the_surface(surface, name):
    gen, X = SURFACES[surface]
    errs = [reference_errors(plate(name, 1.0, 1.0, 0.05, nm=nm, pattern="symmetric", reference=gen), X)
            for nm in (2, 4)]
    assert_converges(name, *errs, scale=1.0)


@pytest.mark.parametrize("name", ["FNMC", "TN1Q", "SNQ", "TNL"])
def test_tube_reference_follows_the_cylinder(name):
    R = 0.05
    X = lambda xy: cylinder_X(xy, R, 0.0)
    errs = [reference_errors(tube(name, R, 0.2, 0.005, n, 1), X) for n in (4, 8)]
    assert_converges(name, *errs, scale=1.0)


@pytest.mark.parametrize("name", ["FNMC", "SNQ"])
def test_hemisphere_map_follows_the_sphere(name):
    """validation/obstacle_course.py's sphere map (meridian arc x, equator arc y)."""
    from validation.obstacle_course import hemisphere_map
    R, th0 = 10.0, np.pi / 10

    def X(xy):
        th, ph = th0 + xy[:, 0] / R, xy[:, 1] / R
        return R * np.c_[np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)]
    gen = hemisphere_map(R, th0)
    L = R * (np.pi / 2 - th0)
    errs = [reference_errors(plate(name, L, R * np.pi / 2, 0.04, nm=n, pattern="symmetric", reference=gen), X)
            for n in (2, 4)]
    assert_converges(name, *errs, scale=1.0)


@pytest.mark.parametrize("nx, ny", [(1, 1), (3, 2)])
def test_asymmetric_pattern_cuts_along_the_rising_diagonal(nx, ny):
    """Mutant mesh-asymmetric-diagonal: Fig. 11's asymmetric pattern cuts every macro square by
    its diagonal from the lower-left to the upper-right corner (the module's and the paper's
    mesh; mass and rigid-body checks cannot see the other diagonal). Each triangle then has a
    right angle at the lower-right or upper-left corner, and both triangles of a square hold
    its lower-left and upper-right corners."""
    L, H = 1.2, 0.8
    pts, tris = rectangle_triangulation(L, H, nx, ny, "asymmetric")
    dx, dy = L / nx, H / ny
    v = pts[tris]                                                  # (2 nx ny, 3, 3)
    lo = v.min(axis=1)                                             # lower-left corner of its square
    for tri, low in zip(v, lo):
        rel = np.round((tri - low)[:, :2] / [dx, dy]).astype(int)
        corners = {tuple(r) for r in rel}
        assert (0, 0) in corners and (1, 1) in corners, f"triangle {tri[:, :2].tolist()} misses the diagonal"
