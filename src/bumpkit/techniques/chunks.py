"""What a shader chunk is, as data: a :class:`Chunk` is the chunk's path (a ``str``, as
programs and caches use it) that also carries its declaration: the stage slot it fills
(its ``#define STAGE_X function``; ``shaders/programs/surface.frag.glsl`` runs the slots in
a fixed order) and the maps (sampler names, :data:`bumpkit.gl.textures.SAMPLER_UNITS`) it
and its includes read. Python asks the declaration, never the GLSL text: a model's
material chunks go into the slots a technique leaves free
(:func:`bumpkit.scenes.model_scene.technique_on_material`), and whether a technique
decodes the normal map decides where ``--nz`` applies.

A chunk is declared where it is listed: in its technique's catalogue entry
(``chunks=(ALBEDO, Chunk("chunks/relief.frag.glsl", "STAGE_PARALLAX", ("height_map",)))``),
or below when several families or a model's materials list it. So a technique with a new
chunk and a new map kind is three edits: the chunk's file, the catalogue entry, the map
kind (:mod:`bumpkit.map_kinds`). A path declared twice with different facts is refused
when the second declaration is made.

tests/gl/test_chunk_declarations.py holds every declaration to its file: the slot against
the chunk's ``#define``, the maps against the samplers GL reports active in every compiled
variant of every technique.
"""

from __future__ import annotations

_DECLARED: dict[str, "Chunk"] = {}


class Chunk(str):
    """A chunk's path under ``shaders/`` (e.g. ``"chunks/normal_map.frag.glsl"``) with its
    ``slot``, the ``maps`` it reads and whether it ``decodes_normals`` (shades with the
    normal map's normal: ``sample_normal_map``). Equal to, and hashed as, its path."""

    slot: str
    maps: tuple[str, ...]
    decodes_normals: bool

    def __new__(cls, path: str, slot: str, maps: tuple[str, ...] = (), decodes_normals: bool = False):
        self = super().__new__(cls, path)
        facts = {"slot": slot, "maps": tuple(maps), "decodes_normals": bool(decodes_normals)}
        self.__dict__.update(facts)
        earlier = _DECLARED.setdefault(path, self)
        if earlier.facts() != facts:
            raise ValueError(f"{path}: declared twice, as {earlier.facts()} and as {facts}")
        return self

    def facts(self) -> dict[str, object]:
        return {"slot": self.slot, "maps": self.maps, "decodes_normals": self.decodes_normals}

    def __getnewargs__(self):  # pickled (to a drawing process) with its declaration
        return (str(self), self.slot, self.maps, self.decodes_normals)

    def __setattr__(self, name, value):
        raise AttributeError(f"{self}: a chunk's declaration is fixed")

    def __repr__(self) -> str:
        return f"Chunk({str(self)!r}, {self.slot!r}, {self.maps!r}{', decodes_normals=True' * self.decodes_normals})"


def chunk(path: str) -> Chunk:
    """The declaration of the chunk at ``path`` (a :class:`Chunk` is its own); a KeyError
    says where to declare an unknown one."""
    if isinstance(path, Chunk):
        return path
    import bumpkit.techniques  # noqa: F401 - the catalogue's entries declare their chunks

    try:
        return _DECLARED[path]
    except KeyError:
        raise KeyError(f"{path}: not declared (a Chunk in its technique's catalogue entry, or in "
                       f"bumpkit.techniques.chunks when several list it)") from None


def declared() -> dict[str, Chunk]:
    """Every chunk declared by the catalogue and the model materials, by path."""
    import bumpkit.techniques  # noqa: F401

    return dict(_DECLARED)


# chunks several families, or a model's materials, list
ALBEDO = Chunk("chunks/albedo_map.frag.glsl", "STAGE_ALBEDO", ("color",))
ALPHA_CUTOUT = Chunk("chunks/alpha_cutout.frag.glsl", "STAGE_ALPHA")
NORMAL_MAP = Chunk("chunks/normal_map.frag.glsl", "STAGE_NORMAL", ("normal",), decodes_normals=True)
SPECULAR_MAP = Chunk("chunks/specular_map.frag.glsl", "STAGE_SPECULAR", ("specular_map",))
GLOSS_MAP = Chunk("chunks/gloss_map.frag.glsl", "STAGE_GLOSS", ("gloss_map",))
GLTF_MATERIAL = Chunk("chunks/gltf_material.frag.glsl", "STAGE_MATERIAL",
                      ("metallic_roughness_map", "occlusion_map", "emissive_map", "scene_behind", "layer_map",
                       "layer_color_map"))
HEIGHT_SHADOW = Chunk("chunks/height_field_shadow.frag.glsl", "STAGE_SHADOW", ("height_map",))
HIT_UV = Chunk("chunks/debug_hit_uv.frag.glsl", "STAGE_OUTPUT")
EXPLAIN = Chunk("chunks/debug_explain.frag.glsl", "STAGE_OUTPUT", ("normal",))  # shows the stored texel

PROGRAM_MAPS = {
    "programs/surface.vert.glsl": (),
    "programs/surface.frag.glsl": (),
    "programs/displacement.vert.glsl": (),
    "programs/displacement.tesc.glsl": (),
    "programs/displacement.tese.glsl": ("height_map",),  # the tessellated surface moves by its heights
}
"""The maps a technique's stage programs read themselves, beside their chunks'."""
