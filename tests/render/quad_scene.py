"""A camera-facing quad with constant maps, and the numpy model of its pixels.

The quad lies in the model's z = 0 plane, 5 units in front of the ggsample09 camera,
so its tangent frame is the identity and l, h are known per vertex exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.mesh import Mesh
from bumpkit.render import Scene, SurfaceMaps
from bumpkit.render.material import Lighting

from .lighting_model import blinn_phong, normalize, sphere_basis

SIZE = (160, 120)
HALF = 0.6
CORNERS = np.array([[-HALF, HALF], [-HALF, -HALF], [HALF, -HALF], [HALF, HALF]])


def quad(half: float = HALF) -> Mesh:
    """A square in the z = 0 plane facing +z (the camera), uv (0,0) at the top-left."""
    p = np.array([[-half, half, 0], [-half, -half, 0], [half, -half, 0], [half, half, 0]], np.float32)
    uv = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], np.float32)
    n = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
    return Mesh(positions=p, normals=n, uvs=uv, indices=np.array([[0, 1, 2], [0, 2, 3]], np.uint32), name="quad")


def constant_maps(rgba, height, **extra) -> SurfaceMaps:
    color = np.broadcast_to(np.asarray(rgba, np.float32), (16, 16, 4)).copy()
    if np.isscalar(height):
        height = np.full((16, 16), height, np.float32)
    return SurfaceMaps(color=color, height=np.asarray(height, np.float32), **extra)


def pixel_ray(px, py, scene: Scene, size):
    """Eye-space direction through the centre of pixel (px, py) (row 0 = top)."""
    w, h = size
    ndc = np.array([(px + 0.5) / w * 2 - 1, 1 - (py + 0.5) / h * 2])
    f = 1.0 / np.tan(scene.camera.fovy / 2)
    return normalize([ndc[0] * (w / h) / f, ndc[1] / f, -1.0])


@dataclass
class QuadPixel:
    """What the vertex stage gives the pixel: l (constant on the quad), the three vertices'
    h, v and positions, the barycentric weights, and the texture coordinate."""

    l: np.ndarray
    hs: list
    weights: np.ndarray
    uv: np.ndarray

    def h(self) -> np.ndarray:
        return normalize(sum(w * hv for w, hv in zip(self.weights, self.hs)))


def quad_pixel(scene: Scene, px, py, size=SIZE) -> QuadPixel:
    d = pixel_ray(px, py, scene, size)
    hit = d * (-5.0 / d[2])  # the quad is the plane z = -5 in eye space
    light = np.asarray(scene.light_eye, np.float64)
    m = sphere_basis([0, 0, 1])  # identity: t = x, b = y, n = z
    l = normalize(m @ light)
    p2 = hit[:2]
    idx = [0, 1, 2]
    a, c = CORNERS[0], CORNERS[2]
    edge, rel = c - a, p2 - a
    if edge[0] * rel[1] - edge[1] * rel[0] > 0:  # the diagonal from corner 0 to corner 2
        idx = [0, 2, 3]
    tri = CORNERS[idx]
    weights = np.linalg.solve(np.vstack([tri.T, np.ones(3)]), [p2[0], p2[1], 1.0])
    verts = np.column_stack([tri, np.full(3, -5.0)])
    hs = [normalize(l + (-(m @ normalize(v)))) for v in verts]
    uv = np.array([(p2[0] + HALF) / (2 * HALF), (HALF - p2[1]) / (2 * HALF)])
    return QuadPixel(l, hs, weights, uv)


def quad_expected(scene: Scene, px, py, albedo, normal_ts, mask, *, lighting: Lighting | None = None, size=SIZE):
    """Numpy model of the quad's pixel: l and h per vertex, interpolated, normalised."""
    q = quad_pixel(scene, px, py, size)
    return blinn_phong(albedo, normal_ts, q.l, q.h(), mask, lighting or scene.lighting)
