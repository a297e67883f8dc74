"""Map baking in plain numpy: arrays in, arrays out, no OpenGL.

* :func:`ggsample09_normal_map` (older name :func:`height_to_normal`) — the ggsample09
  program's own normal map, y down (numba fast path, bit-identical to
  :func:`height_to_normal_reference`); only the ggsample09 techniques and homework mode use it.
* :func:`normal_from_height` — every other normal map bumpkit makes: +Y up by default.
* :func:`encode_unorm8` / :func:`decode_unorm8` — normal maps to and from 8-bit RGBA.

Inside bumpkit a map is float32; encoding to 8 bits happens only at the edges (files and
8-bit textures).
"""

from bumpkit.maps.encoding import decode_unorm8, encode_unorm8
from bumpkit.maps.ggsample09 import (
    DEFAULT_NZ,
    accelerated_available,
    ggsample09_normal_map,
    height_to_normal,
    height_to_normal_reference,
    warm_up,
)

__all__ = [
    "DEFAULT_NZ",
    "accelerated_available",
    "decode_unorm8",
    "encode_unorm8",
    "ggsample09_normal_map",
    "height_to_normal",
    "height_to_normal_reference",
    "warm_up",
]

# --- the map baking toolkit (conventions in bumpkit.maps.conventions) ------------------

from bumpkit.maps.blinn_offsets import blinn_offsets, offsets_to_normals
from bumpkit.maps.conventions import (
    BORDERS,
    DEFAULT_STRENGTH,
    Y_CONVENTIONS,
    nz_to_strength,
    strength_to_nz,
)
from bumpkit.maps.cube_map import (
    FACE_NAMES,
    cross_image,
    cube_face_directions,
    normalization_cube_map,
)
from bumpkit.maps.filters import gaussian_blur
from bumpkit.maps.height_from_normal import (
    NormalMapWarning,
    height_from_normal,
    not_unit_fraction,
    rescale_to_unit,
    slopes_from_normals,
)
from bumpkit.maps.kernels import KERNELS, METHODS, GradientKernel
from bumpkit.maps.mips import mip_sizes, normal_mip_chain, toksvig_factor
from bumpkit.maps.normal_from_height import ALPHA_POLICIES, MATERIAL_NORMAL_MAPS, material_normal_map, normal_from_height
from bumpkit.maps.sources import HEIGHT_CHANNELS, alpha_samples, height_from_pixels
from bumpkit.maps.unorm import decode_map, encode_map
from bumpkit.maps.y_convention import YConventionEvidence, guess_y_convention

__all__ += [
    "ALPHA_POLICIES",
    "BORDERS",
    "DEFAULT_STRENGTH",
    "FACE_NAMES",
    "HEIGHT_CHANNELS",
    "KERNELS",
    "MATERIAL_NORMAL_MAPS",
    "METHODS",
    "GradientKernel",
    "NormalMapWarning",
    "Y_CONVENTIONS",
    "YConventionEvidence",
    "alpha_samples",
    "blinn_offsets",
    "cross_image",
    "cube_face_directions",
    "decode_map",
    "encode_map",
    "gaussian_blur",
    "guess_y_convention",
    "height_from_normal",
    "height_from_pixels",
    "material_normal_map",
    "mip_sizes",
    "normal_from_height",
    "normal_mip_chain",
    "normalization_cube_map",
    "not_unit_fraction",
    "nz_to_strength",
    "offsets_to_normals",
    "rescale_to_unit",
    "slopes_from_normals",
    "strength_to_nz",
    "toksvig_factor",
]
