r"""Which samples of an image are the height: the source channel of a bake.

Works on the samples as stored (uint8 or uint16, ``(H, W, C)`` with C = 1..4 for L, LA,
RGB, RGBA, as :func:`bumpkit.io.load_image` gives them), so that a single channel keeps
its integer samples and its full precision. The rules are those of
:func:`bumpkit.io.read_height`.
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.color_space import REC709_LUMA

__all__ = ["HEIGHT_CHANNELS", "alpha_samples", "height_from_pixels"]

#: The accepted source channels.
HEIGHT_CHANNELS = ("luminance", "r", "g", "b", "a")


def _check_pixels(pixels: np.ndarray) -> np.ndarray:
    pixels = np.asarray(pixels)
    if pixels.ndim == 2:
        pixels = pixels[..., np.newaxis]
    if pixels.ndim != 3 or not 1 <= pixels.shape[2] <= 4:
        raise ValueError(f"expected image samples of shape (H, W, 1..4), got {pixels.shape}")
    return pixels


def height_from_pixels(pixels: np.ndarray, *, channel: str = "luminance") -> np.ndarray:
    r"""The height samples of an image, ``(H, W)``.

    Parameters
    ----------
    pixels : (H, W) or (H, W, C) ndarray, C in 1..4
        Samples as stored; uint8, uint16 or float.
    channel : {"luminance", "r", "g", "b", "a"}, keyword-only
        ``"luminance"``: grey images give their grey value (their alpha is ignored, as
        ggsample09 does); colour images give R where R = G = B everywhere, else
        Rec. 709 luma :math:`0.2126 R + 0.7152 G + 0.0722 B`. ``"r"``, ``"g"``,
        ``"b"``: that channel (a grey image's grey value counts as each). ``"a"``: the
        alpha channel.

    Returns
    -------
    (H, W) ndarray
        A single channel keeps its dtype (uint8 / uint16 samples, exactly). Luma is
        float32: in [0, 1] for integer samples (divided by the full-scale value), as
        computed for float samples.

    Raises
    ------
    ValueError
        An unknown channel, or ``"a"`` for an image without alpha.
    """
    pixels = _check_pixels(pixels)
    name = channel.lower() if isinstance(channel, str) else channel
    if name not in HEIGHT_CHANNELS:
        raise ValueError(f"unknown height channel {channel!r} (expected {', '.join(HEIGHT_CHANNELS)})")
    have = pixels.shape[2]
    if name == "a":
        alpha = alpha_samples(pixels)
        if alpha is None:
            raise ValueError(f"the image has no alpha channel ({have} channel(s))")
        return alpha
    if have <= 2:
        return pixels[..., 0]
    if name != "luminance":
        return pixels[..., "rgb".index(name)]
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    if np.array_equal(red, green) and np.array_equal(green, blue):
        return red
    luma = REC709_LUMA[0] * red + REC709_LUMA[1] * green + REC709_LUMA[2] * blue
    if pixels.dtype.kind == "f":
        return luma.astype(np.float32)
    # The weights sum to 1 only up to rounding; white must not exceed 1.
    return np.clip(luma / np.iinfo(pixels.dtype).max, 0.0, 1.0).astype(np.float32)


def alpha_samples(pixels: np.ndarray) -> np.ndarray | None:
    """The alpha channel of LA / RGBA samples (as stored), or None when there is none."""
    pixels = _check_pixels(pixels)
    if pixels.shape[2] in (2, 4):
        return pixels[..., -1]
    return None
