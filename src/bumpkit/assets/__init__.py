"""Built-in procedural materials, so that bumpkit runs with no input files.

Each generator returns a :class:`MaterialMaps`: a float32 RGBA colour map (H, W, 4) and a
float32 height map (H, W), both in [0, 1] and exact multiples of 1/255 (lossless as 8-bit
textures), with row 0 at the top of the image (t grows downwards).

* :func:`planet` - the ggsample09 homework's kind of planet: 1024 x 512 equirectangular,
  row 0 = north pole, seas at height exactly 0 (where the shader adds its highlight).
* :func:`bricks` - a running-bond brick wall that tiles on both axes, mortar at 0.

:func:`builtin` looks a material up by name and caches it at its default settings; the
cached arrays are read-only because every caller shares them.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

from bumpkit.assets.bricks import bricks
from bumpkit.assets.cobblestones import cobblestones
from bumpkit.assets.disk_cache import cached_material
from bumpkit.assets.noise import MaterialMaps
from bumpkit.assets.planet import planet
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

__all__ = ["BUILTIN", "MaterialMaps", "bricks", "builtin", "cobblestones", "planet"]

BUILTIN: dict[str, Callable[..., MaterialMaps]] = {"planet": planet, "bricks": bricks, "cobblestones": cobblestones}


@functools.lru_cache(maxsize=None)
def builtin(name: str) -> MaterialMaps:
    """The built-in material ``name`` at its default settings, generated once per process
    and kept in the disk cache between processes (:mod:`bumpkit.assets.disk_cache`).

    Raises
    ------
    InputError
        If ``name`` is not a key of :data:`BUILTIN`.
    """
    factory = BUILTIN.get(name)
    if factory is None:
        choices = ", ".join(sorted(BUILTIN))
        raise InputError(Text(N_("unknown built-in material {name}; choose from: {choices}"), name=repr(name), choices=choices))
    return cached_material(name, factory)
