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

import pathlib
from dataclasses import dataclass

import numpy as np

from bumpkit.budget import row_blocks
from bumpkit.io.image_bytes import ImageBytes
from bumpkit.io.image_decode import check_decode_memory, decode_png16_file, decode_with_pillow, float_bytes
from bumpkit.io.image_files import MAX_PIXELS, PNG_SIGNATURE, PathLike, check_size, input_error, parse_png_header, read_head
from bumpkit.io.png16 import PLANES, fast_decoder
from bumpkit.i18n import N_, Text

_MODE_NAMES = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}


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
        Refuse images with more pixels than this (or a side over :data:`~bumpkit.io.image_files.MAX_SIDE`);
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
    if head.startswith(PNG_SIGNATURE):
        png_header = parse_png_header(file, head)
        check_size(file, png_header.width, png_header.height, max_pixels)
        if png_header.bit_depth == 16 and png_header.colour_type in PLANES:
            # Pillow reads these as 8-bit (and LA as RGBA): bumpkit.io.png16 decodes them.
            planes = PLANES[png_header.colour_type]
            keyed = planes + (png_header.colour_type == 2)  # a tRNS colour key adds alpha
            fast = planes in (3, 4) and fast_decoder() is not None
            # pyspng: the file twice (bytes, and its own copy) and RGBA16 out; pypng: the
            # file, and the decompressed rows possibly five times over
            check_decode_memory(file, png_header.width, png_header.height, f"{planes * 16}-bit",
                                 decoder=8 if fast else 10 * planes, samples=2 * keyed,
                                 floats=float_bytes(float_channels, keyed), after=after,
                                 extra=(2 if fast else 1) * file.stat().st_size)
            return LoadedImage(file, decode_png16_file(file), 16)
    pixels = decode_with_pillow(file, head, png_header, max_pixels, float_channels, after)
    return LoadedImage(file, pixels, 16 if pixels.dtype == np.uint16 else 8)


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
            Text(N_("expected a greyscale image for {channels} channel(s), but it is {mode} ({have} channels)"), channels=channels, mode=image.mode, have=have),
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
        raise input_error(path, Text(N_("unknown height channel {channel} (expected luminance, r, g, b or a)"), channel=repr(channel)))
    image = _load(pathlib.Path(path), MAX_PIXELS, float_channels=1)
    pixels = image.pixels
    have = pixels.shape[2]
    if name == "a":
        if have not in (2, 4):
            raise input_error(path, Text(N_("has no alpha channel (it is {mode})"), mode=image.mode))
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


