"""Self-shadowing by the height field (docs/lecture/07-relief-mapping.md, docs/lecture/08-parallax-occlusion-mapping.md) against the analytic shadow
of a step: a plateau (h = 1, t >= 0.5) beside a floor (h = 0), lit from the plateau's
side at 40 degrees. The floor is dark exactly where the ray towards the light passes
below the plateau's top corner (the centre of its first texel), i.e. within
height_scale / tan(40 degrees) of it."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bumpkit.analysis import decode_hit_uv
from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.scenes import light_towards

from .scenes import SIZE, TEXELS, column_scene, interior, step_heights

ELEVATION = 40.0
DEEP = {"height_scale": 0.1, "height_bias": -0.1}


def lit_and_hit(renderer, scene, technique, params):
    renderer.resize(SIZE)
    hit = decode_hit_uv(renderer.render(scene, technique, 0.0, {**params, "output": "hit-uv"}))[..., 1]
    red = renderer.render(scene, technique, 0.0, params)[..., 0].astype(float)
    return red, hit


@pytest.mark.parametrize("degrees", [0.0, 35.0])
@pytest.mark.parametrize("technique, shadow", [("relief", "hard"), ("pom", "hard"), ("pom", "soft"), ("steep-parallax", "hard")])
def test_shadow_of_a_step_within_one_texel(renderer, technique, shadow, degrees):
    scene = column_scene(step_heights(), degrees, flat_normals=True)
    # the light comes from +t (tangent-space -y), ELEVATION above the plane
    light = light_towards(np.asarray(scene.base_model).reshape(4, 4), ELEVATION, -90.0)
    scene = replace(scene, light_eye=light)
    view = plane_view(scene, SIZE)
    red, hit = lit_and_hit(renderer, scene, technique, {**DEEP, "shadow": shadow})
    inside = interior(view.covered)
    lit_level, dark_level = red[inside].max(), red[inside].min()
    assert lit_level - dark_level > 50  # ambient only in the shadow: a clear difference
    dark = red < 0.5 * (lit_level + dark_level)
    corner = (TEXELS // 2 + 0.5) / TEXELS
    edge = corner - 0.1 / math.tan(math.radians(ELEVATION))
    floor = inside & (hit < (TEXELS // 2 - 0.5) / TEXELS)
    plateau = inside & (hit >= corner)
    expected = hit > edge
    wrong = floor & (dark != expected)
    assert np.all(np.abs(hit[wrong] - edge) * TEXELS <= 1.0)
    assert floor.sum() > 300 and (floor & dark).sum() > 100 and (floor & ~dark).sum() > 100
    assert not (plateau & dark).any()


def test_soft_shadow_penumbra_matches_a_round_light(renderer):
    """A light of angular radius r over the step: a floor point at distance x from the
    top corner sees the corner at alpha = atan(height_scale / x) and the fraction
    (theta + r - alpha) / (2 r) of the light above it (clamped to [0, 1])."""
    radius = 0.3
    scene = column_scene(step_heights(), 0.0, flat_normals=True)
    scene = replace(scene, light_eye=light_towards(np.asarray(scene.base_model).reshape(4, 4), ELEVATION, -90.0))
    view = plane_view(scene, SIZE)
    inside = interior(view.covered)
    lit, hit = lit_and_hit(renderer, scene, "pom", {**DEEP, "shadow": "off"})
    soft, _ = lit_and_hit(renderer, scene, "pom", {**DEEP, "shadow": "soft", "shadow_softness": radius, "shadow_steps": 64.0})
    dark = round(0.6 * 0.2 * 0.8 * 255)  # K_amb L_amb albedo: what is left in full shadow
    measured = (soft - dark) / (lit - dark)  # the light factor, per pixel
    corner = (TEXELS // 2 + 0.5) / TEXELS
    floor = inside & (hit < (TEXELS // 2 - 1.5) / TEXELS)
    x = corner - hit[floor]
    theta = math.radians(ELEVATION)
    expected = np.clip((theta + radius - np.arctan(0.1 / x)) / (2 * radius), 0.0, 1.0)
    # diffuse light scales linearly with the light factor; 8-bit steps and the samples'
    # spacing (one 64th of the run) bound the difference
    np.testing.assert_allclose(measured[floor], expected, atol=0.06)
    partial = (expected > 0.1) & (expected < 0.9)
    assert partial.sum() > 100  # a wide penumbra, on both sides of the hard edge
    edge = corner - 0.1 / math.tan(theta)
    assert (partial & (hit[floor] < edge)).any() and (partial & (hit[floor] > edge)).any()


def test_light_below_the_plane_leaves_the_field_dark(renderer):
    scene = column_scene(step_heights(), 0.0, flat_normals=True)
    scene = replace(scene, light_eye=(0.0, -1.0, -0.2))
    view = plane_view(scene, SIZE)
    red, _ = lit_and_hit(renderer, scene, "relief", {**DEEP, "shadow": "hard"})
    inside = interior(view.covered)
    ambient = round(0.6 * 0.2 * 0.8 * 255)  # K_amb L_amb albedo
    assert np.all(np.abs(red[inside] - ambient) <= 1)
