"""Invariants of the assumed-strain kernels (exudyn_ancf_tri.kernels.assumed) on the Sec. 9.2 patch
mesh, and their gain on the obstacle course's quick hemisphere: the product's remedies and their
building blocks (the study's candidates: tests/test_assumed_strain_candidates.py)."""
import sys
from pathlib import Path

import numpy as np
import pytest

from exudyn_ancf_tri import AssumedStrainKernels, ElementInversionError, MeshKernels, SaintVenantKirchhoff
from exudyn_ancf_tri.kernels.assumed import MEMBRANE, SHEAR, Projection, Remedy, ThicknessTying, remedy_kernels
from exudyn_ancf_tri import patch_mesh, transform_coordinates
from exudyn_ancf_tri.kernels.verification import (count_zero_modes, generalized_eigenvalues, patch_test,
                                                  rotation_matrix)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)
#: the product's building blocks alone (the study's partial remedies of the same names)
PARTS = {"ansz": Remedy("ansz", (ThicknessTying(),)), "am1": Remedy("am1", (Projection(MEMBRANE, 1),)),
         "ansz-am1": Remedy("ansz-am1", (ThicknessTying(), Projection(MEMBRANE, 1)))}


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
    kern = remedy_kernels(mesh, MAT, PARTS[remedy])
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
    with pytest.raises(ValueError, match="unknown remedy 'ansz-ams1-kt'.*validation/assumed_candidates.py"):
        AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1-kt")          # a study candidate, not the product's
    with pytest.raises(TypeError, match="remedy must be a name of REMEDIES, a Remedy or None"):
        AssumedStrainKernels(mesh, MAT, remedy=1)
    with pytest.raises(ValueError, match="Projection and Projection both set the Voigt component 3"):
        Remedy("x", (Projection(MEMBRANE + SHEAR, 1), Projection(SHEAR, 0)))     # one part per component
    with pytest.raises(TypeError, match="no assumed-strain Strategy"):
        Remedy("x", ("ansz",))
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
    # eta = 0: the elastic force to round-off (both compiled where numba is, numpy without)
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
    from exudyn_ancf_tri import (KelvinVoigtDamping, default_settings, solve_dynamic, solve_static)
    from exudyn_ancf_tri.kernels.statics import solve_static as newton_static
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
@pytest.mark.parametrize("remedy", ["ansz", "am1", "ansz-ams1", "ansz-ams1-st", "ansz-rm-s1"])
def test_strain_output_is_the_assumed_strain(element, remedy):
    """strain_at (and so the Exudyn strain / stress sensors) at the rule's points = the strain the
    energy integrates, not the compatible one; nodal_strain has one value per element node."""
    check_strain_output(remedy_kernels(_curved(element), MAT, PARTS.get(remedy, remedy)))


def check_strain_output(kern):
    """strain_at at the rule's points of the last element, of it and element 0 at once, against
    assumed_strain (1e-12), and the compatible strain told apart (also the candidates' test)."""
    from exudyn_ancf_tri.core.materials.voigt import voigt_strain
    q = kern.mesh.q0 + 1e-3 * np.random.default_rng(5).standard_normal(kern.n)
    Es, pts, e = kern.assumed_strain(q), kern.rule.points, kern.nE - 1
    got = voigt_strain(kern.strain_at(q, np.full(len(pts), e), pts))
    np.testing.assert_allclose(got, Es[e], rtol=0, atol=1e-12 * np.abs(Es[e]).max())
    both = voigt_strain(kern.strain_at(q, np.r_[np.full(len(pts), e), np.zeros(len(pts), int)], np.r_[pts, pts]))
    np.testing.assert_allclose(both, np.r_[Es[e], Es[0]], rtol=0, atol=1e-12 * np.abs(Es).max())   # two elements at once
    compatible = voigt_strain(MeshKernels.strain_at(kern, q, np.full(len(pts), e), pts))
    assert np.abs(compatible - Es[e]).max() > 1e-4 * np.abs(Es[e]).max()     # the check can tell them apart
    assert kern.nodal_strain(q).shape == (kern.nE, len(kern.element.node_points()), 3, 3)


def test_stabilized_membrane_and_shear_keep_the_invariants():
    """ansz-ams1-st: element mean + 0.1 (P1 - mean) for membrane and transverse shear: no spurious
    modes (6 free / 0 supported on the patch mesh), patch test, FD tangent; fraction 1 is ansz-ams1
    exactly, a fraction outside (0, 1] is refused."""
    mesh = patch_mesh("FNMC", 0.1, 0.1, 0.01)
    kern = remedy_kernels(mesh, MAT, "ansz-ams1-st")
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0
    assert patch_test(kern)["strain_error"] < 1e-10
    np.testing.assert_array_equal(kern.parts[1][1].beta, 0.1)                   # the projection's (E,)
    q = mesh.q0 + 1e-3 * np.random.default_rng(8).standard_normal(mesh.n_coordinates)
    Q, K = kern.force_and_tangent(q)
    d, eps = np.random.default_rng(9).standard_normal(len(q)), 1e-7
    fd = -(kern.elastic_force(q + eps * d) - kern.elastic_force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) < 1e-6 * np.linalg.norm(fd)
    full = AssumedStrainKernels(mesh, MAT, remedy=Remedy("st1", (ThicknessTying(), Projection(MEMBRANE + SHEAR, 1, 1.0))))
    ref = remedy_kernels(mesh, MAT, "ansz-ams1")
    np.testing.assert_allclose(full.elastic_force(q), ref.elastic_force(q), rtol=0, atol=1e-12 * np.abs(Q).max())
    assert np.abs(kern.elastic_force(q) - ref.elastic_force(q)).max() > 1e-3 * np.abs(Q).max()
    for bad in (0.0, 1.5):
        with pytest.raises(ValueError, match="fraction must lie in"):
            Projection(MEMBRANE, 1, fraction=bad)
    with pytest.raises(ValueError, match="needs a P1 fit"):
        remedy_kernels(mesh, MAT, Remedy("st0", (Projection(MEMBRANE, 0, fraction=0.1),)))


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", ["ansz-ams1", "ansz-ams1-st", "ansz-rm-s1"])
def test_compiled_force_and_energy_equal_the_numpy_path(element, remedy):
    """compiled_assumed (numba) against the numpy path to 1e-12 on a curved mesh at a finite,
    random state: force (also into out=, no new array), strain energy, and both with the cross terms
    of the Regge membrane (rm-s1); the energy of the last force pass is reused only at that same state."""
    check_compiled_force_and_energy(_curved(element), remedy)


def check_compiled_force_and_energy(mesh, remedy):
    """The compiled force and energy of ``remedy`` (a name or Remedy) against numpy (also the candidates' test)."""
    pytest.importorskip("numba")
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
@pytest.mark.parametrize("remedy", ["ansz-ams1", "ansz-ams1-st5", "ansz-rm-s1"])
def test_compiled_tangent_equals_the_numpy_path(element, remedy):
    """The compiled force + tangent of the assumed-strain kernels against numpy to 1e-12 (same csr
    pattern, exactly symmetric), cross terms (rm-s1's) included, at a finite random state."""
    check_compiled_tangent(_curved(element, nm=2), remedy)


def check_compiled_tangent(mesh, remedy):
    """The compiled force + tangent of ``remedy`` against numpy (also the candidates' test)."""
    pytest.importorskip("numba")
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


@pytest.mark.parametrize("variant", ["FNMC-AS", "TN1Q-AS", "SNQ-AS", "SNQ-RM", "SNQ-ST"])
def test_compiled_kelvin_voigt_equals_the_numpy_path(variant):
    """compiled_assumed_viscous against the numpy path to 1e-12 on a curved mesh at a finite state
    with random velocities, element 0 at rest (its rate terms skipped): force (also into out=),
    K = -dQ/du (not symmetric) and D = -dQ/dv (exactly symmetric) in the kernels' csr pattern."""
    pytest.importorskip("numba")
    from exudyn_ancf_tri import VARIANTS
    assert set(VARIANTS) == {"FNMC-AS", "TN1Q-AS", "SNQ-AS", "SNQ-RM", "SNQ-ST"}     # all of them here
    mesh = _curved(variant, nm=2)
    fast, ref = MeshKernels(mesh, MAT), MeshKernels(mesh, MAT, backend="numpy")
    assert fast._compiled_force() and not ref._compiled_force()
    rng, eta = np.random.default_rng(21), 1e-3
    u, v = 1e-3 * rng.standard_normal(fast.n), rng.standard_normal(fast.n)
    v[fast.dofs[0]] = 0.0
    Q, K, D = ref.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)
    assert np.abs(Q - ref.elastic_force(u=u)).max() > 1e-2 * np.abs(Q).max()          # the viscous part is there
    out = np.full(fast.n, np.nan)
    assert fast.viscoelastic_force(u=u, v=v, eta=eta, out=out) is out
    np.testing.assert_allclose(out, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    Qc, Kc, Dc = fast.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)
    np.testing.assert_allclose(Qc, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    for got, want in ((Kc, K), (Dc, D)):
        np.testing.assert_array_equal(got.indptr, K.indptr)
        np.testing.assert_array_equal(got.indices, K.indices)
        np.testing.assert_allclose(got.data, want.data, rtol=0, atol=1e-12 * np.abs(want.data).max())
    Dd = Dc.toarray()
    np.testing.assert_array_equal(Dd, Dd.T)
    np.testing.assert_allclose(ref.viscoelastic_force(u=u, v=v, eta=eta, out=out), Q, rtol=0, atol=0)   # numpy out=


@pytest.mark.parametrize("variant", ["FNMC-AS", "TN1Q-AS", "SNQ-AS", "SNQ-RM", "SNQ-ST"])
def test_compiled_kelvin_voigt_jacobian_equals_the_numpy_path(variant):
    """compiled_assumed_jacobian's J = a K + b D (one pass, the combined B mapped once) against the
    numpy a K + b D to 1e-12 in the kernels' csr pattern: curved mesh, finite state, random
    velocities, element 0 at rest, a != 0 and b != 0."""
    pytest.importorskip("numba")
    from exudyn_ancf_tri import VARIANTS
    assert set(VARIANTS) == {"FNMC-AS", "TN1Q-AS", "SNQ-AS", "SNQ-RM", "SNQ-ST"}     # all of them here
    mesh = _curved(variant, nm=2)
    fast, ref = MeshKernels(mesh, MAT), MeshKernels(mesh, MAT, backend="numpy")
    rng, eta = np.random.default_rng(21), 1e-3
    u, v = 1e-3 * rng.standard_normal(fast.n), rng.standard_normal(fast.n)
    v[fast.dofs[0]] = 0.0
    _, K, D = ref.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)
    for a, b in ((2.8e-7, 5.5e-4), (1e-3, 0.9)):
        J = ref.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)
        np.testing.assert_allclose(J.toarray(), (a * K + b * D).toarray(), rtol=0, atol=1e-15 * np.abs(J.data).max())
        Jc = fast.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)
        np.testing.assert_array_equal(Jc.indptr, fast.csr_pattern[0])
        np.testing.assert_array_equal(Jc.indices, fast.csr_pattern[1])
        np.testing.assert_allclose(Jc.toarray(), J.toarray(), rtol=0, atol=1e-12 * np.abs(J.data).max())


@pytest.mark.parametrize("variant", ["FNMC-AS", "SNQ-RM"])
def test_jacobian_rate_tol_drops_the_slow_elements_rate_terms_alike(variant):
    """rate_tol (the time-step callbacks' Newton matrix): the elements with eta max |Fdot| below it
    drop a eta B*^T C Bdot*, the others keep it; compiled = numpy to 1e-12 with both kinds present;
    the dropped part is there and small; rate_tol = 0 is the exact a K + b D."""
    pytest.importorskip("numba")
    mesh = _curved(variant, nm=2)
    fast, ref = MeshKernels(mesh, MAT), MeshKernels(mesh, MAT, backend="numpy")
    rng, eta, a, b = np.random.default_rng(5), 1e-3, 1e-3, 0.9
    u, v = 1e-3 * rng.standard_normal(fast.n), rng.standard_normal(fast.n)
    v[fast.dofs[: fast.nE // 2]] *= 1e-3                       # half the elements move slowly
    F, _ = ref.state_all(None, u)
    rate = eta * np.abs(ref._rates(F, v)[0]).max(axis=(1, 2, 3))
    tol = float(np.sqrt(rate.min() * rate.max()))
    assert (rate < tol).any() and (rate >= tol).any()
    J = ref.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b, rate_tol=tol)
    Jc = fast.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b, rate_tol=tol)
    np.testing.assert_allclose(Jc.toarray(), J.toarray(), rtol=0, atol=1e-12 * np.abs(J.data).max())
    exact = ref.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)
    np.testing.assert_allclose(fast.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b, rate_tol=0.0).toarray(),
                               exact.toarray(), rtol=0, atol=1e-12 * np.abs(exact.data).max())
    dropped = np.abs((exact - J).toarray()).max() / np.abs(exact.data).max()
    assert 0 < dropped < 1e-2


def test_compiled_kelvin_voigt_names_an_inverted_element_as_numpy_does():
    pytest.importorskip("numba")
    mesh = _curved("SNQ-RM")
    fast, ref = MeshKernels(mesh, MAT), MeshKernels(mesh, MAT, backend="numpy")
    u = np.zeros(fast.n)
    u[fast.dofs[1]] = -3.0 * (mesh.q0[fast.dofs[1]] - mesh.q0[fast.dofs[1]].mean())   # turn element 1 inside out
    v = np.ones(fast.n)
    with pytest.raises(ElementInversionError) as want:
        ref.viscoelastic_force(u=u, v=v, eta=1e-3)
    for fn in (fast.viscoelastic_force, fast.viscoelastic_force_and_tangents):
        with pytest.raises(ElementInversionError) as got:
            fn(u=u, v=v, eta=1e-3)
        assert str(got.value) == str(want.value)
