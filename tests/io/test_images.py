"""Reading and writing images: exact values, orientation, conversions and errors."""

from __future__ import annotations

import io
import struct
import time
import zlib

import numpy as np
import png
import pytest
from PIL import Image, ImageFile, PngImagePlugin

from bumpkit.errors import InputError
from bumpkit.io import MAX_PIXELS, LoadedImage, load_image, read_height, read_image, write_png

RNG = np.random.default_rng(20240609)
DTYPES = {8: np.uint8, 16: np.uint16}


def random_pixels(height: int, width: int, channels: int, bits: int) -> np.ndarray:
    return RNG.integers(0, 1 << bits, (height, width, channels)).astype(DTYPES[bits])


def pypng_write(path, pixels: np.ndarray, bits: int, **options) -> None:
    """Write with pypng, independently of bumpkit's encoder."""
    height, width, channels = pixels.shape
    writer = png.Writer(
        width,
        height,
        greyscale=channels <= 2,
        alpha=channels in (2, 4),
        bitdepth=bits,
        **options,
    )
    with open(path, "wb") as stream:
        writer.write(stream, pixels.reshape(height, width * channels).tolist())


def pypng_read(path) -> np.ndarray:
    width, height, rows, info = png.Reader(filename=str(path)).read()
    return np.vstack([np.asarray(row) for row in rows]).reshape(height, width, info["planes"])


def png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_header_only(width: int, height: int, bit_depth: int = 8, colour_type: int = 2) -> bytes:
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr)


def idat_filter_types(path) -> set[int]:
    data = open(path, "rb").read()
    width, height, _, colour_type = struct.unpack(">IIBB", data[16:26])
    offset, compressed = 8, b""
    while offset < len(data):
        (length,) = struct.unpack(">I", data[offset : offset + 4])
        if data[offset + 4 : offset + 8] == b"IDAT":
            compressed += data[offset + 8 : offset + 8 + length]
        offset += 12 + length
    raw = zlib.decompress(compressed)
    row_bytes = len(raw) // height
    return {raw[row * row_bytes] for row in range(height)}


def assert_input_error(excinfo, path, *fragments: str) -> None:
    message = str(excinfo.value)
    assert message.startswith(f"{path}: "), message
    assert "\n" not in message and "\r" not in message
    for fragment in fragments:
        assert fragment in message, message


# --- round trips -------------------------------------------------------------------


@pytest.mark.parametrize("bits", [8, 16])
@pytest.mark.parametrize("channels", [1, 2, 3, 4])
def test_integer_round_trip_is_exact(tmp_path, bits, channels):
    pixels = random_pixels(23, 41, channels, bits)
    out = write_png(tmp_path / "x.png", pixels, bits=bits)
    assert out == tmp_path / "x.png"
    image = load_image(out)
    assert isinstance(image, LoadedImage)
    assert image.bits == bits
    assert image.pixels.dtype == DTYPES[bits]
    assert image.pixels.shape == (23, 41, channels)
    np.testing.assert_array_equal(image.pixels, pixels)
    # An independent decoder agrees (checks CRCs and the filters strictly).
    np.testing.assert_array_equal(pypng_read(out), pixels)


@pytest.mark.parametrize("bits", [8, 16])
def test_two_dimensional_array_is_grey(tmp_path, bits):
    pixels = random_pixels(5, 7, 1, bits)[:, :, 0]
    image = load_image(write_png(tmp_path / "g.png", pixels, bits=bits))
    assert image.mode == "L"
    np.testing.assert_array_equal(image.pixels[:, :, 0], pixels)


@pytest.mark.parametrize("bits", [8, 16])
def test_float_round_trip_and_as_float(tmp_path, bits):
    top = (1 << bits) - 1
    samples = random_pixels(9, 11, 3, bits)
    values = (samples / top).astype(np.float32)
    image = load_image(write_png(tmp_path / "f.png", values, bits=bits))
    np.testing.assert_array_equal(image.pixels, samples)
    as_float = image.as_float()
    assert as_float.dtype == np.float32
    np.testing.assert_array_equal(as_float, samples.astype(np.float32) / np.float32(top))


def test_float_values_are_clipped_and_rounded(tmp_path):
    values = np.array([[-0.5, 0.0, 0.5, 1.0, 1.5, 0.2 / 255, 0.6 / 255]])
    image = load_image(write_png(tmp_path / "c.png", values))
    # 0.5 * 255 = 127.5 rounds to even (128), like Python's round.
    assert image.pixels[0, :, 0].tolist() == [0, 0, 128, 255, 255, 0, 1]


def test_all_png_filter_types_decode_exactly(tmp_path):
    noise = RNG.integers(0, 256, (16, 48, 3))
    ramp = np.broadcast_to((np.arange(48) * 5 % 256)[None, :, None], (16, 48, 3))
    repeated = np.broadcast_to(RNG.integers(0, 256, (1, 48, 3)), (16, 48, 3))
    smooth = np.cumsum(np.cumsum(RNG.integers(0, 3, (16, 48, 3)), axis=0), axis=1) % 256
    pixels = np.concatenate([noise, ramp, repeated, smooth]).astype(np.uint8)
    # the five-filter heuristic alone (one of the ways `small` tries) uses every type here
    from bumpkit.io import png_writer

    out = tmp_path / "filters.png"
    with open(out, "wb") as stream:
        png_writer.encode_png(stream, pixels, 8, png_writer.EARLIER_ENCODER)
    assert idat_filter_types(out) == {0, 1, 2, 3, 4}
    np.testing.assert_array_equal(np.asarray(Image.open(out)), pixels)
    np.testing.assert_array_equal(pypng_read(out), pixels)


@pytest.mark.parametrize(
    ("array", "bits", "error"),
    [
        (np.zeros((2, 2, 5)), 8, ValueError),
        (np.zeros((2, 2, 2, 2)), 8, ValueError),
        (np.zeros((0, 3)), 8, ValueError),
        (np.full((2, 2), np.nan), 8, ValueError),
        (np.full((2, 2), 256), 8, ValueError),
        (np.full((2, 2), -1), 16, ValueError),
        (np.zeros((2, 2)), 12, ValueError),
        (np.zeros((2, 2), dtype=bool), 8, TypeError),
    ],
)
def test_write_png_rejects_bad_arrays_and_leaves_nothing(tmp_path, array, bits, error):
    with pytest.raises(error):
        write_png(tmp_path / "bad.png", array, bits=bits)
    assert list(tmp_path.iterdir()) == []


def test_uint8_written_as_is_at_16_bits(tmp_path):
    pixels = np.array([[0, 7, 255]], dtype=np.uint8)
    image = load_image(write_png(tmp_path / "w.png", pixels, bits=16))
    assert image.bits == 16
    assert image.pixels[0, :, 0].tolist() == [0, 7, 255]


# --- PNG variants written by other encoders -----------------------------------------


@pytest.mark.parametrize("channels", [2, 3, 4])
@pytest.mark.parametrize("interlace", [False, True])
def test_16_bit_colour_png_from_pypng_is_exact(tmp_path, channels, interlace):
    pixels = random_pixels(13, 17, channels, 16)
    pypng_write(tmp_path / "c16.png", pixels, 16, interlace=interlace)
    image = load_image(tmp_path / "c16.png")
    assert image.bits == 16
    np.testing.assert_array_equal(image.pixels, pixels)


def test_16_bit_grey_png_from_pillow_is_exact(tmp_path):
    pixels = random_pixels(6, 9, 1, 16)[:, :, 0]
    Image.fromarray(pixels).save(tmp_path / "g16.png")
    image = load_image(tmp_path / "g16.png")
    assert image.bits == 16 and image.pixels.dtype == np.uint16
    np.testing.assert_array_equal(image.pixels[:, :, 0], pixels)


def test_palette_png_expands_to_rgb(tmp_path):
    palette = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (10, 20, 30)]
    indices = np.array([[0, 1, 2, 3], [3, 2, 1, 0]], dtype=np.uint8)
    image = Image.fromarray(indices, mode="P")
    image.putpalette([v for colour in palette for v in colour])
    image.save(tmp_path / "p.png")
    loaded = load_image(tmp_path / "p.png")
    assert loaded.mode == "RGB" and loaded.bits == 8
    np.testing.assert_array_equal(loaded.pixels, np.array(palette, dtype=np.uint8)[indices])


def test_palette_png_with_transparency_expands_to_rgba(tmp_path):
    indices = np.array([[0, 1, 2]], dtype=np.uint8)
    image = Image.fromarray(indices, mode="P")
    image.putpalette([255, 0, 0, 0, 255, 0, 0, 0, 255])
    image.save(tmp_path / "pt.png", transparency=1)
    loaded = load_image(tmp_path / "pt.png")
    assert loaded.pixels.tolist() == [[[255, 0, 0, 255], [0, 255, 0, 0], [0, 0, 255, 255]]]


@pytest.mark.parametrize("bits", [8, 16])
def test_rgb_colour_key_adds_alpha(tmp_path, bits):
    top = (1 << bits) - 1
    pixels = np.array([[[1, 2, 3], [1, 2, 4], [1, 2, 3]]], dtype=DTYPES[bits])
    pypng_write(tmp_path / "key.png", pixels, bits, transparent=(1, 2, 3))
    loaded = load_image(tmp_path / "key.png")
    assert loaded.mode == "RGBA"
    np.testing.assert_array_equal(loaded.pixels[:, :, :3], pixels)
    assert loaded.pixels[0, :, 3].tolist() == [0, top, 0]


def test_16_bit_grey_colour_key_adds_alpha(tmp_path):
    pixels = np.array([[[0], [4000], [8000]]], dtype=np.uint16)
    Image.fromarray(pixels[:, :, 0]).save(tmp_path / "g16key.png", transparency=4000)
    loaded = load_image(tmp_path / "g16key.png")
    assert loaded.bits == 16
    assert loaded.pixels.tolist() == [[[0, 65535], [4000, 0], [8000, 65535]]]


def test_gif_with_transparency_expands_to_rgba(tmp_path):
    image = Image.fromarray(np.array([[0, 1, 2]], dtype=np.uint8), mode="P")
    image.putpalette([255, 0, 0, 0, 255, 0, 0, 0, 255] + [0] * 759)
    image.save(tmp_path / "t.gif", transparency=1)
    loaded = load_image(tmp_path / "t.gif")
    assert loaded.mode == "RGBA"
    np.testing.assert_array_equal(loaded.pixels[0, :, 3], [255, 0, 255])
    np.testing.assert_array_equal(loaded.pixels[0, [0, 2], :3], [[255, 0, 0], [0, 0, 255]])


def test_low_bit_depth_grey_with_colour_key(tmp_path):
    pixels = np.array([[[0], [1], [2], [3]]], dtype=np.uint8)
    pypng_write(tmp_path / "g2.png", pixels, 2, transparent=2)
    loaded = load_image(tmp_path / "g2.png")
    assert loaded.pixels.tolist() == [[[0, 255], [85, 255], [170, 0], [255, 255]]]


def test_bilevel_becomes_grey_0_255(tmp_path):
    image = Image.new("1", (3, 1))
    image.putpixel((1, 0), 1)
    image.save(tmp_path / "b.png")
    loaded = load_image(tmp_path / "b.png")
    assert loaded.mode == "L" and loaded.pixels[0, :, 0].tolist() == [0, 255, 0]


# --- TGA ----------------------------------------------------------------------------

# Three rows of five pixels with runs for RLE; values are distinct per position.
TGA_GREY = np.array(
    [[10, 10, 10, 20, 30], [40, 50, 60, 60, 60], [70, 70, 80, 90, 100]], dtype=np.uint8
)


def tga_pixels(channels: int) -> np.ndarray:
    """Channel 0 is TGA_GREY; other channels differ so that swapped channels show."""
    grey = TGA_GREY.astype(int)[:, :, None]
    planes = {1: [grey], 2: [grey, 255 - grey], 3: [grey, grey + 1, grey + 2], 4: [grey, grey + 1, grey + 2, 255 - grey]}
    return np.concatenate(planes[channels], axis=2).astype(np.uint8)


def tga_rle_row(row: np.ndarray) -> bytes:
    out, i, n = bytearray(), 0, len(row)
    while i < n:
        run = 1
        while i + run < n and run < 128 and np.array_equal(row[i + run], row[i]):
            run += 1
        if run > 1:
            out.append(0x80 | (run - 1))
            out += row[i].tobytes()
            i += run
            continue
        start = i
        while i < n and i - start < 128 and not (i + 1 < n and np.array_equal(row[i], row[i + 1])):
            i += 1
        out.append(i - start - 1)
        out += row[start:i].tobytes()
    return bytes(out)


def tga_bytes(pixels: np.ndarray, *, top_origin: bool, rle: bool) -> bytes:
    """A TGA file built by hand: BGR(A) or grey(+alpha) samples, either origin."""
    height, width, channels = pixels.shape
    image_type = (3 if channels <= 2 else 2) + (8 if rle else 0)
    descriptor = (8 if channels in (2, 4) else 0) | (0x20 if top_origin else 0)
    header = struct.pack(
        "<BBBHHBHHHHBB", 0, 0, image_type, 0, 0, 0, 0, 0, width, height, 8 * channels, descriptor
    )
    rows = pixels if top_origin else pixels[::-1]
    if channels >= 3:
        rows = rows[:, :, [2, 1, 0, 3][:channels]]
    if rle:
        body = b"".join(tga_rle_row(row) for row in rows)
    else:
        body = np.ascontiguousarray(rows).tobytes()
    return header + body


@pytest.mark.parametrize("channels", [1, 2, 3, 4])
@pytest.mark.parametrize("top_origin", [True, False])
@pytest.mark.parametrize("rle", [False, True])
def test_hand_built_tga_reads_with_row_0_at_top(tmp_path, channels, top_origin, rle):
    expected = tga_pixels(channels)
    path = tmp_path / "t.tga"
    path.write_bytes(tga_bytes(expected, top_origin=top_origin, rle=rle))
    loaded = load_image(path)
    assert loaded.bits == 8 and loaded.pixels.shape == (3, 5, channels)
    assert loaded.pixels[0, 0, 0] == 10  # top-left
    assert loaded.pixels[0, 3, 0] == 20  # top row, fourth column
    assert loaded.pixels[2, 4, 0] == 100  # bottom-right
    np.testing.assert_array_equal(loaded.pixels, expected)


def test_rle_tga_is_really_compressed():
    pixels = tga_pixels(3)
    assert len(tga_bytes(pixels, top_origin=True, rle=True)) < len(tga_bytes(pixels, top_origin=True, rle=False))


@pytest.mark.parametrize("compression", [None, "tga_rle"])
@pytest.mark.parametrize("orientation", [1, -1])
def test_pillow_written_tga(tmp_path, compression, orientation):
    pixels = random_pixels(4, 6, 4, 8)
    Image.fromarray(pixels).save(tmp_path / "p.tga", compression=compression, orientation=orientation)
    np.testing.assert_array_equal(load_image(tmp_path / "p.tga").pixels, pixels)


def test_grey_alpha_tga_height_ignores_alpha(tmp_path):
    pixels = tga_pixels(2)
    path = tmp_path / "la.tga"
    path.write_bytes(tga_bytes(pixels, top_origin=True, rle=False))
    height = read_height(path)
    assert height.shape == (3, 5) and height.dtype == np.float32
    np.testing.assert_array_equal(height, TGA_GREY.astype(np.float32) / np.float32(255))


# --- JPEG and converted modes -------------------------------------------------------


def test_jpeg_grey_and_colour(tmp_path):
    Image.new("RGB", (8, 6), (200, 100, 50)).save(tmp_path / "c.jpg", quality=95)
    Image.new("L", (8, 6), 77).save(tmp_path / "g.jpg", quality=95)
    colour = load_image(tmp_path / "c.jpg")
    grey = load_image(tmp_path / "g.jpg")
    assert colour.pixels.shape == (6, 8, 3) and grey.pixels.shape == (6, 8, 1)
    assert np.abs(colour.pixels.astype(int) - [200, 100, 50]).max() <= 3
    assert np.abs(grey.pixels.astype(int) - 77).max() <= 1


def test_cmyk_jpeg_becomes_rgb(tmp_path):
    Image.new("CMYK", (4, 4), (0, 255, 255, 0)).save(tmp_path / "k.jpg", quality=95)
    loaded = load_image(tmp_path / "k.jpg")
    assert loaded.mode == "RGB"
    assert np.abs(loaded.pixels.astype(int) - [255, 0, 0]).max() <= 3


# --- read_image ---------------------------------------------------------------------


def write_channels(tmp_path, channels: int) -> tuple:
    pixels = random_pixels(3, 4, channels, 8)
    return write_png(tmp_path / f"c{channels}.png", pixels), pixels.astype(np.float32) / np.float32(255)


def test_read_image_keeps_channels_by_default(tmp_path):
    path, values = write_channels(tmp_path, 3)
    result = read_image(path)
    assert result.dtype == np.float32
    np.testing.assert_array_equal(result, values)


@pytest.mark.parametrize("have", [1, 2, 3, 4])
def test_read_image_expands_to_rgba(tmp_path, have):
    path, values = write_channels(tmp_path, have)
    rgba = read_image(path, channels=4)
    assert rgba.shape == (3, 4, 4)
    colour = values[:, :, :1].repeat(3, axis=2) if have <= 2 else values[:, :, :3]
    np.testing.assert_array_equal(rgba[:, :, :3], colour)
    expected_alpha = values[:, :, -1] if have in (2, 4) else np.ones((3, 4), np.float32)
    np.testing.assert_array_equal(rgba[:, :, 3], expected_alpha)


@pytest.mark.parametrize("have", [1, 2, 4])
def test_read_image_to_rgb(tmp_path, have):
    path, values = write_channels(tmp_path, have)
    rgb = read_image(path, channels=3)
    colour = values[:, :, :1].repeat(3, axis=2) if have <= 2 else values[:, :, :3]
    np.testing.assert_array_equal(rgb, colour)


def test_read_image_grey_channel_counts(tmp_path):
    path, values = write_channels(tmp_path, 2)
    np.testing.assert_array_equal(read_image(path, channels=1), values[:, :, :1])
    grey_path, grey = write_channels(tmp_path, 1)
    la = read_image(grey_path, channels=2)
    np.testing.assert_array_equal(la[:, :, 0], grey[:, :, 0])
    np.testing.assert_array_equal(la[:, :, 1], np.ones((3, 4), np.float32))


@pytest.mark.parametrize("channels", [1, 2])
def test_read_image_refuses_colour_as_grey(tmp_path, channels):
    path, _ = write_channels(tmp_path, 3)
    with pytest.raises(InputError) as excinfo:
        read_image(path, channels=channels)
    assert_input_error(excinfo, path, "expected a greyscale image", "RGB")


def test_read_image_bad_channels_argument(tmp_path):
    path, _ = write_channels(tmp_path, 3)
    with pytest.raises(ValueError):
        read_image(path, channels=5)


# --- read_height --------------------------------------------------------------------


def test_height_luminance_of_colour_image_is_rec709(tmp_path):
    pixels = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [10, 20, 30]]], dtype=np.uint8)
    path = write_png(tmp_path / "rgb.png", pixels)
    height = read_height(path)
    expected = (0.2126 * pixels[..., 0] + 0.7152 * pixels[..., 1] + 0.0722 * pixels[..., 2]) / 255
    assert height.shape == (1, 5) and height.dtype == np.float32
    np.testing.assert_allclose(height, expected, rtol=0, atol=1e-7)
    assert height.max() <= 1.0


@pytest.mark.parametrize("bits", [8, 16])
def test_height_of_grey_saved_as_rgb_is_exact(tmp_path, bits):
    grey = random_pixels(5, 6, 1, bits)
    path = write_png(tmp_path / "grey_rgb.png", np.repeat(grey, 4, axis=2), bits=bits)  # RGBA, A = grey too
    height = read_height(path)
    np.testing.assert_array_equal(height, grey[:, :, 0].astype(np.float32) / np.float32((1 << bits) - 1))


def test_height_keeps_16_bit_precision(tmp_path):
    pixels = np.array([[1, 2, 3, 65534]], dtype=np.uint16)
    height = read_height(write_png(tmp_path / "h16.png", pixels, bits=16))
    assert len(set(height[0].tolist())) == 4
    np.testing.assert_array_equal(height[0], pixels[0].astype(np.float32) / np.float32(65535))


def test_height_from_la_png_ignores_alpha(tmp_path):
    pixels = np.stack([TGA_GREY, 255 - TGA_GREY], axis=2)
    height = read_height(write_png(tmp_path / "la.png", pixels))
    np.testing.assert_array_equal(height, TGA_GREY / np.float32(255))


def test_height_named_channels(tmp_path):
    pixels = np.array([[[10, 20, 30, 40]]], dtype=np.uint8)
    path = write_png(tmp_path / "rgba.png", pixels)
    for name, value in zip("rgba", [10, 20, 30, 40]):
        assert read_height(path, channel=name)[0, 0] == np.float32(value) / np.float32(255)
    grey = write_png(tmp_path / "l.png", np.array([[90]], dtype=np.uint8))
    assert read_height(grey, channel="g")[0, 0] == np.float32(90) / np.float32(255)


def test_height_alpha_missing_is_an_error(tmp_path):
    path = write_png(tmp_path / "rgb.png", np.zeros((2, 2, 3), dtype=np.uint8))
    with pytest.raises(InputError) as excinfo:
        read_height(path, channel="a")
    assert_input_error(excinfo, path, "no alpha channel")


def test_height_unknown_channel(tmp_path):
    path = write_png(tmp_path / "rgb.png", np.zeros((2, 2, 3), dtype=np.uint8))
    with pytest.raises(InputError) as excinfo:
        read_height(path, channel="hue")
    assert_input_error(excinfo, path, "unknown height channel")


# --- errors -------------------------------------------------------------------------


def test_missing_file(tmp_path):
    path = tmp_path / "missing.png"
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "no such file")


def test_folder_is_not_an_image(tmp_path):
    with pytest.raises(InputError) as excinfo:
        load_image(tmp_path)
    assert_input_error(excinfo, tmp_path, "folder")


def test_zero_byte_file(tmp_path):
    path = tmp_path / "empty.png"
    path.write_bytes(b"")
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "empty file")


@pytest.mark.parametrize("name", ["junk.png", "junk.bin", "junk.jpg"])
def test_garbage_bytes(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(b"this is not an image, just some text\n" * 20)
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "not a supported image file")


def test_garbage_tga(tmp_path):
    path = tmp_path / "junk.tga"
    path.write_bytes(b"\xff" * 100)
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "not a valid TGA file")


@pytest.mark.parametrize(("bits", "channels"), [(8, 3), (16, 1), (16, 4)])
def test_truncated_png(tmp_path, bits, channels):
    source = write_png(tmp_path / "full.png", random_pixels(64, 64, channels, bits), bits=bits)
    data = source.read_bytes()
    path = tmp_path / "half.png"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "truncated")
    assert ImageFile.LOAD_TRUNCATED_IMAGES is False


def test_png_cut_inside_the_header(tmp_path):
    data = write_png(tmp_path / "full.png", np.zeros((4, 4), np.uint8)).read_bytes()
    for cut in (20, 40):
        path = tmp_path / f"cut{cut}.png"
        path.write_bytes(data[:cut])
        with pytest.raises(InputError) as excinfo:
            load_image(path)
        assert_input_error(excinfo, path, "truncated or corrupt PNG")


@pytest.mark.parametrize("rle", [False, True])
def test_truncated_tga(tmp_path, rle):
    data = tga_bytes(random_pixels(16, 16, 3, 8), top_origin=True, rle=rle)
    path = tmp_path / "half.tga"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "truncated")


def test_truncated_jpeg(tmp_path):
    buffer = io.BytesIO()
    Image.fromarray(random_pixels(32, 32, 3, 8)).save(buffer, format="JPEG")
    path = tmp_path / "half.jpg"
    path.write_bytes(buffer.getvalue()[: len(buffer.getvalue()) // 2])
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "truncated")


def test_huge_png_header_rejected_before_decoding(tmp_path):
    path = tmp_path / "huge.png"
    path.write_bytes(png_header_only(100000, 100000))
    start = time.perf_counter()
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert time.perf_counter() - start < 0.5
    assert str(excinfo.value) == f"{path}: 100000x100000 pixels exceeds the limit of {MAX_PIXELS} pixels"


def test_huge_16_bit_colour_header_rejected(tmp_path):
    path = tmp_path / "huge16.png"
    path.write_bytes(png_header_only(40000, 40000, 16, 6))
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert str(excinfo.value) == f"{path}: 40000x40000 pixels exceeds the limit of 268435456 pixels"


def test_long_side_rejected(tmp_path):
    path = tmp_path / "long.png"
    path.write_bytes(png_header_only(40000, 1))
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "40000x1 pixels", "32768")


def test_max_pixels_argument(tmp_path):
    path = write_png(tmp_path / "s.png", np.zeros((10, 10), np.uint8))
    assert load_image(path, max_pixels=100).pixels.shape == (10, 10, 1)
    with pytest.raises(InputError) as excinfo:
        load_image(path, max_pixels=99)
    assert str(excinfo.value) == f"{path}: 10x10 pixels exceeds the limit of 99 pixels"


def test_huge_tga_header_rejected(tmp_path):
    path = tmp_path / "huge.tga"
    path.write_bytes(struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 30000, 30000, 24, 0x20))
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "30000x30000 pixels exceeds the limit")


@pytest.mark.parametrize(("width", "height"), [(0, 10), (10, 0)])
def test_zero_size_png(tmp_path, width, height):
    path = tmp_path / "zero.png"
    path.write_bytes(png_header_only(width, height))
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "zero-size image")


def test_zero_size_tga(tmp_path):
    path = tmp_path / "zero.tga"
    path.write_bytes(struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 0, 5, 24, 0x20))
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "zero-size image (0x5 pixels)")


def test_pillow_bomb_limit_does_not_apply_and_is_restored(tmp_path, monkeypatch):
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 10)
    path = write_png(tmp_path / "p.png", np.zeros((20, 20, 3), np.uint8))
    assert load_image(path).pixels.shape == (20, 20, 3)
    assert Image.MAX_IMAGE_PIXELS == 10


def test_decompression_bomb_error_becomes_input_error(tmp_path, monkeypatch):
    path = write_png(tmp_path / "p.png", np.zeros((2, 2, 3), np.uint8))

    def explode(self):
        raise Image.DecompressionBombError("Image size (9 pixels) exceeds limit of 8 pixels,\ncould be a bomb")

    monkeypatch.setattr(PngImagePlugin.PngImageFile, "load", explode)
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert_input_error(excinfo, path, "decompression bomb", "exceeds limit of 8 pixels")


def test_messages_stay_on_one_line_for_odd_names(tmp_path):
    path = tmp_path / "two\nlines.png"
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    assert "\n" not in str(excinfo.value)
    assert str(excinfo.value).endswith("two\\nlines.png: no such file")


PILLOW_FORMATS = {"JPEG": ".jpg", "GIF": ".gif", "BMP": ".bmp", "WEBP": ".webp", "TIFF": ".tif", "PNG": ".png"}


@pytest.mark.parametrize("cut", [6, 12, 24])
@pytest.mark.parametrize("fmt", PILLOW_FORMATS)
def test_a_cut_file_of_a_supported_format_is_said_to_be_cut_not_unsupported(tmp_path, fmt, cut):
    """A file that starts as one of the formats bumpkit reads but stops early is named as
    that format, cut or corrupt; never "not a supported image file" (which lists it)."""
    stream = io.BytesIO()
    Image.fromarray(random_pixels(16, 16, 3, 8)).save(stream, format=fmt)
    path = tmp_path / f"cut{PILLOW_FORMATS[fmt]}"
    path.write_bytes(stream.getvalue()[:cut])
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    said = str(excinfo.value)
    assert "not a supported image file" not in said, said
    assert str(path) in said and ({"WEBP": "WebP"}.get(fmt, fmt) in said or "truncated" in said), said
