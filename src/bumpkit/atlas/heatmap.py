"""Error heat maps: per-pixel error as colour on one fixed scale for the whole atlas.

The error is the largest RGB channel difference in 8-bit levels
(:func:`bumpkit.atlas.metrics.error_levels`). Levels 0 .. ``FULL_SCALE`` run through the
ramp black -> purple -> red -> orange -> yellow -> white (linear between the stops);
anything above ``FULL_SCALE`` is white. One scale for every cell, so cells compare.
Pixels outside the comparison mask are drawn in ``OUTSIDE`` (light grey).
"""

from __future__ import annotations

import numpy as np

FULL_SCALE = 64
OUTSIDE = (225, 225, 225)
STOPS = np.array([
    [0, 0, 0],
    [90, 20, 140],
    [210, 40, 40],
    [250, 140, 20],
    [250, 230, 60],
    [255, 255, 255],
], dtype=np.float64)


def ramp(levels: np.ndarray) -> np.ndarray:
    """(..., 3) uint8 colours of error levels (int or float), clipped at ``FULL_SCALE``."""
    x = np.clip(np.asarray(levels, dtype=np.float64) / FULL_SCALE, 0.0, 1.0) * (len(STOPS) - 1)
    i = np.minimum(np.floor(x).astype(np.intp), len(STOPS) - 2)
    f = (x - i)[..., None]
    return np.round(STOPS[i] * (1.0 - f) + STOPS[i + 1] * f).astype(np.uint8)


def heat_map(levels: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8: the ramp inside ``mask``, ``OUTSIDE`` elsewhere."""
    out = ramp(levels)
    out[~np.asarray(mask, dtype=bool)] = OUTSIDE
    return out


def shrink(levels: np.ndarray, mask: np.ndarray, factor: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Levels and mask shrunk ``factor`` times: each block keeps its worst compared
    error (so a thin wrong edge stays visible), and is compared if any pixel of it is;
    the last rows and columns that do not fill a block are dropped."""
    levels = np.where(np.asarray(mask, dtype=bool), np.asarray(levels), -1)
    h, w = (levels.shape[0] // factor) * factor, (levels.shape[1] // factor) * factor
    blocks = levels[:h, :w].reshape(h // factor, factor, w // factor, factor).max(axis=(1, 3))
    return np.maximum(blocks, 0), blocks >= 0


def legend(width: int, height: int) -> np.ndarray:
    """A horizontal bar of the ramp from 0 (left) to ``FULL_SCALE`` (right)."""
    row = ramp(np.linspace(0.0, FULL_SCALE, max(width, 2)))
    return np.repeat(row[None, :width], height, axis=0)


__all__ = ["FULL_SCALE", "OUTSIDE", "STOPS", "heat_map", "legend", "ramp", "shrink"]
