"""Map files in: one table of how every command reads a colour, height, normal or other map.

Whatever ``bumpkit bake`` writes, every command that takes a map reads (``render``,
``compare``, ``view``, ``explain``, ``homework``, ``accuracy``, ``atlas``, ``bake``):

=================  =====================================  =====================================
file               integer samples: PNG 8/16-bit, JPEG,   float samples: ``.exr``, ``.npy``
                   TGA, BMP, GIF, WebP, TIFF
=================  =====================================  =====================================
colour             sample / (2^bits - 1), sRGB-encoded     linear light (OpenEXR's convention),
                                                           encoded to sRGB, clipped to [0, 1]
height             sample / (2^bits - 1) (luminance,       the values as stored (one channel,
                   :func:`bumpkit.io.read_height`)         or the luminance of colour)
normal             2 c / (2^bits - 1) - 1 per channel      the signed vectors as stored
                   (RGB or RGBA)                           (``bake normal -o n.exr`` writes them)
values             sample / (2^bits - 1) (RGBA, or the     the values as stored
                   luminance for a one-channel kind)
=================  =====================================  =====================================

A normal map needs 3 or 4 channels; a grey file given as one is a one-line error.
:data:`MAP_INPUTS` is that table as data, and the tests feed every format ``bake`` writes
to every command that takes a map.
"""

from __future__ import annotations

import sys
from os import PathLike

import numpy as np

from bumpkit.errors import InputError, message
from bumpkit.io.float_images import is_float_image_path, read_float_image
from bumpkit.io.image_files import input_error
from bumpkit.io.images import load_image, read_height, read_image
from bumpkit.i18n import N_, Text

MAP_INPUTS: dict[str, dict[str, str]] = {
    "color": {"integer": "sRGB-encoded samples / full scale", "float": "linear light, encoded to sRGB"},
    "height": {"integer": "samples / full scale", "float": "as stored"},
    "normal": {"integer": "2 c / full scale - 1", "float": "signed vectors as stored"},
    "values": {"integer": "samples / full scale", "float": "as stored"},
}
"""Map role -> sample family -> how its values become the map (the table above); a map kind's
``reads`` (:data:`bumpkit.map_kinds.MAP_KINDS`) names its role."""

_MODES = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}

COLOR_TEXTURE_BYTES = 8
"""Bytes per texel a colour map's texture upload holds beside the float map: its 8-bit
copy (4) and the driver's copy with its mip chain (about 4 x 4/3, rounded down to what
was measured: 8192^2 RGBA8 peaks at 23.4 B/texel in ``bumpkit render --color``)."""


def read_map_pixels(path: str | PathLike[str]) -> np.ndarray:
    """The samples as stored: integer ``(H, W, C)`` from image files, float32 from
    ``.exr``/``.npy`` (:data:`~bumpkit.io.float_images.FLOAT_SUFFIXES`)."""
    if is_float_image_path(path):
        return _channels_last(read_float_image(path))
    return load_image(path).pixels


def read_color_map(path: str | PathLike[str]) -> np.ndarray:
    """float32 ``(H, W, 4)`` sRGB-encoded RGBA in [0, 1] (grey copied to R, G, B; alpha
    1 where the file has none)."""
    if not is_float_image_path(path):
        return read_image(path, channels=4, after=COLOR_TEXTURE_BYTES)
    from bumpkit.maps.color_space import srgb_encode

    pixels = _channels_last(read_float_image(path))
    have = pixels.shape[2]
    colour = pixels[..., :3] if have >= 3 else np.repeat(pixels[..., :1], 3, axis=2)
    alpha = pixels[..., have - 1:] if have in (2, 4) else np.ones(pixels.shape[:2] + (1,), np.float32)
    rgb = srgb_encode(np.clip(colour, 0.0, 1.0)).astype(np.float32)
    return np.concatenate([rgb, np.clip(alpha, 0.0, 1.0).astype(np.float32)], axis=2)


def read_height_map(path: str | PathLike[str], *, channel: str = "luminance", unit: bool = False) -> np.ndarray:
    """float32 ``(H, W)`` heights (``channel`` as :func:`bumpkit.io.read_height` takes it).

    With ``unit`` (the techniques' maps: heights in [0, 1]), float heights outside [0, 1]
    (``bake height --no-rescale`` writes them signed) are rescaled,
    :math:`h' = (h - h_{min}) / (h_{max} - h_{min})`, as ``bake height`` rescales, with a
    note on stderr naming the file and the range.
    """
    if not is_float_image_path(path):
        return read_height(path, channel=channel)
    from bumpkit.maps import height_from_pixels

    try:
        heights = np.array(height_from_pixels(read_float_image(path), channel=channel), dtype=np.float32)
    except ValueError as exc:
        raise input_error(path, " ".join(str(exc).split())) from exc
    low, high = float(heights.min()), float(heights.max())
    if unit and (low < 0.0 or high > 1.0):
        heights -= np.float32(low)
        if high > low:
            heights /= np.float32(high - low)
        print(f"bumpkit: note: {path}: heights in [{low:.4g}, {high:.4g}] rescaled to [0, 1]", file=sys.stderr)
    return heights


def read_normal_map(path: str | PathLike[str]) -> np.ndarray:
    """float32 ``(H, W, 3|4)``: signed tangent-space vectors (alpha, where there is one,
    in [0, 1] as stored).

    Raises
    ------
    InputError
        ``"<path>: a normal map needs 3 or 4 channels (RGB or RGBA), not 1 (L)"``, or
        as the readers do.
    """
    if is_float_image_path(path):
        pixels = _channels_last(read_float_image(path))
        _require_vectors(path, pixels.shape[2])
        return np.ascontiguousarray(pixels, dtype=np.float32)
    image = load_image(path)
    _require_vectors(path, image.pixels.shape[2])
    normal = image.as_float()
    rgb = normal[..., :3]
    rgb *= np.float32(2.0)
    rgb -= np.float32(1.0)
    return normal


def read_value_map(path: str | PathLike[str], *, channels: tuple[int, ...] = (1, 3, 4)) -> np.ndarray:
    """A map of values (specular, gloss, decal, metallic-roughness, occlusion: ``--map
    KIND=FILE``) as float32: samples / full scale from integer files, as stored from float
    ones. A one-channel kind (``channels == (1,)``) gets ``(H, W)``, a colour image read as
    its luminance (:func:`read_height_map`); the others ``(H, W, 4)`` RGBA (grey copied to
    R, G, B; alpha 1 where the file has none)."""
    if tuple(channels) == (1,):
        return read_height_map(path)
    if not is_float_image_path(path):
        return read_image(path, channels=4, after=COLOR_TEXTURE_BYTES)
    pixels = _channels_last(read_float_image(path)).astype(np.float32, copy=False)
    have = pixels.shape[2]
    colour = pixels[..., :3] if have >= 3 else np.repeat(pixels[..., :1], 3, axis=2)
    alpha = pixels[..., have - 1:] if have in (2, 4) else np.ones(pixels.shape[:2] + (1,), np.float32)
    return np.ascontiguousarray(np.concatenate([colour, alpha], axis=2), dtype=np.float32)


class NotVectorsError(InputError):
    """A normal map file with 1 or 2 channels: a grey image (a height map, most likely)."""


def _require_vectors(path, channels: int) -> None:
    if channels not in (3, 4):
        error = input_error(path, Text(N_("a normal map needs 3 or 4 channels (RGB or RGBA), not {channels} ({mode})"),
                                       channels=channels, mode=_MODES[channels]))
        raise NotVectorsError(message(error))


def _channels_last(pixels: np.ndarray) -> np.ndarray:
    return pixels[..., None] if pixels.ndim == 2 else pixels

