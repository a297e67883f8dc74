"""A procedural cobblestone pavement that tiles on both axes (the Toy Shop's street).

Stones are the cells of a jittered-grid Voronoi diagram: ``stones x stones`` cells per
tile, one seed point in each, jittered within its cell, the grid wrapped at the tile's
edges so the pattern repeats seamlessly (``GL_REPEAT``). For a texel with nearest and
second-nearest seed distances F1 <= F2 (in cell units), ``(F2 - F1) / 2`` approximates
its distance to the cell border; the joint is where that is below ``joint``, at height
exactly 0, and each stone rises from it over a rounded (quarter-circle) shoulder
``shoulder`` wide to a domed top,

    h = dome * sqrt(1 - (1 - into)^2),   into = clamp((d - joint) / shoulder, 0, 1),
    dome = top - crown * F1^2 / 2  (a little lower towards the stone's rim),

with a weathered, noisy surface. Row 0 is the top of the image (t grows downwards).
"""

from __future__ import annotations

import numpy as np

from bumpkit.assets.noise import GradientNoise3, MaterialMaps, frozen, levels_to_float, quantise_levels, tileable_fbm
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

__all__ = ["cobblestones"]

_JOINT = 0.06     # half-width of the sand joint, cell units
_SHOULDER = 0.16  # width of the rounded shoulder, cell units
_TOP = 0.9
_CROWN = 0.5
_SAND_RGB = (150, 138, 112)


def cobblestones(*, seed: int = 5, size: int = 512, stones: int = 8) -> MaterialMaps:
    """Generate a tileable cobblestone pavement's colour and height maps.

    Parameters
    ----------
    seed : int
        Non-negative; the same seed gives bit-identical maps.
    size : int
        Width and height in texels (16..8192).
    stones : int
        Stones across the tile on each axis (2..64).

    Returns
    -------
    MaterialMaps
        ``color`` (size, size, 4) RGBA and ``height`` (size, size), float32 multiples of
        1/255, row 0 = top. Joints have height 0 and sandy colour; stones reach about
        0.9, each with its own grey-brown tint. Alpha is 1.
    """
    _check_args(seed, size, stones)
    rng = np.random.default_rng([seed, 11])
    surface = GradientNoise3([seed, 12])
    jitter = 0.15 + 0.7 * rng.random((stones, stones, 2))  # seed position inside its cell

    coords = (np.arange(size, dtype=np.float64) + 0.5) / size * stones
    x = coords[None, :]
    y = coords[:, None]
    cell_x = np.floor(x).astype(np.intp)
    cell_y = np.floor(y).astype(np.intp)
    first = np.full((size, size), np.inf)
    second = np.full((size, size), np.inf)
    owner = np.zeros((size, size), dtype=np.intp)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            cx = cell_x + dx
            cy = cell_y + dy
            wx, wy = cx % stones, cy % stones  # the wrapped cell's seed, placed in this copy
            px = cx + jitter[wy, wx, 0]
            py = cy + jitter[wy, wx, 1]
            dist = np.sqrt((x - px) ** 2 + (y - py) ** 2)
            closer = dist < first
            second = np.where(closer, first, np.minimum(second, dist))
            first = np.where(closer, dist, first)
            owner = np.where(closer, wy * stones + wx, owner)

    border = 0.5 * (second - first)
    into = np.clip((border - _JOINT) / _SHOULDER, 0.0, 1.0)
    profile = np.sqrt(1.0 - (1.0 - into) ** 2)
    uu = (np.arange(size, dtype=np.float64) + 0.5)[None, :] / size
    vv = (np.arange(size, dtype=np.float64) + 0.5)[:, None] / size
    grain = tileable_fbm(surface, uu, vv, cells=(stones * 2, stones * 2), octaves=4, layer=2.0)
    lift = 0.06 * (rng.random(stones * stones) * 2.0 - 1.0)
    dome = _TOP + lift[owner] - _CROWN * 0.5 * first**2 + 0.05 * grain
    stone = border > _JOINT
    relief = np.where(stone, np.clip(dome, 0.05, 1.0) * profile, 0.0)
    levels = np.where(stone, np.maximum(quantise_levels(relief), 1), 0)

    tint = _stone_palette(rng, stones * stones)[owner]
    shade = (1.0 + 0.2 * grain - 0.2 * (1.0 - into))[..., None]
    sand = np.array(_SAND_RGB, dtype=np.float64) / 255.0 * (1.0 + 0.25 * grain)[..., None]
    rgb = np.where(stone[..., None], tint * shade, sand)
    color = np.ones((size, size, 4), dtype=np.float32)
    color[..., :3] = levels_to_float(quantise_levels(rgb))
    return MaterialMaps(name="cobblestones", color=frozen(color), height=frozen(levels_to_float(levels)))


def _stone_palette(rng: np.random.Generator, count: int) -> np.ndarray:
    greys = np.array([[120, 116, 110], [104, 98, 92], [136, 126, 112], [96, 96, 100]], dtype=np.float64)
    pick = rng.integers(0, len(greys), count)
    light = 0.85 + 0.3 * rng.random(count)
    return greys[pick] * light[:, None] / 255.0


def _check_args(seed: int, size: int, stones: int) -> None:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(Text(N_("cobblestones seed must be a non-negative integer, got {seed}"), seed=repr(seed)))
    for label, value, low, high in (("size", size, 16, 8192), ("stones", stones, 2, 64)):
        integral = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
        if not integral or not low <= value <= high:
            raise InputError(Text(N_("cobblestones {label} must be an integer in {low}..{high}, got {value}"), label=label, low=low, high=high, value=repr(value)))
