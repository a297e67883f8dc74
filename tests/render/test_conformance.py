"""The Khronos conformance models (tests/data/conformance, copied from ../shared/conformance, CC-BY 4.0), decided by measuring
the rendered pixels: normal-mapped cells shade like real geometry, alpha modes hide the red
crosses, sampler wrap modes and UV orientation match the labels."""

from __future__ import annotations

import os
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from bumpkit.render.model_scene import model_scene

CONFORMANCE = Path(os.environ.get("BUMPKIT_CONFORMANCE", Path(__file__).resolve().parents[1] / "data" / "conformance"))
SIZE = (480, 360)

pytestmark = pytest.mark.skipif(not CONFORMANCE.is_dir(), reason="the shared conformance models are not present")


@lru_cache(maxsize=None)
def loaded(name: str):
    """(scene, technique, params) of a model, loaded once per test session."""
    return model_scene(next((CONFORMANCE / name).glob("*.glb")), aspect=SIZE[0] / SIZE[1])


def render_model(renderer, name: str, *, scene_edit=None, technique=None):
    scene, tech, params = loaded(name)
    if scene_edit is not None:
        scene = scene_edit(scene)
    renderer.resize(SIZE)
    if technique is not None:
        tech, params = technique, {"light_eye": params["light_eye"]}
    return renderer.render(scene, tech, 0.0, params).astype(np.float64) / 255.0, scene


def project(scene, point) -> tuple[float, float]:
    """Pixel (x, y from the top) of a world point, through the scene's camera."""
    aspect = SIZE[0] / SIZE[1]
    clip = scene.camera.projection(aspect) @ scene.camera.view() @ np.array([*point, 1.0])
    ndc = clip[:3] / clip[3]
    return (ndc[0] + 1) / 2 * SIZE[0], (1 - ndc[1]) / 2 * SIZE[1]


def tile(image, centre, half):
    x, y = int(round(centre[0])), int(round(centre[1]))
    return image[y - half:y + half, x - half:x + half, :3]


def best_neighbour_difference(image, centre, half, shifts):
    """The smallest mean difference between the tile at ``centre`` and the tile ``dx``
    pixels to its right, over the candidate shifts: the next cell if it looks the same."""
    reference = tile(image, centre, half)
    return min((np.abs(tile(image, (centre[0] + dx, centre[1]), half) - reference).mean(), dx) for dx in shifts)


def sphere_rows(name):
    """Centres of the geometry spheres of the dielectric block: the cell column whose
    vertices bulge furthest towards +z."""
    from bumpkit.mesh.load import load_model

    mesh = load_model(next((CONFORMANCE / name).glob("*.glb"))).meshes[0][0]
    top = mesh.positions[mesh.positions[:, 2] > 0.07]
    left = top[top[:, 0] < top[:, 0].min() + 0.2]
    rows = np.unique(np.round(left[:, 1], 1))
    return [(float(left[:, 0].mean()), float(y), 0.04) for y in rows]


@pytest.mark.parametrize("name, columns", [("NormalTangentTest", 1), ("NormalTangentMirrorTest", 3)])
def test_normal_mapped_cells_shade_like_the_geometry(renderer, name, columns):
    image, scene = render_model(renderer, name)
    flat, _ = render_model(renderer, name, technique="phong")  # the same board without its normal map
    centres = sphere_rows(name)
    assert len(centres) == 5
    x0, _ = project(scene, centres[0])
    half = int(abs(project(scene, (centres[0][0] + 0.13, 0, 0.04))[0] - x0))
    shifts = range(2 * half, 4 * half)
    for centre in centres:
        c = project(scene, centre)
        error, dx = best_neighbour_difference(image, c, half, shifts)
        baseline, _ = best_neighbour_difference(flat, c, half, shifts)
        assert error < 0.035, (centre, error)
        assert baseline > error + 0.02, "the check must be able to fail: without the normal map the cells differ"
        for k in range(2, columns + 1):  # the mirrored-UV columns further right
            further, _ = best_neighbour_difference(image, c, half, range(k * dx - 4, k * dx + 5))
            assert further < 0.035, (centre, k, further)


def red_pixels(image) -> int:
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return int(np.sum((r > 0.55) & (g < 0.3) & (b < 0.3)))


def green_pixels(image) -> int:
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return int(np.sum((g > 0.45) & (r < 0.3) & (b < 0.3)))


def test_texture_settings_cells_match_their_labels(renderer):
    image, _ = render_model(renderer, "TextureSettingsTest")
    assert red_pixels(image) < 20
    assert green_pixels(image) > 2000

    def no_mirror(scene):
        extras = tuple(replace(o, maps=replace(o.maps, color_wrap="repeat", color_wrap_t=None)) if "mirror" in
                       (o.maps.color_wrap, o.maps.color_wrap_t) else o for o in scene.extras)
        return replace(scene, extras=extras)

    wrong, _ = render_model(renderer, "TextureSettingsTest", scene_edit=no_mirror)
    assert red_pixels(wrong) > 200  # a plain repeat where mirroring belongs shows the red crosses


def test_alpha_modes_show_checks_and_hide_crosses(renderer):
    image, _ = render_model(renderer, "AlphaBlendModeTest")
    assert red_pixels(image) < 15
    assert green_pixels(image) > 30


def test_texture_coordinates_read_upright(renderer):
    image, _ = render_model(renderer, "TextureCoordinateTest")
    h, w = image.shape[:2]
    quadrant = {
        "top left": image[: h // 2, : w // 2, :3], "top right": image[: h // 2, w // 2:, :3],
        "bottom left": image[h // 2:, : w // 2, :3], "bottom right": image[h // 2:, w // 2:, :3],
    }
    hue = {}
    for key, q in quadrant.items():
        saturated = q[q.max(axis=2) - q.min(axis=2) > 0.3]  # the coloured square, not labels or checkers
        hue[key] = saturated.mean(axis=0)
    assert min(hue["top left"][:2]) > 1.3 * hue["top left"][2]                                   # yellow
    assert hue["top right"][0] > 2 * hue["top right"][1]                                         # red
    assert hue["bottom left"][2] > 2 * hue["bottom left"][0]                                     # blue
    assert hue["bottom right"][1] > 2 * hue["bottom right"][0]                                   # green
