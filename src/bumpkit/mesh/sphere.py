"""The ggsample09 sphere, vertex for vertex and index for index (docs/lecture/10-ggsample09.md)."""

from __future__ import annotations

import math

import numpy as np

from bumpkit.mesh.mesh import Mesh


PI = 3.141593
"""ggsample09's π in its sphere (the literal ``3.141593f``)."""


def _c_doubles(function, angles: np.ndarray) -> np.ndarray:
    # the C library's double function (math.cos is it) of each float32 angle widened to
    # double, as ``cos(ph)`` with a float ``ph`` calls it under g++/libstdc++
    return np.array([function(float(a)) for a in angles], dtype=np.float64)


def ggsample09_sphere(slices: int = 64, stacks: int = 32, radius: float = 1.0) -> Mesh:
    """The homework program's sphere, to the bit.

    For stack ``j = 0..stacks`` and slice ``i = 0..slices``:

    .. math::
        t = j / stacks,\\ \\phi = \\pi t,\\ y = \\cos\\phi,\\ r = \\sin\\phi,\\
        s = i / slices,\\ \\theta = -2\\pi s,\\ x = r\\cos\\theta,\\ z = r\\sin\\theta

    position = radius * (x, y, z), normal = (x, y, z), texcoord = (s, t); so t = 0 is the
    north pole (y = +1) and the seam is at s = 0 / 1. For the quad at (j, i) with
    ``k = (slices + 1) j + i`` the triangles are ``(k, k + slices + 2, k + 1)`` and
    ``(k, k + slices + 1, k + slices + 2)``, counter-clockwise seen from outside.

    The numbers are the original's own: ``t``, ``s``, ``φ = 3.141593f * t`` and
    ``θ = -2.0f * 3.141593f * s`` are float32; ``cos``/``sin`` of them are the double
    functions (g++ picks ``::cos(double)`` for the unqualified call), so ``y``, ``r``,
    ``x = r cos θ``, ``z = r sin θ`` and ``x * radius`` are doubles, rounded to float32 when
    stored. (π = 3.141593 is a little over π: the south pole ring has radius ~3e-7 and
    the seam's two columns differ by as much, as in the original.)
    """
    if slices < 3 or stacks < 2:
        raise ValueError(f"sphere needs slices >= 3 and stacks >= 2, got {slices}x{stacks}")
    f32 = np.float32
    t = np.arange(stacks + 1, dtype=f32) / f32(stacks)
    s = np.arange(slices + 1, dtype=f32) / f32(slices)
    phi = f32(PI) * t
    theta = (f32(-2.0) * f32(PI)) * s
    y, r = _c_doubles(math.cos, phi), _c_doubles(math.sin, phi)
    x = r[:, None] * _c_doubles(math.cos, theta)[None, :]
    z = r[:, None] * _c_doubles(math.sin, theta)[None, :]
    xyz = np.stack([x, np.broadcast_to(y[:, None], x.shape), z], axis=-1).reshape(-1, 3)
    tt, ss = np.meshgrid(t, s, indexing="ij")
    uv = np.stack([ss, tt], axis=-1).reshape(-1, 2)

    row = slices + 1
    jj, ii = np.meshgrid(np.arange(stacks), np.arange(slices), indexing="ij")
    k = (row * jj + ii).reshape(-1)
    first = np.stack([k, k + row + 1, k + 1], axis=-1)
    second = np.stack([k, k + row, k + row + 1], axis=-1)
    indices = np.stack([first, second], axis=1).reshape(-1, 3)

    return Mesh(
        positions=(xyz * float(f32(radius))).astype(f32),
        normals=xyz.astype(f32),
        uvs=uv.astype(f32),
        indices=indices.astype(np.uint32),
        name=f"ggsample09-sphere-{slices}x{stacks}",
    )
