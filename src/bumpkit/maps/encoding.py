r"""Normal maps to and from 8-bit RGBA, the form an ``RGBA8`` texture or a PNG stores.

Inside bumpkit a normal map is float32 ``(H, W, 4)``: ``[..., :3]`` the signed unit normal
in tangent space (ggsample09 convention: :math:`+x` to the right, :math:`+y` up the image,
:math:`+z` out of the surface), ``[..., 3]`` the height in [0, 1]. 8-bit texels store the
normal biased into [0, 1], as in ``docs/lecture/05-bump-mapping.md#55-normal-maps``:
:math:`(r, g, b) = (0.5\,\mathbf{n} + 0.5) \cdot 255`, and the shader undoes it with
``texture(nmap, tc).xyz * 2.0 - 1.0``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["decode_unorm8", "encode_unorm8"]

_HALF = np.float32(0.5)
_SCALE = np.float32(255.0)
_TWO = np.float32(2.0)
_ONE = np.float32(1.0)


def _check_rgba_shape(array: np.ndarray, what: str) -> None:
    if array.ndim != 3 or array.shape[2] != 4:
        raise ValueError(f"{what} must have shape (H, W, 4), got {array.shape}")
    if array.shape[0] < 1 or array.shape[1] < 1:
        raise ValueError(f"{what} is empty (shape {array.shape})")


def encode_unorm8(normal_map: np.ndarray) -> np.ndarray:
    r"""Encode a float normal map as 8-bit RGBA.

    Parameters
    ----------
    normal_map : (H, W, 4) ndarray of float
        ``[..., :3]`` signed normal components in [-1, 1], ``[..., 3]`` height in [0, 1]
        (the output of :func:`~bumpkit.maps.height_to_normal`). Converted to float32
        first; the arithmetic below is float32.

    Returns
    -------
    (H, W, 4) ndarray of uint8

    Raises
    ------
    ValueError
        Wrong shape, not a float array, or non-finite values.

    Notes
    -----
    Per channel, with rounding to nearest, ties to even (``np.rint``), and the result
    clipped to [0, 255] so slightly out-of-range input saturates instead of wrapping:

    .. math::

        (R, G, B) &= \operatorname{round}\big((0.5\,\mathbf{n} + 0.5) \cdot 255\big) \\
        A &= \operatorname{round}(w \cdot 255)

    The channel order and the sign convention are unchanged: R holds :math:`x`
    (:math:`+x` to the right), G holds :math:`y` (:math:`+y` up the image, towards
    row 0), B holds :math:`z`, A the height.
    """
    normal_map = np.asarray(normal_map)
    _check_rgba_shape(normal_map, "normal map")
    if normal_map.dtype.kind != "f":
        raise ValueError(f"normal map must be a float array, got dtype {normal_map.dtype}")
    values = normal_map.astype(np.float32)  # a copy: the steps below work in place
    if not np.isfinite(values).all():
        raise ValueError("normal map contains non-finite values (NaN or infinity)")
    rgb = values[..., :3]
    rgb *= _HALF
    rgb += _HALF
    values *= _SCALE
    np.rint(values, out=values)
    np.clip(values, 0.0, 255.0, out=values)
    return values.astype(np.uint8)


def decode_unorm8(rgba8: np.ndarray) -> np.ndarray:
    r"""Decode 8-bit RGBA into a float32 normal map (the inverse of :func:`encode_unorm8`).

    Parameters
    ----------
    rgba8 : (H, W, 4) ndarray of uint8

    Returns
    -------
    (H, W, 4) ndarray of float32
        ``[..., :3]`` the signed normal (not renormalised, as a shader reading the texture
        sees it), ``[..., 3]`` the height in [0, 1].

    Raises
    ------
    ValueError
        Wrong shape or dtype.

    Notes
    -----
    In float32, with :math:`R, G, B, A` the stored bytes:

    .. math::

        (x, y, z) &= \frac{(R, G, B)}{255} \cdot 2 - 1 \\
        w &= \frac{A}{255}

    A round trip ``decode_unorm8(encode_unorm8(n))`` is within :math:`1/255` of ``n`` in
    ``xyz`` and within :math:`0.5/255` in ``w``.
    """
    rgba8 = np.asarray(rgba8)
    _check_rgba_shape(rgba8, "RGBA8 image")
    if rgba8.dtype != np.uint8:
        raise ValueError(f"RGBA8 image must have dtype uint8, got {rgba8.dtype}")
    out = rgba8.astype(np.float32)
    out /= _SCALE
    xyz = out[..., :3]
    xyz *= _TWO
    xyz -= _ONE
    return out
