"""The panel's widgets that are built from data: one per catalogue parameter, and the light
gizmo. Each returns what the user changed (or None); the panel applies it to the state."""

from __future__ import annotations

import math
import re

from imgui_bundle import imgui

from bumpkit.techniques import CATALOGUE, Choice, Technique
from bumpkit.viewer import light as light_math
from bumpkit.viewer.marks import Marks

GIZMO_RADIUS = 48.0
WIDE_RANGE = 100.0
"""A slider whose maximum / minimum is at least this is logarithmic (nz 0.1 .. 1000)."""
_SECTION = re.compile(r"§\s*(\d+(?:\.\d+)*)")
_SLIDERS = {1: imgui.slider_float, 2: imgui.slider_float2, 3: imgui.slider_float3, 4: imgui.slider_float4}
_GIZMO_FILL, _GIZMO_RIM, _GIZMO_CROSS = imgui.IM_COL32(40, 44, 52, 255), imgui.IM_COL32(150, 150, 160, 255), imgui.IM_COL32(80, 80, 90, 255)
_LIGHT_DOT = imgui.IM_COL32(255, 210, 80, 255)


def section_key(technique: Technique) -> tuple:
    """Order techniques by their first lecture section (§5.5 before §10), keeping those of
    one section together in catalogue order."""
    match = _SECTION.search(technique.section)
    numbers = tuple(int(n) for n in match.group(1).split(".")) if match else (math.inf,)
    return numbers, technique.section, list(CATALOGUE).index(technique.name)


class ParameterWidgets:
    """A combo for a choice; a slider per component for a number, logarithmic over wide
    ranges, clamped to the range (Ctrl+click types a value; right-click restores the
    default). A parameter that rebuilds a texture (a blur, a cube map's size) is applied
    when its slider is let go, not at every step of a drag."""

    def __init__(self, marks: Marks):
        self.marks = marks
        self._pending: dict[str, object] = {}

    def draw(self, key: str, p, value):
        """Draw the widget for parameter ``p`` showing ``value``; the new value to set, or None."""
        value = self._pending.get(key, value)
        if isinstance(p, Choice):
            options = list(p.options)
            changed, index = imgui.combo(p.name, options.index(value) if value in options else 0, options)
            self.marks.mark(key, framed=True)
            self._tooltip(p, f"options: {', '.join(options)}; default {p.default}")
            return options[index] if changed else None
        flags = imgui.SliderFlags_.always_clamp
        if p.minimum > 0 and p.maximum / p.minimum >= WIDE_RANGE:
            flags |= imgui.SliderFlags_.logarithmic
        low, high = float(p.minimum), float(p.maximum)
        if p.components == 1:
            changed, new = imgui.slider_float(p.name, float(value), low, high, "%.3g", flags)
        else:
            changed, new = _SLIDERS[p.components](p.name, [float(v) for v in value], low, high, "%.3g", flags)
            new = tuple(new)
        self.marks.mark(key, framed=True)
        default = f"{p.default:g}" if p.components == 1 else ", ".join(f"{v:g}" for v in p.default)
        self._tooltip(p, f"range {p.minimum:g} .. {p.maximum:g}, default {default}")
        if imgui.is_item_clicked(imgui.MouseButton_.right):
            self._pending.pop(key, None)
            return p.default
        if p.texture is None:
            return new if changed else None
        if changed:
            self._pending[key] = new
        if imgui.is_item_deactivated_after_edit() and key in self._pending:
            return self._pending.pop(key)
        return None

    @staticmethod
    def _tooltip(p, facts: str) -> None:
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"{p.help}\n{facts} (right-click: default; Ctrl+click: type a value)")


def light_gizmo(marks: Marks, direction):
    """The light as a point on a sphere seen from the eye; dragging on it (Shift: on the far
    half) returns the new direction, else None. A light from behind is drawn hollow."""
    r = GIZMO_RADIUS
    corner = imgui.get_cursor_screen_pos()
    imgui.invisible_button("light gizmo", (2 * r, 2 * r))
    marks.mark("light-gizmo")
    cx, cy = corner.x + r, corner.y + r
    chosen = None
    if imgui.is_item_active():
        io = imgui.get_io()
        chosen = light_math.direction_from_disc((io.mouse_pos.x - cx) / r, (cy - io.mouse_pos.y) / r, back=io.key_shift)
    draw = imgui.get_window_draw_list()
    draw.add_circle_filled((cx, cy), r, _GIZMO_FILL, 48)
    draw.add_circle((cx, cy), r, _GIZMO_RIM, 48)
    draw.add_line((cx - r, cy), (cx + r, cy), _GIZMO_CROSS)
    draw.add_line((cx, cy - r), (cx, cy + r), _GIZMO_CROSS)
    u, v, behind = light_math.disc_of(chosen or direction)
    dot = (cx + u * r, cy - v * r)
    if behind:
        draw.add_circle(dot, 5.0, _LIGHT_DOT, 16, 2.0)
    else:
        draw.add_circle_filled(dot, 5.0, _LIGHT_DOT, 16)
    return chosen
