"""Context backends: EGL first, the native context (GLX here, under Xvfb) when EGL fails,
``BUMPKIT_GL_BACKEND`` to force one, and the one line when none works.

The fakes stand in for moderngl to check the order and the messages of every platform; the
real thing runs GLX under Xvfb (skipped where Xvfb is missing) and must draw the pixels EGL
draws, every preset of the catalogue.
"""

from __future__ import annotations

import os
import subprocess
import sys
import types

import moderngl
import numpy as np
import pytest

from bumpkit.errors import GLUnavailableError
from bumpkit.gl import backends
from bumpkit.gl.backends import BACKEND_VARIABLE, backend_order, install_hint
from bumpkit.gl.context import REQUIRED_GL, open_context
from tests.gl.every_preset import render_elsewhere

# ---------------------------------------------------------------------------------------
# the order and the variable


@pytest.mark.parametrize("value, order", [
    (None, ("egl", "native")), ("", ("egl", "native")), ("auto", ("egl", "native")), (" Auto ", ("egl", "native")),
    ("egl", ("egl",)), ("EGL", ("egl",)), ("native", ("native",)), (" native\n", ("native",)),
])
def test_backend_order(value, order):
    environ = {} if value is None else {BACKEND_VARIABLE: value}
    assert backend_order(environ)[0] == order
    assert backend_order(environ)[1] == (order[0] if len(order) == 1 else None)


@pytest.mark.parametrize("value", ["glx", "wgl", "cgl", "egl,native", "0", "x11"])
def test_a_bad_backend_is_an_environment_error_naming_the_choices(value):
    with pytest.raises(GLUnavailableError) as err:
        backend_order({BACKEND_VARIABLE: value})
    message = str(err.value)
    assert message == f"{BACKEND_VARIABLE}={value!r} is not a context backend; choose egl, native or auto (or unset it)"
    assert "\n" not in message and err.value.exit_code == 3


def _cli(*args, **env_extra):
    env = {k: v for k, v in os.environ.items() if k != BACKEND_VARIABLE}
    env.update(env_extra)
    return subprocess.run([sys.executable, "-m", "bumpkit.cli", *args], capture_output=True, text=True, env=env,
                          timeout=120)


@pytest.mark.parametrize("command", [["info"], ["render", "-o", "{out}"]])
def test_a_bad_backend_ends_the_command_with_one_line_and_status_3(command, tmp_path):
    out = tmp_path / "x.png"
    result = _cli(*[part.format(out=out) for part in command], **{BACKEND_VARIABLE: "glx"})
    assert result.returncode == 3, result.stderr
    assert result.stderr == f"bumpkit: {BACKEND_VARIABLE}='glx' is not a context backend; choose egl, native " \
                            f"or auto (or unset it)\n"
    assert not out.exists()


# ---------------------------------------------------------------------------------------
# the order as moderngl sees it (a fake moderngl: which backend was asked for, and when)


class _FakeContext:
    def __init__(self, code=450, renderer="fake pipe"):
        self.version_code = code
        self.info = {"GL_VERSION": f"{code // 100}.{code % 100 // 10} (Core Profile) Fake", "GL_RENDERER": renderer}
        self.released = False

    def release(self):
        self.released = True


class _FakeModernGL:
    """``create_standalone_context`` that records each backend asked for (EGL or the
    native one, moderngl's default) and answers with ``outcomes[backend]``: a context, or
    an exception raised."""

    def __init__(self, **outcomes):
        self.outcomes, self.asked = outcomes, []

    def create_standalone_context(self, **kwargs):
        backend = kwargs.get("backend", "native")
        self.asked.append((backend, kwargs["require"]))
        outcome = self.outcomes[backend]
        if isinstance(outcome, BaseException):
            raise outcome
        return outcome(kwargs["require"]) if callable(outcome) else outcome


@pytest.fixture
def fake(monkeypatch):
    def install(**outcomes):
        fake = _FakeModernGL(**outcomes)
        monkeypatch.setattr(moderngl, "create_standalone_context", fake.create_standalone_context)
        return fake

    monkeypatch.delenv(BACKEND_VARIABLE, raising=False)
    monkeypatch.delenv("MESA_GL_VERSION_OVERRIDE", raising=False)
    monkeypatch.setenv("DISPLAY", ":fake")
    _on(monkeypatch, "linux")  # the tests that mean another platform say so
    return install


def _on(monkeypatch, platform: str):
    """Run the backends module as if on ``platform`` (sys.platform's value there)."""
    monkeypatch.setattr(backends, "sys", types.SimpleNamespace(platform=platform))


linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="EGL and GLX are Linux's backends")


def test_egl_working_means_the_native_context_is_never_asked_for(fake):
    """EGL first, and nothing else: making the context costs what it did before."""
    egl = _FakeContext()
    models = fake(egl=egl, native=AssertionError("the native backend was asked for"))
    ctx, report = open_context()
    assert ctx is egl and models.asked == [("egl", REQUIRED_GL)]
    assert report.rows() == [("context", "EGL (headless), first choice"),
                             ("GLX", "not tried: EGL worked; BUMPKIT_GL_BACKEND=native uses it")]


def test_egl_failing_falls_back_to_the_native_context_and_says_why(fake):
    native = _FakeContext()
    models = fake(egl=Exception("requested device index 0, but found 0 devices"), native=native)
    ctx, report = open_context()
    assert ctx is native and models.asked == [("egl", REQUIRED_GL), ("native", REQUIRED_GL)]
    assert report.used.label == "GLX"
    assert report.rows() == [("context", "GLX (native), EGL failed"),
                             ("EGL", "failed: EGL found no device (no EGL vendor or driver)")]


def test_forcing_native_skips_egl(fake, monkeypatch):
    native = _FakeContext()
    models = fake(egl=AssertionError("EGL was asked for"), native=native)
    monkeypatch.setenv(BACKEND_VARIABLE, "native")
    ctx, report = open_context()
    assert ctx is native and models.asked == [("native", REQUIRED_GL)]
    assert report.rows() == [("context", "GLX (native), forced by BUMPKIT_GL_BACKEND=native"),
                             ("EGL", "not tried: BUMPKIT_GL_BACKEND=native")]


def test_forcing_egl_skips_the_native_context_even_when_egl_fails(fake, monkeypatch):
    models = fake(egl=Exception("libEGL.so.1 not loaded"), native=AssertionError("the native backend was asked for"))
    monkeypatch.setenv(BACKEND_VARIABLE, "egl")
    with pytest.raises(GLUnavailableError) as err:
        open_context()
    assert models.asked == [("egl", REQUIRED_GL)]
    assert str(err.value).startswith("no OpenGL: libEGL.so.1 could not be loaded; install Mesa's EGL")


def test_glx_without_display_is_not_guessed(fake, monkeypatch):
    """glcontext would try ":0" with DISPLAY unset; bumpkit says there is no display."""
    models = fake(egl=Exception("libEGL.so.1 not loaded"), native=AssertionError("GLX was asked for"))
    monkeypatch.delenv("DISPLAY")
    with pytest.raises(GLUnavailableError, match=r"GLX failed \(no X display: DISPLAY is unset\)"):
        open_context()
    assert models.asked == [("egl", REQUIRED_GL)]


@pytest.mark.parametrize("platform, label, egl_error, native_error, expected", [
    ("linux", "GLX", Exception("libEGL.so.1 not loaded"),
     Exception("(standalone) XOpenDisplay: cannot open display"),
     "no OpenGL: EGL failed (libEGL.so.1 could not be loaded), GLX failed (cannot open the X display ':fake'); "
     "install Mesa's EGL and drivers (Debian/Ubuntu: sudo apt install libegl1 libgl1-mesa-dri) or a GPU driver "
     "with EGL; or, on a desktop, run inside its X session for GLX (Debian/Ubuntu: sudo apt install libgl1 "
     "libglx-mesa0), or under xvfb-run"),
    ("win32", "WGL", ModuleNotFoundError("No module named 'glcontext.egl'"),
     Exception("wglCreateContextAttribsARB not found"),
     "no OpenGL: EGL failed (glcontext has no EGL backend on this platform (it builds EGL on Linux only)), "
     "WGL failed (the driver offers OpenGL 1.1 only (Windows' own GDI renderer: no GPU driver installed)); "
     "install the graphics driver of the GPU's maker (Intel, AMD or NVIDIA: OpenGL 4.1 or newer); Windows' own "
     "driver offers OpenGL 1.1 only (virtual machines, Remote Desktop): there set GLCONTEXT_WIN_LIBGL to the "
     "opengl32.dll of Mesa's llvmpipe (mesa-dist-win, or MSYS2's mingw-w64-x86_64-mesa)"),
    ("darwin", "CGL", ModuleNotFoundError("No module named 'glcontext.egl'"),
     Exception("cannot choose pixel format"),
     "no OpenGL: EGL failed (glcontext has no EGL backend on this platform (it builds EGL on Linux only)), "
     "CGL failed (cannot choose pixel format); CGL (macOS's own OpenGL, 4.1 core) is part of the system: this "
     "process was given none (some virtual machines have no OpenGL); run on a Mac with a GPU"),
])
def test_neither_backend_says_what_to_install_on_each_platform(fake, monkeypatch, platform, label, egl_error,
                                                               native_error, expected):
    _on(monkeypatch, platform)
    fake(egl=egl_error, native=native_error)
    with pytest.raises(GLUnavailableError) as err:
        open_context()
    assert str(err.value) == expected
    assert backends.backend_label("native") == label


def test_native_context_on_macos_and_windows_is_used_after_egl_is_missing(fake, monkeypatch):
    """Where glcontext has no EGL (its wheels for Windows and macOS), the native context is
    the one made, and ``bumpkit info`` names it."""
    for platform, label in (("win32", "WGL"), ("darwin", "CGL")):
        _on(monkeypatch, platform)
        native = _FakeContext(410)
        fake(egl=ModuleNotFoundError("No module named 'glcontext.egl'"), native=native)
        ctx, report = open_context()
        assert ctx is native
        assert report.rows() == [("context", f"{label} (native), EGL failed"),
                                 ("EGL", "failed: glcontext has no EGL backend on this platform (it builds EGL "
                                         "on Linux only)")]


def test_an_old_driver_on_both_backends_is_named_with_its_versions(fake):
    """Both refuse a 4.1 core context (EGL with EGL_BAD_MATCH, GLX with no context); each
    offers 3.3 when asked, and the probes are released."""
    probes = []

    def old_only(message):
        def create(require):
            if require > 330:
                raise Exception(message)
            probes.append(_FakeContext(330))
            return probes[-1]
        return create

    models = fake(egl=old_only("eglCreateContext failed (0x3009)"), native=old_only("(standalone) cannot create context"))
    with pytest.raises(GLUnavailableError) as err:
        open_context()
    assert models.asked == [("egl", 410), ("egl", 330), ("native", 410), ("native", 330)]
    assert all(p.released for p in probes) and len(probes) == 2
    assert str(err.value) == (
        "no OpenGL 4.1: bumpkit needs OpenGL 4.1 core; EGL offers 3.3 (fake pipe, OpenGL 3.3 (Core Profile) Fake), "
        "GLX offers 3.3 (fake pipe, OpenGL 3.3 (Core Profile) Fake); update the driver (Mesa >= 20, or a GPU "
        "driver with OpenGL >= 4.1 core)")


def test_a_too_old_egl_context_falls_back_to_a_new_enough_native_one(fake):
    old, native = _FakeContext(330), _FakeContext(410)
    fake(egl=old, native=native)
    ctx, report = open_context()
    assert ctx is native and old.released
    assert report.rows()[1] == ("EGL", "failed: offers 3.3 (fake pipe, OpenGL 3.3 (Core Profile) Fake)")


@pytest.mark.parametrize("tried, platform, names", [
    (("egl",), "linux", ["libegl1 libgl1-mesa-dri"]),
    (("egl", "native"), "linux", ["libegl1 libgl1-mesa-dri", "libglx-mesa0", "xvfb-run"]),
    (("native",), "linux", ["libglx-mesa0"]),
    (("egl", "native"), "win32", ["graphics driver", "GLCONTEXT_WIN_LIBGL"]),
    (("native",), "darwin", ["CGL"]),
])
def test_install_hint_names_what_provides_each_backend_tried(tried, platform, names):
    hint = install_hint(tried, platform)
    assert all(name in hint for name in names), hint
    assert ("apt install libegl1" in hint) == ("egl" in tried and platform == "linux")


@linux_only
def test_neither_backend_for_real_is_one_line_and_exit_3(tmp_path):
    """EGL's library and GLX's X11 library both missing (glcontext's own variable for
    libX11; its libGL variable would reach EGL too)."""
    out = tmp_path / "x.png"
    result = _cli("render", "-o", str(out), BUMPKIT_LIBEGL="libEGL_missing_for_test.so.1",
                  GLCONTEXT_LINUX_LIBX11="libX11_missing_for_test.so.6", DISPLAY=":0")
    assert result.returncode == 3, result.stderr
    assert result.stderr == (
        "bumpkit: no OpenGL: EGL failed (libEGL_missing_for_test.so.1 could not be loaded), GLX failed "
        f"(libX11_missing_for_test.so.6 could not be loaded); {install_hint(('egl', 'native'), 'linux')}\n")
    assert not out.exists()


# ---------------------------------------------------------------------------------------
# GLX for real, under Xvfb

@linux_only
def test_glx_draws_every_preset_as_egl_does(xvfb_display, every_preset_here, tmp_path):
    """The forced native backend (GLX with Mesa's llvmpipe under Xvfb) against the session's
    EGL context: the same driver, so bit-exact."""
    glx = render_elsewhere(tmp_path / "glx.npz", DISPLAY=xvfb_display, **{BACKEND_VARIABLE: "native"})
    assert str(glx["backend"]) == "GLX"
    for name, egl in every_preset_here.items():
        assert glx[name].dtype == egl.dtype == np.uint8
        differ = int((glx[name] != egl).sum())
        assert differ == 0, f"{name}: {differ} samples differ between GLX and EGL"


@linux_only
def test_info_names_glx_when_forced(xvfb_display):
    result = _cli("info", DISPLAY=xvfb_display, **{BACKEND_VARIABLE: "native"})
    assert result.returncode == 0, result.stderr
    rows = [line.split(None, 1) for line in result.stdout.splitlines()]
    assert ["context", "GLX (native), forced by BUMPKIT_GL_BACKEND=native"] in rows
    assert ["EGL", "not tried: BUMPKIT_GL_BACKEND=native"] in rows


@linux_only
def test_info_falls_back_to_glx_when_egl_fails_and_says_why(xvfb_display):
    """No EGL vendor (glvnd finds none): EGL fails, GLX answers on the X display."""
    result = _cli("info", DISPLAY=xvfb_display, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent/vendor.json")
    assert result.returncode == 0, result.stderr
    rows = [line.split(None, 1) for line in result.stdout.splitlines()]
    assert ["context", "GLX (native), EGL failed"] in rows
    assert ["EGL", "failed: EGL found no device (no EGL vendor or driver)"] in rows
    assert any(row[0] == "renderer" for row in rows)


@linux_only
def test_info_says_egl_was_used_and_glx_not_tried(xvfb_display):
    """With a display there, EGL still comes first: GLX is not even probed."""
    result = _cli("info", DISPLAY=xvfb_display)
    assert result.returncode == 0, result.stderr
    rows = [line.split(None, 1) for line in result.stdout.splitlines()]
    assert ["context", "EGL (headless), first choice"] in rows
    assert ["GLX", "not tried: EGL worked; BUMPKIT_GL_BACKEND=native uses it"] in rows
