"""Write validation/<study>.ipynb: each runs its study script and shows the figures.

    python validation/make_notebooks.py

The notebooks run the full study; with the environment variable VALIDATION_QUICK=1
they run the --quick variant (the tests do that, executing the cells headless).
"""
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from report import STUDIES


def notebook(study: str) -> dict:
    doc = __import__(study).__doc__.strip()
    cells = [
        ("markdown", f"# `{study}`\n\n" + doc),
        ("code", f"""import os, sys
from pathlib import Path

QUICK = os.environ.get("VALIDATION_QUICK", "0") == "1"   # True: the CI variant (minutes)
HERE = Path.cwd() if (Path.cwd() / "_study.py").exists() else Path.cwd() / "validation"
sys.path.insert(0, str(HERE))
import {study} as study

argv = (["--quick"] if QUICK else []) + (["--results", os.environ["VALIDATION_RESULTS"]]
                                         if os.environ.get("VALIDATION_RESULTS") else [])
summary = study.main(argv)"""),
        ("code", f"""import matplotlib.image as mpimg
import matplotlib.pyplot as plt

folder = Path(os.environ.get("VALIDATION_RESULTS") or HERE / "results" / ("{study}" + ("-quick" if QUICK else "")))
for name in summary["figures"].values():
    plt.figure(figsize=(13, 6))
    plt.imshow(mpimg.imread(folder / name))
    plt.axis("off")
    plt.show()"""),
    ]
    return {"cells": [{"cell_type": t, "metadata": {}, "source": src.splitlines(keepends=True),
                       **({"outputs": [], "execution_count": None} if t == "code" else {})} for t, src in cells],
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
                         "language_info": {"name": "python"}},
            "nbformat": 4, "nbformat_minor": 5}


def main():
    for study in STUDIES:
        path = HERE / f"{study}.ipynb"
        path.write_text(json.dumps(notebook(study), indent=1) + "\n")
        print("wrote", path)


if __name__ == "__main__":
    main()
