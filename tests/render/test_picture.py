"""``Renderer.render`` returns a :class:`~bumpkit.render.picture.Picture`: the array it
always returned, which Jupyter displays through ``_repr_png_``; ufunc results are plain
arrays, views stay pictures."""

from __future__ import annotations

import io
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from bumpkit.io.pictures import write_picture
from bumpkit.presets import build_preset_scene
from bumpkit.render.picture import Picture
from bumpkit.render.picture import straight_alpha
from bumpkit.techniques import PRESETS

SIZE = (64, 48)


def decode(png: bytes) -> np.ndarray:
    with Image.open(io.BytesIO(png)) as image:
        assert image.format == "PNG"
        return np.asarray(image)


# (preset whose scene is drawn, technique): alpha-to-coverage edges over the transparent
# background (straight alpha matters there), and an opaque technique
DRAWN = {"edges": ("ggsample09-bump", "cutout-a2c"), "opaque": ("ggsample09-bump", "ggsample09-bump")}


@pytest.fixture(scope="module")
def drawn(gl_context):
    """{kind: (the Picture render returned, what render returned before: a plain array)}."""
    from bumpkit.render import Renderer

    gl_context.__enter__()
    with Renderer(gl_context, size=SIZE) as renderer:
        pictures = {}
        for kind, (name, technique) in DRAWN.items():
            preset = PRESETS[name]
            scene = build_preset_scene(preset)
            picture = renderer.render(scene, technique, preset.phase)
            # what render returned before it was a Picture: the framebuffer, straight alpha
            old = straight_alpha(renderer.read(), scene.clear_color)
            pictures[kind] = (picture, old)
    return pictures


@pytest.fixture
def picture(drawn):
    return drawn["edges"][0]


def test_render_returns_a_picture_holding_what_it_always_returned(drawn):
    for picture, old in drawn.values():
        assert type(picture) is Picture and isinstance(picture, np.ndarray)
        assert picture.shape == (SIZE[1], SIZE[0], 4) and picture.dtype == np.uint8
        plain = np.asarray(picture)
        assert type(plain) is np.ndarray and np.shares_memory(plain, picture)
        assert np.array_equal(plain, old) and plain.flags.c_contiguous
    alpha = drawn["edges"][0][..., 3]
    assert ((alpha > 0) & (alpha < 255)).any() and (alpha == 0).any(), "no partly covered pixels"


def test_repr_png_decodes_to_the_same_pixels_as_straight_alpha_rgba(drawn):
    for picture, _ in drawn.values():
        png = picture._repr_png_()
        assert png.startswith(b"\x89PNG\r\n\x1a\n")
        with Image.open(io.BytesIO(png)) as image:
            assert image.mode == "RGBA"
        assert np.array_equal(decode(png), picture)


def test_repr_png_is_the_picture_bumpkit_writes(picture, tmp_path):
    path = write_picture(tmp_path / "x.png", picture)
    assert np.array_equal(decode(picture._repr_png_()), decode(path.read_bytes()))


def test_repr_png_is_what_the_render_command_writes(picture, tmp_path):
    """The notebook shows the file ``bumpkit render`` writes for the same scene."""
    out = tmp_path / "cli.png"
    name, technique = DRAWN["edges"]
    done = subprocess.run([sys.executable, "-m", "bumpkit.cli", "render", "--preset", name, "--technique", technique,
                           "--size", f"{SIZE[0]}x{SIZE[1]}", "-o", str(out)], capture_output=True, text=True, env=dict(os.environ),
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert np.array_equal(decode(picture._repr_png_()), decode(out.read_bytes()))


OPERATIONS = {
    "add": lambda p: p + 1,
    "radd": lambda p: 1 + p,
    "subtract": lambda p: p - p,
    "rsubtract": lambda p: 255 - p,
    "divide": lambda p: p / 255,
    "multiply": lambda p: p * p,
    "floor divide": lambda p: p // 2,
    "compare": lambda p: p == p,
    "less": lambda p: p < 128,
    "clip": lambda p: np.clip(p, 10, 200),
    "maximum": lambda p: np.maximum(p, 100),
    "sqrt": lambda p: np.sqrt(p),
    "difference": lambda p: np.abs(p.astype(int) - 3),
    "mean over channels": lambda p: p.mean(axis=2),
    "max over pixels": lambda p: p.max(axis=(0, 1)),
    "sum": lambda p: p.sum(),
    "mean": lambda p: p.mean(),
    "any": lambda p: (p > 250).any(),
    "where": lambda p: np.where(p > 100, p, 0),
    "concatenate": lambda p: np.concatenate([p, p]),
}


@pytest.mark.parametrize("name", OPERATIONS)
def test_arithmetic_gives_plain_arrays_with_the_plain_values(picture, name):
    """Numbers computed from a picture (a difference, a mask, a mean) are no picture."""
    operation = OPERATIONS[name]
    result = operation(picture)
    expected = operation(np.asarray(picture))
    assert not isinstance(result, Picture)
    assert type(result) is type(expected)
    assert np.array_equal(result, expected) and np.asarray(result).dtype == np.asarray(expected).dtype


def test_in_place_operations_keep_the_array_given(picture):
    copy = picture.copy()
    assert type(copy) is Picture and not np.shares_memory(copy, picture)
    same = copy
    copy //= 2
    assert copy is same and type(copy) is Picture
    assert np.array_equal(copy, np.asarray(picture) // 2)
    assert np.add(picture, 1, out=copy) is copy
    assert np.array_equal(copy, np.asarray(picture) + np.uint8(1))


@pytest.mark.parametrize("name, view, channels", [
    ("colour", lambda p: p[..., :3], 3),
    ("alpha", lambda p: p[..., 3], None),
    ("half size", lambda p: p[::2, ::2], 4),
    ("crop", lambda p: p[5:20, 10:40], 4),
    ("flipped", lambda p: np.flipud(p), 4),
    ("transposed", lambda p: p.transpose(1, 0, 2), 4),
])
def test_views_stay_pictures_and_show_their_own_pixels(picture, name, view, channels):
    part = view(picture)
    assert type(part) is Picture
    shown = decode(part._repr_png_())
    assert np.array_equal(shown, np.asarray(part))
    assert shown.ndim == (2 if channels is None else 3)


@pytest.mark.parametrize("name, view", [
    ("one pixel", lambda p: p[0, 0]),
    ("a row of samples", lambda p: p.reshape(-1)),
    ("floats", lambda p: p.astype(np.float32)),
    ("16 bits", lambda p: p.astype(np.uint16)),
    ("empty", lambda p: p[:0]),
    ("five channels", lambda p: Picture(np.zeros((4, 4, 5), np.uint8))),
])
def test_what_is_no_picture_has_no_png(picture, name, view):
    """Jupyter then shows the array's text, as for any array."""
    assert view(picture)._repr_png_() is None


def test_pickling_keeps_the_picture(picture):
    again = pickle.loads(pickle.dumps(picture))
    assert type(again) is Picture and np.array_equal(again, picture)
    assert again._repr_png_() == picture._repr_png_()


def test_picture_of_an_array_is_a_view():
    array = np.arange(2 * 3 * 4, dtype=np.uint8).reshape(2, 3, 4)
    picture = Picture(array)
    assert np.shares_memory(picture, array) and np.array_equal(decode(picture._repr_png_()), array)
