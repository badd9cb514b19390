"""Shell obstacle course on the quick mesh (4 x 4 symmetric macro-elements, 128 triangles): the
plain FNMC numbers of issue 12's table, the baseline a locking remedy must beat. Linear solve
K(q0) u = f with the kernels (validation/obstacle_course.py)."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
import obstacle_course as oc  # noqa: E402


@pytest.mark.parametrize("benchmark, law, expected", [
    ("roof", "svk", 0.950),            # Scordelis-Lo, 0.3024
    ("cylinder", "corrected", 0.41),   # pinched cylinder with diaphragms, 1.8248e-5
    ("hemisphere", "corrected", 0.08),  # pinched hemisphere, 18 deg hole, 0.094
])
def test_quick_fnmc_matches_issue_table(benchmark, law, expected):
    r = oc.run_case(dict(benchmark=benchmark, law=law, element="FNMC", n=4))
    assert r["residual"] < 1e-6                       # the solve, and no rigid mode left free
    assert r["ratio"] == pytest.approx(expected, rel=0.03)


def test_symmetry_supports_remove_all_rigid_modes():
    """The free stiffness of each quick model is nonsingular (smallest eigenvalue clearly > 0)."""
    from exudyn_ancf_tri import MeshKernels
    for bench in oc.BENCHMARKS:
        mesh, fixed, f, probe, ref = oc.build(bench, "FNMC", 1)
        K = MeshKernels(mesh, oc.law_of(bench, "corrected" if bench != "roof" else "svk")).tangent_stiffness(mesh.q0)
        free = np.setdiff1d(np.arange(mesh.n_coordinates), fixed)
        lam = np.linalg.eigvalsh(K[free][:, free].toarray())
        assert lam[0] > 1e-9 * lam[-1], bench


@pytest.mark.parametrize("load, expected", [("in", 0.996), ("out", 0.992)])
def test_twisted_beam_quick(load, expected):
    """MacNeal-Harder twisted beam, FNMC on their 12 x 2 mesh (192 triangles): 5.424e-3 in the tip's
    plane, 1.754e-3 normal to it (a swapped load direction gives 0.3 or 3)."""
    r = oc.run_case(dict(benchmark=f"twisted-{load}", law="corrected", element="FNMC", n=4))
    assert r["residual"] < 1e-6
    assert r["ratio"] == pytest.approx(expected, abs=0.003)


@pytest.mark.parametrize("element", ["FNMC", "TN1Q", "SNQ"])
@pytest.mark.parametrize("remedy", [None, "ansz-ams1"])
def test_pure_bending_of_a_flat_plate_is_exact(element, remedy):
    r = oc.pure_bending(element, remedy)
    assert r["error"] < 1e-10 and r["energy_ratio"] == pytest.approx(1.0, abs=1e-10)


def test_kirchhoff_bending_candidate_fails_pure_bending():
    """The rejected candidate (bending from the mid-surface curvature through the shear gradient):
    non-conforming, it misses the exact bending state (energy 0.81) and diverges on refinement."""
    assert oc.pure_bending("FNMC", "ansz-ams1-kb")["energy_ratio"] < 0.9


def test_variant_element_runs_the_course_like_the_remedy():
    """"FNMC-AS" through the registry (MeshKernels -> AssumedStrainKernels) = FNMC + ansz-ams1: 0.859 at 4 x 4."""
    a = oc.run_case(dict(benchmark="hemisphere", law="corrected", element="FNMC-AS", n=4))
    b = oc.run_case(dict(benchmark="hemisphere", law="corrected", element="FNMC", n=4, remedy="ansz-ams1"))
    assert a["ratio"] == pytest.approx(b["ratio"], rel=1e-10) and a["ratio"] == pytest.approx(0.859, abs=0.002)


@pytest.mark.parametrize("benchmark, law, plain, remedied", [
    ("roof", "svk", 0.951, 0.988),
    ("cylinder", "corrected", 0.412, 0.600),
    ("hemisphere", "corrected", 0.079, 0.859),
    ("twisted-in", "corrected", 0.996, 0.997),
    ("twisted-out", "corrected", 0.992, 0.995),
])
def test_quick_course_of_the_variant(benchmark, law, plain, remedied):
    """FNMC-AS (ansz-ams1) on the quick mesh, one number per benchmark (REPORT section 13), and the
    plain FNMC beside it: the remedy's gain, or no loss where nothing locks."""
    r = oc.run_case(dict(benchmark=benchmark, law=law, element="FNMC-AS", n=4))
    assert r["residual"] < 1e-6
    assert r["ratio"] == pytest.approx(remedied, abs=0.002)
    assert oc.run_case(dict(benchmark=benchmark, law=law, element="FNMC", n=4))["ratio"] == pytest.approx(plain, abs=0.002)


@pytest.mark.parametrize("benchmark, law, st, tol", [
    ("cylinder", "corrected", 0.709, 0.002),
    ("hemisphere", "corrected", 0.967, 0.002),
    ("roof", "svk", 1.037, 0.002),
    ("twisted-in", "corrected", 0.999, 0.002),
    ("twisted-out", "corrected", 1.016, 0.002),
])
def test_quick_course_of_the_stabilized_remedy(benchmark, law, st, tol):
    """FNMC + ansz-ams1-st on the quick mesh (REPORT section 13): on the two pinched shells
    closer to the reference than FNMC-AS (4x4 cylinder 0.600, hemisphere 0.859), and not more than
    4 % too soft anywhere (roof 4x4 1.037, twisted-out 1.016: the price of the softer membrane)."""
    r = oc.run_case(dict(benchmark=benchmark, law=law, element="FNMC", n=4, remedy="ansz-ams1-st"))
    assert r["residual"] < 1e-6
    assert r["ratio"] == pytest.approx(st, abs=tol)
    assert r["ratio"] < 1.04
    if benchmark in ("cylinder", "hemisphere"):
        a = oc.run_case(dict(benchmark=benchmark, law=law, element="FNMC-AS", n=4))["ratio"]
        assert r["ratio"] > a + 0.1


def test_snq_st_passes_the_course_at_8x8():
    """SNQ-ST (ansz-ams1-st5: the P1 deviation at 0.5) meets issue 12's course at 8 x 8 macro-elements:
    pinched cylinder and hemisphere >= 0.95, Scordelis-Lo within 1 % of 0.3024 (measured 1.008 /
    0.963 / 1.006), and no zero-energy mode beyond the rigid ones on the patch mesh."""
    got = {b: oc.run_case(dict(benchmark=b, law=law, element="SNQ-ST", n=8))["ratio"]
           for b, law in (("cylinder", "corrected"), ("hemisphere", "corrected"), ("roof", "svk"))}
    assert got["cylinder"] >= 0.95 and got["hemisphere"] >= 0.95 and abs(got["roof"] - 1) <= 0.01
    assert got == pytest.approx({"cylinder": 1.008, "hemisphere": 0.963, "roof": 1.006}, abs=0.002)
    from exudyn_ancf_tri import SaintVenantKirchhoff, patch_mesh
    from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues
    mesh = patch_mesh("SNQ-ST", 0.1, 0.1, 0.01)
    kern = oc.make_kernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860.0))
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0


def test_snq_rm_passes_the_course_at_8x8():
    """SNQ-RM (ansz-rm-s1: the membrane strain's Regge interpolant, parameter-free) meets issue 12's
    course at 8 x 8 (measured 0.953 / 0.969 / 0.997) and is clearly better than SNQ-AS at 4 x 4 on the
    pinched shells (0.806 / 0.841 against 0.771 / 0.401), with no spurious zero-energy mode."""
    cases = (("cylinder", "corrected"), ("hemisphere", "corrected"), ("roof", "svk"))
    got = {b: oc.run_case(dict(benchmark=b, law=law, element="SNQ-RM", n=8))["ratio"] for b, law in cases}
    assert got["cylinder"] >= 0.95 and got["hemisphere"] >= 0.95 and abs(got["roof"] - 1) <= 0.01
    assert got == pytest.approx({"cylinder": 0.953, "hemisphere": 0.969, "roof": 0.997}, abs=0.002)
    coarse = {b: oc.run_case(dict(benchmark=b, law=law, element="SNQ-RM", n=4))["ratio"] for b, law in cases[:2]}
    assert coarse == pytest.approx({"cylinder": 0.806, "hemisphere": 0.841}, abs=0.002)
    from exudyn_ancf_tri import SaintVenantKirchhoff, patch_mesh
    from exudyn_ancf_tri.kernels.verification import count_zero_modes, generalized_eigenvalues
    mesh = patch_mesh("SNQ-RM", 0.1, 0.1, 0.01)
    kern = oc.make_kernels(mesh, SaintVenantKirchhoff(2.1e9, 0.27, 7860.0))
    assert count_zero_modes(generalized_eigenvalues(kern)) == 6
    assert count_zero_modes(generalized_eigenvalues(kern, mesh.minimal_supports([0, 0, 0], [0, 0.1, 0]))) == 0


def test_cylinder_diagnostics_profile_and_interpolant():
    """The profile's load station is the course's number; the interpolant of a finer solution at the
    8x8 nodes (nested meshes) carries that solution's load displacement exactly and nearly its membrane
    energy, while FNMC's 8x8 kernels see far more transverse-shear energy in it than SNQ's (REPORT
    Sec. 13: the cubic mid-surface against the linear director)."""
    prof = oc.cylinder_profile("FNMC", "ansz-ams1", 8)
    assert prof["crown"][0] == pytest.approx(oc.run_case(dict(benchmark="cylinder", law="corrected",
                                                              element="FNMC", n=8, remedy="ansz-ams1"))["ratio"], rel=1e-12)
    with pytest.raises(ValueError, match="no node of the 4x4 mesh"):
        oc.cylinder_profile("FNMC", "ansz-ams1", 4)
    fn = oc.interpolant_energy("FNMC", "ansz-ams1", 8, fine=16)
    sn = oc.interpolant_energy("SNQ", "ansz-ams1", 8, fine=16)
    fine_load = oc.run_case(dict(benchmark="cylinder", law="corrected", element="FNMC", n=16, remedy="ansz-ams1"))["ratio"]
    assert fn["interpolant_load"] == pytest.approx(fine_load, rel=1e-10) == sn["interpolant_load"]
    assert fn["interpolant_split"]["membrane"] == pytest.approx(fn["fine_split"]["membrane"], rel=0.05)
    assert fn["fine_split"]["total"] == pytest.approx(1.0, rel=1e-12)
    assert fn["interpolant_split"]["shear"] > 3 * sn["interpolant_split"]["shear"] > 30 * fn["fine_split"]["shear"]   # 1.98, 0.39, 0.012
