"""Small test scenes for the parallax family: a plane whose texture coordinates span only
the middle of the texture (so no ray crosses the wrap-around seam), with maps that vary
along t only."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bumpkit.analysis.scenes import accuracy_scene
from bumpkit.render.scene import SurfaceMaps

SIZE = (96, 72)
TEXELS = 64


def column_maps(heights_along_t: np.ndarray, *, width: int = TEXELS, flat_normals: bool = False,
                albedo=(0.8, 0.8, 0.8, 1.0)) -> SurfaceMaps:
    """Maps whose height varies along t only; ``flat_normals`` shades with (0, 0, 1) so
    only the shadow changes the light."""
    h = np.repeat(np.asarray(heights_along_t, np.float32)[:, None], width, axis=1)
    color = np.broadcast_to(np.asarray(albedo, np.float32), (*h.shape, 4)).copy()
    normal = None
    if flat_normals:
        normal = np.zeros((*h.shape, 4), np.float32)
        normal[..., 2] = 1.0
        normal[..., 3] = h
    return SurfaceMaps(color=color, height=h, normal=normal, name="column", color_wrap="repeat")


def step_heights(n: int = TEXELS, *, high_near: bool = True) -> np.ndarray:
    """0 on one half, 1 on the other; ``high_near``: the high half is t >= 0.5 (the image's
    bottom, nearer the eye when the plane's top is turned away)."""
    h = np.zeros(n, np.float32)
    if high_near:
        h[n // 2:] = 1.0
    else:
        h[: n // 2] = 1.0
    return h


def ramp_heights(n: int = TEXELS, slope: float = 1.0) -> np.ndarray:
    """h(t) = clamp(0.5 + slope (t - 0.5), 0, 1) at the texel centres (exactly linear between them)."""
    t = (np.arange(n) + 0.5) / n
    return np.clip(0.5 + slope * (t - 0.5), 0.0, 1.0).astype(np.float32)


def middle_uvs(scene, lo: float = 0.25, hi: float = 0.75):
    """The scene with its plane's uv remapped from [0, 1] to [lo, hi]."""
    mesh = scene.mesh
    return replace(scene, mesh=replace(mesh, uvs=(lo + (hi - lo) * mesh.uvs).astype(np.float32)))


def column_scene(heights_along_t, degrees: float, **maps_options):
    return middle_uvs(accuracy_scene(column_maps(heights_along_t, **maps_options), degrees))


def interior(mask: np.ndarray, margin: int = 2) -> np.ndarray:
    """The mask shrunk by ``margin`` pixels (no pixel at a triangle's outer edge)."""
    out = mask.copy()
    for _ in range(margin):
        shrunk = out.copy()
        shrunk[1:, :] &= out[:-1, :]
        shrunk[:-1, :] &= out[1:, :]
        shrunk[:, 1:] &= out[:, :-1]
        shrunk[:, :-1] &= out[:, 1:]
        out = shrunk
    return out
