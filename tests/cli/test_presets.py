"""Every preset renders, differs from a blank frame, and its comparison preset exists."""

import numpy as np
import pytest

from bumpkit.techniques import PRESETS, get_preset


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_renders(renderer, name):
    from bumpkit import scenes

    preset = get_preset(name)
    built = scenes.build(preset=name)
    technique, params, scene = built.technique, built.params, built.scene
    renderer.resize((64, 48))
    image = renderer.render(scene, technique, preset.phase, params)
    assert image.shape == (48, 64, 4)
    covered = image[..., 3] > 0
    assert covered.mean() > 0.05, "nothing drawn"
    spread = np.ptp(image[covered][:, :3])
    if name == "emboss-limits":
        assert spread < 12, "head-on light must leave emboss without relief (§5.2)"
    else:
        assert spread > 10, "a flat colour: the technique drew nothing of interest"
    if preset.compare_with:
        assert preset.compare_with in PRESETS
