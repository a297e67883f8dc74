"""Read back the ``output = hit-uv`` debug picture (``shaders/chunks/debug_hit_uv.frag.glsl``)."""

from __future__ import annotations

import numpy as np


def decode_hit_uv(image: np.ndarray) -> np.ndarray:
    """(H, W, 4) uint8 -> (H, W, 2) float64 ``fract(uv)``, 16 bits per component:
    ``s = (256 r + g + 0.5) / 65536``, ``t = (256 b + a + 0.5) / 65536`` (the centre of the
    16-bit bin the shader wrote)."""
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 4 or image.dtype != np.uint8:
        raise ValueError(f"a hit-uv picture is (H, W, 4) uint8, got {image.shape} {image.dtype}")
    px = image.astype(np.float64)
    s = (256.0 * px[..., 0] + px[..., 1] + 0.5) / 65536.0
    t = (256.0 * px[..., 2] + px[..., 3] + 0.5) / 65536.0
    return np.stack([s, t], axis=-1)
