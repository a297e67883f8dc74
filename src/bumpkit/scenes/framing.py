"""Cameras that frame a model: an orbit about its bounds, or the file's own cameras.

The orbit (``--view AZIMUTH,ELEVATION``, degrees) puts the eye at

.. math::

    e = c + d\\,(\\cos\\epsilon \\sin\\alpha,\\ \\sin\\epsilon,\\ \\cos\\epsilon \\cos\\alpha)

about the centre :math:`c` of the bounding box: azimuth :math:`\\alpha = 0` looks from
+z (the front, glTF's convention), 90 from +x (the right); elevation :math:`\\epsilon`
90 looks straight down. The picture's up is the orbit's up, :math:`\\partial e / \\partial
\\epsilon`, so straight down has the far side (-z) at the top. The distance :math:`d` is the
smallest at which all eight corners of the box lie inside the field of view with an 8 %
margin (``--distance`` sets it instead); ``--fov`` is the vertical field of view in degrees.

The default view of a model is its file's first camera, if it has one, else the orbit from
azimuth 30, elevation 20: a three-quarter view from above, in which no box is seen
edge-on (a horizontal plane shows its top, a box three faces).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.render.camera import Camera

DEFAULT_AZIMUTH = 30.0
DEFAULT_ELEVATION = 20.0
DEFAULT_FOVY = 0.5
"""Radians (about 28.6 degrees): ggsample09's."""
MARGIN = 1.08


@dataclass(frozen=True)
class ViewRequest:
    """What the command line asked of the camera; None: the default."""

    azimuth: float | None = None    # degrees
    elevation: float | None = None  # degrees
    distance: float | None = None
    fov: float | None = None        # vertical, degrees
    camera: int | None = None       # the file's camera of this index

    @property
    def orbit(self) -> bool:
        """True when an orbit was asked for (any of view, distance, fov)."""
        return any(v is not None for v in (self.azimuth, self.elevation, self.distance, self.fov))

    def fovy(self, default: float = DEFAULT_FOVY) -> float:
        return default if self.fov is None else math.radians(self.fov)


def orbit_basis(azimuth_deg: float, elevation_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """(unit direction from the target to the eye, the picture's up) of an orbit view."""
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    direction = np.array([math.cos(e) * math.sin(a), math.sin(e), math.cos(e) * math.cos(a)])
    up = np.array([-math.sin(e) * math.sin(a), math.cos(e), -math.sin(e) * math.cos(a)])
    return direction, up


def frame_bounds(lo, hi, aspect: float, *, azimuth: float = DEFAULT_AZIMUTH, elevation: float = DEFAULT_ELEVATION,
                 fovy: float = DEFAULT_FOVY, distance: float | None = None) -> Camera:
    """The orbit camera about the box ``lo``..``hi`` (see the module notes)."""
    lo, hi = np.asarray(lo, np.float64), np.asarray(hi, np.float64)
    centre = (lo + hi) / 2.0
    direction, up = orbit_basis(azimuth, elevation)
    side = np.cross(-direction, up)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) - centre
    tan_y = math.tan(fovy / 2.0) / MARGIN
    tan_x = tan_y * aspect
    needed = corners @ direction + np.maximum(np.abs(corners @ side) / tan_x, np.abs(corners @ up) / tan_y)
    radius = float(np.linalg.norm(hi - lo)) / 2.0
    d = float(distance) if distance is not None else max(float(needed.max()), 1e-3 * max(1.0, radius))
    near = max(d - 1.01 * radius, d * 1e-3)
    far = d + 1.01 * radius + 1e-6 * max(d, 1.0)
    eye = centre + d * direction
    return Camera(eye=tuple(map(float, eye)), target=tuple(map(float, centre)), up=tuple(map(float, up)),
                  fovy=float(fovy), near=float(near), far=float(far))


def orbit_camera(camera: Camera, request: ViewRequest) -> Camera:
    """A stage's camera moved onto the orbit the request asks for, about its own target, at
    its own distance unless one is given (a preset's scene, which has no bounds to frame)."""
    target = np.asarray(camera.target, np.float64)
    offset = np.asarray(camera.eye, np.float64) - target
    d0 = float(np.linalg.norm(offset))
    d = d0 if request.distance is None else float(request.distance)
    # what the request leaves open stays as the stage has it
    azimuth = math.degrees(math.atan2(offset[0], offset[2])) if request.azimuth is None else request.azimuth
    elevation = math.degrees(math.asin(np.clip(offset[1] / d0, -1, 1))) if request.elevation is None else request.elevation
    direction, up = orbit_basis(azimuth, elevation)
    scale = d / d0 if d0 > 0 else 1.0
    return Camera(eye=tuple(map(float, target + d * direction)), target=camera.target, up=tuple(map(float, up)),
                  fovy=request.fovy(camera.fovy), near=camera.near * scale, far=camera.far * scale)


def file_camera(model, index: int, lo, hi) -> Camera:
    """The model's camera ``index`` as a bumpkit camera (perspective only); its far plane,
    where the file gives none (infinite), just beyond the model."""
    cameras = model.cameras
    if not 0 <= index < len(cameras):
        have = Text(N_("cameras 0..{last}"), last=len(cameras) - 1) if cameras else Text(N_("no cameras"))
        raise InputError(Text(N_("{path}: --camera {index}: the file has {cameras}"), path=model.source, index=index,
                              cameras=have))
    cam = cameras[index]
    if cam.kind != "perspective":
        raise InputError(Text(N_("{path}: camera {index} ({name}) is {kind}; bumpkit draws perspective cameras only"),
                              path=model.source, index=index, name=cam.name, kind=cam.kind))
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    reach = float(np.max(np.linalg.norm(corners - cam.eye, axis=1)))
    far = cam.zfar if cam.zfar is not None else max(reach * 1.05, cam.znear * 10.0)
    return Camera(eye=tuple(map(float, cam.eye)), target=tuple(map(float, cam.eye + cam.forward)),
                  up=tuple(map(float, cam.up)), fovy=cam.yfov, near=cam.znear, far=float(far))


def model_camera(model, aspect: float, request: ViewRequest | None = None) -> Camera:
    """The camera a model is drawn with: ``--camera N``; else the orbit asked for; else
    the file's first camera; else the default orbit."""
    request = request or ViewRequest()
    lo, hi = model.bounds()
    if request.camera is not None:
        if request.orbit:
            raise InputError(Text(N_("--camera takes the file's camera: it does not combine with --view, --distance "
                                     "or --fov")))
        return file_camera(model, request.camera, lo, hi)
    if not request.orbit and any(c.kind == "perspective" for c in model.cameras):
        first = next(k for k, c in enumerate(model.cameras) if c.kind == "perspective")
        return file_camera(model, first, lo, hi)
    return frame_bounds(lo, hi, aspect,
                        azimuth=DEFAULT_AZIMUTH if request.azimuth is None else request.azimuth,
                        elevation=DEFAULT_ELEVATION if request.elevation is None else request.elevation,
                        fovy=request.fovy(), distance=request.distance)


def covered_share(image: np.ndarray) -> float:
    """The share of the picture's pixels something covers (alpha > 0)."""
    return float((image[..., 3] > 0).mean())
