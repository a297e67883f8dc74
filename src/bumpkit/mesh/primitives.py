"""Built-in shapes with normals, texture coordinates and counter-clockwise front faces.

Every shape follows the ggsample09 sphere's conventions (docs/lecture/10-ggsample09.md): seen from
outside with +y up, the texture reads upright: s grows to the right and t grows
downwards (t = 0 is the top row of the image). Each is a grid of quads, and quad
``(row, col)`` with corners ``a`` (top left), ``b`` (top right), ``c`` (bottom left) and
``d`` (bottom right) becomes the triangles ``(a, d, b)`` and ``(a, c, d)``, the sphere's
order. Every shape has a resolution parameter.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.sphere import ggsample09_sphere
from bumpkit.mesh.validate import validate_mesh

__all__ = ["cube", "cylinder", "ggsample09_sphere", "plane", "torus"]


def _grid_indices(rows: int, cols: int, start: int = 0) -> np.ndarray:
    """Triangles of a (rows+1) x (cols+1) vertex grid stored row by row (row = t, column = s)."""
    width = cols + 1
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (start + r * width + c).reshape(-1)
    b, cc, d = a + 1, a + width, a + width + 1
    return np.stack([np.stack([a, d, b], axis=-1), np.stack([a, cc, d], axis=-1)], axis=1).reshape(-1, 3)


def _grid_st(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    t, s = np.meshgrid(np.arange(rows + 1) / rows, np.arange(cols + 1) / cols, indexing="ij")
    return s.reshape(-1), t.reshape(-1)


def _mesh(name: str, positions, normals, uvs, indices) -> Mesh:
    """The shape as a Mesh, held to the rules every mesh obeys (:mod:`bumpkit.mesh.validate`:
    a size of 0 or NaN is refused here as it would be in a file)."""
    mesh = Mesh(
        positions=np.ascontiguousarray(positions, dtype=np.float32),
        normals=np.ascontiguousarray(normals, dtype=np.float32),
        uvs=np.ascontiguousarray(uvs, dtype=np.float32),
        indices=np.ascontiguousarray(indices, dtype=np.uint32),
        name=name,
    )
    validate_mesh(mesh)
    return mesh


def _check(name: str, **counts: int) -> None:
    for what, (value, least) in counts.items():
        if int(value) != value or value < least:
            raise ValueError(f"{name}: {what} must be an integer >= {least}, got {value!r}")


def plane(size: tuple[float, float] = (2.0, 2.0), segments: tuple[int, int] = (1, 1)) -> Mesh:
    """A rectangle in the xy plane, centred on the origin, facing +z.

    ``segments = (columns, rows)`` quads. Vertex ``(s, t)`` is at
    ``x = (s - 1/2) w``, ``y = (1/2 - t) h``, normal (0, 0, 1); so s runs along +x and
    t = 0 is the top edge (y = h/2). Tangent dP/ds = +x, and the image's up is +y.
    """
    cols, rows = segments
    _check("plane", columns=(cols, 1), rows=(rows, 1))
    w, h = size
    s, t = _grid_st(rows, cols)
    positions = np.stack([(s - 0.5) * w, (0.5 - t) * h, np.zeros_like(s)], axis=-1)
    normals = np.broadcast_to([0.0, 0.0, 1.0], positions.shape)
    return _mesh(f"plane-{cols}x{rows}", positions, normals, np.stack([s, t], axis=-1), _grid_indices(rows, cols))


# (normal, right, up) of each cube face, seen from outside: right x up = normal.
_CUBE_FACES = (
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),    # +z front
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),   # +x right
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),  # -z back
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),   # -x left
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),   # +y top (image up = -z)
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),   # -y bottom (image up = +z)
)


def cube(size: float = 2.0, segments: int = 1) -> Mesh:
    """An axis-aligned cube centred on the origin; each face has its own full [0, 1]² UVs.

    Faces in order +z, +x, -z, -x, +y, -y, each ``segments x segments`` quads with
    ``(segments + 1)²`` vertices of its own (so normals and UVs are per face). On the side
    faces the image's up is +y; on the top face it is -z, on the bottom face +z.
    """
    _check("cube", segments=(segments, 1))
    half = size / 2.0
    s, t = _grid_st(segments, segments)
    per_face = len(s)
    positions, normals, uvs, indices = [], [], [], []
    for k, (n, right, up) in enumerate(_CUBE_FACES):
        n, right, up = (np.array(v, dtype=np.float64) for v in (n, right, up))
        p = half * (n + np.outer(2 * s - 1, right) + np.outer(1 - 2 * t, up))
        positions.append(p)
        normals.append(np.broadcast_to(n, p.shape))
        uvs.append(np.stack([s, t], axis=-1))
        indices.append(_grid_indices(segments, segments, start=k * per_face))
    return _mesh(f"cube-{segments}", np.concatenate(positions), np.concatenate(normals),
                 np.concatenate(uvs), np.concatenate(indices))


def torus(major_radius: float = 1.0, minor_radius: float = 0.35, segments: int = 64, tube_segments: int = 32) -> Mesh:
    """A ring around the y axis.

    For ``s = i / segments``, ``t = j / tube_segments``: ``θ = -2π s`` (the sphere's
    longitude), ``φ = π/2 - 2π t`` (t = 0 on top of the tube, 1/4 on the outer equator,
    1/2 underneath, 3/4 inside). Normal ``(cos φ cos θ, sin φ, cos φ sin θ)``, position
    ``R (cos θ, 0, sin θ) + r · normal``.
    """
    _check("torus", segments=(segments, 3), tube_segments=(tube_segments, 3))
    if not 0 < minor_radius < major_radius:
        raise ValueError(f"torus: need 0 < minor_radius < major_radius, got {minor_radius}, {major_radius}")
    s, t = _grid_st(tube_segments, segments)
    theta = -2.0 * math.pi * s
    phi = 0.5 * math.pi - 2.0 * math.pi * t
    n = np.stack([np.cos(phi) * np.cos(theta), np.sin(phi), np.cos(phi) * np.sin(theta)], axis=-1)
    ring = np.stack([np.cos(theta), np.zeros_like(theta), np.sin(theta)], axis=-1)
    positions = major_radius * ring + minor_radius * n
    return _mesh(f"torus-{segments}x{tube_segments}", positions, n, np.stack([s, t], axis=-1),
                 _grid_indices(tube_segments, segments))


def cylinder(radius: float = 1.0, height: float = 2.0, segments: int = 64, stacks: int = 1, caps: bool = True) -> Mesh:
    """A cylinder along y, centred on the origin, optionally with flat caps.

    Side: ``θ = -2π s`` as on the sphere, ``y = (1/2 - t) h``, normal ``(cos θ, 0, sin θ)``.
    Caps (own vertices, normals ±y): a fan around a centre vertex, UVs from a planar
    projection, ``s = 1/2 + x / 2r``; ``t = 1/2 + z / 2r`` on top (image up = -z) and
    ``1/2 - z / 2r`` underneath (image up = +z), like the cube's top and bottom.
    """
    _check("cylinder", segments=(segments, 3), stacks=(stacks, 1))
    s, t = _grid_st(stacks, segments)
    theta = -2.0 * math.pi * s
    n = np.stack([np.cos(theta), np.zeros_like(theta), np.sin(theta)], axis=-1)
    positions = [radius * n + np.outer(0.5 - t, [0.0, height, 0.0])]
    normals = [n]
    uvs = [np.stack([s, t], axis=-1)]
    indices = [_grid_indices(stacks, segments)]
    start = len(s)
    if caps:
        angle = -2.0 * np.pi * np.arange(segments) / segments
        x, z = np.cos(angle), np.sin(angle)
        for sign in (1.0, -1.0):
            ring = np.stack([radius * x, np.full_like(x, sign * height / 2), radius * z], axis=-1)
            centre = np.array([[0.0, sign * height / 2, 0.0]])
            positions.append(np.concatenate([centre, ring]))
            normals.append(np.broadcast_to([0.0, sign, 0.0], (segments + 1, 3)))
            uv_ring = np.stack([0.5 + x / 2, 0.5 + sign * z / 2], axis=-1)
            uvs.append(np.concatenate([[[0.5, 0.5]], uv_ring]))
            k = np.arange(segments)
            a, b = start + 1 + k, start + 1 + (k + 1) % segments
            # the ring runs counter-clockwise seen from +y, so the top fan is
            # (centre, a, b) and the bottom one, seen from -y, (centre, b, a)
            fan = np.stack([np.full_like(k, start), a, b] if sign > 0 else [np.full_like(k, start), b, a], axis=-1)
            indices.append(fan)
            start += segments + 1
    return _mesh(f"cylinder-{segments}x{stacks}", np.concatenate(positions), np.concatenate(normals),
                 np.concatenate(uvs), np.concatenate(indices))
