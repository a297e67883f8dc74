"""Heights outside [0, 1] (a float map from the caller's own pipeline) reach every technique
as the map clamped to SurfaceMaps' [0, 1]: the marches rely on it (POM's gap at the top of
the volume is >= 0, its loop ends at the bottom at the latest), so the clamp happens once,
on upload, for every technique that samples the height map. (A map made from the heights
refuses such a field, maps/ggsample09.py; these scenes bring their own normal map, and the
techniques write the uv they hit, which is what the heights move.)"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.techniques import CATALOGUE

from .scenes import SIZE, column_scene

# 0.5 + 2 (t - 0.5): from -0.5 to 1.5 along t, a third of the rows outside [0, 1]
WIDE = (0.5 + 2.0 * ((np.arange(64) + 0.5) / 64 - 0.5)).astype(np.float32)
PARAMS = {"height_scale": 0.1, "height_bias": -0.1, "displacement_scale": 0.1, "displacement_bias": -0.1,
          "output": "hit-uv"}
SCALES = {"height_scale", "displacement_scale"}


def height_techniques():
    for name, tech in sorted(CATALOGUE.items()):
        if SCALES & {p.name for p in tech.all_parameters()}:
            yield name


@pytest.mark.parametrize("technique", list(height_techniques()))
def test_heights_outside_the_unit_range_draw_as_the_clamped_map(renderer, technique):
    names = {p.name for p in CATALOGUE[technique].all_parameters()}
    params = {k: v for k, v in PARAMS.items() if k in names}
    wide = column_scene(WIDE, 50.0, flat_normals=True)
    assert wide.maps.height.min() < -0.4 and wide.maps.height.max() > 1.4
    clamped = replace(wide, maps=replace(wide.maps, height=np.clip(wide.maps.height, 0.0, 1.0)))
    flat = replace(wide, maps=replace(wide.maps, height=np.full_like(wide.maps.height, 0.5)))
    renderer.resize(SIZE)
    got = np.asarray(renderer.render(wide, technique, 0.0, params))
    expected = np.asarray(renderer.render(clamped, technique, 0.0, params))
    np.testing.assert_array_equal(got, expected)
    # the heights do reach the picture (else the comparison above could not fail)
    assert np.any(np.asarray(renderer.render(flat, technique, 0.0, params)) != expected)


def test_the_caller_s_map_is_not_changed(renderer):
    scene = column_scene(WIDE, 50.0, flat_normals=True)
    before = scene.maps.height.copy()
    renderer.render(scene, "pom", 0.0, {"height_scale": 0.1, "height_bias": -0.1})
    np.testing.assert_array_equal(scene.maps.height, before)
