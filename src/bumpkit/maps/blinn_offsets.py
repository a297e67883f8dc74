r"""Blinn's two-channel bump map (``docs/lecture/05-bump-mapping.md#54-blinns-method``).

Blinn's method perturbs the interpolated normal by offsets along the tangent-space
basis, :math:`\mathbf{N}' = \mathbf{N} + b_u \mathbf{u} + b_v \mathbf{v}`, with a texture
holding :math:`(b_u, b_v)` per texel. In tangent space :math:`\mathbf{N} = (0, 0, 1)`,
:math:`\mathbf{u} = (1, 0, 0)`, :math:`\mathbf{v} = (0, 1, 0)`, so
:math:`\mathbf{N}' = (b_u, b_v, 1)`; the offsets here are scaled so that
:math:`\operatorname{normalize}(\mathbf{N}')` is exactly the normal
:func:`bumpkit.maps.normal_from_height` gives for the same height and options. They are
the slopes :math:`-s\,G_x` and :math:`\pm s\,G_y` before normalisation.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.conventions import check_border, check_y, slope_nz
from bumpkit.maps.gradients import SlopeScale, prepare_height, slope_output
from bumpkit.maps.kernels import get_kernel

__all__ = ["blinn_offsets", "offsets_to_normals"]


def blinn_offsets(
    height: np.ndarray,
    *,
    method: str = "central",
    strength: float | None = None,
    nz: float | None = None,
    invert: bool = False,
    border: str = "wrap",
    y: str = "up",
    blur: float = 0.0,
    accelerated: bool | None = None,
) -> np.ndarray:
    r"""The :math:`(b_u, b_v)` map of Blinn's method from a height map.

    Parameters
    ----------
    height, method, strength, nz, invert, border, y, blur, accelerated
        As for :func:`bumpkit.maps.normal_from_height` (``nz`` only sets the strength,
        :math:`s = 510 / n_z`).

    Returns
    -------
    (H, W, 2) ndarray of float32
        ``[..., 0]`` :math:`b_u` (along :math:`+x`, the image's right), ``[..., 1]``
        :math:`b_v` (along :math:`+y` of the chosen Y convention). Signed and
        unbounded: a slope of one full height range per texel gives :math:`\pm s`.

    Notes
    -----
    With the kernel's derivative estimates :math:`G_x`, :math:`G_y` (down the image):

    .. math::

        b_u = -s\,G_x, \qquad b_v = \pm s\,G_y, \qquad
        \frac{(b_u,\ b_v,\ 1)}{\lVert (b_u,\ b_v,\ 1) \rVert}
        = \texttt{normal\_from\_height}(\ldots)_{xyz}

    (:math:`+` for ``y="up"``), to within 2.5e-7: the normal map computes the same
    direction in ggsample09's form (:mod:`bumpkit.maps.gradients`). ``strength=s`` and
    ``nz=510/s`` give the same bits (one canonical setting,
    :func:`bumpkit.maps.conventions.slope_nz`).
    """
    kernel = get_kernel(method)
    check_y(y)
    check_border(border)
    nz32 = slope_nz(strength, nz)  # the one canonical setting, before any arithmetic
    prepared = prepare_height(height, blur=blur, border=border)
    scale = SlopeScale.of(kernel, nz=nz32, full_scale=prepared.full_scale, y=y, invert=invert)
    return slope_output(prepared.samples, kernel, scale, border=border, channels=2, accelerated=accelerated)


def offsets_to_normals(offsets: np.ndarray) -> np.ndarray:
    r"""Blinn's perturbed normals :math:`\operatorname{normalize}(b_u, b_v, 1)`, (H, W, 3) float32."""
    offsets = np.asarray(offsets, dtype=np.float32)
    if offsets.ndim != 3 or offsets.shape[2] != 2:
        raise ValueError(f"offsets must have shape (H, W, 2), got {offsets.shape}")
    bu, bv = offsets[..., 0], offsets[..., 1]
    length = np.sqrt(bu * bu + bv * bv + np.float32(1.0))
    out = np.empty(offsets.shape[:2] + (3,), dtype=np.float32)
    out[..., 0] = bu / length
    out[..., 1] = bv / length
    out[..., 2] = np.float32(1.0) / length
    return out
