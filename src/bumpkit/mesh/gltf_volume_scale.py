"""``KHR_materials_volume``'s thickness under a node's scale. The thickness is given in the
mesh's own units, and bumpkit bakes node transforms into world-space vertices, so the
scale is carried into the material instead: a primitive drawn by a node whose world matrix
``M`` scales it draws with a copy of its material whose thickness is

    thickness · s,   s = (|M e_x| + |M e_y| + |M e_z|) / 3

the mean length of ``M``'s first three columns. The Khronos Sample Viewer scales its
refracted ray ``normalize(r) · thickness`` by those lengths per axis; for a uniform scale
that is exactly ``s`` times longer, and bumpkit, with one thickness per draw, takes their
mean for a non-uniform one. A skinned mesh is placed by its joints, not its node: its
thickness is left as the file gives it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np


def volume_scale(world: np.ndarray) -> float:
    """``s`` of the module's formula for the world matrix ``world`` (4×4)."""
    return float(np.mean(np.linalg.norm(np.asarray(world, np.float64)[:3, :3], axis=0)))


def scaled_volume_material(materials: list, index: int, world: np.ndarray, made: dict) -> int:
    """The index of material ``index`` as drawn under ``world``: its own where it has no
    volume or ``s`` is 1, else a copy with its thickness times ``s``, appended to
    ``materials`` once per (material, s) (``made`` remembers them)."""
    layers = materials[index].layers
    scale = volume_scale(world)
    if layers.thickness <= 0.0 or abs(scale - 1.0) < 1e-12:
        return index
    key = (index, scale)
    if key not in made:
        materials.append(replace(materials[index], layers=replace(layers, thickness=layers.thickness * scale)))
        made[key] = len(materials) - 1
    return made[key]
