"""PNG output, 8 or 16 bits per channel, 1 to 4 channels, written atomically.

Pillow cannot write 16-bit grey+alpha, RGB or RGBA PNG files, so the encoder is here:
zlib for the compression, numpy for choosing a filter per row (the usual
minimum-sum-of-absolute-differences heuristic, as in libpng).
"""

from __future__ import annotations

import pathlib
import struct
import zlib
from collections.abc import Iterable, Iterator
from typing import BinaryIO

import numpy as np

from bumpkit.io._arrays import image_planes
from bumpkit.io.atomic import PathLike, atomic_output

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPE = {1: 0, 2: 4, 3: 2, 4: 6}  # channel count -> PNG colour type (L, LA, RGB, RGBA)
_BLOCK_BYTES = 1 << 22  # rows are filtered in blocks of about this many bytes


def write_png(
    path: PathLike,
    array: np.ndarray,
    *,
    bits: int = 8,
    protect: Iterable[PathLike] = (),
) -> pathlib.Path:
    """Write an image array as a PNG file, atomically.

    Parameters
    ----------
    path
        Output file; its folder must exist.
    array
        Shape ``(H, W)`` or ``(H, W, C)`` with ``C`` in 1..4 (L, LA, RGB, RGBA); row 0
        is the top row of the image. Floating-point values are clipped to [0, 1] and
        stored as ``round(v * (2**bits - 1))`` (ties to even, like Python's ``round``).
        Integer arrays are stored as they are and must lie in ``0 .. 2**bits - 1``.
    bits
        8 or 16 bits per channel; 16 works for every channel count.
    protect
        Input files that must not be overwritten.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError, TypeError
        The array has an unsupported shape, dtype or values (NaN, integers out of range).
    OutputError
        As for :func:`bumpkit.io.atomic_output`, and for errors while writing (a full
        disk, say); no partial file is left behind.
    """
    pixels = to_png_samples(array, bits)
    target = pathlib.Path(path)
    with atomic_output(target, protect=protect) as temp, open(temp, "wb") as stream:
        encode_png(stream, pixels, bits)
    return target


def to_png_samples(array: np.ndarray, bits: int) -> np.ndarray:
    """Validate ``array`` and return it as ``(H, W, C)`` unsigned samples of ``bits`` bits."""
    if bits not in (8, 16):
        raise ValueError(f"bits must be 8 or 16, not {bits!r}")
    data = image_planes(array)
    top = (1 << bits) - 1
    dtype = np.uint8 if bits == 8 else np.uint16
    if np.issubdtype(data.dtype, np.floating):
        if not np.isfinite(data).all():
            raise ValueError("image array contains NaN or infinite values")
        # float64 so that v = k / top round-trips to k for every k, even from float32.
        scaled = np.clip(data.astype(np.float64), 0.0, 1.0) * top
        return np.rint(scaled).astype(dtype)
    if np.issubdtype(data.dtype, np.integer):
        low, high = int(data.min()), int(data.max())
        if low < 0 or high > top:
            raise ValueError(f"{bits}-bit PNG samples must lie in 0..{top}, got {low}..{high}")
        return data.astype(dtype, copy=False)
    raise TypeError(f"unsupported image array dtype {data.dtype}")


def encode_png(stream: BinaryIO, pixels: np.ndarray, bits: int) -> None:
    """Write ``pixels`` (``(H, W, C)`` uint8 for 8 bits, uint16 for 16) as a PNG stream."""
    height, width, channels = pixels.shape
    header = struct.pack(">IIBBBBB", width, height, bits, _COLOUR_TYPE[channels], 0, 0, 0)
    stream.write(_SIGNATURE)
    stream.write(_chunk(b"IHDR", header))
    # PNG stores 16-bit samples big-endian.
    raw = pixels.astype(">u2" if bits == 16 else np.uint8, copy=False)
    rows = np.ascontiguousarray(raw).view(np.uint8).reshape(height, -1)
    compressor = zlib.compressobj(6)
    for block in _filtered_blocks(rows, channels * bits // 8):
        data = compressor.compress(block)
        if data:
            stream.write(_chunk(b"IDAT", data))
    stream.write(_chunk(b"IDAT", compressor.flush()))
    stream.write(_chunk(b"IEND", b""))


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _filtered_blocks(rows: np.ndarray, bpp: int) -> Iterator[bytes]:
    """Yield the filtered scanlines (filter byte + data) a block of rows at a time."""
    height, row_bytes = rows.shape
    step = max(1, _BLOCK_BYTES // row_bytes)
    previous = np.zeros(row_bytes, dtype=np.uint8)
    for start in range(0, height, step):
        block = rows[start : start + step]
        yield _filter_block(block, previous, bpp).tobytes()
        previous = block[-1]


def _filter_block(block: np.ndarray, previous: np.ndarray, bpp: int) -> np.ndarray:
    # uint8 arithmetic wraps modulo 256, which is how the PNG filters are defined.
    x = block
    up = np.vstack([previous[np.newaxis], x[:-1]])
    left = np.zeros_like(x)
    left[:, bpp:] = x[:, :-bpp]
    up_left = np.zeros_like(x)
    up_left[:, bpp:] = up[:, :-bpp]
    average = (left >> 1) + (up >> 1) + (left & up & 1)  # floor((left + up) / 2) without overflow
    paeth = _paeth(left.astype(np.int16), up.astype(np.int16), up_left.astype(np.int16))
    candidates = np.stack([x, x - left, x - up, x - average, x - paeth.astype(np.uint8)])
    # Cost of a filtered row: sum of |byte| with bytes read as signed (libpng's heuristic);
    # min(u, 256 - u) is that absolute value for an unsigned byte u.
    cost = np.minimum(candidates, -candidates).sum(axis=2, dtype=np.uint32)
    choice = cost.argmin(axis=0)
    out = np.empty((x.shape[0], x.shape[1] + 1), dtype=np.uint8)
    out[:, 0] = choice
    out[:, 1:] = candidates[choice, np.arange(x.shape[0])]
    return out


def _paeth(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    p = a + b - c
    pa, pb, pc = np.abs(p - a), np.abs(p - b), np.abs(p - c)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))
