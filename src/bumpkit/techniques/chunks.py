"""What each shader chunk a technique lists is, as data: the stage slot it fills (its
``#define STAGE_X function``, ``shaders/programs/surface.frag.glsl`` runs the slots in a
fixed order) and the maps (sampler names, :data:`bumpkit.gl.textures.SAMPLER_UNITS`) it
and its includes read. Python asks this table, never the GLSL text: a model's material
chunks go into the slots a technique leaves free (:func:`bumpkit.scenes.model_scene.technique_on_material`),
and whether a technique decodes the normal map decides where ``--nz`` applies.

tests/techniques/test_chunks.py holds every declaration to its file: the slot against the
chunk's ``#define``, the maps against the samplers GL reports active in every compiled
variant of every technique.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Chunk:
    path: str                       # under shaders/, e.g. "chunks/normal_map.frag.glsl"
    slot: str                       # the stage slot it fills
    maps: tuple[str, ...] = ()      # the samplers it and its includes read
    decodes_normals: bool = False   # it shades with the normal map's normal (sample_normal_map)


CHUNKS = {c.path: c for c in (
    Chunk("chunks/albedo_map.frag.glsl", "STAGE_ALBEDO", ("color",)),
    Chunk("chunks/alpha_cutout.frag.glsl", "STAGE_ALPHA"),
    Chunk("chunks/dissolve.frag.glsl", "STAGE_ALPHA", ("height_map",)),
    Chunk("chunks/uv_animation.frag.glsl", "STAGE_UV"),
    Chunk("chunks/parallax.frag.glsl", "STAGE_PARALLAX", ("height_map",)),
    Chunk("chunks/parallax_occlusion.frag.glsl", "STAGE_PARALLAX", ("height_map",)),
    Chunk("chunks/relief.frag.glsl", "STAGE_PARALLAX", ("height_map",)),
    Chunk("chunks/pom_learnopengl_baseline.frag.glsl", "STAGE_PARALLAX", ("height_map",)),
    Chunk("chunks/height_field_shadow.frag.glsl", "STAGE_SHADOW", ("height_map",)),
    Chunk("chunks/normal_map.frag.glsl", "STAGE_NORMAL", ("normal",), decodes_normals=True),
    Chunk("chunks/height_bump.frag.glsl", "STAGE_NORMAL", ("height_map",)),
    Chunk("chunks/blinn.frag.glsl", "STAGE_NORMAL", ("offset_map",)),
    Chunk("chunks/gltf_material.frag.glsl", "STAGE_MATERIAL",
          ("metallic_roughness_map", "occlusion_map", "emissive_map")),
    Chunk("chunks/specular_map.frag.glsl", "STAGE_SPECULAR", ("specular_map",)),
    Chunk("chunks/gloss_map.frag.glsl", "STAGE_GLOSS", ("gloss_map",)),
    Chunk("chunks/sea_highlight.frag.glsl", "STAGE_HIGHLIGHT", ("normal",)),  # the height in its alpha
    Chunk("chunks/emboss.frag.glsl", "STAGE_SHADE", ("height_map",)),  # the untextured surface (§5.2)
    Chunk("chunks/dot3.frag.glsl", "STAGE_SHADE", ("color", "normal", "normalize_cube"), decodes_normals=True),
    Chunk("chunks/gouraud.frag.glsl", "STAGE_SHADE"),
    Chunk("chunks/gouraud.vert.glsl", "STAGE_VERTEX", ("gloss_map",)),
    Chunk("chunks/displacement_vertex.vert.glsl", "STAGE_POSITION", ("height_map",)),
    Chunk("chunks/decal.frag.glsl", "STAGE_OUTPUT", ("decal_map",)),
    Chunk("chunks/debug_hit_uv.frag.glsl", "STAGE_OUTPUT"),
    Chunk("chunks/debug_explain.frag.glsl", "STAGE_OUTPUT", ("normal",)),  # shows the stored texel
)}
"""Every chunk a technique (or a model's material) may list, by path."""

PROGRAM_MAPS = {
    "programs/surface.vert.glsl": (),
    "programs/surface.frag.glsl": (),
    "programs/displacement.vert.glsl": (),
    "programs/displacement.tesc.glsl": (),
    "programs/displacement.tese.glsl": ("height_map",),  # the tessellated surface moves by its heights
}
"""The maps a technique's stage programs read themselves, beside their chunks'."""


def chunk(path: str) -> Chunk:
    """The declaration of the chunk at ``path``; a KeyError names the table to add it to."""
    try:
        return CHUNKS[path]
    except KeyError:
        raise KeyError(f"{path}: no declaration in bumpkit.techniques.chunks.CHUNKS (slot and maps)") from None
