"""Per-frame maps of what a technique spends and how far it lands (the heat maps of
``bumpkit explain``):

* ``march_samples`` / ``shadow_samples``: height lookups the march and the shadow ray took
  at each pixel (the GPU's own count, ``output=explain``);
* ``fetches``: every texture sampling call per pixel, counted by the shader itself
  (:class:`bumpkit.bench.fetches.FetchCounter`);
* ``hit_error_texels``: the distance between the texel a technique shows and the true
  intersection of the same tangent-space ray with the level-0 height field
  (:func:`bumpkit.analysis.trace`), in texels of the height map.

Each is (H, W) with ``drawn`` (H, W) bool saying where the technique drew.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bumpkit.explain.march import height_level, height_model
from bumpkit.i18n import N_, Text

MIN_COS = 0.02
"""``HEIGHT_MIN_COS`` of ``shaders/chunks/height_field.glsl``: where the march took no
samples (a faded pixel) its ray is the view ray with this floor on v.z."""


@dataclass
class FrameMaps:
    drawn: np.ndarray
    maps: dict[str, np.ndarray] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def summary(self) -> dict:
        out = {}
        for name, values in self.maps.items():
            inside = values[self.drawn & np.isfinite(values)]
            if inside.size:
                out[name] = {"mean": float(inside.mean()), "p95": float(np.percentile(inside, 95)),
                             "max": float(inside.max()), "pixels": int(inside.size)}
        return out


def hit_errors(probe, drawn: np.ndarray) -> np.ndarray | None:
    """(H, W) hit error in texels, NaN where nothing is drawn; None without the tracer."""
    try:
        from bumpkit.analysis.height_field import HeightField
        from bumpkit.analysis.metrics import uv_error_texels
        from bumpkit.analysis.tracer import trace
    except ImportError:
        return None
    model = height_model(probe)
    uv = probe.frame("uv").astype(np.float64)
    ray = probe.frame("march_ray").astype(np.float64)
    view = probe.frame("view_ts").astype(np.float64)
    per_elevation = ray[..., :2].copy()
    unmarched = drawn & ~np.any(ray[..., :2] != 0, axis=-1)
    z = np.maximum(view[..., 2], MIN_COS)
    per_elevation[unmarched] = np.stack([view[..., 0] / z, -view[..., 1] / z], axis=-1)[unmarched]
    v = np.concatenate([per_elevation * [1.0, -1.0], np.ones_like(per_elevation[..., :1])], axis=-1)
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    heights = height_level(probe, 0)
    field_ = HeightField(heights, model.scale, model.bias)
    truth, _ = trace(field_, uv[..., 2:][drawn], v[drawn])
    errors = np.full(drawn.shape, np.nan)
    errors[drawn] = uv_error_texels(uv[..., :2][drawn], truth, (heights.shape[1], heights.shape[0]))
    return errors


def frame_maps(probe, *, fetches: bool = True, errors: bool = True) -> FrameMaps:
    """The maps for the probe's frame (module docstring)."""
    drawn = probe.frame("position_eye")[..., 3] > 0.5
    out = FrameMaps(drawn=drawn)
    march = probe.frame("march")
    model = height_model(probe)
    if model is not None:
        out.maps["march_samples"] = march[..., 0].astype(np.float64)
        if np.any(march[..., 1][drawn] > 0):
            out.maps["shadow_samples"] = march[..., 1].astype(np.float64)
    if fetches:
        from bumpkit.bench.fetches import FetchCounter

        counter = FetchCounter(probe.renderer)
        try:
            counted = counter.count(probe.scene, probe.technique, probe.params, probe.phase)
        finally:
            counter.release()
        out.maps["fetches"] = counted.counts.astype(np.float64)
    if errors and model is not None:
        found = hit_errors(probe, drawn)
        if found is None:
            out.notes.append(Text(N_("no hit-error map: the ray tracer needs numba (pip install "
                                       "'bumpkit[atlas]')")))
        else:
            out.maps["hit_error_texels"] = found
    return out
