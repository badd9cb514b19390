"""Tests written for the survivors of tools/mutation.py (issue 14, item 4): each one fails
against the mutant named in its docstring (checked by hand and by ``python tools/mutation.py
--only ID``) and passes on the clean code."""
import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, plate, rectangle_triangulation


@pytest.mark.parametrize("point", [[0.3, 0.12, 0.0], [0.71, 0.05, 0.0], [0.18, 0.33, 0.0]])
def test_weighted_marker_of_a_rectangle_sits_at_its_point(point):
    """Mutant bridge-quad-marker-order (bilinear weights of RECT corners 3 and 4 swapped): the
    marker between nodes of a RECT plate must sit at the straight-mesh point it was made for.
    The weights are exact for a flat reference (bilinear interpolation of a parallelogram's
    corners reproduces any point in it), so the tolerance is round-off."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("RECT", 1.0, 0.4, 0.01, nm=2)                     # 0.5 x 0.2 cells
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    node, corners, w = body._marker_weights(point)
    assert node is None and len(corners) == 4                      # really between nodes
    np.testing.assert_allclose(body.marker_reference_position(point), point, rtol=0, atol=1e-14)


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


def _sheared(xy):
    """Flat but sheared stress-free reference X = (x + 0.3 y, y, 0): J0 is not orthogonal, so a
    line direction s and J0^-1 s differ (on J0 = I, the plates of the other tests, they agree)."""
    x, y = xy[:, 0], xy[:, 1]
    return np.c_[x + 0.3 * y, y, 0 * x], np.c_[1 + 0 * x, 0 * x, 0 * x], np.c_[0.3 + 0 * x, 1 + 0 * x, 0 * x]


def _connector_residuals(mbs, mesh, connectors, t, R, position):
    """Largest |residual| of the connectors' own constraint callbacks (frame connectors of
    connections.py: ground or prescribed frames, no frame coordinates) at time t when every
    connected node has the position ``position(X)`` (X: its reference position) and the
    gradient vectors g = R g0."""
    out = []
    for c in connectors:
        obj = mbs.GetObject(c)
        fn = obj["constraintUserFunction"]["function"]
        k = int(obj["name"].split("node ")[1].split()[0])
        block = mesh.q0[mesh.node_coordinates(k)].reshape(-1, 3)
        q = position(block[0]) if obj["name"].endswith("position") else (block[1:] @ R.T).ravel()
        out.append(np.asarray(fn(mbs, t, c, list(q), [0.0] * len(q), False)))
    return np.abs(np.concatenate(out)).max()


def test_hinge_line_lets_a_sheared_reference_turn_about_the_line():
    """Mutant conn-hinge-line-coefficients (hinge coefficients J0 s instead of J0^-1 s): a rigid
    rotation about the hinge line satisfies every hinge equation; a rotation about another axis
    does not. The equations are evaluated through the connectors' own callbacks at the rotated
    nodal coordinates (positions on the line unchanged, gradient vectors g -> R g); both are
    exact, so the tolerance is round-off."""
    from exudyn_ancf_tri import add_hinge
    from tests.conftest import rotation
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=1, reference=_sheared)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    line = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.0))
    cons = add_hinge(body, line)
    s = np.array([0.3, 1.0, 0.0]) / np.hypot(0.3, 1.0)             # the line in the reference
    same = lambda X: X                                             # the line's nodes stay
    assert _connector_residuals(mbs, mesh, cons, 0.0, rotation(s, 0.7), same) < 1e-12
    assert _connector_residuals(mbs, mesh, cons, 0.0, rotation([0, 0, 1], 0.7), same) > 0.1   # it can tell


def test_prescribed_motion_turns_the_nodes_about_their_centroid():
    """Mutant conn-prescribed-centre-dropped (the driven frame's origin d - R c instead of
    c + d - R c): with the default centre, the nodes' centroid c (here 0.41 m from the origin,
    where the existing test puts its centre), r = c + d(t) + R(t) (X - c) and g = R(t) g0 satisfy
    every connector exactly (round-off tolerance), and the frame about the origin does not."""
    from exudyn_ancf_tri import add_prescribed_motion
    from tests.conftest import rotation
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.4, 0.2, 0.01, nm=1, pattern="symmetric")
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    edge = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.4))
    c = mesh.straight[edge].mean(axis=0)
    motion = lambda t: (np.array([0.0, 0.02, 0.05]) * t, rotation([0.2, 0.1, 1.0], 0.8 * t))
    cons = add_prescribed_motion(body, edge, motion)
    d, R = motion(0.5)
    assert _connector_residuals(mbs, mesh, cons, 0.5, R, lambda X: c + d + R @ (X - c)) < 1e-12
    assert _connector_residuals(mbs, mesh, cons, 0.5, R, lambda X: d + R @ X) > 0.05      # it can tell


@pytest.mark.parametrize("name", ["FNMC", "TNL", "RECT"])
@pytest.mark.parametrize("chi", [1.0, -0.6])
def test_located_points_off_the_mid_surface_are_off_it(name, chi):
    """Mutant kern-locate-chi-dropped (``MeshKernels.locate`` putting a triangle's point on the
    mid-surface whatever chi): the material point located at (x, y, 0) and chi lies at
    z = chi h / 2 on a flat plate; sensors off the mid-surface use it (add_position_sensor,
    add_strain_sensor with chi). Exact (the straight fibre), round-off tolerance."""
    from exudyn_ancf_tri import MeshKernels
    h = 0.02
    mesh = plate(name, 0.4, 0.2, h, nm=2)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    point = np.array([0.13, 0.07, 0.0])
    for e, p in kern.locate(point, chi=chi):
        x = kern.position_at(mesh.q0, [e], p[None])[0]
        np.testing.assert_allclose(x, point + [0, 0, chi * h / 2], rtol=0, atol=1e-14)


def test_midside_directors_of_a_fitted_surface_are_as_good_as_the_fits():
    """Mutant fileio-fit-dv-factor (the fitted surface's dX/dv without the 2 of its dv^2 term):
    SNQ's mid-side nodes take their director from the nearest corner's quadratic fit evaluated
    half an edge away, so a wrong derivative of the fit shows there (at the corners du = dv = 0
    and the fit's own gradients are used). A spherical cap (radius 1, 0.8 x 0.8, 4 x 4 squares)
    from points: measured max director error at the mid-side nodes 1.0x that at the corners
    (0.7-1.3x on 2 x 2 ... 8 x 8), the mutant 3.7x (4.5-5.2x); bound 2x."""
    from exudyn_ancf_tri.meshes.reading import curved_mesh
    pts, tris = rectangle_triangulation(0.8, 0.8, 4, 4, "asymmetric")
    x, y = pts[:, 0] - 0.4, pts[:, 1] - 0.4
    P = np.c_[x, y, np.sqrt(1.0 - x**2 - y**2) - 1.0]                # sphere about (0, 0, -1)
    mesh = curved_mesh(P, tris, "SNQ", 0.01)

    def director_error(nodes):
        X = mesh.positions(mesh.q0)[nodes]
        d = np.array([mesh.q0[mesh.node_coordinates(k)][3:] for k in nodes])
        n = (X - [0.0, 0.0, -1.0]) / np.linalg.norm(X - [0.0, 0.0, -1.0], axis=1)[:, None]
        return np.abs(d - n).max()

    corner = director_error(np.arange(mesh.n_corner_nodes))
    midside = director_error(np.unique(mesh.connectivity[:, 3:]))
    assert midside < 2.0 * corner, (midside, corner)


def test_mass_of_a_twisted_plate_is_density_thickness_area_of_the_helicoid():
    """Mutant mesh-map-normal-not-unit (map_reference's r_z = X_x x X_y, not normalized): the
    reference fibre then has length |X_x x X_y| h, so the shell is thicker than h wherever the
    map stretches area (on the cylinder, an isometry, nothing shows). A twisted plate (1 x 0.5 x
    0.01 m, 1.5 rad/m) is a piece of a helicoid, area L (W/2 sqrt(1 + t^2 W^2) + asinh(t W)/(2 t));
    its mass is rho h area (the h^3 Gaussian-curvature term of a shell's volume is 1e-6 here).
    Measured FNMC error -1.21e-2 (2 x 2 macro-elements) and -3.04e-3 (4 x 4): the interpolation
    error of the reference, converging as h^2 (ratio 0.251); the mutant +8.2 % and +9.0 %."""
    from exudyn_ancf_tri import MeshKernels, twisted_plate
    L, W, h, t, rho = 1.0, 0.5, 0.01, 1.5, 7800.0
    area = L * (0.5 * W * np.sqrt(1 + t**2 * W**2) + np.arcsinh(t * W) / (2 * t))
    err = []
    for nm in (2, 4):
        mesh = plate("FNMC", L, W, h, nm=nm, reference=twisted_plate(t))
        m = MeshKernels(mesh, SaintVenantKirchhoff(2e9, 0.0, rho)).mass_properties()["mass"]
        err.append(m / (rho * h * area) - 1)
    assert abs(err[1]) < 4e-3, err
    assert 0.2 < err[1] / err[0] < 0.3, err                          # h^2 convergence, same sign


@pytest.mark.parametrize("name", ["FNMC", "SNQ"])
def test_deformation_gradient_is_in_the_local_shell_frame_on_a_shallow_shell(name):
    """Mutant kern-flat-frame-tolerance (the local shell frame snapped to the global axes when
    within 1e-2 of them, not only at round-off): on a shallow spherical cap (radius 20 m over
    0.2 x 0.2 m, frames within 0.007 rad of x, y, z) strains and stresses must still come out in
    the frame (t1, t2, n) of the reference, what a plane-stress-type law and the output rely on.
    For the homogeneous map x = F_g X (exact for every element), dr/dX expressed in that frame
    is F_g R, R = shell_frame(J0); the snapped frame gives F_g, off by F_g (R - I) ~ 1e-3.
    Round-off tolerance."""
    from exudyn_ancf_tri import MeshKernels, spherical_cap, transform_coordinates
    from exudyn_ancf_tri.kernels.kinematics import shell_frame
    from tests.conftest import affine_map
    mesh = plate(name, 0.2, 0.2, 0.005, nm=2, reference=spherical_cap(20.0, (0.1, 0.1)))
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    Fg = np.array([[1.01, 0.02, 0.0], [-0.01, 0.99, 0.03], [0.0, 0.01, 1.02]])
    q = transform_coordinates(mesh, mesh.q0, *affine_map(Fg, [0.0, 0.0, 0.0]))
    R = shell_frame(kern.J0, kern.director)
    assert np.abs(R - np.eye(3)).max() > 1e-4                       # really not the global axes
    np.testing.assert_allclose(kern.deformation_gradient(q), Fg @ R, rtol=0, atol=1e-12)


def _weld_residual(mbs, welds, A, B, R):
    """Largest |residual| of native linear weld connectors (Exudyn's form scalingMarker1 q1 -
    scalingMarker0 q0 - offset = 0, the connectors' own parameters) when both plates' nodes
    are turned rigidly: positions R X, gradients R g."""
    worst = 0.0
    for c in welds:
        obj = mbs.GetObject(c)
        a, b = (int(v) for v in obj["name"].split("node ")[1].split()[0:3:2])
        pos = obj["name"].endswith("position")
        qa = A.mesh.q0[A.mesh.node_coordinates(a)].reshape(-1, 3) @ R.T
        qb = B.mesh.q0[B.mesh.node_coordinates(b)].reshape(-1, 3) @ R.T
        qa, qb = (qa[0], qb[0]) if pos else (qa[1:].ravel(), qb[1:].ravel())
        res = (np.asarray(obj["scalingMarker1"]) @ qb - np.asarray(obj["scalingMarker0"]) @ qa
               - np.asarray(obj["offset"]))
        worst = max(worst, np.abs(res).max())
    return worst


def _welded_pair(gap=0.0):
    """Two FNMC plates on the sheared reference, B's straight mesh moved by (0.5 + gap, 0, 0),
    welded along their common edge x = 0.5."""
    from exudyn_ancf_tri import add_weld
    mbs = exu.SystemContainer().AddSystem()
    law = SaintVenantKirchhoff(2.1e9, 0.0, 7800.0)
    A = add_plate(mbs, plate("FNMC", 0.5, 0.4, 0.01, nm=1, reference=_sheared), law)
    B = add_plate(mbs, plate("FNMC", 0.5, 0.4, 0.01, nm=1, reference=_sheared, origin=(0.5 + gap, 0.0, 0.0)), law)
    edge = np.flatnonzero(np.isclose(A.mesh.straight[:, 0], 0.5))
    welds = add_weld(A, edge, B)
    assert len(welds) == 2 * len(edge)
    return mbs, A, B, welds


def test_weld_on_a_sheared_reference_holds_in_a_rigid_rotation():
    """Mutant conn-weld-map-transposed (the weld's gradient map G from J0a^T instead of J0a,
    the same where J0a is symmetric, e.g. on the global axes of the other tests): two plates
    on one sheared reference X = (x + 0.3 y, y, 0) welded along their common edge must satisfy
    every weld equation when both turn rigidly together. Exact, round-off tolerance."""
    from tests.conftest import rotation
    mbs, A, B, welds = _welded_pair()
    assert _weld_residual(mbs, welds, A, B, rotation([0.3, -0.5, 1.0], 0.9)) < 1e-12


def test_weld_between_nodes_a_hair_apart_starts_satisfied():
    """Mutant conn-linear-offset-sign (the linear connector's offset c = -(S0 q0 + S1 q1) of the
    reference with the wrong sign): partners are found within 1e-9 of the size, so two nodes
    3e-10 m apart are welded; the reference, and a rigid turn keeping the offset, must satisfy
    the equations exactly at the reference (the system starts consistent; round-off of 1 m
    sized coordinates: 1e-16). The mutant leaves 6e-10 m."""
    mbs, A, B, welds = _welded_pair(gap=3e-10)
    assert _weld_residual(mbs, welds, A, B, np.eye(3)) < 1e-13
