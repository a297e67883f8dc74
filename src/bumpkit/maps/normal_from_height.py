r"""Tangent-space normal maps from height maps, with the options map tools offer.

The conventions (row 0 = top, the Y convention, ``strength`` versus ``nz``, wrap and
clamp) are in :mod:`bumpkit.maps.conventions`; the kernels in :mod:`bumpkit.maps.kernels`.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.conventions import check_border, check_y, height_samples
from bumpkit.maps.ggsample09 import ggsample09_normal_map as height_to_normal
from bumpkit.maps.gradients import SlopeScale, prepare_height, resolve_strength, slope_output
from bumpkit.maps.kernels import get_kernel

__all__ = ["ALPHA_POLICIES", "MATERIAL_NORMAL_MAPS", "material_normal_map", "normal_from_height"]

#: The named choices for ``alpha``; an array is the third ("keep").
ALPHA_POLICIES = ("height", "none")

#: The normal maps a renderer may make for a material that has only heights.
MATERIAL_NORMAL_MAPS = ("up", "ggsample09")


def material_normal_map(height: np.ndarray, *, nz: float, kind: str = "up") -> np.ndarray:
    r"""The normal map a renderer makes for a material that gives only heights.

    ``kind="up"`` (every technique): :func:`normal_from_height` with ggsample09's slope
    (central differences, wrap, ``nz``) and **+Y up**, which ``normal_y=up`` reads right.
    ``kind="ggsample09"`` (only the ggsample09 techniques and homework mode): the
    original program's own map, :func:`bumpkit.maps.ggsample09_normal_map`, bit for bit
    (y down). The two differ by the sign of the green component only:

    .. math::

        \mathbf{n}_\text{up} = \frac{(h_{r,x-1} - h_{r,x+1},\ h_{r+1,x} - h_{r-1,x},\ n_z)}{\lVert\cdot\rVert}

    Returns (H, W, 4) float32: the signed unit normal and the height in alpha.
    """
    if kind == "ggsample09":
        return height_to_normal(height, nz=nz)
    if kind == "up":
        return normal_from_height(height, nz=nz, y="up")
    raise ValueError(f"material normal map {kind!r}: choose from {', '.join(MATERIAL_NORMAL_MAPS)}")


def normal_from_height(
    height: np.ndarray,
    *,
    method: str = "central",
    strength: float | None = None,
    nz: float | None = None,
    invert: bool = False,
    border: str = "wrap",
    y: str = "up",
    blur: float = 0.0,
    alpha: str | np.ndarray = "height",
    accelerated: bool | None = None,
) -> np.ndarray:
    r"""Tangent-space normal map from a height map.

    Parameters
    ----------
    height : (H, W) ndarray of uint8, uint16 or float
        Heights, row 0 = top of the image, at least 1x1. uint8 means :math:`v/255`,
        uint16 :math:`v/65535` (all 16 bits are used), float is taken as is.
    method : {"central", "sobel", "scharr", "sobel5"}, keyword-only
        The derivative kernel (drawn in :mod:`bumpkit.maps.kernels`).
    strength : float, keyword-only
        Slope scale :math:`s`: the full height range rises by :math:`s` texels. Default
        51, which is ggsample09's ``nz = 10``.
    nz : float, keyword-only
        ggsample09's "z share" instead of ``strength`` (:math:`s = 510 / n_z`; give one
        of the two). With ``method="central"`` and ``border="wrap"`` the normals are
        made by :func:`bumpkit.maps.ggsample09_normal_map` itself, so that
        ``y="down"`` reproduces it bit for bit and ``y="up"`` differs by the sign of
        the green channel only.
    invert : bool, keyword-only
        Use :math:`1 - h` (white is low), for the normals and for a height alpha.
    border : {"wrap", "clamp"}, keyword-only
        ``"wrap"``: the map tiles (default); ``"clamp"``: the edge texel repeats.
    y : {"up", "down"}, keyword-only
        ``"up"``: :math:`+y` towards row 0 (OpenGL, glTF, Blender; default);
        ``"down"``: towards the bottom (DirectX). Only the sign of :math:`y` changes.
    blur : float, keyword-only
        Gaussian pre-blur of the height (sigma in texels, 0 = none) before
        differencing, as the lecture recommends. It does not change a height alpha.
    alpha : "height", "none" or (H, W) ndarray, keyword-only
        The 4th channel: the height in [0, 1] (as ggsample09, default), no 4th
        channel, or these values (uint8, uint16 or float, by the same dtype policy;
        e.g. an input image's own alpha, kept).
    accelerated : bool or None, keyword-only
        The numba kernels (bit-identical to the numpy reference): True whenever numba is
        importable, False never, None (default) where they pay for numba's start-up
        (:mod:`bumpkit.maps.numba_policy`).

    Returns
    -------
    (H, W, 4) or (H, W, 3) ndarray of float32
        ``[..., :3]`` the signed unit normal, ``[..., 3]`` the alpha.

    Raises
    ------
    ValueError
        A bad shape, dtype or option value (one line).

    Notes
    -----
    With the kernel's derivative estimates :math:`G_x` (right) and :math:`G_y` (down the
    image) in height units per texel:

    .. math::

        \mathbf{n} = \frac{(-s\,G_x,\ \pm s\,G_y,\ 1)}{\sqrt{s^2 G_x^2 + s^2 G_y^2 + 1}}

    with :math:`+` for ``y="up"`` (the slope up the image is :math:`-G_y`). A flat map
    gives :math:`(0, 0, 1)`; a ramp :math:`h = a x` gives
    :math:`(-s a, 0, 1)/\sqrt{s^2 a^2 + 1}` for every kernel.

    Examples
    --------
    >>> ramp = np.tile(np.arange(8, dtype=np.uint8), (4, 1))       # h = x / 255
    >>> n = normal_from_height(ramp, method="sobel", strength=255, border="clamp")
    >>> [round(float(v), 4) for v in n[1, 3, :3]]
    [-0.7071, 0.0, 0.7071]
    """
    kernel = get_kernel(method)
    check_y(y)
    check_border(border)
    if method == "central" and nz is not None and border == "wrap":
        resolve_strength(strength, nz)  # refuses strength and nz together
        return _ggsample09(height, nz=nz, invert=invert, y=y, blur=blur, alpha=alpha, accelerated=accelerated)
    prepared = prepare_height(height, blur=blur, border=border)
    scale = SlopeScale.of(
        kernel, strength=resolve_strength(strength, nz), full_scale=prepared.full_scale, y=y, invert=invert
    )
    channels, alpha_values, offset, factor = _alpha_plan(alpha, prepared.original, prepared.original_scale, invert)
    return slope_output(
        prepared.samples, kernel, scale, border=border, channels=channels,
        alpha=alpha_values, alpha_offset=offset, alpha_scale=factor, accelerated=accelerated,
    )


def _alpha_plan(alpha, original: np.ndarray, full_scale: float, invert: bool):
    """(channels, alpha samples, offset, factor) with alpha = offset + factor * samples."""
    if isinstance(alpha, str):
        if alpha == "none":
            return 3, None, 0.0, 1.0
        if alpha == "height":
            if invert:
                return 4, original, 1.0, -1.0 / full_scale
            return 4, original, 0.0, 1.0 / full_scale
        raise ValueError(f"alpha must be 'height', 'none' or an array, got {alpha!r}")
    values, scale = height_samples(alpha, min_side=1)
    if values.shape != original.shape:
        raise ValueError(f"alpha of shape {values.shape} does not match the height map's {original.shape}")
    return 4, values, 0.0, 1.0 / scale


def _inverted(samples: np.ndarray) -> np.ndarray:
    if samples.dtype == np.uint8:
        return np.uint8(255) - samples
    if samples.dtype == np.uint16:
        return np.uint16(65535) - samples
    return samples.dtype.type(1) - samples


def _ggsample09(height, *, nz, invert, y, blur, alpha, accelerated) -> np.ndarray:
    """The nz route: ggsample09's own function on the (inverted, blurred) height."""
    source = _inverted(np.asarray(height)) if invert else height
    prepared = prepare_height(source, blur=blur, border="wrap")
    blurred = prepared.samples is not prepared.original
    # Unblurred, the array goes in as given (not converted), so the result is
    # height_to_normal(source) exactly, whatever the dtype.
    out = height_to_normal(prepared.samples if blurred else source, nz=nz, accelerated=accelerated)
    if y == "up":
        # Multiplying by -1 is an exact negation. (np.negative with out= a strided view
        # of its own input gives wrong values in numpy 2.4.)
        out[..., 1] *= np.float32(-1.0)
    if isinstance(alpha, str) and alpha == "height":
        if blurred:  # the alpha keeps the unblurred height
            out[..., 3] = prepared.original.astype(np.float32) / np.float32(prepared.original_scale)
        return out
    channels, values, offset, factor = _alpha_plan(alpha, prepared.original, prepared.original_scale, False)
    if channels == 3:
        return np.ascontiguousarray(out[..., :3])
    out[..., 3] = np.float32(offset) + np.float32(factor) * values.astype(np.float32)
    return out
