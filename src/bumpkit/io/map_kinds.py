"""Telling height maps and normal maps apart, for the obvious mistakes.

A tangent-space normal map stored as 0.5 n + 0.5 is bluish: mostly upward normals give
blue near 1 and red and green near 0.5, and its texels decode to unit vectors. A height
map is grey (R = G = B) or single-channel. These tests are deliberately conservative:
they catch a file given to the wrong option, not every odd map. They need little memory:
the normal-map test looks at about a million evenly spaced texels, the grey test goes
block by block.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.budget import row_blocks
from bumpkit.io.images import LoadedImage

PROBE_TEXELS = 1 << 20
"""The most texels :func:`looks_like_normal_map` and :func:`preview` look at."""


def _step(shape: tuple[int, ...], texels: int) -> int:
    return max(1, math.ceil(math.sqrt(shape[0] * shape[1] / texels)))


def preview(image: LoadedImage, texels: int = PROBE_TEXELS) -> np.ndarray:
    """float32 ``(h, w, C)`` in [0, 1]: the samples of every ``s``-th row and column,
    ``s`` the smallest step that keeps at most about ``texels`` texels (1 for smaller
    images, which are then taken whole)."""
    step = _step(image.pixels.shape, texels)
    values = image.pixels[::step, ::step].astype(np.float32)
    values /= np.float32((1 << image.bits) - 1)
    return values


def looks_like_normal_map(rgb: np.ndarray) -> bool:
    """True when an (H, W, 3+) image in [0, 1] decodes to nearly unit, mostly +z vectors
    (judged on at most about :data:`PROBE_TEXELS` evenly spaced texels)."""
    if rgb.ndim != 3 or rgb.shape[2] < 3:
        return False
    step = _step(rgb.shape, PROBE_TEXELS)
    n = rgb[::step, ::step, :3].astype(np.float64) * 2.0 - 1.0
    length = np.linalg.norm(n, axis=2)
    unit_share = np.mean(np.abs(length - 1.0) < 0.1)
    return bool(unit_share > 0.9 and np.median(n[..., 2]) > 0.5)


def looks_like_height_map(rgb: np.ndarray) -> bool:
    """True when the image is grey: one channel, or R = G = B everywhere (within 1/255)."""
    if rgb.ndim == 2 or rgb.shape[2] < 3:
        return True
    for rows in row_blocks(rgb.shape[0], rgb.shape[1] * 3 * 8):
        c = rgb[rows, :, :3]
        if not np.all(np.abs(c - c[..., :1]) <= 1.0 / 255.0 + 1e-6):
            return False
    return True
