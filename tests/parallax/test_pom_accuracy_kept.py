"""bumpkit's POM keeps its accuracy: the mean and 95th-percentile distance between the
texel it shows and the ray-traced true hit, on the bricks at three view angles, stay at or
below what they were before the march was made faster (measured with the same scene; the
tolerance is explicit)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.analysis import HeightField, decode_hit_uv, trace, uv_error_texels
from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.scenes import accuracy_scene

SIZE = (160, 120)
SCALE = 0.05
# hit error in texels of the 256 x 256 bricks (mean, p95), layers 8..32, shadows off, as the
# march measured before its rewrite in layer units (chunks/parallax_occlusion.frag.glsl)
BEFORE = {0.0: (0.03731, 0.17508), 45.0: (0.20702, 0.55209), 60.0: (0.39027, 0.92869)}
TOLERANCE = 0.01  # relative: float32 rounding may move a few knife-edge hits (measured: below 1e-5)


@pytest.fixture(scope="module")
def bricks_256():
    from bumpkit.assets.bricks import bricks
    from bumpkit.render.scene import SurfaceMaps

    m = bricks(width=256, height=256)
    return SurfaceMaps(color=m.color, height=m.height, name="bricks-256", color_wrap="repeat")


def pom_hit_error(renderer, maps, degrees: float, params: dict) -> tuple[float, float]:
    renderer.resize(SIZE)
    scene = accuracy_scene(maps, degrees)
    view = plane_view(scene, SIZE)
    truth, _ = trace(HeightField(maps.height, SCALE, -SCALE), view.uv0, view.view_ts)
    hit = decode_hit_uv(renderer.render(scene, "pom", 0.0, {**params, "output": "hit-uv"}))
    error = uv_error_texels(hit, truth, maps.height.shape[::-1])[view.covered]
    return float(error.mean()), float(np.percentile(error, 95))


@pytest.mark.parametrize("degrees", sorted(BEFORE))
def test_pom_hit_error_does_not_grow(renderer, bricks_256, degrees):
    params = {"height_scale": SCALE, "height_bias": -SCALE, "shadow": "off"}
    mean, p95 = pom_hit_error(renderer, bricks_256, degrees, params)
    before_mean, before_p95 = BEFORE[degrees]
    assert mean <= before_mean * (1 + TOLERANCE), f"mean {mean:.4f} texels, before {before_mean}"
    assert p95 <= before_p95 * (1 + TOLERANCE), f"p95 {p95:.4f} texels, before {before_p95}"
