"""Telling height maps and normal maps apart, for the obvious mistakes.

A tangent-space normal map stored as 0.5 n + 0.5 is bluish: mostly upward normals give
blue near 1 and red and green near 0.5, and its texels decode to unit vectors. A height
map is grey (R = G = B) or single-channel. These tests are deliberately conservative:
they catch a file given to the wrong option, not every odd map.
"""

from __future__ import annotations

import numpy as np


def looks_like_normal_map(rgb: np.ndarray) -> bool:
    """True when an (H, W, 3+) image in [0, 1] decodes to nearly unit, mostly +z vectors."""
    if rgb.ndim != 3 or rgb.shape[2] < 3:
        return False
    n = rgb[..., :3].astype(np.float64) * 2.0 - 1.0
    length = np.linalg.norm(n, axis=2)
    unit_share = np.mean(np.abs(length - 1.0) < 0.1)
    return bool(unit_share > 0.9 and np.median(n[..., 2]) > 0.5)


def looks_like_height_map(rgb: np.ndarray) -> bool:
    """True when the image is grey: one channel, or R = G = B everywhere (within 1/255)."""
    if rgb.ndim == 2 or rgb.shape[2] < 3:
        return True
    c = rgb[..., :3]
    return bool(np.all(np.abs(c - c[..., :1]) <= 1.0 / 255.0 + 1e-6))
