"""Shared machinery of the validation studies (Sec. 9): options, a resumable case store,
one executor interface for local processes or a Dask cluster, pendulum cases, figures.

Every study is ``python validation/<study>.py [--quick] [--results DIR] [--jobs N]
[--scheduler ADDRESS]``; results go to ``validation/results/<study>[-quick]/``:
``cases/<key>.json`` (one per finished case, written atomically, so an interrupted
study resumes), ``summary.json`` (what the report reads) and PNG figures.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np

from exudyn_ancf_tri.results.files import read_json, write_json

RESULTS = ROOT / "validation" / "results"


# ------------------------------------------------------------------ options
def parser(study: str, description: str) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=description,
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small meshes and short runs (CI, minutes)")
    ap.add_argument("--results", default=None, help=f"results folder (default validation/results/{study}[-quick])")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="local worker processes")
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address (e.g. tcp://host:8786)")
    ap.add_argument("--recompute", action="store_true", help="ignore stored cases")
    ap.set_defaults(study=study)
    return ap


def results_dir(args) -> Path:
    d = Path(args.results) if args.results else RESULTS / (args.study + ("-quick" if args.quick else ""))
    d.mkdir(parents=True, exist_ok=True)
    return d


# ------------------------------------------------------------- case store
class CaseStore:
    """One JSON file per finished case under ``folder/cases``, written atomically."""

    def __init__(self, folder: Path):
        self.folder = Path(folder) / "cases"
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def done(self, key: str) -> bool:
        return self.path(key).exists()

    def load(self, key: str) -> dict:
        return read_json(self.path(key))

    def save(self, key: str, data: dict) -> None:
        write_json(self.path(key), data)


# --------------------------------------------------------------- executors
class _DaskExecutor:
    """The subset of concurrent.futures.Executor the studies use, on a Dask cluster."""

    def __init__(self, address: str):
        try:
            from dask.distributed import Client, as_completed as dask_completed
        except ImportError as exc:
            raise SystemExit("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from exc
        self.client, self._completed = Client(address), dask_completed

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def as_completed(self, futures):
        return self._completed(futures)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.client.close()


class _LocalExecutor(ProcessPoolExecutor):
    """Worker processes started fresh ("spawn"), not forked: a process that has run the compiled
    kernels holds numba's OpenMP threads, and a forked child of it dies (seen: BrokenProcessPool
    in every study run from a pytest session that had used them)."""

    def __init__(self, max_workers):
        import multiprocessing
        super().__init__(max_workers=max_workers, mp_context=multiprocessing.get_context("spawn"))

    def as_completed(self, futures):
        return as_completed(futures)


def executor(args):
    """Dask when ``--scheduler`` is given, else local processes; the same interface."""
    if args.scheduler:
        return _DaskExecutor(args.scheduler)
    return _LocalExecutor(max_workers=max(1, args.jobs))


def run_cases(args, cases: dict, fn, store: CaseStore, cost=None) -> dict:
    """Run ``fn(params)`` for every case not yet stored; return {key: result} for all.

    cases: key -> params (picklable dict). Each finished case is saved at once.
    cost:  optional key -> relative cost, for the time-left estimate and the order.
    Prints (to stderr) a line first (cases to compute, stored) and one per finished case: its key,
    its own wall time, cases done / total, elapsed, estimated time left. The workers' solves print
    no progress lines of their own (:func:`timed_case`).
    """
    todo = [k for k in cases if args.recompute or not store.done(k)]
    cost = cost or {k: 1.0 for k in cases}
    todo.sort(key=lambda k: -cost[k])                    # longest first: better packing
    total_cost = sum(cost[k] for k in todo) or 1.0
    n_done, done_cost, t0 = len(cases) - len(todo), 0.0, time.perf_counter()
    say(f"{args.study}: {len(todo)} of {len(cases)} cases to compute ({n_done} stored)")
    if todo:
        with executor(args) as ex:
            futures = {ex.submit(timed_case, fn, cases[k]): k for k in todo}
            for fut in ex.as_completed(list(futures)):
                key = futures[fut]
                seconds, result = fut.result()          # raises here if the case failed
                store.save(key, result)
                n_done += 1
                done_cost += cost[key]
                el = time.perf_counter() - t0
                left = el * (total_cost - done_cost) / max(done_cost, 1e-12)
                say(f"  {key}: {seconds:.1f} s  ({n_done}/{len(cases)} cases, {el:.0f} s elapsed, "
                     f"about {left:.0f} s left)")
    if todo:
        log_run(store.folder.parent, dict(finished=time.strftime("%Y-%m-%d %H:%M:%S"), computed_cases=len(todo),
                                          total_cases=len(cases), elapsed_s=time.perf_counter() - t0,
                                          jobs=None if args.scheduler else args.jobs, scheduler=args.scheduler))
    return {k: store.load(k) for k in cases}


def log_run(folder: Path, record: dict) -> list:
    """Append one invocation's wall clock to ``folder/runs.json`` (the report's study wall time)."""
    path = Path(folder) / "runs.json"
    runs = read_json(path)["runs"] if path.exists() else []
    runs.append(record)
    write_json(path, {"runs": runs}, indent=1)
    return runs


def study_wall_time(folder: Path) -> float | None:
    """Wall clock [s] of the invocations that computed cases, from ``runs.json``."""
    path = Path(folder) / "runs.json"
    return sum(r["elapsed_s"] for r in read_json(path)["runs"]) if path.exists() else None


def timed_case(fn, params) -> tuple[float, dict]:
    """(wall time [s], fn(params)) in a worker, with the solves' own progress lines off
    (exudyn_ancf_tri.multibody.progress.PROGRESS_ENV): the study prints one line per case."""
    os.environ["EXUDYN_ANCF_TRI_PROGRESS"] = "0"
    t0 = time.perf_counter()
    result = fn(params)
    return time.perf_counter() - t0, result


def say(line: str) -> None:
    """A progress line of a study, to stderr (the results go to stdout)."""
    print(line, file=sys.stderr, flush=True)


# ------------------------------------------------------------ pendulum cases
def pendulum_args(params: dict):
    """Model arguments from a case dict (keys as the model options, underscores)."""
    from models import common
    argv = []
    for k, v in params.items():
        if k in ("model", "sensors", "link_length"):
            continue
        argv += [f"--{k.replace('_', '-')}", str(v)]
    return common.parser("case").parse_args(argv)


def run_pendulum_case(params: dict, extra_sensors=None) -> dict:
    """One pendulum simulation (worker side). params: model = "flexible" | "rigid" plus
    model options; returns t, B, strain_C (when flexible), energy and meta.
    ``extra_sensors(body, points)`` adds sensors to the flexible model."""
    import time as _time
    from models import common, flexible_pendulum, rigid_pendulum
    args = pendulum_args(params)
    model = params.get("model", "flexible")
    if model == "flexible":
        run = flexible_pendulum.build(args, extra_sensors=extra_sensors)
    else:
        run = rigid_pendulum.build(args)
    wanted = params.get("sensors")
    if wanted:
        run.sensors = {k: v for k, v in run.sensors.items() if k in wanted or k.startswith("x_")}
    t0 = _time.perf_counter()
    res = common.simulate(run, args)
    res["meta"]["case_wall_time_s"] = _time.perf_counter() - t0
    res["meta"]["params"] = params
    return {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v) for k, v in res.items()}


# ------------------------------------------------------------------- numbers
def shear_rule(params: dict):
    """The reduced transverse-shear rule (1 point in-plane x 2 through the thickness) if the case
    asks for it (``params["reduced_shear"]``; meant for TNL, see validation/locking.py), else None."""
    from exudyn_ancf_tri import triangle_prism_rule
    return triangle_prism_rule(1, 2) if params.get("reduced_shear") else None


def case_label(params: dict) -> str:
    """Element name, with " rs" when its transverse shear is on the reduced rule and
    " nu <nu> <law>" for a case with nu > 0."""
    label = params["element"] + (" rs" if params.get("reduced_shear") else "")
    if params.get("nu", 0.0) > 0:
        label += f" nu {params['nu']} {params.get('law', 'svk')}"
    return label


def solve_in_load_steps(mbs, steps: int) -> tuple[str, float]:
    """Exudyn SolveStatic of an assembled ``mbs`` in ``steps`` equal load steps, sensors
    stored twice per step. Returns (status, wall time [s]); a failure keeps the load steps
    that converged (in the sensors) and is reported in the status, not raised."""
    from exudyn_ancf_tri import default_settings, solve_static
    s = default_settings(1.0, 1.0, write_period=1.0 / steps / 2)
    s.staticSolver.numberOfLoadSteps = steps
    t0 = time.perf_counter()
    status = "completed"
    try:
        solve_static(mbs, s)
    except Exception as exc:
        status = f"failed: {str(exc).splitlines()[0][:200]}"
    return status, time.perf_counter() - t0


def normalized_rms(y, y_ref, t=None, t_ref=None) -> float:
    """sqrt(mean((y - y_ref)^2)) / (max(y_ref) - min(y_ref)) over the whole history.

    With the sample times ``t`` and ``t_ref``, the reference is interpolated to ``t``
    (histories written at different periods); otherwise samples are paired by index."""
    y, y_ref = np.asarray(y, float), np.asarray(y_ref, float)
    if t is not None and t_ref is not None:
        y_ref = np.interp(np.asarray(t, float), np.asarray(t_ref, float), y_ref)
    n = min(len(y), len(y_ref))
    span = y_ref[:n].max() - y_ref[:n].min()
    return float(np.sqrt(np.mean((y[:n] - y_ref[:n]) ** 2)) / span)


# -------------------------------------------------------------------- figures
def captioned(fig, caption: str):
    """``fig`` with the setup that made it written under the axes (as the saved PNGs have it)."""
    fig.text(0.01, 0.005, caption, fontsize=7, va="bottom", ha="left", wrap=True)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    return fig


def save_figures(figures: dict, folder: Path) -> dict:
    """Save a study's ``plot(summary, cases)`` figures ({file name: captioned Figure}) as PNGs
    in ``folder``, atomically, and close them. Returns {file name: path}."""
    from exudyn_ancf_tri.results.files import atomic_path
    import matplotlib.pyplot as plt
    paths = {}
    for name, fig in figures.items():
        with atomic_path(Path(folder) / name) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
        plt.close(fig)
        paths[name] = Path(folder) / name
    return paths


def load_results(folder: Path) -> tuple[dict, dict]:
    """(summary, cases) of a results folder: ``summary.json`` and {key: case} from
    ``cases/<key>.json`` (empty for the studies that store no cases). What the notebooks and
    ``plot(summary, cases)`` of each study read."""
    folder = Path(folder)
    if not (folder / "summary.json").exists():
        raise FileNotFoundError(f"no summary.json in {folder}: run the study first (python validation/<study>.py)")
    cases = {p.stem: read_json(p) for p in sorted((folder / "cases").glob("*.json"))}
    return read_json(folder / "summary.json"), cases


def pyplot():
    """matplotlib.pyplot, on the Agg backend unless pyplot was imported already (a notebook's
    inline backend is kept)."""
    import matplotlib
    if "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
