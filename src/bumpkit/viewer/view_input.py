"""The mouse and keyboard on the 3D view: orbit, pan, zoom, the divider, the shortcuts.

Read from ImGui's input state each frame, so the window (GLFW through ImGui's backend) and
the scripted tests (events fed to ImGui) go through the same code. Nothing happens for
input the panel takes (``want_capture_mouse`` / ``want_capture_keyboard``). A left click
that explains (Ctrl held, or in explain mode: :mod:`bumpkit.viewer.explain_view`) picks
the pixel under the pointer instead of starting an orbit.
"""

from __future__ import annotations

from imgui_bundle import imgui

DIVIDER_GRAB = 6.0
"""How close (window units) to the divider a press must be to drag it."""


class ViewInput:
    def __init__(self, state, explain=None):
        self.state = state
        self.explain = explain
        self._drag: tuple[str, int] | None = None  # (orbit | pan | divider, mouse button)

    def keys(self, io) -> None:
        if io.want_capture_keyboard:
            return
        state = self.state
        if imgui.is_key_pressed(imgui.Key.escape, False):
            state.request_quit()
        if imgui.is_key_pressed(imgui.Key.f12, False):
            state.request_screenshot("view" if io.key_shift else "window")
        if imgui.is_key_pressed(imgui.Key.space, False):
            state.toggle_play()
        if imgui.is_key_pressed(imgui.Key.v, False):
            state.set_split(not state.split)
        if imgui.is_key_pressed(imgui.Key.r, False):
            state.reset_camera()
        if imgui.is_key_pressed(imgui.Key.h, False):
            state.panel_visible = not state.panel_visible

    def mouse(self, io, layout) -> None:
        """Left-drag orbits (or moves the divider when pressed on it), right/middle-drag or
        Shift+left pans, the wheel zooms; a drag belongs to the view if it started there."""
        state = self.state
        mx, my = io.mouse_pos.x, io.mouse_pos.y
        vx, _, vw, vh = layout.view
        if self._drag is None and not io.want_capture_mouse and layout.contains(mx, my):
            if imgui.is_mouse_clicked(0):
                on_divider = state.split and abs(mx - (vx + state.divider * vw)) <= DIVIDER_GRAB
                if not on_divider and self.explain is not None and self.explain.picking(io):
                    fx, fy = (mx - vx) / vw, (my - layout.view[1]) / vh
                    self.explain.pick_at("right" if state.split and fx >= state.divider else "left", fx, fy)
                else:
                    self._drag = ("divider" if on_divider else "pan" if io.key_shift else "orbit", 0)
            elif imgui.is_mouse_clicked(1) or imgui.is_mouse_clicked(2):
                self._drag = ("pan", 1 if imgui.is_mouse_clicked(1) else 2)
            if io.mouse_wheel:
                state.orbit = state.orbit.zoomed(io.mouse_wheel)
        if self._drag is None:
            return
        mode, button = self._drag
        if not imgui.is_mouse_down(button):
            self._drag = None
            return
        dx, dy = io.mouse_delta.x, io.mouse_delta.y
        if mode == "divider":
            state.set_divider(min(max((mx - vx) / vw, 0.0), 1.0))
        elif mode == "orbit" and (dx or dy):
            state.orbit = state.orbit.orbited(dx, dy)
        elif mode == "pan" and (dx or dy):
            state.orbit = state.orbit.panned(dx, dy, vh)
