"""Heat-map pictures of explain's per-frame maps (:mod:`bumpkit.explain.frame_maps`): the
map in the ramp of the atlas's error maps (black, purple, red, orange, yellow, white) from
0 to a full scale, grey where the technique draws nothing, the explained pixel ringed, and
a legend with the scale's numbers under it."""

from __future__ import annotations

import numpy as np

from bumpkit.atlas.heatmap import OUTSIDE, STOPS
from bumpkit.explain.drawing import INK, MUTED, as_array, canvas, font, paste, ring

HIT_ERROR_FULL_SCALE = 4.0
"""Texels: one fixed scale for hit errors, so that techniques compare (white above)."""

TITLES = {
    "march_samples": ("height lookups of the march per pixel", "lookups"),
    "shadow_samples": ("height lookups of the shadow ray per pixel", "lookups"),
    "fetches": ("texture fetches per pixel (every sampling call, counted by the shader)", "fetches"),
    "hit_error_texels": ("hit error against the true intersection (ray tracer)", "texels"),
}
FILES = {"march_samples": "heat-march.png", "shadow_samples": "heat-shadow.png", "fetches": "heat-fetches.png",
         "hit_error_texels": "heat-hit-error.png"}


def ramp(values: np.ndarray, full_scale: float) -> np.ndarray:
    """(..., 3) uint8: ``values`` from 0 to ``full_scale`` along the ramp (clipped)."""
    x = np.clip(np.nan_to_num(np.asarray(values, np.float64)) / max(full_scale, 1e-12), 0.0, 1.0) * (len(STOPS) - 1)
    i = np.minimum(np.floor(x).astype(np.intp), len(STOPS) - 2)
    f = (x - i)[..., None]
    return np.round(STOPS[i] * (1.0 - f) + STOPS[i + 1] * f).astype(np.uint8)


def full_scale(name: str, values: np.ndarray, drawn: np.ndarray) -> float:
    if name == "hit_error_texels":
        return HIT_ERROR_FULL_SCALE
    inside = values[drawn]
    return float(max(inside.max(), 1.0)) if inside.size else 1.0


def heat_figure(name: str, values: np.ndarray, drawn: np.ndarray, pixel: tuple[int, int]) -> np.ndarray:
    """(H', W', 3) uint8: the map ``name`` with its title and legend."""
    h, w = values.shape
    scale = full_scale(name, values, drawn)
    pixels = ramp(values, scale)
    pixels[~drawn] = OUTSIDE
    heading, unit = TITLES[name]
    image, draw = canvas(max(w, 360) + 20, h + 92)
    draw.text((10, 6), heading, fill=INK, font=font(13))
    paste(image, pixels, (10, 26))
    ring(draw, (10 + pixel[0] + 0.5, 26 + pixel[1] + 0.5), 6, (0, 200, 255), 2)
    bar_w = min(w, 300)
    legend = ramp(np.repeat(np.linspace(0.0, scale, bar_w)[None, :], 10, axis=0), scale)
    paste(image, legend, (10, h + 34))
    small = font(12)
    draw.text((10, h + 48), "0", fill=MUTED, font=small)
    top = f"{scale:g}{'+' if name == 'hit_error_texels' else ''} {unit}"
    draw.text((10 + bar_w, h + 48), top, fill=MUTED, font=small, anchor="ra")
    inside = values[drawn & np.isfinite(values)]
    if inside.size:
        draw.text((10, h + 66), f"mean {inside.mean():.3g}, max {inside.max():.3g} over {inside.size} pixels; "
                                "grey: not drawn", fill=INK, font=small)
    return as_array(image)
