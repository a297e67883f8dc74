"""Ground truth for the parallax family (docs/lecture/index.md#beyond-bump-mapping, §6-§9): where a view ray really
meets a height field, whether that point sees the light, and what the picture of the
truly displaced surface looks like, computed in numpy/numba with no OpenGL; plus the
metrics (PSNR, hit-texel error) the accuracy report compares each technique by.

The height model is the shaders' (``shaders/chunks/height_field.glsl``): the surface point
of texture coordinate uv lies ``e = scale * h(uv) + bias`` texture units above the
polygon, h bilinear between texel centres with wrap-around (GL_REPEAT, mip level 0).

The ray tracer needs numba (the ``fast`` or ``atlas`` extra); the names are imported on
first use, so that the metrics work without it.
"""

_HOMES = {"HeightField": "height_field", "bilinear": "height_field", "decode_hit_uv": "hit_uv", "psnr": "metrics",
          "uv_error_texels": "metrics", "PlaneView": "plane_view", "plane_view": "plane_view",
          "reference_image": "reference", "shadowed": "tracer", "trace": "tracer"}

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'bumpkit.analysis' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(f"bumpkit.analysis.{home}"), name)
