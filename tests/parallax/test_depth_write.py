"""Relief depth write (pixel depth offset, docs/lecture/07-relief-mapping.md): a relief plane whose
surface lies height_scale below the polygon (h = 0 everywhere) and a polygon crossing it
at 50 degrees meet where the crossing polygon meets the plane z = -height_scale * 2.2,
not where it meets the polygon z = 0; and the depth buffer holds the relief's depth."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.scenes import PLANE_SIZE, accuracy_scene, tangent_plane
from bumpkit.render.scene import SceneObject, SurfaceMaps

from .scenes import SIZE, TEXELS, column_maps, interior

TILT = math.radians(50.0)
SCALE = 0.1


def crossing_scene():
    m = np.identity(4)
    c, s = math.cos(TILT), math.sin(TILT)
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, -s, s, c
    grey = SurfaceMaps(color=np.ones((4, 4, 4), np.float32), height=np.zeros((4, 4), np.float32))
    crossing = SceneObject(mesh=tangent_plane(1.4), maps=grey, technique="phong", model=tuple(m.ravel()))
    blue = column_maps(np.zeros(TEXELS, np.float32), albedo=(0.1, 0.2, 0.9, 1.0))
    return replace(accuracy_scene(blue, 0.0), extras=(crossing,))


def window(scene, point):
    clip = scene.camera.projection(SIZE[0] / SIZE[1]) @ scene.camera.view() @ np.r_[point, 1.0]
    ndc = clip[:3] / clip[3]
    return (1.0 - ndc[1]) / 2.0 * SIZE[1], 0.5 * ndc[2] + 0.5


@pytest.mark.parametrize("technique", ["relief", "pom"])
@pytest.mark.parametrize("depth_write", ["on", "off"])
def test_relief_meets_a_crossing_polygon_where_the_surfaces_do(renderer, technique, depth_write):
    scene = crossing_scene()
    renderer.resize(SIZE)
    image = renderer.render(scene, technique, 0.0,
                            {"height_scale": SCALE, "height_bias": -SCALE, "depth_write": depth_write, "shadow": "off"})
    depth = renderer.read_depth()
    z = -SCALE * PLANE_SIZE if depth_write == "on" else 0.0
    # the crossing polygon's points are (x, b cos, b sin): it meets the plane z at b = z / sin
    row, _ = window(scene, np.array([0.0, z / math.tan(TILT), z]))
    crossing = (image[..., 2].astype(int) - image[..., 0]) < 40  # grey, not blue
    rows = np.arange(SIZE[1])
    for column in range(30, 66, 5):
        seen = crossing[:, column] & (rows > 20) & (rows < 60)
        last = rows[seen].max()
        assert last + 0.5 < row + 1.0 and last + 1.5 > row - 1.0  # the boundary within a pixel
    if depth_write == "on":
        # every relief pixel holds the depth of the plane z = -0.22 along its ray
        view = plane_view(scene, SIZE)
        relief = interior(view.covered) & ~crossing
        plane_z = (scene.camera.view() @ [0.0, 0.0, z, 1.0])[2]  # eye space
        hit = view.direction * (plane_z / view.direction[..., 2])[..., None]
        projection = scene.camera.projection(SIZE[0] / SIZE[1])
        clip = np.c_[hit[relief], np.ones(relief.sum())] @ projection.T
        ndc_z = clip[:, 2] / clip[:, 3]
        np.testing.assert_allclose(depth[relief], 0.5 * ndc_z + 0.5, atol=2e-5)
