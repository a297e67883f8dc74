"""The explain panel section and the "show march" overlay, drawn with ImGui from the
explanation the viewer keeps (:class:`~bumpkit.viewer.explain_view.ExplainView`): the
numbers, the Blinn-Phong terms as bars, and the view ray's cross-section
(:func:`bumpkit.explain.section.view_section`, the geometry ``march.png`` draws) as lines.
Panel keys: ``explain-mode``, ``show-march``, ``explain-clear``."""

from __future__ import annotations

import math

import numpy as np
from imgui_bundle import imgui

OVERLAY_SIZE = (420.0, 180.0)
"""Window units of the overlay box at the view's bottom right (smaller views: less)."""
_COL = imgui.IM_COL32
_BACK, _FRAME = _COL(20, 22, 26, 200), _COL(150, 150, 160, 255)
_SURFACE, _SURFACE_LINE, _LEVEL0 = _COL(150, 120, 80, 200), _COL(225, 190, 140, 255), _COL(255, 235, 200, 160)
_RAY, _HIT, _TRUTH, _TEXT, _GUIDE = (_COL(200, 200, 210, 255), _COL(255, 255, 255, 255), _COL(255, 70, 60, 255),
                                     _COL(230, 230, 235, 255), _COL(110, 110, 120, 200))
_KINDS = {"layer": _COL(90, 150, 255, 255), "interpolated": _COL(60, 220, 160, 255), "binary": _COL(255, 160, 40, 255),
          "refined": _COL(230, 90, 230, 255), "lookup": _COL(90, 150, 255, 255)}
_PICK = _COL(0, 220, 255, 255)


def _v(x, y):
    return imgui.ImVec2(float(x), float(y))


def draw_cut(draw, rect, data: dict, levels: dict[int, np.ndarray]) -> None:
    """The view ray's cross-section of ``data`` (explain.json's) into ``rect = (x, y, w, h)``."""
    from bumpkit.explain.section import view_section

    march = data["march"]
    x, y, w, h = rect
    draw.add_rect_filled(_v(x, y), _v(x + w, y + h), _BACK)
    draw.add_rect(_v(x, y), _v(x + w, y + h), _FRAME)
    size = (levels[0].shape[1], levels[0].shape[0])
    cut = view_section(march, data["shading"]["uv"]["polygon"], size)
    (xa, xb), (ya, yb) = cut.x_range, cut.y_range
    pad = 6.0

    def at(px, e):
        return _v(x + pad + (px - xa) / (xb - xa) * (w - 2 * pad), y + h - pad - (e - ya) / (yb - ya) * (h - 2 * pad))

    draw.push_clip_rect(_v(x, y), _v(x + w, y + h), True)
    lod = max(int(march["lod"]), 0)
    xs = np.linspace(xa, xb, max(int(w), 2))
    profile = cut.section.profile(levels[lod if lod in levels else 0], xs)
    bottom = y + h - pad
    points = [at(px, e) for px, e in zip(xs, profile)]
    draw.add_concave_poly_filled([_v(points[0].x, bottom), *points, _v(points[-1].x, bottom)], _SURFACE)
    draw.add_polyline(points, _SURFACE_LINE, 2.0, 0)
    if lod != 0 and 0 in levels:
        draw.add_polyline([at(px, e) for px, e in zip(xs, cut.section.profile(levels[0], xs))], _LEVEL0, 1.0, 0)
    for elevation, _ in cut.levels_of_interest:
        draw.add_line(at(xa, elevation), at(xb, elevation), _GUIDE, 1.0)
    for start, end, _ in cut.lines:
        draw.add_line(at(*start), at(*end), _RAY, 1.5)
    for s in cut.samples:
        colour = _KINDS.get(s.kind, _TEXT)
        draw.add_line(at(s.x, s.ray), at(s.x, s.surface), colour, 1.0)
        draw.add_circle_filled(at(s.x, s.ray), 3.0, colour)
    if cut.hit is not None:
        draw.add_circle(at(*cut.hit), 6.0, _HIT, 0, 2.0)
    if cut.truth is not None:
        c = at(*cut.truth)
        draw.add_line(_v(c.x - 4, c.y - 4), _v(c.x + 4, c.y + 4), _TRUTH, 2.0)
        draw.add_line(_v(c.x - 4, c.y + 4), _v(c.x + 4, c.y - 4), _TRUTH, 2.0)
    draw.pop_clip_rect()
    truth = march.get("truth")
    label = f"{len(cut.samples)} samples" + (f", {truth['hit_error_texels']:.2f} texels off" if truth else "")
    draw.add_text(_v(x + 8, y + 4), _TEXT, label)


def overlay_rect(view) -> tuple[float, float, float, float]:
    """The overlay's box in the view ``(x, y, w, h)`` (window units): the bottom right."""
    vx, vy, vw, vh = view
    w, h = min(OVERLAY_SIZE[0], 0.6 * vw), min(OVERLAY_SIZE[1], 0.45 * vh)
    return vx + vw - w - 8.0, vy + vh - h - 8.0, w, h


def draw_overlay(explain, layout) -> None:
    """The picked pixel ringed on the view and, with "show march", the cross-section."""
    if explain.pick is None:
        return
    draw = imgui.get_foreground_draw_list()
    vx, vy, vw, vh = layout.view
    fx, fy = explain.pick.fraction
    draw.add_circle(_v(vx + fx * vw, vy + fy * vh), 7.0, _PICK, 0, 2.0)
    data = explain.data
    if explain.show_march and data is not None and data.get("march") and data["march"]["samples"] and explain.levels:
        draw_cut(draw, overlay_rect(layout.view), data, explain.levels)


def _terms(data: dict) -> None:
    terms = data["shading"]["lighting"]["terms"]
    draw = imgui.get_window_draw_list()
    largest = max([abs(v) for t in terms.values() for v in t] + [1e-9])
    scale = 2.0 ** math.ceil(math.log2(largest)) if largest > 0.125 else 0.125
    width = max(imgui.get_content_region_avail().x - 200.0, 40.0)
    for name, values in terms.items():
        imgui.text(f"{name:<9}")
        imgui.same_line(80.0)
        corner = imgui.get_cursor_screen_pos()
        for c, colour in enumerate((_COL(220, 70, 70, 255), _COL(70, 190, 80, 255), _COL(80, 120, 240, 255))):
            length = min(max(values[c], 0.0) / scale, 1.0) * width
            draw.add_rect_filled(_v(corner.x, corner.y + 1 + 4 * c), _v(corner.x + max(length, 1.0), corner.y + 4 + 4 * c),
                                 colour)
        imgui.dummy(_v(width + 6, 14))
        imgui.same_line()
        imgui.text(" ".join(f"{v:.2f}" for v in values))
    imgui.text_disabled(f"bars: 0 .. {scale:g}; each term drawn by the shader")


def draw_section(panel, explain) -> None:
    """The panel's Explain section."""
    changed, on = imgui.checkbox("Explain mode: click the view", explain.mode)
    panel.marks.mark("explain-mode")
    if changed:
        explain.mode = on
    changed, on = imgui.checkbox("Show march overlay", explain.show_march)
    panel.marks.mark("show-march")
    if changed:
        explain.show_march = on
    imgui.same_line()
    if imgui.button("Clear"):
        explain.clear()
    panel.marks.mark("explain-clear")
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled("Ctrl+click the view in any mode. bumpkit explain writes the same as figures and JSON.")
    imgui.pop_text_wrap_pos()
    if explain.error:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.4, 1.0), explain.error)
        imgui.pop_text_wrap_pos()
    data = explain.data
    if data is None:
        return
    shading = data["shading"]
    lighting, ts = shading["lighting"], shading["tangent_space"]
    x, y = data["pixel"]
    imgui.text(f"{data['technique']} at pixel {x},{y} ({explain.pick.side})")
    u, v = shading["uv"]["shaded_at"]
    imgui.text(f"uv ({u:.4f}, {v:.4f})")
    for name, key in (("N'", "normal"), ("L", "light"), ("V", "view"), ("H", "half")):
        a, b, c = ts[key]
        imgui.text(f"{name:<3}({a:+.3f}, {b:+.3f}, {c:+.3f}) tangent space")
    imgui.text(f"N'.L {lighting['n_dot_l']:.3f}  N'.H {lighting['n_dot_h']:.3f}  K_shi {lighting['shininess']:g}  "
               f"lit {lighting['lit']:.2f}")
    normal_map = shading.get("normal_map")
    if normal_map is not None:
        imgui.text("texel (" + ", ".join(f"{t:.3f}" for t in normal_map["texel"][:3]) + ")")
        imgui.text("  -> n (" + ", ".join(f"{t:+.3f}" for t in normal_map["decoded"]) + ")")
    _terms(data)
    march = data.get("march")
    if march is not None and march["samples"]:
        kinds: dict[str, int] = {}
        for s in march["samples"]:
            kinds[s["kind"]] = kinds.get(s["kind"], 0) + 1
        imgui.text("march: " + ", ".join(f"{n} {k}" for k, n in kinds.items()))
        hit = march["hit"]["uv"]
        imgui.text(f"hit ({hit[0]:.4f}, {hit[1]:.4f}) at e = {march['hit']['elevation']:.4f}")
        if march["truth"] is not None:
            imgui.text(f"true intersection: {march['truth']['hit_error_texels']:.3f} texels away")
        if march.get("shadow"):
            imgui.text(f"shadow ({march['shadow']['kind']}): {len(march['shadow']['samples'])} samples")
        if explain.levels:
            width = imgui.get_content_region_avail().x
            corner = imgui.get_cursor_screen_pos()
            draw_cut(imgui.get_window_draw_list(), (corner.x, corner.y, width, 150.0), data, explain.levels)
            imgui.dummy(_v(width, 150.0))
