"""Output alpha means coverage, for every preset: 0 where nothing is drawn, 1 on opaque
surfaces, the blended coverage on blended ones, and written PNGs are straight (not
premultiplied) alpha, so a picture composites the same over any background."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bumpkit.presets import build_preset_scene
from bumpkit.techniques import PRESETS, get_technique

SIZE = (160, 120)


def preset_picture(renderer, name: str, clear=None) -> np.ndarray:
    preset = PRESETS[name]
    scene = build_preset_scene(preset)
    if clear is not None:
        scene = dataclasses.replace(scene, clear_color=clear)
    return renderer.render(scene, preset.technique, preset.phase, dict(preset.params))


def _all_opaque(name: str) -> bool:
    preset = PRESETS[name]
    scene = build_preset_scene(preset)
    techniques = [get_technique(preset.technique)] + [
        get_technique(o.technique) if isinstance(o.technique, str) else o.technique for o in scene.extras]
    return all(t.blend == "opaque" for t in techniques)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_background_alpha_is_0_and_opaque_surfaces_alpha_is_1(renderer, name):
    renderer.resize(SIZE)
    picture = preset_picture(renderer, name)
    depth = renderer.read_depth()
    alpha = picture[..., 3]
    if get_technique(PRESETS[name].technique).samples == 0:
        # without multisampling the depth buffer says what was drawn
        assert (alpha[depth == 1.0] == 0).all(), "background pixels with alpha > 0"
    assert (alpha == 0).any() or (alpha == 255).all()
    if _all_opaque(name):
        partial = (alpha > 0) & (alpha < 255)
        # multisampled edges carry their coverage; everything else is 0 or 1
        allowed = 0.05 if get_technique(PRESETS[name].technique).samples else 0.0
        assert partial.mean() <= allowed, f"{partial.mean():.1%} of the pixels are partly transparent"
        if get_technique(PRESETS[name].technique).samples == 0:
            assert (alpha[depth < 1.0] == 255).all(), "opaque surfaces with alpha < 1"


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_pictures_are_straight_alpha_whatever_the_background(renderer, name):
    """Rendered over a white and over a black clear colour, the written picture is the same:
    no halo of the background at partly covered pixels."""
    renderer.resize(SIZE)
    white = preset_picture(renderer, name, (1.0, 1.0, 1.0, 0.0)).astype(int)
    black = preset_picture(renderer, name, (0.0, 0.0, 0.0, 0.0)).astype(int)
    assert np.abs(white[..., 3] - black[..., 3]).max() <= 1
    alpha = white[..., 3]
    for low, tolerance in ((128, 3), (32, 12)):
        band = alpha >= low
        if band.any():
            worst = int(np.abs(white[..., :3] - black[..., :3]).max(axis=-1)[band].max())
            # 8-bit rounding grows as 1 / alpha when the background is taken out
            assert worst <= tolerance, f"alpha >= {low}/255: colour depends on the background by {worst}/255"


def see_through_techniques() -> list[str]:
    """Every technique whose output is not simply opaque: blended or multisampled."""
    from bumpkit.techniques import CATALOGUE

    return sorted(name for name, t in CATALOGUE.items() if t.blend != "opaque" or t.samples)


# a material with partial alpha for each of them, drawn over nothing (no backdrop)
SEE_THROUGH_MATERIAL = {"alpha-blend": "planet-glass", "flipbook": "flames", "cutout-a2c": "lattice"}


@pytest.mark.parametrize("technique", see_through_techniques())
def test_see_through_techniques_over_nothing_are_straight_alpha(renderer, technique):
    from bumpkit.render import Scene
    from bumpkit.scenes.library import material, stage

    renderer.resize(SIZE)
    pictures = []
    for clear in ((1.0, 1.0, 1.0, 0.0), (0.0, 0.0, 0.0, 0.0)):
        scene = Scene(maps=material(SEE_THROUGH_MATERIAL[technique]), clear_color=clear, **stage("plane"))
        pictures.append(renderer.render(scene, technique, 0.3).astype(int))
    white, black = pictures
    alpha = white[..., 3]
    partial = (alpha > 0) & (alpha < 255)
    assert partial.sum() > 50, "nothing partly covered to check"
    assert np.abs(white[..., 3] - black[..., 3]).max() <= 1
    for low, tolerance in ((128, 3), (32, 12)):
        band = alpha >= low
        worst = int(np.abs(white[..., :3] - black[..., :3]).max(axis=-1)[band].max())
        assert worst <= tolerance, f"alpha >= {low}/255: colour depends on the background by {worst}/255"
    # composited over the clear colour again, it is the framebuffer the viewer shows
    raw = renderer.read().astype(int)  # the last render: black
    a = alpha[..., None] / 255.0
    assert np.abs(np.round(black[..., :3] * a) - raw[..., :3]).max() <= 2
