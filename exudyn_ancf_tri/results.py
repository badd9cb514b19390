"""Result files: JSON written atomically (a crash never leaves half a file)."""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np


def _plain(x):
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(f"{x:.12g}") if np.isfinite(x) else None      # 12 digits: ample for results
    if isinstance(x, np.integer):
        return int(x)
    return x


def write_json(path, data: dict, indent: int | None = None) -> Path:
    """Write ``data`` (numpy allowed) to ``path`` via a temporary file and rename.
    Floats keep 12 significant digits; ``indent`` for files meant to be read by eye."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(_plain(data), f, indent=indent, separators=(", ", ": ") if indent else (",", ":"))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def read_json(path) -> dict:
    with open(path) as f:
        return json.load(f)
