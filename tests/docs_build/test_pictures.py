"""The preset pictures of the docs: reproducible from the presets, and the set the pages need."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from bumpkit.docs_build.build import read_picture, stale_pictures
from bumpkit.docs_build.pictures import (
    FOLDER, README_PICTURE, SIZE, TOLERANCE, Picture, all_pictures, difference, own_picture, render_picture,
    without_picture,
)
from bumpkit.techniques import PRESETS

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def test_committed_pictures_are_reproducible(renderer):
    """Every picture, drawn again from its preset, matches the committed file within the
    tolerance; none is missing and none is left over (a change to a preset or to the
    renderer needs `python -m bumpkit.docs_build`)."""
    stale = stale_pictures(DOCS, renderer)
    assert stale == [], "out of date (run python -m bumpkit.docs_build and commit):\n" + "\n".join(stale)


def test_a_changed_picture_is_found(tmp_path, renderer):
    docs = tmp_path / "docs"
    (docs / FOLDER).mkdir(parents=True)
    name = own_picture(PRESETS["pom-shadows"]).file_name
    shutil.copyfile(DOCS / FOLDER / name, docs / FOLDER / name)
    assert stale_pictures(docs, renderer, only={name}) == []
    pixels = read_picture(docs / FOLDER / name, channels=4)
    pixels[40:80, 40:80, :3] = 255 - pixels[40:80, 40:80, :3]
    from bumpkit.io import write_png

    write_png(docs / FOLDER / name, pixels)
    stale = stale_pictures(docs, renderer, only={name})
    assert len(stale) == 1 and stale[0].startswith(str(docs / FOLDER / name))


def test_pictures_are_small():
    """Small enough to commit: 320 x 240 each, a few MB in all."""
    files = sorted((DOCS / FOLDER).glob("*.png"))
    assert {p.name for p in files} == {p.file_name for p in all_pictures()}
    for path in files[:3]:
        assert read_picture(path, channels=4).shape == (SIZE[1], SIZE[0], 4)
    assert sum(p.stat().st_size for p in files) < 4_000_000
    assert (DOCS / README_PICTURE).is_file()


def test_every_preset_and_its_without_picture_are_drawn():
    pictures = set(all_pictures())
    for preset in PRESETS.values():
        assert Picture(preset.name, preset.phase) in pictures
        if preset.compare_with is not None:
            # bumpkit compare draws both sides at the preset's phase
            assert without_picture(preset) == Picture(preset.compare_with, preset.phase) in pictures
    names = [p.file_name for p in pictures]
    assert len(names) == len(set(names))


def test_a_picture_is_what_bumpkit_render_draws(renderer, tmp_path, monkeypatch):
    """The docs' picture of a preset and `bumpkit render --preset` give the same pixels."""
    from bumpkit.cli import main

    renderer.resize(SIZE)
    picture = own_picture(PRESETS["decal"])
    ours = render_picture(renderer, picture)
    monkeypatch.chdir(tmp_path)
    assert main(["render", "--preset", "decal", "--size", f"{SIZE[0]}x{SIZE[1]}", "-o", "decal.png"]) == 0
    renderer.ctx.__enter__()
    theirs = read_picture(tmp_path / "decal.png", channels=4)
    assert difference(ours, theirs).max_levels <= 1


def test_the_tolerance_passes_noise_and_fails_changes():
    rng = np.random.default_rng(3)
    a = rng.integers(0, 256, (240, 320, 4), dtype=np.uint8)
    a[..., 3] = 255
    noisy = a.copy()
    pixels = rng.choice(a.shape[0] * a.shape[1], 50, replace=False)
    noisy.reshape(-1, 4)[pixels, 0] ^= 1  # 50 pixels off by one level
    assert difference(a, noisy).within()
    changed = a.copy()
    changed[:20, :, :3] = 0  # a band of wrong pixels, 8 % of the picture
    assert not difference(a, changed).within()
    assert difference(a, changed).differing_share > TOLERANCE.max_differing_share
    hidden = a.copy()
    hidden[..., 3] = 0
    other = hidden.copy()
    other[..., :3] = 0  # under alpha 0 the colour is not part of a straight-alpha picture
    assert difference(hidden, other).max_levels == 0
    with pytest.raises(ValueError, match="shapes"):
        difference(a, a[:10])
