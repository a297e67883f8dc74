"""Image and hit-point error measures for the accuracy report."""

from __future__ import annotations

import numpy as np


def psnr_from_mse(mse: float) -> float:
    """Peak signal-to-noise ratio of 8-bit samples from their mean squared error:

    .. math:: \\mathrm{PSNR} = 10 \\log_{10} \\frac{255^2}{\\mathrm{MSE}}

    in dB; ``inf`` for 0 (identical samples). The one PSNR of bumpkit: the accuracy
    report, the atlas and homework mode's frame comparison use it."""
    return float("inf") if mse == 0.0 else float(10.0 * np.log10(255.0**2 / mse))


def psnr(image: np.ndarray, reference: np.ndarray, mask: np.ndarray | None = None) -> float:
    """:func:`psnr_from_mse` of the RGB channels of two 8-bit pictures over ``mask``
    (the mask selects (H, W) pixels; all when None)."""
    a = np.asarray(image, dtype=np.float64)[..., :3]
    b = np.asarray(reference, dtype=np.float64)[..., :3]
    if a.shape != b.shape:
        raise ValueError(f"pictures of different sizes: {a.shape} and {b.shape}")
    if mask is None:
        mask = np.ones(a.shape[:2], dtype=bool)
    if not mask.any():
        raise ValueError("no pixels to compare")
    return psnr_from_mse(float(np.mean((a[mask] - b[mask]) ** 2)))


def uv_error_texels(uv: np.ndarray, reference_uv: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Distance between two texture coordinates in texels of a ``size = (W, H)`` map,
    the shorter way round (coordinates wrap: 0.999 and 0.001 are 0.002 apart)."""
    d = np.asarray(uv, dtype=np.float64) - np.asarray(reference_uv, dtype=np.float64)
    d -= np.round(d)
    return np.hypot(d[..., 0] * size[0], d[..., 1] * size[1])
