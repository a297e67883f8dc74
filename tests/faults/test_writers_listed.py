"""Every module that writes files stands in the fault tests' list of writers
(``writers.COVERED``), so that a new way of writing cannot skip the fault tests."""

from __future__ import annotations

import re
from pathlib import Path

from tests.faults.writers import BY_NAME, COVERED

SOURCE = Path(__file__).resolve().parents[2] / "src" / "bumpkit"

# the ways to write a file found in Python code: bumpkit's own, pathlib's, open() for
# writing, libraries' savers, temporary files
WRITES = re.compile(r"atomic_output\(|\.write_text\(|\.write_bytes\(|\bopen\([^)]*[\"'][wax]b?\+?[\"']"
                    r"|savefig\(|\.save\(|mkstemp|os\.fdopen\(|np\.save\(|\.tofile\(")


def _module(path: Path) -> str:
    parts = path.relative_to(SOURCE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def test_every_module_that_writes_files_is_listed():
    writing = {_module(path) for path in SOURCE.rglob("*.py") if WRITES.search(path.read_text(encoding="utf-8"))}
    assert sorted(writing - set(COVERED)) == [], "add these to tests/faults/writers.py COVERED"
    assert sorted(set(COVERED) - writing) == [], "these no longer write files: drop them from COVERED"


def test_the_listed_writers_exist():
    assert {name for names in COVERED.values() for name in names} <= set(BY_NAME)
