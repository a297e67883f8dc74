"""Map kinds as data: one :class:`MapKind` record per map a shader samples, in :data:`MAP_KINDS`.

Every other table of maps is read from here: the sampler-name -> texture-unit table
(:data:`bumpkit.gl.textures.SAMPLER_UNITS`, the environment's samplers included as
renderer-owned kinds), the GLSL declarations (``shaders/common/samplers.glsl`` and
``shaders/common/environment.glsl``, held to this table both ways by
tests/gl/test_sampler_units.py), the :class:`~bumpkit.render.scene.SurfaceMaps` field a
kind's array comes in, the texture :class:`~bumpkit.render.scene_textures.SceneTextures`
makes of it (format, mipmaps, colour space, wrap, the stand-in for a missing map, or the
special builder the record names), the texture-coordinate transforms a model's material
carries, and the glTF and MTL slots the importers read (:func:`gltf_texture_slots`,
:func:`mtl_texture_slots`: the importers loop over them).

A stand-in is the texel a missing map is read as, chosen so that the picture is the one
without the map: white specular (K_spec unchanged), gloss 0.5, a transparent decal, white
metallic-roughness and occlusion (the factors unchanged), black emission. A one-value
stand-in makes a one-channel texture.

Adding a technique with a new map kind: a record here (its unit the next free one; its
declaration in ``samplers.glsl``, its unit binding, its texture and stand-in, its
``--map KIND=FILE`` and the viewer's drop target follow), the chunk that samples it, and
the technique's catalogue entry, which declares the chunk (:class:`bumpkit.techniques.chunks.Chunk`); its
maps come in :attr:`SurfaceMaps.extra <bumpkit.render.scene.SurfaceMaps>` until it earns a
field. tests/render/test_map_kinds.py walks through it.

numpy-free and GL-free (the command line's parser reads the kinds' names): the names of
formats are words, the gl/ layer turns them into textures. Not to be confused with
:mod:`bumpkit.io.map_kinds`, which tells from a file's samples what kind of map it looks like.
"""

from __future__ import annotations

from dataclasses import dataclass

OWNERS = ("material", "derived", "environment", "frame")
"""Who fills a kind's sampler: the map set (a :class:`SurfaceMaps` field), the renderer
from the map set's other maps (Blinn's offsets, the normalisation cube), the scene's
environment and the renderer's tables (:mod:`bumpkit.render.environment_textures`), or the
frame being drawn (:mod:`bumpkit.render.scene_behind`: what lies behind a transmissive
surface; the stand-in, nothing behind, where a frame has no such pass)."""

FORMATS = ("rgba8", "r32f", "stored", "special")
"""How a material kind's array becomes texels (bumpkit.gl.textures): ``rgba8`` 8-bit RGBA
(grey and RGB expanded, alpha 1), ``r32f`` one float channel, ``stored`` as the samples
come (one channel: R32F; uint8: RGBA8; float: RGBA16F), ``special``: made by the builder
the record names."""

COLOUR_SPACES = ("linear", "srgb")
"""``srgb``: sRGB-encoded colour, decoded by the glTF core (the colour rule of
render/scene_textures.py) unless the map set's ``<field>_srgb`` says it holds linear data;
``linear``: read as stored."""


CHANNELS = "rgba"
"""A texel's channels by name, in order (GLSL's swizzle letters)."""


@dataclass(frozen=True)
class PackedLayer:
    """One layer of a 2D-array kind: the material textures whose channels are packed into it.

    ``name``: the layer's word (GLSL's ``<SAMPLER>_<NAME>`` is its index, e.g.
    ``LAYER_MAP_COAT_NORMAL``); ``sources``: (MaterialDesc field, the texture's channels,
    this layer's channels), as many of each, e.g. ``("thickness_texture", "g", "a")``;
    ``fill``: the texel of the channels no texture gives (white: the factors unchanged; a
    normal layer's flat (0.5, 0.5, 1): the surface's normal)."""

    name: str
    sources: tuple[tuple[str, str, str], ...]
    fill: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)

    def __post_init__(self):
        for field, read, into in self.sources:
            if len(read) != len(into) or not set(read + into) <= set(CHANNELS):
                raise ValueError(f"packed layer {self.name}: {field} reads {read!r} into {into!r}, "
                                 f"not as many of {CHANNELS}")

    def channel_text(self) -> str:
        """The layer's channels in words, e.g. ``R clearcoat_texture.r, G clearcoat_roughness_texture.g``."""
        return ", ".join(f"{into.upper()} {field}.{read}" for field, read, into in self.sources)


@dataclass(frozen=True)
class MapKind:
    """One kind of map: its sampler and every fact about how it is read.

    ``name``: the kind's word (``--map NAME=FILE``) and, for a material kind, the
    :class:`~bumpkit.render.scene.SurfaceMaps` field its array comes in; ``sampler`` the
    GLSL uniform (``glsl`` its type) bound to texture ``unit``. ``stand_in``: the texel of
    a missing map (``stand_in_dtype`` its samples' type), None where the map is always
    there. ``builder``: the :class:`~bumpkit.render.scene_textures.SceneTextures` method
    (``_build_<builder>``) for a map that is not just uploaded. ``uv_transform``: the
    sampler reads the texture-coordinate set and transform a model's material gives it
    (``SurfaceMaps.uv_transforms``, ``shaders/common/texture_coordinates.glsl``).
    ``material_fields``: the :class:`~bumpkit.mesh.model.MaterialDesc` textures it is made
    from; ``gltf``: the glTF material's texture slots; ``mtl``: the MTL map statements
    (lower case, as the importer reads them). ``reads``: the file reader of
    :mod:`bumpkit.io.map_files` (``color``, ``height``, ``normal``, ``values``: the samples
    as stored, scaled to [0, 1]). ``colour_fields``: material fields of a linear kind whose
    images are sRGB colour all the same (a packed kind's colour part, decoded as it is packed).
    A ``gltf`` slot ``EXTENSION/slot`` is a texture of the material's extension.
    ``layers``: a ``sampler2DArray`` kind's layers (:class:`PackedLayer`), what its
    material fields are packed into on loading (:mod:`bumpkit.scenes.layer_maps`); its
    array comes as (layers, H, W, 4).
    """

    name: str
    sampler: str
    unit: int
    description: str
    owner: str = "material"
    glsl: str = "sampler2D"
    format: str = "rgba8"
    mips: bool = False
    repeat: bool = True
    colour_space: str = "linear"
    channels: tuple[int, ...] = (1, 3, 4)
    stand_in: tuple[float, ...] | None = None
    stand_in_dtype: str = "float32"
    builder: str | None = None
    uv_transform: bool = False
    material_fields: tuple[str, ...] = ()
    gltf: tuple[str, ...] = ()
    mtl: tuple[str, ...] = ()
    reads: str = "values"
    colour_fields: tuple[str, ...] = ()
    layers: tuple[PackedLayer, ...] = ()

    def __post_init__(self):
        if self.owner not in OWNERS:
            raise ValueError(f"map kind {self.name}: owner {self.owner!r} is none of {', '.join(OWNERS)}")
        if self.format not in FORMATS:
            raise ValueError(f"map kind {self.name}: format {self.format!r} is none of {', '.join(FORMATS)}")
        if self.colour_space not in COLOUR_SPACES:
            raise ValueError(f"map kind {self.name}: colour space {self.colour_space!r} is none of "
                             f"{', '.join(COLOUR_SPACES)}")
        if (self.format == "special") != (self.builder is not None):
            raise ValueError(f"map kind {self.name}: a special format names its builder, and only it")
        if bool(self.layers) != (self.glsl == "sampler2DArray"):
            raise ValueError(f"map kind {self.name}: a 2D array declares its layers, and only it")
        packed = [field for layer in self.layers for field, _, _ in layer.sources]
        if self.layers and set(packed) != set(self.material_fields):
            raise ValueError(f"map kind {self.name}: its layers pack {sorted(set(packed))}, "
                             f"not its material fields {sorted(self.material_fields)}")

    def stand_in_array(self):
        """The stand-in as a 1 x 1 map: (1, 1) for one value, else (1, 1, C); a 2D array's
        (layers, 1, 1, 4), each layer its fill."""
        import numpy as np

        if self.stand_in is None:
            raise ValueError(f"map kind {self.name}: has no stand-in (the map is always there)")
        if self.layers:
            return np.array([[[layer.fill]] for layer in self.layers], dtype=self.stand_in_dtype)
        shape = (1, 1) if len(self.stand_in) == 1 else (1, 1, len(self.stand_in))
        return np.full(shape, self.stand_in, dtype=self.stand_in_dtype)

    def is_colour(self, field: str) -> bool:
        """True where the material field's images hold sRGB-encoded colour."""
        return self.colour_space == "srgb" or field in self.colour_fields

    @property
    def field(self) -> str | None:
        """The :class:`SurfaceMaps` field of a material kind (its name), else None."""
        return self.name if self.owner == "material" else None


_KINDS = (
    MapKind("color", "color", 0, "diffuse colour map (K_diff), alpha = coverage", format="special",
            builder="color", colour_space="srgb", channels=(1, 2, 3, 4), uv_transform=True,
            material_fields=("base_color_texture", "alpha_texture"), gltf=("baseColorTexture",),
            mtl=("map_kd", "map_d"), reads="color"),
    MapKind("normal", "normal", 1, "normal map, alpha = height", format="special", builder="normal",
            channels=(3, 4), uv_transform=True, material_fields=("normal_texture",), gltf=("normalTexture",),
            mtl=("norm", "bump"), reads="normal"),
    MapKind("specular", "specular_map", 2, "specular colour map (K_spec)", stand_in=(1.0, 1.0, 1.0, 1.0),
            material_fields=("specular_texture",), mtl=("map_ks",)),
    MapKind("gloss", "gloss_map", 3, "gloss map (K_shi)", format="r32f", channels=(1,), stand_in=(0.5,),
            material_fields=("gloss_texture",), mtl=("map_ns",)),
    MapKind("decal", "decal_map", 4, "decal with alpha", repeat=False, channels=(4,),
            stand_in=(0.0, 0.0, 0.0, 0.0)),
    MapKind("height", "height_map", 5, "height field, red channel, mipmapped", format="special", builder="height",
            channels=(1,), material_fields=("displacement_texture", "bump_texture"), mtl=("disp", "bump"),
            reads="height"),
    MapKind("offset_map", "offset_map", 6, "Blinn's (b_u, b_v), signed", owner="derived", format="special",
            builder="offsets"),
    MapKind("normalize_cube", "normalize_cube", 7, "normalisation cube map (Dot3)", owner="derived",
            glsl="samplerCube", format="special", builder="normalize_cube"),
    MapKind("metallic_roughness", "metallic_roughness_map", 8, "glTF metallic-roughness, G roughness, B metallic",
            mips=True, channels=(3, 4), stand_in=(1.0, 1.0, 1.0, 1.0), uv_transform=True,
            material_fields=("metallic_roughness_texture",), gltf=("metallicRoughnessTexture",)),
    MapKind("environment_specular", "environment_specular", 9, "the environment's prefiltered radiance",
            owner="environment", format="special", builder="environment"),
    MapKind("brdf_lut", "brdf_lut", 10, "the split-sum table (A, B) and the sheen's albedo E (B), over (n.v, roughness)",
            owner="environment", format="special", builder="environment"),
    MapKind("occlusion", "occlusion_map", 11, "glTF occlusion (R); its strength is a uniform", format="stored",
            mips=True, stand_in=(1.0,), uv_transform=True, material_fields=("occlusion_texture",),
            gltf=("occlusionTexture",)),
    MapKind("emission", "emissive_map", 12, "glTF emission, factor and strength applied", mips=True,
            colour_space="srgb", stand_in=(0.0, 0.0, 0.0, 0.0), stand_in_dtype="uint8", uv_transform=True,
            material_fields=("emissive_texture",), gltf=("emissiveTexture",), mtl=("map_ke",), reads="color"),
    MapKind("scene_behind", "scene_behind", 13,
            "KHR_materials_transmission: the frame's opaque objects and background, linear light, mipmapped",
            owner="frame", format="special", builder="scene_behind", repeat=False, stand_in=(0.0, 0.0, 0.0, 0.0)),
    # the material extensions' textures, packed on loading into the layers of two 2D arrays (TEXTURE_UNITS)
    MapKind("layer", "layer_map", 14, "glTF layers: the coat, transmission and thickness; the coat's normal",
            glsl="sampler2DArray", format="stored", mips=True, channels=(4,), stand_in=(1.0, 1.0, 1.0, 1.0),
            uv_transform=True,
            material_fields=("clearcoat_texture", "clearcoat_roughness_texture", "transmission_texture",
                             "thickness_texture", "clearcoat_normal_texture"),
            gltf=("KHR_materials_clearcoat/clearcoatTexture", "KHR_materials_clearcoat/clearcoatRoughnessTexture",
                  "KHR_materials_transmission/transmissionTexture", "KHR_materials_volume/thicknessTexture",
                  "KHR_materials_clearcoat/clearcoatNormalTexture"),
            layers=(PackedLayer("coat", (("clearcoat_texture", "r", "r"), ("clearcoat_roughness_texture", "g", "g"),
                                         ("transmission_texture", "r", "b"), ("thickness_texture", "g", "a"))),
                    PackedLayer("coat_normal", (("clearcoat_normal_texture", "rgb", "rgb"),),
                                fill=(0.5, 0.5, 1.0, 1.0)))),
    MapKind("layer_color", "layer_color_map", 15, "glTF layers: the sheen's colour and roughness; the specular's",
            glsl="sampler2DArray", format="stored", mips=True, channels=(4,), stand_in=(1.0, 1.0, 1.0, 1.0),
            uv_transform=True,
            material_fields=("sheen_color_texture", "sheen_roughness_texture", "specular_color_texture",
                             "specular_weight_texture"),
            gltf=("KHR_materials_sheen/sheenColorTexture", "KHR_materials_sheen/sheenRoughnessTexture",
                  "KHR_materials_specular/specularColorTexture", "KHR_materials_specular/specularTexture"),
            colour_fields=("sheen_color_texture", "specular_color_texture"),
            layers=(PackedLayer("sheen", (("sheen_color_texture", "rgb", "rgb"), ("sheen_roughness_texture", "a", "a"))),
                    PackedLayer("specular", (("specular_color_texture", "rgb", "rgb"),
                                             ("specular_weight_texture", "a", "a"))))),
)

MAP_KINDS: dict[str, MapKind] = {kind.name: kind for kind in _KINDS}
"""Every map kind by name, in unit order."""

BY_SAMPLER: dict[str, MapKind] = {kind.sampler: kind for kind in _KINDS}
"""The same kinds by sampler name (what a program declares)."""

MATERIAL_KINDS: tuple[MapKind, ...] = tuple(kind for kind in _KINDS if kind.owner == "material")
"""The kinds a map set brings (its :class:`SurfaceMaps` fields)."""

TEXTURE_UNITS = 16
"""Texture units a program may read (WebGL2's guaranteed 16 per stage, 0..15: all taken).
The glTF material extensions' ten textures get two of them, each a 2D texture array
(``sampler2DArray``, GLSL 4.1 and GLSL ES 3.00 alike): on loading
(:mod:`bumpkit.scenes.layer_maps`) each texture's channels go where the ``layer`` and
``layer_color`` records' :attr:`~MapKind.layers` say, every layer at the largest of the
textures' sizes, so that clearcoat's R and clearcoatRoughness's G (often one image) share a
texel, as do the sheen's colour and roughness and the specular colour and weight, and the
coat's normal texture and the specular layer's have layers of their own. The
specular-glossiness texture needs no unit of its own: it is converted into the base colour,
metallic-roughness and specular colour textures (:mod:`bumpkit.mesh.specular_glossiness`)."""

PACKED = {"occlusion": "metallic_roughness"}
"""Kinds that glTF often packs in one image (occlusion in R, metallic-roughness in G, B):
given the same array, one texture serves both samplers."""


def gltf_texture_slots() -> tuple[tuple[MapKind, str, str], ...]:
    """(kind, MaterialDesc field, glTF slot) of every texture a glTF material names, from the
    records (a kind's ``gltf`` slots fill its ``material_fields`` in order): what the glTF
    importer reads, sRGB where the kind's colour space says."""
    return tuple((kind, field, slot) for kind in MATERIAL_KINDS for field, slot in zip(kind.material_fields, kind.gltf))


def mtl_texture_slots() -> tuple[tuple[MapKind, str, str], ...]:
    """(kind, MaterialDesc field, MTL statement) of every map statement, as
    :func:`gltf_texture_slots` pairs them: what the OBJ importer loads."""
    return tuple((kind, field, statement) for kind in MATERIAL_KINDS
                 for field, statement in zip(kind.material_fields, kind.mtl))


def kind_of_sampler(sampler: str) -> MapKind:
    """The kind a sampler name reads; a KeyError names the table to add it to."""
    try:
        return BY_SAMPLER[sampler]
    except KeyError:
        raise KeyError(f"sampler {sampler}: no map kind in bumpkit.map_kinds.MAP_KINDS") from None


def map_kind(name: str) -> MapKind:
    """The kind called ``name``; a ValueError lists the kinds."""
    try:
        return MAP_KINDS[name]
    except KeyError:
        raise ValueError(f"map kind {name!r}: choose from {', '.join(k.name for k in MATERIAL_KINDS)}") from None
