"""A reader that stops early (``bumpkit ... | head -3``): no traceback, status 1 as the
Python documentation recommends (``signal``, "Note on SIGPIPE"); argparse's own help
ignores the closed pipe and exits 0."""

from __future__ import annotations

import os

import pytest

from tests.faults.conftest import cli

pytestmark = pytest.mark.skipif(os.name != "posix", reason="pipes closed under a writer: POSIX")

PRINTING = [
    (["render", "--list-techniques"], 1),
    (["render", "--list-presets"], 1),
    (["homework", "init", "--help"], 0),
    (["--help"], 0),
    (["--version"], 0),
]


@pytest.mark.parametrize("arguments, status", PRINTING, ids=[" ".join(a) for a, _ in PRINTING])
def test_a_reader_that_left_before_the_first_line(tmp_path, arguments, status):
    reader, writer = os.pipe()
    os.close(reader)  # gone before anything is written: the first write fails
    try:
        process = cli(arguments, cwd=tmp_path, stdout=writer)
    finally:
        os.close(writer)
    _, err = process.communicate(timeout=60)
    assert err.decode() == ""
    assert process.returncode == status


def test_a_reader_that_takes_three_lines(tmp_path):
    reader, writer = os.pipe()
    process = cli(["render", "--list-techniques"], cwd=tmp_path, stdout=writer)
    os.close(writer)
    with os.fdopen(reader, "rb") as stream:
        lines = [stream.readline() for _ in range(3)]
    _, err = process.communicate(timeout=60)
    assert all(line.endswith(b"\n") for line in lines)
    assert err.decode() == ""
    assert process.returncode in (0, 1)  # 0 when all fitted in the pipe before it closed
