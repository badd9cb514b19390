"""Invariants of the assumed-strain kernels (exudyn_ancf_tri.kernels.assumed_strain) on the Sec. 9.2 patch
mesh, and their gain on the obstacle course's quick hemisphere."""
import sys
from pathlib import Path

import numpy as np
import pytest

from exudyn_ancf_tri import AssumedStrainKernels, ElementInversionError, MeshKernels, SaintVenantKirchhoff
from exudyn_ancf_tri.kernels.assumed_strain import remedy_kernels
from exudyn_ancf_tri import patch_mesh, transform_coordinates
from exudyn_ancf_tri.kernels.verification import (count_zero_modes, generalized_eigenvalues, patch_test,
                                                  rotation_matrix)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
def test_no_option_is_the_plain_element(element):
    mesh = patch_mesh(element, 0.1, 0.1, 0.01)
    u = 1e-3 * np.random.default_rng(0).standard_normal(mesh.n_coordinates)
    f0 = MeshKernels(mesh, MAT, backend="numpy").elastic_force(u=u)
    assert np.abs(AssumedStrainKernels(mesh, MAT).elastic_force(u=u) - f0).max() <= 1e-12 * np.abs(f0).max()


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz", "ansz-am1"])
def test_invariants(element, remedy):
    mesh = patch_mesh(element, 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, remedy)
    # zero-energy modes: 6 rigid modes free-free, none with the minimal supports
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    # a finite rigid motion gives zero force
    rng = np.random.default_rng(1)
    u = 1e-3 * rng.standard_normal(mesh.n_coordinates)
    R = rotation_matrix([1, 2, 3], 0.7)
    qr = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T + [0.1, 0.2, 0.3],
                               lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    assert np.abs(kern.elastic_force(qr)).max() < 1e-10 * np.abs(kern.elastic_force(mesh.q0 + u)).max()
    # tangent = central differences of the force; force = -dU/dq
    q = mesh.q0 + u
    Q, K = kern.force_and_tangent(q)
    d, eps = rng.standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    dU = (kern.strain_energy(q + eps * d) - kern.strain_energy(q - eps * d)) / (2 * eps)
    assert Q @ d == pytest.approx(-dU, rel=1e-6)
    # constant-strain patch test
    assert patch_test(kern)["strain_error"] < 1e-10


def test_thickness_tying_unlocks_the_quick_hemisphere():
    """FNMC, 4 x 4 (128 triangles): plain 0.079 of 0.094, with E_zz tied at the corners 0.815."""
    import obstacle_course as oc
    r = oc.run_case(dict(benchmark="hemisphere", law="corrected", element="FNMC", n=4, remedy="ansz"))
    assert r["ratio"] == pytest.approx(0.815, rel=0.02)


# ---------------------------------------------------------------- selectable: variants and add_plate
def _curved(element, nm=1):
    from exudyn_ancf_tri import cylindrical_panel, plate
    return plate(element, 0.1, 0.1, 0.01, nm=nm, reference=cylindrical_panel(0.2))


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
def test_variant_mesh_gets_the_assumed_strain_kernels(element):
    """MeshKernels of an "-AS" mesh is the remedy "ansz-ams1" on the plain element's mesh, and not the plain one."""
    from exudyn_ancf_tri import VARIANTS
    var, plain = _curved(element + "-AS"), _curved(element)
    assert VARIANTS[element + "-AS"].assumed_strain == "ansz-ams1"
    kern = MeshKernels(var, MAT)
    assert isinstance(kern, AssumedStrainKernels) and kern.remedy == "ansz-ams1"
    u = 1e-3 * np.random.default_rng(2).standard_normal(var.n_coordinates)
    f = kern.elastic_force(u=u)
    np.testing.assert_allclose(f, remedy_kernels(plain, MAT, "ansz-ams1").elastic_force(u=u), rtol=0, atol=1e-12 * np.abs(f).max())
    assert np.abs(f - MeshKernels(plain, MAT).elastic_force(u=u)).max() > 1e-3 * np.abs(f).max()
    np.testing.assert_array_equal(kern.mass_matrix().toarray(), MeshKernels(plain, MAT).mass_matrix().toarray())


def test_refusals_name_the_option():
    from exudyn_ancf_tri import triangle_prism_rule
    mesh = _curved("FNMC")
    with pytest.raises(ValueError, match="unknown remedy 'ansz-xx'"):
        AssumedStrainKernels(mesh, MAT, remedy="ansz-xx")
    with pytest.raises(ValueError, match="either remedy='ansz'"):
        AssumedStrainKernels(mesh, MAT, remedy="ansz", membrane_degree=1)
    with pytest.raises(ValueError, match="no shear_rule"):
        MeshKernels(_curved("FNMC-AS"), MAT, shear_rule=triangle_prism_rule(1, 2))
    with pytest.raises(ValueError, match="backend must be 'auto', 'numpy' or 'compiled'"):
        MeshKernels(_curved("FNMC-AS"), MAT, backend="gpu")


def test_kelvin_voigt_on_the_assumed_strain_rate():
    """eta = 0: the elastic force; rigid velocity field at a rotated state: no viscous force;
    K = -dQ/dq and D = -dQ/dv by central differences."""
    kern = MeshKernels(_curved("FNMC-AS"), MAT)
    mesh, rng, eta = kern.mesh, np.random.default_rng(4), 1e-3
    q = mesh.q0 + 1e-3 * rng.standard_normal(mesh.n_coordinates)
    v = rng.standard_normal(mesh.n_coordinates)
    Q, K, D = kern.viscoelastic_force_and_tangents(q, v=v, eta=eta)
    # the elastic force is compiled, the viscoelastic one numpy: equal to round-off
    np.testing.assert_allclose(kern.viscoelastic_force(q, v=v, eta=0.0), kern.elastic_force(q), rtol=0,
                               atol=1e-12 * np.abs(Q).max())
    assert np.abs(Q - kern.elastic_force(q)).max() > 1e-3 * np.abs(Q).max()          # the viscous part is there
    d, h = rng.standard_normal(len(q)), 1e-7
    fq = -(kern.viscoelastic_force(q + h * d, v=v, eta=eta) - kern.viscoelastic_force(q - h * d, v=v, eta=eta)) / (2 * h)
    fv = -(kern.viscoelastic_force(q, v=v + h * d, eta=eta) - kern.viscoelastic_force(q, v=v - h * d, eta=eta)) / (2 * h)
    assert np.linalg.norm(K @ d - fq) < 1e-6 * np.linalg.norm(fq)
    assert np.linalg.norm(D @ d - fv) < 1e-6 * np.linalg.norm(fv)
    R, W = rotation_matrix([1, 2, 3], 0.7), np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0.0]])
    qr = transform_coordinates(mesh, mesh.q0, lambda X: X @ R.T, lambda X: np.broadcast_to(R, (len(X), 3, 3)))
    WR = W @ R
    vr = transform_coordinates(mesh, mesh.q0, lambda X: X @ WR.T, lambda X: np.broadcast_to(WR, (len(X), 3, 3)))
    assert np.abs(kern.viscoelastic_force(qr, v=vr, eta=eta)).max() < 1e-10 * np.abs(Q).max()


def _exudyn_cantilever(mbs, strain, damping=None):
    """Curved panel (R = 2, 1 x 0.5, h = 0.02) clamped at x = 0, under gravity, FNMC 2 x 1 macro-elements."""
    from exudyn_ancf_tri import add_plate, cylindrical_panel, plate
    mesh = plate("FNMC", 1.0, 0.5, 0.02, nm=2, ny=1, pattern="symmetric", reference=cylindrical_panel(2.0))
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e8, 0.3, 7860), gravity=[0, 0, -9.81], strain=strain,
                     damping=damping)
    clamped = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped])
    body.fix_coordinates(fixed)
    mbs.Assemble()
    return body, fixed


def test_exudyn_bridge_static_and_dynamic_with_assumed_strains():
    """add_plate(strain="ansz-ams1"): Exudyn's static solve (force + jacobian callbacks) equals the
    kernels' Newton; undamped dynamics conserves energy; Kelvin-Voigt damping dissipates it."""
    import exudyn as exu
    from exudyn_ancf_tri import (KelvinVoigtDamping, default_settings, solve_dynamic, solve_static,
                                 solve_static as newton_static)
    mbs = exu.SystemContainer().AddSystem()
    body, fixed = _exudyn_cantilever(mbs, "ansz-ams1")
    assert isinstance(body.kernels, AssumedStrainKernels) and body.kernels.remedy == "ansz-ams1"
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 2
    assert solve_static(mbs, s)
    q_ref, _ = newton_static(body.kernels, body.mesh.q0, fixed, body.gravity_force, load_steps=2)
    tip = body.mesh.position_indices[body.mesh.node_at([1.0, 0.0, 0.0]), 2]
    sag = q_ref[tip] - body.mesh.q0[tip]
    assert sag < -1e-3
    np.testing.assert_allclose(body.coordinates(), q_ref, atol=1e-8 * abs(sag))
    plain_mbs = exu.SystemContainer().AddSystem()
    plain, _ = _exudyn_cantilever(plain_mbs, None)
    q_plain, _ = newton_static(plain.kernels, plain.mesh.q0, fixed, plain.gravity_force, load_steps=2)
    assert abs(q_plain[tip] - plain.mesh.q0[tip] - sag) > 1e-3 * abs(sag)     # the remedy changed the answer
    for eta, check in [(0.0, "conserved"), (2e-3, "dissipated")]:
        mbs = exu.SystemContainer().AddSystem()
        body, _ = _exudyn_cantilever(mbs, "ansz-ams1", KelvinVoigtDamping(eta) if eta else None)
        e0 = body.energies().sum()
        assert solve_dynamic(mbs, default_settings(0.05, 1e-3))
        en = body.energies()
        moved = abs(body.coordinates()[tip] - body.mesh.q0[tip])
        assert moved > 1e-4 and body.times.n_force > 0 and body.times.n_jacobian > 0
        if check == "conserved":
            assert abs(en.sum() - e0) < 1e-5 * en[0]
        else:
            assert en.sum() < e0 - 5e-3 * en[0]             # 0.075 J of 6.3 J kinetic


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz", "am1", "ansz-ams1", "ansz-am1-sst", "ansz-ams1-kt", "ansz-ams1-ktt",
                                    "ansz-rm-s1", "ansz-rm2-s1"])
def test_strain_output_is_the_assumed_strain(element, remedy):
    """strain_at (and so the Exudyn strain / stress sensors) at the rule's points = the strain the
    energy integrates, not the compatible one; nodal_strain has one value per element node."""
    from exudyn_ancf_tri.core.materials.voigt import voigt_strain
    if element == "SNQ" and "kt" in remedy:
        pytest.skip("kirchhoff_bending is refused on SNQ")
    kern = remedy_kernels(_curved(element), MAT, remedy)
    q = kern.mesh.q0 + 1e-3 * np.random.default_rng(5).standard_normal(kern.n)
    Es, pts, e = kern.assumed_strain(q), kern.rule.points, kern.nE - 1
    got = voigt_strain(kern.strain_at(q, np.full(len(pts), e), pts))
    np.testing.assert_allclose(got, Es[e], rtol=0, atol=1e-12 * np.abs(Es[e]).max())
    both = voigt_strain(kern.strain_at(q, np.r_[np.full(len(pts), e), np.zeros(len(pts), int)], np.r_[pts, pts]))
    np.testing.assert_allclose(both, np.r_[Es[e], Es[0]], rtol=0, atol=1e-12 * np.abs(Es).max())   # two elements at once
    compatible = voigt_strain(MeshKernels.strain_at(kern, q, np.full(len(pts), e), pts))
    assert np.abs(compatible - Es[e]).max() > 1e-4 * np.abs(Es[e]).max()     # the check can tell them apart
    assert kern.nodal_strain(q).shape == (kern.nE, len(kern.element.node_points()), 3, 3)


def test_kirchhoff_bending_candidate_is_refused_on_a_quadratic_director():
    """SNQ with kb and P1 shear had 12 free / 6 supported zero modes: refused, naming why."""
    with pytest.raises(ValueError, match="kirchhoff_bending is set up for the elements with a linear director"):
        remedy_kernels(_curved("SNQ"), MAT, "ansz-ams1-kb")


def test_rejected_candidates_as_measured():
    """kbd (zero-mean curvature correction) keeps the invariants; P0 shear (s0) has spurious modes;
    project_shear and shear_degree exclude each other."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kbd, s0 = remedy_kernels(mesh, MAT, "ansz-ams1-kbd"), remedy_kernels(mesh, MAT, "ansz-am1-s0")
    assert count_zero_modes(generalized_eigenvalues(kbd, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kbd)["strain_error"] < 1e-10
    assert count_zero_modes(generalized_eigenvalues(s0, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) > 0
    with pytest.raises(ValueError, match="project_shear .* or shear_degree, not both"):
        AssumedStrainKernels(mesh, MAT, membrane_degree=1, project_shear=True, shear_degree=0)


def test_stabilized_shear_keeps_the_invariants_and_is_consistent():
    """ansz-am1-sst: P0 shear plus beta (P1 - P0), beta = t^2 / (t^2 + 0.1 h^2): no spurious modes,
    patch test, FD tangent; beta -> 1 on fine meshes (a thinner element size), < 1 on coarse ones."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, "ansz-am1-sst")
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kern)["strain_error"] < 1e-10
    q = mesh.q0 + 1e-3 * np.random.default_rng(6).standard_normal(mesh.n_coordinates)
    Q, K = kern.force_and_tangent(q)
    d, eps = np.random.default_rng(7).standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    assert 0 < kern.shear_beta.min() < kern.shear_beta.max() < 1
    fine = remedy_kernels(patch_mesh("FNMC", 0.001, 0.001, 0.01), MAT, "ansz-am1-sst")
    assert fine.shear_beta.min() > 0.99
    with pytest.raises(ValueError, match="needs a P1 fit"):
        AssumedStrainKernels(mesh, MAT, membrane_degree=1, shear_degree=0, shear_stabilization=0.1)


def test_stabilized_membrane_and_shear_keep_the_invariants():
    """ansz-ams1-st: element mean + 0.1 (P1 - mean) for membrane and transverse shear: no spurious
    modes (6 free / 0 supported on the patch mesh), patch test, FD tangent; fraction 1 is ansz-ams1
    exactly, a fraction outside (0, 1] is refused."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, "ansz-ams1-st")
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kern)["strain_error"] < 1e-10
    np.testing.assert_array_equal(kern.membrane_beta, 0.1)
    q = mesh.q0 + 1e-3 * np.random.default_rng(8).standard_normal(mesh.n_coordinates)
    Q, K = kern.force_and_tangent(q)
    d, eps = np.random.default_rng(9).standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    full = AssumedStrainKernels(mesh, MAT, thickness_tying=True, membrane_degree=1, project_shear=True,
                                higher_order_fraction=1.0)
    ref = remedy_kernels(mesh, MAT, "ansz-ams1")
    np.testing.assert_allclose(full.elastic_force(q), ref.elastic_force(q), rtol=0, atol=1e-12 * np.abs(Q).max())
    assert np.abs(kern.elastic_force(q) - ref.elastic_force(q)).max() > 1e-3 * np.abs(Q).max()
    for bad in (0.0, 1.5):
        with pytest.raises(ValueError, match="higher_order_fraction must lie in"):
            AssumedStrainKernels(mesh, MAT, membrane_degree=1, higher_order_fraction=bad)


def test_tied_shear_candidate_as_measured():
    """ansz-am1-mitc (MITC3-like tied transverse shear, rejected): the tied field reproduces constant
    and rotated-linear shears (gamma = (a + c y, b - c x)) exactly and no other linear one; pure tying
    has spurious modes like P0 shear, with 0.1 of the compatible shear it is stable and its tangent
    is the force's derivative; its strain output is refused, not silently the compatible strain."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, "ansz-am1-mitc")
    nQ = len(kern.rule.points)
    chi = kern.rule.points[[0, nQ // 2], -1]
    mids = [[0, .5, .5], [.5, 0, .5], [.5, .5, 0]]
    allpts = np.concatenate([kern.rule.points, [[*np.eye(3)[a], c] for c in chi for a in range(3)],
                             [[*m, c] for c in chi for m in mids]])
    X = np.einsum("pa,eai->epi", allpts[:, :3], mesh.corner_vertices())       # (E, K, 3) global, plate in xy
    Ev = np.zeros((kern.nE, len(allpts), 6))
    Ev[..., 4], Ev[..., 3] = 0.1 + 2.0 * X[..., 1], 0.2 - 2.0 * X[..., 0]    # xz, yz: rotated RT0
    Es = kern._star(Ev)
    np.testing.assert_allclose(Es[..., 3:5], Ev[:, :nQ, 3:5], rtol=0, atol=1e-14)
    Ev[..., 4], Ev[..., 3] = X[..., 0], 0.0                                   # not in the tied space
    assert np.abs(kern._star(Ev)[..., 4] - Ev[:, :nQ, 4]).max() > 1e-3
    supports = mesh.minimal_supports([0, 0, 0], [0, 0.1, 0])
    assert count_zero_modes(generalized_eigenvalues(kern, supports)) > 0
    stable = remedy_kernels(mesh, MAT, "ansz-am1-mitc1")
    assert count_zero_modes(generalized_eigenvalues(stable)) == 6
    assert count_zero_modes(generalized_eigenvalues(stable, supports)) == 0
    q = mesh.q0 + 1e-3 * np.random.default_rng(10).standard_normal(mesh.n_coordinates)
    Q, K = stable.force_and_tangent(q)
    d, eps = np.random.default_rng(11).standard_normal(len(q)), 1e-7
    fd = -(stable.elastic_force(q + eps * d) - stable.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    with pytest.raises(NotImplementedError, match="tied-shear candidate"):
        stable.strain_at(q, [0], [[1 / 3, 1 / 3, 1 / 3, 0.0]])
    with pytest.raises(ValueError, match="shear_tying replaces the transverse shear"):
        AssumedStrainKernels(mesh, MAT, membrane_degree=1, project_shear=True, shear_tying=True)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-ams1", "ansz-ams1-st", "ansz-am1-sst", "ansz-ams1-kb", "ansz-am1-mitc1",
                                    "ansz-ams1-ktt", "ansz-rm-s1"])
def test_compiled_force_and_energy_equal_the_numpy_path(element, remedy):
    """compiled_assumed (numba) against the numpy path to 1e-12 on a curved mesh at a finite,
    random state: force (also into out=, no new array), strain energy, and both with the cross terms
    of kb / mitc1; the energy of the last force pass is reused only at that same state."""
    pytest.importorskip("numba")
    if element == "SNQ" and ("kb" in remedy or "kt" in remedy):
        pytest.skip("kirchhoff_bending is refused on SNQ")
    mesh = _curved(element)
    fast = AssumedStrainKernels(mesh, MAT, remedy=remedy)
    ref = AssumedStrainKernels(mesh, MAT, remedy=remedy, backend="numpy")
    assert fast._compiled_force() and not ref._compiled_force()
    u = 1e-3 * np.random.default_rng(12).standard_normal(fast.n)
    Q = ref.elastic_force(u=u)
    out = np.zeros(fast.n)
    got = fast.elastic_force(u=u, out=out)
    assert got is out
    np.testing.assert_allclose(got, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    U = ref.strain_energy(u=u)
    assert fast.strain_energy(u=u) == pytest.approx(U, rel=1e-12)
    assert fast.strain_energy(u=2 * u) == pytest.approx(ref.strain_energy(u=2 * u), rel=1e-12)
    import numba
    assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS      # the small-mesh rule restored them


def test_compiled_pass_keeps_the_maps_of_congruent_elements_once():
    """On a flat plate of one pattern every element has the same assumed-strain maps: the compiled
    plan keeps them once (34 kB an element for FNMC), and force, energy and tangent still equal the
    numpy path to 1e-12; on the curved panel the maps differ and are kept apart (the curved-mesh
    tests above compare each with numpy). shared_maps groups rows equal to 13 digits only."""
    pytest.importorskip("numba")
    from exudyn_ancf_tri import plate
    from exudyn_ancf_tri.kernels.compiled_assumed import plan, shared_maps
    rows = np.array([[1.0, 2.0], [1.0 + 1e-15, 2.0], [1.0, 2.0 + 1e-9], [1.0, 2.0], [-0.0, 1.0], [1e-16, 1.0]])
    index, first = shared_maps(rows)
    assert index[0] == index[1] == index[3] != index[2] and index[4] == index[5] and len(first) == 3
    np.testing.assert_array_equal(first, [0, 2, 4])                  # each group's first row
    np.testing.assert_array_equal(rows[first[index]][[0, 1, 3]], rows[[0, 0, 0]])
    mesh = plate("FNMC", 1.0, 1.0, 0.1, nm=2, pattern="symmetric")
    fast = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1")
    ref = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1", backend="numpy")
    u = 1e-3 * np.random.default_rng(14).standard_normal(fast.n)
    Q, K = ref.force_and_tangent(u=u)
    Qc, Kc = fast.force_and_tangent(u=u)
    assert plan(fast).M.shape[0] == 1 < fast.nE
    np.testing.assert_allclose(fast.elastic_force(u=u), Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_allclose(Qc, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_allclose(Kc.data, K.data, rtol=0, atol=1e-12 * np.abs(K.data).max())
    assert fast.strain_energy(u=u) == pytest.approx(ref.strain_energy(u=u), rel=1e-12)
    curved = AssumedStrainKernels(_curved("FNMC", nm=2), MAT, remedy="ansz-ams1")
    assert plan(curved).M.shape[0] > 1


def test_compiled_force_names_an_inverted_element_as_numpy_does():
    pytest.importorskip("numba")
    mesh = _curved("FNMC")
    fast = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1-st")
    ref = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1-st", backend="numpy")
    u = np.zeros(fast.n)
    u[fast.dofs[1]] = -3.0 * (mesh.q0[fast.dofs[1]] - mesh.q0[fast.dofs[1]].mean())   # turn element 1 inside out
    with pytest.raises(ElementInversionError) as want:
        ref.elastic_force(u=u)
    with pytest.raises(ElementInversionError) as got:
        fast.elastic_force(u=u)
    assert str(got.value) == str(want.value)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-ams1", "ansz-ams1-st5", "ansz-ams1-kb", "ansz-am1-mitc1", "ansz-ams1-ktt"])
def test_compiled_tangent_equals_the_numpy_path(element, remedy):
    """The compiled force + tangent of the assumed-strain kernels against numpy to 1e-12 (same csr
    pattern, exactly symmetric), cross terms (kb, mitc1, kt) included, at a finite random state."""
    pytest.importorskip("numba")
    if element == "SNQ" and ("kb" in remedy or "kt" in remedy):
        pytest.skip("kirchhoff_bending is refused on SNQ")
    mesh = _curved(element, nm=2)
    fast = AssumedStrainKernels(mesh, MAT, remedy=remedy)
    ref = AssumedStrainKernels(mesh, MAT, remedy=remedy, backend="numpy")
    u = 1e-4 * np.random.default_rng(13).standard_normal(fast.n)
    Q, K = ref.force_and_tangent(u=u)
    Qc, Kc = fast.force_and_tangent(u=u)
    np.testing.assert_allclose(Qc, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_array_equal(Kc.indices, K.indices)
    np.testing.assert_array_equal(Kc.indptr, K.indptr)
    np.testing.assert_allclose(Kc.data, K.data, rtol=0, atol=1e-12 * np.abs(K.data).max())
    Kd = Kc.toarray()
    np.testing.assert_array_equal(Kd, Kd.T)
