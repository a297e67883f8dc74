"""Radiance .hdr files: flat and run-length encoded scanlines, both row orders, RGBE
decoded as (c / 256) 2^(e - 128); every malformed file is a one-line error naming it."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.io.radiance_hdr import read_radiance_hdr


def rgbe_pixels(height: int, width: int) -> np.ndarray:
    rng = np.random.default_rng(3)
    out = rng.integers(0, 256, (height, width, 4), dtype=np.uint8)
    out[..., 3] = rng.integers(120, 140, (height, width))
    out[0, 0, 3] = 0  # black
    out[1, : width // 2, :] = (200, 100, 50, 130)  # a run for the encoder
    return out


def rle_channel(values: np.ndarray) -> bytes:
    """Runs (>= 3 equal values) as 128 + n, value; the rest as literal blocks."""
    out, i, n = bytearray(), 0, len(values)
    while i < n:
        j = i
        while j < n and j - i < 127 and values[j] == values[i]:
            j += 1
        if j - i >= 3:
            out += bytes([128 + j - i, values[i]])
            i = j
            continue
        j = i
        while j < n and j - i < 128 and not (j + 2 < n and values[j] == values[j + 1] == values[j + 2]):
            j += 1
        out += bytes([j - i]) + bytes(values[i:j])
        i = j
    return bytes(out)


def write_hdr(path, pixels: np.ndarray, *, rle: bool, order: str = "-Y") -> None:
    height, width = pixels.shape[:2]
    rows = pixels if order == "-Y" else pixels[::-1]
    body = bytearray()
    for row in rows:
        if rle:
            body += bytes([2, 2, width >> 8, width & 255])
            for channel in range(4):
                body += rle_channel(row[:, channel])
        else:
            body += row.tobytes()
    header = f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n{order} {height} +X {width}\n".encode()
    path.write_bytes(header + bytes(body))


def decoded(pixels: np.ndarray) -> np.ndarray:
    e = pixels[..., 3].astype(np.int32)
    scale = np.where(e > 0, 2.0 ** (e - 136), 0.0)
    return pixels[..., :3] * scale[..., None]


@pytest.mark.parametrize("rle", [False, True])
@pytest.mark.parametrize("order", ["-Y", "+Y"])
def test_pixels_decode_as_rgbe(tmp_path, rle, order):
    pixels = rgbe_pixels(5, 40)
    path = tmp_path / "env.hdr"
    write_hdr(path, pixels, rle=rle, order=order)
    image = read_radiance_hdr(path)
    assert image.dtype == np.float32 and image.shape == (5, 40, 3)
    np.testing.assert_allclose(image, decoded(pixels), rtol=1e-6)
    assert image[0, 0].max() == 0.0


@pytest.mark.parametrize("mutate, message", [
    (lambda data: b"P6" + data[2:], "not a Radiance HDR file"),
    (lambda data: data.replace(b"\n\n", b"\n"), "no end"),
    (lambda data: data.replace(b"-Y 5 +X 40", b"+X 40 -Y 5"), "resolution line"),
    (lambda data: data.replace(b"32-bit_rle_rgbe", b"32-bit_rle_xyze"), "pixel format"),
    (lambda data: data[:-30], "truncated"),
])
def test_a_broken_file_is_one_line_naming_it(tmp_path, mutate, message):
    path = tmp_path / "env.hdr"
    write_hdr(path, rgbe_pixels(5, 40), rle=True)
    path.write_bytes(mutate(path.read_bytes()))
    with pytest.raises(InputError, match=message) as caught:
        read_radiance_hdr(path)
    assert str(caught.value).startswith(str(path)) and "\n" not in str(caught.value)


def test_a_missing_or_empty_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_radiance_hdr(tmp_path / "none.hdr")
    (tmp_path / "empty.hdr").write_bytes(b"")
    with pytest.raises(InputError, match="empty"):
        read_radiance_hdr(tmp_path / "empty.hdr")
