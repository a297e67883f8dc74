"""Map baking in plain numpy: arrays in, arrays out, no OpenGL.

* :func:`height_to_normal` — the ggsample09 normal map (numba fast path, bit-identical to
  :func:`height_to_normal_reference`).
* :func:`encode_unorm8` / :func:`decode_unorm8` — normal maps to and from 8-bit RGBA.

Inside bumpkit a map is float32; encoding to 8 bits happens only at the edges (files and
8-bit textures).
"""

from bumpkit.maps.encoding import decode_unorm8, encode_unorm8
from bumpkit.maps.ggsample09 import (
    DEFAULT_NZ,
    accelerated_available,
    height_to_normal,
    height_to_normal_reference,
    warm_up,
)

__all__ = [
    "DEFAULT_NZ",
    "accelerated_available",
    "decode_unorm8",
    "encode_unorm8",
    "height_to_normal",
    "height_to_normal_reference",
    "warm_up",
]
