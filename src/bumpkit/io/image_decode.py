"""Decoding an image's samples as stored, within the memory budget: 16-bit PNGs by
:mod:`bumpkit.io.png16`, everything else by Pillow (palettes expanded, colour keys made
alpha, bilevel to 0/255, copied out in row blocks). :func:`check_decode_memory` refuses an
image whose decoding and float conversion would exceed :mod:`bumpkit.budget` before any
pixel is decoded (the conventions: :mod:`bumpkit.io.images`)."""

from __future__ import annotations

import contextlib
import pathlib
import struct
import threading
from collections.abc import Iterator

import numpy as np
from PIL import Image, UnidentifiedImageError

from bumpkit.budget import check_memory, row_blocks
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import cannot_read, describe
from bumpkit.io.image_bytes import ImageBytes
from bumpkit.io.image_files import PngHeader, check_size, input_error
from bumpkit.io.png16 import CorruptPng, decode_png16

CONVERSION_OVERHEAD: int = 1 << 20
"""Bytes the memory estimate adds for row blocks and small objects while converting."""

_FORMATS = ("PNG", "JPEG", "BMP", "GIF", "WEBP", "TIFF", "TGA")  # TGA last: it has no magic number
_FORMAT_NAMES = "PNG, JPEG, TGA, BMP, GIF, WebP or TIFF"
_TGA_SUFFIXES = {".tga", ".icb", ".vda", ".vst"}
_pillow_limit_lock = threading.Lock()


def float_bytes(float_channels: int | None, channels: int) -> int:
    return 4 * (channels if float_channels is None else float_channels)


def check_decode_memory(path: pathlib.Path, width: int, height: int, mode: str, *, decoder: int, samples: int,
                         floats: int, after: int = 0, extra: int = 0) -> None:
    """Refuse an image whose decoding would exceed the memory budget.

    Bytes per pixel: ``decoder`` held by the decoder while the samples are copied out,
    ``samples`` for the samples, ``floats`` for the caller's float32 result, ``after``
    for what the caller's next steps hold beside that result (a texture upload's copy);
    ``extra`` bytes besides, and :data:`CONVERSION_OVERHEAD` for the row blocks. The
    need is the largest of the three stages:
    ``pixels * max(decoder + samples, samples + floats, floats + after) + extra + overhead``.
    """
    stages = max(decoder + samples, samples + floats, floats + after if floats else 0)
    need = width * height * stages + extra + CONVERSION_OVERHEAD
    size = f"{width}x{height}"
    check_memory(path, need, Text(N_("decoding this {size} {mode} image to float32 and uploading it as a texture"),
                                  size=size, mode=mode) if floats and after else
                 Text(N_("decoding this {size} {mode} image to float32"), size=size, mode=mode) if floats else
                 Text(N_("decoding this {size} {mode} image"), size=size, mode=mode))


def decode_png16_file(path: pathlib.Path) -> np.ndarray:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    try:
        decoded = decode_png16(data)
    except CorruptPng as exc:
        raise input_error(path, Text(N_("cannot decode 16-bit PNG: truncated or corrupt file ({exc})"), exc=exc)) from exc
    if decoded.colour_key is not None:
        return _add_colour_key_alpha(decoded.pixels, decoded.colour_key, 65535)
    return decoded.pixels


@contextlib.contextmanager
def _pillow_limit_lifted() -> Iterator[None]:
    # bumpkit checks its own limit (max_pixels) from the header right after opening,
    # before decoding. Pillow's default bomb limit (about 179 million pixels) is lower
    # than bumpkit.io.image_files.MAX_PIXELS and would refuse images bumpkit accepts, so it is lifted for the
    # open call only; the lock keeps concurrent loads from restoring the wrong value.
    with _pillow_limit_lock:
        saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = None
        try:
            yield
        finally:
            Image.MAX_IMAGE_PIXELS = saved


def _available_formats() -> tuple[str, ...]:
    Image.init()
    return tuple(name for name in _FORMATS if name in Image.OPEN)


def decode_with_pillow(
    path: pathlib.Path,
    head: bytes,
    png_header: PngHeader | None,
    max_pixels: int,
    float_channels: int | None,
    after: int = 0,
) -> np.ndarray:
    with _pillow_limit_lifted():
        try:
            started = "PNG" if png_header is not None else started_format(path, head)
            header = (Text(N_("truncated or corrupt {format} file"), format=started) if started is not None
                      else Text(N_("cannot read the image header")))
            with _pillow_failures(path, header):
                image = Image.open(path.stream() if isinstance(path, ImageBytes) else path, formats=_available_formats())
        except UnidentifiedImageError:
            raise _unidentified(path, head, started) from None
    with image:
        check_size(path, image.width, image.height, max_pixels)
        decoder, samples, channels = _pillow_costs(image)
        check_decode_memory(path, image.width, image.height, image.mode, decoder=decoder, samples=samples,
                             floats=float_bytes(float_channels, channels), after=after)
        # Covers truncation: ImageFile.LOAD_TRUNCATED_IMAGES is left False, so Pillow
        # raises instead of handing out a partly decoded image.
        with _pillow_failures(path, Text(N_("cannot decode {format} image"), format=image.format)):
            image.load()
        return _pillow_pixels(path, image, png_header)


@contextlib.contextmanager
def _pillow_failures(path, failed: Text):
    """Pillow's failures while ``failed`` as the file's one-line input errors: a possible
    decompression bomb said as such, anything else after ``failed``; an unidentified file
    and memory running out stay themselves (the caller and the budget deal with them)."""
    try:
        yield
    except (UnidentifiedImageError, MemoryError):
        raise
    except Image.DecompressionBombError as exc:
        raise input_error(path, Text(N_("refused as a possible decompression bomb: {describe}"), describe=describe(exc))) from exc
    except Exception as exc:
        raise input_error(path, Text(N_("{failed}: {describe}"), failed=failed, describe=describe(exc))) from exc


def _pillow_costs(image: Image.Image) -> tuple[int, int, int]:
    """(bytes per pixel Pillow holds while the samples are copied out, bytes per pixel of
    the samples, their channels) for an opened, not yet decoded image.

    Pillow stores 1, L and P images in 1 byte per pixel, I;16 in 2, every other mode in
    4; the samples are copied out (and converted) in row blocks. A colour key adds an
    alpha channel.
    """
    mode = image.mode
    core = 1 if mode in ("1", "L", "P") else 2 if mode.startswith("I;16") else 4
    keyed = image.info.get("transparency") is not None
    if mode in ("1", "L", "I") or mode.startswith("I;16"):
        channels = 1 + keyed
    elif mode == "LA":
        channels = 2
    elif mode in ("RGB", "P"):
        channels = 3 + keyed
    else:
        channels = 4
    size = 2 if mode.startswith("I") else 1
    return core, channels * size, channels


_SIGNATURES = ((b"\x89PNG", "PNG"), (b"\xff\xd8\xff", "JPEG"), (b"GIF87a", "GIF"), (b"GIF89a", "GIF"),
               (b"II*\x00", "TIFF"), (b"MM\x00*", "TIFF"))
"""The first bytes of the formats Pillow reads here, long enough to tell them from other
files; BMP's two (``BM``) and WebP's RIFF container count with the file's suffix too."""


def started_format(path: pathlib.Path, head: bytes) -> str | None:
    """The supported format a file starts as (by its first bytes), or None: a file Pillow
    cannot identify that starts as one was cut short or is corrupt, not of another format."""
    found = next((name for magic, name in _SIGNATURES if head.startswith(magic)), None)
    suffix = pathlib.Path(str(path)).suffix.lower()
    if found is None and head.startswith(b"BM") and suffix in (".bmp", ".dib"):
        found = "BMP"
    if found is None and head.startswith(b"RIFF") and (head[8:12] == b"WEBP" or len(head) < 12 and suffix == ".webp"):
        found = "WebP"
    return found


def _unidentified(path: pathlib.Path, head: bytes, started: str | None) -> InputError:
    """The error for a file Pillow cannot identify; ``started``: the supported format its
    first bytes begin (:func:`started_format`), if any."""
    if started is not None:
        return input_error(path, Text(N_("truncated or corrupt {format} file"), format=started))
    if path.suffix.lower() in _TGA_SUFFIXES and len(head) >= 18:
        # Pillow rejects a zero-size TGA as "not a TGA file"; say what is actually wrong.
        width, height = struct.unpack("<HH", head[12:16])
        if head[1] in (0, 1) and head[2] in (1, 2, 3, 9, 10, 11) and 0 in (width, height):
            return input_error(path, Text(N_("zero-size image ({width}x{height} pixels)"), width=width, height=height))
        return input_error(path, Text(N_("not a valid TGA file")))
    *names, last = _FORMAT_NAMES.replace(" or ", ", ").split(", ")
    return input_error(path, Text(N_("not a supported image file (expected {formats})"),
                                  formats=Text(N_("{name} or {other}"), name=", ".join(names), other=last)))


def _pillow_pixels(
    path: pathlib.Path,
    image: Image.Image,
    png_header: PngHeader | None,
) -> np.ndarray:
    mode = image.mode
    key = image.info.get("transparency")
    if mode in ("P", "PA"):
        target = "RGBA" if mode == "PA" or key is not None else "RGB"
        return _pillow_array(path, image, np.uint8, convert=target)
    if mode == "1":
        pixels = _pillow_array(path, image, np.uint8, convert="L")
    elif mode in ("L", "LA", "RGB", "RGBA"):
        pixels = _pillow_array(path, image, np.uint8)
    elif mode.startswith("I;16") or mode == "I":
        pixels = _pillow_array(path, image, np.uint16)  # native byte order
    elif mode == "F":
        raise input_error(path, Text(N_("floating-point images are not supported")))
    else:
        # CMYK, YCbCr, LAB, RGBX, premultiplied RGBa, ...
        has_alpha = "A" in image.getbands() or "a" in image.getbands()
        pixels = _pillow_array(path, image, np.uint8, convert="RGBA" if has_alpha else "RGB")
        key = None
    if key is not None and pixels.shape[2] in (1, 3):
        top = 65535 if pixels.dtype == np.uint16 else 255
        pixels = _add_colour_key_alpha(pixels, _scaled_key(key, png_header), top)
    return pixels


def _pillow_array(path: pathlib.Path, image: Image.Image, dtype, *, convert: str | None = None) -> np.ndarray:
    """A decoded Pillow image's samples as ``(H, W, C)`` ``dtype``, copied out (and
    converted to mode ``convert``) in row blocks: ``np.array(image)`` would hold a
    second copy of the samples as bytes, a full-size conversion a second image.
    32-bit integer samples (mode I) must lie in 0..65535."""
    width, height = image.size
    out = None
    for rows in row_blocks(height, width * 8):
        block = image.crop((0, rows.start, width, rows.stop))
        if convert is not None:
            block = block.convert(convert)
        values = np.asarray(block)
        if values.ndim == 2:
            values = values[:, :, np.newaxis]
        if values.dtype.kind == "i" and (values.min() < 0 or values.max() > 65535):
            raise input_error(path, Text(N_("32-bit integer samples outside 0..65535 are not supported")))
        if out is None:
            out = np.empty((height, width, values.shape[2]), dtype=dtype)
        out[rows] = values
    return out


def _scaled_key(
    key: int | tuple[int, ...], png_header: PngHeader | None
) -> int | tuple[int, ...]:
    # Pillow reports a 1/2/4-bit grey PNG's colour key in file units but scales the
    # pixels to 0..255.
    if png_header is None or png_header.colour_type != 0 or png_header.bit_depth >= 8:
        return key
    if isinstance(key, int):
        return key * (255 // ((1 << png_header.bit_depth) - 1))
    return key


def _add_colour_key_alpha(pixels: np.ndarray, key: int | tuple[int, ...], top: int) -> np.ndarray:
    """Append an alpha channel: 0 where the pixel equals the colour key, ``top`` elsewhere."""
    wanted = [int(v) for v in np.atleast_1d(key)]
    channels = pixels.shape[2]
    if len(wanted) != channels:
        return pixels  # a malformed key; the pixels are still valid without it
    out = np.empty(pixels.shape[:2] + (channels + 1,), dtype=pixels.dtype)
    for rows in row_blocks(pixels.shape[0], pixels.shape[1] * (channels + 1) * pixels.itemsize):
        block = pixels[rows]
        transparent = np.ones(block.shape[:2], dtype=bool)
        for index, value in enumerate(wanted):
            transparent &= block[:, :, index] == value
        out[rows, :, :channels] = block
        out[rows, :, channels] = np.where(transparent, 0, top)
    return out
