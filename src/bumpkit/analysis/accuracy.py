"""Accuracy of the parallax family against ground truth (docs/lecture/index.md#beyond-bump-mapping, §6-§9).

For a plane with a known height field seen at several angles, each technique is drawn
twice on the GPU, shaded and with ``output = hit-uv``; the numpy reference
(:func:`~bumpkit.analysis.reference.reference_image`) ray traces the truly displaced
surface. Reported per technique and angle:

* ``psnr_db``: PSNR of the shaded picture against the reference, shadows off on both
  sides, so it measures where the surface is seen, not how it is lit;
* ``hit_error_texels``: mean, 95th percentile and maximum distance between the texel a
  technique shows and the true hit, in texels of the height map;
* ``psnr_shadowed_db`` for the techniques with self-shadowing: the technique with its
  shadows (hard for relief, soft for POM) against the reference with the height field's
  hard shadow.

Bump mapping (``normal-map``) is included as the floor: its "hit" is the polygon's own
texture coordinate. Displacement is given the same surface in object units
(``scale * PLANE_SIZE``), tessellated finely or on a dense mesh.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from bumpkit.analysis.height_field import HeightField
from bumpkit.analysis.hit_uv import decode_hit_uv
from bumpkit.analysis.metrics import psnr, uv_error_texels
from bumpkit.analysis.reference import reference_image
from bumpkit.analysis.scenes import PLANE_SIZE, accuracy_scene

ANGLES = (0.0, 30.0, 45.0, 60.0, 70.0)


@dataclass(frozen=True)
class Entry:
    """One technique configuration in the report."""

    label: str
    technique: str
    params: dict = field(default_factory=dict)
    shadow: str | None = None  # the technique's shadow mode for the shadowed comparison
    segments: int = 1          # plane subdivision (displacement needs vertices)
    hit_output: bool = True    # False: the hit is the polygon's own uv (bump mapping)


def entries(height_scale: float, height_bias: float, layers: tuple[int, int] = (8, 32)) -> list[Entry]:
    """The compared configurations, at one height scale and bias."""
    height = {"height_scale": height_scale, "height_bias": height_bias}
    lay = {"pom_min_layers": float(layers[0]), "pom_max_layers": float(layers[1])}
    object_units = {"displacement_scale": height_scale * PLANE_SIZE, "displacement_bias": height_bias * PLANE_SIZE}
    return [
        Entry("bump (normal map)", "normal-map", hit_output=False),
        Entry("parallax (v.z)", "parallax", dict(height)),
        Entry("parallax (limited)", "parallax", {**height, "parallax_form": "limited"}),
        Entry("steep parallax", "steep-parallax", {**height, **lay, "shadow": "off"}, shadow="hard"),
        Entry("POM", "pom", {**height, **lay, "shadow": "off"}, shadow="soft"),
        Entry("POM + refinement", "pom", {**height, **lay, "shadow": "off", "pom_refine": "on"}, shadow="soft"),
        Entry("baseline: LearnOpenGL POM", "pom-learnopengl", {"height_scale": height_scale, **lay}),
        Entry("relief", "relief", {**height, "shadow": "off"}, shadow="hard"),
        Entry("displacement (tessellation)", "displacement", {**object_units, "tess_edge_pixels": 2.0}, segments=32),
        Entry("displacement (vertex, 256 x 256)", "displacement-vertex", dict(object_units), segments=256),
    ]


def _render(renderer, scene, technique: str, params: dict) -> np.ndarray:
    return renderer.render(scene, technique, 0.0, params)


def measure(renderer, maps, *, angles=ANGLES, height_scale: float = 0.05, height_bias: float | None = None,
            layers: tuple[int, int] = (8, 32), normal_y: str = "up",
            progress: Callable[[str], None] | None = None) -> dict:
    """Run the comparison with ``maps`` at the renderer's size; returns a JSON-ready report.

    ``height_bias`` defaults to ``-height_scale`` (h = 1 flush with the polygon), the only
    convention the LearnOpenGL baseline knows.
    """
    from bumpkit.render.uniforms import technique_uniforms
    from bumpkit.techniques import get_technique

    note = progress or (lambda _msg: None)
    bias = -height_scale if height_bias is None else height_bias
    field = HeightField(maps.height, height_scale, bias)
    size = renderer.size
    hw, hh = maps.height.shape[1], maps.height.shape[0]
    rows = []
    for degrees in angles:
        base = accuracy_scene(maps, degrees)
        tech = get_technique("normal-map")
        uniforms = technique_uniforms(tech, base, {"normal_y": normal_y})
        plain = reference_image(base, size, field, uniforms, normal_y=normal_y)
        shaded_ref = None
        for entry in entries(height_scale, bias, layers):
            note(f"{entry.label} at {degrees:g} degrees")
            scene = base if entry.segments == 1 else accuracy_scene(maps, degrees, segments=entry.segments)
            params = {**entry.params, "normal_y": normal_y}
            image = _render(renderer, scene, entry.technique, params)
            mask = plain.view.covered & (image[..., 3] == 255)
            if entry.hit_output:
                hit = decode_hit_uv(_render(renderer, scene, entry.technique, {**params, "output": "hit-uv"}))
            else:
                hit = plain.view.uv0
            error = uv_error_texels(hit, plain.hit_uv, (hw, hh))[mask]
            row = {
                "angle": degrees, "label": entry.label, "technique": entry.technique, "pixels": int(mask.sum()),
                "psnr_db": psnr(image, plain.image, mask),
                "hit_error_texels": {"mean": float(error.mean()), "p95": float(np.percentile(error, 95)),
                                     "max": float(error.max())},
            }
            if entry.shadow is not None:
                if shaded_ref is None:
                    shaded_ref = reference_image(base, size, field, uniforms, normal_y=normal_y, shadows=True)
                lit = _render(renderer, scene, entry.technique, {**params, "shadow": entry.shadow})
                row["shadow"] = entry.shadow
                row["psnr_shadowed_db"] = psnr(lit, shaded_ref.image, mask)
            rows.append(row)
    return {"size": f"{size[0]}x{size[1]}", "height_map": f"{hw}x{hh}", "height_scale": height_scale, "height_bias": bias,
            "layers": list(layers), "angles": list(angles), "rows": rows}


def format_report(report: dict) -> str:
    """The report as a plain-text table, one line per technique and angle."""
    lines = [f"accuracy against a ray-traced height field: {report['size']} pixels, {report['height_map']} height map, "
             f"scale {report['height_scale']:g}, bias {report['height_bias']:g}, layers "
             f"{report['layers'][0]}..{report['layers'][1]}",
             f"{'angle':>5}  {'technique':<34} {'PSNR dB':>8} {'hit mean':>9} {'p95':>7} {'max':>7} {'shadowed PSNR':>14}"]
    for r in report["rows"]:
        e = r["hit_error_texels"]
        shadowed = f"{r['psnr_shadowed_db']:8.2f} ({r['shadow']})" if "psnr_shadowed_db" in r else ""
        lines.append(f"{r['angle']:>5g}  {r['label']:<34} {r['psnr_db']:8.2f} {e['mean']:9.3f} {e['p95']:7.3f} "
                     f"{e['max']:7.2f} {shadowed:>14}")
    lines.append("hit errors in texels of the height map; PSNR over the plane's pixels, shadows off unless shadowed.")
    return "\n".join(lines)
