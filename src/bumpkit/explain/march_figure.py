"""``march.png``: the parallax family's march at the pixel, drawn as cross-sections
(:mod:`bumpkit.explain.section`).

The view ray's panel shows the polygon (elevation 0), the relief volume's top and bottom,
the height field along the ray's line at the mip level the march sampled (filled) and at
level 0 (line), the ray, every sample the GPU took (the point on the ray, the surface
under it, and the gap between them, coloured by kind), the hit the technique found (ring)
and the true intersection from the ray tracer (cross); beside it the same around the hit,
enlarged, where interpolation, binary search and refinement work. The shadow ray's panel
does the same along the direction towards the light from the hit: its samples, the lowest
direction it follows, the light's direction and the horizon the samples found. Elevations
are drawn exaggerated (not to scale).
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.explain.drawing import INK, KIND_COLOURS, MUTED, Plot, as_array, canvas, cross, dashed, font, ring, title
from bumpkit.explain.section import RaySection, shadow_section, view_section

WIDTH = 980
VIEW_HEIGHT = 400
SHADOW_HEIGHT = 320
SURFACE_FILL = (222, 200, 170)
SURFACE_LINE = (120, 80, 40)
LINE_COLOURS = {"view ray": (90, 90, 100), "lowest direction marched": (90, 90, 100), "towards the light": (235, 170, 0),
                "horizon found": INK}
TRUTH = (210, 30, 30)


def _surface(draw, plot: Plot, cut: RaySection, levels: dict[int, np.ndarray], lod: int) -> None:
    x0, y0, x1, y1 = plot.box
    xs = np.linspace(plot.x_range[0], plot.x_range[1], max(int(x1 - x0), 2))
    points = [plot(x, e) for x, e in zip(xs, cut.section.profile(levels[lod], xs))]
    draw.polygon([(x0, y1)] + points + [(x1, y1)], fill=SURFACE_FILL)
    if lod != 0:
        draw.line([plot(x, e) for x, e in zip(xs, cut.section.profile(levels[0], xs))], fill=SURFACE_LINE, width=1)
    draw.line(points, fill=SURFACE_LINE, width=2)
    for elevation, name in cut.levels_of_interest:
        if plot.y_range[0] <= elevation <= plot.y_range[1]:
            a, b = plot(plot.x_range[0], elevation), plot(plot.x_range[1], elevation)
            dashed(draw, a, b, MUTED)
            draw.text((x1 - 4, a[1] - 2), name, fill=MUTED, font=font(11), anchor="rd")


def _cut(image, box, cut: RaySection, ranges, levels, lod: int) -> Plot:
    """Draw ``cut`` into ``box`` over ``ranges`` (x, y), clipped to the box."""
    plot = Plot(box, *ranges)
    small = font(11)
    every = max(1, math.ceil(len(cut.samples) / 24))
    with plot.inside(image) as draw:
        _surface(draw, plot, cut, levels, lod)
        for start, end, what in cut.lines:
            draw.line((plot(*start), plot(*end)), fill=LINE_COLOURS[what], width=1 if what == "horizon found" else 2)
        for k, s in enumerate(cut.samples):
            colour = KIND_COLOURS.get(s.kind, INK)
            at_ray, at_surface = plot(s.x, s.ray), plot(s.x, s.surface)
            draw.line((at_ray, at_surface), fill=colour, width=1)
            draw.line((at_surface[0] - 4, at_surface[1], at_surface[0] + 4, at_surface[1]), fill=colour, width=2)
            draw.ellipse((at_ray[0] - 4, at_ray[1] - 4, at_ray[0] + 4, at_ray[1] + 4), fill=colour)
            if k % every == 0:
                draw.text((at_ray[0], at_ray[1] - 6), str(k), fill=colour, font=small, anchor="md")
        if cut.hit is not None:
            ring(draw, plot(*cut.hit), 8, INK, 2)
        else:
            ring(draw, plot(*cut.start), 6, INK, 2)
        if cut.truth is not None:
            cross(draw, plot(*cut.truth), 6, TRUTH, 2)
    return plot


def _legend(draw, at, entries) -> None:
    x, y = at
    small = font(12)
    for colour, text in entries:
        draw.rectangle((x, y + 2, x + 10, y + 12), fill=colour)
        draw.text((x + 14, y), text, fill=INK, font=small)
        x += 24 + draw.textlength(text, font=small)


def _view_panel(image, draw, top: int, march: dict, cut: RaySection, levels, lod: int) -> None:
    right = WIDTH - 20 if cut.detail is None else int(WIDTH * 0.62)
    plot = _cut(image, (70, top + 50, right, top + VIEW_HEIGHT - 56), cut, (cut.x_range, cut.y_range), levels, lod)
    plot.axes(draw, "along the view ray's direction in the texture (texels)", "elevation (texture units)")
    if cut.detail is not None:
        zoom = _cut(image, (right + 60, top + 50, WIDTH - 20, top + VIEW_HEIGHT - 56), cut, cut.detail, levels, lod)
        zoom.axes(draw, "around the hit (texels)", "")
        (xa, xb), (ya, yb) = cut.detail
        draw.rectangle((plot(xa, yb), plot(xb, ya)), outline=MUTED)
    truth = march.get("truth")
    level = f"mip level {lod}" if march["lod"] >= 0 else "level 0 (texture() picks its own level)"
    error = f", hit error {truth['hit_error_texels']:.3f} texels" if truth else ""
    layers = f", {march['layers']:g} layers of {march['step']:.4g}" if march["step"] > 0 else ""
    draw.text((70, top + 6), f"view ray: {len(cut.samples)} samples{layers}, heights at {level}{error}", fill=INK,
              font=font(13))
    entries = [(KIND_COLOURS.get(k, INK), k) for k in sorted({s.kind for s in cut.samples})]
    entries += [(INK, "ring: hit found"), (TRUTH, "cross: true intersection (ray tracer)"), (SURFACE_FILL, "height field")]
    _legend(draw, (70, top + VIEW_HEIGHT - 22), entries)


def _shadow_panel(image, draw, top: int, shadow: dict, cut: RaySection, levels, lod: int) -> None:
    plot = _cut(image, (70, top + 50, WIDTH - 20, top + SHADOW_HEIGHT - 56), cut, (cut.x_range, cut.y_range), levels, lod)
    plot.axes(draw, "distance towards the light in the texture (texels)", "elevation")
    alpha = math.degrees(math.atan(shadow["horizon"]))
    draw.text((70, top + 6), f"shadow ray ({shadow['kind']}): {len(cut.samples)} samples; light "
                             f"{math.degrees(shadow['theta']):.1f} deg above the plane, radius "
                             f"{math.degrees(shadow['radius']):.1f} deg; horizon {alpha:.1f} deg", fill=INK, font=font(13))
    entries = [(LINE_COLOURS[what], what) for _, _, what in cut.lines] + [(KIND_COLOURS["layer"], "samples")]
    _legend(draw, (70, top + SHADOW_HEIGHT - 22), entries)


def march_figure(report: dict, levels: dict[int, np.ndarray]) -> np.ndarray:
    """(H, W, 3) uint8 for ``report`` (explain.json's data); ``levels``: the height texels by
    mip level (0 and the march's)."""
    march = report["march"]
    lod = int(march["lod"]) if march["lod"] >= 0 else 0
    lod = lod if lod in levels else 0
    size = (levels[0].shape[1], levels[0].shape[0])
    shadow = march.get("shadow")
    image, draw = canvas(WIDTH, 30 + VIEW_HEIGHT + (SHADOW_HEIGHT if shadow else 0))
    pixel = report["pixel"]
    title(draw, f"{report['technique']} at pixel ({pixel[0]}, {pixel[1]}): the march")
    _view_panel(image, draw, 30, march, view_section(march, report["shading"]["uv"]["polygon"], size), levels, lod)
    if shadow:
        _shadow_panel(image, draw, 30 + VIEW_HEIGHT, shadow, shadow_section(march, size), levels, lod)
    return as_array(image)
