"""OpenGL contexts without a window: EGL first, the platform's native context if EGL fails.

moderngl's default standalone backend is the platform's native one (GLX on Linux, which
fails on a machine without a display), so bumpkit asks glcontext for EGL first. That works
on Mesa (llvmpipe, the software rasteriser, or a GPU's Mesa driver) and on NVIDIA's
proprietary EGL. Where it fails (Windows and macOS, where glcontext has no EGL; a Linux
desktop without libEGL) the native context is made: WGL, CGL or GLX
(:mod:`bumpkit.gl.backends` says which and why, ``BUMPKIT_GL_BACKEND`` forces one). The
native backend is never probed when EGL works, so making a context costs what it did.
"""

from __future__ import annotations

import functools
import os
import sys
from dataclasses import dataclass

from bumpkit.errors import GLUnavailableError
from bumpkit.gl.backends import (BACKEND_VARIABLE, EGL, EGL_HINT, NATIVE, backend_kind, backend_label, backend_order,
                                 egl_reason, install_hint, native_reason, refused_version)
from bumpkit.i18n import N_, Text

REQUIRED_GL = 410
"""OpenGL 4.1 core: the version the lecture's ggsample09 program targets (and macOS's most)."""

INSTALL_HINT = EGL_HINT


def _diagnose(exc: BaseException) -> str:
    """Turn glcontext's EGL loader errors into what the user must install (EGL alone)."""
    text = " ".join(str(exc).split())
    reason = egl_reason(text, missing_module=isinstance(exc, ImportError))
    if reason == text and ("version" in text.lower() or "require" in text.lower()):
        return Text(N_("no OpenGL 4.1 core context: {text}; bumpkit needs a driver with OpenGL >= 4.1 core "
                         "(Mesa >= 20 or a GPU driver)"), text=text)
    return Text(N_("no OpenGL: {reason}; {install_hint}"), reason=reason, install_hint=INSTALL_HINT)


@dataclass(frozen=True)
class Attempt:
    """One backend's part in making the context: ``outcome`` is ``"used"``, ``"failed"``
    or ``"not tried"``, ``detail`` why (the failure's cause, or what made it unneeded)."""

    backend: str  # bumpkit.gl.backends.EGL or NATIVE
    label: str    # EGL, GLX, WGL or CGL
    outcome: str
    detail: str = ""


OUTCOMES = {"failed": Text(N_("failed")), "not tried": Text(N_("not tried"))}
"""What became of a backend that did not make the context, as ``bumpkit info`` says it."""


@dataclass(frozen=True)
class ContextReport:
    """Which backend made the context, and what became of the others (``bumpkit info``)."""

    attempts: tuple[Attempt, ...]
    forced: str | None = None

    @property
    def used(self) -> Attempt:
        return next(a for a in self.attempts if a.outcome == "used")

    def rows(self) -> list[tuple[str, str]]:
        used = self.used
        failed = [a.label for a in self.attempts if a.outcome == "failed"]
        if self.forced:
            why = Text(N_("forced by {variable}={backend}"), variable=BACKEND_VARIABLE, backend=self.forced)
        elif failed:
            why = Text(N_("{backends} failed"), backends=" and ".join(failed))
        else:
            why = Text(N_("first choice"))
        kind = Text(N_("headless")) if backend_kind(used.backend) == "headless" else Text(N_("native"))
        rows = [(Text(N_("context")), Text(N_("{backend} ({kind}), {why}"), backend=used.label, kind=kind, why=why))]
        rows += [(a.label, Text(N_("{outcome}: {detail}"), outcome=OUTCOMES.get(a.outcome, a.outcome), detail=a.detail))
                 for a in self.attempts if a is not used]
        return rows  # Text: English as str (the tests' and the logs'), translated where printed


@dataclass(frozen=True)
class _Failure:
    backend: str
    label: str
    reason: str
    exc: BaseException | None = None
    offered: tuple[int, str] | None = None  # (version code, description) of an older context


def create_headless_context(*, require: int = REQUIRED_GL):
    """Create a standalone (windowless) moderngl context: EGL, else the native context.

    See :func:`open_context`; this returns the context alone.
    """
    return open_context(require=require)[0]


def open_context(*, require: int = REQUIRED_GL):
    """``(context, ContextReport)``: a standalone OpenGL >= ``require`` core context.

    Backends are tried in :func:`bumpkit.gl.backends.backend_order`: EGL, then the native
    context (WGL, CGL, GLX) only if EGL failed; ``BUMPKIT_GL_BACKEND=egl|native`` tries
    that one alone. The EGL device index can be chosen with ``BUMPKIT_EGL_DEVICE``
    (default 0) on machines with several GPUs, and the EGL library with
    ``BUMPKIT_LIBEGL`` (default libEGL.so.1). Raises :class:`GLUnavailableError` with one
    line saying why each backend failed and what to install.
    """
    order, forced = backend_order()
    try:
        import moderngl
    except ImportError as exc:  # pragma: no cover - moderngl is a hard dependency
        raise GLUnavailableError(Text(N_("no OpenGL: the Python package moderngl is missing ({exc}); run: pip "
                                           "install moderngl glcontext"), exc=exc)) from exc
    failures: list[_Failure] = []
    for index, backend in enumerate(order):
        made = _attempt(moderngl, backend, require)
        if isinstance(made, _Failure):
            failures.append(made)
            continue
        label = backend_label(backend)
        attempts = [Attempt(f.backend, f.label, "failed", f.reason) for f in failures]
        attempts.append(Attempt(backend, label, "used"))
        attempts += [Attempt(b, backend_label(b), "not tried", Text(N_("{label} worked; {variable}={backend} uses it"),
                                                                    label=label, variable=BACKEND_VARIABLE, backend=b))
                     for b in order[index + 1:]]
        if forced:
            attempts += [Attempt(b, backend_label(b), "not tried", f"{BACKEND_VARIABLE}={forced}")
                         for b in (EGL, NATIVE) if b not in order]
        return made, ContextReport(tuple(attempts), forced)
    raise GLUnavailableError(_unavailable(failures, require)) from failures[0].exc


def _linux_sonames() -> dict:
    """``libgl``/``libegl`` for glcontext by their usual sonames, where the dynamic loader
    finds them: glcontext otherwise asks ``ctypes.util.find_library``, which runs
    ``ldconfig`` in a child process twice per context (10-20 ms of every start-up). A name
    the loader does not find is left to glcontext's own search and message."""
    if not sys.platform.startswith("linux"):
        return {}
    import ctypes

    found = {}
    for key, soname in (("libgl", "libGL.so.1"), ("libegl", "libEGL.so.1")):
        if os.environ.get(f"GLCONTEXT_LINUX_{key.upper()}"):
            continue  # glcontext's own variable wins there anyway
        try:
            ctypes.CDLL(soname)
        except OSError:
            continue
        found[key] = soname
    return found


def _egl_settings() -> dict:
    """moderngl's keyword arguments for EGL: the backend, and the library and device the
    environment names."""
    kwargs = {"backend": "egl", **_linux_sonames()}
    if os.environ.get("BUMPKIT_LIBEGL"):
        kwargs["libegl"] = os.environ["BUMPKIT_LIBEGL"]
    device = os.environ.get("BUMPKIT_EGL_DEVICE")
    if device is not None:
        try:
            kwargs["device_index"] = int(device)
        except ValueError:
            raise GLUnavailableError(Text(N_("BUMPKIT_EGL_DEVICE={device} is not an integer device index"), device=repr(device))) from None
    return kwargs


def _attempt(moderngl, backend: str, require: int):
    """A context of ``backend`` (EGL, or the native one: moderngl's default), or the
    :class:`_Failure` saying why there is none."""
    kwargs = {**(_egl_settings() if backend == EGL else {}), "require": require}
    label = backend_label(backend)
    if backend == NATIVE and label == "GLX" and not os.environ.get("DISPLAY"):
        # glcontext would try ":0" then: whichever X server answers there (another user's,
        # a test's Xvfb) is not one the user asked for
        return _Failure(backend, label, Text(N_("no X display: DISPLAY is unset")))
    try:
        ctx = moderngl.create_standalone_context(**kwargs)
    except Exception as exc:  # glcontext raises bare Exception subclasses for loader failures
        text = " ".join(str(exc).split())
        offered = _offered_version(moderngl, backend, kwargs, text)
        if offered:
            return _Failure(backend, label, Text(N_("offers {dotted} ({offered})"), dotted=_dotted(offered[0]), offered=offered[1]), exc, offered)
        if backend == EGL:
            reason = egl_reason(text, missing_module=isinstance(exc, ImportError))
        else:
            reason = native_reason(text)
        return _Failure(backend, label, reason, exc)
    if ctx.version_code < require:
        offered = _describe(ctx)
        ctx.release()
        return _Failure(backend, label, Text(N_("offers {dotted} ({offered})"), dotted=_dotted(offered[0]), offered=offered[1]), None, offered)
    return ctx


def _unavailable(failures: list[_Failure], require: int) -> str:
    """The one line when no backend made a context.

    One backend tried (forced): its own message, as it always was. Several: each one's
    cause, then what to install on this platform, or how to get a newer OpenGL when a
    backend offered an older one.
    """
    if len(failures) == 1:
        only = failures[0]
        if only.offered:
            return _too_old(require, *only.offered)
        if only.backend == EGL:
            return _diagnose(only.exc)
        return Text(N_("no OpenGL: {label} failed ({reason}); {install_hint}"), label=only.label, reason=only.reason, install_hint=install_hint((only.backend,)))
    causes = [Text(N_("{label} {reason}"), label=f.label, reason=f.reason) if f.offered
              else Text(N_("{label} failed ({reason})"), label=f.label, reason=f.reason) for f in failures]
    causes = functools.reduce(lambda first, then: Text(N_("{first}, {then}"), first=first, then=then), causes)
    if any(f.offered for f in failures):
        return Text(N_("no OpenGL {dotted}: bumpkit needs OpenGL {dotted} core; {causes}{version_cause}"), dotted=_dotted(require), causes=causes, version_cause=_version_cause())
    return Text(N_("no OpenGL: {causes}; {install_hint}"), causes=causes, install_hint=install_hint(tuple(f.backend for f in failures)))


PROBE_GL = 330
"""The oldest core context moderngl can make: asked for when the required one is refused,
to say which version the driver does offer."""


def _describe(ctx) -> tuple[int, str]:
    """(version code, "renderer, GL_VERSION") of a context."""
    info = ctx.info
    return int(ctx.version_code), f"{info.get('GL_RENDERER', '?')}, OpenGL {info.get('GL_VERSION', '?')}"


def _offered_version(moderngl, backend: str, kwargs: dict, text: str) -> tuple[int, str] | None:
    """When the driver refused to make the context (EGL: ``eglCreateContext failed``, e.g.
    0x3009 EGL_BAD_MATCH; GLX and WGL: no context from ``*CreateContextAttribsARB``), the
    version a :data:`PROBE_GL` context gets, or None if that fails too (then the error is
    another)."""
    if not refused_version(backend, text) or kwargs["require"] <= PROBE_GL:
        return None
    try:
        probe = moderngl.create_standalone_context(**{**kwargs, "require": PROBE_GL})
    except Exception:
        return None
    try:
        return _describe(probe)
    finally:
        probe.release()


def _dotted(code: int) -> str:
    return f"{code // 100}.{code % 100 // 10}"


def _version_cause() -> str:
    """Why the driver offers an older OpenGL: the environment variable that caps Mesa's
    version when it is set, else its age."""
    override = os.environ.get("MESA_GL_VERSION_OVERRIDE")
    return Text(N_("; MESA_GL_VERSION_OVERRIDE={override} is set, unset it"), override=override) if override else (
        Text(N_("; update the driver (Mesa >= 20, or a GPU driver with OpenGL >= 4.1 core)")))


def _too_old(require: int, version_code: int, description: str) -> str:
    """``needs OpenGL 4.1 core; this driver offers 3.3 (renderer, version)``, and the
    environment variable that caps Mesa's version when it is set."""
    return Text(N_("no OpenGL {dotted}: bumpkit needs OpenGL {dotted} core; this driver offers {dotted2} "
                     "({description}){version_cause}"), dotted=_dotted(require), dotted2=_dotted(version_code), description=description, version_cause=_version_cause())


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
        yes_no = {True: Text(N_("yes")), False: Text(N_("no"))}
        return [
            (Text(N_("vendor")), self.vendor),
            (Text(N_("renderer")), self.renderer),
            (Text(N_("OpenGL version")), self.version),
            (Text(N_("GLSL version")), self.glsl_version),
            (Text(N_("max texture size")), str(self.max_texture_size)),
            (Text(N_("max MSAA samples")), str(self.max_samples)),
            (Text(N_("tessellation shaders")), yes_no[self.tessellation]),
            (Text(N_("compute shaders")), yes_no[self.compute]),
            (Text(N_("software rasteriser")), yes_no[self.software]),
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
