"""Matrices of the ggsample09 camera: look-at, perspective, rotation (column vectors).

Every matrix is made as ggsample09's ``gg.cpp`` makes it: float32 arithmetic, one
operation after another in its order, with the C library's ``cosf``/``sinf``/``tanf``
(:mod:`bumpkit.render.c_float`), so that the uniforms a student's shader gets are the
original's to the bit. The functions return float32 (4, 4) arrays for ``M @ v`` with
column vectors (``M[row, column]``; gg stores the same matrix column-major); compose them
with :func:`multiply` (gg's order of additions), upload them with :func:`gl_matrix`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from bumpkit.render.c_float import cosf, sinf, sqrtf, tanf

f32 = np.float32


def multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a · b`` as gg's ``GgMatrix::multiply``: in float32, for each element
    ``((a[r,0] b[0,c] + a[r,1] b[1,c]) + a[r,2] b[2,c]) + a[r,3] b[3,c]``."""
    a, b = np.asarray(a, f32), np.asarray(b, f32)
    c = a[:, 0:1] * b[0:1, :]
    for k in range(1, 4):
        c = c + a[:, k:k + 1] * b[k:k + 1, :]
    return c


def look_at(eye, target, up) -> np.ndarray:
    """View matrix: the camera at ``eye`` looking at ``target``, ``up`` roughly +y.

    gg's ``loadLookat``: z = e - t, x = u × z, y = z × x, each row divided by its length
    (``sqrtf``), translation ``-(e · row)``; all in float32.
    """
    ex, ey, ez = (f32(v) for v in eye)
    tx, ty, tz = (f32(v) for v in target)
    ux, uy, uz = (f32(v) for v in up)
    zx, zy, zz = ex - tx, ey - ty, ez - tz
    z = sqrtf(zx * zx + zy * zy + zz * zz)
    xx, xy, xz = uy * zz - uz * zy, uz * zx - ux * zz, ux * zy - uy * zx
    x = sqrtf(xx * xx + xy * xy + xz * xz)
    yx, yy, yz = zy * xz - zz * xy, zz * xx - zx * xz, zx * xy - zy * xx
    y = sqrtf(yx * yx + yy * yy + yz * yz)
    if not abs(y) >= np.finfo(f32).eps:  # gg leaves the matrix unset here; NaN input too
        raise ValueError(f"look-at from {tuple(eye)} to {tuple(target)}: the up vector {tuple(up)} is along the view direction")
    m = np.zeros((4, 4), f32)
    m[0, :3] = (xx / x, xy / x, xz / x)
    m[1, :3] = (yx / y, yy / y, yz / y)
    m[2, :3] = (zx / z, zy / z, zz / z)
    for row in range(3):
        m[row, 3] = -(ex * m[row, 0] + ey * m[row, 1] + ez * m[row, 2])
    m[3, 3] = 1.0
    return m


def perspective(fovy: float, aspect: float, near: float, far: float) -> np.ndarray:
    """gluPerspective as gg's ``loadPerspective``: vertical field of view ``fovy``
    radians, depth mapped to [-1, 1]; ``f = 1 / tanf(fovy · 0.5)``, ``f / aspect``,
    ``-(far + near) / dz``, ``-2 far near / dz`` with ``dz = far - near``, in float32."""
    fovy, aspect, near, far = f32(fovy), f32(aspect), f32(near), f32(far)
    dz = far - near
    if dz == 0.0:
        raise ValueError(f"perspective: near and far are both {float(near)}")
    f = f32(1.0) / tanf(fovy * f32(0.5))
    m = np.zeros((4, 4), f32)
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = -(far + near) / dz
    m[2, 3] = f32(-2.0) * far * near / dz
    m[3, 2] = -1.0
    return m


def rotate_y(angle: float) -> np.ndarray:
    """Right-handed rotation about +y by float32 ``angle`` radians (gg's ``loadRotateY``,
    ``cosf``/``sinf``; the zeros and ones are exact, ``-s`` keeps gg's signed zero)."""
    c, s = cosf(angle), sinf(angle)
    m = np.identity(4, dtype=f32)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, s, -s, c
    return m


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """ggsample09's ``mg``: gg's ``loadNormal``, the cofactor matrix of the upper 3x3 of
    ``model_view`` (its inverse transpose times its determinant, without the division:
    the shaders normalise), in float32, with no translation and 1 in the corner.

    Each element is one difference of products as gg writes it, e.g. the first column
    ``(m11 m22 - m21 m12, m21 m02 - m01 m22, m01 m12 - m11 m02)``. A mirroring matrix
    (determinant < 0) gets the cofactors negated, so normals still point outwards
    (gg's would point inwards; no ggsample09 matrix mirrors).
    """
    a = np.asarray(model_view, f32).T.ravel()  # gg's column-major array
    n = np.array([
        a[5] * a[10] - a[6] * a[9], a[6] * a[8] - a[4] * a[10], a[4] * a[9] - a[5] * a[8], 0.0,
        a[9] * a[2] - a[10] * a[1], a[10] * a[0] - a[8] * a[2], a[8] * a[1] - a[9] * a[0], 0.0,
        a[1] * a[6] - a[2] * a[5], a[2] * a[4] - a[0] * a[6], a[0] * a[5] - a[1] * a[4], 0.0,
        0.0, 0.0, 0.0, 1.0,
    ], f32).reshape(4, 4).T
    if np.linalg.det(np.asarray(model_view, np.float64)[:3, :3]) < 0.0:
        n[:3, :3] = -n[:3, :3]
    return n


def aspect_ratio(width: int, height: int) -> np.float32:
    """The window's aspect as GgApp computes it: ``float(width) / float(height)``."""
    return f32(width) / f32(height)


def gl_matrix(m: np.ndarray) -> bytes:
    """float32 bytes in column-major order for a ``mat4`` uniform."""
    return np.asarray(m, dtype=np.float32).T.tobytes()


@dataclass(frozen=True)
class Camera:
    """A perspective look-at camera; the defaults are ggsample09's (§10)."""

    eye: tuple[float, float, float] = (0.0, 0.0, 5.0)
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fovy: float = 0.5
    near: float = 1.0
    far: float = 15.0

    @cached_property
    def _view(self) -> np.ndarray:
        view = look_at(self.eye, self.target, self.up)
        view.flags.writeable = False
        return view

    def view(self) -> np.ndarray:
        """The look-at matrix (computed once: it sits on every frame's path)."""
        return self._view

    def projection(self, aspect: float) -> np.ndarray:
        return perspective(self.fovy, aspect, self.near, self.far)
