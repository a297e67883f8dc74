r"""Numba kernels behind :func:`bumpkit.maps.height_to_normal` (the fast path).

Importing this module imports numba; :mod:`bumpkit.maps.ggsample09` imports it lazily and
falls back to numpy when that fails. The kernels validate nothing: the caller passes
C-contiguous, native-order input and a preallocated ``(H, W, 4)`` float32 output.

Bit-identity with :func:`~bumpkit.maps.ggsample09.height_to_normal_reference`:

* uint8 input only indexes tables the reference code computed, so it cannot differ.
* uint16 and float input repeat the reference's float32 operations in its order. The
  kernels are compiled without ``fastmath``, so LLVM may neither contract
  :math:`a b + c` into a fused multiply-add nor reassociate the sum; ``sqrt`` and ``/``
  are the correctly rounded IEEE operations, as in numpy.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import prange
from numba.extending import overload

from bumpkit.numba_cache import njit_cached

__all__ = ["normals_u8", "normals_units"]


def _units(v):
    """Python model of the grey-value conversion the kernels inline (see the overload)."""
    if isinstance(v, np.uint16):
        return np.float32(v) / np.float32(257.0)
    x = float(v)
    x = 0.0 if x < 0.0 else x
    x = 1.0 if x > 1.0 else x
    return np.float32(x * 255.0)


@overload(_units)
def _units_overload(v):
    # Chosen per element type at compile time, so the loops carry no dtype branch.
    if v == numba.types.uint16:

        def impl_u16(v):
            return np.float32(v) / np.float32(257.0)

        return impl_u16
    if isinstance(v, numba.types.Float):

        def impl_float(v):
            # Comparisons rather than min/max keep -0.0 as the reference's np.where does.
            x = np.float64(v)
            if x < 0.0:
                x = 0.0
            if x > 1.0:
                x = 1.0
            return np.float32(x * 255.0)

        return impl_float
    return None


@njit_cached(parallel=True, nogil=True)
def normals_u8(height, lut, alpha, out):
    """uint8 heights: copy table entries, ``lut[ny + 255, nx + 255]`` and ``alpha[h]``."""
    rows, cols = height.shape
    for r in prange(rows):
        up = height[r - 1 if r > 0 else rows - 1]
        row = height[r]
        down = height[r + 1 if r + 1 < rows else 0]
        dst = out[r]
        for x in range(cols):
            left = row[x - 1 if x > 0 else cols - 1]
            right = row[x + 1 if x + 1 < cols else 0]
            ix = np.int32(left) - np.int32(right) + 255
            iy = np.int32(up[x]) - np.int32(down[x]) + 255
            dst[x, 0] = lut[iy, ix, 0]
            dst[x, 1] = lut[iy, ix, 1]
            dst[x, 2] = lut[iy, ix, 2]
            dst[x, 3] = alpha[row[x]]


@njit_cached(parallel=True, nogil=True)
def normals_units(height, nz, out):
    """uint16 / float32 / float64 heights: the reference's float32 arithmetic per texel.

    ``nz`` must be a numpy float32 so that ``nz * nz`` stays in float32.
    """
    rows, cols = height.shape
    nz2 = nz * nz
    units_max = np.float32(255.0)
    for r in prange(rows):
        up = height[r - 1 if r > 0 else rows - 1]
        row = height[r]
        down = height[r + 1 if r + 1 < rows else 0]
        dst = out[r]
        for x in range(cols):
            left = _units(row[x - 1 if x > 0 else cols - 1])
            right = _units(row[x + 1 if x + 1 < cols else 0])
            nx = left - right
            ny = _units(up[x]) - _units(down[x])
            norm = np.sqrt(nx * nx + ny * ny + nz2)
            dst[x, 0] = nx / norm
            dst[x, 1] = ny / norm
            dst[x, 2] = nz / norm
            dst[x, 3] = _units(row[x]) / units_max
