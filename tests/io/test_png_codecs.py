"""PNG encoding and 16-bit decoding, every path: the writer's two settings, one thread or
several, one block or many; the reader's pyspng fast path and its pypng fallback.

Pixels are checked against the arrays written and against independent decoders (Pillow,
pypng, zlib by hand); files from other encoders (pypng, Pillow, and a spec-following
encoder written here, one filter type at a time, with ancillary chunks) must read back
as their samples; damaged files must give the one-line error whichever decoder runs.
"""

from __future__ import annotations

import io
import struct
import zlib

import numpy as np
import png
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.io import load_image, read_image, write_png
from bumpkit.io import png16, png_writer
from bumpkit.io.png_filters import ALL_FILTERS, FAST_FILTERS, filter_rows

RNG = np.random.default_rng(1507)
DTYPES = {8: np.uint8, 16: np.uint16}
HAVE_PYSPNG = png16.fast_decoder() is not None


@pytest.fixture(params=["pyspng", "pypng"])
def decoder(request, monkeypatch):
    """Each 16-bit decoder in turn; the fast one is skipped where pyspng is missing."""
    if request.param == "pyspng":
        if not HAVE_PYSPNG:
            pytest.skip("pyspng is not installed")
    else:
        monkeypatch.setattr(png16, "fast_decoder", lambda: None)
    return request.param


@pytest.fixture(params=["one block", "many blocks, threads", "many blocks, one thread"])
def blocks(request, monkeypatch):
    """The writer with the image in one block, or cut into many (a few rows each) encoded
    in threads or one at a time."""
    if request.param != "one block":
        monkeypatch.setattr(png_writer, "BLOCK_BYTES", 60)
    if request.param.endswith("one thread"):
        monkeypatch.setattr(png_writer, "_thread_count", lambda: 1)
    return request.param


def pixels_of(height: int, width: int, channels: int, bits: int, kind: str = "noise") -> np.ndarray:
    top = (1 << bits) - 1
    if kind == "noise":
        return RNG.integers(0, top + 1, (height, width, channels)).astype(DTYPES[bits])
    # smooth: what normal and height maps look like, so that filters and deflate matter
    y, x = np.mgrid[0:height, 0:width]
    planes = [(np.sin(x / (7 + k) + y / (11 + 2 * k)) * 0.5 + 0.5) for k in range(channels)]
    return np.rint(np.dstack(planes) * top).astype(DTYPES[bits])


def zlib_samples(data: bytes) -> np.ndarray:
    """An independent decode of a non-interlaced 8/16-bit PNG: chunks, CRCs and zlib by
    hand, the five filters undone row by row in Python integers (PNG spec, section 9)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    offset, compressed, ihdr = 8, b"", None
    while offset < len(data):
        length, kind = struct.unpack(">I4s", data[offset : offset + 8])
        body = data[offset + 8 : offset + 8 + length]
        assert struct.unpack(">I", data[offset + 8 + length : offset + 12 + length])[0] == zlib.crc32(kind + body)
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            compressed += body
        offset += 12 + length
    width, height, bits, colour_type, _, _, interlace = ihdr
    assert interlace == 0
    channels = {0: 1, 4: 2, 2: 3, 6: 4}[colour_type]
    bpp, row_bytes = channels * bits // 8, width * channels * bits // 8
    raw = zlib.decompress(compressed)  # checks the Adler-32
    assert len(raw) == height * (row_bytes + 1)
    previous, rows = [0] * row_bytes, []
    for r in range(height):
        kind, line = raw[r * (row_bytes + 1)], list(raw[r * (row_bytes + 1) + 1 : (r + 1) * (row_bytes + 1)])
        for i in range(row_bytes):
            a = line[i - bpp] if i >= bpp else 0
            b = previous[i]
            c = previous[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) % 256
            elif kind == 2:
                line[i] = (line[i] + b) % 256
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) % 256
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) % 256
            else:
                assert kind == 0
        rows.append(line)
        previous = line
    flat = np.array(rows, dtype=np.uint8)
    samples = flat.view(">u2").astype(np.uint16) if bits == 16 else flat
    return samples.reshape(height, width, channels)


def filter_types(data: bytes) -> set[int]:
    offset, compressed = 8, b""
    width, height, bits, colour_type = struct.unpack(">IIBB", data[16:26])
    while offset < len(data):
        length, kind = struct.unpack(">I4s", data[offset : offset + 8])
        if kind == b"IDAT":
            compressed += data[offset + 8 : offset + 8 + length]
        offset += 12 + length
    raw = zlib.decompress(compressed)
    row = len(raw) // height
    return {raw[r * row] for r in range(height)}


def pypng_samples(path) -> np.ndarray:
    width, height, rows, info = png.Reader(filename=str(path)).read()
    return np.vstack([np.asarray(r, dtype=np.uint16) for r in rows]).reshape(height, width, info["planes"])


# --- the writer -----------------------------------------------------------------------------


@pytest.mark.parametrize("compression", ["fast", "small"])
@pytest.mark.parametrize(("bits", "channels"), [(8, 1), (8, 2), (8, 3), (8, 4), (16, 1), (16, 2), (16, 3), (16, 4)])
def test_every_setting_writes_exact_pixels_every_decoder_agrees(tmp_path, blocks, decoder, compression, bits,
                                                                  channels):
    pixels = np.concatenate([pixels_of(9, 23, channels, bits), pixels_of(14, 23, channels, bits, "smooth")])
    path = write_png(tmp_path / "x.png", pixels, bits=bits, compression=compression)
    data = path.read_bytes()
    if blocks != "one block":
        assert data.count(b"IDAT") > 3  # really cut into blocks
    np.testing.assert_array_equal(zlib_samples(data), pixels)
    np.testing.assert_array_equal(pypng_samples(path), pixels)
    loaded = load_image(path)
    assert loaded.bits == bits and loaded.pixels.dtype == DTYPES[bits]
    np.testing.assert_array_equal(loaded.pixels, pixels)
    if bits == 8 or channels == 1:  # what Pillow keeps exactly
        with Image.open(path) as image:
            np.testing.assert_array_equal(np.asarray(image).reshape(pixels.shape), pixels)


@pytest.mark.parametrize("kind", ["noise", "smooth"])
@pytest.mark.parametrize(("bits", "channels"), [(8, 4), (8, 1), (16, 3), (16, 4)])
def test_small_is_never_larger_than_fast_and_decodes_the_same(tmp_path, blocks, kind, bits, channels):
    pixels = pixels_of(40, 64, channels, bits, kind)
    fast = write_png(tmp_path / "fast.png", pixels, bits=bits, compression="fast")
    small = write_png(tmp_path / "small.png", pixels, bits=bits, compression="small")
    assert small.stat().st_size <= fast.stat().st_size
    np.testing.assert_array_equal(zlib_samples(fast.read_bytes()), zlib_samples(small.read_bytes()))
    np.testing.assert_array_equal(load_image(small).pixels, pixels)


def test_small_is_smaller_on_a_smooth_map(tmp_path):
    # level 6 against level 1 run-length: on a smooth map the difference is large
    pixels = pixels_of(128, 128, 4, 8, "smooth")
    fast = write_png(tmp_path / "fast.png", pixels, compression="fast").stat().st_size
    small = write_png(tmp_path / "small.png", pixels, compression="small").stat().st_size
    assert small < 0.9 * fast, (small, fast)


def test_fast_uses_only_the_fast_filters_small_may_use_all(tmp_path):
    pixels = np.concatenate([pixels_of(16, 48, 3, 8), pixels_of(32, 48, 3, 8, "smooth")])
    assert filter_types(write_png(tmp_path / "f.png", pixels, compression="fast").read_bytes()) <= set(FAST_FILTERS)
    assert filter_types(write_png(tmp_path / "s.png", pixels, compression="small").read_bytes()) <= set(ALL_FILTERS)


@pytest.mark.parametrize("kind", ALL_FILTERS)
@pytest.mark.parametrize("bits", [8, 16])
def test_each_filter_type_alone_decodes_exactly(tmp_path, kind, bits):
    """Every filter, forced on every row, against the by-hand decoder and pypng."""
    pixels = np.concatenate([pixels_of(6, 19, 3, bits), pixels_of(9, 19, 3, bits, "smooth")])
    settings = png_writer.PngCompression((png_writer.Encoding((kind,), 6),))
    stream = io.BytesIO()
    png_writer.encode_png(stream, pixels, bits, settings)
    data = stream.getvalue()
    assert filter_types(data) == {kind}
    np.testing.assert_array_equal(zlib_samples(data), pixels)
    (tmp_path / "k.png").write_bytes(data)
    np.testing.assert_array_equal(pypng_samples(tmp_path / "k.png"), pixels)


@pytest.mark.parametrize("filters", [FAST_FILTERS, ALL_FILTERS])
def test_each_row_gets_the_filter_of_least_cost(filters):
    """libpng's heuristic: the chosen row's sum of |signed byte| is the least of the
    candidates (the candidates computed one type at a time)."""
    rows = np.concatenate([RNG.integers(0, 256, (5, 30)), np.cumsum(RNG.integers(0, 4, (7, 30)), axis=1) % 256])
    rows = rows.astype(np.uint8)
    previous = RNG.integers(0, 256, 30).astype(np.uint8)
    chosen = filter_rows(rows, previous, 3, filters)

    def cost(line: np.ndarray) -> int:
        return int(np.minimum(line, 256 - line.astype(int)).sum())

    single = {k: filter_rows(rows, previous, 3, (k,)) for k in filters}
    for r in range(rows.shape[0]):
        assert chosen[r, 0] in filters
        np.testing.assert_array_equal(chosen[r], single[int(chosen[r, 0])][r])
        assert cost(chosen[r, 1:]) == min(cost(single[k][r, 1:]) for k in filters)


def test_unknown_compression_is_refused_before_writing(tmp_path):
    with pytest.raises(ValueError, match="compression must be one of fast, small, not 'tiny'"):
        write_png(tmp_path / "x.png", np.zeros((2, 2), np.uint8), compression="tiny")
    assert list(tmp_path.iterdir()) == []


def test_a_failing_stream_stops_the_threads_and_leaves_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(png_writer, "BLOCK_BYTES", 100)
    written = []

    def fail_after_three(stream, kind, data):
        written.append(kind)
        if len(written) > 3:
            raise OSError(28, "No space left on device")

    monkeypatch.setattr(png_writer, "_write_chunk", fail_after_three)
    from bumpkit.errors import OutputError

    with pytest.raises(OutputError, match="no space left on device"):
        write_png(tmp_path / "x.png", pixels_of(200, 30, 4, 8))
    assert list(tmp_path.iterdir()) == []


# --- 16-bit files from other encoders ------------------------------------------------------


def spec_png(pixels: np.ndarray, *, filter_type: int, extra_chunks=(), idat_size: int = 64) -> bytes:
    """A 16-bit PNG made here from the specification: ``filter_type`` on every row (in
    Python integers), ancillary chunks before IDAT, the stream cut into small IDATs."""
    height, width, channels = pixels.shape
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    bpp = 2 * channels
    raw_rows = [list(pixels[r].astype(">u2").tobytes()) for r in range(height)]
    out, previous = bytearray(), [0] * (width * bpp)
    for line in raw_rows:
        out.append(filter_type)
        for i, x in enumerate(line):
            a = line[i - bpp] if i >= bpp else 0
            b = previous[i]
            c = previous[i - bpp] if i >= bpp else 0
            p = a + b - c
            paeth = a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else b if abs(p - b) <= abs(p - c) else c
            out.append((x - (0, a, b, (a + b) // 2, paeth)[filter_type]) % 256)
        previous = line
    stream = zlib.compress(bytes(out), 9)

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    parts = [b"\x89PNG\r\n\x1a\n", chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 16, colour_type, 0, 0, 0))]
    parts += [chunk(kind, body) for kind, body in extra_chunks]
    parts += [chunk(b"IDAT", stream[i : i + idat_size]) for i in range(0, len(stream), idat_size)]
    parts.append(chunk(b"IEND", b""))
    return b"".join(parts)


ANCILLARY = (
    (b"gAMA", struct.pack(">I", 45455)),  # 1 / 2.2: must not be applied
    (b"cHRM", struct.pack(">8I", 31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000)),
    (b"sRGB", b"\x00"),
    (b"tEXt", b"Comment\x00written by the test"),
)


@pytest.mark.parametrize("channels", [2, 3, 4])
@pytest.mark.parametrize("filter_type", ALL_FILTERS)
def test_16_bit_files_from_a_spec_encoder_read_as_stored(tmp_path, decoder, channels, filter_type):
    pixels = np.concatenate([pixels_of(5, 11, channels, 16), pixels_of(6, 11, channels, 16, "smooth")])
    path = tmp_path / "spec.png"
    path.write_bytes(spec_png(pixels, filter_type=filter_type, extra_chunks=ANCILLARY))
    loaded = load_image(path)
    assert loaded.bits == 16
    np.testing.assert_array_equal(loaded.pixels, pixels)
    np.testing.assert_array_equal(read_image(path), pixels.astype(np.float32) / np.float32(65535))


@pytest.mark.parametrize("channels", [2, 3, 4])
@pytest.mark.parametrize("interlace", [False, True])
def test_16_bit_files_from_pypng_read_as_stored(tmp_path, decoder, channels, interlace):
    pixels = pixels_of(13, 17, channels, 16)
    writer = png.Writer(17, 13, greyscale=channels == 2, alpha=channels != 3, bitdepth=16, interlace=interlace,
                        gamma=0.45455)
    with open(tmp_path / "p.png", "wb") as stream:
        writer.write(stream, pixels.reshape(13, -1).tolist())
    np.testing.assert_array_equal(load_image(tmp_path / "p.png").pixels, pixels)


def test_16_bit_rgb_colour_key_through_each_decoder(tmp_path, decoder):
    pixels = pixels_of(4, 6, 3, 16)
    pixels[1, 2] = pixels[3, 5] = (1, 2, 3)
    path = tmp_path / "key.png"
    path.write_bytes(spec_png(pixels, filter_type=4, extra_chunks=[(b"tRNS", struct.pack(">HHH", 1, 2, 3))]))
    loaded = load_image(path)
    np.testing.assert_array_equal(loaded.pixels[:, :, :3], pixels)
    expected_alpha = np.where((pixels == (1, 2, 3)).all(axis=2), 0, 65535)
    np.testing.assert_array_equal(loaded.pixels[:, :, 3], expected_alpha)


def test_pillow_files_still_read_as_before(tmp_path, decoder):
    """Pillow writes no 16-bit colour PNG; its 16-bit grey, 8-bit and palette files go
    through Pillow's own decoder whatever the 16-bit path."""
    grey16 = pixels_of(7, 9, 1, 16)[:, :, 0]
    Image.fromarray(grey16).save(tmp_path / "g16.png")
    np.testing.assert_array_equal(load_image(tmp_path / "g16.png").pixels[:, :, 0], grey16)
    rgba8 = pixels_of(7, 9, 4, 8)
    Image.fromarray(rgba8).save(tmp_path / "c8.png")
    np.testing.assert_array_equal(load_image(tmp_path / "c8.png").pixels, rgba8)
    indices = RNG.integers(0, 4, (5, 5)).astype(np.uint8)
    palette = Image.fromarray(indices, mode="P")
    palette.putpalette([10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120])
    palette.save(tmp_path / "p.png")
    expected = np.array([[10, 20, 30], [40, 50, 60], [70, 80, 90], [100, 110, 120]], np.uint8)[indices]
    np.testing.assert_array_equal(load_image(tmp_path / "p.png").pixels, expected)


# --- damaged 16-bit files -------------------------------------------------------------------


DAMAGE = ["cut in half", "cut inside IDAT", "no IEND", "a flipped byte in IDAT", "an IDAT whose zlib data is garbage",
          "half the rows in a valid stream"]


def damaged_files(data: bytes) -> dict[str, bytes]:
    idat = data.index(b"IDAT")
    return {
        "cut in half": data[: len(data) // 2],
        "cut inside IDAT": data[: idat + 40],
        "no IEND": data[: data.rindex(b"IEND") - 4],
        "a flipped byte in IDAT": data[: idat + 30] + bytes([data[idat + 30] ^ 0x5A]) + data[idat + 31 :],
        "an IDAT whose zlib data is garbage": spec_broken_stream(data),
        "half the rows in a valid stream": half_the_rows(data),
    }


def half_the_rows(data: bytes) -> bytes:
    """The file with its image data recompressed from the first half of its rows only:
    every chunk and the zlib stream are valid, rows are missing."""
    start = data.index(b"IDAT") - 4
    length = struct.unpack(">I", data[start : start + 4])[0]
    assert data[start + 12 + length + 4 : start + 12 + length + 8] == b"IEND"  # one IDAT chunk
    raw = zlib.decompress(data[start + 8 : start + 8 + length])
    body = zlib.compress(raw[: len(raw) // 2])
    return data[:start] + struct.pack(">I", len(body)) + b"IDAT" + body \
        + struct.pack(">I", zlib.crc32(b"IDAT" + body)) + data[start + 12 + length :]


def spec_broken_stream(data: bytes) -> bytes:
    """The file with its image data replaced by bytes that are no zlib stream (CRCs right)."""
    head = data[: data.index(b"IDAT") - 4]
    body = b"\x00\xff" * 40
    return head + struct.pack(">I", len(body)) + b"IDAT" + body + struct.pack(">I", zlib.crc32(b"IDAT" + body)) \
        + struct.pack(">I", 0) + b"IEND" + struct.pack(">I", zlib.crc32(b"IEND"))


@pytest.mark.parametrize("channels", [2, 3, 4])
@pytest.mark.parametrize("damage", DAMAGE)
def test_damaged_16_bit_files_give_the_one_line_error(tmp_path, decoder, channels, damage):
    good = write_png(tmp_path / "good.png", pixels_of(32, 32, channels, 16), bits=16).read_bytes()
    path = tmp_path / "bad.png"
    path.write_bytes(damaged_files(good)[damage])
    with pytest.raises(InputError) as excinfo:
        load_image(path)
    message = str(excinfo.value)
    assert message.startswith(f"{path}: ") and "\n" not in message, message
    assert "truncated or corrupt" in message, message
