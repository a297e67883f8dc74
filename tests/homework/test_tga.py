"""TGA files read as ggsample09 reads them: rows in file order, channels by pixel size."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.homework.maps import homework_maps, read_color_map, read_height_map
from bumpkit.homework.tga import read_tga, write_tga


def picture(channels: int, height: int = 5, width: int = 7) -> np.ndarray:
    """Distinct values per row, column and channel, with repeats so that RLE has runs."""
    rows = np.arange(height)[:, None, None] * 40
    cols = (np.arange(width)[None, :, None] // 2) * 7
    chans = np.arange(channels)[None, None, :] * 3
    return ((rows + cols + chans) % 256).astype(np.uint8)


@pytest.mark.parametrize("channels", [1, 2, 3, 4])
@pytest.mark.parametrize("top_origin", [True, False])
@pytest.mark.parametrize("rle", [False, True])
def test_written_files_are_what_pillow_reads(tmp_path, channels, top_origin, rle):
    """Pillow is an independent decoder: the encoder is right if Pillow sees the picture."""
    pixels = picture(channels)
    path = write_tga(tmp_path / "p.tga", pixels, top_origin=top_origin, rle=rle)
    seen = np.asarray(Image.open(path))
    assert np.array_equal(seen.reshape(pixels.shape), pixels)
    image = read_tga(path)
    assert image.top_origin is top_origin
    assert np.array_equal(image.as_displayed(), pixels)


@pytest.mark.parametrize("rle", [False, True])
def test_rows_are_kept_in_file_order(tmp_path, rle):
    pixels = picture(4)
    bgra = pixels[..., [2, 1, 0, 3]]
    top = read_tga(write_tga(tmp_path / "top.tga", pixels, top_origin=True, rle=rle))
    bottom = read_tga(write_tga(tmp_path / "bottom.tga", pixels, top_origin=False, rle=rle))
    assert np.array_equal(top.stored, bgra)
    # a bottom-left file stores the picture's bottom row first, and it stays first
    assert np.array_equal(bottom.stored, bgra[::-1])
    assert np.array_equal(bottom.texture_rgba(), pixels[::-1])
    assert np.array_equal(top.texture_rgba(), pixels)


def test_texture_channels_follow_the_pixel_size(tmp_path):
    grey = np.array([[[10], [200]]], np.uint8)
    grey_alpha = np.array([[[10, 99], [200, 7]]], np.uint8)
    rgb = np.array([[[1, 2, 3], [4, 5, 6]]], np.uint8)
    # GL_RED fills (g, 0, 0, 1); GL_RG (g, a, 0, 1); GL_BGR (r, g, b, 1)
    assert read_tga(write_tga(tmp_path / "l.tga", grey)).texture_rgba().tolist() == [[[10, 0, 0, 255], [200, 0, 0, 255]]]
    assert read_tga(write_tga(tmp_path / "la.tga", grey_alpha)).texture_rgba().tolist() == [[[10, 99, 0, 255], [200, 7, 0, 255]]]
    assert read_tga(write_tga(tmp_path / "rgb.tga", rgb)).texture_rgba().tolist() == [[[1, 2, 3, 255], [4, 5, 6, 255]]]
    assert read_tga(tmp_path / "rgb.tga").gl_format == "GL_BGR"


def test_height_is_the_first_byte_of_each_pixel(tmp_path):
    grey_alpha = np.array([[[10, 99], [200, 7]]], np.uint8)
    rgb = np.array([[[1, 2, 3], [4, 5, 6]]], np.uint8)
    assert read_tga(write_tga(tmp_path / "la.tga", grey_alpha)).height_bytes().tolist() == [[10, 200]]
    # stored as B, G, R: the original takes blue
    assert read_tga(write_tga(tmp_path / "rgb.tga", rgb)).height_bytes().tolist() == [[3, 6]]


def header(image_type, width, height, bits, descriptor=0x20, id_length=0):
    return struct.pack("<BBBHHBHHHHBB", id_length, 0, image_type, 0, 0, 0, 0, 0, width, height, bits, descriptor)


def test_rle_packets_cross_rows_and_id_field_is_skipped(tmp_path):
    # 3 x 2 grey: a run of 4 pixels of 9 across the row boundary, then 2 literal pixels
    body = bytes([0x80 | 3, 9, 1, 50, 60])
    path = tmp_path / "hand.tga"
    path.write_bytes(header(11, 3, 2, 8, id_length=3) + b"abc" + body)
    assert read_tga(path).stored[..., 0].tolist() == [[9, 9, 9], [9, 50, 60]]


def test_rle_and_raw_give_the_same_maps(tmp_path):
    color = picture(4, 16, 32)
    height = picture(2, 16, 32)
    raw = homework_maps(write_tga(tmp_path / "c.tga", color), write_tga(tmp_path / "h.tga", height))
    rle = homework_maps(write_tga(tmp_path / "cr.tga", color, rle=True), write_tga(tmp_path / "hr.tga", height, rle=True))
    assert np.array_equal(raw.color, rle.color) and np.array_equal(raw.height, rle.height)
    assert np.array_equal(raw.color, color / np.float32(255))
    assert np.array_equal(raw.height, height[..., 0] / np.float32(255))


def test_other_formats_keep_the_top_row_first(tmp_path):
    """The original cannot read PNG; bumpkit places it like the shipped top-left TGA files."""
    color = picture(4, 8, 8)
    png = tmp_path / "c.png"
    Image.fromarray(color).save(png)
    tga = write_tga(tmp_path / "c.tga", color, top_origin=True)
    assert np.array_equal(read_color_map(png), read_color_map(tga))
    grey = picture(1, 8, 8)[..., 0]
    Image.fromarray(grey).save(tmp_path / "h.png")
    assert np.array_equal(read_height_map(tmp_path / "h.png"), grey / np.float32(255))


@pytest.mark.parametrize(
    "data, message",
    [
        (b"\x00" * 10, "shorter than the 18-byte header"),
        (header(1, 2, 2, 8), "colour-mapped"),
        (header(2, 2, 2, 16) + bytes(8), "16-bit colour TGA"),
        (header(3, 2, 2, 12), "12 bits per pixel"),
        (header(3, 2, 2, 8) + bytes(3), "truncated TGA file: 3 of 4 bytes"),
        (header(11, 2, 2, 8) + bytes([0x81, 5]), "run-length data ends after 2 of 4 pixels"),
        (header(11, 2, 2, 8) + bytes([0x84, 5]), "runs past the end of the image"),
        (header(3, 0, 2, 8), "zero-size image"),
        (header(5, 2, 2, 8), "image type 5"),
    ],
)
def test_bad_files_are_one_line_errors_naming_the_file(tmp_path, data, message):
    path = tmp_path / "bad.tga"
    path.write_bytes(data)
    with pytest.raises(InputError) as info:
        read_tga(path)
    text = str(info.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_tga(tmp_path / "none.tga")
