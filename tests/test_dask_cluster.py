"""A study on a 2-process Dask LocalCluster, as a user's cluster runs it (worker processes that
import the package and the study on their own): the same numbers as the local executor, and a
sweep whose worker dies mid-way resumes on the rerun without losing a finished case."""
import json
import os
import sys
import time
from pathlib import Path

import pytest

VALIDATION = Path(__file__).resolve().parents[1] / "validation"
sys.path.insert(0, str(VALIDATION))

distributed = pytest.importorskip("dask.distributed")
import dask  # noqa: E402

import locking  # noqa: E402  (the study: --quick is 22 small static cases)

_original_run_case = locking.run_case
DIE_ON = "TN2-Lh1000-svk-nu0.0"            # the case whose worker process dies
ENV_DIE = "EXUDYN_ANCF_TRI_TEST_DIE_AFTER"  # "<folder>:<n>": die once n cases are stored there


def dying_run_case(p: dict) -> dict:
    """locking.run_case, except that the worker running DIE_ON waits until some other cases are
    stored and then ends its own process (os._exit: no exception, no clean shutdown)."""
    key = f"{p['element']}-Lh{round(locking.L / p['h'])}-{p['law']}-nu{p['nu']}"
    spec = os.environ.get(ENV_DIE)
    if spec and key == DIE_ON:
        folder, n = spec.rsplit(":", 1)
        t0 = time.time()
        while len(list(Path(folder).glob("*.json"))) < int(n) and time.time() - t0 < 30:
            time.sleep(0.05)
        os._exit(3)
    return locking.run_case(p)


def _cases(folder: Path) -> dict:
    return {p.stem: json.loads(p.read_text()) for p in sorted((folder / "cases").glob("*.json"))}


def _ratios(summary) -> dict:
    return {(r["element"], r["slenderness"], r["law"], r["nu"]): r["ratio"] for r in summary["rows"]}


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    folder = tmp_path_factory.mktemp("local")
    return folder, locking.main(["--quick", "--jobs", "1", "--results", str(folder)])


@pytest.fixture()
def cluster(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(VALIDATION), str(Path(__file__).parent),
                                                      os.environ.get("PYTHONPATH", "")]))
    monkeypatch.setenv(ENV_DIE, f"{tmp_path / 'dask' / 'cases'}:4")
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):     # a dead worker fails its case
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cl:
            yield cl


def test_quick_study_on_a_two_process_cluster_matches_the_local_executor(local, cluster, tmp_path):
    folder, summary = local
    with distributed.Client(cluster.scheduler_address) as client:
        pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids                   # two worker processes of their own
    out = tmp_path / "dask"
    s = locking.main(["--quick", "--scheduler", cluster.scheduler_address, "--results", str(out)])
    assert _ratios(s) == _ratios(summary)                               # the same numbers, to the bit
    assert len(_cases(out)) == len(_cases(folder)) == 22


def test_worker_dying_mid_sweep_loses_nothing_on_the_rerun(local, cluster, tmp_path, monkeypatch):
    folder, summary = local
    out = tmp_path / "dask"
    monkeypatch.setattr(locking, "run_case", dying_run_case)
    args = ["--quick", "--scheduler", cluster.scheduler_address, "--results", str(out)]
    with pytest.raises(distributed.KilledWorker):
        locking.main(args)
    first = _cases(out)
    assert 4 <= len(first) < 22 and DIE_ON not in first                 # died mid-sweep
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    monkeypatch.setattr(locking, "run_case", _original_run_case)
    s = locking.main(args)                                              # the rerun: the missing cases only
    after = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    assert all(after[n] == stamps[n] for n in stamps)                   # finished cases kept as they were
    assert set(after) == {p.name for p in (folder / "cases").glob("*.json")}
    assert _ratios(s) == _ratios(summary)
    runs = json.loads((out / "runs.json").read_text())["runs"]
    assert runs[-1]["computed_cases"] == 22 - len(first)

