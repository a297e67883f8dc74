"""Pictures by name: every accepted extension writes its own format, everything else is refused.

The formats are checked from the bytes (magic numbers), independently of bumpkit's table,
and the pixels against what each format keeps: PNG, lossless WebP and TIFF exactly, JPEG
(no alpha) as ``rgb * a + background * (1 - a)`` within JPEG's error.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import OutputError
from bumpkit.io import picture_format, picture_note, write_picture

# The magic numbers from the format specifications, not from bumpkit.
MAGIC = {
    "PNG": lambda head: head[:8] == b"\x89PNG\r\n\x1a\n",
    "JPEG": lambda head: head[:3] == b"\xff\xd8\xff",
    "WEBP": lambda head: head[:4] == b"RIFF" and head[8:12] == b"WEBP",
    "TIFF": lambda head: head[:4] in (b"II*\x00", b"MM\x00*"),
}
EXPECTED = {".png": "PNG", ".jpg": "JPEG", ".jpeg": "JPEG", ".webp": "WEBP", ".tif": "TIFF", ".tiff": "TIFF"}
ACCEPTED = [*EXPECTED, ".PNG", ".JPG", ".Jpeg", ".WebP", ".TIF"]
REFUSED = [".xyz", ".gif", ".bmp", ".mp4", ".png.bak", ".jpg~", ""]
LOSSLESS = {"PNG", "WEBP", "TIFF"}

RNG = np.random.default_rng(13)


def smooth_rgba(height: int = 48, width: int = 64) -> np.ndarray:
    """A smooth picture (JPEG's error stays small) with alpha from 0 to 255 across it."""
    y, x = np.mgrid[0:height, 0:width]
    rgb = np.stack([x * 255 // (width - 1), y * 255 // (height - 1), np.full_like(x, 90)], axis=2)
    alpha = (x * 255 // (width - 1))[:, :, np.newaxis]
    return np.concatenate([rgb, alpha], axis=2).astype(np.uint8)


def expected_format(suffix: str) -> str:
    return EXPECTED[suffix.lower()]


@pytest.mark.parametrize("suffix", ACCEPTED)
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_every_extension_writes_its_format(tmp_path, suffix, channels):
    pixels = RNG.integers(0, 256, (12, 16, channels), dtype=np.uint8)
    path = tmp_path / f"out{suffix}"
    assert write_picture(path, pixels) == path
    kind = expected_format(suffix)
    assert MAGIC[kind](path.read_bytes()[:16]), path.read_bytes()[:16]
    assert picture_format(path) == kind
    with Image.open(path) as image:
        assert image.format == kind
        assert image.size == (16, 12)
        back = np.asarray(image)
    if kind in LOSSLESS:
        back = back.reshape(12, 16, -1)
        if back.shape[2] != channels:  # WebP stores grey as RGB
            assert channels == 1 and kind == "WEBP"
            assert (back == back[:, :, :1]).all()
            back = back[:, :, :1]
        assert np.array_equal(back, pixels)
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


@pytest.mark.parametrize("suffix", [".png", ".webp", ".tif"])
def test_lossless_formats_keep_alpha_and_the_colour_under_it(tmp_path, suffix):
    pixels = smooth_rgba()
    pixels[:, :8, 3] = 0  # fully transparent pixels keep their colour too
    path = write_picture(tmp_path / f"a{suffix}", pixels)
    with Image.open(path) as image:
        assert image.mode == "RGBA"
        assert np.array_equal(np.asarray(image), pixels)


@pytest.mark.parametrize("background", [(1.0, 1.0, 1.0), (0.2, 0.4, 0.6)])
def test_jpeg_composites_over_the_background(tmp_path, background):
    pixels = smooth_rgba()
    path = write_picture(tmp_path / "a.jpg", pixels, background=background)
    with Image.open(path) as image:
        assert image.mode == "RGB"
        back = np.asarray(image).astype(np.float64)
    a = pixels[..., 3:4] / 255.0
    want = pixels[..., :3] * a + np.array(background) * 255.0 * (1.0 - a)
    error = np.abs(back - want)
    assert error.mean() < 1.5 and error.max() < 12
    # the transparent column is the background, the opaque one the colour
    assert np.abs(back[:, 0] - np.array(background) * 255).max() < 6
    assert np.abs(back[:, -1] - pixels[:, -1, :3]).max() < 6


def test_jpeg_of_grey_plus_alpha_is_composited_too(tmp_path):
    grey = np.full((8, 8, 2), 0, np.uint8)
    grey[..., 1] = 0  # all transparent: the background shows
    path = write_picture(tmp_path / "g.jpeg", grey, background=(0.0, 1.0, 0.0))
    with Image.open(path) as image:
        back = np.asarray(image.convert("RGB")).astype(int)
    assert np.abs(back - [0, 255, 0]).max() < 6


def test_the_note_says_when_alpha_is_dropped(tmp_path):
    pixels = smooth_rgba()
    note = picture_note(tmp_path / "a.jpg", pixels, background=(1.0, 1.0, 1.0))
    assert note is not None and "\n" not in note
    assert "a.jpg" in note and "JPEG" in note and "alpha" in note and "(1, 1, 1)" in note
    opaque = pixels.copy()
    opaque[..., 3] = 255
    assert picture_note(tmp_path / "a.jpg", opaque) is None  # nothing is lost
    assert picture_note(tmp_path / "a.jpg", pixels[..., :3]) is None
    for suffix in (".png", ".webp", ".tiff"):
        assert picture_note(tmp_path / f"a{suffix}", pixels) is None


@pytest.mark.parametrize("suffix", REFUSED)
def test_other_extensions_are_refused_and_nothing_is_written(tmp_path, suffix):
    path = tmp_path / f"out{suffix}"
    with pytest.raises(OutputError) as caught:
        picture_format(path)
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(str(path))
    for choice in (".png", ".jpg", ".jpeg", ".webp", ".tif", ".tiff"):
        assert choice in message
    with pytest.raises(OutputError, match="choose"):
        write_picture(path, np.zeros((4, 4, 3), np.uint8))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", list(EXPECTED))
def test_no_format_writes_over_an_input(tmp_path, suffix):
    source = tmp_path / f"in{suffix}"
    source.write_bytes(b"precious")
    with pytest.raises(OutputError, match="refusing to overwrite an input"):
        write_picture(source, np.zeros((4, 4, 3), np.uint8), protect=[source])
    assert source.read_bytes() == b"precious"
    assert [p.name for p in tmp_path.iterdir()] == [source.name]


@pytest.mark.parametrize("suffix", list(EXPECTED))
def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path, suffix, monkeypatch):
    path = tmp_path / f"out{suffix}"
    path.write_bytes(b"old")

    def broken_save(self, *args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Image.Image, "save", broken_save)
    from bumpkit.io import png_writer

    monkeypatch.setattr(png_writer, "encode_png", lambda *a, **k: broken_save(None))
    with pytest.raises(OutputError, match="no space left on device"):
        write_picture(path, np.zeros((4, 4, 3), np.uint8))
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
