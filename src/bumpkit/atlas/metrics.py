r"""How far a technique's picture is from the ground truth: PSNR, SSIM, RMSE, an error map.

All take two (H, W, 3|4) uint8 pictures and compare their RGB; a mask selects the
pixels that count (:func:`comparison_mask`).

SSIM is the standard form of Wang, Bovik, Sheikh and Simoncelli (2004) on the luma
``Y = 0.2126 R + 0.7152 G + 0.0722 B`` (Rec. 709, 0..255): with Gaussian-weighted local
means, variances and covariance over an 11 x 11 window, sigma = 1.5,

.. math::

    \mathrm{SSIM}(x, y) = \frac{(2 \mu_x \mu_y + C_1)(2 \sigma_{xy} + C_2)}
                               {(\mu_x^2 + \mu_y^2 + C_1)(\sigma_x^2 + \sigma_y^2 + C_2)},
    \quad C_1 = (0.01 L)^2,\ C_2 = (0.03 L)^2,\ L = 255,

evaluated at every pixel (the window is mirrored at the picture's borders) and averaged
over the mask.
"""

from __future__ import annotations

import numpy as np

from bumpkit.analysis.metrics import psnr_from_mse
from bumpkit.maps.color_space import REC709_LUMA
from bumpkit.maps.filters import gaussian_kernel

SSIM_WINDOW = 11
SSIM_SIGMA = 1.5
SSIM_K = (0.01, 0.03)
LUMA = np.array(REC709_LUMA)


def _rgb(image: np.ndarray) -> np.ndarray:
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] not in (3, 4) or image.dtype != np.uint8:
        raise ValueError(f"pictures are (H, W, 3|4) uint8, got {image.shape} {image.dtype}")
    return image[..., :3].astype(np.float64)


def _pair(image, truth) -> tuple[np.ndarray, np.ndarray]:
    a, b = _rgb(image), _rgb(truth)
    if a.shape != b.shape:
        raise ValueError(f"pictures of different sizes: {a.shape[:2]} and {b.shape[:2]}")
    return a, b


def _mask(mask, shape) -> np.ndarray:
    mask = np.ones(shape, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    if mask.shape != shape:
        raise ValueError(f"mask of shape {mask.shape} for pictures of {shape}")
    if not mask.any():
        raise ValueError("no pixels to compare")
    return mask


def squared_error(image, truth, mask=None) -> tuple[float, int]:
    """(sum of squared RGB differences over the mask, pixels in the mask)."""
    a, b = _pair(image, truth)
    m = _mask(mask, a.shape[:2])
    return float(np.sum((a[m] - b[m]) ** 2)), int(m.sum())


def rmse(image, truth, mask=None) -> float:
    """Root mean square RGB difference over the mask, in 8-bit levels."""
    total, pixels = squared_error(image, truth, mask)
    return float(np.sqrt(total / (3 * pixels)))


def gaussian_window() -> np.ndarray:
    """The normalised 1-D Gaussian whose outer product is the SSIM window (11 taps, sigma 1.5)."""
    return gaussian_kernel(SSIM_SIGMA, SSIM_WINDOW // 2)


def _blur(plane: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Separable weighted average with the borders mirrored (symmetric padding)."""
    r = len(g) // 2
    p = np.pad(plane, r, mode="symmetric")
    rows = sum(g[k] * p[:, k:k + plane.shape[1]] for k in range(len(g)))
    return sum(g[k] * rows[k:k + plane.shape[0], :] for k in range(len(g)))


def ssim_map(image, truth) -> np.ndarray:
    """Per-pixel SSIM of the two pictures' luma (module docstring), (H, W) float64."""
    a, b = _pair(image, truth)
    x, y = a @ LUMA, b @ LUMA
    if min(x.shape) < SSIM_WINDOW // 2 + 1:
        raise ValueError(f"pictures of {x.shape[1]}x{x.shape[0]} are smaller than the SSIM window's half")
    g = gaussian_window()
    c1, c2 = (SSIM_K[0] * 255.0) ** 2, (SSIM_K[1] * 255.0) ** 2
    mx, my = _blur(x, g), _blur(y, g)
    vx = _blur(x * x, g) - mx * mx
    vy = _blur(y * y, g) - my * my
    cxy = _blur(x * y, g) - mx * my
    return ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2))


def ssim(image, truth, mask=None) -> float:
    """Mean SSIM over the mask (1 for identical pictures)."""
    values = ssim_map(image, truth)
    return float(values[_mask(mask, values.shape)].mean())


def covered(image) -> np.ndarray:
    """Pixels a draw wrote: the clear colour's alpha is 0, a surface's is not."""
    return np.asarray(image)[..., 3] > 0


def erode(mask: np.ndarray, pixels: int = 1) -> np.ndarray:
    """The mask without the pixels within ``pixels`` (4-neighbour steps) of its outside."""
    out = np.asarray(mask, dtype=bool).copy()
    for _ in range(pixels):
        inner = out.copy()
        inner[1:, :] &= out[:-1, :]
        inner[:-1, :] &= out[1:, :]
        inner[:, 1:] &= out[:, :-1]
        inner[:, :-1] &= out[:, 1:]
        out = inner
    return out


def comparison_mask(image, truth, mesh: str) -> np.ndarray:
    """The pixels a comparison counts.

    Sphere: where either picture shows the surface, so a silhouette that bump mapping
    keeps round and displacement makes rough counts against the technique. Plane: where
    both do, less a pixel at their edges: the plane's edge is where the height field is
    cut off, and the displaced mesh's edge recedes with the carved relief, which is not
    a property of the technique.
    """
    a, b = covered(image), covered(truth)
    if mesh == "sphere":
        return a | b
    return erode(a, 1) & erode(b, 1)


def compare(image, truth, mask) -> dict:
    """JSON-ready figures of one comparison: ``psnr_db`` (None when the pictures are
    identical, i.e. infinite), ``ssim``, ``rmse``, ``pixels``, ``squared_error``."""
    total, pixels = squared_error(image, truth, mask)
    mse = total / (3 * pixels)
    p = psnr_from_mse(mse)
    return {"psnr_db": None if p == float("inf") else p, "ssim": ssim(image, truth, mask), "rmse": float(np.sqrt(mse)),
            "pixels": pixels, "squared_error": total}


def error_levels(image, truth) -> np.ndarray:
    """Per-pixel error: the largest RGB channel difference, 0..255 (H, W) int."""
    a, b = _pair(image, truth)
    return np.abs(a - b).max(axis=-1).astype(np.int64)


__all__ = ["LUMA", "SSIM_SIGMA", "SSIM_WINDOW", "compare", "comparison_mask", "covered", "erode", "error_levels",
           "gaussian_window", "psnr_from_mse", "rmse", "squared_error", "ssim", "ssim_map"]
