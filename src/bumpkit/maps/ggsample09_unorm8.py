r"""ggsample09's normal map as the 8-bit texels an ``RGBA8`` texture stores, by table.

``ggsample09_normal_map_unorm8(h)`` equals ``encode_unorm8(ggsample09_normal_map(h))``
texel for texel; it is what homework mode and the ggsample09 techniques upload. Where the
heights are whole 8-bit levels (a ``uint8`` map, or floats :math:`k / 255` as an 8-bit file
reads: TGA, 8-bit PNG), the central differences are integers in -255..255, so every texel
is one of :math:`511^2` encoded normals:

.. math::

    \mathrm{texel}(x, y) = T\big[h_{y-1,x} - h_{y+1,x} + 255,\ h_{y,x-1} - h_{y,x+1} + 255\big]
    \ \text{with alpha}\ h_{y,x},

where :math:`T` encodes the normals of the float table the numba kernel of
:mod:`bumpkit.maps.ggsample09` copies (the same ``_normalize_reference``) with the same
:func:`~bumpkit.maps.encoding.encode_unorm8`; both steps are per element, so the table's
texels are the map's. The table holds only the differences the map has (a smooth map has
few). One gather of 4-byte texels replaces the float map (16 bytes a texel) and its
encoding: 3-6 times less work than the float path, and no numba start-up. Other heights
(16-bit, arbitrary floats) take the float path.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.encoding import encode_unorm8
from bumpkit.maps.ggsample09 import (
    _KIND_FLOAT, _KIND_U8, _normalize_reference, _units_reference, _validate, ggsample09_normal_map,
)
from bumpkit.validation import DEFAULT_NZ

__all__ = ["ggsample09_normal_map_unorm8"]

def ggsample09_normal_map_unorm8(height: np.ndarray, *, nz: float = DEFAULT_NZ) -> np.ndarray:
    """``encode_unorm8(ggsample09_normal_map(height, nz=nz))``: (H, W, 4) uint8, by table
    where the heights are whole 8-bit levels (the module notes). Same inputs and errors as
    :func:`~bumpkit.maps.ggsample09.ggsample09_normal_map`."""
    checked, kind, nz32 = _validate(height, nz)
    levels = _whole_levels(checked, kind)
    if levels is None:
        return encode_unorm8(ggsample09_normal_map(height, nz=nz))
    u = levels.astype(np.int16)
    # np.roll(a, 1)[x] == a[x - 1]: the left (or upper) neighbour, wrapped, as the float map
    dx = np.roll(u, 1, axis=1)
    dx -= np.roll(u, -1, axis=1)
    dy = np.roll(u, 1, axis=0)
    dy -= np.roll(u, -1, axis=0)
    (x0, x1), (y0, y1) = (int(dx.min()), int(dx.max())), (int(dy.min()), int(dy.max()))
    width = x1 - x0 + 1
    index = dy.astype(np.int32)
    index -= y0
    index *= width
    index += dx
    index -= x0
    texels = np.take(_encoded_table(np.arange(x0, x1 + 1), np.arange(y0, y1 + 1), nz32), index)
    texels |= levels.astype("<u4") << 24  # alpha: round((k / 255) * 255) is k
    return texels.view(np.uint8).reshape(*levels.shape, 4)


def _whole_levels(height: np.ndarray, kind: str) -> np.ndarray | None:
    """The heights as uint8 levels where every one is a whole 8-bit level in 0..255, else None."""
    if kind == _KIND_U8:
        return height
    if kind != _KIND_FLOAT:
        return None
    if height.dtype == np.float64:
        units = _units_reference(height, kind)
    else:
        # float16/32 in [0, 1]: the float32 product is _units_reference's (its float64
        # product of two float32 values is exact, and rounds to this)
        units = np.multiply(height, np.float32(255.0), dtype=np.float32)
    if not (units.min() >= 0.0 and units.max() <= 255.0):
        return None  # the float path clamps these first
    levels = units.astype(np.uint8)
    return levels if np.array_equal(levels, units) else None


def _encoded_table(dx: np.ndarray, dy: np.ndarray, nz32: np.float32) -> np.ndarray:
    """Little-endian uint32 texels, bytes R, G, B and an alpha of 0: the encoded normal for
    the differences ``(dx[i], dy[j])`` at ``j * len(dx) + i``. Only the differences the map
    has (a smooth map's few, at most 511 x 511); each entry is the float table's
    (:func:`~bumpkit.maps.ggsample09._u8_tables` computes them by the same
    :func:`~bumpkit.maps.ggsample09._normalize_reference`, element by element)."""
    rgba = np.zeros((dy.size, dx.size, 4), np.float32)
    rgba[..., 0], rgba[..., 1], rgba[..., 2] = _normalize_reference(
        dx.astype(np.float32)[np.newaxis, :], dy.astype(np.float32)[:, np.newaxis], nz32)
    return np.ascontiguousarray(encode_unorm8(rgba)).view("<u4").reshape(-1)
