"""Matrices of the ggsample09 camera: look-at, perspective, rotation (column vectors).

All functions return float64 (4, 4) arrays for ``M @ v`` with column vectors; upload with
:func:`gl_matrix` (float32, column-major as GLSL expects).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


def look_at(eye, target, up) -> np.ndarray:
    """View matrix: the camera at ``eye`` looking at ``target``, ``up`` roughly +y."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fovy: float, aspect: float, near: float, far: float) -> np.ndarray:
    """gluPerspective: vertical field of view ``fovy`` radians, depth mapped to [-1, 1]."""
    f = 1.0 / np.tan(fovy / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def rotate_y(angle: float) -> np.ndarray:
    """Right-handed rotation about +y by ``angle`` radians."""
    c, s = np.cos(angle), np.sin(angle)
    m = np.identity(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, s, -s, c
    return m


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """The inverse transpose of the model-view matrix (ggsample09's ``mg``)."""
    return np.linalg.inv(model_view).T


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
