"""numba's cache folder failing (a full disk, the file size limit) costs a compile, never
the run: at most one note, no traceback, the same results."""

from __future__ import annotations

import errno
import os

import numpy as np
import pytest

from tests.faults.conftest import cli
from tests.faults.hooks import bumpkit_faults as faults

numba = pytest.importorskip("numba")

from bumpkit import numba_cache  # noqa: E402

NOTE = "note: numba's cache in {} cannot be written ({}); compiling without it, so each run compiles again"


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(numba_cache, "_saving", [True])
    return tmp_path


def _kernels():
    @numba_cache.njit_cached()
    def twice(x):
        return 2 * x

    @numba_cache.njit_cached()
    def plus_one(x):
        return x + 1

    return twice, plus_one


@pytest.mark.parametrize("code", [errno.EFBIG, errno.ENOSPC])
def test_a_cache_that_cannot_be_written_is_a_note_once(cache_dir, capsys, code):
    twice, plus_one = _kernels()
    with faults.full_disk(0, code=code, folder=cache_dir):
        assert twice(21) == 42
        assert plus_one(41) == 42
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1
    folder = lines[0].split(" in ", 1)[1].split(" cannot")[0]
    assert lines[0] == NOTE.format(folder, os.strerror(code).lower())
    assert folder.startswith(str(cache_dir))
    assert [p.name for p in cache_dir.rglob("*") if ".tmp." in p.name] == []  # numba's own temporaries


def test_a_cache_that_works_is_used(cache_dir, capsys):
    twice, _ = _kernels()
    assert twice(21) == 42
    assert any(p.suffix == ".nbc" for p in cache_dir.rglob("*"))
    assert capsys.readouterr().err == ""


def test_no_cache_folder_at_all_is_a_note_too(cache_dir, capsys, monkeypatch):
    def refuse(self):
        raise RuntimeError("cannot cache function 'twice': no locator available for file 'x.py'")

    monkeypatch.setattr(numba.core.dispatcher.Dispatcher, "enable_caching", refuse)
    twice, plus_one = _kernels()
    assert (twice(21), plus_one(41)) == (42, 42)
    assert capsys.readouterr().err.splitlines() == [
        "note: numba's cache cannot be written (cannot cache function 'twice': no locator available for file "
        "'x.py'); compiling without it, so each run compiles again"]


def test_bake_on_a_first_run_with_a_cache_that_cannot_be_written(tmp_path):
    # the case: a fresh cache folder (a first run) on a file system that refuses
    from bumpkit.cli import main
    from bumpkit.io import write_png

    cache = tmp_path / "numba-cache"
    cache.mkdir()
    height = tmp_path / "h.png"
    write_png(height, np.random.default_rng(2).integers(0, 255, size=(48, 48), endpoint=True).astype(np.uint8))
    assert main(["bake", "normal", str(height), "-o", str(tmp_path / "reference.png")]) == 0
    process = cli(["bake", "normal", height, "-o", tmp_path / "n.png"], cwd=tmp_path,
                  faults={"BUMPKIT_FAULT_FREE": "0", "BUMPKIT_FAULT_ERRNO": "EFBIG", "BUMPKIT_FAULT_FOLDER": str(cache),
                          "NUMBA_CACHE_DIR": str(cache), "BUMPKIT_NUMBA": "always"})
    out, err = process.communicate(timeout=300)
    assert process.returncode == 0, err.decode()
    lines = err.decode().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"note: numba's cache in {cache}") and "(file too large)" in lines[0]
    assert (tmp_path / "n.png").read_bytes() == (tmp_path / "reference.png").read_bytes()
