"""The light direction as two angles, and the sphere gizmo that sets it by dragging.

ggsample09's light is a direction in eye space (``light_eye``, default (4, 5, 6); the
vertex shader normalises it). The viewer shows it as azimuth ``φ`` (about the eye's +y,
0 = towards the viewer, +90° = to the right) and elevation ``ε`` (above the eye's
horizontal plane):

.. math::
    \\hat l = (\\cos ε \\sin φ,\\ \\sin ε,\\ \\cos ε \\cos φ),\\quad
    φ = \\operatorname{atan2}(l_x, l_z),\\ ε = \\operatorname{asin}(l_y / |l|)

The gizmo is the view of a unit sphere from the eye: a point ``(u, v)`` of the disc (``v``
up) is the direction ``(u, v, ±\\sqrt{1 - u^2 - v^2})`` — on the front (lit-from-the-viewer)
half unless the back half is asked for.
"""

from __future__ import annotations

import math

Vec3 = tuple[float, float, float]


def angles_of(direction: Vec3) -> tuple[float, float]:
    """(azimuth, elevation) in radians of a non-zero direction."""
    x, y, z = (float(c) for c in direction)
    length = math.sqrt(x * x + y * y + z * z)
    if length == 0.0:
        raise ValueError("the light direction must not be the zero vector")
    return math.atan2(x, z), math.asin(max(-1.0, min(1.0, y / length)))


def direction_of(azimuth: float, elevation: float) -> Vec3:
    """The unit direction of (azimuth, elevation) radians."""
    c = math.cos(elevation)
    return (c * math.sin(azimuth), math.sin(elevation), c * math.cos(azimuth))


def direction_from_disc(u: float, v: float, *, back: bool = False) -> Vec3:
    """The gizmo point (u, v), v up, as a unit direction; points outside the disc are
    pulled onto its rim (a direction in the eye's image plane)."""
    r2 = u * u + v * v
    if r2 > 1.0:
        r = math.sqrt(r2)
        u, v, r2 = u / r, v / r, 1.0
    z = math.sqrt(max(0.0, 1.0 - r2))
    return (float(u), float(v), -z if back else z)


def disc_of(direction: Vec3) -> tuple[float, float, bool]:
    """Where a direction shows on the gizmo: (u, v, behind), ``behind`` when it points
    away from the viewer (z < 0), drawn hollow."""
    x, y, z = (float(c) for c in direction)
    length = math.sqrt(x * x + y * y + z * z) or 1.0
    return x / length, y / length, z < 0.0
