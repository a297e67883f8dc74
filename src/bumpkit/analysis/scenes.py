"""The accuracy scene: a square plane of known size under the ggsample09 camera, turned
away from the eye about x by a known angle, with an exact tangent frame."""

from __future__ import annotations

import math

import numpy as np

from bumpkit.mesh import Mesh
from bumpkit.render.scene import Scene

PLANE_SIZE = 2.2
"""Side of the plane in world units; its texture spans [0, 1], so one texture unit is
2.2 world units (what displacement's object-space scale must be multiplied by)."""


def tangent_plane(size: float = PLANE_SIZE, segments: int = 1) -> Mesh:
    """A ``size`` square in z = 0 facing +z, ``segments`` x ``segments`` quads, uv (0, 0)
    at the top left, tangent +x with w = +1 (the bitangent +y points up the image)."""
    if int(segments) != segments or segments < 1:
        raise ValueError(f"segments must be an integer >= 1, got {segments!r}")
    k = np.arange(segments + 1) / segments
    t, s = np.meshgrid(k, k, indexing="ij")
    s, t = s.ravel(), t.ravel()
    positions = np.stack([(s - 0.5) * size, (0.5 - t) * size, np.zeros_like(s)], axis=-1)
    width = segments + 1
    r, c = np.meshgrid(np.arange(segments), np.arange(segments), indexing="ij")
    a = (r * width + c).ravel()
    indices = np.concatenate([np.stack([a, a + width + 1, a + 1], -1), np.stack([a, a + width, a + width + 1], -1)])
    n = len(s)
    return Mesh(
        positions=positions.astype(np.float32),
        normals=np.tile(np.float32([0, 0, 1]), (n, 1)),
        uvs=np.stack([s, t], -1).astype(np.float32),
        indices=indices.astype(np.uint32),
        tangents=np.tile(np.float32([1, 0, 0, 1]), (n, 1)),
        name=f"tangent-plane-{segments}",
    )


def tilt_about_x(degrees: float) -> tuple:
    """Model matrix turning the plane's top away from the eye by ``degrees``: the angle
    between its normal and the direction to the eye at its centre."""
    a = -math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    m = np.identity(4)
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, -s, s, c
    return tuple(m.ravel())


LIGHT_ELEVATION = 35.0
"""The accuracy scene's light: 35 degrees above the plane, from its upper left, whatever
the view angle, so that the height field casts shadows at every angle."""


def light_towards(model: np.ndarray, elevation_degrees: float = LIGHT_ELEVATION, azimuth_degrees: float = 135.0) -> tuple:
    """The eye-space direction of a light at ``elevation`` above the plane of a model
    whose tangent frame is its x, y, z axes (the eye's view is the identity here: the
    ggsample09 camera looks down -z from the origin side)."""
    el, az = math.radians(elevation_degrees), math.radians(azimuth_degrees)
    local = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return tuple(float(c) for c in np.asarray(model)[:3, :3] @ local)


def accuracy_scene(maps, degrees: float, *, segments: int = 1, light_eye=None) -> Scene:
    """The plane with ``maps`` seen at ``degrees`` from its normal, standing still, lit
    by :func:`light_towards` unless ``light_eye`` is given."""
    model = tilt_about_x(degrees)
    if light_eye is None:
        light_eye = light_towards(np.asarray(model).reshape(4, 4))
    return Scene(mesh=tangent_plane(segments=segments), maps=maps, turns_per_cycle=0.0, base_model=model,
                 light_eye=tuple(light_eye))
