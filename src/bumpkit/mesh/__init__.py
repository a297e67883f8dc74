"""Meshes: the vertex data bumpkit draws, the shapes it builds itself, model files and
tangent frames."""

from bumpkit.mesh.load import MODEL_SUFFIXES, load_model
from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.model import MaterialDesc, Model, TextureRef
from bumpkit.mesh.primitives import cube, cylinder, plane, torus
from bumpkit.mesh.sphere import ggsample09_sphere
from bumpkit.mesh.tangents import ensure_tangents, generate_tangents
from bumpkit.mesh.validate import validate_mesh

__all__ = [
    "Mesh",
    "ggsample09_sphere",
    "MODEL_SUFFIXES",
    "MaterialDesc",
    "Model",
    "TextureRef",
    "cube",
    "cylinder",
    "ensure_tangents",
    "generate_tangents",
    "load_model",
    "plane",
    "torus",
    "validate_mesh",
]
