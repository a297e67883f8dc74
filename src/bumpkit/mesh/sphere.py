"""The ggsample09 sphere, vertex for vertex and index for index (techniques.md §10)."""

from __future__ import annotations

import numpy as np

from bumpkit.mesh.mesh import Mesh


def ggsample09_sphere(slices: int = 64, stacks: int = 32, radius: float = 1.0) -> Mesh:
    """The homework program's sphere.

    For stack ``j = 0..stacks`` and slice ``i = 0..slices``:

    .. math::
        t = j / stacks,\\ \\phi = \\pi t,\\ y = \\cos\\phi,\\ r = \\sin\\phi,\\
        s = i / slices,\\ \\theta = -2\\pi s,\\ x = r\\cos\\theta,\\ z = r\\sin\\theta

    position = radius * (x, y, z), normal = (x, y, z), texcoord = (s, t); so t = 0 is the
    north pole (y = +1) and the seam is at s = 0 / 1. For the quad at (j, i) with
    ``k = (slices + 1) j + i`` the triangles are ``(k, k + slices + 2, k + 1)`` and
    ``(k, k + slices + 1, k + slices + 2)``, counter-clockwise seen from outside.
    """
    if slices < 3 or stacks < 2:
        raise ValueError(f"sphere needs slices >= 3 and stacks >= 2, got {slices}x{stacks}")
    j, i = np.meshgrid(np.arange(stacks + 1), np.arange(slices + 1), indexing="ij")
    t = j / stacks
    s = i / slices
    phi = np.pi * t
    theta = -2.0 * np.pi * s
    r = np.sin(phi)
    xyz = np.stack([r * np.cos(theta), np.cos(phi), r * np.sin(theta)], axis=-1).reshape(-1, 3)
    uv = np.stack([s, t], axis=-1).reshape(-1, 2)

    row = slices + 1
    jj, ii = np.meshgrid(np.arange(stacks), np.arange(slices), indexing="ij")
    k = (row * jj + ii).reshape(-1)
    first = np.stack([k, k + row + 1, k + 1], axis=-1)
    second = np.stack([k, k + row, k + row + 1], axis=-1)
    indices = np.stack([first, second], axis=1).reshape(-1, 3)

    return Mesh(
        positions=(xyz * radius).astype(np.float32),
        normals=xyz.astype(np.float32),
        uvs=uv.astype(np.float32),
        indices=indices.astype(np.uint32),
        name=f"ggsample09-sphere-{slices}x{stacks}",
    )
