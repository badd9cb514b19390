"""Progress of a long run (issue 22.9): solve_dynamic prints a line of simulated time every few
seconds of wall time (a short run prints nothing), off with progress=False; the validation
studies print one line per case with its time."""
import os
import sys
from pathlib import Path

import exudyn as exu
import numpy as np
import pytest

from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, clamped_coordinates, default_settings, nodes_where,
                             plate, solve_dynamic)
from exudyn_ancf_tri.multibody.progress import PROGRESS_ENV, ProgressLine, progress_interval


def _cantilever():
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 1.0, 0.2, 0.01, nm=2, ny=1)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e11, 0.0, 7860.0), gravity=[0, 0, -9.81])
    body.fix_coordinates(clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9)))
    mbs.Assemble()
    return mbs


def test_solve_dynamic_prints_progress_lines_unless_told_not_to(capsys):
    mbs = _cantilever()
    steps = []
    own = lambda mbs_, t: steps.append(t) or True                     # noqa: E731 the model's own pre-step
    mbs.SetPreStepUserFunction(own)
    settings = default_settings(0.02, 1e-3, solution_file=False)
    assert solve_dynamic(mbs, settings, progress=1e-9)                 # a line every step
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 21 and lines[0].startswith("solve_dynamic: t = 0.001 s of 0.02 s (5 %), ")
    assert "s to go" in lines[0] and lines[-1].startswith("solve_dynamic: t = 0.02 s of 0.02 s done in ")
    assert len(steps) == 20                                            # the model's own still ran, every step
    assert mbs.GetPreStepUserFunction()["function"] is own             # and is back in place
    assert solve_dynamic(mbs, settings, progress=False)
    assert solve_dynamic(mbs, settings)                                # default: a line every 5 s; this is shorter
    assert capsys.readouterr().out == "" and len(steps) == 60
    mbs.SetPreStepUserFunction(0)
    assert solve_dynamic(mbs, settings, progress=1e-9)
    assert len(capsys.readouterr().out.splitlines()) == 21 and mbs.GetPreStepUserFunction() == 0


def test_progress_line_estimates_the_time_to_go(capsys, monkeypatch):
    clock = iter([0.0, 2.0, 3.0, 10.0, 11.0]).__next__
    line = ProgressLine(0.0, 2.0, interval=5.0, clock=clock)            # started at wall 0
    line(0.1)                                                          # wall 2: too early
    line(0.2)                                                          # wall 3: too early
    line(1.0)                                                          # wall 10: half done in 10 s
    line.finish()                                                      # wall 11
    assert capsys.readouterr().out.splitlines() == [
        "solve_dynamic: t = 1 s of 2 s (50 %), 10 s wall, about 10 s to go",
        "solve_dynamic: t = 1 s of 2 s done in 11 s wall"]
    assert progress_interval(True) == 5.0 and progress_interval(False) == 0.0 and progress_interval(2) == 2.0
    monkeypatch.setenv(PROGRESS_ENV, "0")
    assert progress_interval(True) == 0.0 and progress_interval(3.0) == 3.0
    with pytest.raises(ValueError, match="progress must be"):
        progress_interval(-1)


def test_studies_print_one_line_per_case_with_its_time(tmp_path, capsys, monkeypatch):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
    import _study
    monkeypatch.setenv(PROGRESS_ENV, "5")                              # undone after the test
    seconds, result = _study.timed_case(dict, {"a": 1})
    assert result == {"a": 1} and seconds >= 0
    assert os.environ[PROGRESS_ENV] == "0"                             # the worker's solves: no lines of their own
    args = _study.parser("demo", "").parse_args(["--results", str(tmp_path), "--jobs", "1"])
    res = _study.run_cases(args, {"one": {"x": 1}, "two": {"x": 2}}, dict, _study.CaseStore(tmp_path))
    assert res == {"one": {"x": 1}, "two": {"x": 2}}
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "demo: 2 of 2 cases to compute (0 stored)"
    assert sorted(line.split(":")[0].strip() for line in err[1:]) == ["one", "two"]
    assert all(" s  (" in line and "cases," in line and "s left)" in line for line in err[1:])
