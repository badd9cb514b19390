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
