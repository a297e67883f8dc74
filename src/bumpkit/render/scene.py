"""What is drawn: mesh, maps, camera, light and the ggsample09 animation (docs/lecture/10-ggsample09.md)."""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from bumpkit import validation
from bumpkit.errors import InputError
from bumpkit.mesh import Mesh, ggsample09_sphere
from bumpkit.render.camera import Camera, multiply, rotate_y
from bumpkit.render.material import Lighting
from bumpkit.techniques.lighting import LIGHT_EYE

from bumpkit.validation import NORMAL_FORMATS  # noqa: F401 - the formats a Scene takes, named here too
from bumpkit.i18n import N_, Text

TWO_TURNS = 12.56637
"""ggsample09's angle for two turns (``12.56637f``, its literal for 4π, not ``4 · 3.141593``)."""

NO_HEIGHTS = np.zeros((1, 1), np.float32)
"""The ``height`` of a map set that brings no heights (a model's material without a bump or
displacement map): drawn as a flat field on the polygon wherever the technique places it
(:meth:`~bumpkit.techniques.model.Binding.draw_options`). Giving the set heights
(``replace(maps, height=...)``) ends that."""
NO_HEIGHTS.flags.writeable = False


@dataclass(frozen=True)
class SurfaceMaps:
    """The maps a scene is textured with; row 0 = top of the image.

    Arrays are float32, except where a loaded model's 8-bit image is kept as its uint8
    samples (``color``, ``emission``, ``metallic_roughness``: 0..255 for 0..1, RGB or RGBA,
    often the image itself; ``normal``: its RGBA8 texels), uploaded as they are. Colour and emission maps hold sRGB-encoded values: the glTF core reads
    them decoded (render/scene_textures.py's colour rule), the lecture's core as stored.

    ``color`` and ``height`` are always there (ggsample09's two); the others are optional
    and a technique that samples a missing one gets a neutral stand-in (white specular,
    mid gloss, transparent decal). Maps need not share a size: each is sampled by its
    own texture coordinates in [0, 1].
    """

    color: np.ndarray                   # (H, W, 4) in [0, 1] (or uint8; uint8 RGB: alpha 1): K_diff colour, alpha = coverage
    height: np.ndarray                  # (H, W) in [0, 1]
    name: str = "maps"
    specular: np.ndarray | None = None  # (H, W, 4) K_spec colour map
    gloss: np.ndarray | None = None     # (H, W) gloss in [0, 1], mapped to K_shi
    decal: np.ndarray | None = None     # (H, W, 4) decal colour + alpha
    # (H, W, 4) signed normal + height, instead of one made from ``height``; or uint8, the
    # texels 0.5 n + 0.5 and height of an 8-bit file (bumpkit.maps.decode_unorm8 reads them)
    normal: np.ndarray | None = None
    metallic_roughness: np.ndarray | None = None  # (H, W, 4) glTF's: G roughness, B metallic (times the factors)
    # per sampler ("color", "normal", ...): (2, 3, 3) float32, the matrices taking (uv0, 1)
    # and (uv1, 1) to the coordinate sampled, summed (glTF texCoord and
    # KHR_texture_transform); a sampler not named reads uv0 as it is
    uv_transforms: dict = field(default_factory=dict)
    emission: np.ndarray | None = None         # (H, W, 4) glTF emission texture as stored (times emissive_factor)
    color_srgb: bool = True             # the glTF core decodes ``color`` (False: linear data, read as stored)
    emission_srgb: bool = True          # the same for ``emission``
    occlusion: np.ndarray | None = None        # (H, W[, C]) glTF occlusion texture as stored, R read (strength: a uniform)
    # (layers, H, W, 4) float32: the glTF material extensions' textures packed into the layers
    # of a 2D texture array each, as the map kinds' records say (bumpkit.scenes.layer_maps)
    layer: np.ndarray | None = None            # the coat, transmission and thickness; the coat's normal
    layer_color: np.ndarray | None = None      # the sheen's colour (linear) and roughness; the specular layer's
    color_wrap: str = "clamp"           # s: clamp | repeat | mirror (ggsample09 clamps; tiling materials repeat)
    color_wrap_t: str | None = None     # t, when it differs from s (glTF samplers)
    color_filter: str = "linear"        # linear | nearest (magnification and minification)
    # per sampler ("color", "normal", "metallic_roughness_map", ...): the file's
    # bumpkit.mesh.model.TextureSampling, which wins over the color_* fields and each map
    # kind's own wrap and filters (bumpkit.gl.texture_sampling)
    samplers: dict = field(default_factory=dict)
    # maps of kinds without a field of their own (bumpkit.map_kinds.MAP_KINDS: a kind added
    # there needs no field here), by kind name
    extra: dict = field(default_factory=dict)

    def array(self, kind: str) -> np.ndarray | None:
        """The map of material kind ``kind`` (its field, else :attr:`extra`), or None."""
        return getattr(self, kind) if kind in _surface_fields() else self.extra.get(kind)

    @property
    def no_heights(self) -> bool:
        """True for a map set without heights of its own (:data:`NO_HEIGHTS`)."""
        return self.height is NO_HEIGHTS


@lru_cache(maxsize=1)
def _surface_fields() -> frozenset[str]:
    from dataclasses import fields

    return frozenset(f.name for f in fields(SurfaceMaps))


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
    pose: object = None  # a bumpkit.mesh.deformation.Pose where the mesh is posed in the vertex stage

    def model_matrix(self) -> np.ndarray:
        return np.asarray(self.model, dtype=np.float64).reshape(4, 4)


@dataclass(frozen=True)
class Scene:
    """A mesh turning about y under a fixed camera and a directional light.

    Time is given as ggsample09's phase ``t`` (the fraction of the animation cycle that has
    passed): the model turns by ``2π · turns_per_cycle · t`` (:meth:`spin_angle`, in
    float32 as the original computes it). ggsample09 computes
    ``t = fmod(seconds, 5) / 5`` and turns twice per cycle, so ``t = 0.5`` is one full turn
    and looks like ``t = 0``. :meth:`phase_at` converts seconds.
    """

    mesh: Mesh
    maps: SurfaceMaps
    camera: Camera = field(default_factory=Camera)
    light_eye: tuple[float, float, float] = LIGHT_EYE.default  # ggsample09's (4, 5, 6)
    lighting: Lighting = field(default_factory=Lighting)
    cycle_seconds: float = 5.0
    turns_per_cycle: float = 2.0
    clear_color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 0.0)
    nz: float = validation.DEFAULT_NZ
    normal_format: str = "rgba8"
    base_model: tuple = tuple(np.identity(4).ravel())  # placed before turning (a tilt)
    extras: tuple[SceneObject, ...] = ()
    double_sided: bool = False
    # the glTF core's image-based light: "default" (the built-in studio), None (the
    # directional light only) or a bumpkit.render.environment.Environment
    environment: object = "default"
    background: str = "color"  # color: the clear colour (alpha 0); environment: the environment, opaque
    # the file's lights (glTF KHR_lights_punctual: bumpkit.mesh.gltf_lights.PunctualLight,
    # world space), shone beside the directional light_eye unless default_light is False
    lights: tuple = ()
    default_light: bool = True
    pose: object = None  # a bumpkit.mesh.deformation.Pose where the mesh is posed in the vertex stage

    def __post_init__(self):
        check_scene(self)
        if self.background not in validation.BACKGROUNDS.values():  # the Scene's own words
            raise InputError(Text(N_("background {background}: choose from {names}"), background=repr(self.background), names=', '.join(validation.BACKGROUNDS.values())))

    def posed(self, **changes) -> Scene:
        """This scene with only :data:`POSE_FIELDS` changed (a model's animation, frame by
        frame): made without :func:`check_scene`, which reads none of them, so the frame
        does not check again the camera and lighting it was built with."""
        others = sorted(set(changes) - set(POSE_FIELDS))
        if others:
            raise TypeError(f"Scene.posed changes only {', '.join(POSE_FIELDS)}, not {', '.join(others)}")
        out = copy.copy(self)
        for name, value in changes.items():
            object.__setattr__(out, name, value)  # frozen: set once, on the new copy
        return out

    def phase_at(self, seconds: float) -> float:
        """ggsample09's ``t = fmod(seconds, 5) / 5`` in [0, 1); ``seconds`` finite, >= 0."""
        return math.fmod(validation.seconds(seconds), self.cycle_seconds) / self.cycle_seconds

    @property
    def spin_rate(self) -> np.float32:
        """Radians per cycle as float32: ggsample09's ``12.56637f`` for its two turns,
        scaled for other turn counts."""
        return np.float32(TWO_TURNS * self.turns_per_cycle / 2.0)

    def spin_angle(self, phase: float) -> np.float32:
        """The turn at phase ``t`` as the original computes it: ``12.56637f * t`` with
        ``t`` a float32 (``static_cast<float>(fmod(time, 5) / 5)``), in float32."""
        return self.spin_rate * np.float32(math.fmod(validation.phase(phase), 1.0))

    def model(self, phase: float) -> np.ndarray:
        """The float32 model matrix at phase ``t`` (finite, >= 0): :meth:`spin_angle` about +y, after
        ``base_model``. With no base (ggsample09) it is the rotation alone, so that
        ``view · model`` is the original's ``mv.rotateY(12.56637f * t)`` to the bit
        (multiplying by an identity would turn some of its -0 into +0)."""
        spin = rotate_y(self.spin_angle(phase))
        base = np.asarray(self.base_model, dtype=np.float64).reshape(4, 4)
        if np.array_equal(base, np.identity(4)):
            return spin
        return multiply(spin, base)


POSE_FIELDS = ("pose", "lights", "extras")
"""The :class:`Scene` fields a model's animation changes per frame (the meshes' poses, the
file's lights, the other objects); :func:`check_scene` reads none of them
(:meth:`Scene.posed`)."""


def check_scene(scene: Scene) -> None:
    """Refuse settings that cannot make a picture (one-line :class:`InputError`): a light
    of zero length or out of range, a cycle of no length, a camera that looks nowhere,
    lighting outside the parameters' ranges, nz out of range, an unknown normal format."""
    from bumpkit.techniques.lighting import LIGHT_EYE, LIGHTING_PARAMETERS

    validation.normal_format(scene.normal_format)
    validation.nz(scene.nz)
    validation.positive(scene.cycle_seconds, "cycle length")
    validation.number(scene.turns_per_cycle, "turns per cycle")
    LIGHT_EYE.check(scene.light_eye)
    ranges = {p.name: p for p in LIGHTING_PARAMETERS}
    for name, value in scene.lighting.uniforms().items():
        ranges[name].check(value)
    colour = validation.vector(scene.clear_color, "clear colour", 4)
    if not all(0.0 <= c <= 1.0 for c in colour):
        raise InputError(Text(N_("clear colour {vector_text}: must be 4 numbers in 0..1"), vector_text=validation.vector_text(colour)))
    check_camera(scene.camera)


def check_camera(camera: Camera) -> None:
    """A camera that can look: eye and target apart, ``up`` not along the line of sight,
    ``0 < fovy < π`` and ``0 < near < far``."""
    eye = np.asarray(validation.vector(camera.eye, "camera eye", 3))
    target = np.asarray(validation.vector(camera.target, "camera target", 3))
    up = np.asarray(validation.direction(camera.up, "camera up"))
    sight = target - eye
    if not np.any(sight):
        raise InputError(Text(N_("camera eye {vector_text}: equals its target; the camera looks nowhere"), vector_text=validation.vector_text(eye)))
    cross = np.cross(sight / np.linalg.norm(sight), up / np.linalg.norm(up))
    if np.linalg.norm(cross) < 1e-6:
        raise InputError(Text(N_("camera up {vector_text}: is along the line of sight; it must point across it"), vector_text=validation.vector_text(up)))
    validation.number(camera.fovy, "camera fovy", low=0.0, high=math.pi - 1e-6, low_open=True)
    near = validation.positive(camera.near, "camera near")
    far = validation.number(camera.far, "camera far")
    if not far > near:
        raise InputError(Text(N_("camera far {far}: must be beyond near ({near})"), far=format(far, "g"), near=format(near, "g")))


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
