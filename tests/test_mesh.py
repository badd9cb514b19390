"""Mesh generators, automatic extra nodes, curved references and input checks."""
import numpy as np
import pytest

from exudyn_ancf_tri import (Mesh, MeshKernels, SaintVenantKirchhoff, cylindrical_panel, plate,
                             rectangle_triangulation, spherical_cap, twisted_plate)


@pytest.mark.parametrize("nm", [1, 3])
def test_macro_element_counts(nm):
    pts, tris = rectangle_triangulation(1.0, 1.0, nm, nm, "symmetric")
    assert len(tris) == 8 * nm**2 and len(pts) == (2 * nm + 1) ** 2
    pts, tris = rectangle_triangulation(1.0, 1.0, nm, nm, "asymmetric")
    assert len(tris) == 2 * nm**2 and len(pts) == (nm + 1) ** 2


def test_extra_nodes_added():
    snq = plate("SNQ", 1, 1, 0.1, nm=2, pattern="symmetric")        # 32 triangles, 25 corners
    assert snq.n_corner_nodes == 25
    # one mid-side node per unique edge: (3 * 32 + 16 boundary edges) / 2 = 56
    assert snq.n_nodes - 25 == 56
    mid = snq.straight[snq.connectivity[:, 3]]
    np.testing.assert_allclose(mid, snq.straight[snq.connectivity[:, :2]].mean(1))
    fn = plate("FNMC", 1, 1, 0.1, nm=2, pattern="symmetric")
    assert fn.n_nodes == 25 + 32 and fn.n_coordinates == 25 * 12 + 32 * 3
    np.testing.assert_allclose(fn.straight[25:], fn.straight[fn.connectivity[:, :3]].mean(1))


def test_coordinate_layout():
    m = plate("TN1", 1, 1, 0.1, nm=1, pattern="asymmetric")
    assert m.coordinate_index(2, "r_z", "x") == 2 * 12 + 9
    k = m.node_at([1, 1, 0])
    np.testing.assert_array_equal(m.q0[m.node_coordinates(k)], [1, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="no node at"):
        m.node_at([0.5, 0.3, 0])


@pytest.mark.parametrize("surface", [cylindrical_panel(0.8), twisted_plate(1.5), spherical_cap(2.0, (0.5, 0.5))],
                         ids=["cylinder", "twisted", "sphere"])
@pytest.mark.parametrize("name", ["FNMC", "TN1", "TN2", "SNQ", "RECT"])
def test_curved_reference_is_stress_free(surface, name, steel):
    """Sec. 7.2: only the reference coordinates change. (Strain, force and energy at q = q0 are
    zero by construction, u = q - q0, whatever the reference: not asserted here. What can be
    wrong, the reference inside the elements and its tangents, is tests/test_generators.py.)"""
    mesh = plate(name, 1.0, 1.0, 0.05, nm=2, pattern="symmetric", reference=surface)
    # the shell really is curved: positions follow the map at the nodes
    X, _, _ = surface(mesh.straight[:, :2])
    np.testing.assert_allclose(mesh.positions(mesh.q0), X, atol=1e-15)


def test_cylinder_volume_converges(steel):
    """A quarter-turn cylindrical panel carries its true volume in the limit. The ANCF
    elements interpolate r_z (hence the normal) linearly in-plane (s4 = xi chi), so
    |J0| and the volume converge as h^2; SNQ's quadratic normal field gives h^4."""
    R, W, length = 1.0, 0.02, np.pi / 2
    exact = steel.density * length * 0.5 * W
    def error(name, nm):
        mesh = plate(name, length, 0.5, W, nm=nm, pattern="symmetric", reference=cylindrical_panel(R))
        return abs(MeshKernels(mesh, steel).mass_properties()["mass"] / exact - 1)
    for name, order in (("FNMC", 2), ("TN2", 2), ("SNQ", 4)):
        errs = [error(name, nm) for nm in (2, 4)]
        rate = np.log(errs[0] / errs[1]) / np.log(2)
        assert rate == pytest.approx(order, abs=0.15), (name, errs)
    assert error("FNMC", 4) < 4e-3


@pytest.mark.parametrize("points, cells, message", [
    ([[0, 0], [1, 0], [2, 0]], [[0, 1, 2]], "zero area"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 2, 1]], r"ordered clockwise .* e\.g\. \[1, 2, 0\]"),
    ([[0, 0], [1, 0], [0, 1], [5, 5]], [[0, 1, 2]], r"node\(s\) \[3\] are not referenced"),
    ([[0, 0], [1, 0], [0, 1], [1, 0]], [[0, 1, 2], [3, 2, 1]], r"duplicated nodes \[1, 3\]"),
    ([[0, 0], [1, 0], [0, np.inf]], [[0, 1, 2]], "non-finite"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1, 3]], "outside"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1]], r"cells of shape \(E, 3\)"),
    ([0, 0, 1], [[0, 1, 2]], r"shape \(N, 2\) or \(N, 3\)"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1, 1]], "repeat a node"),
])
def test_bad_meshes_are_rejected_with_reason(points, cells, message):
    with pytest.raises(ValueError, match=message):
        Mesh.from_arrays(points, cells, "TN1", 0.01)


def test_inconsistent_orientation_in_3d():
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 1]]
    with pytest.raises(ValueError, match="inconsistently oriented"):
        Mesh.from_arrays(pts, [[0, 1, 2], [1, 2, 3]], "TN1", 0.01)
    Mesh.from_arrays(pts, [[0, 1, 2], [2, 1, 3]], "TN1", 0.01)     # consistent: fine


@pytest.mark.parametrize("thickness", [0.0, -0.1, np.nan])
def test_bad_thickness(thickness):
    with pytest.raises(ValueError, match="thickness must be positive"):
        plate("FNMC", 1, 1, thickness)


def test_bad_generators_and_shapes(steel):
    with pytest.raises(ValueError, match="pattern must be"):
        rectangle_triangulation(1, 1, 2, 2, "diagonal")
    with pytest.raises(ValueError, match="nx must be a positive integer"):
        rectangle_triangulation(1, 1, 0, 2)
    with pytest.raises(ValueError, match="length must be positive"):
        plate("TN2", -1, 1, 0.1)
    with pytest.raises(ValueError, match="not parallelograms"):
        Mesh.from_arrays([[0, 0], [1, 0], [1.3, 1], [0, 1]], [[0, 1, 2, 3]], "RECT", 0.1)
    kern = MeshKernels(plate("TN2", 1, 1, 0.1), steel)
    with pytest.raises(ValueError, match="acceleration must have shape"):
        kern.body_force([0, -9.81])
    with pytest.raises(ValueError, match=r"points must have shape \(1, 4\)"):
        kern.strain_at(kern.mesh.q0, [0], [[0.3, 0.3, 0.4]])
    with pytest.raises(ValueError, match=r"coordinate vector must have shape \(\d+,\), got \(5,\)"):
        kern.elastic_force(np.zeros(5))


def _panel(element, x0, length, nx, radius=2.0, width=0.6, thickness=0.05):
    pts, tris = rectangle_triangulation(length, width, nx, 1, "symmetric")
    pts = pts + [x0, 0.0, 0.0]
    return Mesh.from_arrays(pts, tris, element, thickness, reference=cylindrical_panel(radius))


@pytest.mark.parametrize("name", ["FNMC", "TNL", "SNQ"])
def test_half_model_with_symmetry_plane_equals_full_model(name, steel):
    """A cylindrical panel, clamped on its straight edges x = +-a and sagging under its
    weight (large deflection): the half x in [0, a] with symmetry_coordinates on x = 0
    gives the full model's displacements. Gradients along (r_x) and across (r_y, r_z)
    the plane are both exercised."""
    from exudyn_ancf_tri.kernels.statics import solve_static

    def solve(mesh, fixed):
        kern = MeshKernels(mesh, steel)
        q, _ = solve_static(kern, mesh.q0, fixed, kern.body_force([0, 0, -4e4]), load_steps=3)
        return q

    def clamped(mesh, x):
        nodes = np.flatnonzero(np.isclose(mesh.straight[:, 0], x))
        return np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in nodes])

    full = _panel(name, -0.5, 1.0, 2)
    q_full = solve(full, np.r_[clamped(full, -0.5), clamped(full, 0.5)])
    half = _panel(name, 0.0, 0.5, 1)
    on_plane = np.flatnonzero(np.isclose(half.straight[:, 0], 0.0))
    fixed = np.r_[clamped(half, 0.5), half.symmetry_coordinates(on_plane, "x")]
    q_half = solve(half, fixed)
    sag = full.positions(q_full) - full.positions(full.q0)
    assert np.abs(sag[:, 2]).max() > 0.02                      # a large deflection, not a linear one
    for k in range(half.n_nodes):
        j = full.node_at(half.straight[k])
        np.testing.assert_allclose(q_half[half.node_coordinates(k)], q_full[full.node_coordinates(j)], atol=1e-9)


def test_symmetry_coordinates_reject_a_plane_that_is_not_one(steel):
    mesh = _panel("FNMC", 0.0, 0.5, 1)
    inside = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.25))
    with pytest.raises(ValueError, match="neither in nor normal to the symmetry plane with normal x"):
        mesh.symmetry_coordinates(inside, "x")
    with pytest.raises(ValueError, match="axis must be 'x', 'y' or 'z'"):
        mesh.symmetry_coordinates(inside, "n")


@pytest.mark.parametrize("name", ["FNMC", "SNQ", "TNL"])
def test_tube_is_closed_by_ties_and_stress_free(name, steel):
    from exudyn_ancf_tri import tube
    mesh = tube(name, 0.05, 1.0, 0.002, 6, 2)
    seam_nodes = 2 * 2 + 1 + (2 * 2 if name == "SNQ" else 0)       # corner nodes (+ mid-sides) along the seam
    assert len(mesh.ties) == seam_nodes
    for a, b in mesh.ties:
        np.testing.assert_allclose(mesh.q0[mesh.node_coordinates(a)], mesh.q0[mesh.node_coordinates(b)], atol=1e-15)
    r = np.hypot(*mesh.positions(mesh.q0)[:, [0, 2]].T)
    np.testing.assert_allclose(r, 0.05, rtol=1e-12)
    # (zero strain energy at q0 holds by construction; the reference between the nodes:
    # tests/test_generators.py::test_tube_reference_follows_the_cylinder)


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
