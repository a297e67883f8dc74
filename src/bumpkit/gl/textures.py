"""Texture uploads with ggsample09's formats and sampling (docs/lecture/10-ggsample09.md#textures),
and the sampler-name -> texture-unit table every program shares.

Arrays have row 0 = top of the image; rows are uploaded in that order without flipping,
so row 0 lands at texture coordinate t = 0, as the original program does. Arrays are
handed to the driver as they are (no bytes copy), and 8-bit uploads are converted in
row blocks: a colour map needs its float32 self, the 8-bit texels (a quarter of it)
and one block.
"""

from __future__ import annotations

import numpy as np

from bumpkit.budget import row_blocks
from bumpkit.maps import encode_unorm8
from bumpkit.map_kinds import MAP_KINDS

SAMPLER_UNITS = {kind.sampler: kind.unit for kind in sorted(MAP_KINDS.values(), key=lambda kind: kind.unit)}
"""Every sampler of every shader and its unit, from the map kinds (:data:`bumpkit.map_kinds.MAP_KINDS`;
declared in ``shaders/common/samplers.glsl`` and, for the environment's,
``shaders/common/environment.glsl`` and ``shaders/common/brdf_lut.glsl``): ggsample09's units 0 and 1 first."""

ENVIRONMENT_SAMPLERS = frozenset(kind.sampler for kind in MAP_KINDS.values() if kind.owner == "environment")
"""The samplers the scene's environment fills (the renderer's, not a material's)."""

FRAME_SAMPLERS = frozenset(kind.sampler for kind in MAP_KINDS.values() if kind.owner == "frame")
"""The samplers the frame being drawn fills (:mod:`bumpkit.render.scene_behind`); a map set
gives their stand-ins where a frame has no such pass."""

_FLOAT_DTYPES = {"rgba16f": "f2", "rgba32f": "f4"}
GL_SRGB8 = 0x8C41  # the same without alpha: an RGB map read with alpha 1
GL_SRGB8_ALPHA8 = 0x8C43
"""8-bit sRGB-encoded RGB with linear alpha: the sampler decodes RGB to linear light
(IEC 61966-2-1) before it filters, as glTF asks of base colour and emission maps."""
_MIPMAP_FILTERS = {0x2700, 0x2701, 0x2702, 0x2703}  # GL_{NEAREST,LINEAR}_MIPMAP_{NEAREST,LINEAR}


def to_unorm8(pixels: np.ndarray) -> np.ndarray:
    """``round(clip(p, 0, 1) * 255)`` as uint8, computed in row blocks (uint8 passes through)."""
    if pixels.dtype == np.uint8:
        return pixels
    out = np.empty(pixels.shape, dtype=np.uint8)
    row_bytes = max(1, pixels[:1].size) * 8
    for rows in row_blocks(pixels.shape[0], row_bytes):
        out[rows] = np.round(np.clip(pixels[rows], 0.0, 1.0) * 255.0)
    return out


def as_rgba(pixels: np.ndarray) -> np.ndarray:
    """L, LA, RGB or RGBA (H, W[, C]) pixels as RGBA: grey spread to RGB, alpha opaque where
    missing (1, or 255 for uint8 samples)."""
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    channels = pixels.shape[2]
    if channels == 4:
        return pixels
    if not 1 <= channels <= 3:
        raise ValueError(f"cannot use a {channels}-channel image as a colour map")
    out = np.empty(pixels.shape[:2] + (4,), dtype=pixels.dtype)
    colour = pixels[..., :1] if channels <= 2 else pixels[..., :3]
    out[..., :3] = colour
    out[..., 3] = pixels[..., 1] if channels == 2 else (255 if pixels.dtype == np.uint8 else 1)
    return out


def rgba_unorm8(pixels: np.ndarray) -> np.ndarray:
    """:func:`as_rgba` then :func:`to_unorm8`, in row blocks: no float RGBA copy."""
    pixels = np.asarray(pixels)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    if pixels.ndim != 3 or not 1 <= pixels.shape[2] <= 4:
        raise ValueError(f"cannot use an image of shape {pixels.shape} as a colour map")
    if pixels.shape[2] == 4:
        return to_unorm8(pixels)
    out = np.empty(pixels.shape[:2] + (4,), dtype=np.uint8)
    for rows in row_blocks(pixels.shape[0], pixels.shape[1] * 4 * 8):
        out[rows] = to_unorm8(as_rgba(pixels[rows]))
    return out


def _sampling(ctx, tex, *, repeat: bool, mipmaps: bool = False):
    if mipmaps:
        tex.build_mipmaps()
        tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    else:
        tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = repeat
    return tex


def _texels(rgba: np.ndarray, dtype: str) -> np.ndarray:
    """RGBA pixels as texels: 8-bit unsigned normalised (``f1``, converted in row blocks) or
    half floats (``f2``); uint8 RGB stays RGB (a 3-component texture, alpha 1), no copy."""
    if dtype == "f1":
        if rgba.dtype == np.uint8 and rgba.ndim == 3 and rgba.shape[2] == 3:
            return np.ascontiguousarray(rgba)
        return np.ascontiguousarray(rgba_unorm8(rgba))
    return np.ascontiguousarray(as_rgba(np.asarray(rgba)).astype(np.float16))


def box_mips(texels: np.ndarray) -> list[np.ndarray] | None:
    r"""The mip chain of uint8 texels (H, W, C) made by a 2 x 2 box in integers,
    :math:`\lfloor (a + b + c + d + 2) / 4 \rfloor` (a side of 1 pairs its texel with
    itself), down to 1 x 1; None where a level has an odd side over 1 (the driver's
    filter for such sizes is not a box)."""
    levels = [texels]
    level = texels
    while level.shape[0] > 1 or level.shape[1] > 1:
        h, w = level.shape[:2]
        if (h > 1 and h % 2) or (w > 1 and w % 2):
            return None
        rows = (slice(0, None, 2), slice(1, None, 2)) if h > 1 else (slice(None), slice(None))
        cols = (slice(0, None, 2), slice(1, None, 2)) if w > 1 else (slice(None), slice(None))
        total = level[rows[0], cols[0]].astype(np.uint16)
        for r, c in ((rows[1], cols[0]), (rows[0], cols[1]), (rows[1], cols[1])):
            total += level[r, c]
        total += 2
        total >>= 2
        level = total.astype(np.uint8)
        levels.append(level)
    return levels


def color_texture(ctx, rgba: np.ndarray, *, repeat: bool = False, mipmaps: bool = False, dtype: str = "f1",
                  srgb: bool = False, cpu_mips: bool = False):
    """Colour-type map as RGBA8 (or RGBA16F with ``dtype="f2"``: linear-light colour);
    defaults are ggsample09's colour map: bilinear, no mipmaps, clamp-to-edge. Grey and
    RGB arrays are expanded (alpha 1).

    ``srgb``: the 8-bit texels as ``GL_SRGB8_ALPHA8``, so a lookup returns
    :func:`~bumpkit.maps.color_space.srgb_decode` of the stored RGB (alpha as stored),
    decoded before filtering; the mipmaps are generated in linear light (Mesa decodes,
    box-filters and re-encodes each level; tests/gl/test_srgb_textures.py holds it to the
    numpy oracle). A uint8 RGBA or RGB array is uploaded as it is, no copy (RGB as a
    3-component texture, which samples alpha 1).

    ``cpu_mips`` (linear 8-bit data): the mipmaps are :func:`box_mips`, uploaded level by
    level (:func:`bumpkit.gl.mip_levels.upload_levels`), not generated: on llvmpipe the
    first ``glGenerateMipmap`` of each format in a process compiles a blit shader (about
    0.2 s; a 2048 x 2048 RGB chain then takes 0.05-0.09 s, the box here about as long).
    """
    if srgb and dtype != "f1":
        raise ValueError(f"an sRGB texture holds 8-bit texels, not {dtype}")
    texels = _texels(rgba, dtype)
    h, w, components = texels.shape
    levels = box_mips(texels) if mipmaps and cpu_mips and dtype == "f1" and not srgb else None
    if levels is not None:
        from bumpkit.gl.mip_levels import upload_levels

        tex = upload_levels(ctx, levels, dtype="f1")
        tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = repeat
        return tex
    internal = (GL_SRGB8_ALPHA8 if components == 4 else GL_SRGB8) if srgb else None
    tex = ctx.texture((w, h), components, texels, dtype=dtype, internal_format=internal)
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def color_texture_levels(ctx, levels: list[np.ndarray], *, repeat: bool = True, dtype: str = "f1"):
    """A colour texture whose mip levels are given (e.g. coverage-preserving ones)."""
    base = _texels(levels[0], dtype)
    h, w = base.shape[:2]
    tex = ctx.texture((w, h), 4, base, dtype=dtype)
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
    tex = ctx.texture((w, h), 1, values, dtype="f4")
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def signed_texture(ctx, values: np.ndarray, *, repeat: bool = True, mipmaps: bool = False):
    """A signed float map with 1-4 channels (RGBA16F-class data kept as float32)."""
    values = np.ascontiguousarray(values, dtype=np.float32)
    h, w = values.shape[:2]
    components = 1 if values.ndim == 2 else values.shape[2]
    tex = ctx.texture((w, h), components, values, dtype="f4")
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def normal_texture(ctx, normal_map: np.ndarray, fmt: str = "rgba8"):
    """Normal map from :func:`bumpkit.maps.material_normal_map`: bilinear, no mipmaps, repeat.

    ``rgba8`` stores ``0.5 n + 0.5`` and ``height`` (a uint8 map is taken as those texels,
    already encoded); the float formats store the signed normal as is and the height in
    0..255 units, as the original does.
    """
    h, w = normal_map.shape[:2]
    if fmt == "rgba8":
        data = normal_map if normal_map.dtype == np.uint8 else encode_unorm8(normal_map)
        dtype = "f1"
    elif fmt in _FLOAT_DTYPES:
        data = np.array(normal_map, dtype=np.float32, copy=True)
        data[..., 3] *= 255.0
        dtype = _FLOAT_DTYPES[fmt]
        if dtype == "f2":
            data = data.astype(np.float16)
    else:
        raise ValueError(f"unknown normal map format {fmt!r}")
    tex = ctx.texture((w, h), 4, np.ascontiguousarray(data), dtype=dtype)
    return _sampling(ctx, tex, repeat=True)


def float_texture_levels(ctx, levels: list[np.ndarray], *, repeat_x: bool = True, dtype: str = "f2"):
    """A float texture (RGB or RG) whose mip levels are given, each half the last (e.g. an
    environment's prefiltered chain); trilinear, ``repeat_x`` wraps s, t is clamped. The
    levels are uploaded by :func:`bumpkit.gl.mip_levels.upload_levels` (no
    ``glGenerateMipmap`` on EGL)."""
    from bumpkit.gl.mip_levels import upload_levels

    tex = upload_levels(ctx, levels, dtype=dtype)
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


def layered_texture(ctx, layers: np.ndarray, *, repeat: bool = True, mipmaps: bool = False):
    """A 2D texture array of (L, H, W, 4) samples, layer i the i-th (``sampler2DArray``,
    read at ``vec3(uv, i)``): uint8 samples as RGBA8, float ones as RGBA16F; trilinear with
    ``mipmaps`` (each layer its own chain, generated)."""
    layers = np.asarray(layers)
    dtype = "f1" if layers.dtype == np.uint8 else "f2"
    texels = np.ascontiguousarray(layers if dtype == "f1" else layers.astype(np.float16))
    count, h, w, components = texels.shape
    tex = ctx.texture_array((w, h, count), components, texels, dtype=dtype)
    return _sampling(ctx, tex, repeat=repeat, mipmaps=mipmaps)


def texture_bytes(tex) -> int:
    r"""The bytes a texture's texels take: per face (6 for a cube map) and mip level
    :math:`l`, :math:`\max(1, \lfloor w / 2^l \rfloor) \cdot \max(1, \lfloor h / 2^l \rfloor)
    \cdot` components :math:`\cdot` bytes per component, summed over the levels down to
    1x1 when the texture samples with mipmaps (bumpkit builds the whole chain whenever it
    sets a mipmap filter), else level 0 alone; a 2D array's layers alike. What the renderer's texture budget counts;
    a driver may pad rows or tiles."""
    import moderngl

    width, height = tex.size[:2]
    texel = tex.components * int(tex.dtype[1:])
    faces = 6 if isinstance(tex, moderngl.TextureCube) else tex.size[2] if isinstance(tex, moderngl.TextureArray) else 1
    total = width * height
    if tex.filter[0] in _MIPMAP_FILTERS:
        while width > 1 or height > 1:
            width, height = max(1, width // 2), max(1, height // 2)
            total += width * height
    return total * texel * faces
