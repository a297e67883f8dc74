"""EGL context creation and the one-line diagnosis when OpenGL is missing.

Every test here is about EGL alone (``BUMPKIT_GL_BACKEND=egl``): with the automatic order a
failed EGL is followed by the native context, which tests/gl/test_backends.py covers.
"""

import os
import subprocess
import sys

import moderngl
import pytest

from bumpkit.errors import GLUnavailableError
from bumpkit.gl import query_info
from bumpkit.gl.backends import BACKEND_VARIABLE
from bumpkit.gl.context import _diagnose, create_headless_context


linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glcontext has EGL on Linux only")


@pytest.fixture(autouse=True)
def egl_alone(monkeypatch):
    """EGL only, in this process and in the commands it runs."""
    monkeypatch.setenv(BACKEND_VARIABLE, "egl")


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


@linux_only
def test_missing_libegl_is_one_line_and_exit_3(tmp_path):
    out = tmp_path / "x.png"
    result = _run_cli("render", "-o", str(out), env_extra={"BUMPKIT_LIBEGL": "libEGL_missing_for_test.so.1"})
    assert result.returncode == 3, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bumpkit: no OpenGL")
    assert "apt install libegl1" in lines[0]
    assert not out.exists()


@linux_only
def test_no_egl_device_is_one_line_and_exit_3():
    result = _run_cli("info", env_extra={"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent/vendor.json"})
    assert result.returncode == 3
    assert result.stderr.count("\n") == 1 and "libgl1-mesa-dri" in result.stderr


class _FakeContext:
    def __init__(self, code, version="3.3 (Core Profile) Mesa 99.0", renderer="fake pipe"):
        self.version_code, self.info, self.released = code, {"GL_VERSION": version, "GL_RENDERER": renderer}, False

    def release(self):
        self.released = True


def test_a_driver_with_only_gl_3_3_is_named_with_its_version(monkeypatch):
    """EGL refuses a 4.1 core context with EGL_BAD_MATCH (0x3009) when the driver has
    none; the version it does offer is asked for and said, the probe context released."""
    made, asked = [], []

    def fake_create(**kwargs):
        asked.append(kwargs["require"])
        if kwargs["require"] > 330:
            raise Exception("eglCreateContext failed (0x3009)")
        made.append(_FakeContext(330))
        return made[-1]

    monkeypatch.setattr(moderngl, "create_standalone_context", fake_create)
    monkeypatch.delenv("MESA_GL_VERSION_OVERRIDE", raising=False)
    with pytest.raises(GLUnavailableError) as err:
        create_headless_context()
    assert asked == [410, 330] and made[0].released
    assert str(err.value) == ("no OpenGL 4.1: bumpkit needs OpenGL 4.1 core; this driver offers 3.3 "
                              "(fake pipe, OpenGL 3.3 (Core Profile) Mesa 99.0); update the driver (Mesa >= 20, "
                              "or a GPU driver with OpenGL >= 4.1 core)")
    assert isinstance(err.value, GLUnavailableError)  # the CLI's status for a missing OpenGL


def test_a_context_older_than_asked_is_refused_the_same_way(monkeypatch):
    old = _FakeContext(400, version="4.0 (Core Profile) Mesa 99.0")
    monkeypatch.setattr(moderngl, "create_standalone_context", lambda **kwargs: old)
    monkeypatch.setenv("MESA_GL_VERSION_OVERRIDE", "4.0")
    with pytest.raises(GLUnavailableError, match=r"needs OpenGL 4.1 core; this driver offers 4.0 \(fake pipe, "
                                                 r".*MESA_GL_VERSION_OVERRIDE=4.0 is set, unset it$"):
        create_headless_context()
    assert old.released


def test_other_context_failures_keep_their_diagnosis(monkeypatch):
    """A probe that fails too means the cause is not the version: the old message."""
    def refuse(**kwargs):
        raise Exception("eglCreateContext failed (0x3003)")

    monkeypatch.setattr(moderngl, "create_standalone_context", refuse)
    with pytest.raises(GLUnavailableError, match=r"^no OpenGL: eglCreateContext failed \(0x3003\); install Mesa"):
        create_headless_context()


@linux_only
def test_mesa_capped_at_3_3_says_what_it_offers(ctx):
    """The real thing: Mesa honours MESA_GL_VERSION_OVERRIDE (llvmpipe here)."""
    if "mesa" not in str(ctx.info.get("GL_VERSION", "")).lower():
        pytest.skip("MESA_GL_VERSION_OVERRIDE is Mesa's; this driver is another")
    result = _run_cli("info", env_extra={"MESA_GL_VERSION_OVERRIDE": "3.3"})
    assert result.returncode == GLUnavailableError.exit_code and result.stderr.count("\n") == 1, result.stderr
    assert "bumpkit needs OpenGL 4.1 core; this driver offers 3.3 (" in result.stderr
    assert "MESA_GL_VERSION_OVERRIDE=3.3 is set" in result.stderr
