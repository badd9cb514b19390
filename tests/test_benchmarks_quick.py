"""Smoke test of the benchmark scripts' case runners on tiny cases (a few seconds): the
native peer at its fastest setting, our pendulum case and the scaling profile, as the
studies call them (benchmarks/time_to_accuracy.py, peer_thinplate.py, scaling.py)."""
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))

exu = pytest.importorskip("exudyn")


def test_peer_reduced_and_full_agree_on_a_coarse_mesh():
    from peer_thinplate import run_peer
    red = run_peer(2, end_time=0.02, reduced=1)
    full = run_peer(2, end_time=0.02, reduced=0)
    assert red["support_error"] < 1e-10 and full["support_error"] < 1e-10
    assert red["newton_iterations"] >= 20 and red["jacobians"] >= 1
    assert "relTol" in red["settings"] and red["timers"]["total"] > 0
    # the tip falls under gravity, g t^2 / 2 = 1.96 mm at 20 ms for a free fall (pinned: less)
    assert -2.0e-3 < red["zB"][-1] < -1.0e-3
    assert abs(red["zB"][-1] - full["zB"][-1]) < 0.05 * abs(full["zB"][-1])


def test_time_to_accuracy_case_and_interpolation():
    import time_to_accuracy as tta
    ours = tta.run_case(dict(code="ours", element="FNMC", n=1, T=0.02, reltol=None))
    peer = tta.run_case(dict(code="peer", integration="reduced", n=2, T=0.02, reltol=1e-5))
    assert len(ours["zB"]) == len(peer["zB"]) == 21
    assert abs(ours["zB"][-1] - peer["zB"][-1]) < 0.1 * abs(peer["zB"][-1])
    assert "relTol 1e-05" in peer["settings"] and ours["force_calls"] > 20
    rows = [dict(error=2e-2, wall=1.0), dict(error=5e-3, wall=4.0)]
    assert tta.wall_at(1e-2, rows) == pytest.approx(2.0)          # log-log: halfway in log error
    assert tta.wall_at(1e-3, rows) is None
    assert tta.interleaved({"a": [1, 2, 3], "b": [4]}) == [1, 4, 2, 3]
    assert tta.nrms(np.array([0.0, 1.0]), np.array([0.0, 1.0])) == 0.0
    # the second reference's column: each code's time to 1 % from its own error column
    rows = [dict(group="g", error=2e-2, error_as=2e-2, wall=1.0), dict(group="g", error=5e-3, error_as=3e-2, wall=4.0)]
    assert tta.reach_table(rows) == {"g": pytest.approx(2.0)}
    assert tta.reach_table(rows, "error_as") == {"g": None}


def test_time_to_accuracy_names_the_assumed_strain_path():
    """The -AS variants' force comes from the assumed-strain kernels: the case's backend says which
    path ran (their MeshKernels-level backend attribute is the plain part's "numpy")."""
    pytest.importorskip("numba")
    import time_to_accuracy as tta
    from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate
    kern = MeshKernels(plate("FNMC-AS", 1.0, 1.0, 0.1, nm=1), SaintVenantKirchhoff(2.1e6, 0.27, 7860))
    assert tta.backend_label(kern) == "assumed strain, compiled"
    plain = MeshKernels(plate("FNMC", 1.0, 1.0, 0.1, nm=1), SaintVenantKirchhoff(2.1e6, 0.27, 7860))
    assert tta.backend_label(plain).endswith("(compiled)")


def test_scaling_case_reports_timers_and_settings():
    import scaling
    r = scaling.one_case(1, 0.005, "tuned", 1e-4)
    assert r["steps"] == 5 and r["relTol"] == 1e-4 and r["reuseAnalyzedPattern"]
    assert r["newton_iterations"] >= 5 and r["timers"]["newtonIncrement"] > 0
    assert r["median_step_ms"] > 0 and r["max_rss_mb"] > 0


def test_assumed_kernels_case_compares_the_two_paths():
    pytest.importorskip("numba")
    import assumed_kernels
    r = assumed_kernels.measure("SNQ-ST", 1, 1)
    assert r["remedy"] == "ansz-ams1-st5" and r["E"] == 8
    assert r["rel_diff"] < 1e-12 and r["numpy_ms"] > 0 and r["compiled_ms"] > 0


def test_kernel_benchmark_times_the_numpy_path_as_numpy():
    """benchmarks/kernels.py's numpy columns must time numpy: MeshKernels' default is compiled
    (a run once timed the compiled path in both columns, ratio 1.0)."""
    import kernels
    kern = kernels.numpy_kernels(kernels.benchmark_mesh("FNMC", 1))
    assert kern.backend == "numpy" and not kern._use_compiled()
