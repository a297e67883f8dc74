"""What the atlas draws: one height field on a plane and on the sphere, each seen at
three view angles, with the finely tessellated mesh that is truly displaced beside it.

One surface for every technique. The height model is the parallax family's
(``shaders/chunks/height_field.glsl``): the point of texture coordinate uv lies
``e = s h(uv) - s`` texture units above the polygon (h = 1 flush with it, the rest
carved in), ``s`` the height scale. On a mesh a texture unit has a length in object
units, ``world_per_uv``, so the displaced mesh moves each vertex along its normal by
``world_per_uv (s h - s)`` (``displacement_scale = world_per_uv s``, bias its negative).

The normal map is made from the same heights with the slope of that surface: the full
height range rises ``s W`` texels over a map W texels wide, i.e. ggsample09's z share
``nz = 510 / (s W)``, +Y up; Blinn's offsets and height-field bump mapping get the same
``nz``. So every technique shades the same surface the displaced mesh has, with the same
light, and the difference between them is what each technique gets wrong.

Views (:func:`views`):

* **plane**: :func:`bumpkit.analysis.scenes.accuracy_scene`, a 2.2-unit square under the
  ggsample09 camera turned by the view angle from the eye (what ``bumpkit accuracy``
  uses), lit from 35 degrees above its upper left; one texture unit is 2.2 units.
* **sphere**: the ggsample09 sphere (radius 1) with its texture repeated four times
  around and twice from pole to pole (uv = (4 s, 2 t)), so a square map has square
  texels at the equator, a texture unit is pi / 2 units there, and texels and pixels
  are about the size they are on the plane. The camera looks at the point on the equator
  facing +z from 3.4 units away (the whole sphere in the frame head-on), at the view
  angle from its normal, turned along the equator (away from the poles, where the
  lecture's tangent is undefined); the light is fixed in the world, 35 degrees above
  that point's horizon from its upper left. The techniques draw the 256 x 128 sphere
  (facets of the 64 x 32 one would show on the silhouette).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from bumpkit.analysis.scenes import LIGHT_ELEVATION, PLANE_SIZE, accuracy_scene, tangent_plane
from bumpkit.render.camera import Camera
from bumpkit.render.scene import Scene, SurfaceMaps

ANGLES = (("head-on", 0.0), ("45 degrees", 45.0), ("grazing", 75.0))
"""The three view angles: (name, degrees between the view ray and the surface normal)."""
MESHES = ("plane", "sphere")
SPHERE_TILES = (4, 2)
SPHERE_WORLD_PER_UV = 2.0 * math.pi / SPHERE_TILES[0]
SPHERE_SEGMENTS = (256, 128)
SPHERE_DISTANCE = 3.4
TRUTH_VERTICES_PER_TEXEL = 2
"""Vertices of the truth mesh per texel along each axis: two put the piecewise-flat
displaced mesh within about 50 dB PSNR of the ray-traced bilinear height field on the
plane (one gives about 40 dB, four no better than two)."""


@dataclass(frozen=True)
class Surface:
    """The height field every technique and the truth share: maps (with the matching
    normal map), height scale ``s`` in texture units, and the matching z share."""

    maps: SurfaceMaps
    height_scale: float

    @property
    def texels(self) -> tuple[int, int]:
        h, w = self.maps.height.shape
        return w, h

    @property
    def nz(self) -> float:
        """ggsample09's z share for this surface's slope: ``510 / (s W)``."""
        return 510.0 / (self.height_scale * self.texels[0])


def surface(color: np.ndarray, height: np.ndarray, height_scale: float, *, name: str = "atlas") -> Surface:
    """The shared surface from a colour map (H, W, 4) and a square height map (N, N) in
    [0, 1] that tile (both are sampled with wrap-around)."""
    from bumpkit.maps import normal_from_height

    if not 0.0 < height_scale <= 1.0:
        raise ValueError(f"height scale must be in (0, 1] texture units, got {height_scale}")
    height = np.asarray(height, np.float32)
    if height.ndim != 2 or height.shape[0] != height.shape[1]:
        raise ValueError(f"the atlas needs a square height map, got shape {height.shape}")
    nz = 510.0 / (height_scale * height.shape[1])
    normal = normal_from_height(height, nz=nz, y="up")
    maps = SurfaceMaps(color=np.asarray(color, np.float32), height=height, normal=normal, name=name, color_wrap="repeat")
    return Surface(maps=maps, height_scale=float(height_scale))


@dataclass(frozen=True)
class View:
    """One picture of the atlas: a mesh kind at an angle, and how to build its scenes."""

    mesh: str       # plane | sphere
    angle_name: str
    degrees: float

    @property
    def key(self) -> str:
        return f"{self.mesh}-{self.degrees:g}"

    @property
    def world_per_uv(self) -> float:
        return PLANE_SIZE if self.mesh == "plane" else SPHERE_WORLD_PER_UV


def views(angles=ANGLES) -> list[View]:
    """Plane views first, then sphere views, each in the order of ``angles``."""
    return [View(mesh, name, float(degrees)) for mesh in MESHES for name, degrees in angles]


def _sphere_mesh(slices: int, stacks: int):
    from bumpkit.mesh import ggsample09_sphere

    mesh = ggsample09_sphere(slices, stacks)
    return replace(mesh, uvs=(mesh.uvs * np.float32(SPHERE_TILES)).astype(np.float32),
                   name=f"{mesh.name}-uv{SPHERE_TILES[0]}x{SPHERE_TILES[1]}")


def sphere_camera(degrees: float) -> Camera:
    """Looking at (0, 0, 1) on the equator from SPHERE_DISTANCE, ``degrees`` from its
    normal, turned towards +x."""
    a = math.radians(degrees)
    eye = (SPHERE_DISTANCE * math.sin(a), 0.0, 1.0 + SPHERE_DISTANCE * math.cos(a))
    return Camera(eye=eye, target=(0.0, 0.0, 1.0), near=0.3, far=20.0)


def sphere_light_eye(camera: Camera) -> tuple[float, float, float]:
    """The world light at (0, 0, 1): LIGHT_ELEVATION above its horizon, from the upper
    left (azimuth 135 degrees in its frame t = +x, b = +y), in the camera's eye space."""
    el, az = math.radians(LIGHT_ELEVATION), math.radians(135.0)
    world = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return tuple(float(c) for c in camera.view()[:3, :3] @ world)


class SceneSet:
    """The scenes of every view for one surface, meshes made once and shared."""

    def __init__(self, surface: Surface, *, truth_vertices_per_texel: int = TRUTH_VERTICES_PER_TEXEL):
        self.surface = surface
        self.density = int(truth_vertices_per_texel)
        if self.density < 1:
            raise ValueError(f"truth vertices per texel must be >= 1, got {truth_vertices_per_texel}")
        self._meshes: dict[tuple, object] = {}

    def _mesh(self, kind: str, *segments: int):
        key = (kind, *segments)
        if key not in self._meshes:
            self._meshes[key] = tangent_plane(segments=segments[0]) if kind == "plane" else _sphere_mesh(*segments)
        return self._meshes[key]

    @cached_property
    def truth_segments(self) -> dict[str, tuple[int, ...]]:
        """Segments of the truth meshes: the plane spans the map once, the sphere
        SPHERE_TILES times around and from pole to pole."""
        w, h = self.surface.texels
        return {"plane": (self.density * max(w, h),),
                "sphere": (SPHERE_TILES[0] * self.density * w, SPHERE_TILES[1] * self.density * h)}

    def truth_triangles(self, mesh: str) -> int:
        segments = self.truth_segments[mesh]
        return 2 * segments[0] * segments[-1]

    def scene(self, view: View, mesh_segments: tuple[int, ...] | str = "base") -> Scene:
        """The view's scene on the technique mesh (``"base"``), the truth mesh
        (``"truth"``) or a plane/sphere with the given segments."""
        if mesh_segments == "truth":
            mesh_segments = self.truth_segments[view.mesh]
        elif mesh_segments == "base":
            mesh_segments = (1,) if view.mesh == "plane" else SPHERE_SEGMENTS
        maps, nz = self.surface.maps, self.surface.nz
        if view.mesh == "plane":
            base = accuracy_scene(maps, view.degrees)
            return replace(base, mesh=self._mesh("plane", *mesh_segments), nz=nz)
        camera = sphere_camera(view.degrees)
        return Scene(mesh=self._mesh("sphere", *mesh_segments), maps=maps, camera=camera,
                     light_eye=sphere_light_eye(camera), turns_per_cycle=0.0, nz=nz)

    def displacement(self, view: View) -> dict[str, float]:
        """The displaced mesh's parameters for this surface in the view's object units."""
        d = view.world_per_uv * self.surface.height_scale
        return {"displacement_scale": d, "displacement_bias": -d}


__all__ = ["ANGLES", "MESHES", "SPHERE_SEGMENTS", "SceneSet", "Surface", "TRUTH_VERTICES_PER_TEXEL", "View",
           "sphere_camera", "sphere_light_eye", "surface", "views"]
