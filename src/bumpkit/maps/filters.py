r"""Image filters the bakers share: the Gaussian pre-blur of height maps.

The lecture (``docs/lecture/05-bump-mapping.md#51-height-field``) recommends blurring a height map a little before
taking differences: it removes the staircase of 8-bit steps and single-texel noise that
would otherwise become a pattern of sharp, aliasing normals.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.maps.conventions import check_border

__all__ = ["MAX_BLUR_SIGMA", "check_blur_sigma", "gaussian_blur", "gaussian_kernel", "gaussian_weights"]

#: Largest accepted sigma, in texels.
MAX_BLUR_SIGMA = 256.0

# The kernel is cut at 3 sigma: the weights beyond hold under 0.3 % of the total.
_TRUNCATE = 3.0


def check_blur_sigma(sigma: float) -> float:
    """``sigma`` as a float, or ValueError when it is not a number in [0, 256]."""
    try:
        value = float(sigma)
    except (TypeError, ValueError):
        raise ValueError(f"blur sigma must be a number, got {sigma!r}") from None
    if not (0.0 <= value <= MAX_BLUR_SIGMA):
        raise ValueError(f"blur sigma must lie in [0, {MAX_BLUR_SIGMA:g}] texels, got {sigma!r}")
    return value


def gaussian_kernel(sigma: float, radius: int) -> np.ndarray:
    r"""Normalised 1-D Gaussian taps :math:`w_k \propto e^{-k^2 / 2\sigma^2}`,
    :math:`|k| \le` ``radius``, float64 summing to 1: the one Gaussian of bumpkit (the
    height pre-blur's :func:`gaussian_weights`, the atlas's SSIM window)."""
    k = np.arange(-radius, radius + 1, dtype=np.float64)
    w = np.exp(-(k * k) / (2.0 * sigma * sigma))
    return w / w.sum()


def gaussian_weights(sigma: float) -> np.ndarray:
    r""":func:`gaussian_kernel` cut at :math:`|k| \le \lceil 3\sigma \rceil`, as float32
    summing to 1 (float64 sum)."""
    return gaussian_kernel(sigma, max(1, math.ceil(_TRUNCATE * sigma))).astype(np.float32)


def gaussian_blur(image: np.ndarray, *, sigma: float, border: str = "wrap") -> np.ndarray:
    r"""Separable Gaussian blur of a 2-D map, float32 out.

    Parameters
    ----------
    image : (H, W) ndarray
        Any real dtype; the values are blurred as they are (convert integer samples to
        [0, 1] first if that is what you mean, as :func:`normal_from_height` does).
    sigma : float, keyword-only
        Standard deviation in texels, in [0, 256]; 0 returns a float32 copy.
    border : {"wrap", "clamp"}, keyword-only
        What lies beyond the edges (see :mod:`bumpkit.maps.conventions`).

    Returns
    -------
    (H, W) ndarray of float32

    Notes
    -----
    With the taps :math:`w_k` of :func:`gaussian_weights`, first along rows, then along
    columns:

    .. math::

        b_{r,x} = \sum_{j} w_j \sum_{i} w_i\, h_{r+j,\,x+i}

    Each tap is accumulated in float32. A constant map stays constant up to float32
    rounding (the taps sum to 1), so a flat height gives a flat normal.
    """
    sigma = check_blur_sigma(sigma)
    mode = "wrap" if check_border(border) == "wrap" else "edge"
    values = np.asarray(image).astype(np.float32)
    if values.ndim != 2:
        raise ValueError(f"expected a 2-D map, got shape {values.shape}")
    if sigma == 0.0:
        return values
    weights = gaussian_weights(sigma)
    for axis in (1, 0):
        values = _convolve_axis(values, weights, axis, mode)
    return values


def _convolve_axis(values: np.ndarray, weights: np.ndarray, axis: int, mode: str) -> np.ndarray:
    radius = weights.size // 2
    pad = [(0, 0), (0, 0)]
    pad[axis] = (radius, radius)
    padded = np.pad(values, pad, mode=mode)
    n = values.shape[axis]
    out = np.zeros_like(values)
    term = np.empty_like(values)
    for offset, weight in enumerate(weights):
        window = padded[offset : offset + n] if axis == 0 else padded[:, offset : offset + n]
        np.multiply(window, weight, out=term)
        out += term
    return out
