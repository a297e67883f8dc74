"""What the model loaders return: world-space meshes, each with a material in the lecture's terms.

A :class:`MaterialDesc` holds the lecture's material maps (docs/lecture/index.md):
K_diff map (``base_color_texture``), K_spec map (``specular_texture``), K_shi or gloss map
(``gloss_texture``), alpha map (``alpha_texture``), bump (height) or normal map, and a
displacement map. glTF's metallic-roughness values land on these fields by the rule in
:mod:`bumpkit.mesh.pbr`; OBJ/MTL's ``map_Kd map_Ks map_Ns map_d bump norm disp`` land on
them directly.

Texture images are ``(H, W, C)`` with row 0 at the top of the image, which is texture
coordinate t = 0 (the glTF convention, and bumpkit's upload order): uint8 samples as an
8-bit file stores them (uploaded as they are, no float copy), or float32 in [0, 1] (16-bit
files, made images); :func:`unit_floats` reads either as float32.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Literal

import numpy as np

from bumpkit.mesh.material_layers import MaterialLayers
from bumpkit.mesh.mesh import Mesh

Wrap = Literal["repeat", "clamp", "mirror"]
Filter = Literal[
    "nearest", "linear",
    "nearest_mipmap_nearest", "linear_mipmap_nearest",
    "nearest_mipmap_linear", "linear_mipmap_linear",
]
AlphaMode = Literal["OPAQUE", "MASK", "BLEND"]
RGB = tuple[float, float, float]
RGBA = tuple[float, float, float, float]

WRAP_MODES: tuple[str, ...] = ("repeat", "clamp", "mirror")
FILTERS: tuple[str, ...] = (
    "nearest", "linear",
    "nearest_mipmap_nearest", "linear_mipmap_nearest",
    "nearest_mipmap_linear", "linear_mipmap_linear",
)
ALPHA_MODES: tuple[str, ...] = ("OPAQUE", "MASK", "BLEND")


def unit_floats(image: np.ndarray) -> np.ndarray:
    """A texture image as float32 in [0, 1]: uint8 samples ``k`` as ``k / 255``, float32 as it is."""
    if image.dtype == np.uint8:
        out = image.astype(np.float32)
        out /= np.float32(255.0)
        return out
    return image


@dataclass(frozen=True)
class TextureSampling:
    """How a texture is read, as its file's sampler says (glTF ``samplers``): the wrap along
    s and t and the magnification and minification filters (glTF's defaults: repeat, and
    where the file names no filter, linear and trilinear)."""

    wrap_s: Wrap = "repeat"
    wrap_t: Wrap = "repeat"
    mag_filter: Filter = "linear"
    min_filter: Filter = "linear_mipmap_linear"


@dataclass(frozen=True)
class TextureRef:
    """An image with the sampler state it is to be read with.

    ``image`` is uint8 (8-bit samples as stored) or float32 in [0, 1], ``(H, W, C)``, row 0
    = top of the image = t 0, ``C`` in 1..4 (L, LA, RGB, RGBA). The array is read-only: textures that use the same image share
    it. ``srgb`` says the samples are sRGB-encoded colour (glTF base colour and emissive
    maps; OBJ ``map_Kd``/``map_Ke``); everything else is linear data. Single-value maps
    (alpha, gloss, height) read their alpha channel when they have one (LA, RGBA), else
    their first channel.
    """

    image: np.ndarray
    source: str
    wrap_s: Wrap = "repeat"
    wrap_t: Wrap = "repeat"
    mag_filter: Filter = "linear"
    min_filter: Filter = "linear_mipmap_linear"
    texcoord: int = 0
    srgb: bool = False
    # KHR_texture_transform: the 3 x 3 matrix (row-major) taking (u, v, 1) of the texcoord
    # set to the coordinate sampled; None: the identity
    uv_transform: tuple[float, ...] | None = None

    def __post_init__(self):
        image = self.image
        if image.dtype not in (np.uint8, np.float32) or image.ndim != 3 or not 1 <= image.shape[2] <= 4:
            raise ValueError(f"{self.source}: texture image must be uint8 or float32 (H, W, 1..4), "
                             f"got {image.dtype} {image.shape}")
        for name in ("wrap_s", "wrap_t"):
            if getattr(self, name) not in WRAP_MODES:
                raise ValueError(f"{self.source}: {name} {getattr(self, name)!r} is not one of {', '.join(WRAP_MODES)}")
        for name in ("mag_filter", "min_filter"):
            if getattr(self, name) not in FILTERS:
                raise ValueError(f"{self.source}: {name} {getattr(self, name)!r} is not one of {', '.join(FILTERS)}")
        if self.mag_filter not in ("nearest", "linear"):
            raise ValueError(f"{self.source}: mag_filter must be nearest or linear, got {self.mag_filter!r}")

    @property
    def sampling(self) -> TextureSampling:
        """Its wrap modes and filters (:class:`TextureSampling`)."""
        return TextureSampling(self.wrap_s, self.wrap_t, self.mag_filter, self.min_filter)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in texels."""
        return self.image.shape[1], self.image.shape[0]

    def plane(self) -> np.ndarray:
        """The channel a single-value map reads (H, W), samples as stored: alpha when it
        has one (LA, RGBA), else its first channel."""
        image = self.image
        return image[..., -1] if image.shape[2] in (2, 4) else image[..., 0]

    def single(self) -> np.ndarray:
        """:meth:`plane` as float32 in [0, 1]."""
        return unit_floats(self.plane())


@dataclass(frozen=True)
class MaterialDesc:
    """A surface in the lecture's Blinn-Phong terms, with its maps.

    Lighting reads, per fragment (docs/lecture/01-lighting.md, docs/lecture/02-material-mapping.md):

    * K_diff = ``diffuse`` ⊗ ``base_color_texture`` (RGB); ``diffuse`` is ``base_color``'s
      RGB times (1 - ``metallic``) (see :mod:`bumpkit.mesh.pbr`).
    * K_spec = ``specular`` ⊗ ``specular_texture`` (RGB).
    * K_shi = ``shininess`` · g, g from ``gloss_texture`` (single value, [0, 1]).
    * alpha (coverage) = ``alpha`` · a_map · a_vertex, each factor applied once: ``alpha``
      is ``base_color``'s fourth component (glTF baseColorFactor.a, MTL ``d``), a_map
      the single value of ``alpha_texture`` (glTF: the base colour texture's alpha
      channel, the same image as ``base_color_texture``; MTL: ``map_d``), a_vertex the
      mesh's vertex colour alpha (glTF COLOR_0). ``base_color_texture``'s own alpha is
      not a factor: it counts only as ``alpha_texture``. ``alpha_mode`` OPAQUE ignores
      alpha (coverage 1), MASK discards fragments with alpha < ``alpha_cutoff`` (the
      lecture's cutout, threshold 0.5), BLEND blends. :meth:`alpha_map` and
      :meth:`vertex_alpha` are the two factors the renderer multiplies.
    * ``normal_texture``: a tangent-space normal map (+Y up, glTF/OpenGL convention),
      its xy scaled by ``normal_scale``. ``bump_texture``: a height map, slopes scaled by
      ``bump_scale``. ``displacement_texture``: heights that move the geometry
      (times ``displacement_scale``).
    * ``occlusion_texture`` (first channel) scales ambient light:
      ``1 + occlusion_strength · (ao - 1)``. ``emissive`` ⊗ ``emissive_texture`` ·
      ``emissive_strength`` is added. ``unlit`` materials show their base colour.
    * ``layers``: the glTF material extensions' layers over the metallic-roughness BRDF
      (:class:`~bumpkit.mesh.material_layers.MaterialLayers`; the default: none).
    * ``metallic``, ``roughness`` and ``metallic_roughness_texture`` (glTF: G =
      roughness, B = metallic, both scaled by the factors) are kept as the file gives
      them; ``specular``, ``shininess`` and ``diffuse`` already hold the factors' mapping.
    * ``lighting``: the lighting core the material is authored for, and the one it is
      drawn with unless told otherwise: ``pbr`` (glTF's metallic-roughness BRDF) for glTF
      materials, ``blinn-phong`` (the lecture's) for OBJ/MTL ones.
    """

    name: str = "default"
    base_color: RGBA = (0.6, 0.6, 0.6, 1.0)
    base_color_texture: TextureRef | None = None
    specular: RGB = (0.4, 0.4, 0.4)
    specular_texture: TextureRef | None = None
    shininess: float = 40.0
    gloss_texture: TextureRef | None = None
    alpha_texture: TextureRef | None = None
    alpha_mode: AlphaMode = "OPAQUE"
    alpha_cutoff: float = 0.5
    double_sided: bool = False
    normal_texture: TextureRef | None = None
    normal_scale: float = 1.0
    bump_texture: TextureRef | None = None
    bump_scale: float = 1.0
    displacement_texture: TextureRef | None = None
    displacement_scale: float = 1.0
    occlusion_texture: TextureRef | None = None
    occlusion_strength: float = 1.0
    emissive: RGB = (0.0, 0.0, 0.0)
    emissive_texture: TextureRef | None = None
    metallic: float = 0.0
    roughness: float = 1.0
    metallic_roughness_texture: TextureRef | None = None
    lighting: str = "blinn-phong"
    emissive_strength: float = 1.0  # KHR_materials_emissive_strength: multiplies the emission
    unlit: bool = False             # KHR_materials_unlit: the base colour is the picture
    layers: MaterialLayers = MaterialLayers()  # ior, specular, clearcoat, sheen, transmission, volume
    # the layers' textures (glTF material extensions), each times its factor in ``layers``:
    # clearcoat R, clearcoat roughness G, transmission R, thickness G, sheen colour RGB (sRGB),
    # sheen roughness A, specular colour RGB (sRGB), specular A; the coat's tangent-space
    # normal RGB (+Y up, x and y times clearcoat_normal_scale)
    clearcoat_texture: TextureRef | None = None
    clearcoat_roughness_texture: TextureRef | None = None
    clearcoat_normal_texture: TextureRef | None = None
    clearcoat_normal_scale: float = 1.0
    transmission_texture: TextureRef | None = None
    thickness_texture: TextureRef | None = None
    sheen_color_texture: TextureRef | None = None
    sheen_roughness_texture: TextureRef | None = None
    specular_color_texture: TextureRef | None = None
    specular_weight_texture: TextureRef | None = None

    def __post_init__(self):
        if self.lighting not in ("blinn-phong", "pbr"):
            raise ValueError(f"material {self.name!r}: lighting {self.lighting!r} is not blinn-phong or pbr")
        if self.alpha_mode not in ALPHA_MODES:
            raise ValueError(f"material {self.name!r}: alpha_mode {self.alpha_mode!r} is not one of {', '.join(ALPHA_MODES)}")

    @property
    def alpha(self) -> float:
        """The constant alpha: ``base_color``'s fourth component."""
        return self.base_color[3]

    def alpha_map(self) -> np.ndarray:
        """The coverage's texture part, (H, W) float32: ``alpha · a_map``, or
        ``alpha`` as a 1 x 1 map without an alpha map, or 1 for OPAQUE."""
        if self.alpha_mode == "OPAQUE":
            return np.ones((1, 1), np.float32)
        if self.alpha_texture is None:
            return np.full((1, 1), self.alpha, np.float32)
        return (self.alpha_texture.single() * np.float32(self.alpha)).astype(np.float32)

    def vertex_alpha(self, colors: np.ndarray | None) -> np.ndarray | None:
        """Vertex colours (N, 4) with the coverage's vertex part as their alpha: as given,
        or 1 for OPAQUE (COLOR_0's RGB still tints the base colour)."""
        if colors is None or self.alpha_mode != "OPAQUE":
            return colors
        out = np.array(colors, dtype=np.float32)
        out[:, 3] = 1.0
        return out

    @property
    def diffuse(self) -> RGB:
        """K_diff without its map: ``base_color`` RGB · (1 - metallic)."""
        keep = 1.0 - self.metallic
        return tuple(c * keep for c in self.base_color[:3])  # type: ignore[return-value]

    @property
    def needs_tangents(self) -> bool:
        """True when a map is expressed in tangent space (normal, bump, displacement, the coat's normal)."""
        return any(t is not None for t in (self.normal_texture, self.bump_texture, self.displacement_texture,
                                           self.clearcoat_normal_texture))

    def textures(self) -> dict[str, TextureRef]:
        """The maps that are set, by field name."""
        names = (f.name for f in fields(self) if f.name.endswith("_texture"))
        return {n: getattr(self, n) for n in names if getattr(self, n) is not None}


@dataclass(frozen=True)
class CameraDesc:
    """A camera of the file (glTF ``cameras`` on nodes): where it is and how it sees.

    ``world`` is its node's world matrix (4, 4) float64: the camera looks down its local
    -z with +y up (glTF). ``yfov`` in radians; ``zfar`` None means infinite;
    ``aspect_ratio`` as the file gives it (None: the picture's). ``kind`` is
    ``perspective`` or ``orthographic``."""

    name: str
    world: np.ndarray
    kind: str = "perspective"
    yfov: float = 0.5
    znear: float = 0.01
    zfar: float | None = None
    aspect_ratio: float | None = None

    @property
    def eye(self) -> np.ndarray:
        return self.world[:3, 3].astype(np.float64)

    @property
    def forward(self) -> np.ndarray:
        f = self.world[:3, :3] @ np.array([0.0, 0.0, -1.0])
        return f / np.linalg.norm(f)

    @property
    def up(self) -> np.ndarray:
        u = self.world[:3, :3] @ np.array([0.0, 1.0, 0.0])
        return u / np.linalg.norm(u)


@dataclass(frozen=True)
class Model:
    """A loaded file: world-space meshes (scene graph flattened), each with a material index.

    ``meshes[k] = (mesh, m)`` draws ``mesh`` with ``materials[m]``. Positions, normals and
    tangents are in world space; front faces are counter-clockwise.
    """

    meshes: list[tuple[Mesh, int]]
    materials: list[MaterialDesc]
    source: Path
    notes: list[str] = field(default_factory=list)
    cameras: list[CameraDesc] = field(default_factory=list)  # the file's own, in scene order
    animations: list[tuple[str, float]] = field(default_factory=list)  # the file's clips: (name, seconds)
    posed: tuple[str, float] | None = None  # the clip and time the meshes are posed at (None: at rest)
    lights: list = field(default_factory=list)  # glTF KHR_lights_punctual: bumpkit.mesh.gltf_lights.PunctualLight, world space

    def __post_init__(self):
        for mesh, index in self.meshes:
            if not 0 <= index < len(self.materials):
                raise ValueError(f"{self.source}: mesh {mesh.name!r} uses material {index}, which does not exist")

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds of every vertex: ``(min xyz, max xyz)`` as float64 arrays."""
        used = [m.positions for m, _ in self.meshes if m.vertex_count]
        if not used:
            raise ValueError(f"{self.source}: the model has no vertices")
        lows = np.array([p.min(axis=0) for p in used], dtype=np.float64)
        highs = np.array([p.max(axis=0) for p in used], dtype=np.float64)
        return lows.min(axis=0), highs.max(axis=0)

    @property
    def triangle_count(self) -> int:
        return sum(m.triangle_count for m, _ in self.meshes)

    @property
    def vertex_count(self) -> int:
        return sum(m.vertex_count for m, _ in self.meshes)

    def material_of(self, k: int) -> MaterialDesc:
        """The material of ``meshes[k]``."""
        return self.materials[self.meshes[k][1]]
