"""The disk cache of built-in materials: bit for bit what the generator makes, keyed by the
generators' sources, written atomically, and harmless when it cannot be used."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from bumpkit.assets import BUILTIN
from bumpkit.assets.disk_cache import cached_material, entry_path


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("BUMPKIT_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def small_bricks(**kw):
    return BUILTIN["bricks"](width=64, height=32, **kw)


def test_a_cached_material_is_the_generated_one_bit_for_bit(cache):
    fresh = small_bricks()
    first = cached_material("bricks", small_bricks)
    path = entry_path("bricks", {})
    assert path.is_file() and not list(path.parent.glob(".*"))  # no temporary left
    again = cached_material("bricks", lambda: pytest.fail("read from the cache, not made again"))
    for m in (first, again):
        assert np.array_equal(m.color, fresh.color) and np.array_equal(m.height, fresh.height)
        assert m.color.dtype == np.float32 and not m.color.flags.writeable


def test_options_and_names_key_the_entries(cache):
    assert entry_path("bricks", {"seed": 1}) != entry_path("bricks", {"seed": 2}) != entry_path("bricks", {})
    assert entry_path("planet", {}) != entry_path("bricks", {})


def test_a_corrupt_entry_is_made_again(cache):
    cached_material("bricks", small_bricks)
    path = entry_path("bricks", {})
    path.write_bytes(path.read_bytes()[:100])
    again = cached_material("bricks", small_bricks)
    assert np.array_equal(again.color, small_bricks().color)


def test_an_unwritable_or_disabled_cache_is_skipped(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    monkeypatch.setenv("BUMPKIT_CACHE_DIR", str(blocked / "cache"))
    assert np.array_equal(cached_material("bricks", small_bricks).height, small_bricks().height)
    monkeypatch.setenv("BUMPKIT_CACHE_DIR", "off")
    assert entry_path("bricks", {}) is None
    assert np.array_equal(cached_material("bricks", small_bricks).height, small_bricks().height)


def test_concurrent_processes_share_one_entry(cache):
    code = ("from bumpkit.assets import BUILTIN; from bumpkit.assets.disk_cache import cached_material; "
            "m = cached_material('bricks', lambda: BUILTIN['bricks'](width=64, height=32)); print(m.color.sum())")
    env = {**__import__("os").environ, "BUMPKIT_CACHE_DIR": str(cache)}
    runs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=env) for _ in range(4)]
    sums = {run.communicate(timeout=120)[0].strip() for run in runs}
    assert len(sums) == 1 and all(run.returncode == 0 for run in runs)
    assert len(list((cache / "materials").iterdir())) == 1
