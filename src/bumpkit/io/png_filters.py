"""PNG row filters (PNG specification, section 9) and the choice of one per row.

Each scanline is stored as a filter type byte and the bytes ``x - predictor`` modulo 256,
the predictor taken from ``a`` (the byte ``bpp`` to the left), ``b`` (the byte above) and
``c`` (above and to the left), each 0 outside the image:

====  =======  ==========================================================================
type  name     predictor
====  =======  ==========================================================================
0     None     0
1     Sub      a
2     Up       b
3     Average  floor((a + b) / 2)
4     Paeth    whichever of a, b, c is nearest to p = a + b - c (ties: a, then b)
====  =======  ==========================================================================

Per row the filter with the smallest sum of ``|byte|`` (bytes read as signed) is kept:
libpng's heuristic. :data:`FAST_FILTERS` are libpng's ``PNG_FAST_FILTERS`` (None, Sub,
Up): numpy computes them in a few whole-array operations, while Paeth's three-way choice
costs about eight times as much; on bumpkit's normal maps the three alone also give the
smaller files (docs/reference/baking.md, "PNG encoding").
"""

from __future__ import annotations

import numpy as np

FAST_FILTERS: tuple[int, ...] = (0, 1, 2)
"""None, Sub, Up."""

ALL_FILTERS: tuple[int, ...] = (0, 1, 2, 3, 4)
"""The five filter types."""


def filter_rows(rows: np.ndarray, previous: np.ndarray, bpp: int, filters: tuple[int, ...]) -> np.ndarray:
    """Filtered scanlines: ``(n, row_bytes + 1)`` uint8, the filter type byte first.

    Parameters
    ----------
    rows
        ``(n, row_bytes)`` uint8: raw scanlines (16-bit samples big-endian).
    previous
        ``(row_bytes,)`` uint8: the scanline above ``rows[0]`` (zeros for the first row).
    bpp
        Bytes per complete pixel (at least 1): the distance of ``a`` to the left.
    filters
        The filter types to choose from, per row, by libpng's heuristic (module doc).
    """
    count, row_bytes = rows.shape
    above = np.empty_like(rows)
    above[0] = previous
    above[1:] = rows[:-1]
    candidates = np.empty((len(filters), count, row_bytes + 1), dtype=np.uint8)
    for slot, kind in enumerate(filters):
        out = candidates[slot, :, 1:]
        candidates[slot, :, 0] = kind
        # uint8 arithmetic wraps modulo 256, which is how the filters are defined
        if kind == 0:
            out[...] = rows
        elif kind == 1:
            out[:, :bpp] = rows[:, :bpp]
            np.subtract(rows[:, bpp:], rows[:, :-bpp], out=out[:, bpp:])
        elif kind == 2:
            np.subtract(rows, above, out=out)
        elif kind == 3:
            np.subtract(rows, _average(rows, above, bpp), out=out)
        elif kind == 4:
            np.subtract(rows, _paeth(rows, above, bpp), out=out)
        else:
            raise ValueError(f"unknown PNG filter type {kind!r}")
    if len(filters) == 1:
        return candidates[0]
    # |byte| read as signed: int8 abs maps -128 to -128, which is 128 read as uint8 again
    cost = np.abs(candidates[:, :, 1:].view(np.int8)).view(np.uint8).sum(axis=2, dtype=np.uint32)
    return candidates[cost.argmin(axis=0), np.arange(count)]


def _left(values: np.ndarray, bpp: int) -> np.ndarray:
    shifted = np.zeros_like(values)
    shifted[:, bpp:] = values[:, :-bpp]
    return shifted


def _average(rows: np.ndarray, above: np.ndarray, bpp: int) -> np.ndarray:
    left = _left(rows, bpp)
    return (left >> 1) + (above >> 1) + (left & above & 1)  # floor((a + b) / 2) without overflow


def _paeth(rows: np.ndarray, above: np.ndarray, bpp: int) -> np.ndarray:
    a = _left(rows, bpp)
    c = _left(above, bpp)
    ai, bi, ci = a.astype(np.int16), above.astype(np.int16), c.astype(np.int16)
    # |p - a| = |b - c|, |p - b| = |a - c|, |p - c| = |a + b - 2c| for p = a + b - c
    pa, pb, pc = np.abs(bi - ci), np.abs(ai - ci), np.abs(ai + bi - 2 * ci)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, above, c))
