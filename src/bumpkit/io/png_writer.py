"""PNG output, 8 or 16 bits per channel, 1 to 4 channels, written atomically.

Pillow cannot write 16-bit grey+alpha, RGB or RGBA PNG files, so the encoder is here:
numpy chooses a filter per row (:mod:`bumpkit.io.png_filters`) and zlib compresses. The
rows are encoded in blocks of about :data:`BLOCK_BYTES`, several at once in threads
(numpy and zlib release the GIL): each block is its own raw deflate stream ended by a
sync flush, so that the blocks, written in order, make one zlib stream (the way pigz
splits its work), whose Adler-32 the writing thread keeps.

Two settings (:data:`COMPRESSION`), both lossless:

``fast`` (default)
    filters None/Sub/Up, deflate level 1 with the run-length strategy (``Z_RLE``).
``small``
    each block also encoded with filters None/Sub/Up and with all five filters at level 6
    with ``Z_FILTERED`` (libpng's defaults); the smallest of the three is kept, so a
    ``small`` file is never larger than the ``fast`` one.

Measured on the 4096 x 4096 RGBA normal map of ``bumpkit bench --only bake``: see
docs/reference/baking.md, "PNG encoding".
"""

from __future__ import annotations

import os
import pathlib
import struct
import zlib
from collections import deque
from collections.abc import Iterable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import BinaryIO

import numpy as np

from bumpkit.io._arrays import image_planes
from bumpkit.io.atomic import PathLike, atomic_output
from bumpkit.io.png_filters import ALL_FILTERS, FAST_FILTERS, filter_rows

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPE = {1: 0, 2: 4, 3: 2, 4: 6}  # channel count -> PNG colour type (L, LA, RGB, RGBA)

BLOCK_BYTES = 1 << 21
"""Raw bytes of the rows encoded as one block (at least one row)."""

MAX_THREADS = 4
"""Most blocks encoded at once (fewer on a machine with fewer cores)."""


@dataclass(frozen=True)
class Encoding:
    """One way to encode a block: the filters to choose from per row, then zlib."""

    filters: tuple[int, ...]
    level: int
    strategy: int = zlib.Z_DEFAULT_STRATEGY


@dataclass(frozen=True)
class PngCompression:
    """How :func:`encode_png` compresses: every block is encoded each way in ``tries``
    and the shortest result kept; ``threads``: blocks in parallel (else one at a time)."""

    tries: tuple[Encoding, ...]
    threads: bool = True


_FAST = Encoding(FAST_FILTERS, 1, zlib.Z_RLE)

COMPRESSION: dict[str, PngCompression] = {
    "fast": PngCompression((_FAST,)),
    "small": PngCompression((_FAST, Encoding(FAST_FILTERS, 6, zlib.Z_FILTERED),
                             Encoding(ALL_FILTERS, 6, zlib.Z_FILTERED))),
}
"""``--compression`` name -> settings (module docstring)."""

EARLIER_ENCODER = PngCompression((Encoding(ALL_FILTERS, 6),), threads=False)
"""The encoder bumpkit had before the two settings (all five filters, zlib's default
level, one thread): the baseline of ``bumpkit bench --only bake``."""


def write_png(
    path: PathLike,
    array: np.ndarray,
    *,
    bits: int = 8,
    compression: str = "fast",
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
    compression
        ``"fast"`` or ``"small"`` (:data:`COMPRESSION`); the pixels are the same.
    protect
        Input files that must not be overwritten.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError, TypeError
        The array has an unsupported shape, dtype or values (NaN, integers out of range),
        or ``compression`` is unknown.
    OutputError
        As for :func:`bumpkit.io.atomic_output`, and for errors while writing (a full
        disk, say); no partial file is left behind.
    """
    settings = compression_settings(compression)
    pixels = to_png_samples(array, bits)
    target = pathlib.Path(path)
    with atomic_output(target, protect=protect) as temp, open(temp, "wb") as stream:
        encode_png(stream, pixels, bits, settings)
    return target


def compression_settings(name: str) -> PngCompression:
    """:data:`COMPRESSION` ``[name]``; a ValueError naming the choices otherwise."""
    try:
        return COMPRESSION[name]
    except (KeyError, TypeError):
        raise ValueError(f"compression must be one of {', '.join(COMPRESSION)}, not {name!r}") from None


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


def encode_png(stream: BinaryIO, pixels: np.ndarray, bits: int,
               compression: PngCompression = COMPRESSION["fast"]) -> None:
    """Write ``pixels`` (``(H, W, C)`` uint8 for 8 bits, uint16 for 16) as a PNG stream:
    signature, IHDR, one IDAT chunk per block, IEND."""
    height, width, channels = pixels.shape
    header = struct.pack(">IIBBBBB", width, height, bits, _COLOUR_TYPE[channels], 0, 0, 0)
    stream.write(_SIGNATURE)
    _write_chunk(stream, b"IHDR", header)
    bpp = channels * bits // 8
    step = max(1, BLOCK_BYTES // (width * bpp))
    starts = range(0, height, step)
    # zlib header: deflate with a 32 KiB window, FLEVEL from the highest level used
    zlib_header = b"\x78\x01" if max(t.level for t in compression.tries) < 6 else b"\x78\x9c"
    adler = zlib.adler32(b"")
    last = len(starts) - 1
    for index, (filtered, deflated) in enumerate(_encoded_blocks(pixels, bits, bpp, starts, step, compression)):
        adler = zlib.adler32(filtered, adler)
        data = (zlib_header if index == 0 else b"") + deflated + (struct.pack(">I", adler) if index == last else b"")
        _write_chunk(stream, b"IDAT", data)
    _write_chunk(stream, b"IEND", b"")


def _encoded_blocks(pixels: np.ndarray, bits: int, bpp: int, starts: range, step: int,
                    compression: PngCompression) -> Iterator[tuple[bytes, bytes]]:
    """(filtered bytes, their raw deflate stream) per block, in order; with threads, at
    most twice as many blocks in flight as threads, so memory stays a few blocks."""
    last = starts[-1]

    def encode(start: int) -> tuple[bytes, bytes]:
        rows = _scanlines(pixels[max(0, start - 1) : start + step], bits)
        previous = rows[0] if start else np.zeros(rows.shape[1], dtype=np.uint8)
        block = rows[1:] if start else rows
        return _encode_block(block, previous, bpp, compression.tries, final=start == last)

    threads = _thread_count() if compression.threads and len(starts) > 1 else 1
    if threads == 1:
        yield from map(encode, starts)
        return
    pool = ThreadPoolExecutor(threads, thread_name_prefix="bumpkit-png")
    try:
        pending: deque = deque()
        for start in starts:
            pending.append(pool.submit(encode, start))
            if len(pending) >= 2 * threads:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()
    finally:
        # a failed write stops the generator: blocks not started are dropped
        pool.shutdown(wait=True, cancel_futures=True)


def _thread_count() -> int:
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on every platform
        cores = os.cpu_count() or 1
    return max(1, min(MAX_THREADS, cores))


def _scanlines(pixels: np.ndarray, bits: int) -> np.ndarray:
    """Rows of samples as raw scanline bytes ``(n, W * C * bits / 8)``; PNG stores 16-bit
    samples big-endian."""
    raw = np.ascontiguousarray(pixels, dtype=">u2" if bits == 16 else np.uint8)
    return raw.view(np.uint8).reshape(pixels.shape[0], -1)


def _encode_block(rows: np.ndarray, previous: np.ndarray, bpp: int, tries: tuple[Encoding, ...], *,
                  final: bool) -> tuple[bytes, bytes]:
    """The shortest of ``tries`` for one block: (its filtered bytes, their raw deflate
    stream, sync-flushed, or finished for the ``final`` block)."""
    best: tuple[bytes, bytes] | None = None
    filtered_by: dict[tuple[int, ...], bytes] = {}
    for way in tries:
        if way.filters not in filtered_by:
            filtered_by[way.filters] = filter_rows(rows, previous, bpp, way.filters).tobytes()
        filtered = filtered_by[way.filters]
        compressor = zlib.compressobj(way.level, zlib.DEFLATED, -15, 9, way.strategy)
        deflated = compressor.compress(filtered) + compressor.flush(zlib.Z_FINISH if final else zlib.Z_SYNC_FLUSH)
        if best is None or len(deflated) < len(best[1]):
            best = (filtered, deflated)
    assert best is not None
    return best


def _write_chunk(stream: BinaryIO, kind: bytes, data: bytes) -> None:
    """Length, type, data, CRC-32 of type and data."""
    stream.write(struct.pack(">I", len(data)) + kind)
    stream.write(data)
    stream.write(struct.pack(">I", zlib.crc32(data, zlib.crc32(kind))))
