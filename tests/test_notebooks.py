"""The validation notebooks (validation/<study>.ipynb): committed executed on the committed results
and current with validation/make_notebooks.py; each also runs end to end with its quick study
(RERUN = "quick", injected through EXUDYN_ANCF_TRI_NOTEBOOK_RERUN), executed by nbclient on the
``python3`` kernel, which jupyter_client starts with this interpreter (the venv's python).

All 13 quick reruns took 3 min 14 s wall (65 s CPU) on the shared 2-core machine (8 to 30 s each:
kernel start, imports, the study, the figures), and tests/test_validation.py already runs every
quick study in the fast suite; so the fast suite reruns the three cheapest notebooks here
(patch_test, obstacle_course, shell_geometry, about 10 s each) and the other ten are marked slow.
Executing all 13 on the committed results (RERUN off, make_notebooks.py --execute) took 78 s."""
import json
import sys
from pathlib import Path

import nbformat
import pytest

VALIDATION = Path(__file__).resolve().parents[1] / "validation"
sys.path.insert(0, str(VALIDATION))

import make_notebooks  # noqa: E402
from report import STUDIES  # noqa: E402


def outputs(cell, kind):
    """The outputs of ``cell`` carrying MIME type ``kind`` (e.g. "image/png")."""
    return [o for o in cell.get("outputs", []) if kind in o.get("data", {})]


def check_executed(nb, n_figures, name):
    """No errors; the results line, the paper-vs-ours table and n_figures PNGs are in the outputs."""
    code = [c for c in nb.cells if c.cell_type == "code"]
    errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, f"{name}: {errors[0].get('ename')}: {errors[0].get('evalue')}"
    setup, load, table, figures = code
    stdout = "".join(o["text"] for o in load.outputs if o.get("name") == "stdout")
    lines = [line for line in stdout.splitlines() if " results of " in line]
    assert lines, f"{name}: no results line"
    assert "|---|" in "".join(o["data"]["text/markdown"] for o in outputs(table, "text/markdown")), \
        f"{name}: no paper-vs-ours table in the outputs"
    assert len(outputs(figures, "image/png")) == n_figures, f"{name}: figures drawn != the study's figures"
    return lines[-1]


@pytest.mark.parametrize("study", STUDIES)
def test_committed_notebook_is_current_and_executed(study):
    """What a code host shows: the generator's cells, executed on the committed full results."""
    path = VALIDATION / f"{study}.ipynb"
    nb = nbformat.read(str(path), as_version=4)
    nbformat.validate(nb)
    assert [(c.cell_type, c.source) for c in nb.cells] == make_notebooks.cells(study), \
        f"{path.name} differs from what validation/make_notebooks.py writes: run it with --execute"
    summary = json.loads((VALIDATION / "results" / study / "summary.json").read_text())
    line = check_executed(nb, len(summary["figures"]), path.name)
    assert line.startswith("full results"), f"{path.name}: executed on {line!r}, not on the committed full results"


CHEAP = ("patch_test", "obstacle_course", "shell_geometry")


@pytest.mark.parametrize("study", [pytest.param(s, marks=() if s in CHEAP else pytest.mark.slow) for s in STUDIES])
def test_notebook_runs_its_quick_study(study, tmp_path):
    """RERUN = "quick": the study runs into a fresh folder and the notebook shows those results."""
    nb = make_notebooks.notebook(study)
    make_notebooks.execute(nb, timeout=600, env={make_notebooks.RERUN_ENV: "quick",
                                                 make_notebooks.RESULTS_ENV: str(tmp_path)})
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["quick"] is True and summary["study"] == study
    assert check_executed(nb, len(summary["figures"]), study).startswith("quick results")
    assert all((tmp_path / name).exists() for name in summary["figures"].values())
