"""The study's assumed-strain candidates (validation/assumed_candidates.py, on top of the product's
exudyn_ancf_tri.kernels.assumed): those of 2026-12-15, the DKT-like curvature ("kt"), the shear tied
to its interpolant ("ktt"), the Regge-interpolated membrane strain ("rm": the product's degree 1,
registered for SNQ-RM, against FNMC / TN1Q and degree 2), and the covariant frame of the MITC3-like
tied shear on a curved panel; and the earlier rejected ones (kb, kbd, s0, sst, mitc), with the compiled
pass and the strain output on them. Each candidate's defining property is checked directly, on the flat
patch mesh and on a cylindrical panel, besides the invariants; validation/obstacle_course.py measures
what they give."""
import sys
from pathlib import Path

import numpy as np
import pytest

from exudyn_ancf_tri import SaintVenantKirchhoff, cylindrical_panel, plate
from exudyn_ancf_tri.kernels.assumed import MEMBRANE, SHEAR, Projection, ReggeMembrane, Remedy, ThicknessTying
from exudyn_ancf_tri import patch_mesh, transform_coordinates
from exudyn_ancf_tri.kernels.verification import (count_zero_modes, generalized_eigenvalues, patch_test,
                                                  rotation_matrix)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
from assumed_candidates import (DKTBending, ShearTying, StabilizedShear, candidate_kernels,  # noqa: E402
                                remedy as remedy_of)
from tests.test_assumed_strain import (check_compiled_force_and_energy, check_compiled_tangent,  # noqa: E402
                                       check_strain_output)

MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)
#: ktt without the P1 shear beside the tied one
KTT0 = Remedy("ansz-ams1-ktt0", (ThicknessTying(), Projection(MEMBRANE + SHEAR, 1), DKTBending(shear_fraction=0.0)))
XX, YY, ZZ, YZ, XZ, XY = range(6)


def _patch(element):
    return patch_mesh(element, 0.1, 0.1, 0.01)


def _panel(element):
    """A quarter cylinder (90 deg of arc, radius 0.2) on 2 x 2 macro-elements: the local frame turns
    by 90 deg, where a frame mix-up of the straight plane and the curved surface shows."""
    return plate(element, 0.2 * np.pi / 2, 0.1, 0.01, nm=2, reference=cylindrical_panel(0.2))


def _supports(mesh):
    return mesh.minimal_supports([0, 0, 0], [0, 0.1, 0])


def _fd_tangent_error(kern, seed):
    rng = np.random.default_rng(seed)
    q = kern.mesh.q0 + 1e-3 * rng.standard_normal(kern.n)
    Q, K = kern.force_and_tangent(q)
    d, eps = rng.standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    dU = (kern.strain_energy(q + eps * d) - kern.strain_energy(q - eps * d)) / (2 * eps)
    return np.linalg.norm(K @ d - fd) / np.linalg.norm(fd), abs(Q @ d + dU) / abs(dU)


def _nodal_field(mesh, w=None, director=None):
    """Coordinates u (n,) of a flat patch from a transverse field w(x, y) -> (w, w_x, w_y) and an
    in-plane director field director(x, y) -> (d_x, d_y) (slots: r, r_x, r_y, r_z of 3 each)."""
    u = np.zeros(mesh.n_coordinates)
    for node in range(mesh.n_nodes):
        sl = mesh.node_coordinates(node)
        x, y = mesh.straight[node, :2]
        if w is not None:
            val, wx, wy = w(x, y)
            u[sl.start + 2] = val
            if sl.stop - sl.start == 12:
                u[sl.start + 5], u[sl.start + 8] = wx, wy
        if director is not None and sl.stop - sl.start == 12:
            u[sl.start + 9: sl.start + 11] = director(x, y)
    return u


def _bending(E):
    """The thickness difference of the membrane components (E, Qp, 3) of strains E (E, Q, 6)."""
    Qp = E.shape[1] // 2
    return (E[:, :Qp] - E[:, Qp:])[..., [XX, YY, XY]] / 2


# ---------------------------------------------------------------- kt: the DKT-like curvature
@pytest.mark.parametrize("element", ["FNMC", "TN1Q"])
def test_dkt_curvature_keeps_the_invariants(element):
    """ansz-ams1-kt: 6 free / 0 supported zero modes, a finite rotation force-free, the FD tangent,
    force = -dU/dq, the patch test and pure bending exact."""
    import obstacle_course as oc
    mesh = _patch(element)
    kern = candidate_kernels(mesh, MAT, "ansz-ams1-kt")
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, _supports(mesh))) == 0
    R = rotation_matrix([1, 2, 3], 0.7)
    qr = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T + [0.1, 0.2, 0.3],
                               lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    scale = np.abs(kern.elastic_force(mesh.q0 + 1e-3 * np.random.default_rng(1).standard_normal(kern.n))).max()
    assert np.abs(kern.elastic_force(qr)).max() < 1e-10 * scale
    tangent, energy = _fd_tangent_error(kern, 2)
    assert tangent < 1e-6 and energy < 1e-6
    assert patch_test(kern)["strain_error"] < 1e-10
    r = oc.pure_bending(element, "ansz-ams1-kt")
    assert r["error"] < 1e-10 and r["energy_ratio"] == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q"])
def test_dkt_curvature_is_the_mid_surface_s_not_the_director_s(element):
    """On a flat plate the kt bending strain does not see a linear in-plane director field (it is
    DKT's curvature of the cubic mid-surface), which the director-based bending (ansz-ams1) takes
    as constant curvature; for a Kirchhoff state (director = -grad w, w quadratic) both agree."""
    mesh = _patch(element)
    kt, plain = candidate_kernels(mesh, MAT, "ansz-ams1-kt"), candidate_kernels(mesh, MAT, "ansz-ams1")
    u = 1e-6 * _nodal_field(mesh, director=lambda x, y: (2 * x + y, x - 3 * y))
    assert np.abs(_bending(plain.assumed_strain(u=u))).max() > 1e-9
    assert np.abs(_bending(kt.assumed_strain(u=u))).max() < 1e-12 * np.abs(_bending(plain.assumed_strain(u=u))).max()
    u = 1e-6 * _nodal_field(mesh, w=lambda x, y: (x * x + 0.5 * x * y, 2 * x + 0.5 * y, 0.5 * x),
                            director=lambda x, y: (-(2 * x + 0.5 * y), -0.5 * x))
    a, b = kt.assumed_strain(u=u), plain.assumed_strain(u=u)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max())


def test_dkt_curvature_on_a_curved_panel_takes_no_curvature_from_a_constant_shear():
    """The shear interpolant is built from covariant components on the straight triangle: a shear
    constant in the local frame of a quarter cylinder (whose flat-to-curved map is an isometry) has
    a nearly constant interpolant, so next to no bending correction (the cubic geometry's 1 %
    against a shear changing by as much over the smallest element); a frame that mixes the straight
    plane with the curved surface fails this where the frame has turned."""
    kern = candidate_kernels(_panel("FNMC"), MAT, "ansz-ams1-kt")
    Ev = np.zeros((kern.nE, kern.M.shape[-1], 6))
    Ev[..., XZ], Ev[..., YZ] = 1e-3, -2e-3
    constant = np.abs(kern.star(Ev)[..., [XX, YY, XY]]).max()
    v = kern.mesh.corner_vertices()
    h = np.sqrt(np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=-1)).min()
    X = np.einsum("pa,eai->epi", _all_points(kern)[:, :3], v)                   # straight: x = arc length
    Ev[..., XZ], Ev[..., YZ] = 2e-3 * X[..., 0] / h, 0.0
    linear = np.abs(kern.star(Ev)[..., XX]).max()
    assert linear > 0 and constant < 2e-2 * linear


def _all_points(kern):
    """The rule's points and the kt tying points (corners, edge midpoints per layer), as built."""
    nQ = len(kern.rule.points)
    chi = kern.rule.points[[0, nQ // 2], -1]
    corners_mids = np.array([*np.eye(3), [0, .5, .5], [.5, 0, .5], [.5, .5, 0]])
    tie = np.array([[*p, c] for c in chi for p in corners_mids])
    thick = np.array([[*np.eye(3)[a], c] for c in chi for a in range(3)])          # ansz's corner points
    return np.concatenate([kern.rule.points, thick, tie])


# ---------------------------------------------------------------- ktt: shear tied to that interpolant
def test_dkt_tied_shear_is_stable_on_tn1q_and_needs_the_p1_part_on_fnmc():
    """The shear from the DKT interpolant alone (dkt_shear=0) leaves FNMC's centre-node bubbles
    without stiffness (spurious modes), not TN1Q; with 0.1 of the P1 shear (ktt) both are stable,
    with the FD tangent; a
    shear fraction outside [0, 1)."""
    fn, tn = _patch("FNMC"), _patch("TN1Q")
    assert count_zero_modes(generalized_eigenvalues(candidate_kernels(fn, MAT, KTT0), _supports(fn))) > 0
    assert count_zero_modes(generalized_eigenvalues(candidate_kernels(tn, MAT, KTT0), _supports(tn))) == 0
    for mesh in (fn, tn):
        ktt = candidate_kernels(mesh, MAT, "ansz-ams1-ktt")
        assert count_zero_modes(generalized_eigenvalues(ktt)) == 6
        assert count_zero_modes(generalized_eigenvalues(ktt, _supports(mesh))) == 0
        assert max(_fd_tangent_error(ktt, 3)) < 1e-6
    with pytest.raises(ValueError, match=r"dkt_shear must lie in \[0, 1\)"):
        DKTBending(shear_fraction=1.0)


def test_dkt_tied_shear_reproduces_a_constant_shear_and_not_a_cubic_one():
    """The tied shear's interpolant is P2: a constant shear comes back exactly (flat patch), one that
    is cubic along x does not (the tying is an interpolation, not the identity)."""
    mesh = _patch("TN1Q")
    kern = candidate_kernels(mesh, MAT, KTT0)
    nQ = len(kern.rule.points)
    Ev = np.zeros((kern.nE, kern.M.shape[-1], 6))
    Ev[..., XZ], Ev[..., YZ] = 0.3, -0.2
    np.testing.assert_allclose(kern.star(Ev)[..., [YZ, XZ]], Ev[:, :nQ, [YZ, XZ]], rtol=0, atol=1e-13)
    X = np.einsum("pa,eai->epi", _all_points(kern)[:, :3], mesh.corner_vertices())
    Ev[..., XZ], Ev[..., YZ] = (X[..., 0] / 0.1) ** 3, 0.0
    assert np.abs(kern.star(Ev)[..., XZ] - Ev[:, :nQ, XZ]).max() > 1e-3


# ---------------------------------------------------------------- rm: Regge-interpolated membrane
def _regge(mesh):
    return candidate_kernels(mesh, MAT, "ansz-rm-s1")


def test_regge_membrane_reproduces_linear_strains_and_no_quadratic_one():
    """The Regge interpolant (tangential strains at two Gauss points per edge, element means) is
    exact for every linear membrane strain: a quadratic in-plane displacement of the flat patch
    gives the compatible strain back; a cubic one's quadratic strain does not come back, but
    does with the degree-2 field (three Gauss points per edge, moments against P1)."""
    mesh = _patch("FNMC")
    kern = _regge(mesh)
    eps = 1e-7

    def field(c):
        def phi(X):
            x, y = X[:, 0] / 0.1, X[:, 1] / 0.1
            return X + eps * np.stack([x + 2 * y + 4 * x * x + x * y + c * x**3, -y + 3 * y * y + 2 * x * y + c * y**3,
                                       0 * x], 1)

        def dphi(X):
            x, y = X[:, 0] / 0.1, X[:, 1] / 0.1
            J = np.broadcast_to(np.eye(3), (len(X), 3, 3)).copy()
            J[:, 0, 0] += eps / 0.1 * (1 + 8 * x + y + 3 * c * x * x)
            J[:, 0, 1] += eps / 0.1 * (2 + x)
            J[:, 1, 0] += eps / 0.1 * (2 * y)
            J[:, 1, 1] += eps / 0.1 * (-1 + 6 * y + 2 * x + 3 * c * y * y)
            return J
        return transform_coordinates(mesh, mesh.q0, phi, dphi)
    nQ = len(kern.rule.points)
    regge2 = candidate_kernels(mesh, MAT, "ansz-rm2-s1")                        # degree 2: quadratic strains too
    for k, c, exact in ((kern, 0.0, True), (kern, 5.0, False), (regge2, 5.0, True)):
        q = field(c)
        comp = k.state_all(q, None)[1][:, :nQ][..., [XX, YY, XY]]
        diff = np.abs(k.assumed_strain(q)[..., [XX, YY, XY]] - comp).max() / np.abs(comp).max()
        assert (diff < 1e-6) if exact else (diff > 1e-3), (c, diff)


def test_regge_membrane_on_a_curved_panel_and_its_spurious_modes():
    """On the quarter cylinder a membrane strain constant in the local frame comes back (covariant
    components: to the cubic geometry's 1 %). Rejected for FNMC / TN1Q: P1 Regge does not see FNMC's
    centre-node bubbles, nor enough of TN1Q's in-plane field: spurious zero modes on the patch mesh
    (SNQ-RM, quadratic, has none: tests/test_obstacle_course.py); degree 2 has none; a degree 3 is
    refused."""
    kern = _regge(_panel("FNMC"))
    nQ = len(kern.rule.points)
    Ev = np.zeros((kern.nE, kern.M.shape[-1], 6))
    Ev[..., XX], Ev[..., YY], Ev[..., XY] = 1e-3, -2e-3, 0.5e-3
    np.testing.assert_allclose(kern.star(Ev)[..., [XX, YY, XY]], Ev[:, :nQ, [XX, YY, XY]], rtol=0, atol=1e-2 * 2e-3)
    for element in ("FNMC", "TN1Q"):
        mesh = _patch(element)
        assert count_zero_modes(generalized_eigenvalues(_regge(mesh), _supports(mesh))) > 0
    mesh = _patch("FNMC")
    assert count_zero_modes(generalized_eigenvalues(candidate_kernels(mesh, MAT, "ansz-rm2-s1"), _supports(mesh))) == 0
    with pytest.raises(ValueError, match="Projection and ReggeMembrane both set the Voigt component 0"):
        Remedy("x", (Projection(MEMBRANE, 1), ReggeMembrane(1)))         # the Regge field replaces the membrane's
    with pytest.raises(ValueError, match="Regge degree 1 or 2"):
        ReggeMembrane(3)


# ---------------------------------------------------------------- mitc: its frame on a curved panel
def test_tied_shear_takes_covariant_components_on_a_curved_panel():
    """MITC3-like tying (mitc) on the quarter cylinder: a shear constant in the local frame comes
    back (to the cubic geometry's 1 %). The frame E2 . R used before 2026-12-15 projected the
    curved frame onto the straight plane, singular where the surface has turned by 90 deg."""
    kern = candidate_kernels(_panel("FNMC"), MAT, "ansz-am1-mitc")
    nQ = len(kern.rule.points)
    Ev = np.zeros((kern.nE, kern.M.shape[-1], 6))
    Ev[..., XZ], Ev[..., YZ] = 1e-3, -2e-3
    np.testing.assert_allclose(kern.star(Ev)[..., [YZ, XZ]], Ev[:, :nQ, [YZ, XZ]], rtol=0, atol=1e-2 * 2e-3)


# ---------------------------------------------------------------- the earlier rejected candidates
def test_kirchhoff_bending_candidate_is_refused_on_a_quadratic_director():
    """SNQ with kb and P1 shear had 12 free / 6 supported zero modes: refused, naming why."""
    with pytest.raises(ValueError, match="kirchhoff_bending is set up for the elements with a linear director"):
        candidate_kernels(_curved("SNQ"), MAT, "ansz-ams1-kb")


def test_rejected_candidates_as_measured():
    """kbd (zero-mean curvature correction) keeps the invariants; P0 shear (s0) has spurious modes."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kbd, s0 = candidate_kernels(mesh, MAT, "ansz-ams1-kbd"), candidate_kernels(mesh, MAT, "ansz-am1-s0")
    assert count_zero_modes(generalized_eigenvalues(kbd, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kbd)["strain_error"] < 1e-10
    assert count_zero_modes(generalized_eigenvalues(s0, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) > 0


def test_stabilized_shear_keeps_the_invariants_and_is_consistent():
    """ansz-am1-sst: P0 shear plus beta (P1 - P0), beta = t^2 / (t^2 + 0.1 h^2): no spurious modes,
    patch test, FD tangent; beta -> 1 on fine meshes (a thinner element size), < 1 on coarse ones."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = candidate_kernels(mesh, MAT, "ansz-am1-sst")
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kern)["strain_error"] < 1e-10
    q = mesh.q0 + 1e-3 * np.random.default_rng(6).standard_normal(mesh.n_coordinates)
    Q, K = kern.force_and_tangent(q)
    d, eps = np.random.default_rng(7).standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    beta = kern.parts[2][1].beta                                   # StabilizedShear's (E,)
    assert 0 < beta.min() < beta.max() < 1
    fine = candidate_kernels(patch_mesh("FNMC", 0.001, 0.001, 0.01), MAT, "ansz-am1-sst")
    assert fine.parts[2][1].beta.min() > 0.99
    with pytest.raises(ValueError, match="needs a P1 fit"):
        candidate_kernels(mesh, MAT, Remedy("x", (Projection(MEMBRANE, 1), StabilizedShear(SHEAR, 0, alpha=0.1))))


def test_tied_shear_candidate_as_measured():
    """ansz-am1-mitc (MITC3-like tied transverse shear, rejected): the tied field reproduces constant
    and rotated-linear shears (gamma = (a + c y, b - c x)) exactly and no other linear one; pure tying
    has spurious modes like P0 shear, with 0.1 of the compatible shear it is stable and its tangent
    is the force's derivative; its strain output is refused, not silently the compatible strain."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = candidate_kernels(mesh, MAT, "ansz-am1-mitc")
    nQ = len(kern.rule.points)
    chi = kern.rule.points[[0, nQ // 2], -1]
    mids = [[0, .5, .5], [.5, 0, .5], [.5, .5, 0]]
    allpts = np.concatenate([kern.rule.points, [[*np.eye(3)[a], c] for c in chi for a in range(3)],
                             [[*m, c] for c in chi for m in mids]])
    X = np.einsum("pa,eai->epi", allpts[:, :3], mesh.corner_vertices())       # (E, K, 3) global, plate in xy
    Ev = np.zeros((kern.nE, len(allpts), 6))
    Ev[..., 4], Ev[..., 3] = 0.1 + 2.0 * X[..., 1], 0.2 - 2.0 * X[..., 0]    # xz, yz: rotated RT0
    Es = kern.star(Ev)
    np.testing.assert_allclose(Es[..., 3:5], Ev[:, :nQ, 3:5], rtol=0, atol=1e-14)
    Ev[..., 4], Ev[..., 3] = X[..., 0], 0.0                                   # not in the tied space
    assert np.abs(kern.star(Ev)[..., 4] - Ev[:, :nQ, 4]).max() > 1e-3
    supports = mesh.minimal_supports([0, 0, 0], [0, 0.1, 0])
    assert count_zero_modes(generalized_eigenvalues(kern, supports)) > 0
    stable = candidate_kernels(mesh, MAT, "ansz-am1-mitc1")
    assert count_zero_modes(generalized_eigenvalues(stable)) == 6
    assert count_zero_modes(generalized_eigenvalues(stable, supports)) == 0
    q = mesh.q0 + 1e-3 * np.random.default_rng(10).standard_normal(mesh.n_coordinates)
    Q, K = stable.force_and_tangent(q)
    d, eps = np.random.default_rng(11).standard_normal(len(q)), 1e-7
    fd = -(stable.elastic_force(q + eps * d) - stable.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    with pytest.raises(NotImplementedError, match="tied-shear candidate"):
        stable.strain_at(q, [0], [[1 / 3, 1 / 3, 1 / 3, 0.0]])
    with pytest.raises(ValueError, match="Projection and ShearTying both set the Voigt component 3"):
        Remedy("x", (Projection(MEMBRANE + SHEAR, 1), ShearTying()))      # the tied shear replaces the shear


# ---------------------------------------------------------------- compiled pass and strain output
@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-am1-sst", "ansz-ams1-kt", "ansz-ams1-ktt", "ansz-rm2-s1"])
def test_strain_output_of_the_candidates_is_their_assumed_strain(element, remedy):
    """As the product's (tests/test_assumed_strain.py): strain_at at the rule's points = E*."""
    if element == "SNQ" and "kt" in remedy:
        pytest.skip("kirchhoff_bending is refused on SNQ")
    check_strain_output(candidate_kernels(_curved(element), MAT, remedy))


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-am1-sst", "ansz-ams1-kb", "ansz-am1-mitc1", "ansz-ams1-ktt"])
def test_compiled_force_and_energy_of_the_candidates(element, remedy):
    """The compiled pass takes any fixed map: the candidates' (cross terms of kb, mitc1, kt) too."""
    if element == "SNQ" and ("kb" in remedy or "kt" in remedy):
        pytest.skip("kirchhoff_bending is refused on SNQ")
    check_compiled_force_and_energy(_curved(element), remedy_of(remedy))


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-ams1-kb", "ansz-am1-mitc1", "ansz-ams1-ktt"])
def test_compiled_tangent_of_the_candidates(element, remedy):
    if element == "SNQ" and ("kb" in remedy or "kt" in remedy):
        pytest.skip("kirchhoff_bending is refused on SNQ")
    check_compiled_tangent(_curved(element, nm=2), remedy_of(remedy))


def _curved(element, nm=1):
    return plate(element, 0.1, 0.1, 0.01, nm=nm, reference=cylindrical_panel(0.2))
