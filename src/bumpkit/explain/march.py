"""The parallax family's march at one pixel, as the GPU took it (docs/lecture/index.md#beyond-bump-mapping, §6-§8):
each sample down the view ray and along the shadow ray, the hit, and, for comparison, the
true intersection of the same ray with the height field from bumpkit's ray tracer
(:func:`bumpkit.analysis.trace`, level 0, bisected to float64 precision).

One height model (``shaders/chunks/height_field.glsl``): the surface of uv lies at the
elevation ``e = scale h(uv) + bias``; the view ray that crosses the polygon at ``uv0`` is
at elevation e above ``uv0 + e * per_elevation``. The LearnOpenGL baseline's depth
``1 - h`` is the same model with ``bias = -scale``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HeightModel:
    scale: float
    bias: float

    @property
    def top(self) -> float:
        return self.scale + self.bias


def height_model(probe) -> HeightModel | None:
    """The technique's height model, or None for techniques without a height field march."""
    if not any(p.name == "height_scale" for p in probe.technique.parameters):
        return None
    scale = float(probe.uniforms["height_scale"])
    has_bias = any(p.name == "height_bias" for p in probe.technique.parameters)
    return HeightModel(scale, float(probe.uniforms["height_bias"]) if has_bias else -scale)


def height_texture(probe):
    textures = probe.renderer.scene_textures(probe.scene)
    return textures.get("height_map", **probe.options.get("height_map", {}))


def height_level(probe, level: int) -> np.ndarray:
    """(H, W) float32: mip level ``level`` of the height texture as the GPU holds it (the
    march samples one level; level 0 is the map itself)."""
    texture = height_texture(probe)
    level = max(int(level), 0)
    width, height = max(texture.width >> level, 1), max(texture.height >> level, 1)
    data = texture.read(level=level, alignment=1)
    return np.frombuffer(data, dtype=np.float32).reshape(height, width).copy()


def _sample(values, kinds) -> dict:
    u, v, ray, surface = (float(x) for x in values[:4])
    out = {"uv": [u, v], "ray": ray, "surface": surface, "gap": ray - surface}
    if len(values) > 4:
        out = {"kind": kinds.get(int(round(float(values[4]))), (f"kind {values[4]:g}",))[0], **out}
    return out


def view_vector(per_elevation) -> np.ndarray:
    """A unit tangent-space vector to the eye whose ray has this ``per_elevation``
    (``(v.x, -v.y) / v.z``): the tracer is given exactly the ray the march took."""
    du, dv = (float(c) for c in per_elevation)
    v = np.array([du, -dv, 1.0])
    return v / np.linalg.norm(v)


def true_hit(model: HeightModel, heights: np.ndarray, polygon_uv, per_elevation) -> tuple[list[float], float] | None:
    """(uv, elevation) of the ray's first intersection with the level-0 field, or None
    without the tracer (the ``atlas`` extra's numba)."""
    try:
        from bumpkit.analysis.height_field import HeightField
        from bumpkit.analysis.tracer import trace
    except ImportError:
        return None
    field = HeightField(heights, model.scale, model.bias)
    uv, e = trace(field, np.asarray([polygon_uv], np.float64), view_vector(per_elevation)[None])
    return [float(uv[0, 0]), float(uv[0, 1])], float(e[0])


def read_march(probe, pixel: tuple[int, int], polygon_uv) -> dict | None:
    """The march at ``pixel`` as JSON-ready data, or None for a technique without one."""
    from bumpkit.analysis.metrics import uv_error_texels
    from bumpkit.explain.groups import sample_kinds

    model = height_model(probe)
    if model is None:
        return None
    kinds = sample_kinds()
    counts = probe.at("march", pixel)
    samples, shadow_samples = int(round(float(counts[0]))), int(round(float(counts[1])))
    ray = probe.at("march_ray", pixel).astype(np.float64)
    hit = probe.at("march_hit", pixel).astype(np.float64)
    out = {
        "height_scale": model.scale, "height_bias": model.bias, "top": model.top,
        "lod": float(counts[2]), "fade": float(counts[3]),
        "uv_per_elevation": [float(ray[0]), float(ray[1])], "step": float(ray[2]), "layers": float(ray[3]),
        "samples": [_sample(s, kinds) for s in probe.samples(pixel, samples, "march_sample", "march_sample_kind")],
        "hit": {"uv": [float(hit[0]), float(hit[1])], "elevation": float(hit[2])},
        "truth": None,
    }
    heights = height_level(probe, 0)
    per_elevation = ray[:2]
    truth = true_hit(model, heights, polygon_uv, per_elevation) if samples else None
    if truth is not None:
        size = (heights.shape[1], heights.shape[0])
        error = float(uv_error_texels(np.asarray(out["hit"]["uv"]), np.asarray(truth[0]), size))
        out["truth"] = {"uv": truth[0], "elevation": truth[1], "hit_error_texels": error,
                        "source": "bumpkit.analysis.trace: the same ray against the level-0 height field, bisected"}
    defines = dict(probe.recipe.defines)
    if "HEIGHT_SHADOW_HARD" in defines or "HEIGHT_SHADOW_SOFT" in defines:
        shadow = probe.at("shadow_ray", pixel).astype(np.float64)
        light = probe.at("shadow_light", pixel).astype(np.float64)
        out["shadow"] = {
            "kind": "hard" if "HEIGHT_SHADOW_HARD" in defines else "soft",
            "theta": float(light[0]), "radius": float(light[1]), "horizon": float(light[2]), "start": float(light[3]),
            "across": [float(shadow[0]), float(shadow[1])], "run_per_rise": float(shadow[2]),
            "rise_step": float(shadow[3]),
            "samples": [_sample(s, kinds) for s in probe.samples(pixel, shadow_samples, "shadow_sample")],
        }
    return out
