"""The geometry of explain's cross-sections, for the Pillow figure (``march.png``) and the
viewer's live overlay alike: where the height field, the rays, the samples and the hits lie
in a vertical plane through the ray.

Across: the distance in texels of the height map from the ray's start along its direction
in the texture (the view ray's crosses the polygon at 0 and descends to the right; the
shadow ray starts at the hit). Up: the elevation in texture units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bumpkit.analysis.height_field import bilinear

Point = tuple[float, float]


def direction_of(vector_uv, size) -> tuple[np.ndarray, float]:
    """Unit direction in texel space and the length in texels of ``vector_uv``."""
    v = np.asarray(vector_uv, np.float64) * np.asarray(size, np.float64)
    length = float(np.linalg.norm(v))
    return (v / length if length > 1e-12 else np.array([1.0, 0.0])), length


@dataclass(frozen=True)
class Section:
    """The vertical plane through ``origin`` (uv) along the texel-space unit ``direction``."""

    origin: np.ndarray
    direction: np.ndarray
    size: tuple[int, int]  # (W, H) texels of level 0
    scale: float
    bias: float

    def x(self, uv) -> float:
        return float(((np.asarray(uv, np.float64) - self.origin) * self.size) @ self.direction)

    def profile(self, heights: np.ndarray, xs: np.ndarray) -> np.ndarray:
        """Elevations of ``heights`` (any mip level: sampled by uv) at positions ``xs``."""
        uv = self.origin + np.asarray(xs, np.float64)[:, None] * self.direction / np.asarray(self.size, np.float64)
        return self.scale * bilinear(heights, uv[:, 0], uv[:, 1]) + self.bias


@dataclass(frozen=True)
class Sample:
    x: float
    ray: float
    surface: float
    kind: str


@dataclass
class RaySection:
    section: Section
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    lines: list[tuple[Point, Point, str]]  # the rays: (start, end, what)
    samples: list[Sample]
    start: Point                           # where the ray starts: the polygon's point, the shadow's origin
    hit: Point | None = None
    truth: Point | None = None
    detail: tuple[tuple[float, float], tuple[float, float]] | None = None  # ranges around the hit
    levels_of_interest: list[tuple[float, str]] = field(default_factory=list)  # horizontal lines


def y_range(scale: float, bias: float) -> tuple[float, float]:
    span = scale if scale > 0 else 0.01
    return bias - 0.1 * span, scale + bias + 0.18 * span


def x_range(low: float, high: float, minimum: float = 16.0) -> tuple[float, float]:
    if high - low < minimum:
        middle = 0.5 * (low + high)
        low, high = middle - minimum / 2, middle + minimum / 2
    pad = 0.06 * (high - low)
    return low - pad, high + pad


def _levels(scale: float, bias: float) -> list[tuple[float, str]]:
    named: dict[float, list[str]] = {}
    for elevation, name in ((scale + bias, "top of the relief"), (0.0, "polygon"), (bias, "bottom (h = 0)")):
        named.setdefault(round(elevation, 9), []).append(name)
    return [(e, " = ".join(names)) for e, names in named.items()]


def _bracket(samples: list[dict]) -> list[dict]:
    """The samples from the last one of the linear search above the surface on: where
    interpolation, binary search and refinement work (empty for a one-sample march)."""
    layers = [k for k, s in enumerate(samples) if s.get("kind") == "layer"]
    if not layers:
        return []
    first = max(layers[-1] - 1, 0)
    return samples[first:] if len(samples) - first >= 2 else []


def view_section(march: dict, polygon_uv, size: tuple[int, int]) -> RaySection:
    """The view ray's cross-section from explain.json's ``march`` (module docstring)."""
    scale, bias = march["height_scale"], march["height_bias"]
    top = scale + bias
    direction, per_texel = direction_of(march["uv_per_elevation"], size)
    section = Section(np.asarray(polygon_uv, np.float64), -direction, size, scale, bias)
    samples = [Sample(section.x(s["uv"]), s["ray"], s["surface"], s.get("kind", "layer")) for s in march["samples"]]
    hit = (section.x(march["hit"]["uv"]), march["hit"]["elevation"])
    truth = march.get("truth")
    truth_point = (section.x(truth["uv"]), truth["elevation"]) if truth else None
    xs = [-top * per_texel, -bias * per_texel, hit[0]] + [s.x for s in samples] + ([truth_point[0]] if truth else [])
    above = top + 0.15 * max(scale, 0.01)
    out = RaySection(section, x_range(min(xs), max(xs)), y_range(scale, bias),
                     [((-above * per_texel, above), (-bias * per_texel, bias), "view ray")], samples, (0.0, 0.0),
                     hit, truth_point, levels_of_interest=_levels(scale, bias))
    bracket = _bracket(march["samples"])
    if bracket:
        points = [(section.x(s["uv"]), s["ray"]) for s in bracket] + [(section.x(s["uv"]), s["surface"]) for s in bracket]
        points.append(hit)
        if truth_point:
            points.append(truth_point)
        px, py = zip(*points)
        x_pad, y_pad = 0.15 * (max(px) - min(px)) + 1e-3, 0.15 * (max(py) - min(py)) + 1e-6
        out.detail = ((min(px) - x_pad, max(px) + x_pad), (min(py) - y_pad, max(py) + y_pad))
    return out


def shadow_section(march: dict, size: tuple[int, int]) -> RaySection:
    """The shadow ray's cross-section: from the hit towards the light."""
    shadow = march["shadow"]
    scale, bias = march["height_scale"], march["height_bias"]
    direction, per_unit = direction_of(shadow["across"], size)
    origin = march["hit"]["uv"]
    section = Section(np.asarray(origin, np.float64), direction, size, scale, bias)
    start = shadow["start"]
    rise = max(scale + bias - start, 0.0)
    samples = [Sample(section.x(s["uv"]), s["ray"], s["surface"], "layer") for s in shadow["samples"]]
    reach = rise * shadow["run_per_rise"] * per_unit
    xr = x_range(min([0.0] + [s.x for s in samples]), max([reach] + [s.x for s in samples]), 8.0)
    end = xr[1]

    def line(slope: float, what: str):  # slope: elevation per uv unit of distance
        return (0.0, start), (end, start + slope * end / max(per_unit, 1e-12)), what

    lines = []
    if shadow["run_per_rise"] > 0:
        lines.append(line(1.0 / shadow["run_per_rise"], "lowest direction marched"))
    lines.append(line(math.tan(shadow["theta"]), "towards the light"))
    lines.append(line(shadow["horizon"], "horizon found"))
    return RaySection(section, xr, y_range(scale, bias), lines, samples, (0.0, start),
                      levels_of_interest=_levels(scale, bias))
