"""Displacement mapping (docs/lecture/09-displacement-mapping.md): real geometry moves, so the silhouette
changes; tessellation follows the screen size and leaves no cracks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.scenes import accuracy_scene
from bumpkit.mesh import ggsample09_sphere
from bumpkit.render import Scene
from bumpkit.render.uniforms import technique_uniforms
from bumpkit.render.scene import SurfaceMaps
from bumpkit.techniques import get_technique

from .scenes import interior

SIZE = (96, 72)
ONES = SurfaceMaps(color=np.ones((8, 8, 4), np.float32), height=np.ones((8, 8), np.float32))


def silhouette_radius_px(radius: float) -> float:
    """Apparent radius of a sphere at the ggsample09 camera's distance 5 (fovy 0.5 rad)."""
    return math.tan(math.asin(radius / 5.0)) / math.tan(0.25) * SIZE[1] / 2.0


@pytest.mark.parametrize("technique, mesh, radius", [
    ("normal-map", ggsample09_sphere(), 1.0),
    ("displacement", ggsample09_sphere(), 1.2),
    ("displacement-vertex", ggsample09_sphere(128, 64), 1.2),
])
def test_displacement_changes_the_silhouette(renderer, technique, mesh, radius):
    renderer.resize(SIZE)
    image = renderer.render(Scene(mesh=mesh, maps=ONES), technique, 0.0, {"displacement_scale": 0.2} if radius > 1 else {})
    measured = math.sqrt((image[..., 3] > 0).sum() / math.pi)
    assert measured == pytest.approx(silhouette_radius_px(radius), abs=0.5)


def test_displaced_silhouette_follows_the_height(renderer):
    """At phase 0 the sphere's left limb is s = 0.5 and its right limb s = 0 (the seam):
    heights 1 for s in [0.25, 0.75) and 0 elsewhere bulge the left side only."""
    height = np.zeros((8, 16), np.float32)
    height[:, 4:12] = 1.0
    maps = SurfaceMaps(color=np.ones((8, 16, 4), np.float32), height=height)
    renderer.resize(SIZE)
    image = renderer.render(Scene(mesh=ggsample09_sphere(), maps=maps), "displacement", 0.0, {"displacement_scale": 0.2})
    row = image[SIZE[1] // 2, :, 3] > 0
    columns = np.nonzero(row)[0]
    centre = SIZE[0] / 2.0
    left, right = centre - columns.min(), columns.max() + 1 - centre
    assert left == pytest.approx(silhouette_radius_px(1.2), abs=1.0)
    assert right == pytest.approx(silhouette_radius_px(1.0), abs=1.0)


def test_tessellation_follows_the_screen_size(renderer):
    scene = Scene(mesh=ggsample09_sphere(16, 8), maps=ONES)
    tech = get_technique("displacement")
    program = renderer.programs.get(tech.recipe(scene, {}))
    uniforms = technique_uniforms(tech, scene, {})
    counts = []
    for size in ((96, 72), (192, 144), (384, 288)):
        renderer.resize(size)
        query = renderer.ctx.query(primitives=True)
        with query:
            renderer.draw(program, scene, 0.0, uniforms, patches=True)
        counts.append(query.primitives)
    assert counts[0] > 2 * 16 * 8 * 2 / 2  # more than the 256 patches
    # edge levels grow with the size on screen, triangles with its square
    assert 3.0 < counts[2] / counts[1] < 5.0
    assert counts[1] / counts[0] > 2.5


@pytest.mark.parametrize("degrees", [0.0, 40.0, 65.0])
def test_adaptive_tessellation_leaves_no_cracks(renderer, degrees):
    """Random heights on an 8 x 8 plane whose patches get different levels (perspective):
    no background pixel shows through inside it."""
    height = np.random.default_rng(3).random((32, 32)).astype(np.float32)
    maps = SurfaceMaps(color=np.ones((8, 8, 4), np.float32), height=height)
    scene = accuracy_scene(maps, degrees, segments=8)
    size = (160, 120)
    renderer.resize(size)
    inner = interior(plane_view(scene, size).covered, 8)
    for edge in (1.0, 3.0, 8.0):
        image = renderer.render(scene, "displacement", 0.0,
                                {"displacement_scale": 0.2, "displacement_bias": -0.1, "tess_edge_pixels": edge})
        assert inner.sum() > 2000
        assert not (inner & (image[..., 3] == 0)).any()


def _floor_below_the_view(displacement_scale: float):
    """A plane lying flat (normal +y) just below the bottom of the view, heights 1: only a
    displacement of about 0.5 or more lifts its far part into the picture."""
    from dataclasses import replace

    from bumpkit.analysis.scenes import tilt_about_x

    model = np.asarray(tilt_about_x(90.0)).reshape(4, 4).copy()
    model[1, 3] = -1.7
    scene = replace(accuracy_scene(ONES, 0.0, segments=4), base_model=tuple(model.ravel()))
    return scene, {"displacement_scale": displacement_scale}


@pytest.mark.parametrize("scale, visible", [(0.0, False), (0.6, True)])
def test_patches_outside_the_view_are_culled_unless_displacement_reaches_in(renderer, scale, visible):
    scene, params = _floor_below_the_view(scale)
    tech = get_technique("displacement")
    renderer.resize(SIZE)
    program = renderer.programs.get(tech.recipe(scene, params))
    query = renderer.ctx.query(primitives=True)
    with query:
        renderer.draw(program, scene, 0.0, technique_uniforms(tech, scene, params), patches=True)
    drawn = (renderer.read()[..., 3] > 0).sum()
    if visible:
        assert drawn > 50 and query.primitives > 0
    else:
        assert drawn == 0 and query.primitives == 0  # every patch culled before tessellation
