"""Which OpenGL context backends bumpkit tries, in which order, and what each failure means.

The order is EGL first (headless Linux: Mesa or NVIDIA's EGL, no display needed), then the
platform's native context: WGL on Windows, CGL on macOS (OpenGL 4.1 core at most), GLX on
a Linux desktop (needs an X display: ``DISPLAY``, Xvfb, or XWayland). The native context
is only tried when EGL fails, so where EGL works it costs nothing.
``BUMPKIT_GL_BACKEND=egl`` or ``=native`` tries that one alone; unset, empty or ``auto``
is the automatic order. This module imports neither moderngl nor glcontext.
"""

from __future__ import annotations

import os
import sys

from bumpkit.errors import GLUnavailableError
from bumpkit.i18n import N_, Text

BACKEND_VARIABLE = "BUMPKIT_GL_BACKEND"
EGL = "egl"
NATIVE = "native"
AUTOMATIC = (EGL, NATIVE)
"""The automatic order."""

CHOICES = (EGL, NATIVE, "auto")


def backend_order(environ=None) -> tuple[tuple[str, ...], str | None]:
    """(backends to try in order, the forcing ``BUMPKIT_GL_BACKEND`` value or None).

    Raises :class:`GLUnavailableError` (exit status 3: the environment is set up wrongly)
    for a value that is none of :data:`CHOICES`, with the one line naming them.
    """
    environ = os.environ if environ is None else environ
    raw = environ.get(BACKEND_VARIABLE, "")
    value = raw.strip().lower()
    if value in ("", "auto"):
        return AUTOMATIC, None
    if value in CHOICES:
        return (value,), value
    raise GLUnavailableError(Text(N_("{backend_variable}={raw} is not a context backend; choose {names} or "
                                       "{choices} (or unset it)"), backend_variable=BACKEND_VARIABLE, raw=repr(raw), names=', '.join(CHOICES[:-1]), choices=CHOICES[-1]))


def platform_key(platform: str | None = None) -> str:
    """``"windows"``, ``"macos"`` or ``"linux"`` (any other POSIX system counts as Linux:
    glcontext builds its X11 backend there)."""
    platform = sys.platform if platform is None else platform
    if platform.startswith(("win32", "cygwin", "msys")):
        return "windows"
    if platform == "darwin":
        return "macos"
    return "linux"


NATIVE_NAMES = {"windows": "WGL", "macos": "CGL", "linux": "GLX"}


def backend_label(backend: str, platform: str | None = None) -> str:
    """``"EGL"``, or the native context's name on this platform (WGL, CGL, GLX)."""
    return "EGL" if backend == EGL else NATIVE_NAMES[platform_key(platform)]


def backend_kind(backend: str) -> str:
    """What a context of the backend is: EGL needs no display; GLX opens a hidden 1x1
    window on the X display; WGL a hidden window; CGL nothing visible."""
    return "headless" if backend == EGL else "native"


EGL_HINT = Text(N_("install Mesa's EGL and drivers (Debian/Ubuntu: sudo apt install libegl1 libgl1-mesa-dri) "
                   "or a GPU driver with EGL"))

NATIVE_HINTS = {
    "linux": Text(N_("on a desktop, run inside its X session for GLX (Debian/Ubuntu: sudo apt install libgl1 "
                     "libglx-mesa0), or under xvfb-run")),
    "windows": Text(N_("install the graphics driver of the GPU's maker (Intel, AMD or NVIDIA: OpenGL 4.1 or "
                         "newer); Windows' own driver offers OpenGL 1.1 only (virtual machines, Remote Desktop): "
                         "there set GLCONTEXT_WIN_LIBGL to the opengl32.dll of Mesa's llvmpipe (mesa-dist-win, "
                         "or MSYS2's mingw-w64-x86_64-mesa)")),
    "macos": Text(N_("CGL (macOS's own OpenGL, 4.1 core) is part of the system: this process was given none "
                     "(some virtual machines have no OpenGL); run on a Mac with a GPU")),
}


def install_hint(tried: tuple[str, ...], platform: str | None = None) -> str:
    """What to install when every backend in ``tried`` failed, for this platform.

    EGL's hint is Linux's (glcontext builds EGL only there); the native context's names
    what provides it on the platform.
    """
    key = platform_key(platform)
    egl = EGL in tried and key == "linux"
    if NATIVE not in tried:
        return EGL_HINT
    native = NATIVE_HINTS[key]
    return Text(N_("{egl_hint}; or, {native}"), egl_hint=EGL_HINT, native=native) if egl else native


def egl_reason(text: str, *, missing_module: bool = False) -> str:
    """Short cause of an EGL failure from glcontext's message (``text`` on one line)."""
    if missing_module:
        return Text(N_("glcontext has no EGL backend on this platform (it builds EGL on Linux only)"))
    if "not loaded" in text:
        library = text.split(" not loaded")[0].split()[-1]
        return Text(N_("{library} could not be loaded"), library=library)
    if "found 0 devices" in text or "eglQueryDevices" in text:
        return Text(N_("EGL found no device (no EGL vendor or driver)"))
    if "eglInitialize" in text or "eglGetPlatformDisplay" in text:
        return Text(N_("EGL could not initialise a display ({text})"), text=text)
    return text


def native_reason(text: str, platform: str | None = None, environ=None) -> str:
    """Short cause of a native (GLX, WGL, CGL) failure from glcontext's message."""
    environ = os.environ if environ is None else environ
    key = platform_key(platform)
    if "cannot open display" in text:
        return Text(N_("cannot open the X display {display}"), display=repr(environ.get('DISPLAY', '')))
    if "not found in /lib" in text or "not loaded" in text:
        library = text.split(" not ")[0].split()[-1]
        return Text(N_("{library} could not be loaded"), library=library)
    if "glXCreateContextAttribsARB not found" in text:
        return Text(N_("the GLX driver cannot create core-profile contexts"))
    if key == "windows" and "wglCreateContextAttribsARB not found" in text:
        return Text(N_("the driver offers OpenGL 1.1 only (Windows' own GDI renderer: no GPU driver installed)"))
    return text


VERSION_REFUSALS = {
    EGL: ("eglCreateContext",),
    # GLX: glXCreateContextAttribsARB returned no context; WGL: the same call's WGL twin
    NATIVE: ("cannot create context", "wglCreateContextAttribsARB failed"),
}
"""glcontext's messages when the driver refused to create a context of the version asked
for: then a 3.3 context is probed to say which version the driver does offer."""


def refused_version(backend: str, text: str) -> bool:
    return any(marker in text for marker in VERSION_REFUSALS[backend])
