"""numba only where it pays for its start-up; the results are the same either way."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from bumpkit.maps.numba_policy import BREAK_EVEN_PIXELS, worth_numba


def test_the_rule(monkeypatch):
    monkeypatch.delenv("BUMPKIT_NUMBA", raising=False)
    assert worth_numba(10, True) and not worth_numba(BREAK_EVEN_PIXELS * 4, False)
    loaded = "numba" in sys.modules
    assert worth_numba(10) == loaded and worth_numba(BREAK_EVEN_PIXELS)
    monkeypatch.setenv("BUMPKIT_NUMBA", "never")
    assert not worth_numba(BREAK_EVEN_PIXELS * 4)
    monkeypatch.setenv("BUMPKIT_NUMBA", "always")
    assert worth_numba(1)


def test_a_small_bake_does_not_import_numba(tmp_path):
    from PIL import Image

    pytest.importorskip("numba")
    height = tmp_path / "h.png"
    Image.fromarray((np.arange(64 * 64) % 251).astype(np.uint8).reshape(64, 64)).save(height)
    code = ("import sys; from bumpkit.cli import main; "
            f"code = main(['bake', 'normal', {str(height)!r}, '-o', {str(tmp_path / 'n.png')!r}]); "
            "print(code, 'numba' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stdout.split()[-2:] == ["0", "False"], done.stderr
