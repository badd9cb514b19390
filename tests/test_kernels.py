"""Mesh kernels: mass properties, rigid-body motion, derivative checks, fixed sparsity."""
import numpy as np
import pytest

from exudyn_ancf_tri import (ElementInversionError, MeshKernels, SaintVenantKirchhoff, plate,
                             transform_coordinates)
from tests.conftest import PLATE_91, affine_map, large_deformation, rotation

PATTERNS = ["asymmetric", "symmetric"]


@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("nm", [1, 2])
def test_sec91_mass_and_inertia(element_name, pattern, nm, steel):
    """Sec. 9.1: m = 0.786 kg, Ixx = Iyy = 6.6155e-4, Izz = 1.3100e-3 kg m^2 about the centre."""
    mesh = plate(element_name, **PLATE_91, nm=nm, pattern=pattern)
    props = MeshKernels(mesh, steel).mass_properties()
    assert props["mass"] == pytest.approx(0.786, rel=1e-12)
    np.testing.assert_allclose(props["centre_of_mass"], [0.05, 0.05, 0.0], atol=1e-15)
    I = props["inertia"]
    np.testing.assert_allclose(np.diag(I), [6.6155e-4, 6.6155e-4, 1.3100e-3], rtol=1e-12)
    np.testing.assert_allclose(I - np.diag(np.diag(I)), 0, atol=1e-14 * I[2, 2])


def deformed_state(mesh, noise=1e-4, seed=3):
    phi, dphi = large_deformation(scale=0.1)
    q = transform_coordinates(mesh, mesh.q0, phi, dphi)
    return q + noise * np.random.default_rng(seed).standard_normal(q.shape) * 0.01


@pytest.fixture
def kernels_91(element_name, steel):
    return MeshKernels(plate(element_name, **PLATE_91, nm=1, pattern="symmetric"), steel)


def test_rigid_body_motion_gives_zero_strain_and_force(kernels_91):
    """An arbitrary large rotation plus translation of the reference: zero strain, zero force."""
    mesh = kernels_91.mesh
    R = rotation([1, -2, 0.5], 2.3)
    q = transform_coordinates(mesh, mesh.q0, *affine_map(R, [0.4, -1.0, 2.0]))
    F = kernels_91.deformation_gradient(q)
    E = 0.5 * (np.einsum("eqki,eqkj->eqij", F, F) - np.eye(3))
    assert np.abs(E).max() < 1e-12      # round-off: translations of 2 m on 0.05 m elements
    # force scale: 1e-3 uniform stretch of the same plate
    stretch = transform_coordinates(mesh, mesh.q0, *affine_map(np.diag([1.001, 1, 1]), [0, 0, 0]))
    scale = np.abs(kernels_91.elastic_force(stretch)).max()
    assert np.abs(kernels_91.elastic_force(q)).max() < 1e-10 * scale
    assert kernels_91.strain_energy(q) < 1e-20 * kernels_91.strain_energy(stretch) + 1e-30


def test_elastic_force_is_minus_energy_gradient(kernels_91):
    q = deformed_state(kernels_91.mesh)
    Q = kernels_91.elastic_force(q)
    rng = np.random.default_rng(0)
    for _ in range(3):
        d = rng.standard_normal(q.shape)
        d /= np.abs(d).max()
        h = 1e-6 * 0.1
        dU = (kernels_91.strain_energy(q + h * d) - kernels_91.strain_energy(q - h * d)) / (2 * h)
        assert -Q @ d == pytest.approx(dU, rel=1e-6)


def test_tangent_is_minus_force_derivative(kernels_91):
    q = deformed_state(kernels_91.mesh)
    Q, K = kernels_91.force_and_tangent(q)
    np.testing.assert_allclose(Q, kernels_91.elastic_force(q), rtol=1e-12, atol=1e-12 * np.abs(Q).max())
    rng = np.random.default_rng(1)
    h = 1e-7 * 0.1
    for _ in range(3):
        d = rng.standard_normal(q.shape)
        dQ = (kernels_91.elastic_force(q + h * d) - kernels_91.elastic_force(q - h * d)) / (2 * h)
        np.testing.assert_allclose(K @ d, -dQ, atol=1e-6 * np.abs(dQ).max())
    Kd = K.toarray()
    np.testing.assert_allclose(Kd, Kd.T, atol=1e-10 * np.abs(Kd).max())


def test_tangent_pattern_is_fixed(kernels_91):
    K1 = kernels_91.tangent_stiffness(kernels_91.mesh.q0)
    K2 = kernels_91.tangent_stiffness(deformed_state(kernels_91.mesh))
    np.testing.assert_array_equal(K1.indptr, K2.indptr)
    np.testing.assert_array_equal(K1.indices, K2.indices)
    assert K1.nnz == kernels_91.nnz


def test_body_force_is_weight(kernels_91):
    f = kernels_91.body_force([0, 0, -9.81])
    pos = kernels_91.mesh.position_indices
    assert f[pos[:, 2]].sum() == pytest.approx(-0.786 * 9.81, rel=1e-12)
    # gravity does virtual work m g . dr for a rigid translation only
    assert abs(f[pos[:, 0]].sum()) < 1e-15


def test_strain_at_material_point_matches_quadrature_values(kernels_91):
    q = deformed_state(kernels_91.mesh)
    F = kernels_91.deformation_gradient(q)
    E = 0.5 * (np.einsum("eqki,eqkj->eqij", F, F) - np.eye(3))
    if hasattr(kernels_91, "assumed_strain"):        # "-AS" variants: the strain the energy integrates
        from exudyn_ancf_tri.core.materials.voigt import from_voigt_stress
        E = from_voigt_stress(kernels_91.assumed_strain(q) * np.array([1, 1, 1, 0.5, 0.5, 0.5]))
    pts = kernels_91.rule.points
    e = kernels_91.nE - 1
    got = kernels_91.strain_at(q, np.full(len(pts), e), pts)
    np.testing.assert_allclose(got, E[e], atol=1e-13)
    S = kernels_91.stress_at(q, [e], pts[:1])
    np.testing.assert_allclose(S[0], kernels_91.material.stress(E[e, 0]), rtol=1e-12)


def test_inverted_element_is_named(kernels_91):
    mesh = kernels_91.mesh
    q = transform_coordinates(mesh, mesh.q0, *affine_map(np.diag([1, 1, -1.0]), [0, 0, 0]))
    with pytest.raises(ElementInversionError, match=r"element 0 inverted \(det F = -1\) at quadrature point 0"):
        kernels_91.elastic_force(q)
    q = mesh.q0.copy()
    q[5] = np.nan
    with pytest.raises(ElementInversionError, match="non-finite"):
        kernels_91.force_and_tangent(q)


def test_locate_centre_of_symmetric_macro_element(steel):
    kern = MeshKernels(plate("FNMC", **PLATE_91, nm=1, pattern="symmetric"), steel)
    hits = kern.locate([0.05, 0.05, 0.0])
    assert len(hits) == 8      # the centre node is shared by all 8 triangles
    x = kern.position_at(kern.mesh.q0, [h[0] for h in hits], [h[1] for h in hits])
    np.testing.assert_allclose(x, np.tile([0.05, 0.05, 0], (8, 1)), atol=1e-15)


@pytest.mark.parametrize("name, continuous", [("FNMC", True), ("TN1", True), ("TN2", True),
                                               ("TNL", False), ("SNQ", False)])
def test_strain_continuity_at_shared_nodes(name, continuous, steel):
    """Sec. 9.4: the ANCF triangles carry the full gradient at the nodes, so every element
    meeting at a corner node gives the same strain there; TNL/SNQ do not."""
    mesh = plate(name, **PLATE_91, nm=1, pattern="symmetric")
    kern = MeshKernels(mesh, steel)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    E = kern.nodal_strain(q)                                  # (8, nodes, 3, 3)
    centre = mesh.node_at([0.05, 0.05, 0])
    at_centre = E[np.nonzero(mesh.connectivity == centre)]    # 8 values, one per element
    spread = np.abs(at_centre - at_centre.mean(0)).max() / np.abs(at_centre).max()
    if continuous:
        assert spread < 1e-12
    else:
        assert spread > 1e-3


@pytest.mark.parametrize("curved", [False, True])
def test_displacement_input_has_no_round_off_floor(curved):
    """From the displacement u the strain carries no cancellation against the reference: for a
    steel plate or tube the force at u = s d is linear in s down to s = 1e-12 (to 1e-9 of
    K d); through q = q0 + s d the round-off of q0 leaves a floor near 1e-5 there."""
    from exudyn_ancf_tri import SaintVenantKirchhoff, tube
    mesh = tube("FNMC", 0.05, 1.0, 0.002, 4, 2) if curved else plate("FNMC", 1.0, 1.0, 0.01, nm=2)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7860))
    d = np.random.default_rng(0).standard_normal(mesh.n_coordinates)
    linear = -(kern.tangent_stiffness(u=np.zeros_like(d)) @ d)
    s = 1e-12
    err = np.abs(kern.elastic_force(u=s * d) / s - linear).max() / np.abs(linear).max()
    assert err < 1e-9
    big = 1e-3 * d                                           # the two inputs agree away from the floor
    np.testing.assert_allclose(kern.elastic_force(u=big), kern.elastic_force(mesh.q0 + big),
                               atol=1e-9 * np.abs(kern.elastic_force(u=big)).max())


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


@pytest.mark.parametrize("name", ["FNMC", "TN1Q", "SNQ", "TNL", "RECT", "FNMC-AS", "SNQ-RM"])
def test_material_points_equal_one_point_at_a_time_and_tabulate_once(name, monkeypatch):
    """material_points (the sensors', results' and VTU output's source) tabulates all points in one
    call (a per-point loop made one VTU frame of 128 FNMC-AS triangles take 15 s) and equals the
    one-point-at-a-time tabulation on a curved reference, to round-off."""
    from exudyn_ancf_tri import cylindrical_panel
    from exudyn_ancf_tri.kernels.kinematics import reference_metric, shape_gradients
    mesh = plate(name, 1.0, 0.5, 0.02, nm=2, reference=cylindrical_panel(1.5))
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e11, 0.3, 7850))
    rng = np.random.default_rng(1)
    el = rng.integers(0, kern.nE, 25)
    if kern.element.cell == "triangle":
        pts = np.c_[rng.dirichlet([1, 1, 1], 25), rng.uniform(-1, 1, 25)]
    else:
        pts = rng.uniform(0, 1, (25, kern.element.nvars()))
    calls = []
    real = kern.element.tabulate                                        # a classmethod, bound

    def counted(points):
        calls.append(len(points))
        return real(points)
    monkeypatch.setattr(kern.element, "tabulate", counted)
    mp = kern.material_points(el, pts)
    assert len(calls) <= 3, f"{len(calls)} tabulations for 25 points"   # assumed strains: + 2 layers
    monkeypatch.undo()
    x0 = kern._element_vectors(mesh.q0)
    for k, (e, p) in enumerate(zip(el, pts)):
        N, Gx = shape_gradients(kern.element, p[None], kern.D[e:e + 1], kern.T[e:e + 1])
        G = reference_metric(x0[e:e + 1], Gx, kern.director[e:e + 1])[2][0, 0]
        np.testing.assert_allclose(mp.N[k], N[0, 0], rtol=0, atol=1e-14)
        np.testing.assert_allclose(mp.G[k], G, rtol=0, atol=1e-12 * np.abs(G).max())
