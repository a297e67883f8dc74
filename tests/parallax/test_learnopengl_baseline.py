"""The benchmark's baseline (``pom-learnopengl``) is the LearnOpenGL tutorial's algorithm:
its hits, its discarded pixels and its shaded colours against that algorithm evaluated
again in numpy, pixel by pixel, from the tutorial's description (layers by |v.z|, depth
1 - h, the march from the polygon's own uv, the last two layers interpolated)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.analysis import decode_hit_uv
from bumpkit.analysis.height_field import bilinear
from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.reference import shade
from bumpkit.analysis.scenes import accuracy_scene
from bumpkit.render.uniforms import technique_uniforms
from bumpkit.techniques import get_technique

from .scenes import SIZE, TEXELS, column_maps, column_scene, interior, ramp_heights

MAGNIFIED = (192, 144)  # every height lookup magnified: texture() reads level 0

SCALE = 0.1


def learnopengl_hits(heights, scale, uv0, view, *, min_layers=8.0, max_layers=32.0):
    """The tutorial's march for every pixel at once (numpy, float64); uv0 (..., 2), view
    (..., 3) unit tangent space; tangent-space y runs against t (bumpkit's frame)."""
    def depth_at(uv):
        return 1.0 - bilinear(heights, uv[..., 0], uv[..., 1])

    layers = max_layers + (min_layers - max_layers) * np.abs(view[..., 2])
    layer_depth = 1.0 / layers
    delta = np.stack([view[..., 0], -view[..., 1]], axis=-1) / view[..., 2:3] * scale / layers[..., None]
    uv = np.array(uv0, np.float64)
    depth = np.zeros(layers.shape)
    map_depth = depth_at(uv)
    going = depth < map_depth
    while going.any():
        uv[going] -= delta[going]
        map_depth[going] = depth_at(uv[going])
        depth[going] += layer_depth[going]
        going &= depth < map_depth
    previous = uv + delta
    after = map_depth - depth
    before = depth_at(previous) - depth + layer_depth
    w = (after / (after - before))[..., None]
    return previous * w + uv * (1.0 - w)


@pytest.mark.parametrize("degrees", [0.0, 35.0, 60.0])
def test_hits_and_colours_are_the_tutorials_algorithm(renderer, degrees):
    # between 0.05 and 0.95: no ray ends on the bottom, where float32 and float64 layer
    # sums (1 / layers is not exact) may stop one layer apart
    heights = ramp_heights(slope=0.9)
    scene = column_scene(heights, degrees)
    view = plane_view(scene, MAGNIFIED)
    field = np.repeat(heights[:, None], TEXELS, axis=1)
    expected = learnopengl_hits(field, SCALE, view.uv0, view.view_ts)
    renderer.resize(MAGNIFIED)
    params = {"height_scale": SCALE}
    got = decode_hit_uv(renderer.render(scene, "pom-learnopengl", 0.0, {**params, "output": "hit-uv"}))
    inside = interior(view.covered)
    error = np.abs((got - expected) - np.round(got - expected))[inside] * TEXELS  # texels, the shorter way round
    assert inside.sum() > 6000
    # 16-bit hit output; float32 against float64 decides a rare layer test the other way
    assert np.mean(error.max(axis=-1) < 0.01) > 0.995 and error.max() < 0.3
    if degrees > 0.0:  # the rays do travel
        assert np.abs(expected - view.uv0)[inside].max() * TEXELS > 2.0
    # the colour at the hit: Blinn-Phong of the normal-mapped surface, as the reference shades it
    image = renderer.render(scene, "pom-learnopengl", 0.0, params)
    uniforms = technique_uniforms(get_technique("pom-learnopengl"), scene, params)
    colours = shade(scene, view, expected, np.ones(inside.shape), uniforms)
    difference = np.abs(image[..., :3].astype(int) - colours[..., :3])[inside].max(axis=-1)
    assert np.mean(difference <= 2) > 0.99 and difference.mean() < 0.5


def test_uv_outside_the_texture_is_discarded(renderer):
    """The tutorial's single quad: where the hit leaves [0, 1] the fragment is discarded."""
    heights, scale = ramp_heights(slope=0.9), 0.3
    scene = accuracy_scene(column_maps(heights), 60.0)
    view = plane_view(scene, MAGNIFIED)
    field = np.repeat(heights[:, None], TEXELS, axis=1)
    expected = learnopengl_hits(field, scale, view.uv0, view.view_ts)
    renderer.resize(MAGNIFIED)
    image = renderer.render(scene, "pom-learnopengl", 0.0, {"height_scale": scale})
    inside = interior(view.covered)
    margin = 0.02  # a hit this close to the edge may land on either side (the deep relief's layers are coarse)
    outside = np.any((expected < -margin) | (expected > 1.0 + margin), axis=-1) & inside
    kept = np.all((expected > margin) & (expected < 1.0 - margin), axis=-1) & inside
    assert outside.sum() > 100 and kept.sum() > 1000
    assert np.all(image[..., 3][outside] == 0) and np.all(image[..., 3][kept] == 255)
