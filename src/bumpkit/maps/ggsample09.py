r"""Normal map from a height map, exactly as the ggsample09 homework program builds it.

The method (``docs/lecture/05-bump-mapping.md#55-normal-maps`` and
``docs/lecture/10-ggsample09.md#the-normal-map-from-the-height-map``) takes central differences of the grey value with wrap-around on both axes and
normalises ``(nx, ny, nz)`` with a constant ``nz``::

                 row r-1 (above)
                      |
    column x-1 --  (r, x)  -- column x+1       nx = h[r, x-1] - h[r, x+1]
                      |                        ny = h[r-1, x] - h[r+1, x]
                 row r+1 (below)

Two implementations share one definition of the float32 arithmetic (see
:func:`height_to_normal_reference`): a plain numpy reference and a numba fast path
(:mod:`bumpkit.maps._accelerated`) that reproduces it bit for bit.
"""

from __future__ import annotations

import functools
import importlib
from types import ModuleType

import numpy as np

from bumpkit.maps.numba_policy import worth_numba

__all__ = [
    "DEFAULT_NZ",
    "accelerated_available",
    "ggsample09_normal_map",
    "height_to_normal",
    "height_to_normal_reference",
    "warm_up",
]

from bumpkit.validation import DEFAULT_NZ  # noqa: E402 - the ``nz`` the ggsample09 program uses (one definition)

# Outside this range nz*nz leaves float32's comfortable range (overflow to inf, or a
# subnormal square that no longer gives a unit vector); no real map needs more.
_NZ_MIN = 1e-6
_NZ_MAX = 1e6

# A float height may stray this far outside [0, 1] (rounding in the caller's pipeline);
# such values are clamped to [0, 1].
_RANGE_TOL = 1e-6

# 65535 / 255 == 257 exactly, so "scale by 255/65535" is one correctly rounded division.
_U16_DIVISOR = np.float32(257.0)
_UNITS_MAX = np.float32(255.0)

# Kinds of input after validation; the fast path picks its kernel by these.
_KIND_U8 = "u8"
_KIND_U16 = "u16"
_KIND_FLOAT = "float"


def _validate(height: np.ndarray, nz: float) -> tuple[np.ndarray, str, np.float32]:
    """Check the input; return it in native byte order, its kind and nz as float32."""
    height = np.asarray(height)
    if height.ndim != 2:
        raise ValueError(
            f"height map must be a 2-D (H, W) array, got {height.ndim}-D shape {height.shape}"
        )
    rows, cols = height.shape
    if rows < 1 or cols < 1:
        raise ValueError(f"height map is empty (shape {height.shape})")

    if not height.dtype.isnative:
        height = height.astype(height.dtype.newbyteorder("="))
    dt = height.dtype
    if dt == np.uint8:
        kind = _KIND_U8
    elif dt == np.uint16:
        kind = _KIND_U16
    elif dt.kind == "f" and dt.itemsize <= 8:
        kind = _KIND_FLOAT
    else:
        raise ValueError(
            f"height map dtype {dt} is not supported (use uint8, uint16 or float16/32/64)"
        )

    if kind == _KIND_FLOAT:
        # min/max propagate NaN and expose +-inf, so two reductions cover finiteness and
        # range without a full-size boolean temporary.
        lo = float(height.min())
        hi = float(height.max())
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError("height map contains non-finite values (NaN or infinity)")
        if lo < -_RANGE_TOL or hi > 1.0 + _RANGE_TOL:
            raise ValueError(
                f"float height map must lie in [0, 1], got values in [{lo:.6g}, {hi:.6g}]"
            )

    try:
        nz_value = float(nz)
    except (TypeError, ValueError):
        raise ValueError(f"nz must be a number, got {nz!r}") from None
    if not np.isfinite(nz_value) or nz_value <= 0.0:
        raise ValueError(f"nz must be a finite number > 0, got {nz!r}")
    if not _NZ_MIN <= nz_value <= _NZ_MAX:
        raise ValueError(f"nz must lie in [{_NZ_MIN:g}, {_NZ_MAX:g}], got {nz!r}")
    return height, kind, np.float32(nz_value)


def _units_reference(height: np.ndarray, kind: str) -> np.ndarray:
    """Height in 0..255 units as float32, by the rules in height_to_normal_reference."""
    if kind == _KIND_U8:
        return height.astype(np.float32)
    if kind == _KIND_U16:
        return height.astype(np.float32) / _U16_DIVISOR
    # Clamp first (in float64), so values inside the tolerance end on 0 or 255 exactly;
    # np.where keeps the comparison semantics the kernel mirrors (-0.0 stays -0.0).
    h64 = height.astype(np.float64)
    h64 = np.where(h64 < 0.0, 0.0, h64)
    h64 = np.where(h64 > 1.0, 1.0, h64)
    return (h64 * 255.0).astype(np.float32)


def _normalize_reference(
    nx: np.ndarray, ny: np.ndarray, nz: np.float32
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit vector from float32 components; the one place the normalisation is written.

    Both the reference and the uint8 lookup table of the fast path call this, which is
    what makes the table bit-identical to the reference.
    """
    nz2 = nz * nz  # float32 scalar: numpy keeps float32 * float32 in float32
    norm = np.sqrt(nx * nx + ny * ny + nz2)
    return nx / norm, ny / norm, nz / norm


def height_to_normal_reference(height: np.ndarray, *, nz: float = DEFAULT_NZ) -> np.ndarray:
    r"""Tangent-space normal map from a height map, in plain numpy (the reference).

    Parameters
    ----------
    height : (H, W) ndarray of uint8, uint16 or float16/32/64
        Grey values. Row 0 is the top row of the image. Converted to 0..255 units
        :math:`h` (float32) as follows:

        * uint8: taken as is, :math:`h = v`;
        * uint16: :math:`h = v / 257` (= :math:`v \cdot 255 / 65535`), one float32
          division, so :math:`k \cdot 257` gives exactly :math:`k`;
        * float: must lie in [0, 1] (values within 1e-6 outside are clamped), then
          :math:`h = \mathrm{float32}(v \cdot 255)` with the product in float64 and one
          rounding to float32 (for float32 input this equals the float32 product).
          Values :math:`k/255` give exactly :math:`k`.
    nz : float, keyword-only
        The constant z component before normalisation, :math:`10` in ggsample09; larger
        values give flatter normals. Must lie in [1e-6, 1e6].

    Returns
    -------
    (H, W, 4) ndarray of float32
        ``[..., :3]`` the signed unit normal :math:`(x, y, z)`; ``[..., 3]`` the height
        :math:`h / 255` in [0, 1].

    Raises
    ------
    ValueError
        If ``height`` is not 2-D, is empty, has an unsupported dtype, holds non-finite
        values or floats outside [0, 1], or if ``nz`` is not in range. The message is
        one line; callers prepend the file name.

    Notes
    -----
    With :math:`W` columns, :math:`H` rows and indices taken modulo the size
    (wrap-around on both axes, as the texture's ``GL_REPEAT`` wrap expects):

    .. math::

        n_x &= h_{r,\,x-1} - h_{r,\,x+1} \\
        n_y &= h_{r-1,\,x} - h_{r+1,\,x} \\
        \mathbf{n} &= \frac{(n_x,\ n_y,\ n_z)}{\sqrt{n_x^2 + n_y^2 + n_z^2}}

    Sign convention: :math:`x` grows to the right and :math:`y` grows **down** the image
    (towards the last row), so :math:`n_x > 0` where the height decreases to the right and
    :math:`n_y > 0` where the height decreases going down the image (the normal leans
    towards the lower neighbour). This is the ``y="down"`` (DirectX) convention of
    :mod:`bumpkit.maps.conventions`. With the image's top row at :math:`t = 0`
    (ggsample09 uploads rows unflipped), :math:`+y` points towards increasing :math:`t`,
    while a frame whose bitangent points up the image (the sphere's, towards the north
    pole) expects :math:`+y` towards decreasing :math:`t`: the original program shades
    such slopes upside down, and homework mode reproduces that. Every other map bumpkit
    makes is +Y up (:func:`bumpkit.maps.normal_from_height`).

    Float32 arithmetic, in this order, each step rounded to float32 (no fused
    multiply-add): :math:`h` as above; :math:`n_x`, :math:`n_y` as float32 differences;
    :math:`s = (n_x n_x + n_y n_y) + n_z n_z` with :math:`n_z` = float32(``nz``) and
    :math:`n_z n_z` a float32 product; :math:`\ell = \sqrt{s}` (IEEE, correctly
    rounded); the three components :math:`n_x/\ell`, :math:`n_y/\ell`, :math:`n_z/\ell`;
    the height :math:`h / 255`. :func:`height_to_normal` reproduces these bits exactly.

    Examples
    --------
    >>> import numpy as np
    >>> height_to_normal_reference(np.full((2, 3), 51, np.uint8))[0, 0].tolist()
    [0.0, 0.0, 1.0, 0.20000000298023224]
    """
    height, kind, nz32 = _validate(height, nz)
    return _reference(height, kind, nz32)


def _reference(height: np.ndarray, kind: str, nz32: np.float32) -> np.ndarray:
    units = _units_reference(height, kind)
    # np.roll(a, 1)[x] == a[x - 1]: the left (or upper) neighbour, wrapped.
    nx = np.roll(units, 1, axis=1) - np.roll(units, -1, axis=1)
    ny = np.roll(units, 1, axis=0) - np.roll(units, -1, axis=0)
    out = np.empty(units.shape + (4,), dtype=np.float32)
    out[..., 0], out[..., 1], out[..., 2] = _normalize_reference(nx, ny, nz32)
    out[..., 3] = units / _UNITS_MAX
    return out


@functools.lru_cache(maxsize=8)
def _u8_tables(nz_bits: int) -> tuple[np.ndarray, np.ndarray]:
    """Lookup tables for uint8 input: every normal the integer differences can give.

    Keyed by the bit pattern of nz as float32, because that is what the result depends on.
    ``lut[ny + 255, nx + 255, :3]`` is the normal for differences ``(nx, ny)``; the fourth
    component pads entries to 16 bytes so none straddles a cache line. ``alpha[v]`` is
    the height for grey value ``v``.
    """
    nz32 = np.array(nz_bits, dtype=np.uint32).view(np.float32)[()]
    d = np.arange(-255, 256, dtype=np.float32)
    lut = np.zeros((d.size, d.size, 4), dtype=np.float32)
    x, y, z = _normalize_reference(d[np.newaxis, :], d[:, np.newaxis], nz32)
    lut[..., 0], lut[..., 1], lut[..., 2] = x, y, z
    alpha = np.arange(256, dtype=np.float32) / _UNITS_MAX
    lut.setflags(write=False)
    alpha.setflags(write=False)
    return lut, alpha


@functools.cache
def _fast() -> ModuleType | None:
    """The numba kernels, or None where numba cannot be imported.

    Imported on first use so that ``import bumpkit.maps`` stays cheap and works without
    numba.
    """
    try:
        return importlib.import_module("bumpkit.maps._accelerated")
    except ImportError:
        return None


def accelerated_available() -> bool:
    """True when the numba fast path of :func:`height_to_normal` can be used."""
    return _fast() is not None


def ggsample09_normal_map(
    height: np.ndarray, *, nz: float = DEFAULT_NZ, accelerated: bool | None = None
) -> np.ndarray:
    r"""The ggsample09 program's own normal map of a height map, bit for bit (y down).

    Only the ggsample09 techniques and homework mode use this map; everything else gets
    the +Y-up map of :func:`bumpkit.maps.normal_from_height` (the same vectors with the
    green negated). :func:`height_to_normal` is the same function under its older name.

    Same inputs, outputs, formula, sign convention and errors as
    :func:`height_to_normal_reference`, whose Notes define the float32 arithmetic:

    .. math::

        \mathbf{n} = \frac{(h_{r,\,x-1} - h_{r,\,x+1},\ h_{r-1,\,x} - h_{r+1,\,x},\ n_z)}
                          {\lVert\cdot\rVert},
        \qquad w = h / 255

    with indices wrapped around both axes; ``[..., :3]`` holds the signed unit normal
    (:math:`+x` right, :math:`+y` down the image), ``[..., 3]`` the height in [0, 1].

    Parameters
    ----------
    height : (H, W) ndarray of uint8, uint16 or float16/32/64
        Grey values (row 0 = top of the image), see :func:`height_to_normal_reference`.
    nz : float, keyword-only
        Constant z component before normalisation (ggsample09: 10).
    accelerated : bool or None, keyword-only
        True: the numba kernels whenever numba is importable (silently numpy otherwise);
        False: numpy; None (default): numba only where it pays for its start-up
        (:mod:`bumpkit.maps.numba_policy`).
        The result is bit-identical either way, for every input dtype:

        * uint8: the differences are integers in -255..255, so the kernel only copies
          entries of a 511 x 511 table of normals (and a 256-entry height table) that
          the reference code itself computes;
        * uint16 and float: the kernel performs the reference's float32 operations in
          the same order, without fastmath (so no FMA contraction or reassociation).

        The fast path writes straight into the returned array; the only extra memory is
        the 4 MiB table (uint8), or a float32 copy of the input for float16 (numba has
        no float16 arrays) and for non-native byte order or non-contiguous input.

    Returns
    -------
    (H, W, 4) ndarray of float32

    Raises
    ------
    ValueError
        As :func:`height_to_normal_reference`.
    """
    height, kind, nz32 = _validate(height, nz)
    fast = _fast() if worth_numba(height.size, accelerated) else None
    if fast is None:
        return _reference(height, kind, nz32)

    out = np.empty(height.shape + (4,), dtype=np.float32)
    if kind == _KIND_U8:
        lut, alpha = _u8_tables(int(np.array(nz32).view(np.uint32)))
        fast.normals_u8(np.ascontiguousarray(height), lut, alpha, out)
    else:
        if height.dtype == np.float16:
            height = height.astype(np.float32)  # exact, and the rules treat it alike
        fast.normals_units(np.ascontiguousarray(height), nz32, out)
    return out


height_to_normal = ggsample09_normal_map
"""The older name of :func:`ggsample09_normal_map` (same function)."""


def warm_up() -> None:
    """Compile (or load from numba's cache) the fast-path kernels on tiny inputs.

    Benchmarks call this first so that timings exclude JIT compilation. Does nothing
    when numba is unavailable.
    """
    if _fast() is None:
        return
    tiny = np.array([[0, 64, 255], [7, 200, 3]], dtype=np.uint8)
    height_to_normal(tiny)
    height_to_normal(tiny.astype(np.uint16) * np.uint16(257))
    height_to_normal(tiny.astype(np.float32) / np.float32(255))
    height_to_normal(tiny / 255.0)
