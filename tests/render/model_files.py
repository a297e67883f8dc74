"""Small glTF models for render tests, made here so that loading them costs nothing."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bumpkit.mesh.primitives import torus

from ..mesh.gltf_builder import GltfBuilder


def bumps_normal_map(size: int = 32, cells: int = 4) -> np.ndarray:
    """RGB8 tangent-space normal map (+Y up) of a grid of round bumps."""
    s = (np.arange(size) + 0.5) / size
    x, y = np.meshgrid(s, s)
    u, v = np.sin(2 * math.pi * cells * x), np.sin(2 * math.pi * cells * y)
    n = np.stack([-0.6 * np.cos(2 * math.pi * cells * x) * v, 0.6 * u * np.cos(2 * math.pi * cells * y), np.ones_like(x)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.round((n * 0.5 + 0.5) * 255).astype(np.uint8)


def write_torus(path: Path, *, metallic: float = 0.0, roughness: float = 0.5, base=(0.8, 0.55, 0.3, 1.0),
                normal_map: bool = True, metallic_roughness=None) -> Path:
    """A torus (24 x 12) facing +z, one metallic-roughness material with a small normal map
    and optionally a constant metallic-roughness texture ``(r, g, b)`` bytes."""
    mesh = torus(segments=24, tube_segments=12)
    b = GltfBuilder()
    pbr = {"baseColorFactor": list(base), "metallicFactor": metallic, "roughnessFactor": roughness}
    if metallic_roughness is not None:
        mr = np.broadcast_to(np.uint8(metallic_roughness), (4, 4, 3)).copy()
        pbr["metallicRoughnessTexture"] = {"index": b.texture(b.png_image(mr))}
    material = {"pbrMetallicRoughness": pbr}
    if normal_map:
        material["normalTexture"] = {"index": b.texture(b.png_image(bumps_normal_map()))}
    index = b.material(name="torus", **material)
    attributes = {"POSITION": mesh.positions, "NORMAL": mesh.normals, "TEXCOORD_0": mesh.uvs}
    half = math.sqrt(0.5)
    b.node(mesh=b.mesh(attributes, indices=mesh.indices.reshape(-1).astype(np.uint32), material=index, name="torus"),
           rotation=[half, 0.0, 0.0, half])  # the ring stands up, facing +z
    return b.write_glb(path)
