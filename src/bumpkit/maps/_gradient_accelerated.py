r"""Numba kernels behind :func:`bumpkit.maps.normal_from_height` and
:func:`bumpkit.maps.blinn_offsets` (the fast path).

Importing this module imports numba; :mod:`bumpkit.maps.gradients` imports it lazily and
falls back to numpy when that fails. The kernels validate nothing: the caller passes a
C-contiguous, native-order 2-D height (uint8, uint16 or float32), float32 scalars and a
preallocated float32 output.

Each row of the output is made in two steps: the two gradient sums of the row into
row-sized buffers (contiguous loops LLVM vectorises), then the per-texel finish that
writes the interleaved output channels; nothing image-sized is allocated. Rows are split into ``bands`` (see :func:`band_count`), one per task;
a band keeps the horizontal filter results of the last ``2 R + 1`` source rows in a ring
so that each source row is filtered once per band.

The float32 operations and their order are those of the numpy reference in
:mod:`bumpkit.maps.gradients`; compiled without ``fastmath`` (no FMA
contraction, no reassociation) the results are bit-identical to the numpy reference.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import prange

from bumpkit.numba_cache import njit_cached

__all__ = ["band_count", "central_normals", "separable_normals"]

_BANDS_PER_THREAD = 4


@njit_cached(inline="always")
def _source_index(i, n, wrap):
    if wrap:
        return i % n  # Python semantics: non-negative for negative i
    if i < 0:
        return 0
    if i >= n:
        return n - 1
    return i


def band_count(rows: int) -> int:
    """How many bands to split ``rows`` into: a few per thread, so threads finish together."""
    return max(1, min(rows, numba.get_num_threads() * _BANDS_PER_THREAD))


@njit_cached(inline="always")
def _finish_row(gxr, gyr, zr, kx, ky, sign, flip, z, alpha_row, alpha_offset, alpha_sign, alpha_divisor, dst):
    """One row of output from its gradient sums (the formulas of :mod:`bumpkit.maps.gradients`).

    The arithmetic runs over the contiguous row buffers (``gxr``, ``gyr`` are
    overwritten, ``zr`` is scratch), where it vectorises; only the last loop writes
    the interleaved channels.
    """
    cols = gxr.shape[0]
    channels = dst.shape[1]
    if channels == 2:
        for x in range(cols):
            dst[x, 0] = kx * gxr[x]
            dst[x, 1] = ky * gyr[x]
        return
    zero = np.float32(0.0)
    z2 = z * z
    for x in range(cols):
        nx = sign * gxr[x] + zero  # + 0 makes a zero difference +0 (not foldable without fastmath)
        ny = flip * (sign * gyr[x] + zero)
        length = np.sqrt(nx * nx + ny * ny + z2)
        gxr[x] = nx / length
        gyr[x] = ny / length
        zr[x] = z / length
    if channels == 3:
        for x in range(cols):
            dst[x, 0] = gxr[x]
            dst[x, 1] = gyr[x]
            dst[x, 2] = zr[x]
        return
    for x in range(cols):
        dst[x, 0] = gxr[x]
        dst[x, 1] = gyr[x]
        dst[x, 2] = zr[x]
        dst[x, 3] = (alpha_offset + alpha_sign * np.float32(alpha_row[x])) / alpha_divisor


@njit_cached(parallel=True, nogil=True)
def central_normals(height, wrap, bands, kx, ky, sign, flip, z, alpha, alpha_offset, alpha_sign, alpha_divisor, out):
    r"""Normals (or offsets) from central differences in sample units.

    ``gx = h[r, x+1] - h[r, x-1]``, ``gy = h[r+1, x] - h[r-1, x]`` (float32, exact for
    integer samples). ``out`` with 2 channels gets ``(kx gx, ky gy)``; with 3 or 4 the
    unit normal ``(x, y, z) / l`` with ``x = sign gx + 0``, ``y = flip (sign gy + 0)``,
    ``l = sqrt((x x + y y) + z z)``; a 4th channel gets
    ``(alpha_offset + alpha_sign * alpha[r, x]) / alpha_divisor``.
    """
    rows, cols = height.shape
    for band in prange(bands):
        gxr = np.empty(cols, dtype=np.float32)
        gyr = np.empty(cols, dtype=np.float32)
        zr = np.empty(cols, dtype=np.float32)
        for r in range(band * rows // bands, (band + 1) * rows // bands):
            up = height[_source_index(r - 1, rows, wrap)]
            row = height[r]
            down = height[_source_index(r + 1, rows, wrap)]
            for x in range(cols):
                gyr[x] = np.float32(down[x]) - np.float32(up[x])
            # Interior columns without index arithmetic, so the loop vectorises.
            for x in range(1, cols - 1):
                gxr[x] = np.float32(row[x + 1]) - np.float32(row[x - 1])
            for x in (0, cols - 1):
                right = row[_source_index(x + 1, cols, wrap)]
                left = row[_source_index(x - 1, cols, wrap)]
                gxr[x] = np.float32(right) - np.float32(left)
            _finish_row(gxr, gyr, zr, kx, ky, sign, flip, z, alpha[r], alpha_offset, alpha_sign, alpha_divisor, out[r])


@njit_cached(inline="always")
def _filter_row(source, pad, radius, wrap, d1, d2, s0, s1, s2, dx, sx):
    """Horizontal derivative ``dx`` and smoothing ``sx`` of one source row."""
    cols = source.shape[0]
    for x in range(cols):
        pad[radius + x] = source[x]
    for k in range(1, radius + 1):
        pad[radius - k] = source[_source_index(-k, cols, wrap)]
        pad[radius + cols - 1 + k] = source[_source_index(cols - 1 + k, cols, wrap)]
    if radius == 1:
        for x in range(cols):
            c = x + 1
            dx[x] = d1 * (pad[c + 1] - pad[c - 1])
            sx[x] = s0 * pad[c] + s1 * (pad[c + 1] + pad[c - 1])
    else:
        for x in range(cols):
            c = x + 2
            dx[x] = d1 * (pad[c + 1] - pad[c - 1]) + d2 * (pad[c + 2] - pad[c - 2])
            sx[x] = s0 * pad[c] + s1 * (pad[c + 1] + pad[c - 1]) + s2 * (pad[c + 2] + pad[c - 2])


@njit_cached(parallel=True, nogil=True)
def separable_normals(
    height, wrap, bands, radius, d1, d2, s0, s1, s2, kx, ky, sign, flip, z, alpha, alpha_offset, alpha_sign, alpha_divisor, out
):
    r"""Normals (or offsets) from a separable kernel (see :mod:`bumpkit.maps.kernels`).

    With ``Dx`` and ``S`` the horizontal derivative and smoothing of each source row,
    ``gx = s0 Dx[r] + s1 (Dx[r+1] + Dx[r-1]) + s2 (Dx[r+2] + Dx[r-2])`` and
    ``gy = d1 (S[r+1] - S[r-1]) + d2 (S[r+2] - S[r-2])``; the output as for
    :func:`central_normals`.
    """
    rows, cols = height.shape
    taps = 2 * radius + 1
    for band in prange(bands):
        first = band * rows // bands
        stop = (band + 1) * rows // bands
        pad = np.empty(cols + 2 * radius, dtype=np.float32)
        dx_ring = np.empty((taps, cols), dtype=np.float32)
        sx_ring = np.empty((taps, cols), dtype=np.float32)
        gxr = np.empty(cols, dtype=np.float32)
        gyr = np.empty(cols, dtype=np.float32)
        zr = np.empty(cols, dtype=np.float32)
        for i in range(first - radius, first + radius):
            slot = i % taps
            source = height[_source_index(i, rows, wrap)]
            _filter_row(source, pad, radius, wrap, d1, d2, s0, s1, s2, dx_ring[slot], sx_ring[slot])
        for r in range(first, stop):
            i = r + radius
            slot = i % taps
            source = height[_source_index(i, rows, wrap)]
            _filter_row(source, pad, radius, wrap, d1, d2, s0, s1, s2, dx_ring[slot], sx_ring[slot])
            d0 = dx_ring[r % taps]
            dp1 = dx_ring[(r + 1) % taps]
            dm1 = dx_ring[(r - 1) % taps]
            sp1 = sx_ring[(r + 1) % taps]
            sm1 = sx_ring[(r - 1) % taps]
            if radius == 1:
                for x in range(cols):
                    gxr[x] = s0 * d0[x] + s1 * (dp1[x] + dm1[x])
                    gyr[x] = d1 * (sp1[x] - sm1[x])
            else:
                dp2 = dx_ring[(r + 2) % taps]
                dm2 = dx_ring[(r - 2) % taps]
                sp2 = sx_ring[(r + 2) % taps]
                sm2 = sx_ring[(r - 2) % taps]
                for x in range(cols):
                    gxr[x] = s0 * d0[x] + s1 * (dp1[x] + dm1[x]) + s2 * (dp2[x] + dm2[x])
                    gyr[x] = d1 * (sp1[x] - sm1[x]) + d2 * (sp2[x] - sm2[x])
            _finish_row(gxr, gyr, zr, kx, ky, sign, flip, z, alpha[r], alpha_offset, alpha_sign, alpha_divisor, out[r])
