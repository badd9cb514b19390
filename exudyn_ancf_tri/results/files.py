"""Result files: JSON written atomically (a crash never leaves half a file)."""
from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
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


@contextmanager
def atomic_path(path):
    """Yield a temporary file name beside ``path``; on success it replaces ``path``
    (with the usual permissions), on error it is removed: never a half-written file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem + ".", suffix=".tmp" + path.suffix)
    os.close(fd)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_json(path, data: dict, indent: int | None = None) -> Path:
    """Write ``data`` (numpy allowed) to ``path`` atomically.
    Floats keep 12 significant digits; ``indent`` for files meant to be read by eye."""
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        json.dump(_plain(data), f, indent=indent, separators=(", ", ": ") if indent else (",", ":"))
    return Path(path)


def write_text(path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(text)
    return Path(path)


def read_json(path) -> dict:
    with open(path) as f:
        return json.load(f)
