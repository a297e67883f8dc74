"""Named built-in maps and stages: what presets refer to as ``material`` and ``mesh``.

A *material* is a :class:`SurfaceMaps` made from the procedural assets; a *stage* is a
mesh with its placement, camera and any static objects around it (a backdrop for
cutouts and transparency).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.mesh import ggsample09_sphere
from bumpkit.render.camera import Camera
from bumpkit.render.scene import SceneObject, SurfaceMaps
from bumpkit.validation import shown


def _flat(h: int = 4, w: int = 4, value: float = 0.0) -> np.ndarray:
    return np.full((h, w), value, np.float32)


def _planet() -> SurfaceMaps:
    from bumpkit.assets import builtin

    m = builtin("planet")
    return SurfaceMaps(color=m.color, height=m.height, name="planet")


def _bricks() -> SurfaceMaps:
    from bumpkit.assets import builtin

    m = builtin("bricks")
    return SurfaceMaps(color=m.color, height=m.height, name="bricks", color_wrap="repeat")


def _planet_specular() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import planet_specular

    p = _planet()
    return SurfaceMaps(color=p.color, height=p.height, specular=planet_specular(p.height), name="planet-specular")


def _planet_decal() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import emblem_decal

    p = _planet()
    h, w = p.height.shape
    return SurfaceMaps(color=p.color, height=p.height, decal=emblem_decal(w, h), name="planet-decal")


def _planet_glass() -> SurfaceMaps:
    p = _planet()
    color = np.array(p.color, copy=True)
    color[..., 3] = np.where(p.height > 0, 0.8, 0.35)
    return SurfaceMaps(color=color, height=p.height, name="planet-glass")


def _planet_noise() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import noise_field

    p = _planet()
    return SurfaceMaps(color=p.color, height=noise_field(), name="planet-noise")


def _gloss_tiles() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import gloss_tiles

    color, specular, gloss = gloss_tiles()
    return SurfaceMaps(color=color, height=_flat(), specular=specular, gloss=gloss, name="gloss-tiles", color_wrap="repeat")


def _lattice() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import lattice

    return SurfaceMaps(color=lattice(), height=_flat(), name="lattice", color_wrap="repeat")


def _flames() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import flame_sheet

    return SurfaceMaps(color=flame_sheet(), height=_flat(), name="flames")


def _white() -> SurfaceMaps:
    return SurfaceMaps(color=np.ones((4, 4, 4), np.float32), height=_flat(), name="white")


def _cobblestones() -> SurfaceMaps:
    from bumpkit.assets import builtin

    m = builtin("cobblestones")
    return SurfaceMaps(color=m.color, height=m.height, name="cobblestones", color_wrap="repeat")


def _backdrop() -> SurfaceMaps:
    from bumpkit.assets.lecture_maps import checker_backdrop

    return SurfaceMaps(color=checker_backdrop(), height=_flat(), name="backdrop", color_wrap="repeat")


MATERIALS = {
    "planet": _planet,
    "bricks": _bricks,
    "planet-specular": _planet_specular,
    "planet-decal": _planet_decal,
    "planet-glass": _planet_glass,
    "planet-noise": _planet_noise,
    "gloss-tiles": _gloss_tiles,
    "lattice": _lattice,
    "flames": _flames,
    "white": _white,
    "backdrop": _backdrop,
    "cobblestones": _cobblestones,
}


def material_name(name) -> str:
    """``name`` if it names a built-in material; the one check for every way in."""
    if not isinstance(name, str) or name not in MATERIALS:
        raise InputError(Text(N_("unknown built-in material {name}; choose from: {choices}"), name=shown(name),
                              choices=", ".join(sorted(MATERIALS))))
    return name


def material(name: str) -> SurfaceMaps:
    """A built-in material by name (cached: the arrays are shared and read-only)."""
    return _material(material_name(name))


@lru_cache(maxsize=None)
def _material(name: str) -> SurfaceMaps:
    return MATERIALS[name]()


def _translate(x: float, y: float, z: float) -> tuple:
    m = np.identity(4)
    m[:3, 3] = (x, y, z)
    return tuple(m.ravel())


def _tilt_x(angle: float) -> tuple:
    c, s = math.cos(angle), math.sin(angle)
    m = np.identity(4)
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, -s, s, c
    return tuple(m.ravel())


def _backdrop_object() -> SceneObject:
    return SceneObject(mesh=_plane(5.0), maps=material("backdrop"), technique="phong", model=_translate(0.0, 0.0, -2.0))


def _plane(size: float):
    from bumpkit.mesh.primitives import plane

    return plane((size, size))


def _rotate_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    m = np.identity(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, s, -s, c
    return m


def _matrix(m) -> np.ndarray:
    return np.asarray(m, dtype=np.float64).reshape(4, 4)


def _tangent_plane(size: tuple[float, float], tiles: tuple[float, float] = (1.0, 1.0), segments: tuple[int, int] = (1, 1)):
    """A plane with its exact tangent frame (t = +x, w = +1: the bitangent is +y, up the
    image), so frames are rebuilt per pixel (the view vector the parallax family marches
    along is exact); ``tiles`` repeats the texture across it."""
    from dataclasses import replace

    mesh = _plane_segments(size, segments)
    tangents = np.tile(np.array([1.0, 0.0, 0.0, 1.0], np.float32), (mesh.vertex_count, 1))
    uvs = (mesh.uvs * np.asarray(tiles, np.float32)).astype(np.float32)
    return replace(mesh, uvs=uvs, tangents=tangents, name=f"{mesh.name}-tangents")


def _plane_segments(size, segments):
    from bumpkit.mesh.primitives import plane

    return plane(size, segments)


def _crossing_polygon() -> SceneObject:
    """A white square through the relief plane of ``relief-crossing``, tilted 50 degrees
    about x (top away from the eye, facing the light), so where they meet depends on the
    relief's depth."""
    model = _matrix(_tilt_x(-0.87))
    return SceneObject(mesh=_tangent_plane((1.4, 1.4)), maps=material("white"), technique="phong",
                       model=tuple(model.ravel()))


def _wall_stage() -> dict:
    """A brick wall (the turning object, standing still) seen obliquely, over a cobblestone
    street that is parallax-occlusion mapped too (docs/lecture/08-parallax-occlusion-mapping.md, the Toy Shop's look)."""
    turn = _rotate_y(0.7)
    street = turn @ _matrix(_translate(0.0, -1.0, 1.5)) @ _matrix(_tilt_x(-math.pi / 2))
    street_params = (("height_scale", 0.03), ("height_bias", -0.03), ("shadow", "soft"))
    floor = SceneObject(mesh=_tangent_plane((4.0, 3.0), tiles=(2.0, 1.5)), maps=material("cobblestones"), technique="pom",
                        model=tuple(street.ravel()), params=street_params)
    return {"mesh": _tangent_plane((4.0, 2.0), tiles=(2.0, 1.0)), "turns_per_cycle": 0.0, "base_model": tuple(turn.ravel()),
            "extras": (floor,), "camera": Camera(eye=(0.0, 0.4, 6.0), target=(0.0, -0.3, 0.0))}


_STAGES = {
    "sphere": lambda: {"mesh": ggsample09_sphere()},
    "sphere-low": lambda: {"mesh": ggsample09_sphere(12, 6)},
    "sphere-pole": lambda: {"mesh": ggsample09_sphere(), "camera": Camera(eye=(0.0, 4.0, 3.0)), "turns_per_cycle": 0.5},
    "sphere-backdrop": lambda: {"mesh": ggsample09_sphere(), "extras": (_backdrop_object(),)},
    "plane": lambda: {"mesh": _plane(2.2), "turns_per_cycle": 0.0, "base_model": _tilt_x(-0.5)},
    "plane-backdrop": lambda: {"mesh": _plane(2.0), "turns_per_cycle": 0.0, "extras": (_backdrop_object(),)},
    # the parallax family (docs/lecture/index.md#beyond-bump-mapping, §6-§9)
    "plane-grazing": lambda: {"mesh": _tangent_plane((3.0, 3.0), tiles=(2.0, 2.0)), "turns_per_cycle": 0.0,
                              "base_model": _tilt_x(-1.2),
                              "camera": Camera(eye=(0.0, 0.6, 3.4), target=(0.0, -0.25, 0.0))},
    "relief-crossing": lambda: {"mesh": _tangent_plane((2.2, 2.2)), "turns_per_cycle": 0.0, "extras": (_crossing_polygon(),)},
    "sphere-dense": lambda: {"mesh": ggsample09_sphere(256, 128)},
    "wall": _wall_stage,
}
STAGES = tuple(_STAGES)


def stage_name(name) -> str:
    """``name`` if it names a built-in stage; the one check for every way in."""
    if not isinstance(name, str) or name not in _STAGES:
        raise InputError(Text(N_("unknown stage {name}; choose from: {choices}"),
                              name=shown(name), choices=", ".join(STAGES)))
    return name


def stage(name: str) -> dict:
    """Scene keyword arguments for a named stage (mesh, placement, camera, extras)."""
    return _STAGES[stage_name(name)]()
