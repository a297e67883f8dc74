"""The viewer's mouse camera: orbit about a target, pan, zoom; the scene's camera at rest.

The eye sits at distance ``d`` from the target, at yaw ``ψ`` (about +y, 0 = on +z) and
pitch ``θ`` (above the horizontal plane):

.. math::
    eye = target + d\\,(\\cos θ \\sin ψ,\\ \\sin θ,\\ \\cos θ \\cos ψ)

An orbit starts at a *home* camera (ggsample09's: eye (0, 0, 5), so ``ψ = θ = 0``,
``d = 5``) and gives exactly that camera back until it is moved. Near and far scale with
``d / d_home``, so zooming keeps the same depth range around the model; an orbit that knows
the model's bounding sphere (centre ``c``, radius ``r``) sets them as
:func:`bumpkit.scenes.framing.frame_bounds` does, ``|e - c| ∓ 1.01 r``, so that the
panel's azimuth, elevation, distance and field of view give ``bumpkit render``'s camera
for ``--view``, ``--distance`` and ``--fov``. ψ and θ are that module's azimuth and
elevation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from bumpkit.render.camera import Camera

PITCH_LIMIT = math.radians(89.0)
"""Short of the poles, where the look-at frame (up = +y) would be degenerate."""
DISTANCE_RANGE = (0.05, 500.0)
ZOOM_PER_NOTCH = 0.9
"""One mouse-wheel notch moves the eye to 90 % of its distance (out: 1 / 0.9)."""
ORBIT_RADIANS_PER_PIXEL = math.radians(0.4)


def _spherical(camera: Camera) -> tuple[float, float, float]:
    """(distance, yaw, pitch) of a camera's eye about its target."""
    offset = np.asarray(camera.eye, dtype=np.float64) - np.asarray(camera.target, dtype=np.float64)
    distance = float(np.linalg.norm(offset))
    if distance == 0.0:
        raise ValueError("the camera's eye and target coincide")
    yaw = math.atan2(offset[0], offset[2])
    pitch = math.asin(max(-1.0, min(1.0, offset[1] / distance)))
    return distance, yaw, min(max(pitch, -PITCH_LIMIT), PITCH_LIMIT)


@dataclass(frozen=True)
class Orbit:
    """Where the camera is, as the mouse moves it; :meth:`camera` gives the render camera."""

    home: Camera = field(default_factory=Camera)
    target: tuple[float, float, float] | None = None  # None: these four are the home camera's
    distance: float | None = None
    yaw: float | None = None
    pitch: float | None = None
    moved: bool = False
    fovy: float | None = None        # radians; None: the home camera's
    bounds: tuple | None = None      # ((cx, cy, cz), r): the model's bounding sphere, for near and far

    def __post_init__(self):
        if self.target is None:  # frozen: fill in the home position once
            distance, yaw, pitch = _spherical(self.home)
            object.__setattr__(self, "target", tuple(float(c) for c in self.home.target))
            object.__setattr__(self, "distance", distance)
            object.__setattr__(self, "yaw", yaw)
            object.__setattr__(self, "pitch", pitch)

    def eye(self) -> tuple[float, float, float]:
        if not self.moved:
            return tuple(float(c) for c in self.home.eye)
        c = math.cos(self.pitch)
        offset = (c * math.sin(self.yaw), math.sin(self.pitch), c * math.cos(self.yaw))
        return tuple(float(t + self.distance * o) for t, o in zip(self.target, offset))

    def camera(self) -> Camera:
        """The :class:`Camera` to render with: the home camera itself until moved."""
        if not self.moved:
            return self.home
        home = self.home
        eye = self.eye()
        if self.bounds is not None:
            centre, radius = self.bounds
            reach = float(np.linalg.norm(np.asarray(eye) - np.asarray(centre)))
            near = max(reach - 1.01 * radius, self.distance * 1e-3)
            far = max(reach + 1.01 * radius + 1e-6 * max(reach, 1.0), near * 1.001)
        else:
            scale = self.distance / _spherical(home)[0]
            near, far = home.near * scale, home.far * scale
        return Camera(eye=eye, target=tuple(self.target), up=(0.0, 1.0, 0.0), fovy=self.field_of_view,
                      near=near, far=far)

    @property
    def field_of_view(self) -> float:
        """The vertical field of view in radians."""
        return self.home.fovy if self.fovy is None else self.fovy

    def turned_to(self, azimuth: float, elevation: float) -> "Orbit":
        """The eye at these angles (radians; elevation short of the poles), same target and distance."""
        return self._moved(yaw=float(azimuth), pitch=min(max(float(elevation), -PITCH_LIMIT), PITCH_LIMIT))

    def at_distance(self, distance: float) -> "Orbit":
        lo, hi = DISTANCE_RANGE
        return self._moved(distance=min(max(float(distance), lo), hi))

    def with_fov(self, fovy: float) -> "Orbit":
        """Another vertical field of view (radians), the eye where it is (a zoom of the lens)."""
        return self._moved(fovy=float(fovy))

    def _moved(self, **changes) -> "Orbit":
        return replace(self, moved=True, **changes)

    def orbited(self, dx_pixels: float, dy_pixels: float) -> "Orbit":
        """Dragging right turns the camera left round the model (the model seems to follow
        the mouse); dragging down raises the eye. Pitch stops short of the poles."""
        yaw = self.yaw - dx_pixels * ORBIT_RADIANS_PER_PIXEL
        pitch = min(max(self.pitch + dy_pixels * ORBIT_RADIANS_PER_PIXEL, -PITCH_LIMIT), PITCH_LIMIT)
        return self._moved(yaw=yaw, pitch=pitch)

    def panned(self, dx_pixels: float, dy_pixels: float, view_height: float) -> "Orbit":
        """Move the target so the point under the mouse stays under it (at the target's
        depth one pixel is ``2 d tan(fovy / 2) / height`` world units)."""
        view = self.camera().view()
        right, up = view[0, :3], view[1, :3]
        per_pixel = 2.0 * self.distance * math.tan(self.field_of_view / 2.0) / max(float(view_height), 1.0)
        shift = (-dx_pixels * right + dy_pixels * up) * per_pixel
        return self._moved(target=tuple(float(v) for v in np.asarray(self.target) + shift))

    def zoomed(self, notches: float) -> "Orbit":
        """Positive notches (wheel forward) move closer: ``d · 0.9^notches``."""
        lo, hi = DISTANCE_RANGE
        return self._moved(distance=min(max(self.distance * ZOOM_PER_NOTCH ** notches, lo), hi))

    def framing(self, center, radius: float) -> "Orbit":
        """Look at a bounding sphere so that it fills the view's height, keeping the angles."""
        lo, hi = DISTANCE_RANGE
        distance = min(max(float(radius) / math.sin(self.field_of_view / 2.0) * 1.05, lo), hi)
        return self._moved(target=tuple(float(c) for c in center), distance=distance)
