r"""Per-pixel view geometry of a flat rectangular mesh, as the renderer rasterises it.

For each pixel centre (row 0 = top) the eye-space ray ``d`` through it, where it crosses
the mesh's plane, the texture coordinate ``uv0`` there (the mesh's uv is affine on a
flat mesh), whether that lies on the mesh, and the tangent frame of the per-pixel
(``USE_VERTEX_TANGENT``) path: t from the mesh's tangent, ``b = w n x t``, so that the
tangent-space view vector ``v = (t, b, n)^T (-d)`` is exactly the one the shaders march
along.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.render.camera import normal_matrix


@dataclass(frozen=True)
class PlaneView:
    covered: np.ndarray        # (H, W) bool: the pixel centre sees the mesh
    uv0: np.ndarray            # (H, W, 2) texture coordinate where the ray crosses the plane
    direction: np.ndarray      # (H, W, 3) unit eye-space ray from the eye
    position_eye: np.ndarray   # (H, W, 3) the crossing point, eye space
    view_ts: np.ndarray        # (H, W, 3) unit vector to the eye, tangent space
    frame: np.ndarray          # (3, 3) rows t, b, n (unit, eye space)
    world_per_uv: float        # eye-space length of one texture unit (uniform on the plane)


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def plane_view(scene, size: tuple[int, int], phase: float = 0.0) -> PlaneView:
    """The view geometry of ``scene.mesh`` (a flat rectangle with mesh tangents) at ``phase``."""
    mesh = scene.mesh
    if mesh.tangents is None:
        raise ValueError(f"{mesh.name}: the reference needs a mesh with tangents (the per-pixel frame)")
    width, height = size
    model_view = scene.camera.view() @ scene.model(phase)
    positions = np.c_[np.asarray(mesh.positions, np.float64), np.ones(mesh.vertex_count)] @ model_view.T
    positions = positions[:, :3]
    uvs = np.asarray(mesh.uvs, np.float64)

    # affine map uv -> eye position from the first triangle: p = origin + du * u + dv * v
    a, b, c = np.asarray(mesh.indices[0], np.intp)
    duv = np.array([uvs[b] - uvs[a], uvs[c] - uvs[a]])
    dp = np.array([positions[b] - positions[a], positions[c] - positions[a]])
    dp_duv = np.linalg.solve(duv, dp)  # rows dP/du, dP/dv
    origin = positions[a] - uvs[a] @ dp_duv
    plane_normal = _normalize(np.cross(dp[0], dp[1]))
    mesh_normal = (normal_matrix(model_view) @ np.r_[np.asarray(mesh.normals[0], np.float64), 0.0])[:3]
    n = _normalize(mesh_normal)
    if np.dot(plane_normal, n) < 0:
        plane_normal = -plane_normal
    t = np.asarray(mesh.tangents[0], np.float64)
    tangent = model_view[:3, :3] @ t[:3]
    tangent = _normalize(tangent - n * np.dot(n, tangent))
    bitangent = t[3] * np.cross(n, tangent)
    frame = np.array([tangent, bitangent, n])

    projection = scene.camera.projection(width / height)
    px, py = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    ndc = np.stack([px / width * 2.0 - 1.0, 1.0 - py / height * 2.0, -np.ones_like(px), np.ones_like(px)], axis=-1)
    near = ndc @ np.linalg.inv(projection).T
    direction = _normalize(near[..., :3] / near[..., 3:4])
    denom = direction @ plane_normal
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = np.dot(origin, plane_normal) / denom
    point = direction * distance[..., None]
    # uv from the point: solve (point - origin) = u dP/du + v dP/dv in the plane's basis
    gram = dp_duv @ dp_duv.T
    uv0 = np.linalg.solve(gram, ((point - origin) @ dp_duv.T)[..., None])[..., 0]
    lo, hi = uvs.min(axis=0), uvs.max(axis=0)
    covered = (distance > 0) & np.all((uv0 >= lo) & (uv0 <= hi), axis=-1) & (np.abs(denom) > 1e-9)
    view_ts = _normalize(-direction @ frame.T)
    world_per_uv = float(np.sqrt(np.linalg.norm(dp_duv[0]) * np.linalg.norm(dp_duv[1])))
    return PlaneView(covered=covered, uv0=uv0, direction=direction, position_eye=point, view_ts=view_ts, frame=frame,
                     world_per_uv=world_per_uv)
