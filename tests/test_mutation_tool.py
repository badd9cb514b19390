"""tools/mutation.py keeps working as the code changes: every mutant still applies (its
snippets occur exactly once), names tests that exist, and the private copy it mutates is
complete and leaves the checkout alone. (The mutation run itself is not part of the suite:
``python tools/mutation.py``.)"""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import mutation  # noqa: E402
from mutants import MUTANTS, SANITY, Mutant  # noqa: E402


def test_every_mutant_applies_to_the_current_code():
    """A refactoring that moves a mutated line makes its mutant stale: update tools/mutants.py."""
    stale = {m.id: why for m in [SANITY, *MUTANTS] if (why := mutation.staleness(m, ROOT))}
    assert not stale, stale


def test_mutants_are_many_unique_and_name_existing_tests():
    ids = [m.id for m in MUTANTS]
    assert len(ids) >= 30 and len(set(ids)) == len(ids)
    for m in MUTANTS:
        # the package, or study code that the validation studies import (validation/assumed_candidates.py)
        assert m.file.startswith(("exudyn_ancf_tri/", "validation/")) and m.edits and m.tests, m.id
        assert mutation.existing_tests(m, ROOT), f"{m.id}: none of {m.tests} exists"


def test_copy_is_complete_and_mutants_apply_to_the_copy_only(tmp_path):
    src = tmp_path / "src"
    (src / "pkg" / "__pycache__").mkdir(parents=True)
    (src / ".git").mkdir()
    (src / "pkg" / "a.py").write_text("x = 1 + 2\n")
    (src / "pkg" / "__pycache__" / "a.pyc").write_text("stale")
    (src / ".git" / "HEAD").write_text("ref")
    dst = tmp_path / "dst"
    mutation.snapshot(src, dst)
    assert (dst / "pkg" / "a.py").read_text() == "x = 1 + 2\n"
    assert not (dst / "pkg" / "__pycache__").exists() and not (dst / ".git").exists()
    m = Mutant("t", "pkg/a.py", [("1 + 2", "1 - 2")], "sign", [])
    assert mutation.staleness(m, dst) is None
    mutation.apply(m, dst)
    assert (dst / "pkg" / "a.py").read_text() == "x = 1 - 2\n"
    assert (src / "pkg" / "a.py").read_text() == "x = 1 + 2\n"
    (dst / "extra.txt").write_text("left by a test")
    mutation.refresh(src, dst)                          # back to the snapshot, extras removed
    assert (dst / "pkg" / "a.py").read_text() == "x = 1 + 2\n" and not (dst / "extra.txt").exists()
    twice = Mutant("t2", "pkg/a.py", [("1", "3")], "ambiguous", [])
    (dst / "pkg" / "a.py").write_text("x = 1 + 1\n")
    assert "found 2 times" in mutation.staleness(twice, dst)
    with pytest.raises(RuntimeError, match="not found exactly once"):
        mutation.apply(twice, dst)
