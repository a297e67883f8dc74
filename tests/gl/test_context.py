"""Headless context creation and the one-line diagnosis when OpenGL is missing."""

import os
import subprocess
import sys

from bumpkit.gl import query_info
from bumpkit.gl.context import _diagnose


def test_context_is_410_core_or_newer(ctx):
    info = query_info(ctx)
    assert info.version_code >= 410
    assert info.max_texture_size >= 4096
    assert info.tessellation  # core since 4.0
    assert info.renderer != "?"


def test_diagnosis_names_the_package():
    msg = _diagnose(Exception("libEGL.so.1 not loaded"))
    assert "libEGL.so.1" in msg and "libegl1" in msg
    msg = _diagnose(Exception("requested device index 0, but found 0 devices"))
    assert "libgl1-mesa-dri" in msg


def _run_cli(*args, env_extra=None):
    env = dict(os.environ, **(env_extra or {}))
    return subprocess.run([sys.executable, "-m", "bumpkit.cli", *args], capture_output=True, text=True, env=env, timeout=120)


def test_missing_libegl_is_one_line_and_exit_3(tmp_path):
    out = tmp_path / "x.png"
    result = _run_cli("render", "-o", str(out), env_extra={"BUMPKIT_LIBEGL": "libEGL_missing_for_test.so.1"})
    assert result.returncode == 3, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bumpkit: no OpenGL")
    assert "apt install libegl1" in lines[0]
    assert not out.exists()


def test_no_egl_device_is_one_line_and_exit_3():
    result = _run_cli("info", env_extra={"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent/vendor.json"})
    assert result.returncode == 3
    assert result.stderr.count("\n") == 1 and "libgl1-mesa-dri" in result.stderr
