"""Scenes, cameras, lighting and the Renderer that turns them into pixels."""

from bumpkit.render.camera import Camera
from bumpkit.render.material import Lighting
from bumpkit.render.renderer import Renderer
from bumpkit.render.scene import Scene, SurfaceMaps, builtin_maps, ggsample09_scene

__all__ = ["Camera", "Lighting", "Renderer", "Scene", "SurfaceMaps", "builtin_maps", "ggsample09_scene"]
