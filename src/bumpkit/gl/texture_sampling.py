"""A texture sampled as a file's sampler says (glTF ``samplers``: wrapS, wrapT, magFilter,
minFilter; OBJ's ``-clamp``): :class:`~bumpkit.mesh.model.TextureSampling` on a moderngl
texture.

Wrap: ``repeat`` (GL_REPEAT), ``clamp`` (GL_CLAMP_TO_EDGE), ``mirror``
(GL_MIRRORED_REPEAT: 0..1 as stored, 1..2 backwards). moderngl's texture API has repeat
and clamp only, so mirrored repeat is set with the platform GL library's own
``glTexParameteri`` (a GL 1.0 entry point every GL library exports; on Linux GLVND's
dispatcher sends it to the current context), on a spare texture unit so that no binding
of a draw in progress changes. Filters: glTF's numbers are GL's enums (9728 NEAREST ...
9987 LINEAR_MIPMAP_LINEAR); a mipmap filter on a texture made without levels generates
them first (glGenerateMipmap; sRGB textures in linear light).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys
from functools import lru_cache

GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_2D_ARRAY = 0x8C1A
GL_TEXTURE_WRAP_S = 0x2802
GL_TEXTURE_WRAP_T = 0x2803
GL_MIRRORED_REPEAT = 0x8370

FILTER_ENUMS = {"nearest": 0x2600, "linear": 0x2601, "nearest_mipmap_nearest": 0x2700,
                "linear_mipmap_nearest": 0x2701, "nearest_mipmap_linear": 0x2702, "linear_mipmap_linear": 0x2703}
"""glTF's filter names (bumpkit.mesh.gltf.FILTER_NAMES) -> GL's enums (the same numbers)."""

MIPMAP_FILTERS = frozenset(code for name, code in FILTER_ENUMS.items() if "mipmap" in name)


@lru_cache(maxsize=1)
def _tex_parameteri():
    """The platform's ``glTexParameteri``, or None where no GL library exports it."""
    names = {"win32": ["opengl32"], "darwin": ["/System/Library/Frameworks/OpenGL.framework/OpenGL"]}.get(
        sys.platform, ["libOpenGL.so.0", "libGL.so.1", ctypes.util.find_library("OpenGL"), ctypes.util.find_library("GL")])
    for name in filter(None, names):
        try:
            function = ctypes.CDLL(name).glTexParameteri
        except (OSError, AttributeError):
            continue
        function.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
        function.restype = None
        return function
    return None


def set_wrap(ctx, tex, wrap_s: str, wrap_t: str) -> None:
    """The wrap modes of ``tex`` per axis: ``repeat``, ``clamp`` or ``mirror``."""
    tex.repeat_x = wrap_s != "clamp"
    tex.repeat_y = wrap_t != "clamp"
    mirrored = [axis for axis, wrap in ((GL_TEXTURE_WRAP_S, wrap_s), (GL_TEXTURE_WRAP_T, wrap_t)) if wrap == "mirror"]
    if not mirrored:
        return
    set_parameter = _tex_parameteri()
    if set_parameter is None:
        raise RuntimeError("mirrored repeat needs glTexParameteri, and no GL library here exports it")
    tex.use(spare_unit(ctx))  # bound (and the unit made active) where no draw binds a map
    import moderngl

    target = GL_TEXTURE_2D_ARRAY if isinstance(tex, moderngl.TextureArray) else GL_TEXTURE_2D
    for axis in mirrored:
        set_parameter(target, axis, GL_MIRRORED_REPEAT)


def spare_unit(ctx) -> int:
    """The last texture unit, which no sampler uses (bumpkit.gl.textures.SAMPLER_UNITS)."""
    return int(ctx.info["GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS"]) - 1


def apply_sampling(ctx, tex, sampling) -> None:
    """``tex`` wrapped and filtered as ``sampling`` (a TextureSampling) says."""
    set_wrap(ctx, tex, sampling.wrap_s, sampling.wrap_t)
    minify = FILTER_ENUMS[sampling.min_filter]
    if minify in MIPMAP_FILTERS and tex.filter[0] not in MIPMAP_FILTERS:
        tex.build_mipmaps()  # the levels the filter reads (a texture made with its own keeps them)
    tex.filter = (minify, FILTER_ENUMS[sampling.mag_filter])
