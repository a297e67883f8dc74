"""What is drawn: mesh, maps, camera, light and the ggsample09 animation (techniques.md §10)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bumpkit.mesh import Mesh, ggsample09_sphere
from bumpkit.render.camera import Camera, rotate_y
from bumpkit.render.material import Lighting

NORMAL_FORMATS = ("rgba8", "rgba16f", "rgba32f")


@dataclass(frozen=True)
class SurfaceMaps:
    """The maps a scene is textured with: colour RGBA and height, float32, row 0 = top."""

    color: np.ndarray   # (H, W, 4) in [0, 1]
    height: np.ndarray  # (H, W) in [0, 1]
    name: str = "maps"


@dataclass(frozen=True)
class Scene:
    """A mesh turning about y under a fixed camera and a directional light.

    Time is given as ggsample09's phase ``t`` (the fraction of the animation cycle that has
    passed): the model turns by ``2π · turns_per_cycle · t``. ggsample09 computes
    ``t = fmod(seconds, 5) / 5`` and turns twice per cycle, so ``t = 0.5`` is one full turn
    and looks like ``t = 0``. :meth:`phase_at` converts seconds.
    """

    mesh: Mesh
    maps: SurfaceMaps
    camera: Camera = field(default_factory=Camera)
    light_eye: tuple[float, float, float] = (4.0, 5.0, 6.0)
    lighting: Lighting = field(default_factory=Lighting)
    cycle_seconds: float = 5.0
    turns_per_cycle: float = 2.0
    clear_color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 0.0)
    nz: float = 10.0
    normal_format: str = "rgba8"

    def __post_init__(self):
        if self.normal_format not in NORMAL_FORMATS:
            raise ValueError(f"normal format {self.normal_format!r}: choose from {', '.join(NORMAL_FORMATS)}")

    def phase_at(self, seconds: float) -> float:
        """ggsample09's ``t = fmod(seconds, 5) / 5`` in [0, 1)."""
        return math.fmod(seconds, self.cycle_seconds) / self.cycle_seconds

    def model(self, phase: float) -> np.ndarray:
        """The model matrix at phase ``t``: a turn of ``2π · turns_per_cycle · t`` about +y."""
        return rotate_y(2.0 * math.pi * self.turns_per_cycle * math.fmod(phase, 1.0))


def ggsample09_scene(maps: SurfaceMaps | None = None, **overrides) -> Scene:
    """The homework scene: the 64x32 sphere with the built-in planet maps by default."""
    if maps is None:
        maps = builtin_maps("planet")
    return Scene(mesh=ggsample09_sphere(), maps=maps, **overrides)


def builtin_maps(name: str) -> SurfaceMaps:
    """A built-in procedural material (``bumpkit.assets``) as scene maps."""
    from bumpkit.assets import builtin

    material = builtin(name)
    return SurfaceMaps(color=material.color, height=material.height, name=material.name)
