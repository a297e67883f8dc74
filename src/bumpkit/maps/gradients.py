r"""Slopes of a height map, scaled and finished as normals or Blinn offsets.

The shared core of :func:`bumpkit.maps.normal_from_height` and
:func:`bumpkit.maps.blinn_offsets`. Per texel, with the kernel's unnormalised sums
:math:`\Sigma_x, \Sigma_y` in sample units (:mod:`bumpkit.maps.kernels`; :math:`\Sigma_y`
runs down the image), kernel norm :math:`N`, full-scale value :math:`T` (255, 65535 or 1)
and ``strength`` :math:`s`:

.. math::

    b_x = k_x \Sigma_x, \quad b_y = k_y \Sigma_y, \qquad
    k_x = -\sigma k, \quad k_y = \pm\sigma k, \qquad
    k = \frac{s}{N T} = \frac{510}{n_z N T}

with :math:`\sigma = -1` for an inverted height (else 1) and :math:`+` for ``y="up"``
(the slope up the image is :math:`-\Sigma_y / N`). Normals are the same direction with
:math:`1/k` as their z, the form ggsample09 computes:

.. math::

    x = -\sigma \Sigma_x + 0, \quad y = \mp(-\sigma \Sigma_y + 0), \quad
    c = n_z \frac{N T}{510}, \qquad
    \mathbf{n} = \frac{(x,\ y,\ c)}{\sqrt{(x^2 + y^2) + c^2}}

all in float32 in that order (:math:`-` for ``y="up"``; the :math:`+ 0` turns a zero
difference into :math:`+0` as ggsample09's subtraction gives it). For uint8 heights and
the central kernel this is ggsample09's map (:mod:`bumpkit.maps.ggsample09`) bit for bit
(:math:`c = n_z`), with either border inside the map. Everything is derived from the
canonical float32 :math:`n_z` of :func:`bumpkit.maps.conventions.slope_nz`, never from the
spelling that gave it, so ``strength=s`` and ``nz=510/s`` give the same bits. A height
alpha is :math:`(o + \pm a) / T_a` in float32, :math:`o = T_a` and :math:`-` for an
inverted height.

Two implementations with the same float32 operations: numpy (the reference and the
baseline of the benchmarks) and numba (:mod:`bumpkit.maps._gradient_accelerated`,
bit-identical, with no image-sized temporary).
"""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from bumpkit.maps.numba_policy import worth_numba

from bumpkit.maps.conventions import (
    GGSAMPLE09_SCALE,
    check_border,
    check_y,
    height_samples,
    nz_to_strength,
    slope_nz,
)
from bumpkit.maps.filters import check_blur_sigma, gaussian_blur
from bumpkit.maps.kernels import GradientKernel

__all__ = [
    "PreparedHeight",
    "SlopeScale",
    "accelerated_available",
    "prepare_height",
    "resolve_strength",
    "slope_output",
    "warm_up",
]

_F32 = np.float32


@dataclass(frozen=True)
class SlopeScale:
    r"""The per-texel constants of the module notes: :math:`k_x, k_y` (offsets), the sign
    :math:`-\sigma`, the flip :math:`\mp 1` of :math:`y` and :math:`c` (normals)."""

    kx: np.float32
    ky: np.float32
    sign: np.float32
    flip: np.float32
    z: np.float32

    @classmethod
    def of(cls, kernel: GradientKernel, *, nz: np.float32, full_scale: float, y: str, invert: bool) -> SlopeScale:
        """The constants for the canonical ``nz`` (:func:`~bumpkit.maps.conventions.slope_nz`)."""
        check_y(y)
        k = nz_to_strength(nz) / (kernel.norm * full_scale)  # float64, rounded once below
        sign = 1.0 if invert else -1.0  # -sigma
        flip = -1.0 if y == "up" else 1.0
        # N T / 510 is N / 2 for 8-bit heights (N a power of two), so c = nz exactly there.
        z = float(nz) * (kernel.norm * full_scale / GGSAMPLE09_SCALE)
        return cls(_F32(sign * k), _F32(flip * sign * k), _F32(sign), _F32(flip), _F32(z))


@dataclass(frozen=True)
class PreparedHeight:
    """A validated height map ready for the kernels.

    Attributes
    ----------
    samples
        What the kernels difference: the input samples (uint8, uint16 or float32), or
        the blurred float32 map in [0, 1] units.
    full_scale
        The value of ``samples`` that means height 1 (255, 65535 or 1).
    original
        The validated input samples before any blur (the source of a height alpha).
    original_scale
        The full-scale value of ``original``.
    """

    samples: np.ndarray
    full_scale: float
    original: np.ndarray
    original_scale: float


def prepare_height(height: np.ndarray, *, blur: float, border: str) -> PreparedHeight:
    """Validate ``height`` (at least 1x1) and apply the optional pre-blur in [0, 1] units."""
    check_border(border)
    sigma = check_blur_sigma(blur)
    samples, full_scale = height_samples(height)
    if sigma > 0.0:
        unit = samples.astype(np.float32)
        if full_scale != 1.0:
            unit /= np.float32(full_scale)
        return PreparedHeight(gaussian_blur(unit, sigma=sigma, border=border), 1.0, samples, full_scale)
    return PreparedHeight(samples, full_scale, samples, full_scale)


def resolve_strength(strength: float | None, nz: float | None) -> float:
    """The strength of the canonical setting (:func:`~bumpkit.maps.conventions.slope_nz`):
    ``510 / nz32``, the same number for either spelling; the default is 51."""
    return nz_to_strength(slope_nz(strength, nz))


@functools.cache
def _fast() -> ModuleType | None:
    try:
        return importlib.import_module("bumpkit.maps._gradient_accelerated")
    except ImportError:
        return None


def accelerated_available() -> bool:
    """True when the numba kernels can be used."""
    return _fast() is not None


def slope_output(
    height: np.ndarray,
    kernel: GradientKernel,
    scale: SlopeScale,
    *,
    border: str,
    channels: int,
    alpha: np.ndarray | None = None,
    alpha_offset: float = 0.0,
    alpha_sign: float = 1.0,
    alpha_divisor: float = 1.0,
    accelerated: bool | None = None,
) -> np.ndarray:
    """``(H, W, channels)`` float32: offsets (2), normals (3) or normals + alpha (4).

    ``height`` is a validated 2-D uint8, uint16 or float32 array (see
    :func:`bumpkit.maps.conventions.height_samples`); ``alpha`` (4 channels only) an
    ``(H, W)`` array whose samples become
    ``(alpha_offset + alpha_sign * value) / alpha_divisor``.
    """
    wrap = check_border(border) == "wrap"
    if channels not in (2, 3, 4):
        raise ValueError(f"channels must be 2, 3 or 4, got {channels}")
    if channels == 4 and (alpha is None or alpha.shape != height.shape):
        raise ValueError("a 4-channel output needs an alpha array of the height's shape")
    fast = _fast() if worth_numba(height.size, accelerated) else None
    if fast is None:
        return _reference(height, kernel, scale, wrap, channels, alpha, (alpha_offset, alpha_sign, alpha_divisor))
    height = np.ascontiguousarray(height)
    # The kernels index an alpha row for every row; any array of that shape will do
    # when there is no alpha channel.
    alpha_rows = np.ascontiguousarray(alpha) if channels == 4 else height
    out = np.empty(height.shape + (channels,), dtype=np.float32)
    finish = (scale.kx, scale.ky, scale.sign, scale.flip, scale.z)
    alpha_rule = (_F32(alpha_offset), _F32(alpha_sign), _F32(alpha_divisor))
    bands = fast.band_count(height.shape[0])
    if kernel.is_central:
        fast.central_normals(height, wrap, bands, *finish, alpha_rows, *alpha_rule, out)
    else:
        (d1, d2), (s0, s1, s2) = kernel.derivative, kernel.smoothing
        fast.separable_normals(
            height, wrap, bands, kernel.radius, _F32(d1), _F32(d2), _F32(s0), _F32(s1), _F32(s2),
            *finish, alpha_rows, *alpha_rule, out,
        )
    return out


def gradient_sums_reference(height: np.ndarray, kernel: GradientKernel, *, wrap: bool) -> tuple[np.ndarray, np.ndarray]:
    r"""The kernel's unnormalised sums :math:`(\Sigma_x, \Sigma_y)` in numpy, float32."""
    p = height.astype(np.float32)
    if kernel.is_central:
        return _shift(p, 1, 1, wrap) - _shift(p, -1, 1, wrap), _shift(p, 1, 0, wrap) - _shift(p, -1, 0, wrap)
    d1, d2 = (_F32(v) for v in kernel.derivative)
    s0, s1, s2 = (_F32(v) for v in kernel.smoothing)

    def along_x(k):
        return _shift(p, k, 1, wrap)

    dx = d1 * (along_x(1) - along_x(-1))
    sx = s0 * p + s1 * (along_x(1) + along_x(-1))
    if kernel.radius == 1:
        gx = s0 * dx + s1 * (_shift(dx, 1, 0, wrap) + _shift(dx, -1, 0, wrap))
        gy = d1 * (_shift(sx, 1, 0, wrap) - _shift(sx, -1, 0, wrap))
        return gx, gy
    dx = dx + d2 * (along_x(2) - along_x(-2))
    sx = sx + s2 * (along_x(2) + along_x(-2))
    gx = (
        s0 * dx
        + s1 * (_shift(dx, 1, 0, wrap) + _shift(dx, -1, 0, wrap))
        + s2 * (_shift(dx, 2, 0, wrap) + _shift(dx, -2, 0, wrap))
    )
    gy = d1 * (_shift(sx, 1, 0, wrap) - _shift(sx, -1, 0, wrap)) + d2 * (
        _shift(sx, 2, 0, wrap) - _shift(sx, -2, 0, wrap)
    )
    return gx, gy


def _shift(a: np.ndarray, k: int, axis: int, wrap: bool) -> np.ndarray:
    """``out[i] = a[i + k]`` along ``axis``, the index wrapped or clamped."""
    if wrap:
        return np.roll(a, -k, axis=axis)
    n = a.shape[axis]
    return np.take(a, np.clip(np.arange(n) + k, 0, n - 1), axis=axis)


def _reference(height, kernel, scale, wrap, channels, alpha, alpha_rule) -> np.ndarray:
    gx, gy = gradient_sums_reference(height, kernel, wrap=wrap)
    out = np.empty(height.shape + (channels,), dtype=np.float32)
    if channels == 2:
        out[..., 0], out[..., 1] = scale.kx * gx, scale.ky * gy
        return out
    zero = _F32(0.0)
    x = scale.sign * gx + zero
    y = scale.flip * (scale.sign * gy + zero)
    z2 = scale.z * scale.z  # a float32 scalar product
    length = np.sqrt(x * x + y * y + z2)
    out[..., 0] = x / length
    out[..., 1] = y / length
    out[..., 2] = scale.z / length
    if channels == 4:
        offset, sign, divisor = (_F32(v) for v in alpha_rule)
        out[..., 3] = (offset + sign * alpha.astype(np.float32)) / divisor
    return out


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels for every input dtype on tiny maps."""
    from bumpkit.maps.kernels import KERNELS

    if _fast() is None:
        return
    base = np.array([[0, 64, 255], [7, 200, 3], [9, 90, 30]], dtype=np.uint8)
    scale = SlopeScale(_F32(-0.1), _F32(0.1), _F32(-1.0), _F32(-1.0), _F32(10.0))
    for height in (base, base.astype(np.uint16), base.astype(np.float32)):
        for kernel in (KERNELS["central"], KERNELS["sobel"]):
            for channels in (2, 3, 4):
                slope_output(height, kernel, scale, border="wrap", channels=channels, alpha=height)
