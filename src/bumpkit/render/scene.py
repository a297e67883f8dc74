"""What is drawn: mesh, maps, camera, light and the ggsample09 animation (techniques.md §10)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bumpkit.mesh import Mesh, ggsample09_sphere
from bumpkit.render.camera import Camera, rotate_y
from bumpkit.render.material import Lighting

NORMAL_FORMATS = ("rgba8", "rgba16f", "rgba32f")
BACKGROUNDS = ("color", "environment")


@dataclass(frozen=True)
class SurfaceMaps:
    """The maps a scene is textured with; float32 arrays, row 0 = top of the image.

    ``color`` and ``height`` are always there (ggsample09's two); the others are optional
    and a technique that samples a missing one gets a neutral stand-in (white specular,
    mid gloss, transparent decal). Maps need not share a size: each is sampled by its
    own texture coordinates in [0, 1].
    """

    color: np.ndarray                   # (H, W, 4) in [0, 1]: K_diff colour, alpha = coverage
    height: np.ndarray                  # (H, W) in [0, 1]
    name: str = "maps"
    specular: np.ndarray | None = None  # (H, W, 4) K_spec colour map
    gloss: np.ndarray | None = None     # (H, W) gloss in [0, 1], mapped to K_shi
    decal: np.ndarray | None = None     # (H, W, 4) decal colour + alpha
    normal: np.ndarray | None = None    # (H, W, 4) signed normal + height, instead of one made from ``height``
    metallic_roughness: np.ndarray | None = None  # (H, W, 4) glTF's: G roughness, B metallic (times the factors)
    # the colour map in linear light for the glTF core (glTF: factor x decoded texture);
    # None: ``color`` read as sRGB and decoded exactly (README "Colour")
    linear_color: np.ndarray | None = None
    # per sampler ("color", "normal", ...): (2, 3, 3) float32, the matrices taking (uv0, 1)
    # and (uv1, 1) to the coordinate sampled, summed (glTF texCoord and
    # KHR_texture_transform); a sampler not named reads uv0 as it is
    uv_transforms: dict = field(default_factory=dict)
    emission: np.ndarray | None = None         # (H, W, 4) glTF emission (factor x strength x texture as stored)
    linear_emission: np.ndarray | None = None  # the same with the texture sRGB-decoded (the glTF core's)
    occlusion: np.ndarray | None = None        # (H, W) glTF occlusion, 1 + strength (ao - 1)
    color_wrap: str = "clamp"           # s: clamp | repeat | mirror (ggsample09 clamps; tiling materials repeat)
    color_wrap_t: str | None = None     # t, when it differs from s (glTF samplers)
    color_filter: str = "linear"        # linear | nearest (magnification and minification)


@dataclass(frozen=True)
class SceneObject:
    """A static object beside the turning one: a backdrop, a crossing polygon.

    Drawn with its own technique; ``model`` places it (it does not turn).
    """

    mesh: Mesh
    maps: SurfaceMaps
    technique: object = "phong"  # a catalogue name or a Technique (a loaded model's own)
    model: tuple = tuple(np.identity(4).ravel())
    params: tuple = ()
    double_sided: bool = False

    def model_matrix(self) -> np.ndarray:
        return np.asarray(self.model, dtype=np.float64).reshape(4, 4)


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
    base_model: tuple = tuple(np.identity(4).ravel())  # placed before turning (a tilt)
    extras: tuple[SceneObject, ...] = ()
    double_sided: bool = False
    # the glTF core's image-based light: "default" (the built-in studio), None (the
    # directional light only) or a bumpkit.render.environment.Environment
    environment: object = "default"
    background: str = "color"  # color: the clear colour (alpha 0); environment: the environment, opaque

    def __post_init__(self):
        if self.background not in BACKGROUNDS:
            raise ValueError(f"background {self.background!r}: choose from {', '.join(BACKGROUNDS)}")
        if self.normal_format not in NORMAL_FORMATS:
            raise ValueError(f"normal format {self.normal_format!r}: choose from {', '.join(NORMAL_FORMATS)}")

    def phase_at(self, seconds: float) -> float:
        """ggsample09's ``t = fmod(seconds, 5) / 5`` in [0, 1)."""
        return math.fmod(seconds, self.cycle_seconds) / self.cycle_seconds

    def model(self, phase: float) -> np.ndarray:
        """The model matrix at phase ``t``: a turn of ``2π · turns_per_cycle · t`` about +y."""
        spin = rotate_y(2.0 * math.pi * self.turns_per_cycle * math.fmod(phase, 1.0))
        return spin @ np.asarray(self.base_model, dtype=np.float64).reshape(4, 4)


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
