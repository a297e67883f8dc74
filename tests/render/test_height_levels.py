"""Techniques that read the height map at level 0 only (``Technique.height_levels =
"base"``) get it without mipmaps, which a software rasteriser samples on its cheapest
path: their pictures are the ones they draw from the mipmapped texture, pixel for pixel,
and their shaders never ask the height map for another level."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from bumpkit.gl.shader_source import assemble, package_shader_text
from bumpkit.presets import build_preset_scene
from bumpkit.techniques import CATALOGUE, PRESETS

BASE = sorted(name for name, tech in CATALOGUE.items() if tech.height_levels == "base")
LOOKUP = re.compile(r"\b(texture\w*)\s*\(\s*height_map\s*,")


def other_level_lookups(code: str) -> list[str]:
    """The height-map lookups in GLSL code that are not ``textureLod(height_map, uv, 0.0)``
    (implicit derivatives, gradients, another level); ``textureSize`` asks for none."""
    found = []
    for match in LOOKUP.finditer(code):
        opening = code.index("(", match.start())
        depth, args, start = 0, [], opening + 1
        for i in range(opening, len(code)):
            if code[i] in "([":
                depth += 1
            elif code[i] in ")]":
                depth -= 1
                if depth == 0:
                    args.append(code[start:i].strip())
                    break
            elif code[i] == "," and depth == 1:
                args.append(code[start:i].strip())
                start = i + 1
        name = match.group(1)
        if name == "textureSize" or (name == "textureLod" and args and args[-1] == "0.0"):
            continue
        found.append(f"{name}({', '.join(args)})")
    return found


def test_the_bump_family_and_displacement_read_the_base_level():
    assert {"height-bump", "emboss", "displacement", "displacement-vertex"} <= set(BASE)


def scene_for(technique):
    own = [p for p in PRESETS.values() if p.technique == technique]
    preset = own[0] if own else PRESETS["brick-wall"]
    return build_preset_scene(preset), dict(preset.params) if own else {}


@pytest.mark.parametrize("technique", BASE)
def test_without_mipmaps_the_picture_is_the_same(renderer, technique):
    scene, params = scene_for(technique)
    names = {p.name for p in CATALOGUE[technique].all_parameters()}
    params = {k: v for k, v in params.items() if k in names}
    base = np.asarray(renderer.render(scene, technique, 0.0, params))
    mipmapped = np.asarray(renderer.render(scene, replace(CATALOGUE[technique], height_levels="all"), 0.0, params))
    np.testing.assert_array_equal(base, mipmapped)
    assert base[..., :3].std() > 1.0  # something is drawn


@pytest.mark.parametrize("technique", BASE)
def test_the_shaders_ask_for_level_0_only(technique):
    recipe = CATALOGUE[technique].recipe()
    for stage, name in recipe.stages().items():
        text = assemble(name, defines=dict(recipe.defines), chunks=recipe.stage_chunks(stage), read=package_shader_text).text
        code = "\n".join(line.split("//")[0] for line in text.splitlines())
        assert other_level_lookups(code) == [], (technique, stage)


def test_the_check_finds_other_levels():
    for bad in ("texture(height_map, uv)", "textureLod(height_map, uv, q.lod)", "textureGrad(height_map, uv, a, b)",
                "textureLod(height_map, f(uv, 0.0), 1.0)"):
        assert other_level_lookups(bad + ";"), bad
    assert other_level_lookups("x = textureLod(height_map, s.uv + vec2(a, b), 0.0).r; y = textureSize(height_map, 0);") == []
