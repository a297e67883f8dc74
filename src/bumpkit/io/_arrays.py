"""The array shape every image writer accepts."""

from __future__ import annotations

import numpy as np


def image_planes(array: np.ndarray) -> np.ndarray:
    """``array`` as ``(H, W, C)``, C in 1..4, a view where it can be; ``(H, W)`` gains C = 1.

    Raises
    ------
    ValueError
        Another shape, or an image with no pixels.
    """
    data = np.asarray(array)
    if data.ndim == 2:
        data = data[:, :, np.newaxis]
    if data.ndim != 3 or not 1 <= data.shape[2] <= 4:
        raise ValueError(f"expected an array of shape (H, W) or (H, W, 1..4), got {data.shape}")
    if data.shape[0] == 0 or data.shape[1] == 0:
        raise ValueError(f"cannot write an empty image of shape {data.shape}")
    return data
