"""Scenes, cameras, lighting and the Renderer that turns them into pixels.

The names below are imported on first use, so that importing this package does not
pull in numpy or OpenGL.
"""

__all__ = ["Camera", "Lighting", "Picture", "Renderer", "Scene", "SurfaceMaps", "builtin_maps", "ggsample09_scene"]

_HOMES = {"Camera": "camera", "Lighting": "material", "Picture": "picture", "Renderer": "renderer", "Scene": "scene",
          "SurfaceMaps": "scene", "builtin_maps": "scene", "ggsample09_scene": "scene"}


def __getattr__(name: str):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'bumpkit.render' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(f"bumpkit.render.{home}"), name)
