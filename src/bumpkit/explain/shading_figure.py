"""``shading.png``: what the shading computed at the pixel, drawn.

Four panels: the surface around the pixel, zoomed, with the eye-space tangent frame
(T, B, N), the shading normal N' and the light, view and half vectors as arrows projected
by the scene's camera (so foreshortening shows: a vector towards the eye is short); the
tangent plane seen from above, with L, V, H and N' in tangent space (x along T, y along B,
the rim is the horizon); the Blinn-Phong terms as bars per channel next to their sum and
the rendered pixel; and the numbers (normal-map texel and its decode, the dot products).
"""

from __future__ import annotations

import numpy as np

from bumpkit.explain.drawing import COLOURS, GRID, INK, MUTED, arrow, as_array, canvas, font, paste, title
from bumpkit.text_drawing import wrap as _wrap

PANEL = 330
CROP = 12      # pixels each side of the explained one
ZOOM = 12      # screen pixels per frame pixel in the zoomed view
ARROW = 120.0  # zoomed pixels for a unit vector across the view
BAR = 140.0    # pixels for the bars' full scale


def _over_white(picture: np.ndarray) -> np.ndarray:
    rgb = picture[..., :3].astype(np.float64)
    a = picture[..., 3:4].astype(np.float64) / 255.0
    return np.round(rgb * a + 255.0 * (1.0 - a)).astype(np.uint8)


def zoomed(picture: np.ndarray, pixel: tuple[int, int]) -> np.ndarray:
    """The frame around ``pixel``, CROP pixels each side, ZOOM times larger (white outside the frame)."""
    x, row = pixel
    side = 2 * CROP + 1
    out = np.full((side, side, 3), 255, np.uint8)
    h, w = picture.shape[:2]
    r0, c0 = row - CROP, x - CROP
    rows = slice(max(r0, 0), min(r0 + side, h))
    cols = slice(max(c0, 0), min(c0 + side, w))
    out[rows.start - r0:rows.stop - r0, cols.start - c0:cols.stop - c0] = _over_white(picture[rows, cols])
    return np.repeat(np.repeat(out, ZOOM, axis=0), ZOOM, axis=1)


def screen_point(projection: np.ndarray, size: tuple[int, int], q) -> np.ndarray:
    """Eye-space point -> (x, row) in frame pixels (row 0 = top)."""
    c = projection @ np.append(np.asarray(q, np.float64), 1.0)
    ndc = c[:3] / c[3]
    return np.array([(ndc[0] * 0.5 + 0.5) * size[0], (0.5 - ndc[1] * 0.5) * size[1]])


def _zoom_panel(image, draw, at, picture, pixel, shading, projection, size):
    ox, oy = at
    paste(image, zoomed(picture, pixel), (ox, oy))
    centre = np.array([ox + (CROP + 0.5) * ZOOM, oy + (CROP + 0.5) * ZOOM])
    draw.rectangle((centre[0] - ZOOM / 2, centre[1] - ZOOM / 2, centre[0] + ZOOM / 2, centre[1] + ZOOM / 2), outline=INK)
    p = np.asarray(shading["eye_space"]["position"])
    base = screen_point(projection, size, p)
    delta = 1e-3 * max(abs(p[2]), 1e-3)
    per_unit = np.linalg.norm(screen_point(projection, size, p + [delta, 0.0, 0.0]) - base) / delta
    reach = ARROW / ZOOM / max(per_unit, 1e-9)
    frame, eye = shading["frame"], shading["eye_space"]
    vectors = {"T": frame["tangent_eye"], "B": frame["bitangent_eye"], "N": frame["normal_eye"], "N'": eye["normal"],
               "L": eye["light"], "V": eye["view"], "H": eye["half"]}
    small = font(12)
    for name, d in vectors.items():
        end = centre + (screen_point(projection, size, p + reach * np.asarray(d)) - base) * ZOOM
        arrow(draw, centre, end, COLOURS[name], width=3)
        draw.text((end[0] + 4, end[1] - 6), name, fill=COLOURS[name], font=small)
    y = oy + (2 * CROP + 1) * ZOOM + 4
    draw.text((ox, y), "T tangent  B bitangent  N normal  N' shading normal", fill=MUTED, font=small)
    draw.text((ox, y + 14), "L light  V view  H half (eye space, as the camera sees them)", fill=MUTED, font=small)


def _tangent_panel(draw, at, shading):
    ox, oy = at
    r = 120.0
    cx, cy = ox + PANEL / 2, oy + 20 + r
    draw.ellipse((cx - r, cy - r, cx + r, cy + r), outline=MUTED, width=2)
    draw.line((cx - r, cy, cx + r, cy), fill=GRID)
    draw.line((cx, cy - r, cx, cy + r), fill=GRID)
    small = font(12)
    draw.text((cx + r + 2, cy - 14), "x (T)", fill=COLOURS["T"], font=small)
    draw.text((cx + 4, cy - r - 14), "y (B)", fill=COLOURS["B"], font=small)
    ts = shading["tangent_space"]
    for name, key in (("L", "light"), ("V", "view"), ("H", "half"), ("N'", "normal")):
        x, y, z = ts[key]
        end = (cx + r * x, cy - r * y)
        arrow(draw, (cx, cy), end, COLOURS[name], width=3)
        draw.text((end[0] + 4, end[1] + 2), f"{name} z={z:.2f}", fill=COLOURS[name], font=small)
    draw.text((ox + 10, cy + r + 8), "tangent space from above: the rim is the horizon,", fill=MUTED, font=small)
    draw.text((ox + 10, cy + r + 22), "the centre the surface normal (0, 0, 1)", fill=MUTED, font=small)


def bar_scale(values) -> float:
    """The bars' full length: the first of 1/8, 1/4, 1/2, 1, 2, ... not below the largest value."""
    largest = max([abs(v) for v in values] + [1e-9])
    scale = 0.125
    while scale < largest:
        scale *= 2.0
    return scale


def _bars_panel(draw, at, shading, pixel_rgba8):
    ox, oy = at
    terms = shading["lighting"]["terms"]
    total = [sum(terms[t][c] for t in terms) for c in range(3)]
    rows = [("ambient", terms["ambient"]), ("diffuse", terms["diffuse"]), ("specular", terms["specular"]),
            ("sum", total), ("picture", [c / 255.0 for c in pixel_rgba8[:3]])]
    scale = bar_scale([v for _, values in rows for v in values])
    small = font(12)
    x_zero = ox + 62
    draw.text((ox, oy), f"Blinn-Phong terms (r, g, b); the line is {scale:g}", fill=INK, font=font(13))
    top = oy + 26
    draw.line((x_zero + BAR, top - 4, x_zero + BAR, top + len(rows) * 44 - 10), fill=GRID, width=1)
    for k, (name, values) in enumerate(rows):
        y = top + k * 44
        draw.text((ox, y + 8), name, fill=INK, font=small)
        for c, colour in enumerate(((210, 50, 50), (50, 160, 60), (50, 90, 210))):
            length = min(max(values[c], 0.0) / scale, 1.0) * BAR
            draw.rectangle((x_zero, y + 8 * c, x_zero + max(length, 1.0), y + 8 * c + 6), fill=colour)
        draw.text((x_zero + BAR + 8, y + 6), " ".join(f"{v:.3f}" for v in values), fill=INK, font=small)
    draw.text((ox, top + len(rows) * 44 - 4), "each term drawn by the shader itself; picture: the 8-bit pixel",
              fill=MUTED, font=small)


def _numbers_panel(image, draw, at, shading):
    ox, oy = at
    small = font(12)
    lines = []
    uv = shading["uv"]
    lines.append(f"uv shaded at ({uv['shaded_at'][0]:.4f}, {uv['shaded_at'][1]:.4f}); "
                 f"polygon ({uv['polygon'][0]:.4f}, {uv['polygon'][1]:.4f})")
    y = oy
    normal_map = shading.get("normal_map")
    if normal_map is not None:
        texel = normal_map["texel"]
        swatch = np.clip(np.round(np.asarray(texel[:3]) * 255.0), 0, 255).astype(np.uint8)
        paste(image, np.broadcast_to(swatch, (34, 34, 3)).copy(), (ox, y))
        draw.rectangle((ox, y, ox + 34, y + 34), outline=MUTED)
        draw.text((ox + 42, y), f"normal-map texel ({normal_map['format']})", fill=INK, font=small)
        draw.text((ox + 42, y + 15), "(" + ", ".join(f"{v:.3f}" for v in texel) + ")", fill=INK, font=small)
        y += 42
        lines.append("decoded n = (" + ", ".join(f"{v:.3f}" for v in normal_map["decoded"]) + ")")
        lines.append(normal_map["decode"])
    lighting = shading["lighting"]
    specular = max(lighting["n_dot_h"], 0.0) ** lighting["shininess"]
    lines += [f"N'.L = {lighting['n_dot_l']:.4f}   N'.H = {lighting['n_dot_h']:.4f}",
              f"K_shi = {lighting['shininess']:g}   max(N'.H, 0)^K_shi = {specular:.4g}",
              f"lit (self-shadow) = {lighting['lit']:.3f}   highlight mask = {lighting['specular_mask']:g}",
              "albedo (" + ", ".join(f"{v:.3f}" for v in lighting["albedo"]) + ")",
              "specular map (" + ", ".join(f"{v:.3f}" for v in lighting["specular_color"]) + ")",
              f"frame: {shading['frame']['source']}"]
    for line in lines:
        for part in _wrap(draw, line, small, PANEL - 10):
            draw.text((ox, y), part, fill=INK, font=small)
            y += 15


def shading_figure(report: dict, picture: np.ndarray, projection: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8: the figure of ``report`` (explain.json's data) over ``picture``."""
    shading = report["shading"]
    pixel = tuple(report["pixel"])
    size = tuple(report["size"])
    gap = 16
    image, draw = canvas(2 * PANEL + 3 * gap, 2 * PANEL + 3 * gap + 20)
    title(draw, f"{report['technique']} at pixel ({pixel[0]}, {pixel[1]}): the shading")
    _zoom_panel(image, draw, (gap, 34), picture, pixel, shading, projection, size)
    _tangent_panel(draw, (2 * gap + PANEL, 34), shading)
    _bars_panel(draw, (gap, 34 + PANEL + gap + 20), shading, report["picture"]["rgba8"])
    _numbers_panel(image, draw, (2 * gap + PANEL, 34 + PANEL + gap + 20), shading)
    return as_array(image)
