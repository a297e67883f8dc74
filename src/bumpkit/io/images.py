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
import png
from PIL import Image, UnidentifiedImageError

from bumpkit.errors import InputError
from bumpkit.io._text import describe, one_line, show_path

PathLike = str | os.PathLike[str]

MAX_PIXELS: int = 16384 * 16384
"""Largest image (width x height) :func:`load_image` accepts by default."""

MAX_SIDE: int = 32768
"""Largest width or height :func:`load_image` accepts."""

_FORMATS = ("PNG", "JPEG", "BMP", "GIF", "WEBP", "TGA")  # TGA last: it has no magic number
_FORMAT_NAMES = "PNG, JPEG, TGA, BMP, GIF or WebP"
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
        PNG, JPEG, TGA, BMP, GIF (first frame) or WebP file.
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
        data; zero-size image; image too large.

    Notes
    -----
    16-bit grey+alpha, RGB and RGBA PNG files are decoded by pypng, in pure Python:
    roughly a second per megapixel for typical (filtered) files. Everything else is
    decoded by Pillow.
    """
    file = pathlib.Path(path)
    head = read_head(file)
    png_header = None
    if head.startswith(_PNG_SIGNATURE):
        png_header = _parse_png_header(file, head)
        check_size(file, png_header.width, png_header.height, max_pixels)
        if png_header.bit_depth == 16 and png_header.colour_type in (2, 4, 6):
            # Pillow reads these as 8-bit (and LA as RGBA), so they go through pypng.
            return LoadedImage(file, _decode_png16(file), 16)
    pixels = _decode_with_pillow(file, head, png_header, max_pixels)
    return LoadedImage(file, pixels, 16 if pixels.dtype == np.uint16 else 8)


def read_image(path: PathLike, *, channels: int | None = None) -> np.ndarray:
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

    Raises
    ------
    InputError
        As for :func:`load_image`, or a colour image where 1 or 2 channels are asked for.
    ValueError
        ``channels`` is not None or 1..4.
    """
    if channels not in (None, 1, 2, 3, 4):
        raise ValueError(f"channels must be None or 1..4, not {channels!r}")
    image = load_image(path)
    values = image.as_float()
    have = values.shape[2]
    if channels is None or channels == have:
        return values
    if channels <= 2 and have > 2:
        raise input_error(
            path,
            f"expected a greyscale image for {channels} channel(s), "
            f"but it is {image.mode} ({have} channels)",
        )
    if channels <= 2:
        colour = values[:, :, :1]
    elif have <= 2:
        colour = np.repeat(values[:, :, :1], 3, axis=2)
    else:
        colour = values[:, :, :3]
    if channels in (1, 3):
        return np.ascontiguousarray(colour)
    if have in (2, 4):
        alpha = values[:, :, have - 1 :]
    else:
        alpha = np.ones(colour.shape[:2] + (1,), dtype=np.float32)
    return np.concatenate([colour, alpha], axis=2)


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
    """
    name = channel.lower()
    if name not in ("luminance", "r", "g", "b", "a"):
        raise input_error(path, f"unknown height channel {channel!r} (expected luminance, r, g, b or a)")
    image = load_image(path)
    pixels = image.pixels
    have = pixels.shape[2]
    top = float((1 << image.bits) - 1)
    if name == "a":
        if have not in (2, 4):
            raise input_error(path, f"has no alpha channel (it is {image.mode})")
        return _scaled(pixels[:, :, have - 1], top)
    if have <= 2:
        return _scaled(pixels[:, :, 0], top)
    if name != "luminance":
        return _scaled(pixels[:, :, "rgb".index(name)], top)
    red, green, blue = pixels[:, :, 0], pixels[:, :, 1], pixels[:, :, 2]
    if np.array_equal(red, green) and np.array_equal(green, blue):
        return _scaled(red, top)
    luma = (0.2126 * red + 0.7152 * green + 0.0722 * blue) / top
    # The weights sum to 1 only up to rounding; white must not exceed 1.
    return np.clip(luma, 0.0, 1.0).astype(np.float32)


def _scaled(samples: np.ndarray, top: float) -> np.ndarray:
    out = samples.astype(np.float32)
    out /= np.float32(top)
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
    """The first ``size`` bytes of an image file; missing, unreadable or empty files and
    pipes raise."""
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
    except PermissionError:
        raise input_error(path, "cannot read: permission denied") from None
    except OSError as exc:
        raise input_error(path, f"cannot read: {exc.strerror or describe(exc)}") from exc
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
        with open(path, "rb") as stream:
            width, height, rows, info = png.Reader(file=stream).read()
            planes = info["planes"]
            out = np.empty((height, width * planes), dtype=np.uint16)
            count = 0
            for count, row in enumerate(rows, start=1):
                out[count - 1] = row
            if count != height:
                raise png.FormatError(f"{count} of {height} rows present")
    except MemoryError:
        raise
    except Exception as exc:
        what = f"cannot decode 16-bit PNG: truncated or corrupt file ({describe(exc)})"
        raise input_error(path, what) from exc
    pixels = out.reshape(height, width, planes)
    key = info.get("transparent")
    if key is not None and planes in (1, 3):
        pixels = _add_colour_key_alpha(pixels, key, 65535)
    return pixels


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
) -> np.ndarray:
    with _pillow_limit_lifted():
        try:
            image = Image.open(path, formats=_available_formats())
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
        return np.array(image.convert(target))
    if mode == "1":
        pixels = np.array(image.convert("L"))
    elif mode in ("L", "LA", "RGB", "RGBA"):
        pixels = np.array(image)
    elif mode.startswith("I;16"):
        pixels = np.array(image).astype(np.uint16)  # native byte order
    elif mode == "I":
        pixels = np.array(image)
        if pixels.min() < 0 or pixels.max() > 65535:
            raise input_error(path, "32-bit integer samples outside 0..65535 are not supported")
        pixels = pixels.astype(np.uint16)
    elif mode == "F":
        raise input_error(path, "floating-point images are not supported")
    else:
        # CMYK, YCbCr, LAB, RGBX, premultiplied RGBa, ...
        has_alpha = "A" in image.getbands() or "a" in image.getbands()
        pixels = np.array(image.convert("RGBA" if has_alpha else "RGB"))
        key = None
    if pixels.ndim == 2:
        pixels = pixels[:, :, np.newaxis]
    if key is not None and pixels.shape[2] in (1, 3):
        top = 65535 if pixels.dtype == np.uint16 else 255
        pixels = _add_colour_key_alpha(pixels, _scaled_key(key, png_header), top)
    return pixels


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
    if len(wanted) != pixels.shape[2]:
        return pixels  # a malformed key; the pixels are still valid without it
    transparent = np.ones(pixels.shape[:2], dtype=bool)
    for index, value in enumerate(wanted):
        transparent &= pixels[:, :, index] == value
    alpha = np.where(transparent, 0, top).astype(pixels.dtype)
    return np.concatenate([pixels, alpha[:, :, np.newaxis]], axis=2)
