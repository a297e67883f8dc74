"""``march.png``: the parallax family's march at the pixel, drawn as cross-sections.

The view ray's cross-section is the vertical plane through the ray: across, the distance
along the ray's direction in the texture (texels of the height map, 0 where the ray
crosses the polygon), up, the elevation in texture units (not to scale: the relief is
drawn exaggerated). It shows the polygon (elevation 0), the relief volume's top and
bottom, the height field along that line at the mip level the march sampled (filled) and
at level 0 (line), the ray, every sample the GPU took (the point on the ray, the surface
under it, and the gap between them, coloured by kind), the hit the technique found (ring)
and the true intersection from the ray tracer (cross). The shadow ray's cross-section does
the same along the direction towards the light from the hit: its samples, the lowest
direction it follows, the light's direction and the horizon the samples found.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.analysis.height_field import bilinear
from bumpkit.explain.drawing import (
    INK, KIND_COLOURS, MUTED, Plot, as_array, canvas, cross, dashed, font, ring, title,
)

WIDTH = 980
VIEW_HEIGHT = 400
SHADOW_HEIGHT = 320
SURFACE_FILL = (222, 200, 170)
SURFACE_LINE = (120, 80, 40)
RAY = (90, 90, 100)
LIGHT = (235, 170, 0)
TRUTH = (210, 30, 30)


def _direction(vector_uv, size) -> tuple[np.ndarray, float]:
    """Unit direction in texel space and the length in texels of ``vector_uv``."""
    v = np.asarray(vector_uv, np.float64) * size
    length = float(np.linalg.norm(v))
    return (v / length if length > 1e-12 else np.array([1.0, 0.0])), length


class Section:
    """A vertical cross-section through ``origin_uv`` along texel-space ``direction``."""

    def __init__(self, origin_uv, direction, size, model):
        self.origin = np.asarray(origin_uv, np.float64)
        self.direction = direction
        self.size = np.asarray(size, np.float64)
        self.model = model

    def x(self, uv) -> float:
        return float(((np.asarray(uv, np.float64) - self.origin) * self.size) @ self.direction)

    def profile(self, heights: np.ndarray, xs: np.ndarray) -> np.ndarray:
        uv = self.origin + xs[:, None] * self.direction / self.size
        return self.model.scale * bilinear(heights, uv[:, 0], uv[:, 1]) + self.model.bias


def _y_range(model) -> tuple[float, float]:
    scale = model.scale if model.scale > 0 else 0.01
    return model.bias - 0.1 * scale, model.top + 0.18 * scale


def _x_range(low: float, high: float, minimum: float = 16.0) -> tuple[float, float]:
    if high - low < minimum:
        middle = 0.5 * (low + high)
        low, high = middle - minimum / 2, middle + minimum / 2
    pad = 0.06 * (high - low)
    return low - pad, high + pad


def _surface(draw, plot: Plot, section: Section, levels: dict[int, np.ndarray], lod: int) -> None:
    x0, y0, x1, y1 = plot.box
    xs = np.linspace(plot.x_range[0], plot.x_range[1], int(x1 - x0))
    marched = section.profile(levels[lod], xs)
    points = [plot(x, e) for x, e in zip(xs, marched)]
    draw.polygon([(x0, y1)] + points + [(x1, y1)], fill=SURFACE_FILL)
    if lod != 0:
        base = section.profile(levels[0], xs)
        draw.line([plot(x, e) for x, e in zip(xs, base)], fill=SURFACE_LINE, width=1)
    draw.line(points, fill=SURFACE_LINE, width=2)
    model = section.model
    lines: dict[float, list[str]] = {}
    for elevation, name in ((model.top, "top of the relief"), (0.0, "polygon"), (model.bias, "bottom (h = 0)")):
        lines.setdefault(round(elevation, 9), []).append(name)
    for elevation, names in lines.items():
        if plot.y_range[0] <= elevation <= plot.y_range[1]:
            a, b = plot(plot.x_range[0], elevation), plot(plot.x_range[1], elevation)
            dashed(draw, a, b, MUTED)
            draw.text((x1 - 4, a[1] - 2), " = ".join(names), fill=MUTED, font=font(11), anchor="rd")


def _samples(draw, plot: Plot, section: Section, samples: list[dict]) -> None:
    small = font(11)
    every = max(1, math.ceil(len(samples) / 24))
    for k, sample in enumerate(samples):
        colour = KIND_COLOURS.get(sample.get("kind", "layer"), INK)
        px = section.x(sample["uv"])
        at_ray, at_surface = plot(px, sample["ray"]), plot(px, sample["surface"])
        draw.line((at_ray, at_surface), fill=colour, width=1)
        draw.line((at_surface[0] - 4, at_surface[1], at_surface[0] + 4, at_surface[1]), fill=colour, width=2)
        draw.ellipse((at_ray[0] - 4, at_ray[1] - 4, at_ray[0] + 4, at_ray[1] + 4), fill=colour)
        if k % every == 0:
            draw.text((at_ray[0], at_ray[1] - 6), str(k), fill=colour, font=small, anchor="md")


def _legend(draw, at, entries) -> None:
    x, y = at
    small = font(12)
    for colour, text in entries:
        draw.rectangle((x, y + 2, x + 10, y + 12), fill=colour)
        draw.text((x + 14, y), text, fill=INK, font=small)
        x += 24 + draw.textlength(text, font=small)


def _bracket(samples: list[dict]) -> list[dict]:
    """The samples from the last one of the linear search above the surface on: where
    interpolation, binary search and refinement work (empty for a one-sample march)."""
    layers = [k for k, s in enumerate(samples) if s.get("kind") == "layer"]
    if not layers:
        return []
    first = max(layers[-1] - 1, 0)
    return samples[first:] if len(samples) - first >= 2 else []


def _ray_plot(image, box, section, x_range, y_range, march, levels, lod, per_texel) -> Plot:
    model = section.model
    plot = Plot(box, x_range, y_range)
    with plot.inside(image) as draw:
        _surface(draw, plot, section, levels, lod)
        above = model.top + 0.15 * max(model.scale, 0.01)
        draw.line((plot(-above * per_texel, above), plot(-model.bias * per_texel, model.bias)), fill=RAY, width=2)
        _samples(draw, plot, section, march["samples"])
        hit = march["hit"]
        ring(draw, plot(section.x(hit["uv"]), hit["elevation"]), 8, INK, 2)
        truth = march.get("truth")
        if truth:
            cross(draw, plot(section.x(truth["uv"]), truth["elevation"]), 6, TRUTH, 2)
    return plot


def _view_panel(image, draw, top: int, march: dict, uv0, levels, model, lod: int) -> None:
    size = (levels[0].shape[1], levels[0].shape[0])
    direction, per_texel = _direction(march["uv_per_elevation"], size)
    direction = -direction  # the ray descends from left to right
    section = Section(uv0, direction, size, model)
    samples = march["samples"]
    xs = [-model.top * per_texel, -model.bias * per_texel] + [section.x(s["uv"]) for s in samples]
    truth = march.get("truth")
    if truth:
        xs.append(section.x(truth["uv"]))
    detail = _bracket(samples)
    right = WIDTH - 20 if not detail else int(WIDTH * 0.62)
    plot = _ray_plot(image, (70, top + 50, right, top + VIEW_HEIGHT - 56), section, _x_range(min(xs), max(xs)),
                     _y_range(model), march, levels, lod, per_texel)
    plot.axes(draw, "along the view ray's direction in the texture (texels)", "elevation (texture units)")
    if detail:
        points = [(section.x(s["uv"]), s["ray"]) for s in detail] + [(section.x(s["uv"]), s["surface"]) for s in detail]
        points.append((section.x(march["hit"]["uv"]), march["hit"]["elevation"]))
        if truth:
            points.append((section.x(truth["uv"]), truth["elevation"]))
        px, py = zip(*points)
        x_pad, y_pad = 0.15 * (max(px) - min(px)) + 1e-3, 0.15 * (max(py) - min(py)) + 1e-6
        zoom = _ray_plot(image, (right + 60, top + 50, WIDTH - 20, top + VIEW_HEIGHT - 56), section,
                         (min(px) - x_pad, max(px) + x_pad), (min(py) - y_pad, max(py) + y_pad), march, levels, lod,
                         per_texel)
        zoom.axes(draw, "around the hit (texels)", "")
        draw.rectangle((plot(min(px) - x_pad, max(py) + y_pad), plot(max(px) + x_pad, min(py) - y_pad)), outline=MUTED)
    level = f"mip level {lod}" if march["lod"] >= 0 else "level 0 (texture() picks its own level)"
    error = f", hit error {truth['hit_error_texels']:.3f} texels" if truth else ""
    layers = f", {march['layers']:g} layers of {march['step']:.4g}" if march["step"] > 0 else ""
    draw.text((70, top + 6), f"view ray: {len(samples)} samples{layers}, heights at {level}{error}", fill=INK, font=font(13))
    kinds = sorted({s.get("kind", "layer") for s in samples})
    entries = [(KIND_COLOURS.get(k, INK), k) for k in kinds]
    entries += [(INK, "ring: hit found"), (TRUTH, "cross: true intersection (ray tracer)"), (SURFACE_FILL, "height field")]
    _legend(draw, (70, top + VIEW_HEIGHT - 22), entries)


def _shadow_panel(image, draw, top: int, shadow: dict, march: dict, levels, model, lod: int) -> None:
    size = (levels[0].shape[1], levels[0].shape[0])
    direction, per_unit = _direction(shadow["across"], size)
    origin = march["hit"]["uv"]
    section = Section(origin, direction, size, model)
    start = shadow["start"]
    rise = max(model.top - start, 0.0)
    reach = rise * shadow["run_per_rise"] * per_unit
    xs = [0.0, reach] + [section.x(s["uv"]) for s in shadow["samples"]]
    plot = Plot((70, top + 50, WIDTH - 20, top + SHADOW_HEIGHT - 56), _x_range(min(xs), max(xs), 8.0), _y_range(model))
    end = plot.x_range[1]
    with plot.inside(image) as inner:
        _surface(inner, plot, section, levels, lod)

        def line(slope, colour, width=2):
            inner.line((plot(0.0, start), plot(end, start + slope * end / max(per_unit, 1e-12))), fill=colour, width=width)

        if shadow["run_per_rise"] > 0:
            line(1.0 / shadow["run_per_rise"], RAY)
        line(math.tan(shadow["theta"]), LIGHT)
        line(shadow["horizon"], INK, 1)
        _samples(inner, plot, section, [{"kind": "layer", **s} for s in shadow["samples"]])
        ring(inner, plot(0.0, start), 6, INK, 2)
    plot.axes(draw, "distance towards the light in the texture (texels)", "elevation")
    alpha = math.degrees(math.atan(shadow["horizon"]))
    draw.text((70, top + 6), f"shadow ray ({shadow['kind']}): {len(shadow['samples'])} samples; light "
                             f"{math.degrees(shadow['theta']):.1f} deg above the plane, radius "
                             f"{math.degrees(shadow['radius']):.1f} deg; horizon {alpha:.1f} deg",
              fill=INK, font=font(13))
    _legend(draw, (70, top + SHADOW_HEIGHT - 22), [(RAY, "lowest direction marched"), (LIGHT, "towards the light"),
                                                   (INK, "horizon found"), (KIND_COLOURS["layer"], "samples")])


def march_figure(report: dict, levels: dict[int, np.ndarray], model) -> np.ndarray:
    """(H, W, 3) uint8 for ``report`` (explain.json's data); ``levels``: height texels by
    mip level (0 and the march's), ``model``: the technique's HeightModel."""
    march = report["march"]
    lod = int(march["lod"]) if march["lod"] >= 0 else 0
    lod = lod if lod in levels else 0
    shadow = march.get("shadow")
    height = 30 + VIEW_HEIGHT + (SHADOW_HEIGHT if shadow else 0)
    image, draw = canvas(WIDTH, height)
    pixel = report["pixel"]
    title(draw, f"{report['technique']} at pixel ({pixel[0]}, {pixel[1]}): the march")
    _view_panel(image, draw, 30, march, report["shading"]["uv"]["polygon"], levels, model, lod)
    if shadow:
        _shadow_panel(image, draw, 30 + VIEW_HEIGHT, shadow, march, levels, model, lod)
    return as_array(image)
