r"""Tangent-space normal maps from height maps, with the options map tools offer.

The conventions (row 0 = top, the Y convention, ``strength`` versus ``nz``, wrap and
clamp) are in :mod:`bumpkit.maps.conventions`; the kernels in :mod:`bumpkit.maps.kernels`.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.conventions import check_border, check_y, height_samples, slope_nz
from bumpkit.maps.ggsample09 import ggsample09_normal_map as height_to_normal
from bumpkit.maps.gradients import SlopeScale, prepare_height, slope_output
from bumpkit.maps.kernels import get_kernel

__all__ = ["ALPHA_POLICIES", "MATERIAL_NORMAL_MAPS", "material_normal_map", "normal_from_height"]

#: The named choices for ``alpha``; an array is the third ("keep").
ALPHA_POLICIES = ("height", "none")

#: The normal maps a renderer may make for a material that has only heights.
MATERIAL_NORMAL_MAPS = ("up", "ggsample09")


def material_normal_map(height: np.ndarray, *, nz: float, kind: str = "up") -> np.ndarray:
    r"""The normal map a renderer makes for a material that gives only heights.

    ``kind="ggsample09"`` (only the ggsample09 techniques and homework mode): the
    original program's own map, :func:`bumpkit.maps.ggsample09_normal_map`, bit for bit
    (y down). ``kind="up"`` (every technique): that map with the green negated, **+Y
    up**, which ``normal_y=up`` reads right; for 8-bit heights it is
    :func:`normal_from_height` with ggsample09's slope (central differences, wrap,
    ``nz``) bit for bit, for others the same within float32 rounding. The two differ by
    the sign of the green component only:

    .. math::

        \mathbf{n}_\text{up} = \frac{(h_{r,x-1} - h_{r,x+1},\ h_{r+1,x} - h_{r-1,x},\ n_z)}{\lVert\cdot\rVert}

    Returns (H, W, 4) float32: the signed unit normal and the height in alpha.
    """
    if kind not in MATERIAL_NORMAL_MAPS:
        raise ValueError(f"material normal map {kind!r}: choose from {', '.join(MATERIAL_NORMAL_MAPS)}")
    normals = height_to_normal(height, nz=nz)
    if kind == "up":
        # Multiplying by -1 is an exact negation. (np.negative with out= a strided view
        # of its own input gives wrong values in numpy 2.4.)
        normals[..., 1] *= np.float32(-1.0)
    return normals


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
        ggsample09's "z share", the other spelling of ``strength``
        (:math:`s = 510 / n_z`; give at most one). Either becomes the one canonical
        float32 :math:`n_z` (:func:`bumpkit.maps.conventions.slope_nz`) before any
        arithmetic, so ``strength=s`` and ``nz=510/s`` give the same bits. The
        normals are computed in ggsample09's form (see the Notes), so that for uint8
        heights ``method="central"``, ``border="wrap"``, ``y="down"`` reproduces
        :func:`bumpkit.maps.ggsample09_normal_map` bit for bit and ``y="up"`` differs
        by the sign of the green channel only.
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

    with :math:`+` for ``y="up"`` (the slope up the image is :math:`-G_y`), computed as
    ggsample09 does, in the form :math:`(-\Sigma_x, \pm\Sigma_y, c) / \lVert\cdot\rVert`
    with the kernel's unnormalised sums and :math:`c = n_z N T / 510`
    (:mod:`bumpkit.maps.gradients` gives the float32 operations). A flat map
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
    # The one canonical setting, before any arithmetic: every float operation below
    # depends on it, never on which of strength and nz spelled it.
    nz32 = slope_nz(strength, nz)
    prepared = prepare_height(height, blur=blur, border=border)
    scale = SlopeScale.of(kernel, nz=nz32, full_scale=prepared.full_scale, y=y, invert=invert)
    channels, alpha_values, rule = _alpha_plan(alpha, prepared.original, prepared.original_scale, invert)
    return slope_output(
        prepared.samples, kernel, scale, border=border, channels=channels, alpha=alpha_values,
        alpha_offset=rule[0], alpha_sign=rule[1], alpha_divisor=rule[2], accelerated=accelerated,
    )


def _alpha_plan(alpha, original: np.ndarray, full_scale: float, invert: bool):
    """(channels, alpha samples, (offset, sign, divisor)) with alpha = (offset + sign * samples) / divisor.

    A height alpha of an inverted map is ``(T - v) / T``: for integer samples the
    numerator is exact, as ggsample09's inverted grey value would be.
    """
    if isinstance(alpha, str):
        if alpha == "none":
            return 3, None, (0.0, 1.0, 1.0)
        if alpha == "height":
            if invert:
                return 4, original, (full_scale, -1.0, full_scale)
            return 4, original, (0.0, 1.0, full_scale)
        raise ValueError(f"alpha must be 'height', 'none' or an array, got {alpha!r}")
    values, scale = height_samples(alpha, min_side=1)
    if values.shape != original.shape:
        raise ValueError(f"alpha of shape {values.shape} does not match the height map's {original.shape}")
    return 4, values, (0.0, 1.0, scale)
