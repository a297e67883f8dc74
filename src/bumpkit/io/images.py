"""Reading images: PNG (8/16-bit, every colour type), TGA, JPEG, BMP, GIF, WebP.

Conventions shared by every function here:

* Arrays have shape ``(H, W, C)`` with ``C`` = 1, 2, 3 or 4 for L, LA, RGB, RGBA.
* Row 0 is the top row of the image as displayed (Pillow's convention; TGA files with a
  bottom-left origin are flipped accordingly). EXIF orientation tags are ignored, as
  texture loaders do.
* Samples are uint8 or uint16 as stored; 16-bit files keep all 16 bits. Float arrays
  are ``sample / (2**bits - 1)`` in float32.
* Palette images are expanded to RGB, or RGBA when they have transparency; a PNG/GIF
  colour key (tRNS) adds an alpha channel. Bilevel images become L with 0/255.
* Every problem with a file is an :class:`~bumpkit.errors.InputError` whose one-line
  message starts with the path.
* Memory: the size and sample layout are read from the header first, and an image whose
  decoding (and conversion to float32, for the ``read_*`` functions) would need more than
  the memory budget (:mod:`bumpkit.budget`) is refused before any pixel is decoded.
  Conversions write into their result channel by channel, in row blocks or in place, so
  that reading needs at most the decoded samples plus the float32 result (1.25 times
  the float32 result for 8-bit colour maps, at most twice it), besides the decoder's
  own buffer: Pillow's image (up to 4 bytes a pixel); for 16-bit colour PNGs
  (:mod:`bumpkit.io.png16`) the file's bytes twice and RGBA16 samples from pyspng, or,
  where pypng decodes, possibly the decompressed rows five times over.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import stat
import struct
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from PIL import Image, UnidentifiedImageError

from bumpkit.budget import check_memory, row_blocks
from bumpkit.errors import InputError
from bumpkit.io._text import cannot_read, describe, one_line, show_path
from bumpkit.io.image_bytes import ImageBytes
from bumpkit.io.png16 import PLANES, CorruptPng, decode_png16, fast_decoder

PathLike = str | os.PathLike[str]

MAX_PIXELS: int = 16384 * 16384
"""Largest image (width x height) :func:`load_image` accepts by default."""

MAX_SIDE: int = 32768
"""Largest width or height :func:`load_image` accepts."""

CONVERSION_OVERHEAD: int = 1 << 20
"""Bytes the memory estimate adds for row blocks and small objects while converting."""

_FORMATS = ("PNG", "JPEG", "BMP", "GIF", "WEBP", "TIFF", "TGA")  # TGA last: it has no magic number
_FORMAT_NAMES = "PNG, JPEG, TGA, BMP, GIF, WebP or TIFF"
_MODE_NAMES = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_TGA_SUFFIXES = {".tga", ".icb", ".vda", ".vst"}
_HEAD_BYTES = 64
_pillow_limit_lock = threading.Lock()


@dataclass(frozen=True)
class LoadedImage:
    """An image as stored in its file.

    Attributes
    ----------
    path
        The file it came from, as given.
    pixels
        uint8 or uint16, shape ``(H, W, C)``, ``C`` in 1..4 (L, LA, RGB, RGBA); row 0 is
        the top of the image.
    bits
        8 or 16: the sample size of ``pixels``.
    """

    path: pathlib.Path
    pixels: np.ndarray
    bits: int

    @property
    def mode(self) -> str:
        """``"L"``, ``"LA"``, ``"RGB"`` or ``"RGBA"``."""
        return _MODE_NAMES[self.pixels.shape[2]]

    def as_float(self) -> np.ndarray:
        """The pixels as float32 ``(H, W, C)`` in [0, 1]: ``pixels / (2**bits - 1)``."""
        out = self.pixels.astype(np.float32)
        out /= np.float32((1 << self.bits) - 1)
        return out


def load_image(path: PathLike, *, max_pixels: int = MAX_PIXELS) -> LoadedImage:
    """Read an image file without changing its samples.

    Parameters
    ----------
    path
        PNG, JPEG, TGA, BMP, GIF (first frame), WebP or TIFF file, or such an image held
        in memory (:class:`~bumpkit.io.image_bytes.ImageBytes`: decoded from its bytes).
    max_pixels
        Refuse images with more pixels than this (or a side over :data:`MAX_SIDE`);
        the size is checked from the file header, before any pixel data is decoded.

    Returns
    -------
    LoadedImage
        See the module conventions.

    Raises
    ------
    InputError
        Missing, empty or unreadable file; not a supported image; truncated or corrupt
        data; zero-size image; image too large, or over the memory budget.

    Notes
    -----
    16-bit RGB and RGBA PNG files are decoded by pyspng (libspng), about 0.2 s for a
    2048 x 2048 RGBA16 file; 16-bit grey+alpha ones, and those where pyspng is not
    installed, by pypng in pure Python, roughly 1.5 s per megapixel
    (:mod:`bumpkit.io.png16`). Everything else is decoded by Pillow.
    """
    return _load(path if isinstance(path, ImageBytes) else pathlib.Path(path), max_pixels, float_channels=0)


def _load(file: pathlib.Path, max_pixels: int, *, float_channels: int | None, after: int = 0) -> LoadedImage:
    """:func:`load_image`, whose memory check also counts the float32 result the caller
    makes next: ``float_channels`` channels (None: as many as the image has), and the
    ``after`` bytes per pixel the caller's later steps hold beside that result."""
    head = read_head(file)
    png_header = None
    if head.startswith(_PNG_SIGNATURE):
        png_header = _parse_png_header(file, head)
        check_size(file, png_header.width, png_header.height, max_pixels)
        if png_header.bit_depth == 16 and png_header.colour_type in PLANES:
            # Pillow reads these as 8-bit (and LA as RGBA): bumpkit.io.png16 decodes them.
            planes = PLANES[png_header.colour_type]
            keyed = planes + (png_header.colour_type == 2)  # a tRNS colour key adds alpha
            fast = planes in (3, 4) and fast_decoder() is not None
            # pyspng: the file twice (bytes, and its own copy) and RGBA16 out; pypng: the
            # file, and the decompressed rows possibly five times over
            _check_decode_memory(file, png_header.width, png_header.height, f"{planes * 16}-bit",
                                 decoder=8 if fast else 10 * planes, samples=2 * keyed,
                                 floats=_float_bytes(float_channels, keyed), after=after,
                                 extra=(2 if fast else 1) * file.stat().st_size)
            return LoadedImage(file, _decode_png16(file), 16)
    pixels = _decode_with_pillow(file, head, png_header, max_pixels, float_channels, after)
    return LoadedImage(file, pixels, 16 if pixels.dtype == np.uint16 else 8)


def _float_bytes(float_channels: int | None, channels: int) -> int:
    return 4 * (channels if float_channels is None else float_channels)


def _check_decode_memory(path: pathlib.Path, width: int, height: int, mode: str, *, decoder: int, samples: int,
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
    action = (f"decoding this {width}x{height} {mode} image" + (" to float32" if floats else "")
              + (" and uploading it as a texture" if floats and after else ""))
    check_memory(path, need, action)


def read_image(path: PathLike, *, channels: int | None = None, after: int = 0) -> np.ndarray:
    """Read an image as float32 ``(H, W, C)`` in [0, 1].

    Parameters
    ----------
    path
        Any file :func:`load_image` reads.
    channels
        ``None`` keeps the file's channels. Otherwise the result has this many:

        * 4 (RGBA): grey is copied to R, G and B; a missing alpha is 1.
        * 3 (RGB): grey is copied to R, G and B; alpha is dropped.
        * 2 (LA): grey images only; a missing alpha is 1.
        * 1 (L): grey images only; alpha is dropped.

        Colour images are never turned grey here; use :func:`read_height` for that.
    after
        Bytes per pixel the caller's next steps will hold beside the result (a texture
        upload's copy), counted in the memory check before anything is decoded.

    Raises
    ------
    InputError
        As for :func:`load_image`, or a colour image where 1 or 2 channels are asked for.
    ValueError
        ``channels`` is not None or 1..4.

    Notes
    -----
    Each result channel is ``sample / (2**bits - 1)`` written straight into the result,
    so the only memory beyond the result is the decoded samples.
    """
    if channels not in (None, 1, 2, 3, 4):
        raise ValueError(f"channels must be None or 1..4, not {channels!r}")
    image = _load(pathlib.Path(path), MAX_PIXELS, float_channels=channels, after=after)
    have = image.pixels.shape[2]
    if channels is None or channels == have:
        return image.as_float()
    if channels <= 2 and have > 2:
        raise input_error(
            path,
            f"expected a greyscale image for {channels} channel(s), "
            f"but it is {image.mode} ({have} channels)",
        )
    colour = [0] if channels <= 2 else ([0, 0, 0] if have <= 2 else [0, 1, 2])
    alpha = [have - 1 if have in (2, 4) else None] if channels in (2, 4) else []
    return _float_planes(image, colour + alpha)


def _float_planes(image: LoadedImage, sources: list[int | None]) -> np.ndarray:
    """float32 ``(H, W, len(sources))``: channel k is sample channel ``sources[k]`` scaled
    to [0, 1], or 1 where ``sources[k]`` is None."""
    pixels = image.pixels
    out = np.empty(pixels.shape[:2] + (len(sources),), dtype=np.float32)
    top = np.float32((1 << image.bits) - 1)
    for k, source in enumerate(sources):
        if source is None:
            out[:, :, k] = 1.0
        else:
            # the samples are cast to float32 and divided in float32, as as_float does
            np.divide(pixels[:, :, source], top, out=out[:, :, k])
    return out


def read_height(path: PathLike, *, channel: str = "luminance") -> np.ndarray:
    """Read a height map as float32 ``(H, W)`` in [0, 1].

    Parameters
    ----------
    path
        Any file :func:`load_image` reads.
    channel
        Which value is the height:

        * ``"luminance"`` (default): grey (L) images give their grey value; grey+alpha
          (LA) the grey value, alpha ignored (as ggsample09 does). For RGB/RGBA, if
          R == G == B at every pixel the height is R exactly (grey images saved as RGB
          keep their values); otherwise Rec. 709 luma ``0.2126 R + 0.7152 G + 0.0722 B``.
          Alpha is ignored.
        * ``"r"``, ``"g"``, ``"b"``: that channel (a grey image's grey value counts as
          each of them).
        * ``"a"``: the alpha channel; an error for images without one.

        16-bit files keep their precision (samples / 65535).

    Raises
    ------
    InputError
        As for :func:`load_image`; an unknown ``channel``; ``"a"`` on an image without
        alpha.

    Notes
    -----
    The heights are computed in row blocks; where a pixel's samples take at least the 4
    bytes of a float32 (RGBA8, LA16, RGB16, RGBA16) they are written over the samples'
    own memory, so that reading needs no more than the decoded samples and a block.
    """
    name = channel.lower()
    if name not in ("luminance", "r", "g", "b", "a"):
        raise input_error(path, f"unknown height channel {channel!r} (expected luminance, r, g, b or a)")
    image = _load(pathlib.Path(path), MAX_PIXELS, float_channels=1)
    pixels = image.pixels
    have = pixels.shape[2]
    if name == "a":
        if have not in (2, 4):
            raise input_error(path, f"has no alpha channel (it is {image.mode})")
        plane = have - 1
    elif have <= 2:
        plane = 0
    elif name != "luminance":
        plane = "rgb".index(name)
    else:
        plane = 0 if _is_grey(pixels) else None
    return _height_plane(pixels, plane, float((1 << image.bits) - 1))


def _is_grey(pixels: np.ndarray) -> bool:
    """R == G == B at every pixel (checked block by block)."""
    for rows in row_blocks(pixels.shape[0], pixels.shape[1] * 3):
        block = pixels[rows]
        if not (np.array_equal(block[:, :, 0], block[:, :, 1]) and np.array_equal(block[:, :, 1], block[:, :, 2])):
            return False
    return True


def _height_plane(pixels: np.ndarray, plane: int | None, top: float) -> np.ndarray:
    """float32 ``(H, W)``: sample channel ``plane`` / ``top``, or (``plane`` None) the
    Rec. 709 luma of RGB clipped to [0, 1]; written over ``pixels`` when they are large
    enough (see :func:`read_height`), else into a new array."""
    height, width, channels = pixels.shape
    row_bytes = width * channels * pixels.itemsize
    in_place = pixels.flags.c_contiguous and pixels.flags.writeable and channels * pixels.itemsize >= 4
    if in_place:
        # float row y lies in bytes [4 W y, 4 W (y + 1)): never past the end of sample
        # row y, so going forward each block overwrites only rows already read.
        out = pixels.reshape(-1).view(np.uint8)[: height * width * 4].view(np.float32).reshape(height, width)
    else:
        out = np.empty((height, width), dtype=np.float32)
    scale = np.float32(top)
    for rows in row_blocks(height, row_bytes + width * 24):
        block = pixels[rows].copy() if in_place else pixels[rows]
        if plane is not None:
            values = block[:, :, plane].astype(np.float32)
            values /= scale
        else:
            from bumpkit.maps.color_space import REC709_LUMA

            red, green, blue = block[:, :, 0], block[:, :, 1], block[:, :, 2]
            luma = (REC709_LUMA[0] * red + REC709_LUMA[1] * green + REC709_LUMA[2] * blue) / top
            # The weights sum to 1 only up to rounding; white must not exceed 1.
            values = np.clip(luma, 0.0, 1.0).astype(np.float32)
        out[rows] = values
    return out


def input_error(path: PathLike, what: str) -> InputError:
    """The error for an unreadable input: ``"<path>: <what>"`` on one line."""
    return InputError(one_line(f"{show_path(path)}: {what}"))


def not_a_file(path: PathLike) -> str | None:
    """Why ``path`` is not a file bumpkit can read, for a pipe or a device (None otherwise).

    Inputs are read more than once (their header, then their pixels; a height map is also
    looked at as a colour image), which a pipe such as bash's ``<(cat h.png)`` cannot
    give, and opening a named pipe with no writer would wait for ever: refused unopened.
    """
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return None  # missing or unreadable: the open that follows says which
    if stat.S_ISFIFO(mode):
        return "is a pipe, not a file: bumpkit reads its inputs more than once, so save it to a file first"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) or stat.S_ISSOCK(mode):
        return "is a device or socket, not a file"
    return None


def read_head(path: pathlib.Path, size: int = _HEAD_BYTES) -> bytes:
    """The first ``size`` bytes of an image file (or :class:`~bumpkit.io.image_bytes.ImageBytes`);
    missing, unreadable or empty files and pipes raise."""
    if isinstance(path, ImageBytes):
        head = path.head(size)
        if not head:
            raise input_error(path, "empty (0 bytes), not an image")
        return head
    special = not_a_file(path)
    if special is not None:
        raise input_error(path, special)
    try:
        with open(path, "rb") as stream:
            head = stream.read(size)
    except FileNotFoundError:
        raise input_error(path, "no such file") from None
    except IsADirectoryError:
        raise input_error(path, "is a folder, not an image file") from None
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    if not head:
        raise input_error(path, "empty file (0 bytes), not an image")
    return head


class _PngHeader(NamedTuple):
    width: int
    height: int
    bit_depth: int
    colour_type: int


def _parse_png_header(path: pathlib.Path, head: bytes) -> _PngHeader:
    """The IHDR fields that matter here; IHDR must be the first chunk."""
    if len(head) < 33 or head[12:16] != b"IHDR":
        raise input_error(path, "truncated or corrupt PNG file (no IHDR header)")
    return _PngHeader(*struct.unpack(">IIBB", head[16:26]))


def check_size(path: pathlib.Path, width: int, height: int, max_pixels: int) -> None:
    """Refuse a zero-size (or, from a float header, negative-size) image, or one over the limits."""
    if width <= 0 or height <= 0:
        raise input_error(path, f"zero-size image ({width}x{height} pixels)")
    if width * height > max_pixels:
        raise input_error(path, f"{width}x{height} pixels exceeds the limit of {max_pixels} pixels")
    if max(width, height) > MAX_SIDE:
        raise input_error(path, f"{width}x{height} pixels: a side exceeds the limit of {MAX_SIDE} pixels")


def _decode_png16(path: pathlib.Path) -> np.ndarray:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    try:
        decoded = decode_png16(data)
    except CorruptPng as exc:
        raise input_error(path, f"cannot decode 16-bit PNG: truncated or corrupt file ({exc})") from exc
    if decoded.colour_key is not None:
        return _add_colour_key_alpha(decoded.pixels, decoded.colour_key, 65535)
    return decoded.pixels


@contextlib.contextmanager
def _pillow_limit_lifted() -> Iterator[None]:
    # bumpkit checks its own limit (max_pixels) from the header right after opening,
    # before decoding. Pillow's default bomb limit (about 179 million pixels) is lower
    # than MAX_PIXELS and would refuse images bumpkit accepts, so it is lifted for the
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


def _decode_with_pillow(
    path: pathlib.Path,
    head: bytes,
    png_header: _PngHeader | None,
    max_pixels: int,
    float_channels: int | None,
    after: int = 0,
) -> np.ndarray:
    with _pillow_limit_lifted():
        try:
            image = Image.open(path.stream() if isinstance(path, ImageBytes) else path, formats=_available_formats())
        except UnidentifiedImageError:
            raise _unidentified(path, head, png_header) from None
        except Image.DecompressionBombError as exc:
            raise input_error(path, f"refused as a possible decompression bomb: {describe(exc)}") from exc
        except MemoryError:
            raise
        except Exception as exc:
            raise input_error(path, f"cannot read the image header: {describe(exc)}") from exc
    with image:
        check_size(path, image.width, image.height, max_pixels)
        decoder, samples, channels = _pillow_costs(image)
        _check_decode_memory(path, image.width, image.height, image.mode, decoder=decoder, samples=samples,
                             floats=_float_bytes(float_channels, channels), after=after)
        try:
            image.load()
        except Image.DecompressionBombError as exc:
            raise input_error(path, f"refused as a possible decompression bomb: {describe(exc)}") from exc
        except MemoryError:
            raise
        except Exception as exc:
            # Covers truncation: ImageFile.LOAD_TRUNCATED_IMAGES is left False, so Pillow
            # raises instead of handing out a partly decoded image.
            raise input_error(path, f"cannot decode {image.format} image: {describe(exc)}") from exc
        return _pillow_pixels(path, image, png_header)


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


def _unidentified(
    path: pathlib.Path, head: bytes, png_header: _PngHeader | None
) -> InputError:
    if png_header is not None:
        return input_error(path, "truncated or corrupt PNG file")
    if path.suffix.lower() in _TGA_SUFFIXES and len(head) >= 18:
        # Pillow rejects a zero-size TGA as "not a TGA file"; say what is actually wrong.
        width, height = struct.unpack("<HH", head[12:16])
        if head[1] in (0, 1) and head[2] in (1, 2, 3, 9, 10, 11) and 0 in (width, height):
            return input_error(path, f"zero-size image ({width}x{height} pixels)")
        return input_error(path, "not a valid TGA file")
    return input_error(path, f"not a supported image file (expected {_FORMAT_NAMES})")


def _pillow_pixels(
    path: pathlib.Path,
    image: Image.Image,
    png_header: _PngHeader | None,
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
        raise input_error(path, "floating-point images are not supported")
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
            raise input_error(path, "32-bit integer samples outside 0..65535 are not supported")
        if out is None:
            out = np.empty((height, width, values.shape[2]), dtype=dtype)
        out[rows] = values
    return out


def _scaled_key(
    key: int | tuple[int, ...], png_header: _PngHeader | None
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
