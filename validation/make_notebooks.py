"""Write validation/<study>.ipynb for every study and (with --execute) run them, outputs stored.

    python validation/make_notebooks.py [--execute] [study ...]

Each notebook opens on the committed results (``validation/results/<study>/``: summary.json and
cases/*.json): the paper-against-ours tables of REPORT.md (``report.<study>(summary, None)``) and
the study's figures drawn by its ``plot(summary, cases)``, the same code that makes the PNGs.
A flag cell reruns the study first: ``RERUN = "quick"`` (CI variant, seconds to a minute) or
``"full"`` (up to 30 min); by default ``RERUN = None`` and nothing is computed. The flag can be
injected without editing the notebook through the environment variable
``EXUDYN_ANCF_TRI_NOTEBOOK_RERUN`` (``quick`` / ``full``), and the rerun's results folder through
``EXUDYN_ANCF_TRI_NOTEBOOK_RESULTS`` (tests/test_notebooks.py executes every notebook that way).

``--execute`` runs each written notebook with nbclient (kernel ``python3``, the current
interpreter) with RERUN off, so the committed notebooks read on a code host without running.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from report import STUDIES

RERUN_ENV = "EXUDYN_ANCF_TRI_NOTEBOOK_RERUN"
RESULTS_ENV = "EXUDYN_ANCF_TRI_NOTEBOOK_RESULTS"


def cells(study: str) -> list[tuple[str, str]]:
    """The notebook of ``study`` as [(cell type, source)]; what the committed notebook must hold."""
    doc = __import__(study).__doc__.strip()
    return [
        ("markdown", f"# `{study}`\n\n{doc}\n\nThis notebook opens on the committed results in "
                     f"`validation/results/{study}/` (no computation): the tables of "
                     f"[REPORT.md](REPORT.md) and the figures, drawn here from the JSON by "
                     f"`{study}.plot(summary, cases)`. To recompute, set `RERUN` below."),
        ("code", f"""import os
import sys
from pathlib import Path

# None: show the committed results; "quick": rerun the CI variant first (seconds to a minute);
# "full": rerun the full study (up to 30 min; cases already stored in the results folder are reused).
RERUN = os.environ.get("{RERUN_ENV}") or None
RESULTS = os.environ.get("{RESULTS_ENV}") or None   # results folder of a rerun (default: validation/results/...)

%matplotlib inline
import matplotlib.pyplot as plt
from IPython.display import Markdown, display

HERE = Path.cwd() if (Path.cwd() / "_study.py").exists() else Path.cwd() / "validation"
sys.path.insert(0, str(HERE))
import _study
import report
import {study} as study"""),
        ("markdown", "## Rerun (off unless `RERUN` is set)"),
        ("code", f"""if RERUN not in (None, "quick", "full"):
    raise ValueError(f"RERUN must be None, 'quick' or 'full', not {{RERUN!r}}")
folder = Path(RESULTS) if RESULTS else HERE / "results" / ("{study}" + ("-quick" if RERUN == "quick" else ""))
if RERUN:
    study.main((["--quick", "--jobs", "1"] if RERUN == "quick" else []) + ["--results", str(folder)])
summary, cases = _study.load_results(folder)
print(f"{{'quick' if summary.get('quick') else 'full'}} results of {{summary['study']}}: "
      f"{{len(cases)}} stored cases in {{os.path.relpath(folder, HERE.parent) if not RESULTS else 'RESULTS'}}")"""),
        ("markdown", "## Paper against ours\n\nThe study's section of REPORT.md, rendered from `summary` "
                     "(its prose is written for the full run)."),
        ("code", f"display(Markdown(report.{study}(summary, None)))"),
        ("markdown", "## Figures\n\nDrawn from `summary` and `cases` by the study's own `plot`."),
        ("code", """figures = study.plot(summary, cases)
for name, fig in figures.items():
    display(fig)
    plt.close(fig)"""),
    ]


def notebook(study: str):
    """An nbformat v4 notebook (no outputs) of ``study``."""
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
                   "language_info": {"name": "python"}}
    make = {"markdown": nbformat.v4.new_markdown_cell, "code": nbformat.v4.new_code_cell}
    nb.cells = [make[kind](source) for kind, source in cells(study)]
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"{study.replace('_', '-')[:50]}-{i}"             # stable ids: small diffs
    return nb


def execute(nb, timeout: int = 1800, env: dict | None = None):
    """Run ``nb`` in place with nbclient in validation/ (kernel python3 = this interpreter).
    ``env``: variables set for the kernel (e.g. {RERUN_ENV: "quick"}). Returns ``nb``."""
    from nbclient import NotebookClient
    saved = {k: os.environ.get(k) for k in ("MPLBACKEND", *(env or {}))}
    os.environ.pop("MPLBACKEND", None)           # an Agg backend in the environment would hide the figures
    os.environ.update(env or {})
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                       resources={"metadata": {"path": str(HERE)}}).execute()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return nb


def main(argv=None):
    import nbformat
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("studies", nargs="*", default=STUDIES, help="studies (default: all)")
    ap.add_argument("--execute", action="store_true", help="run each notebook on the committed results and store outputs")
    a = ap.parse_args(argv)
    for study in a.studies:
        nb = notebook(study)
        if a.execute:
            env = {RERUN_ENV: "", RESULTS_ENV: ""}
            execute(nb, env=env)
        path = HERE / f"{study}.ipynb"
        nbformat.write(nb, str(path))
        print("wrote", path, "(executed)" if a.execute else "")


if __name__ == "__main__":
    main()
