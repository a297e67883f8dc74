"""The family's presets: every one names a known technique, material and stage, renders,
and differs from the picture it is compared with (the point of the comparison)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.render import Scene
from bumpkit.scenes.library import STAGES, material, stage
from bumpkit.techniques import CATALOGUE, get_preset
from bumpkit.techniques import parallax as family

NAMES = [p.name for p in family.PRESETS]
REQUIRED = {"parallax", "parallax-limits", "parallax-forms", "relief", "pom-shadows", "bump-vs-displacement", "brick-wall"}


def preset_scene(preset):
    return Scene(**stage(preset.mesh), maps=material(preset.material), normal_format=preset.normal_format)


def test_the_issues_presets_exist_and_refer_to_known_things():
    assert REQUIRED <= set(NAMES)
    for preset in family.PRESETS:
        assert preset.technique in CATALOGUE
        assert preset.mesh in STAGES
        CATALOGUE[preset.technique].resolve(preset.params)  # every parameter is the technique's own
        if preset.compare_with:
            get_preset(preset.compare_with)


@pytest.mark.parametrize("name", [n for n in NAMES if get_preset(n).compare_with])
def test_preset_differs_from_its_comparison(renderer, name):
    renderer.resize((64, 48))
    preset = get_preset(name)
    other = get_preset(preset.compare_with)
    a = renderer.render(preset_scene(preset), preset.technique, preset.phase, dict(preset.params))
    b = renderer.render(preset_scene(other), other.technique, other.phase, dict(other.params))
    covered = (a[..., 3] > 0) | (b[..., 3] > 0)
    assert covered.sum() > 300
    assert np.abs(a.astype(int) - b)[covered].mean() > 1.0


def test_wall_stage_has_a_parallax_mapped_street(renderer):
    scene = Scene(**stage("wall"), maps=material("bricks"))
    (street,) = scene.extras
    assert street.technique == "pom" and dict(street.params)["shadow"] == "soft"
    assert scene.mesh.tangents is not None and street.mesh.tangents is not None
    renderer.resize((64, 48))
    image = renderer.render(scene, "pom", 0.0, dict(get_preset("brick-wall").params))
    assert (image[..., 3] > 0).mean() > 0.5  # wall and street fill most of the frame


def test_relief_crossing_stage_meets_at_the_relief_with_depth_write(renderer):
    """The preset pair shows it: with depth write more of the (grey-white) crossing polygon
    shows, down into the mortar grooves behind the polygon's plane."""
    renderer.resize((64, 48))
    grey = []
    for p in (get_preset("relief-depth"), get_preset("relief-depth-off")):
        rgb = renderer.render(preset_scene(p), p.technique, p.phase, dict(p.params))[..., :3].astype(int)
        grey.append(((rgb.min(-1) > 140) & (rgb.max(-1) - rgb.min(-1) < 12)).sum())
    assert grey[1] > 100
    assert grey[0] > grey[1] + 10
