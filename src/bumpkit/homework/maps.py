"""The colour and height maps of a homework run, loaded as ggsample09 loads them.

* TGA files (what the original reads: ``color.tga`` and ``height.tga`` in its folder) go
  through :mod:`bumpkit.homework.tga`: rows in file order, the colour texture filled as
  the pixel size's OpenGL format fills it, the height taken from each pixel's first byte.
* Other formats (PNG, JPEG, ...), which the original cannot read, are read by
  :mod:`bumpkit.io` with row 0 = the top of the picture (the same placement as a
  top-left-origin TGA, like the shipped files): colour as RGBA, height as the grey value
  (luminance for a colour image).
* A map not given is the built-in planet (the maps ``bumpkit homework init`` writes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bumpkit.render import SurfaceMaps, builtin_maps

from bumpkit.homework.names import DEFAULT_COLOR, DEFAULT_HEIGHT  # noqa: F401 - named here too


def _is_tga(path: Path) -> bool:
    return path.suffix.lower() == ".tga"


def read_color_map(path: Path) -> np.ndarray:
    """float32 ``(H, W, 4)`` in [0, 1]: the colour texture's texels, row 0 at t = 0."""
    if _is_tga(path):
        from bumpkit.homework.tga import read_tga

        return read_tga(path).texture_rgba().astype(np.float32) / np.float32(255.0)
    from bumpkit.io.map_files import read_color_map

    return read_color_map(path)


def read_height_map(path: Path) -> np.ndarray:
    """float32 ``(H, W)`` in [0, 1]: the height the normal map is made from, row 0 at t = 0."""
    if _is_tga(path):
        from bumpkit.homework.tga import read_tga

        return read_tga(path).height_bytes().astype(np.float32) / np.float32(255.0)
    from bumpkit.io.map_files import read_height_map

    return read_height_map(path, unit=True)


def homework_maps(color: Path | None = None, height: Path | None = None) -> SurfaceMaps:
    """The maps of a run: each file where given, the built-in planet's map otherwise."""
    base = builtin_maps("planet") if color is None or height is None else None
    names = [p.name for p in (color, height) if p is not None]
    return SurfaceMaps(
        color=read_color_map(color) if color is not None else base.color,
        height=read_height_map(height) if height is not None else base.height,
        name="+".join(names) or "planet",
    )
