"""Decoding 16-bit grey+alpha, RGB and RGBA PNG files, which Pillow reduces to 8 bits.

Two decoders give the same samples:

* pyspng (libspng, compiled; a core dependency, ~1 MB): RGB and RGBA, about 0.2 s for a
  2048 x 2048 RGBA16 file;
* pypng (pure Python): grey+alpha (libspng 0.7 has no 16-bit grey+alpha output), and
  every type where pyspng is not installed; about 6 s for the same file.

Before either decodes, :func:`check_chunks` walks the file's chunks: each must lie
inside the file with a matching CRC-32, and IEND must end the file, so a truncated or
damaged file is refused the same way whichever decoder is used (libspng, as pyspng
drives it, skips CRCs and accepts a missing IEND). Neither decoder applies gAMA, cHRM,
sRGB or iCCP: the samples are returned as stored. The tRNS colour key of an RGB file is
returned for :mod:`bumpkit.io.images` to turn into alpha.
"""

from __future__ import annotations

import importlib
import struct
import zlib
from typing import NamedTuple

import numpy as np

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PLANES = {2: 3, 4: 2, 6: 4}
"""PNG colour type -> samples per pixel, for the types decoded here."""


class Png16(NamedTuple):
    """Decoded samples ``(H, W, C)`` uint16 and the RGB colour key (None if none)."""

    pixels: np.ndarray
    colour_key: tuple[int, int, int] | None


class Chunks(NamedTuple):
    """What :func:`check_chunks` found: IHDR's colour type and the tRNS payload (None
    without one)."""

    colour_type: int
    transparency: bytes | None


class CorruptPng(ValueError):
    """The file is truncated or damaged; the message says where."""


def fast_decoder():
    """The pyspng module, or None where it is not installed (pypng decodes then)."""
    try:
        return importlib.import_module("pyspng")
    except ImportError:
        return None


def decode_png16(data: bytes) -> Png16:
    """Samples of a 16-bit PNG of colour type 2, 4 or 6, as stored (row 0 at the top).

    Raises
    ------
    CorruptPng
        A chunk is cut short or fails its CRC, IEND is missing, or the image data does
        not decode (a zlib error, too few rows).
    """
    chunks = check_chunks(data)
    planes = PLANES[chunks.colour_type]
    key = None
    if chunks.colour_type == 2 and chunks.transparency is not None and len(chunks.transparency) == 6:
        key = struct.unpack(">HHH", chunks.transparency)
    spng = fast_decoder() if planes in (3, 4) else None
    try:
        pixels = _with_pyspng(spng, data, planes) if spng is not None else _with_pypng(data, planes)
    except MemoryError:
        raise
    except CorruptPng:
        raise
    except Exception as exc:
        raise CorruptPng(" ".join(str(exc).split()) or type(exc).__name__) from exc
    return Png16(pixels, key)


def check_chunks(data: bytes) -> Chunks:
    """Walk the chunks: each within the file and its CRC right, IHDR first, at least one
    IDAT, IEND last; returns what the decoders leave to the caller."""
    view = memoryview(data)
    if bytes(view[:8]) != _SIGNATURE:
        raise CorruptPng("not a PNG signature")
    offset, colour_type, transparency, has_data = 8, None, None, False
    while True:
        if offset + 12 > len(data):
            raise CorruptPng("truncated: the file ends before its IEND chunk")
        length, kind = struct.unpack(">I4s", view[offset : offset + 8])
        end = offset + 12 + length
        if end > len(data):
            raise CorruptPng(f"truncated: a {_name(kind)} chunk runs past the end of the file")
        body = view[offset + 8 : offset + 8 + length]
        (stored,) = struct.unpack(">I", view[end - 4 : end])
        if zlib.crc32(body, zlib.crc32(kind)) != stored:
            raise CorruptPng(f"damaged: the CRC of a {_name(kind)} chunk does not match")
        if colour_type is None:
            if kind != b"IHDR" or length != 13:
                raise CorruptPng("no IHDR chunk first")
            colour_type = body[9]
        elif kind == b"tRNS":
            transparency = bytes(body)
        elif kind == b"IDAT":
            has_data = True
        elif kind == b"IEND":
            break
        offset = end
    if not has_data:
        raise CorruptPng("no IDAT chunk (no image data)")
    return Chunks(colour_type, transparency)


def _name(kind: bytes) -> str:
    return kind.decode("latin-1") if kind.isalpha() else repr(kind)


def _with_pyspng(spng, data: bytes, planes: int) -> np.ndarray:
    decoded = spng.load(data)  # RGBA16 for RGB and RGBA files, host byte order
    if decoded.dtype != np.uint16 or decoded.ndim != 3 or decoded.shape[2] != 4:
        raise CorruptPng(f"pyspng returned {decoded.dtype} {decoded.shape}")
    return decoded if planes == 4 else np.ascontiguousarray(decoded[:, :, :3])


def _with_pypng(data: bytes, planes: int) -> np.ndarray:
    import png

    width, height, rows, info = png.Reader(bytes=data).read()
    out = np.empty((height, width * planes), dtype=np.uint16)
    count = 0
    for count, row in enumerate(rows, start=1):
        out[count - 1] = row
    if count != height:
        raise CorruptPng(f"{count} of {height} rows present")
    return out.reshape(height, width, planes)
