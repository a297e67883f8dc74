"""The textures of one :class:`~bumpkit.render.scene.SurfaceMaps` on one context, made on
first use and cached: a program binds only the samplers it declares.

Colour rule: a technique lit by the glTF core reads the colour and emission maps in linear
light (the ``linear`` texture option), decoded unless the maps say they hold linear data
(``color_srgb``, ``emission_srgb``). uint8 maps (8-bit files) are uploaded as they are as
sRGB textures (``GL_SRGB8_ALPHA8``), which the sampler decodes before filtering, mipmaps
made in linear light; float maps (16-bit files, the built-in procedural materials) take
the float path: RGB decoded here by :func:`~bumpkit.maps.color_space.srgb_decode`, the
GPU decode's oracle, into half floats (8 bits would lose the darks). Without ``linear``
(the lecture's core) a colour map is read as stored.

Each texture is made as its map kind's record says (:data:`bumpkit.map_kinds.MAP_KINDS`:
format, mipmaps, colour space, wrap), or by the builder the record names (``_build_<name>``:
the colour map with its wrap, filter and coverage mips, the normal map, the height field,
Blinn's offsets, the normalisation cube). Missing optional maps get their kind's neutral
stand-in, so every technique runs on every map set. A material without
a normal map gets one made from its heights: +Y up for every technique, the original
program's own (y-down) map for the ggsample09 family (the ``material_normal_map`` build
option, :func:`bumpkit.maps.material_normal_map`).

The maps are held weakly: the renderer caches these sets by map identity, and a cache
that kept the maps alive would keep every map set a notebook or batch loop ever drew.
"""

from __future__ import annotations

import weakref

import numpy as np

from bumpkit.gl.textures import (
    as_rgba, color_texture, color_texture_levels, cube_texture, layered_texture, normal_texture, scalar_texture,
    signed_texture, texture_bytes,
)
from bumpkit.gl.texture_sampling import apply_sampling, set_wrap
from bumpkit.maps import material_normal_map
from bumpkit.map_kinds import MAP_KINDS, PACKED, kind_of_sampler
from bumpkit.mesh.model import unit_floats


def signed_normals(normal: np.ndarray) -> np.ndarray:
    """A map set's normal map as signed normal + height: uint8 texels decoded
    (:func:`~bumpkit.maps.decode_unorm8`), float ones as they are."""
    from bumpkit.maps import decode_unorm8

    return decode_unorm8(normal) if normal.dtype == np.uint8 else normal


class SceneTextures:
    def __init__(self, ctx, maps, *, nz: float, normal_format: str):
        self.ctx = ctx
        self._maps = weakref.ref(maps)
        self.nz = nz
        self.normal_format = normal_format
        self._textures: dict[tuple, object] = {}
        self._bytes: dict[tuple, int] = {}

    @property
    def maps(self):
        """The map set, or None once it has been garbage-collected."""
        return self._maps()

    @property
    def nbytes(self) -> int:
        """The texel bytes of the textures made so far (:func:`~bumpkit.gl.textures.texture_bytes`)."""
        return sum(self._bytes.values())

    def normal_map(self, kind: str = "up") -> np.ndarray:
        """Signed normal + height (H, W, 4): the given one (uint8 texels decoded), else the
        one of this ``kind`` made from the height (``up`` or ``ggsample09``, see
        :func:`material_normal_map`). Not kept: the texture made from it is."""
        if self.maps.normal is not None:
            return signed_normals(self.maps.normal)
        return material_normal_map(self.maps.height, nz=self.nz, kind=kind)

    def get(self, name: str, **options):
        maps = self.maps
        packed = PACKED.get(kind_of_sampler(name).name)
        if packed is not None:
            array = maps.array(kind_of_sampler(name).name)
            same_sampling = maps.samplers.get(name) == maps.samplers.get(MAP_KINDS[packed].sampler)
            if array is not None and array is getattr(maps, packed) and same_sampling:
                return self.get(MAP_KINDS[packed].sampler)  # one image: one texture (R occlusion, G B the rest)
        if name == "normal" and self.maps.normal is not None:
            options.pop("material_normal_map", None)  # a given map is used as it is
        key = (name, *sorted(options.items()))
        tex = self._textures.get(key)
        if tex is None:
            tex = self._build(name, **options)
            self._textures[key] = tex
            self._bytes[key] = texture_bytes(tex)
        return tex

    def _build(self, name: str, **options):
        """The texture of sampler ``name``: its kind's builder where the record names one
        (:attr:`~bumpkit.map_kinds.MapKind.builder`), else the kind's array (or stand-in)
        uploaded by the record (:meth:`_upload`)."""
        kind = kind_of_sampler(name)
        if kind.builder is not None:
            tex = getattr(self, f"_build_{kind.builder}")(options)
        else:
            tex = self._upload(kind, options)
        sampling = self.maps.samplers.get(name)
        if sampling is not None:  # the file's sampler: wrap and filters as it says
            apply_sampling(self.ctx, tex, sampling)
        return tex

    def _upload(self, kind, options):
        """A material kind's array, or its stand-in, as the record says: an sRGB kind by the
        colour rule; one channel (``r32f``, or ``stored`` single values) as R32F; a 2D array's
        layers as one texture array; else 8-bit RGBA (``stored``: half floats for float
        samples), mipmaps by :func:`box_mips` on the CPU."""
        array = self.maps.array(kind.name)
        if array is None:
            array = kind.stand_in_array()
        if kind.layers:  # a 2D array: (layers, H, W, 4), packed by bumpkit.scenes.layer_maps
            return layered_texture(self.ctx, array, repeat=kind.repeat, mipmaps=kind.mips)
        if kind.colour_space == "srgb":
            decode = bool(options.get("linear", 0)) and getattr(self.maps, f"{kind.field}_srgb")
            return self._colour_texture(array, decode, repeat=kind.repeat, mipmaps=kind.mips)
        if kind.format == "r32f" or (kind.format == "stored" and array.ndim == 2):
            return scalar_texture(self.ctx, array, repeat=kind.repeat, mipmaps=kind.mips)
        dtype = "f1" if kind.format == "rgba8" or array.dtype == np.uint8 else "f2"
        return color_texture(self.ctx, array, repeat=kind.repeat, mipmaps=kind.mips, cpu_mips=kind.mips, dtype=dtype)

    def _build_color(self, options):
        ctx, maps = self.ctx, self.maps
        tex = self._color(options)
        set_wrap(ctx, tex, maps.color_wrap, maps.color_wrap_t or maps.color_wrap)
        if maps.color_filter == "nearest":
            tex.filter = (ctx.NEAREST, ctx.NEAREST)
        return tex

    def _build_normal(self, options):
        ctx, maps = self.ctx, self.maps
        kind = options.get("material_normal_map", "up")
        if kind == "ggsample09" and maps.normal is None and self.normal_format == "rgba8":
            # the texels straight from the heights, by table where they are 8-bit levels
            # (maps/ggsample09_unorm8.py): the same texels, without the float map
            from bumpkit.maps.ggsample09_unorm8 import ggsample09_normal_map_unorm8

            return normal_texture(ctx, ggsample09_normal_map_unorm8(maps.height, nz=self.nz), "rgba8")
        if maps.normal is not None and maps.normal.dtype == np.uint8 and self.normal_format == "rgba8":
            return normal_texture(ctx, maps.normal, "rgba8")  # the texels as they are
        return normal_texture(ctx, self.normal_map(kind), self.normal_format)

    def _build_height(self, options):
        if "flat" in options:  # a flat field at this height instead of the maps' (the viewer on a model)
            return scalar_texture(self.ctx, np.full((1, 1), float(options["flat"]), np.float32), mipmaps=False)
        height = self.maps.height
        sigma = float(options.get("height_blur", 0.0))
        if sigma > 0.0:
            # the lecture's advice (§5.1): blur the height map a little first
            from bumpkit.maps.filters import gaussian_blur

            height = gaussian_blur(height, sigma=sigma, border="wrap")
        # SurfaceMaps' heights are in [0, 1]; the marches rely on it (POM's gap at the
        # top of the volume is >= 0 and its march ends at the bottom at the latest), so
        # a float map that strays outside is clamped here, once, not per lookup
        if height.size and not (height.min() >= 0.0 and height.max() <= 1.0):
            height = np.clip(height, 0.0, 1.0)  # a copy only where one is needed (big maps)
        # levels=base: a technique that reads level 0 only (Technique.height_levels)
        return scalar_texture(self.ctx, height, repeat=True, mipmaps=options.get("levels", "all") != "base")

    def _build_offsets(self, options):
        return signed_texture(self.ctx, self._blinn_offsets(), repeat=True)

    def _build_normalize_cube(self, options):
        from bumpkit.maps.cube_map import normalization_cube_map

        # checked when given (Technique.bind: a power of two, 1..2048), not here
        size = int(options.get("cube_size", 32))
        return cube_texture(self.ctx, normalization_cube_map(size, bits=None))

    def _build_scene_behind(self, options):
        # a frame drawn without the pass behind (Renderer.draw, the web page's stand-in):
        # nothing behind, so the environment shows through as before
        kind = MAP_KINDS["scene_behind"]
        return color_texture(self.ctx, kind.stand_in_array(), repeat=kind.repeat, dtype="f2")

    def _build_environment(self, options):
        raise KeyError("the environment's samplers are bound by bumpkit.render.environment_textures, not a map set")

    def _blinn_offsets(self) -> np.ndarray:
        """Blinn's (b_u, b_v): from a given normal map n (normalize(b_u, b_v, 1) = n, so
        b = n.xy / n.z; a loaded model's own map), else from the heights; a height map
        smaller than 2 x 2 (a model without one) is flat: zero offsets."""
        maps = self.maps
        if maps.normal is not None:
            n = signed_normals(maps.normal)
            return (n[..., :2] / np.maximum(n[..., 2:3], 1e-3)).astype(np.float32)
        if min(maps.height.shape[:2]) < 2:
            return np.zeros((1, 1, 2), np.float32)
        from bumpkit.maps.blinn_offsets import blinn_offsets

        return blinn_offsets(maps.height, nz=self.nz, y="up")

    @staticmethod
    def linear_light(pixels: np.ndarray) -> np.ndarray:
        """The float path's texels: RGBA float32 with RGB sRGB-decoded exactly, alpha as it is."""
        from bumpkit.maps.color_space import srgb_decode

        color = as_rgba(unit_floats(np.asarray(pixels)))
        return np.concatenate([srgb_decode(color[..., :3]), color[..., 3:]], axis=2).astype(np.float32)

    def _colour_texture(self, pixels: np.ndarray, decode: bool, **sampling):
        """A colour-type map by the colour rule (module docstring), sRGB-decoded or as stored."""
        if not decode:  # linear data: an 8-bit chain made here (color_texture's cpu_mips)
            return color_texture(self.ctx, pixels, **sampling, dtype="f1" if pixels.dtype == np.uint8 else "f2",
                                 cpu_mips=pixels.dtype == np.uint8)
        if pixels.dtype == np.uint8:
            return color_texture(self.ctx, pixels, **sampling, srgb=True)
        return color_texture(self.ctx, self.linear_light(pixels), **sampling, dtype="f2")

    def _color(self, options):
        ctx, maps = self.ctx, self.maps
        repeat = maps.color_wrap == "repeat"
        linear = bool(options.get("linear", 0))  # the glTF core's: in linear light, half floats on the float path
        decode = linear and maps.color_srgb
        if "coverage_mips" in options:
            # alpha-tested maps: mipmapped, and with coverage kept per level unless off
            # (on the float path: the levels are made here)
            color = self.linear_light(maps.color) if decode else as_rgba(unit_floats(maps.color))
            dtype = "f2" if linear else "f1"
            if options["coverage_mips"] >= 0.5:
                from bumpkit.maps.coverage_mips import coverage_preserving_mips

                levels = coverage_preserving_mips(color, threshold=float(options.get("alpha_threshold", 0.5)))
                return color_texture_levels(ctx, levels, repeat=repeat, dtype=dtype)
            return color_texture(ctx, color, repeat=repeat, mipmaps=True, dtype=dtype)
        if not linear:
            return color_texture(ctx, maps.color, repeat=repeat)  # 8-bit texels, as ggsample09's
        return self._colour_texture(maps.color, decode, repeat=repeat)

    def release(self) -> None:
        for tex in self._textures.values():
            tex.release()
        self._textures.clear()
        self._bytes.clear()
