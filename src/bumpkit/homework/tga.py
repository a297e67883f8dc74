"""TGA files read the way ggsample09 reads them, and written the way its files are made.

ggsample09's loader (``docs/lecture/10-ggsample09.md#rows-and-channels``) keeps a TGA's
pixel bytes exactly as they are stored and picks the OpenGL pixel format from the pixel
size alone:

=========  ===============  ==========================================
bytes/px   format           what the colour texture (RGBA8) then holds
=========  ===============  ==========================================
1          ``GL_RED``       (grey, 0, 0, 1)
2          ``GL_RG``        (grey, alpha, 0, 1)
3          ``GL_BGR``       (R, G, B, 1)
4          ``GL_BGRA``      (R, G, B, A)
=========  ===============  ==========================================

The rows are uploaded **in file order**, without looking at the header's origin bit, and
the columns likewise. A top-left-origin file (like the shipped ones) therefore puts the
image's top row at texture coordinate t = 0; a bottom-left-origin file puts its *bottom*
row there, so the same picture saved with the other origin appears upside down on the
sphere, exactly as it does in the original program. For the height map the original
takes the first byte of each pixel: the grey value of a grey file, the blue value of a
24/32-bit colour file.

Only what ggsample09 can read is accepted: truecolour and greyscale images, raw or
run-length encoded (types 2, 3, 10, 11), 8/16/24/32 bits per pixel. The image ID field
and any colour map are skipped. Everything else is an :class:`~bumpkit.errors.InputError`
naming the file.
"""

from __future__ import annotations

import os
import pathlib
import struct
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from bumpkit.errors import InputError
from bumpkit.io import atomic_output
from bumpkit.io.image_files import read_image_bytes
from bumpkit.i18n import N_, Text

PathLike = str | os.PathLike[str]

HEADER_BYTES = 18
_TRUECOLOUR, _GREY, _RLE = 2, 3, 8
_TOP_ORIGIN_BIT = 0x20
_RIGHT_ORIGIN_BIT = 0x10
_GL_FORMATS = {1: "GL_RED", 2: "GL_RG", 3: "GL_BGR", 4: "GL_BGRA"}
_MAX_PACKET = 128


@dataclass(frozen=True)
class TgaImage:
    """A TGA file's pixels as stored.

    Attributes
    ----------
    path
        The file it came from.
    stored
        uint8 ``(H, W, bytes per pixel)``: row 0 is the first row in the file, each pixel's
        bytes in file order (B, G, R[, A] for colour; grey[, alpha] for greyscale).
    top_origin
        The header says row 0 of the file is the top of the picture (descriptor bit 5).
    right_origin
        The header says each row runs right to left (descriptor bit 4).
    """

    path: pathlib.Path
    stored: np.ndarray
    top_origin: bool
    right_origin: bool

    @property
    def gl_format(self) -> str:
        """The pixel format ggsample09 uploads these bytes with."""
        return _GL_FORMATS[self.stored.shape[2]]

    def texture_rgba(self) -> np.ndarray:
        """uint8 ``(H, W, 4)``: what ggsample09's RGBA8 colour texture holds, row 0 = t = 0."""
        stored = self.stored
        rgba = np.zeros(stored.shape[:2] + (4,), dtype=np.uint8)
        rgba[..., 3] = 255
        depth = stored.shape[2]
        if depth <= 2:
            rgba[..., :depth] = stored
        else:
            rgba[..., :3] = stored[..., 2::-1]
            if depth == 4:
                rgba[..., 3] = stored[..., 3]
        return rgba

    def height_bytes(self) -> np.ndarray:
        """uint8 ``(H, W)``: the first byte of each pixel, the value ggsample09 takes as height."""
        return np.ascontiguousarray(self.stored[..., 0])

    def as_displayed(self) -> np.ndarray:
        """uint8 ``(H, W, C)`` in RGB(A)/L(A) order, row 0 = the top of the picture as the
        header's origin bits describe it (what an image viewer shows)."""
        pixels = self.stored
        if pixels.shape[2] >= 3:
            pixels = np.concatenate([pixels[..., 2::-1], pixels[..., 3:]], axis=2)
        if not self.top_origin:
            pixels = pixels[::-1]
        if self.right_origin:
            pixels = pixels[:, ::-1]
        return np.ascontiguousarray(pixels)


def _fail(path: PathLike, what: str) -> InputError:
    return InputError(Text(N_("{path}: {what}"), path=path, what=what))


def read_tga(path: PathLike) -> TgaImage:
    """Read a TGA file's pixels as stored (see the module notes for what is accepted)."""
    data = read_image_bytes(path)
    if len(data) < HEADER_BYTES:
        raise _fail(path, Text(N_("not a TGA file: {count} bytes, shorter than the 18-byte header"), count=len(data)))
    id_length, map_type, image_type = data[0], data[1], data[2]
    map_length, map_depth = struct.unpack("<H", data[5:7])[0], data[7]
    width, height = struct.unpack("<HH", data[12:16])
    bits, descriptor = data[16], data[17]
    kind = image_type & ~_RLE
    if image_type in (1, 9):
        raise _fail(path, Text(N_("colour-mapped (palette) TGA: ggsample09 would upload the palette indices, "
                                    "not the colours; save it as truecolour or greyscale")))
    if kind not in (_TRUECOLOUR, _GREY) or image_type not in (2, 3, 10, 11):
        raise _fail(path, Text(N_("not a TGA file ggsample09 can read (image type {image_type}; expected 2, 3, "
                                    "10 or 11)"), image_type=image_type))
    if map_type not in (0, 1):
        raise _fail(path, Text(N_("not a valid TGA file (colour map type {map_type})"), map_type=map_type))
    depth = bits // 8
    if bits % 8 or depth not in _GL_FORMATS:
        raise _fail(path, Text(N_("{bits} bits per pixel: ggsample09 reads 8, 16, 24 or 32"), bits=bits))
    if kind == _TRUECOLOUR and depth < 3:
        if depth == 2:
            raise _fail(path, Text(N_("{bits}-bit colour TGA: ggsample09 would read its bytes as grey + alpha; save "
                                      "it as 24- or 32-bit"), bits=bits))
        raise _fail(path, Text(N_("{bits}-bit colour TGA: ggsample09 would read its bytes as grey; save it as 24- or "
                                  "32-bit"), bits=bits))
    if kind == _GREY and depth > 2:
        raise _fail(path, Text(N_("{bits}-bit greyscale TGA: greyscale TGA files have 8 or 16 (grey + alpha) "
                                    "bits per pixel"), bits=bits))
    if width == 0 or height == 0:
        raise _fail(path, Text(N_("zero-size image ({width}x{height} pixels)"), width=width, height=height))
    offset = HEADER_BYTES + id_length + (map_length * ((map_depth + 7) // 8) if map_type == 1 else 0)
    size = width * height * depth
    if image_type & _RLE:
        raw = _decode_rle(path, data, offset, size, depth)
    else:
        raw = data[offset : offset + size]
        if len(raw) < size:
            raise _fail(path, Text(N_("truncated TGA file: {count} of {size} bytes of pixel data"), count=len(raw), size=size))
    stored = np.frombuffer(raw, dtype=np.uint8).reshape(height, width, depth).copy()
    return TgaImage(pathlib.Path(path), stored, bool(descriptor & _TOP_ORIGIN_BIT), bool(descriptor & _RIGHT_ORIGIN_BIT))


def _decode_rle(path: PathLike, data: bytes, offset: int, size: int, depth: int) -> bytes:
    """Run-length packets: a head byte, then one pixel repeated (head >= 128, count
    ``head - 127``) or ``head + 1`` literal pixels. Packets may cross rows."""
    out = bytearray(size)
    filled, cursor, end = 0, offset, len(data)
    while filled < size:
        if cursor >= end:
            raise _fail(path, Text(N_("truncated TGA file: run-length data ends after {done} of {total} "
                                        "pixels"), done=filled // depth, total=size // depth))
        head = data[cursor]
        cursor += 1
        count = (head & 0x7F) + 1
        if head & 0x80:
            chunk = data[cursor : cursor + depth] * count
            cursor += depth
        else:
            chunk = data[cursor : cursor + count * depth]
            cursor += count * depth
        if len(chunk) < count * depth:
            raise _fail(path, Text(N_("truncated TGA file: run-length data ends after {done} of {total} "
                                        "pixels"), done=filled // depth, total=size // depth))
        if filled + len(chunk) > size:
            raise _fail(path, Text(N_("corrupt TGA file: a run-length packet runs past the end of the image")))
        out[filled : filled + len(chunk)] = chunk
        filled += len(chunk)
    return bytes(out)


def encode_tga(pixels: np.ndarray, *, top_origin: bool = True, rle: bool = False) -> bytes:
    """A TGA file of ``pixels``.

    Parameters
    ----------
    pixels
        uint8 ``(H, W, C)``, C = 1 (L), 2 (LA), 3 (RGB) or 4 (RGBA), row 0 = the top of
        the picture.
    top_origin
        Store the top row first (descriptor bit 5 set, as ggsample09's own files are);
        otherwise the bottom row first, the TGA default.
    rle
        Run-length encode (image types 10/11) instead of storing raw pixels (2/3).
    """
    pixels = np.asarray(pixels)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] not in _GL_FORMATS:
        raise ValueError(f"TGA pixels must be uint8 (H, W, 1..4), got {pixels.dtype} {pixels.shape}")
    height, width, channels = pixels.shape
    if not (1 <= width <= 0xFFFF and 1 <= height <= 0xFFFF):
        raise ValueError(f"TGA sides must be 1..65535, got {width}x{height}")
    stored = pixels if channels <= 2 else np.concatenate([pixels[..., 2::-1], pixels[..., 3:]], axis=2)
    if not top_origin:
        stored = stored[::-1]
    image_type = (_GREY if channels <= 2 else _TRUECOLOUR) | (_RLE if rle else 0)
    alpha_bits = 8 if channels in (2, 4) else 0
    descriptor = alpha_bits | (_TOP_ORIGIN_BIT if top_origin else 0)
    header = struct.pack("<BBBHHBHHHHBB", 0, 0, image_type, 0, 0, 0, 0, 0, width, height, channels * 8, descriptor)
    body = b"".join(_rle_rows(stored)) if rle else np.ascontiguousarray(stored).tobytes()
    return header + body


def _rle_rows(stored: np.ndarray) -> Iterable[bytes]:
    """Packets per row (the TGA 2.0 advice): runs of 2+ equal pixels, literals between."""
    for row in stored:
        pixel_bytes = [bytes(p) for p in row]
        i, width = 0, len(pixel_bytes)
        while i < width:
            run = 1
            while i + run < width and run < _MAX_PACKET and pixel_bytes[i + run] == pixel_bytes[i]:
                run += 1
            if run >= 2:
                yield bytes([0x80 | (run - 1)]) + pixel_bytes[i]
                i += run
                continue
            start = i
            while i < width and i - start < _MAX_PACKET and not (i + 1 < width and pixel_bytes[i + 1] == pixel_bytes[i]):
                i += 1
            yield bytes([i - start - 1]) + b"".join(pixel_bytes[start:i])


def write_tga(path: PathLike, pixels: np.ndarray, *, top_origin: bool = True, rle: bool = False, protect: Iterable[PathLike] = ()) -> pathlib.Path:
    """Write :func:`encode_tga`'s file atomically (never over a file in ``protect``)."""
    data = encode_tga(pixels, top_origin=top_origin, rle=rle)
    target = pathlib.Path(path)
    with atomic_output(target, protect=protect) as temp:
        temp.write_bytes(data)
    return target
