"""Texture uploads with ggsample09's formats and sampling (ggsample09-conventions.md).

Arrays have row 0 = top of the image; rows are uploaded in that order without flipping,
so row 0 lands at texture coordinate t = 0, as the original program does.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps import encode_unorm8

_FLOAT_DTYPES = {"rgba16f": "f2", "rgba32f": "f4"}


def _to_unorm8(pixels: np.ndarray) -> np.ndarray:
    if pixels.dtype == np.uint8:
        return pixels
    return np.round(np.clip(pixels, 0.0, 1.0) * 255.0).astype(np.uint8)


def color_texture(ctx, rgba: np.ndarray):
    """Colour map: RGBA8, bilinear, no mipmaps, clamp-to-edge (unit 0 in ggsample09)."""
    if rgba.ndim != 3 or rgba.shape[2] != 4:
        raise ValueError(f"colour map must be (H, W, 4), got {rgba.shape}")
    h, w = rgba.shape[:2]
    tex = ctx.texture((w, h), 4, np.ascontiguousarray(_to_unorm8(rgba)).tobytes())
    tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    return tex


def normal_texture(ctx, normal_map: np.ndarray, fmt: str = "rgba8"):
    """Normal map from :func:`bumpkit.maps.height_to_normal`: bilinear, no mipmaps, repeat.

    ``rgba8`` stores ``0.5 n + 0.5`` and ``height``; the float formats store the signed
    normal as is and the height in 0..255 units, as the original does.
    """
    h, w = normal_map.shape[:2]
    if fmt == "rgba8":
        data, dtype = encode_unorm8(normal_map), "f1"
    elif fmt in _FLOAT_DTYPES:
        data = np.array(normal_map, dtype=np.float32, copy=True)
        data[..., 3] *= 255.0
        dtype = _FLOAT_DTYPES[fmt]
        if dtype == "f2":
            data = data.astype(np.float16)
    else:
        raise ValueError(f"unknown normal map format {fmt!r}")
    tex = ctx.texture((w, h), 4, np.ascontiguousarray(data).tobytes(), dtype=dtype)
    tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = True
    return tex
