"""Every choice of every technique changes the picture in at least one preset scene, or
the catalogue says why it does not (``Choice.same_picture``), and then the pictures agree.

Scenes: the presets of the technique, then those of every other technique with a choice of
the same name (so a technique without presets of its own is still drawn where the choice
matters), each preset's parameters kept where the technique has them.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.presets import build_preset_scene
from bumpkit.techniques import CATALOGUE, PRESETS, Choice

SIZE = (160, 120)
# a value "changes the picture" when this share of the pixels moves by more than 2/255
CHANGED_SHARE = 0.001


def choices():
    for name, tech in sorted(CATALOGUE.items()):
        for p in tech.parameters:
            if isinstance(p, Choice):
                yield pytest.param(name, p.name, id=f"{name}-{p.name}")


def scenes_for(technique: str, choice: str):
    tech = CATALOGUE[technique]
    own = [p for p in PRESETS.values() if p.technique == technique]
    shared = [p for p in PRESETS.values() if p.technique != technique
              and any(q.name == choice for q in CATALOGUE[p.technique].parameters)]
    names = {q.name for q in tech.all_parameters()}
    for preset in own + shared:
        yield preset, {k: v for k, v in preset.params.items() if k in names and k != choice}


def changed(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a.astype(int) - b).max(axis=-1) > 2).mean())


@pytest.mark.parametrize("technique, choice", list(choices()))
def test_every_choice_changes_the_picture_or_says_why_not(renderer, technique, choice):
    renderer.resize(SIZE)
    tech = CATALOGUE[technique]
    option = tech.parameter(choice)
    scenes = list(scenes_for(technique, choice))
    assert scenes, f"{technique}: no preset scene draws the choice {choice}"
    for value in option.options:
        if value == option.default:
            continue
        shares = []
        for preset, params in scenes:
            scene = build_preset_scene(preset)
            base = renderer.render(scene, technique, preset.phase, {**params, choice: option.default})
            other = renderer.render(scene, technique, preset.phase, {**params, choice: value})
            shares.append((changed(base, other), preset.name))
            if option.same_picture is None and shares[-1][0] >= CHANGED_SHARE:
                break
        if option.same_picture is None:
            best = max(shares)
            assert best[0] >= CHANGED_SHARE, (
                f"{technique}: {choice}={value} leaves every scene as {choice}={option.default} "
                f"(at most {best[0]:.3%} of the pixels move, in {best[1]}); give the reason in Choice.same_picture "
                "if this is intended")
        else:
            worst = max(shares)
            assert worst[0] < CHANGED_SHARE, (
                f"{technique}: {choice}={value} is documented as the same picture ({option.same_picture}) "
                f"but moves {worst[0]:.3%} of the pixels in {worst[1]}")
