"""Every validation study in --quick mode checks one physical number (the notebooks: tests/test_notebooks.py)."""
import sys
from pathlib import Path

import numpy as np
import pytest

VALIDATION = Path(__file__).resolve().parents[1] / "validation"
sys.path.insert(0, str(VALIDATION))


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return tmp_path_factory.mktemp("validation")


def run(study, results):
    module = __import__(study)
    return module.main(["--quick", "--jobs", "1", "--results", str(results / study)])


def test_rigid_body_motion(results):
    s = run("rigid_body_motion", results)
    assert {r["element"] for r in s["rows"]} == {"TNL", "SNQ", "TN1", "TN2", "FNMC", "RECT"}
    assert max(r["max_deviation_over_L"] for r in s["rows"]) < 0.005     # 0.5 % of L


def test_patch_test(results):
    s = run("patch_test", results)
    for r in s["rows"]:
        assert (r["zero_modes_free"], r["zero_modes_supported"]) == (6, 0), r["element"]
        assert r["patch_strain_error"] < 1e-11


def test_convergence(results):
    s = run("convergence", results)
    for element in ("FNMC", "TN2", "SNQ"):
        own = [r["vs_own"]["B_z"] for r in s["tables"][element] if "vs_own" in r]
        assert own[1] < own[0], element                   # refinement reduces the error
    assert s["timestep"] and all(np.isfinite(t["vs_smallest_step"]["B_z"]) for t in s["timestep"])


def test_continuity(results):
    s = run("continuity", results)
    spread = {r["element"]: r["max_relative_spread"] for r in s["rows"]}
    assert max(spread[e] for e in ("FNMC", "TN1", "TN2")) < 1e-10
    assert min(spread[e] for e in ("TNL", "SNQ")) > 1e-2


def test_quasi_periodic(results):
    s = run("quasi_periodic", results)
    for r in s["rows"]:
        assert r["relative_energy_drift"] < 1e-3, r["element"]


def test_shell_geometry(results):
    s = run("shell_geometry", results)
    assert max(r["max_reference_strain"] for r in s["rows"]) < 1e-12
    assert all(r["dynamic"]["energy_drift_J"] < 1e-4 * r["dynamic"]["kinetic_max_J"] for r in s["rows"] if "dynamic" in r)


def test_sze_cantilever(results):
    s = run("sze_cantilever", results)
    fnmc = [r for r in s["rows"] if r["element"] == "FNMC"][0]
    assert abs(fnmc["P1.0"]["error_w"]) < 0.01 and abs(fnmc["P0.5"]["error_w"]) < 0.01   # Sze et al. w


def test_sze_annular(results):
    s = run("sze_annular", results)
    r = s["rows"][0]
    assert r["status"] == "completed" and r["load_reached"] == pytest.approx(1.0)
    assert 5 < r["wA"] < r["wB"]                    # large lift, the outer corner rises more


def test_sze_pullout(results):
    s = run("sze_pullout", results)
    r = s["rows"][0]
    assert r["status"] == "completed" and r["wA_reached"] == pytest.approx(1.5)
    at = r["P0.1"]
    assert at["wA"] is not None
    # the ring ovalizes: B and C, a quarter turn from A, move inwards by more than A moves out
    assert at["minus_uB"] > at["wA"] > 0 and at["minus_uC"] > at["wA"]


def test_locking(results):
    s = run("locking", results)
    r = {(x["element"], x["slenderness"], x["law"], x["nu"]): x["ratio"] for x in s["rows"]}
    assert r[("FNMC", 1000, "svk", 0.0)] == pytest.approx(1.0, abs=0.01)           # no shear locking
    assert r[("FNMC", 100, "svk", 0.3)] < 0.9                                       # Poisson thickness locking
    assert 0.91 < r[("FNMC", 100, "corrected", 0.3)] < 1.0                          # the remedy's effect
    assert r[("TNL", 1000, "svk", 0.0)] < 0.1                                       # TNL shear locking
    assert r[("TNL", 1000, "svk-reduced-shear", 0.0)] > 0.5                         # its remedy (80 triangles)


def test_closed_shells(results):
    s = run("closed_shells", results)
    r = {(x["kind"], x["element"], x["n_around"]): x for x in s["rows"]}
    assert r[("ring", "FNMC", 32)]["ratio"] == pytest.approx(1.0, abs=0.02)       # thin-ring theory
    assert r[("ring", "FNMC", 16)]["ratio"] < r[("ring", "FNMC", 32)]["ratio"]    # coarse: membrane locking
    assert r[("tube", "FNMC", 4)]["ratio"] == pytest.approx(1.0, abs=0.03)        # Euler-Bernoulli f1


def test_rotating_blade(results):
    """Blade clamped to a driven hub at 30 rad/s (quick: 24 triangles) against the rotating beam
    calibrated to the plate's own non-rotating flap frequency (measured 0.9978 / 1.0099), and the
    Southwell coefficient from the plate runs against the beam's 1.499 (measured 1.483). A hinge
    instead of the clamp, or a missing centrifugal tension, fails every one of these."""
    s = run("rotating_blade", results)
    r = {row["omega"]: row for row in s["rows"]}
    assert r[30.0]["ratio_flap_calibrated"] == pytest.approx(1.0, abs=0.005)
    assert r[30.0]["ratio_sag_calibrated"] == pytest.approx(1.0, abs=0.02)
    assert r[30.0]["southwell"] == pytest.approx(r[30.0]["beam_southwell"], rel=0.03)
    assert r[30.0]["stiffening_sag"] < 0.7            # the spin really stiffened it


def test_report_is_generated_from_summaries(results, tmp_path):
    import report
    if not (results / "patch_test" / "summary.json").exists():
        run("patch_test", results)                 # run alone (-k), the report still has a study
    present = []
    for study in report.STUDIES:
        (results / f"{study}-quick").mkdir(exist_ok=True)
        src = results / study / "summary.json"
        if src.exists():
            (results / f"{study}-quick" / "summary.json").write_text(src.read_text())
            present.append(study)
    assert present, "no study ran before the report test"
    text = report.main(["--results", str(results), "--quick", "--out", str(tmp_path / "REPORT.md")])
    for study in present:
        assert f"Not run yet: `python validation/{study}.py`" not in text, study
    assert text.count("\n## ") == len(report.STUDIES)


def test_interrupted_study_resumes_without_recomputing(results):
    """Finished cases are kept: delete one, rerun, only that one is computed again."""
    import rigid_body_motion
    folder = results / "resume"
    rigid_body_motion.main(["--quick", "--jobs", "1", "--results", str(folder)])
    cases = sorted((folder / "cases").glob("*.json"))
    stamps = {p.name: p.stat().st_mtime_ns for p in cases}
    cases[0].unlink()
    rigid_body_motion.main(["--quick", "--jobs", "1", "--results", str(folder)])
    after = {p.name: p.stat().st_mtime_ns for p in (folder / "cases").glob("*.json")}
    assert set(after) == set(stamps)
    changed = [n for n in after if after[n] != stamps[n]]
    assert changed == [cases[0].name]
    assert not list((folder / "cases").glob("*.tmp*"))


def test_dask_scheduler_runs_the_same_code_path(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    import patch_test  # noqa: F401  (a study without cases: check the executor on one case instead)
    import _study
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cl:
        args = _study.parser("dask", "").parse_args(["--scheduler", cl.scheduler_address, "--results", str(tmp_path)])
        params = dict(model="rigid", length=0.1, width=0.1, thickness=0.01, end_time=0.01, step=1e-3)
        res = _study.run_cases(args, {"rigid": params}, _study.run_pendulum_case, _study.CaseStore(tmp_path))
    assert len(res["rigid"]["t"]) == 11 and (tmp_path / "cases" / "rigid.json").exists()


def test_committed_report_is_what_report_py_renders():
    """validation/REPORT.md is report.py's rendering of the committed results (no hand edits,
    no stale numbers): rerun `python validation/report.py` after a study."""
    import report
    assert report.render() == (VALIDATION / "REPORT.md").read_text()
