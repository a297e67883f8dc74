"""The viewer's window: GLFW with an OpenGL 4.1 core context, the frame loop, dropped
files, and one-line errors when there is no display or no suitable OpenGL.

Each frame the :class:`~bumpkit.viewer.app.ViewerApp` draws into its canvas, which is
copied to the window and swapped (vsync on). Esc or closing the window ends the loop with
status 0.
"""

from __future__ import annotations

import os
import sys
import time

from bumpkit.errors import BumpkitError, GLUnavailableError
from bumpkit.i18n import N_, Text

GL_VERSION = (4, 1)


class DisplayUnavailableError(GLUnavailableError):
    """No display to open a window on. Exit status 3, as for a missing OpenGL: the machine
    lacks what the command needs (status 1 is kept for bad input the user can correct)."""


def _needs_display_variable() -> bool:
    return sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd"))


def display_available() -> bool:
    """Whether a window could open: on Linux and the BSDs ``DISPLAY`` or ``WAYLAND_DISPLAY``
    must be set; macOS and Windows always have a desktop session."""
    if not _needs_display_variable():
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def require_display() -> None:
    if not display_available():
        raise DisplayUnavailableError(
            Text(N_("no display: neither DISPLAY nor WAYLAND_DISPLAY is set, so no window can open (run it in "
                      "a desktop session or under xvfb-run; bumpkit render and bumpkit demo write files without "
                      "a display)")))


def open_window(title: str, size: tuple[int, int]):
    """A visible window with a current OpenGL 4.1 core context, and its moderngl context."""
    require_display()
    import imgui_bundle  # noqa: F401  (first: it points pyGLFW at the GLFW library it was built with)
    import glfw
    import moderngl

    errors: list[str] = []

    def on_error(code, text):
        errors.append(text.decode("utf-8", "replace") if isinstance(text, bytes) else str(text))

    glfw.set_error_callback(on_error)
    if not glfw.init():
        reason = errors[-1] if errors else "GLFW could not initialise"
        raise DisplayUnavailableError(Text(N_("cannot open a window: {reason}"), reason=reason))
    glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, GL_VERSION[0])
    glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, GL_VERSION[1])
    glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
    glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
    window = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
    if not window:
        reason = errors[-1] if errors else "the driver refused"
        glfw.terminate()
        raise GLUnavailableError(Text(N_("no OpenGL {gl_version}.{gl_version2} core window: {reason}"), gl_version=GL_VERSION[0], gl_version2=GL_VERSION[1], reason=reason))
    glfw.make_context_current(window)
    glfw.swap_interval(1)
    try:
        ctx = moderngl.create_context(require=GL_VERSION[0] * 100 + GL_VERSION[1] * 10)
    except Exception as exc:  # moderngl.Error, or glcontext's loader errors
        glfw.destroy_window(window)
        glfw.terminate()
        raise GLUnavailableError(Text(N_("no OpenGL {gl_version}.{gl_version2} core context in the window: "
                                           "{names}"), gl_version=GL_VERSION[0], gl_version2=GL_VERSION[1], names=' '.join(str(exc).split()))) from exc
    return window, ctx


def window_title(state) -> str:
    left = state.left.technique
    return f"bumpkit view: {left} | {state.right.technique}" if state.split else f"bumpkit view: {left}"


def run_window(options, *, state=None) -> int:
    """Open the window and run frames until Esc, the close button or a script's ``quit``,
    from ``state`` (None: ``options.initial_state()``)."""
    if state is None:
        state = options.initial_state()  # bad choices fail before a window opens
    window, ctx = open_window("bumpkit view", options.window_size())
    import glfw
    import moderngl

    from bumpkit.viewer.app import ViewerApp

    app = None
    try:
        app = ViewerApp(ctx, options, window=window, state=state)
        dropped: list[str] = []
        glfw.set_drop_callback(window, lambda _window, paths: dropped.extend(paths))
        title = None
        last = time.perf_counter()
        while not glfw.window_should_close(window) and not app.state.quit_requested:
            glfw.poll_events()
            size = glfw.get_framebuffer_size(window)
            if size[0] <= 0 or size[1] <= 0:  # minimised: nothing to draw into
                glfw.wait_events_timeout(0.1)
                continue
            for path in dropped:
                try:
                    app.state.drop(path)
                except BumpkitError as err:
                    app.state.notify(str(err), error=True)
            dropped.clear()
            now = time.perf_counter()
            app.frame(size, now - last)
            last = now
            ctx.copy_framebuffer(ctx.screen, app.canvas.fbo)
            glfw.swap_buffers(window)
            if window_title(app.state) != title:
                title = window_title(app.state)
                glfw.set_window_title(window, title)
        return 0
    except moderngl.Error as exc:
        raise GLUnavailableError(Text(N_("OpenGL failed while drawing (was the context lost?): {names}"), names=' '.join(str(exc).split()))) from exc
    finally:
        if app is not None:
            app.release()
        glfw.destroy_window(window)
        glfw.terminate()
