"""The textures of one :class:`~bumpkit.render.scene.SurfaceMaps` on one context, made on
first use and cached: a program binds only the samplers it declares.

Missing optional maps get neutral stand-ins, so every technique runs on every map set:
specular white (K_spec unchanged), gloss 0.5, decal fully transparent. A material without
a normal map gets one made from its heights: +Y up for every technique, the original
program's own (y-down) map for the ggsample09 family (the ``material_normal_map`` build
option, :func:`bumpkit.maps.material_normal_map`).

The maps are held weakly: the renderer caches these sets by map identity, and a cache
that kept the maps alive would keep every map set a notebook or batch loop ever drew.
"""

from __future__ import annotations

import weakref

import numpy as np

from bumpkit.errors import InputError
from bumpkit.gl.textures import (color_texture, color_texture_levels, cube_texture, normal_texture, scalar_texture,
                                 signed_texture, texture_bytes)
from bumpkit.maps import material_normal_map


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
        """Signed normal + height (H, W, 4): the given one, else the one of this ``kind``
        made from the height (``up`` or ``ggsample09``, see :func:`material_normal_map`).
        Not kept: the texture made from it is."""
        if self.maps.normal is not None:
            return self.maps.normal
        return material_normal_map(self.maps.height, nz=self.nz, kind=kind)

    def get(self, name: str, **options):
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
        ctx, maps = self.ctx, self.maps
        if name == "color":
            tex = self._color(options)
            tex.repeat_x = maps.color_wrap != "clamp"
            tex.repeat_y = (maps.color_wrap_t or maps.color_wrap) != "clamp"
            if maps.color_filter == "nearest":
                tex.filter = (ctx.NEAREST, ctx.NEAREST)
            return tex
        if name == "normal":
            return normal_texture(ctx, self.normal_map(options.get("material_normal_map", "up")), self.normal_format)
        if name == "specular_map":
            spec = maps.specular if maps.specular is not None else np.ones((1, 1, 4), np.float32)
            return color_texture(ctx, spec, repeat=True)
        if name == "gloss_map":
            gloss = maps.gloss if maps.gloss is not None else np.full((1, 1), 0.5, np.float32)
            return scalar_texture(ctx, gloss, repeat=True, mipmaps=False)
        if name == "decal_map":
            decal = maps.decal if maps.decal is not None else np.zeros((1, 1, 4), np.float32)
            return color_texture(ctx, decal, repeat=False)
        if name == "height_map":
            height = maps.height
            sigma = float(options.get("height_blur", 0.0))
            if sigma > 0.0:
                # the lecture's advice (§5.1): blur the height map a little first
                from bumpkit.maps.filters import gaussian_blur

                height = gaussian_blur(height, sigma=sigma, border="wrap")
            return scalar_texture(ctx, height, repeat=True, mipmaps=True)
        if name == "offset_map":
            from bumpkit.maps.blinn_offsets import blinn_offsets

            return signed_texture(ctx, blinn_offsets(maps.height, nz=self.nz, y="up"), repeat=True)
        if name == "normalize_cube":
            from bumpkit.maps.cube_map import normalization_cube_map

            size = int(options.get("cube_size", 32))
            if size < 1 or size & (size - 1) or size > 2048:
                raise InputError(f"cube map size {size}: must be a power of two from 1 to 2048")
            return cube_texture(ctx, normalization_cube_map(size, bits=None))
        raise KeyError(f"no texture for sampler {name!r}")

    def _color(self, options):
        ctx, maps = self.ctx, self.maps
        repeat = maps.color_wrap == "repeat"
        if "coverage_mips" in options:
            # alpha-tested maps: mipmapped, and with coverage kept per level unless off
            if options["coverage_mips"] >= 0.5:
                from bumpkit.maps.coverage_mips import coverage_preserving_mips

                levels = coverage_preserving_mips(maps.color, threshold=float(options.get("alpha_threshold", 0.5)))
                return color_texture_levels(ctx, levels, repeat=repeat)
            return color_texture(ctx, maps.color, repeat=repeat, mipmaps=True)
        return color_texture(ctx, maps.color, repeat=repeat)

    def release(self) -> None:
        for tex in self._textures.values():
            tex.release()
        self._textures.clear()
        self._bytes.clear()
