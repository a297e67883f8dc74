"""The height field as the GPU samples it: bilinear between texel centres, wrapped."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def bilinear(image: np.ndarray, u: np.ndarray, v: np.ndarray, *, wrap: bool = True) -> np.ndarray:
    """Sample ``image`` (H, W) or (H, W, C) at texture coordinates (u, v) like GL_LINEAR.

    Texel (row i, column j) has its centre at ``((j + 0.5) / W, (i + 0.5) / H)``; row 0 is
    t = 0. ``wrap`` repeats the image (GL_REPEAT), otherwise the edge texels are clamped
    (GL_CLAMP_TO_EDGE). Returns float64 of shape ``u.shape`` (+ (C,)).
    """
    image = np.asarray(image, dtype=np.float64)
    h, w = image.shape[:2]
    x = np.asarray(u, dtype=np.float64) * w - 0.5
    y = np.asarray(v, dtype=np.float64) * h - 0.5
    x0 = np.floor(x)
    y0 = np.floor(y)
    fx = x - x0
    fy = y - y0
    x0 = x0.astype(np.intp)
    y0 = y0.astype(np.intp)
    if wrap:
        xa, xb, ya, yb = x0 % w, (x0 + 1) % w, y0 % h, (y0 + 1) % h
    else:
        xa, xb = np.clip(x0, 0, w - 1), np.clip(x0 + 1, 0, w - 1)
        ya, yb = np.clip(y0, 0, h - 1), np.clip(y0 + 1, 0, h - 1)
    if image.ndim == 3:
        fx = fx[..., None]
        fy = fy[..., None]
    top = image[ya, xa] * (1.0 - fx) + image[ya, xb] * fx
    bottom = image[yb, xa] * (1.0 - fx) + image[yb, xb] * fx
    return top * (1.0 - fy) + bottom * fy


@dataclass(frozen=True)
class HeightField:
    """Heights h in [0, 1] (H, W), row 0 = t = 0, and the elevation ``e = scale h + bias``
    in texture units (1 = the texture's width on the surface)."""

    heights: np.ndarray
    scale: float
    bias: float

    def __post_init__(self):
        heights = np.asarray(self.heights)
        if heights.ndim != 2 or heights.size == 0:
            raise ValueError(f"a height field is a non-empty 2-D array, got shape {heights.shape}")
        if not (np.isfinite(self.scale) and np.isfinite(self.bias)) or self.scale < 0:
            raise ValueError(f"height scale must be finite and >= 0 and bias finite, got {self.scale}, {self.bias}")

    @property
    def top(self) -> float:
        """The highest elevation any point can have (the top of the relief volume)."""
        return self.scale + self.bias

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in texels."""
        h, w = np.asarray(self.heights).shape
        return w, h

    def elevation(self, u, v) -> np.ndarray:
        return self.scale * bilinear(self.heights, u, v) + self.bias
