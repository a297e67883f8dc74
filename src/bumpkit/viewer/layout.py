"""Where the panel and the 3D view sit in the window: the panel down the left side at a
fixed width, the view in the rest. Window units (ImGui's, y down) for input; canvas pixels
(OpenGL's, y up; more of them than window units on a HiDPI screen) for drawing."""

from __future__ import annotations

from dataclasses import dataclass

PANEL_WIDTH = 340
"""Panel width in window units (logical pixels)."""


@dataclass(frozen=True)
class Layout:
    panel: tuple[float, float, float, float] | None   # x, y, w, h in window units
    view: tuple[float, float, float, float]           # x, y, w, h in window units
    view_pixels: tuple[int, int, int, int]            # x, y, w, h in canvas pixels, y up

    def contains(self, x: float, y: float) -> bool:
        vx, vy, vw, vh = self.view
        return vx <= x < vx + vw and vy <= y < vy + vh


def layout(display: tuple[float, float], scale: tuple[float, float], panel_visible: bool) -> Layout:
    """The layout of a ``display`` (window units) shown at ``scale`` canvas pixels per unit."""
    width, height = display
    panel_w = min(float(PANEL_WIDTH), width - 1.0) if panel_visible else 0.0
    view = (panel_w, 0.0, max(width - panel_w, 1.0), max(height, 1.0))
    sx, sy = scale
    canvas_h = round(height * sy)
    x0, x1 = round(view[0] * sx), round((view[0] + view[2]) * sx)
    y1 = round((view[1] + view[3]) * sy)
    pixels = (x0, canvas_h - y1, max(x1 - x0, 1), max(y1 - round(view[1] * sy), 1))
    return Layout((0.0, 0.0, panel_w, height) if panel_visible else None, view, pixels)
