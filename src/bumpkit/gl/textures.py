"""Texture uploads with ggsample09's formats and sampling (ggsample09-conventions.md),
and the sampler-name -> texture-unit table every program shares.

Arrays have row 0 = top of the image; rows are uploaded in that order without flipping,
so row 0 lands at texture coordinate t = 0, as the original program does.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps import encode_unorm8

SAMPLER_UNITS = {
    "color": 0,
    "normal": 1,
    "specular_map": 2,
    "gloss_map": 3,
    "decal_map": 4,
    "height_map": 5,
    "offset_map": 6,
    "normalize_cube": 7,
    "metallic_roughness_map": 8,
    "environment_specular": 9,
    "brdf_lut": 10,
    "occlusion_map": 11,
    "emissive_map": 12,
}
"""Every sampler of every shader and its unit (``shaders/common/samplers.glsl`` and, for the
environment's, ``shaders/common/environment.glsl``): ggsample09's units 0 and 1 first."""

ENVIRONMENT_SAMPLERS = frozenset({"environment_specular", "brdf_lut"})
"""The samplers the scene's environment fills (the renderer's, not a material's)."""

_FLOAT_DTYPES = {"rgba16f": "f2", "rgba32f": "f4"}


def to_unorm8(pixels: np.ndarray) -> np.ndarray:
    if pixels.dtype == np.uint8:
        return pixels
    return np.round(np.clip(pixels, 0.0, 1.0) * 255.0).astype(np.uint8)


def as_rgba(pixels: np.ndarray) -> np.ndarray:
    """L, LA, RGB or RGBA (H, W[, C]) float pixels as RGBA: grey spread to RGB, alpha 1 where missing."""
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    channels = pixels.shape[2]
    if channels == 4:
        return pixels
    if channels == 1:
        return np.concatenate([np.repeat(pixels, 3, axis=2), np.ones_like(pixels)], axis=2)
    if channels == 2:
        return np.concatenate([np.repeat(pixels[..., :1], 3, axis=2), pixels[..., 1:]], axis=2)
    if channels == 3:
        return np.concatenate([pixels, np.ones_like(pixels[..., :1])], axis=2)
    raise ValueError(f"cannot use a {channels}-channel image as a colour map")


def _sampling(ctx, tex, *, repeat: bool, mipmaps: bool = False):
    if mipmaps:
        tex.build_mipmaps()
        tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    else:
        tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = repeat
    return tex


def _texels(rgba: np.ndarray, dtype: str) -> bytes:
    """RGBA pixels as texel bytes: 8-bit unsigned normalised (``f1``) or half floats (``f2``)."""
    rgba = as_rgba(np.asarray(rgba))
    data = to_unorm8(rgba) if dtype == "f1" else np.asarray(rgba, np.float32).astype(np.float16)
    return np.ascontiguousarray(data).tobytes()


def color_texture(ctx, rgba: np.ndarray, *, repeat: bool = False, mipmaps: bool = False, dtype: str = "f1"):
    """Colour-type map as RGBA8 (or RGBA16F with ``dtype="f2"``: linear-light colour);
    defaults are ggsample09's colour map: bilinear, no mipmaps, clamp-to-edge. Grey and
    RGB arrays are expanded (alpha 1)."""
    rgba = as_rgba(np.asarray(rgba))
    h, w = rgba.shape[:2]
    tex = ctx.texture((w, h), 4, _texels(rgba, dtype), dtype=dtype)
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def color_texture_levels(ctx, levels: list[np.ndarray], *, repeat: bool = True, dtype: str = "f1"):
    """A colour texture whose mip levels are given (e.g. coverage-preserving ones)."""
    base = as_rgba(levels[0])
    h, w = base.shape[:2]
    tex = ctx.texture((w, h), 4, _texels(base, dtype), dtype=dtype)
    tex.build_mipmaps()  # allocates the chain; each level is then overwritten
    for i, level in enumerate(levels[1:], start=1):
        tex.write(_texels(level, dtype), level=i)
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = repeat
    return tex


def scalar_texture(ctx, values: np.ndarray, *, repeat: bool = True, mipmaps: bool = True):
    """A one-channel float32 map (R32F): heights, gloss; trilinear with mipmaps by default."""
    values = np.ascontiguousarray(values, dtype=np.float32)
    h, w = values.shape[:2]
    tex = ctx.texture((w, h), 1, values.tobytes(), dtype="f4")
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def signed_texture(ctx, values: np.ndarray, *, repeat: bool = True, mipmaps: bool = False):
    """A signed float map with 1-4 channels (RGBA16F-class data kept as float32)."""
    values = np.ascontiguousarray(values, dtype=np.float32)
    h, w = values.shape[:2]
    components = 1 if values.ndim == 2 else values.shape[2]
    tex = ctx.texture((w, h), components, values.tobytes(), dtype="f4")
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def normal_texture(ctx, normal_map: np.ndarray, fmt: str = "rgba8"):
    """Normal map from :func:`bumpkit.maps.material_normal_map`: bilinear, no mipmaps, repeat.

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
    return _sampling(ctx, tex, repeat=True)


def float_texture_levels(ctx, levels: list[np.ndarray], *, repeat_x: bool = True, dtype: str = "f2"):
    """A float texture (RGB or RG) whose mip levels are given, each half the last (e.g. an
    environment's prefiltered chain); trilinear, ``repeat_x`` wraps s, t is clamped."""
    base = np.ascontiguousarray(levels[0], dtype=np.float32)
    h, w, components = base.shape
    tex = ctx.texture((w, h), components, base.astype(dtype).tobytes(), dtype=dtype)
    tex.build_mipmaps(0, len(levels) - 1)  # allocates the chain; each level is then overwritten
    for i, level in enumerate(levels[1:], start=1):
        tex.write(np.ascontiguousarray(level, dtype=np.float32).astype(dtype).tobytes(), level=i)
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR) if len(levels) > 1 else (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = repeat_x
    tex.repeat_y = False
    return tex


def cube_texture(ctx, faces: np.ndarray):
    """A cube map from (6, S, S, C) float32 faces in GL order +X, -X, +Y, -Y, +Z, -Z; float32
    texels, bilinear, no mipmaps (the normalisation cube map of Dot3, §5.6)."""
    faces = np.ascontiguousarray(faces, dtype=np.float32)
    size = faces.shape[1]
    components = faces.shape[3]
    tex = ctx.texture_cube((size, size), components, faces.tobytes(), dtype="f4")
    tex.filter = (ctx.LINEAR, ctx.LINEAR)
    return tex
