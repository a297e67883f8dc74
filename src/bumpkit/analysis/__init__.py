"""Ground truth for the parallax family (techniques.md §6-§9): where a view ray really
meets a height field, whether that point sees the light, and what the picture of the
truly displaced surface looks like, computed in numpy/numba with no OpenGL; plus the
metrics (PSNR, hit-texel error) the accuracy report compares each technique by.

The height model is the shaders' (``shaders/chunks/height_field.glsl``): the surface point
of texture coordinate uv lies ``e = scale * h(uv) + bias`` texture units above the
polygon, h bilinear between texel centres with wrap-around (GL_REPEAT, mip level 0).
"""

from bumpkit.analysis.height_field import HeightField, bilinear
from bumpkit.analysis.hit_uv import decode_hit_uv
from bumpkit.analysis.metrics import psnr, uv_error_texels
from bumpkit.analysis.plane_view import PlaneView, plane_view
from bumpkit.analysis.reference import reference_image
from bumpkit.analysis.trace import shadowed, trace

__all__ = [
    "HeightField", "PlaneView", "bilinear", "decode_hit_uv", "plane_view", "psnr", "reference_image", "shadowed",
    "trace", "uv_error_texels",
]
