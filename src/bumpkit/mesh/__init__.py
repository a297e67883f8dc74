"""Meshes: the vertex data bumpkit draws, and the shapes it builds itself."""

from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.sphere import ggsample09_sphere

__all__ = ["Mesh", "ggsample09_sphere"]
