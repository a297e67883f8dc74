"""Headless OpenGL contexts through EGL, and the one-line diagnosis when there is none.

moderngl's default standalone backend is X11 (GLX), which fails on a machine without a
display, so bumpkit always asks glcontext for EGL. That works on Mesa (llvmpipe, the
software rasteriser, or a GPU's Mesa driver) and on NVIDIA's proprietary EGL.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from bumpkit.errors import GLUnavailableError

REQUIRED_GL = 410
"""OpenGL 4.1 core: the version the lecture's ggsample09 program targets."""

INSTALL_HINT = "install Mesa's EGL and drivers (Debian/Ubuntu: sudo apt install libegl1 libgl1-mesa-dri) or a GPU driver with EGL"


def _diagnose(exc: BaseException) -> str:
    """Turn glcontext's loader errors into what the user must install."""
    text = " ".join(str(exc).split())
    if "not loaded" in text:
        library = text.split(" not loaded")[0].split()[-1]
        return f"no OpenGL: {library} could not be loaded; {INSTALL_HINT}"
    if "found 0 devices" in text or "eglQueryDevices" in text:
        return f"no OpenGL: EGL found no device (no EGL vendor or driver); {INSTALL_HINT}"
    if "eglInitialize" in text or "eglGetPlatformDisplay" in text:
        return f"no OpenGL: EGL could not initialise a display ({text}); {INSTALL_HINT}"
    if "version" in text.lower() or "require" in text.lower():
        return f"no OpenGL 4.1 core context: {text}; bumpkit needs a driver with OpenGL >= 4.1 core (Mesa >= 20 or a GPU driver)"
    return f"no OpenGL: {text}; {INSTALL_HINT}"


def create_headless_context(*, require: int = REQUIRED_GL):
    """Create a standalone (windowless) moderngl context through EGL.

    The EGL device index can be chosen with ``BUMPKIT_EGL_DEVICE`` (default 0) on machines
    with several GPUs, and the EGL library with ``BUMPKIT_LIBEGL`` (default libEGL.so.1). Raises :class:`GLUnavailableError` with one line saying what is
    missing and which package provides it.
    """
    try:
        import moderngl
    except ImportError as exc:  # pragma: no cover - moderngl is a hard dependency
        raise GLUnavailableError(f"no OpenGL: the Python package moderngl is missing ({exc}); run: pip install moderngl glcontext") from exc
    kwargs = {"backend": "egl", "require": require}
    if os.environ.get("BUMPKIT_LIBEGL"):
        kwargs["libegl"] = os.environ["BUMPKIT_LIBEGL"]
    device = os.environ.get("BUMPKIT_EGL_DEVICE")
    if device is not None:
        try:
            kwargs["device_index"] = int(device)
        except ValueError:
            raise GLUnavailableError(f"BUMPKIT_EGL_DEVICE={device!r} is not an integer device index") from None
    try:
        ctx = moderngl.create_standalone_context(**kwargs)
    except Exception as exc:  # glcontext raises bare Exception subclasses for loader failures
        offered = _offered_version(moderngl, kwargs, exc)
        raise GLUnavailableError(_too_old(require, *offered) if offered else _diagnose(exc)) from exc
    if ctx.version_code < require:
        offered = _describe(ctx)
        ctx.release()
        raise GLUnavailableError(_too_old(require, *offered))
    return ctx


PROBE_GL = 330
"""The oldest core context moderngl can make: asked for when the required one is refused,
to say which version the driver does offer."""


def _describe(ctx) -> tuple[int, str]:
    """(version code, "renderer, GL_VERSION") of a context."""
    info = ctx.info
    return int(ctx.version_code), f"{info.get('GL_RENDERER', '?')}, OpenGL {info.get('GL_VERSION', '?')}"


def _offered_version(moderngl, kwargs: dict, exc: BaseException) -> tuple[int, str] | None:
    """When EGL refused to make the context (``eglCreateContext failed``, e.g. 0x3009
    EGL_BAD_MATCH: the driver has no context of that version), the version a
    :data:`PROBE_GL` context gets, or None if that fails too (then the error is another)."""
    if "eglCreateContext" not in str(exc) or kwargs["require"] <= PROBE_GL:
        return None
    try:
        probe = moderngl.create_standalone_context(**{**kwargs, "require": PROBE_GL})
    except Exception:
        return None
    try:
        return _describe(probe)
    finally:
        probe.release()


def _too_old(require: int, version_code: int, description: str) -> str:
    """``needs OpenGL 4.1 core; this driver offers 3.3 (renderer, version)``, and the
    environment variable that caps Mesa's version when it is set."""
    def dotted(code: int) -> str:
        return f"{code // 100}.{code % 100 // 10}"

    override = os.environ.get("MESA_GL_VERSION_OVERRIDE")
    cause = f"; MESA_GL_VERSION_OVERRIDE={override} is set, unset it" if override else (
        "; update the driver (Mesa >= 20, or a GPU driver with OpenGL >= 4.1 core)")
    return f"no OpenGL {dotted(require)}: bumpkit needs OpenGL {dotted(require)} core; " \
           f"this driver offers {dotted(version_code)} ({description}){cause}"


@dataclass(frozen=True)
class GLInfo:
    """What ``bumpkit info`` reports about a context."""

    vendor: str
    renderer: str
    version: str
    version_code: int
    glsl_version: str
    max_texture_size: int
    max_samples: int
    tessellation: bool
    compute: bool
    software: bool

    def rows(self) -> list[tuple[str, str]]:
        yes_no = {True: "yes", False: "no"}
        return [
            ("vendor", self.vendor),
            ("renderer", self.renderer),
            ("OpenGL version", self.version),
            ("GLSL version", self.glsl_version),
            ("max texture size", str(self.max_texture_size)),
            ("max MSAA samples", str(self.max_samples)),
            ("tessellation shaders", yes_no[self.tessellation]),
            ("compute shaders", yes_no[self.compute]),
            ("software rasteriser", yes_no[self.software]),
        ]


def query_info(ctx) -> GLInfo:
    """Read renderer facts; tessellation is core from 4.0 and compute from 4.3."""
    info = ctx.info
    renderer = str(info.get("GL_RENDERER", "?"))
    return GLInfo(
        vendor=str(info.get("GL_VENDOR", "?")),
        renderer=renderer,
        version=str(info.get("GL_VERSION", "?")),
        version_code=int(ctx.version_code),
        # moderngl does not expose GL_SHADING_LANGUAGE_VERSION; from OpenGL 3.3 on the GLSL
        # version is the GL version (4.5 -> GLSL 4.50)
        glsl_version=f"{ctx.version_code // 100}.{ctx.version_code % 100:02d}",
        max_texture_size=int(info.get("GL_MAX_TEXTURE_SIZE", 0)),
        max_samples=int(info.get("GL_MAX_SAMPLES", 0)),
        tessellation=ctx.version_code >= 400,
        compute=ctx.version_code >= 430,
        software=any(word in renderer.lower() for word in ("llvmpipe", "softpipe", "swiftshader", "swrast")),
    )


def check_gl_error(ctx, where: str = "") -> None:
    """Raise RuntimeError if the context has a pending GL error (used around every GPU test)."""
    err = ctx.error
    if err != "GL_NO_ERROR":
        raise RuntimeError(f"OpenGL error {err}{' ' + where if where else ''}")


def make_current(ctx) -> None:
    """Make ``ctx`` this thread's current context.

    GL calls go to the current context, not to the moderngl object they are made through:
    with two contexts in a process (a renderer of its own beside a test's, a window's or
    another renderer's), the one made last is current and would receive the other's
    calls. Whoever keeps GL objects of a context makes it current before working on them;
    when it already is, this costs a fraction of a microsecond.
    """
    ctx.__enter__()


def release_context(ctx) -> None:
    """Release a context this process created, with the EGL context behind it.

    glcontext's release is ``eglDestroyContext``; EGL frees a context that is current
    only once it no longer is, which happens when the next context is made current.
    Unbinding it first (``eglMakeCurrent`` with no context) was measured to keep more
    memory on Mesa's llvmpipe, not less (texture storage freed later), so it is not done.
    The EGL display is one per device, shared by every context of the process and kept
    initialised (glcontext never terminates it): a constant, not a cost per context.
    Afterwards no live context is current: make one current before using it.
    """
    make_current(ctx)
    ctx.release()
