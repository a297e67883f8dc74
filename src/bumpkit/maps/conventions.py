r"""The conventions every map baker in :mod:`bumpkit.maps` shares, stated once.

Arrays
    A map is an ndarray of shape ``(H, W)`` or ``(H, W, C)``. **Row 0 is the top row of the
    image as displayed** (and the first row a texture upload sends, texture coordinate
    :math:`t = 0`); column 0 is its left edge. :math:`x` grows to the right (columns),
    rows grow down the image.

Height samples and the dtype policy
    uint8 heights mean :math:`v / 255`, uint16 heights :math:`v / 65535` (16-bit maps
    keep all 16 bits: nothing is quantised to 8 bits before differencing), float heights
    are used as they are (1.0 is the full range of an integer map). Work happens in
    float32; integer samples are differenced as integers held exactly in float32, and the
    one scale factor to height units is applied afterwards. Encoding to 8 or 16 bits
    happens only at the edges (:mod:`bumpkit.maps.unorm`, files, textures).

Tangent-space normals and the Y convention
    A normal :math:`(x, y, z)` has :math:`+x` towards the right of the image and
    :math:`+z` out of the surface. ``y="up"`` (**the default**; OpenGL, glTF, Blender)
    puts :math:`+y` towards the top of the image (row 0): a bump's upper slope has
    :math:`y > 0`, so its green channel is bright. ``y="down"`` (DirectX, Unreal) puts
    :math:`+y` towards the bottom; the two differ by the sign of :math:`y` only.

    The ggsample09 program's own map (:func:`bumpkit.maps.ggsample09_normal_map`) computes
    :math:`n_y = h(\text{row above}) - h(\text{row below})`, which is the ``y="down"``
    convention in these terms; for 8-bit heights ``normal_from_height(...,
    method="central", nz=..., y="down")`` reproduces it bit for bit.

Slope scale: ``strength`` and ``nz``
    With :math:`g_x, g_y` the kernel's estimate of the height derivative in height units
    per texel, the normal is :math:`\operatorname{normalize}(-s\,g_x,\ -s\,g_y,\ 1)`
    (:math:`g_y` along the Y convention's :math:`+y`) with :math:`s` = ``strength``:
    the full height range 0..1 rises by ``strength`` texels. ggsample09 writes
    :math:`\operatorname{normalize}(255\,(h_{x-1} - h_{x+1}),\ \ldots,\ n_z)` with
    :math:`h` in 0..255 units, which is the same vector with

    .. math::

        s = \frac{2 \cdot 255}{n_z} = \frac{510}{n_z}, \qquad n_z = \frac{510}{s},

    so ggsample09's :math:`n_z = 10` is ``strength = 51`` (the default). The two are
    spellings of one setting: :func:`slope_nz` turns either into the one number every
    baker computes from, :math:`n_z` as float32, before any arithmetic, so ``strength=s``
    and ``nz=510/s`` give the same bits.

Borders
    ``border="wrap"`` (the default) treats the map as tileable: a neighbour beyond the
    right edge is column 0, beyond the bottom is row 0 (the texture's ``GL_REPEAT``), so
    opposite borders join without a seam. ``border="clamp"`` repeats the edge texel
    (``GL_CLAMP_TO_EDGE``), for maps that do not tile.
"""

from __future__ import annotations

import numpy as np

from bumpkit.validation import DEFAULT_NZ

__all__ = [
    "BORDERS",
    "DEFAULT_STRENGTH",
    "GGSAMPLE09_SCALE",
    "STRENGTH_RANGE",
    "Y_CONVENTIONS",
    "check_border",
    "check_strength",
    "check_y",
    "height_samples",
    "nz_to_strength",
    "slope_nz",
    "strength_to_nz",
]

BORDERS = ("wrap", "clamp")
Y_CONVENTIONS = ("up", "down")

GGSAMPLE09_SCALE = 510.0
"""``strength * nz``: 2 (a central difference spans two texels) x 255 (ggsample09's height units)."""

#: 510 / 10 = 51: the slope scale of ggsample09's ``nz = 10`` (``validation.DEFAULT_NZ``).
DEFAULT_STRENGTH = GGSAMPLE09_SCALE / DEFAULT_NZ

#: The strengths a baker accepts, ends included; ``nz`` accordingly in
#: ``510 / STRENGTH_RANGE``. The low end is ggsample09's largest nz (1e6); the high end
#: keeps the squares of the slopes far from float32 overflow.
STRENGTH_RANGE = (GGSAMPLE09_SCALE / 1e6, 1e8)
_NZ_RANGE = (np.float32(GGSAMPLE09_SCALE / STRENGTH_RANGE[1]), np.float32(1e6))


def nz_to_strength(nz: float) -> float:
    """``strength = 510 / nz`` (see the module notes); ``nz`` must be finite and > 0."""
    value = _finite_positive(nz, "nz")
    return GGSAMPLE09_SCALE / value


def strength_to_nz(strength: float) -> float:
    """``nz = 510 / strength``, the inverse of :func:`nz_to_strength`."""
    value = _finite_positive(strength, "strength")
    return GGSAMPLE09_SCALE / value


def check_strength(strength: float) -> float:
    """``strength`` as a float, or ValueError when it is not in :data:`STRENGTH_RANGE`."""
    return _in_range(_finite_positive(strength, "strength"), STRENGTH_RANGE, "strength", strength)


def slope_nz(strength: float | None = None, nz: float | None = None) -> np.float32:
    r"""The slope setting in its one canonical form, whichever spelling gave it.

    :math:`n_z` as float32: ``float32(510 / strength)`` for a strength,
    ``float32(nz)`` for an nz, ``float32(DEFAULT_NZ)`` (10) for neither; both together
    are refused. Every baker derives its arithmetic from this number alone (the
    ggsample09 route uses it as its :math:`n_z`, the kernels' slope factor is
    :math:`510 / (n_z N T)`), so ``strength=s`` and ``nz=510/s`` run the same float
    operations. Float32 is the precision of that arithmetic, and the rounding makes the
    other direction, ``strength = 510 / nz``, land on the same setting for every ``nz`` a
    float32 holds.

    Raises
    ------
    ValueError
        Both given, or the given one not a number in its range (:data:`STRENGTH_RANGE`,
        ``nz`` in ``510 / STRENGTH_RANGE``), naming the option as it was spelled.
    """
    if strength is not None and nz is not None:
        raise ValueError("give strength or nz, not both (strength = 510 / nz)")
    if strength is not None:
        return np.float32(strength_to_nz(check_strength(strength)))
    if nz is None:
        return np.float32(DEFAULT_NZ)
    value = np.float32(_finite_positive(nz, "nz"))
    # Checked after the rounding, so that every nz = 510 / s of an accepted s passes.
    _in_range(value, _NZ_RANGE, "nz", nz)
    return value


def check_border(border: str) -> str:
    if border not in BORDERS:
        raise ValueError(f"border must be one of {', '.join(BORDERS)}, got {border!r}")
    return border


def check_y(y: str) -> str:
    if y not in Y_CONVENTIONS:
        raise ValueError(f"y must be one of {', '.join(Y_CONVENTIONS)}, got {y!r}")
    return y


def height_samples(height: np.ndarray, *, min_side: int = 1) -> tuple[np.ndarray, float]:
    """Validate a height map; return it (native byte order) and its full-scale value.

    The full-scale value is 255 for uint8, 65535 for uint16 and 1 for float (the dtype
    policy above). float16 and float64 become float32; NaN or infinity is refused. A
    single texel is a valid (flat) map: every kernel's differences of it are 0 with
    either border, so its normal is (0, 0, 1); the loaders and ``render --height`` take
    the same 1x1 minimum.

    Raises
    ------
    ValueError
        Not 2-D, a side under ``min_side`` texels, an unsupported dtype, non-finite values.
    """
    height = np.asarray(height)
    if height.ndim != 2:
        raise ValueError(f"height map must be a 2-D (H, W) array, got shape {height.shape}")
    rows, cols = height.shape
    if rows < min_side or cols < min_side:
        what = "is empty" if 0 in (rows, cols) else "is too small"
        raise ValueError(f"height map of {cols}x{rows} texels {what} (at least {min_side}x{min_side})")
    if not height.dtype.isnative:
        height = height.astype(height.dtype.newbyteorder("="))
    if height.dtype == np.uint8:
        return height, 255.0
    if height.dtype == np.uint16:
        return height, 65535.0
    if height.dtype.kind == "f" and height.dtype.itemsize <= 8:
        height = height.astype(np.float32, copy=False)
        lo, hi = float(height.min()), float(height.max())
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError("height map contains non-finite values (NaN or infinity)")
        return height, 1.0
    raise ValueError(f"height map dtype {height.dtype} is not supported (use uint8, uint16 or float)")


def _in_range(value: float, bounds: tuple[float, float], name: str, given) -> float:
    low, high = bounds
    if not low <= value <= high:
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}], got {given!r}")
    return value


def _finite_positive(value: float, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not (np.isfinite(number) and number > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return number
