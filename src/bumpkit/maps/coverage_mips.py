r"""Mip chains for alpha-tested textures that keep their coverage at every level.

A plain box-filtered mip chain averages alpha, so thin alpha-tested features (leaves,
fences) fall below the threshold and vanish with distance. Following Castaño's
"alpha coverage preservation": at each level :math:`k`, scale alpha by the factor
:math:`c_k` that makes the share of texels passing the test equal level 0's,

.. math::

    \frac{1}{N_k} \#\{\, c_k\,\alpha_k \ge \tau \,\} = \frac{1}{N_0} \#\{\, \alpha_0 \ge \tau \,\},

found by bisection (the share grows with :math:`c_k`). Colours are box-filtered as usual.
"""

from __future__ import annotations

import numpy as np


def box_downsample(image: np.ndarray) -> np.ndarray:
    """Halve each side (odd sides keep their last row / column), averaging 2x2 blocks."""
    h, w = image.shape[:2]
    if h > 1 and h % 2:
        image = np.concatenate([image, image[-1:]], axis=0)
    if w > 1 and w % 2:
        image = np.concatenate([image, image[:, -1:]], axis=1)
    if image.shape[0] > 1:
        image = 0.5 * (image[0::2] + image[1::2])
    if image.shape[1] > 1:
        image = 0.5 * (image[:, 0::2] + image[:, 1::2])
    return image


def coverage(alpha: np.ndarray, threshold: float) -> float:
    return float(np.mean(alpha >= threshold))


def coverage_scale(alpha: np.ndarray, threshold: float, target: float, *, iterations: int = 24) -> float:
    """The factor c with coverage(min(c alpha, 1)) closest to ``target`` (bisection on [0, 64])."""
    lo, hi = 0.0, 64.0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if coverage(np.minimum(alpha * mid, 1.0), threshold) < target:
            lo = mid
        else:
            hi = mid
    return hi


def coverage_preserving_mips(rgba: np.ndarray, *, threshold: float = 0.5) -> list[np.ndarray]:
    """Levels 0..n of an (H, W, 4) float image, level 0 unchanged, alpha rescaled per
    level so that the alpha test at ``threshold`` passes the same share of texels."""
    rgba = np.asarray(rgba, dtype=np.float32)
    if rgba.ndim != 3 or rgba.shape[2] != 4:
        raise ValueError(f"coverage-preserving mips need an (H, W, 4) image, got {rgba.shape}")
    target = coverage(rgba[..., 3], threshold)
    levels = [rgba]
    current = rgba.astype(np.float64)
    while max(current.shape[:2]) > 1:
        current = box_downsample(current)
        level = current.astype(np.float32)
        scale = coverage_scale(level[..., 3], threshold, target)
        level[..., 3] = np.minimum(level[..., 3] * scale, 1.0)
        levels.append(level)
    return levels
