"""Every preset renders, differs from a blank frame, and its comparison preset exists."""

import numpy as np
import pytest

from bumpkit.techniques import PRESETS, get_preset


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_renders(renderer, name):
    from types import SimpleNamespace

    from bumpkit.commands.scene_options import build_scene, resolve_technique

    preset = get_preset(name)
    args = SimpleNamespace(color=None, height=None, material=None, mesh=None, nz=10.0, normal_format=None,
                           technique=None, settings=[])
    technique, params = resolve_technique(args, preset)
    scene = build_scene(args, preset)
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
