"""Dear ImGui through imgui-bundle's C++ backends: GLFW for input (with a window) and
OpenGL 3 for drawing. Without a window (the headless tests on EGL) the display size and
the frame time are given by hand, and pointer events can be fed in directly.

``imgui_bundle`` must be imported before ``glfw`` so that one GLFW library is loaded
(imgui-bundle points pyGLFW at its own).
"""

from __future__ import annotations

import ctypes

from imgui_bundle import imgui

GLSL_VERSION = "#version 410"


class ImGuiLayer:
    def __init__(self, window=None):
        self.window = window
        self.context = imgui.create_context()
        io = imgui.get_io()
        io.set_ini_filename(None)  # no imgui.ini left in the user's folder
        imgui.style_colors_dark()
        if window is not None:
            address = ctypes.cast(window, ctypes.c_void_p).value
            imgui.backends.glfw_init_for_opengl(address, True)
        imgui.backends.opengl3_init(GLSL_VERSION)

    def new_frame(self, *, display_size: tuple[int, int] | None = None, seconds: float = 1.0 / 60.0,
                  before=None) -> None:
        """Start a frame. ``before(io)`` runs after the backends have queued their input and
        before ImGui reads it (scripted pointer events go there)."""
        imgui.backends.opengl3_new_frame()
        io = imgui.get_io()
        if self.window is not None:
            imgui.backends.glfw_new_frame()
        else:
            io.display_size = (float(display_size[0]), float(display_size[1]))
            io.delta_time = max(float(seconds), 1e-4)
        if before is not None:
            before(io)
        imgui.new_frame()

    def render_into(self, fbo) -> None:
        """Finish the frame and draw it into ``fbo`` (the backend sets its own viewport)."""
        imgui.render()
        fbo.use()
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())

    def shutdown(self) -> None:
        imgui.backends.opengl3_shutdown()
        if self.window is not None:
            imgui.backends.glfw_shutdown()
        imgui.destroy_context(self.context)
