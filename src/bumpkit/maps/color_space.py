r"""sRGB encoding and the tone mappers of the glTF core, in numpy (the shaders'
``shaders/common/color.glsl`` computes the same; docs/reference/lighting.md#colour).

* :func:`srgb_decode` / :func:`srgb_encode`: the sRGB transfer function (IEC 61966-2-1),
  exactly, not a 2.2 power:

  .. math::

      \mathrm{linear}(c) = \begin{cases} c / 12.92 & c \le 0.04045 \\
      ((c + 0.055) / 1.055)^{2.4} & \text{otherwise} \end{cases}

* :func:`aces_filmic`: Stephen Hill's fit of the ACES reference rendering and output
  transforms (sRGB -> AP1 -> RRT+ODT fit -> sRGB, then clamped), as the Khronos glTF
  sample viewer's "ACES Filmic (Hill)".
* :func:`pbr_neutral`: Khronos PBR Neutral (2024): identity below 0.76 apart from a small
  offset in the darks, a soft shoulder above, desaturation as it compresses, so base colours
  under unit light stay what they are.

Arrays in, arrays out (float64 inside), channels last.
"""

from __future__ import annotations

import numpy as np

from bumpkit.validation import TONE_MAPS  # noqa: F401 - the tone maps, one definition (light to import)

REC709_LUMA = (0.2126, 0.7152, 0.0722)
"""Rec. 709 luma weights of R, G, B (``Y = 0.2126 R + 0.7152 G + 0.0722 B``): a height map
read from a colour picture, an MTL bump map, the atlas's SSIM (docs/conventions.md)."""

_ACES_INPUT = np.array([[0.59719, 0.35458, 0.04823],
                        [0.07600, 0.90834, 0.01566],
                        [0.02840, 0.13383, 0.83777]])
_ACES_OUTPUT = np.array([[1.60475, -0.53108, -0.07367],
                         [-0.10208, 1.10813, -0.00605],
                         [-0.00327, -0.07276, 1.07602]])


def srgb_decode(encoded) -> np.ndarray:
    """sRGB-encoded values in [0, 1] -> linear light, float32 (alpha is not colour: pass RGB)."""
    c = np.asarray(encoded, dtype=np.float64)
    out = np.where(c <= 0.04045, c / 12.92, ((np.maximum(c, 0.04045) + 0.055) / 1.055) ** 2.4)
    return out.astype(np.float32)


def srgb_encode(linear) -> np.ndarray:
    """Linear light -> sRGB-encoded values, clamped to [0, 1] first."""
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.maximum(c, 0.0031308) ** (1.0 / 2.4) - 0.055)


def aces_filmic(linear) -> np.ndarray:
    """Hill's ACES fit: v = M_in c; (v (v + 0.0245786) - 0.000090537) / (v (0.983729 v + 0.432951) + 0.238081); M_out; clamp."""
    v = np.asarray(linear, dtype=np.float64) @ _ACES_INPUT.T
    v = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081)
    return np.clip(v @ _ACES_OUTPUT.T, 0.0, 1.0)


def pbr_neutral(linear) -> np.ndarray:
    """Khronos PBR Neutral, per pixel (channels last)."""
    c = np.array(linear, dtype=np.float64, copy=True)
    start, desaturation = 0.8 - 0.04, 0.15
    x = c.min(axis=-1, keepdims=True)
    c -= np.where(x < 0.08, x - 6.25 * x * x, 0.04)
    peak = c.max(axis=-1, keepdims=True)
    d = 1.0 - start
    new_peak = 1.0 - d * d / (peak + d - start)
    compressed = c * new_peak / np.where(peak > 0, peak, 1.0)
    g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0)
    compressed = compressed * (1.0 - g) + new_peak * g
    return np.where(peak < start, c, compressed)


def display(linear, tone_map: str = "neutral") -> np.ndarray:
    """What the glTF core writes for a linear radiance: tone mapped, then sRGB-encoded."""
    if tone_map == "aces":
        linear = aces_filmic(linear)
    elif tone_map == "neutral":
        linear = pbr_neutral(linear)
    elif tone_map != "none":
        raise ValueError(f"tone map {tone_map!r}: choose from {', '.join(TONE_MAPS)}")
    return srgb_encode(linear)
