"""Mutation testing: apply plausible bugs to the package one at a time and run the tests
that should catch each (issue 14, item 4). Plain Python, no dependency beyond the test suite.

Each mutant (:data:`MUTANTS`, in tools/mutants.py) is an id, a package file, one or more exact
(original snippet, replacement) edits, a description and the test files (or pytest node ids)
that must fail against it. A run

1. snapshots the working tree once (a copy of the repository without .git, .venv and caches
   in a private temporary directory): the checkout itself is never edited, so the run can go on
   while others edit it, and every mutant is measured against the same code;
2. checks every snippet against the snapshot: a snippet that is not found exactly once makes
   the mutant **stale** (the code changed; update tools/mutants.py), reported, never run;
3. checks that pytest in the copy imports the copy's package (PYTHONPATH = the copy, ahead
   of the virtual environment's editable install of the checkout) and that an obvious
   sanity mutant is killed;
4. runs each distinct test entry once on the clean copy (baseline): an entry that fails or
   times out there cannot tell a mutant from the code and is left out of the mutants' runs
   (reported);
5. per mutant: refreshes the copy from the snapshot, applies the edits, runs
   ``python -m pytest <tests> -q -x -p no:cacheprovider`` with a timeout, and classifies it:
   **killed** (a test failed or errored), **survived** (all passed), **timeout**;
6. writes tools/mutation_results.json (everything) and tools/mutation_results.md (summary,
   survivors with the mutant's equivalence note where it has one, stale mutants).

Numba's on-disk cache goes to a directory per work slot next to the copy (NUMBA_CACHE_DIR),
never the checkout's; mutants of the compiled modules (compiled*.py) get a throwaway one. Threads are pinned to 1
(NUMBA_NUM_THREADS, OMP_NUM_THREADS, OPENBLAS_NUM_THREADS) for a shared machine.

Usage::

    .venv/bin/python tools/mutation.py                 # all mutants, results to tools/
    .venv/bin/python tools/mutation.py --list          # ids, files, tests
    .venv/bin/python tools/mutation.py --only kern-geo-sign --only bridge-jac-factor
    .venv/bin/python tools/mutation.py --jobs 2 --timeout 240
    .venv/bin/python tools/mutation.py --check          # staleness only (fast, runs nothing)
    .venv/bin/python tools/mutation.py --without tests/test_connections.py --out /tmp/m

Exit status: 0 when every survivor is explained as an equivalent mutant (its ``equivalent``
note) and none is stale, 1 otherwise, 2 on a setup failure.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import datetime as _dt
import fnmatch
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutants import MUTANTS, SANITY, Mutant  # noqa: E402

#: what the snapshot leaves out (heavy, private or regenerated)
EXCLUDES = [".git", ".venv", "__pycache__", ".pytest_cache", "*.egg-info", "build", "solution",
            "validation/results/*-quick", "benchmarks/*-quick.*", "tools/mutation_results.*"]
DEFAULT_TIMEOUT = 180.0
RESULTS = REPO / "tools" / "mutation_results"


# ------------------------------------------------------------------ snapshot and edits
def _excluded(rel: str) -> bool:
    """Whether a path relative to the repository root is left out of the snapshot."""
    parts = rel.split("/")
    for pat in EXCLUDES:
        if "/" in pat:
            if fnmatch.fnmatch(rel, pat) or any(fnmatch.fnmatch("/".join(parts[:k]), pat)
                                                for k in range(1, len(parts))):
                return True
        elif any(fnmatch.fnmatch(p, pat) for p in parts):
            return True
    return False


def sync(src: Path, dst: Path, skip=_excluded) -> int:
    """Make the tree dst equal to src (files compared by size and mtime; copies keep mtimes,
    so numba's cache of an unchanged module stays valid), without the paths ``skip`` names.
    Files in dst that src lacks are removed. Returns the number of files copied."""
    copied = 0
    dst.mkdir(parents=True, exist_ok=True)
    wanted = set()
    for dirpath, dirnames, filenames in os.walk(src):
        rel_dir = os.path.relpath(dirpath, src)
        rel_dir = "" if rel_dir == "." else rel_dir + "/"
        dirnames[:] = [d for d in dirnames if not skip(rel_dir + d)]
        for d in dirnames:
            wanted.add(rel_dir + d)
            (dst / (rel_dir + d)).mkdir(exist_ok=True)
        for name in filenames:
            rel = rel_dir + name
            if skip(rel) or os.path.islink(os.path.join(dirpath, name)):
                continue
            wanted.add(rel)
            s, d = Path(dirpath) / name, dst / rel
            st = s.stat()
            try:
                dt = d.stat()
                if dt.st_size == st.st_size and dt.st_mtime_ns == st.st_mtime_ns:
                    continue
            except FileNotFoundError:
                pass
            shutil.copy2(s, d)
            copied += 1
    for dirpath, dirnames, filenames in os.walk(dst, topdown=False):
        rel_dir = os.path.relpath(dirpath, dst)
        rel_dir = "" if rel_dir == "." else rel_dir + "/"
        for name in filenames:
            if rel_dir + name not in wanted:
                os.remove(os.path.join(dirpath, name))
        for d in dirnames:
            if rel_dir + d not in wanted and not os.path.islink(os.path.join(dirpath, d)):
                shutil.rmtree(os.path.join(dirpath, d), ignore_errors=True)
    return copied


def snapshot(src: Path, dst: Path, from_head: bool = False) -> None:
    """Copy the working tree src to dst without EXCLUDES; ``from_head``: the committed tree
    (git archive HEAD) instead, e.g. while someone has a hand-made bug in the checkout."""
    if not from_head:
        sync(src, dst)
        return
    dst.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(["git", "-C", str(src), "archive", "--format=tar", "HEAD"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(dst)], input=archive, check=True)


def refresh(base: Path, work: Path) -> None:
    """Make work identical to the snapshot base (only changed files are copied)."""
    sync(base, work, skip=lambda rel: False)


def staleness(m: Mutant, root: Path) -> str | None:
    """None when every edit's snippet occurs exactly once in root/m.file, else why not."""
    path = root / m.file
    if not path.exists():
        return f"{m.file} does not exist"
    text = path.read_text()
    for k, (old, new) in enumerate(m.edits):
        n = text.count(old)
        if n != 1:
            return f"edit {k}: snippet found {n} times in {m.file}: {old[:70]!r}"
        if old == new:
            return f"edit {k}: replacement equals the original"
        text = text.replace(old, new)
    return None


def apply(m: Mutant, root: Path) -> None:
    if not m.edits:
        return
    path = root / m.file
    text = path.read_text()
    for old, new in m.edits:
        if text.count(old) != 1:
            raise RuntimeError(f"{m.id}: snippet not found exactly once in {m.file}: {old[:70]!r}")
        text = text.replace(old, new)
    path.write_text(text)
    os.utime(path)                                       # new mtime: numba must not trust its cache


# ------------------------------------------------------------------ running pytest
def environment(work: Path, cache: Path) -> dict:
    env = dict(os.environ)
    for k in ("PYTEST_ADDOPTS", "PYTEST_PLUGINS"):
        env.pop(k, None)
    env.update(PYTHONPATH=str(work), NUMBA_CACHE_DIR=str(cache), NUMBA_NUM_THREADS="1",
               OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1", MPLBACKEND="Agg",
               PYTHONDONTWRITEBYTECODE="1")
    return env


def run_pytest(tests: list[str], work: Path, cache: Path, timeout: float, extra_env=()) -> dict:
    """Run pytest on ``tests`` inside ``work`` (``extra_env``: (name, value) pairs over
    :func:`environment`); returns rc, seconds, output tail, failed ids."""
    cmd = [sys.executable, "-m", "pytest", *tests, "-q", "-x", "-p", "no:cacheprovider"]
    t0 = time.perf_counter()
    env = environment(work, cache)
    env.update(dict(extra_env))
    proc = subprocess.Popen(cmd, cwd=work, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        rc = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)              # the whole group pytest started, ours only
        out, _ = proc.communicate()
        rc = None
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", out or "", flags=re.M)
    return {"rc": rc, "seconds": round(time.perf_counter() - t0, 1),
            "tail": "\n".join((out or "").strip().splitlines()[-8:]), "failed": failed}


def check_import(work: Path, cache: Path) -> str:
    """The package file that Python in the copy imports (must be the copy's)."""
    env = environment(work, cache)
    r = subprocess.run([sys.executable, "-c", "import exudyn_ancf_tri; print(exudyn_ancf_tri.__file__)"],
                       cwd=work, env=env, capture_output=True, text=True, timeout=120)
    return r.stdout.strip() or r.stderr.strip()


def classify(r: dict) -> str:
    if r["rc"] is None:
        return "timeout"
    if r["rc"] == 0:
        return "survived"
    if r["rc"] in (1, 2):            # 1: a test failed; 2: interrupted (collection/import error under -x)
        return "killed"
    return "error"                   # 3 internal error, 4 usage, 5 nothing collected: no verdict


# ------------------------------------------------------------------ the run
@dataclass
class Outcome:
    id: str
    file: str
    description: str
    tests: list
    status: str                      # killed, survived, timeout, error, stale, no-tests
    seconds: float = 0.0
    rc: int | None = None
    failed: list = field(default_factory=list)
    tail: str = ""
    note: str = ""                   # stale reason, or the mutant's equivalence note
    dropped_tests: list = field(default_factory=list)


class Slots:
    """Work directories (copy + numba cache), one per parallel job."""

    def __init__(self, root: Path, base: Path, n: int):
        self.base, self.free = base, queue.Queue()
        for k in range(n):
            work, cache = root / f"work{k}", root / f"numba{k}"
            cache.mkdir(parents=True, exist_ok=True)
            refresh(base, work)
            self.free.put((work, cache))

    def run(self, m: Mutant, tests: list[str], timeout: float) -> dict:
        work, cache = self.free.get()
        try:
            refresh(self.base, work)
            apply(m, work)
            own_cache = cache
            if Path(m.file).name.startswith("compiled"):   # numba code: a throwaway cache keeps the slot's clean
                own_cache = Path(tempfile.mkdtemp(prefix="numba-", dir=cache.parent))
            try:
                return run_pytest(tests, work, own_cache, timeout, getattr(m, "env", ()))
            finally:
                if own_cache is not cache:
                    shutil.rmtree(own_cache, ignore_errors=True)
        finally:
            refresh(self.base, work)
            self.free.put((work, cache))


def existing_tests(m: Mutant, root: Path, without=()) -> list[str]:
    """The mutant's test entries whose file exists in the snapshot (optional guards may not),
    less the files ``without``."""
    return [t for t in m.tests if (root / t.split("::")[0]).exists() and t.split("::")[0] not in without]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--check", action="store_true", help="only check the snippets (stale or not)")
    ap.add_argument("--only", action="append", default=[], metavar="ID", help="run only these ids (repeatable)")
    ap.add_argument("--jobs", type=int, default=1, help="mutants run in parallel (default 1)")
    ap.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT, help="seconds per pytest run")
    ap.add_argument("--no-baseline", action="store_true", help="skip the clean runs of the test entries")
    ap.add_argument("--out", default=None, help="results file stem (default tools/mutation_results for "
                    "a full run; none with --only)")
    ap.add_argument("--keep", action="store_true", help="keep the private work directory")
    ap.add_argument("--without", action="append", default=[], metavar="TESTFILE",
                    help="leave this test file out of every mutant's run (repeatable), e.g. to see "
                    "which mutants only tests/test_connections.py kills")
    ap.add_argument("--from-head", action="store_true", help="mutate the committed tree (git HEAD), "
                    "not the working tree with its uncommitted edits")
    args = ap.parse_args(argv)

    chosen = MUTANTS
    if args.only:
        known = {m.id for m in MUTANTS}
        unknown = [i for i in args.only if i not in known]
        if unknown:
            print(f"unknown mutant id(s) {unknown}; --list shows them", file=sys.stderr)
            return 2
        chosen = [m for m in MUTANTS if m.id in args.only]
    if args.list:
        for m in MUTANTS:
            print(f"{m.id:26s} {m.file:40s} {' '.join(m.tests)}\n{'':26s} {m.description}")
        print(f"{len(MUTANTS)} mutants")
        return 0

    if args.check:
        bad = [(m.id, why) for m in chosen if (why := staleness(m, REPO))]
        for i, why in bad:
            print(f"STALE {i}: {why}")
        print(f"{len(chosen) - len(bad)} of {len(chosen)} mutants apply to {REPO}")
        return 1 if bad else 0

    out_stem = Path(args.out) if args.out else (None if args.only else RESULTS)
    root = Path(tempfile.mkdtemp(prefix="exudyn-ancf-tri-mutation-"))
    started = _dt.datetime.now(_dt.timezone.utc)
    print(f"snapshot of {REPO} -> {root}/base", flush=True)
    try:
        base = root / "base"
        snapshot(REPO, base, args.from_head)
        commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.split("\n")
        dirty = [] if args.from_head else sorted({line[3:] for line in dirty
                                                  if line.strip() and not _excluded(line[3:])})
        slots = Slots(root, base, max(1, args.jobs))

        # 3. the copy's package is the one tested, and an obvious bug is caught
        work, cache = slots.free.get()
        where = check_import(work, cache)
        slots.free.put((work, cache))
        if not where.startswith(str(work)):
            print(f"setup failure: in the copy Python imports {where!r}, not the copy's package", file=sys.stderr)
            return 2
        r = slots.run(SANITY, SANITY.tests, args.timeout)
        if classify(r) != "killed":
            print(f"setup failure: the sanity mutant was not killed ({r['rc']}):\n{r['tail']}", file=sys.stderr)
            return 2
        print(f"import check: {where}; sanity mutant killed in {r['seconds']} s", flush=True)

        # 2. stale snippets
        outcomes: dict[str, Outcome] = {}
        runnable = []
        for m in chosen:
            why = staleness(m, base)
            if why:
                outcomes[m.id] = Outcome(m.id, m.file, m.description, m.tests, "stale", note=why)
            else:
                runnable.append(m)

        # 4. baseline: every distinct test entry once on the clean copy
        without = set(args.without)
        entries = sorted({t for m in runnable for t in existing_tests(m, base, without)})
        broken, baseline = set(), {}
        if not args.no_baseline:
            clean = Mutant("baseline", SANITY.file, [], "clean", [])
            with cf.ThreadPoolExecutor(max(1, args.jobs)) as pool:
                futs = {pool.submit(slots.run, clean, [t], args.timeout): t for t in entries}
                for f in cf.as_completed(futs):
                    t, r = futs[f], f.result()
                    baseline[t] = {"status": "pass" if r["rc"] == 0 else classify(r), "seconds": r["seconds"],
                                   "tail": "" if r["rc"] == 0 else r["tail"]}
                    if r["rc"] != 0:
                        broken.add(t)
                    print(f"baseline {t}: {baseline[t]['status']} ({r['seconds']} s)", flush=True)

        # 5. the mutants
        def one(m: Mutant) -> Outcome:
            tests = [t for t in existing_tests(m, base, without) if t not in broken]
            dropped = [t for t in m.tests if t not in tests]
            if not tests:
                return Outcome(m.id, m.file, m.description, m.tests, "no-tests", dropped_tests=dropped,
                               note="no test entry left to run (missing or failing on clean code)")
            r = slots.run(m, tests, args.timeout)
            return Outcome(m.id, m.file, m.description, tests, classify(r), r["seconds"], r["rc"], r["failed"],
                           r["tail"], m.equivalent or "", dropped)

        with cf.ThreadPoolExecutor(max(1, args.jobs)) as pool:
            for f in cf.as_completed([pool.submit(one, m) for m in runnable]):
                o = f.result()
                outcomes[o.id] = o
                print(f"{o.status:9s} {o.id:26s} {o.seconds:6.1f} s  {' '.join(o.failed[:1])}", flush=True)

        ordered = [outcomes[m.id] for m in chosen]
        counts = {s: sum(o.status == s for o in ordered)
                  for s in ("killed", "survived", "timeout", "error", "stale", "no-tests")}
        print("summary: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + f" of {len(ordered)} mutants")
        if out_stem is not None:
            meta = {"started": started.isoformat(timespec="seconds"),
                    "finished": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                    "commit": commit, "uncommitted_files_in_snapshot": dirty,
                    "command": " ".join(["python tools/mutation.py", *(argv if argv is not None else sys.argv[1:])]),
                    "timeout_s": args.timeout, "jobs": args.jobs, "without": sorted(without), "counts": counts}
            write_results(out_stem, meta, ordered, baseline)
            print(f"results: {out_stem}.md, {out_stem}.json")
        unexplained = [o.id for o in ordered if o.status == "survived" and not o.note]
        if unexplained:
            print(f"survivors without a test or an equivalence note: {', '.join(unexplained)}")
        return 0 if not unexplained and counts["stale"] == 0 else 1
    finally:
        if not args.keep:
            shutil.rmtree(root, ignore_errors=True)


# ------------------------------------------------------------------ reports
def write_results(stem: Path, meta: dict, outcomes: list[Outcome], baseline: dict) -> None:
    stem.parent.mkdir(parents=True, exist_ok=True)
    data = {"meta": meta, "baseline": baseline, "mutants": [asdict(o) for o in outcomes]}
    stem.with_suffix(".json").write_text(json.dumps(data, indent=1) + "\n")
    c = meta["counts"]
    lines = [
        "# Mutation testing results",
        "",
        "Written by `python tools/mutation.py` (mutants in `tools/mutants.py`); do not edit by hand.",
        "",
        f"- run: {meta['started']} to {meta['finished']} (UTC), commit {meta['commit']}"
        + (f" plus uncommitted edits to {', '.join(meta['uncommitted_files_in_snapshot'])}"
           if meta["uncommitted_files_in_snapshot"] else ""),
        f"- command: `{meta['command']}` (timeout {meta['timeout_s']:.0f} s per mutant, {meta['jobs']} job(s))",
        f"- **{len(outcomes)} mutants: {c['killed']} killed, {c['survived']} survived "
        f"({sum(o.status == 'survived' and bool(o.note) for o in outcomes)} explained as equivalent), "
        f"{c['stale']} stale**"
        + "".join(f", {c[k]} {k}" for k in ("timeout", "error", "no-tests") if c[k]),
        "",
    ]
    surv = [o for o in outcomes if o.status == "survived"]
    lines += ["## Survivors", ""]
    if not surv:
        lines += ["None.", ""]
    for o in surv:
        lines += [f"- `{o.id}` ({o.file}): {o.description}. Tests run: {', '.join(o.tests)}.",
                  f"  {'Equivalent mutant: ' + o.note if o.note else 'NOT EXPLAINED: needs a test.'}", ""]
    stale = [o for o in outcomes if o.status in ("stale", "error", "no-tests", "timeout")]
    if stale:
        lines += ["## Stale, timed out or not run", ""]
        lines += [f"- `{o.id}` ({o.file}): {o.status}: {o.note or ''.join(o.tail.splitlines()[-1:])}" for o in stale]
        lines += [""]
    broken = {t: b for t, b in baseline.items() if b["status"] != "pass"}
    if broken:
        lines += ["## Test entries failing on the clean snapshot (left out of the mutants' runs)", ""]
        lines += [f"- `{t}`: {b['status']} after {b['seconds']} s" for t, b in sorted(broken.items())] + [""]
    lines += ["## All mutants", "", "| id | file | status | s | first failure | description |",
              "|---|---|---|---|---|---|"]
    for o in outcomes:
        first = (o.failed[0] if o.failed else "").replace("|", "\\|")
        lines.append(f"| `{o.id}` | {o.file} | {o.status} | {o.seconds:.0f} | {first} | "
                     f"{o.description.replace('|', '/')} |")
    if baseline:
        total = sum(b["seconds"] for b in baseline.values())
        lines += ["", f"Baseline (clean snapshot, each test entry alone): {len(baseline)} entries, {total:.0f} s.", ""]
        lines += ["| test entry | clean run | s |", "|---|---|---|"]
        lines += [f"| `{t}` | {b['status']} | {b['seconds']:.0f} |" for t, b in sorted(baseline.items())]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
