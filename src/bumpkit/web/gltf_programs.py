"""What the playground needs to draw a glTF file the reader drops onto it
(``pages/gltf_read.js`` reads the file, ``pages/gltf_draw.js`` draws it): the programs of
every feature set a glTF material can ask for, and which features a material asks for,
both made here from the Python rules ``bumpkit render --mesh FILE`` draws with, so that the
page holds no copy of them.

The rules are learnt by asking them: a probe material (:class:`~bumpkit.mesh.model.MaterialDesc`)
and mesh with one property set at a time (a normal map, MASK, a vertex colour ...) goes
through :func:`~bumpkit.scenes.model_scene.material_technique` and
:meth:`~bumpkit.techniques.model.Binding.recipe` as a loaded model's does, and the defines
and chunks it adds to the plain probe's are written down as that property's
(``features``). A program's text depends on its defines only through the define block,
except where a define adds a chunk (MASK's cutout, the normal map's chunk): so one program
is written per chunk list (``programs``, GLSL ES 3.00 by :func:`~bumpkit.web.glsl_es.es_program`),
cut at its define block (``head``, ``tail``), and the page puts the block of the material's
defines between the two, one ``#define NAME VALUE`` line each in sorted order, as the
injector writes it (a test holds the page's text equal to :func:`es_program` of the
probe's recipe for every property alone, every pair, and all of them at once).

``gltf/materials.json`` also carries the uniforms every object is drawn with besides its
material's factors (the lighting, the technique's defaults), each sampler's unit and the
sampling state and stand-in texture the native renderer gives it (where the material has no
map of that kind), and the scene's default environment (prefiltered chain, split-sum table,
irradiance coefficients), as :mod:`bumpkit.web.variants` writes it for a preset.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from bumpkit.web.blobs import Blobs
from bumpkit.web.scene_data import GL_ENUMS as GL_NAMES

GLTF_DATA = "gltf/materials.json"
"""The file the page reads (site-relative)."""
GLTF_PAGE_FILES = ("gltf_animation.js", "gltf_behind.js", "gltf_layers.js", "gltf_specgloss.js", "gltf_read.js",
                   "gltf_container.js", "gltf_meshopt.js", "gltf_draco.js", "gltf_ktx2.js", "gltf_vendor.js",
                   "gltf_deform.js", "gltf_lights.js", "gltf_pose.js", "gltf_tangents.js", "gltf_draw.js", "gltf_view.js")
"""The playground's modules that read, draw and show a dropped glTF file."""

_IMAGE = np.full((2, 2, 4), 200, np.uint8)


_MATERIAL_CHANGES = {
    "alpha_mode=MASK": {"alpha_mode": "MASK"},
    "alpha_mode=BLEND": {"alpha_mode": "BLEND"},
    "occlusion": {"occlusion_texture": {}},
    "emission": {"emissive": (1.0, 0.0, 0.0)},
    "unlit": {"unlit": True},
    "normal_map": {"normal_texture": {}},
    "double_sided": {"double_sided": True},
    "uv_transforms": {"base_color_texture": {"texcoord": 1}},
    "specular": {"layers": {"ior": 1.4}},
    "clearcoat": {"layers": {"clearcoat": 0.5}},
    "sheen": {"layers": {"sheen_color": (0.5, 0.5, 0.5)}},
    "transmission": {"layers": {"transmission": 0.5}},
    "volume": {"layers": {"transmission": 0.5, "thickness": 1.0}},
}
"""Each material property of the probe: a MaterialDesc field's value, or a texture's
fields (a dict) for a texture field, or the extension layers' fields (``layers``, a
:class:`~bumpkit.mesh.material_layers.MaterialLayers`)."""


def _layer_map_changes() -> tuple[dict, dict]:
    """(property -> change, property -> (the layer property it comes under, the MaterialDesc
    fields any of which it is the texture of)): one property per
    define of the layers' textures (:data:`~bumpkit.techniques.material_layers.LAYER_MAPS`,
    ``MATERIAL_CLEARCOAT_MAP`` -> ``clearcoat_map``), its layer on and its first texture set."""
    from bumpkit.techniques.material_layers import LAYER_MAPS

    changes, under = {}, {}
    for define, (layer, fields) in LAYER_MAPS.items():
        prop, owner = define.removeprefix("MATERIAL_").lower(), layer.removeprefix("MATERIAL_").lower()
        changes[prop], under[prop] = {**_MATERIAL_CHANGES[owner], fields[0]: {}}, (owner, fields)
    return changes, under


_MAP_CHANGES, MAP_UNDER = _layer_map_changes()
_MATERIAL_CHANGES.update(_MAP_CHANGES)
LAYER_MAPS_TEXT = "layer_maps"
"""The name :func:`text_key` gives the layers' textures (the properties of :data:`MAP_UNDER`):
any of them pastes the packed arrays' declarations, the same text whichever they are."""


def _probe_material(props):
    """The plain glTF material (what the importer makes of ``{}``) with ``props`` set."""
    from bumpkit.mesh.material_layers import MaterialLayers
    from bumpkit.mesh.model import MaterialDesc, TextureRef

    fields: dict = {}
    for prop in props:
        for name, value in _MATERIAL_CHANGES.get(prop, {}).items():
            fields[name] = {**fields.get(name, {}), **value} if isinstance(value, dict) else value
    for name, value in fields.items():
        if name == "layers":
            fields[name] = MaterialLayers(**value)
        elif isinstance(value, dict):
            fields[name] = TextureRef(image=_IMAGE, source="probe", srgb=name == "base_color_texture", **value)
    return MaterialDesc(name="probe", base_color=(1.0, 1.0, 1.0, 1.0), metallic=1.0, roughness=1.0, lighting="pbr",
                        **fields)


MESH_PROPERTIES = ("tangents", "vertex_colors", "texcoord_1")
MATERIAL_PROPERTIES = tuple(_MATERIAL_CHANGES)
"""The properties of a glTF primitive the page tells apart (``pages/gltf_draw.js`` says
how it reads each off the file); the defines each turns on are learnt (module docstring)."""


DEFORMATION_PROPERTIES = {"skin": (), "rigid": (), "morph_targets": (), "morph_normals": ("morph_targets",),
                          "morph_tangents": ("morph_targets",), "morph_flat": ("morph_targets",)}
"""How a mesh posed in the vertex stage deforms (``pages/gltf_pose.js`` reads each off the
file), each with the properties it comes under (a change to those): joints and weights
per vertex; one joint, its node (no skin); morph targets, displacing normals, tangents, or
a flat-shaded mesh's edges (:func:`bumpkit.mesh.deformation.build_deformation`)."""
DEFORMATION_COUNTS = {"skin": ("joint_count", "influences"), "morph_targets": ("targets", "slots")}
"""The numbers a property's defines may take from the mesh: the skin's joints, the weight
columns it uses; the targets, the vertex attributes they take."""


def _probe_deformation(props, size: int):
    """The :class:`~bumpkit.mesh.deformation.Deformation` of the probe's three vertices with
    ``props`` (:data:`DEFORMATION_PROPERTIES`), the smaller (``size`` 0) or larger (1) one,
    and its numbers (:data:`DEFORMATION_COUNTS`); (None, {}) without any."""
    from bumpkit.mesh.deformation import build_deformation

    if not set(props) & set(DEFORMATION_PROPERTIES):
        return None, {}
    n, (joint_count, influences, targets) = 3, ((2, 1, 1), (3, 2, 2))[size]
    options: dict = {"rigid": "rigid" in props}
    if "skin" in props:
        weights = np.zeros((n, 4))
        weights[:, :influences] = 1.0
        options.update(joints=np.zeros((n, 4)), weights=weights, joint_count=joint_count)
    if "morph_targets" in props:
        options.update(targets=[{}] * targets, normals="morph_normals" in props, tangents="morph_tangents" in props)
        if "morph_flat" in props:
            options.update(corners=np.arange(n), rest_positions=np.eye(n))
    deformation = build_deformation(n, **options)
    return deformation, {"joint_count": joint_count, "influences": influences, "targets": targets,
                         "slots": deformation.morph_slots}


def _probe_mesh(props, size: int = 0):
    from bumpkit.mesh.mesh import Mesh

    n = 3
    return Mesh(positions=np.eye(3, dtype=np.float32), normals=np.tile(np.float32([0, 0, 1]), (n, 1)),
                uvs=np.zeros((n, 2), np.float32), indices=np.array([[0, 1, 2]], np.uint32),
                tangents=np.tile(np.float32([1, 0, 0, 1]), (n, 1)) if "tangents" in props else None,
                colors=np.ones((n, 4), np.float32) if "vertex_colors" in props else None,
                uvs1=np.zeros((n, 2), np.float32) if "texcoord_1" in props else None,
                deformation=_probe_deformation(props, size)[0])


def probe(props=(), size: int = 0):
    """(scene, binding) of the probe with ``props`` set (the deformation's of ``size``,
    :func:`_probe_deformation`), built as a loaded model's first object is
    (:func:`~bumpkit.scenes.model_scene.model_scene`)."""
    from bumpkit.render.scene import Scene
    from bumpkit.scenes.model_scene import (
        _LIGHT,
        material_maps,
        material_params,
        material_technique,
    )

    material = _probe_material(props)
    scene = Scene(mesh=_probe_mesh(props, size), maps=material_maps(material), turns_per_cycle=0.0, light_eye=_LIGHT,
                  double_sided=material.double_sided)
    technique = material_technique(material)
    if FILE_LIGHTS in props:  # lit as bumpkit render lights a file with lights by default (--lights not given)
        from bumpkit.scenes.file_lights import with_file_lights

        scene, _ = with_file_lights(scene, _probe_lights(size), None, technique, Path("probe.gltf"))
    return scene, technique.bind(material_params(material)), material


FILE_LIGHTS = "file_lights"
"""The probe's property of a file with KHR_lights_punctual lights (``pages/gltf_lights.js``
reads them)."""


def _probe_lights(size: int):
    """One point light (``size`` 0) or two (1)."""
    from bumpkit.mesh.gltf_lights import PunctualLight

    return tuple(PunctualLight(name=f"probe {k}", kind="point", position=(0.0, 0.0, 2.0), direction=(0.0, 0.0, -1.0))
                 for k in range(size + 1))


def light_features() -> dict:
    """``{"defines": {name: value}, "counts": {name: "lights"}}``: what the file's lights,
    as ``bumpkit render`` lights a file by default (:func:`~bumpkit.scenes.file_lights.with_file_lights`),
    add to the plain probe's defines; ``counts`` those that are the number of lights (one
    light and two in the probe)."""
    before = _defines(())[0]
    one, two = _defines((FILE_LIGHTS,), 0)[0], _defines((FILE_LIGHTS,), 1)[0]
    out: dict = {"defines": {}, "counts": {}}
    for name in sorted(set(one) - set(before)):
        if one[name] == two[name]:
            out["defines"][name] = one[name]
        elif (one[name], two[name]) == (1, 2):
            out["counts"][name] = "lights"
        else:
            raise ValueError(f"{FILE_LIGHTS}: {name} is {one[name]} with one light and {two[name]} with two")
    return out


def _defines(props, size: int = 0) -> tuple[dict, tuple[str, ...]]:
    scene, binding, _ = probe(props, size)
    recipe = binding.recipe(scene)
    return dict(recipe.defines), tuple(recipe.chunks)


def features() -> tuple[dict, dict]:
    """(the plain probe's defines, ``{property: {"defines": {name: value}, "drop": [names],
    "chunks": [added chunk files], "text": bool}}``), each property's change to the plain
    probe's program (``text``: it changes the text without a chunk, :func:`text_key`)."""
    base, base_chunks = _defines(())
    plain = _texts(())
    out = {}
    for prop in (*MATERIAL_PROPERTIES, *MESH_PROPERTIES):
        defines, chunks = _defines((prop,))
        added = [str(c) for c in chunks if c not in base_chunks]
        out[prop] = {"defines": {k: v for k, v in defines.items() if base.get(k) != v},
                     "drop": sorted(set(base) - set(defines)), "chunks": added,
                     "text": not added and _texts((prop,)) != plain}
        if prop in MAP_UNDER:  # a layer's textures: the page reads which it has
            out[prop]["under"], out[prop]["fields"] = MAP_UNDER[prop][0], list(MAP_UNDER[prop][1])
    return base, out


def deformation_features() -> dict:
    """``{property: {"defines": {name: value}, "counts": {name: number}, "under": [properties]}}``
    (:data:`DEFORMATION_PROPERTIES`): the defines a property adds to those of the
    properties it comes under, each that follows one of the mesh's numbers
    (:data:`DEFORMATION_COUNTS`: equal to it in a smaller and a larger probe, and in those
    with every morph attribute, where the targets' and their attributes' numbers differ)
    named by it in ``counts``; ``deformed``: its program's text is another (:data:`DEFORMED`).
    They add no chunk and drop no define (a test checks the page's text)."""
    out = {}
    for prop, under in DEFORMATION_PROPERTIES.items():
        props = (*under, prop)
        owners = [p for p in props if p in DEFORMATION_COUNTS]
        telling = (*props, "morph_normals", "morph_tangents") if "morph_targets" in props else props
        before = _defines(under, 0)[0]
        probes = [(_defines(kind, size)[0], _probe_deformation(kind, size)[1]) for kind in (props, telling)
                  for size in (0, 1)]
        defines, counts = {}, {}
        for name in sorted(set(probes[0][0]) - set(before)):
            if all(found[name] == probes[0][0][name] for found, _ in probes):
                defines[name] = probes[0][0][name]
                continue
            follows = [q for p in owners for q in DEFORMATION_COUNTS[p] if all(found[name] == n[q] for found, n in probes)]
            if len(follows) != 1:
                raise ValueError(f"{prop}: {name} follows {follows or 'none'} of the mesh's numbers")
            counts[name] = follows[0]
        out[prop] = {"defines": defines, "counts": counts, "under": list(under), "deformed": _texts(props) != _texts(())}
    return out


DEFORMED = "deformed"
"""The name :func:`text_classes` gives the deformation (the properties whose ``deformed``
is true, which paste ``common/deformation.glsl``): posed in the vertex stage."""


def _texts(props) -> tuple:
    """The probe's ES program text around its define block."""
    from bumpkit.web.glsl_es import es_program

    scene, binding, _ = probe(props)
    program = es_program(binding.recipe(scene))
    return _cut(program["vertex"]), _cut(program["fragment"])


SCENE_TEXTS = {DEFORMED: "rigid", FILE_LIGHTS: FILE_LIGHTS}
"""What else changes a program's text: the deformation, the file's lights (each the probe's
property that has it)."""


def text_key(props, table: dict, scene_parts=()) -> str:
    """The properties among ``props`` that change the program's text without a chunk (an
    include in a branch their defines switch on), and the scene's parts among
    :data:`SCENE_TEXTS` in its order, as one name (``gltf_draw.js``'s ``programFor`` names
    them the same way)."""
    changing = sorted(p for p in props if table[p].get("text") and "under" not in table[p])
    maps = [LAYER_MAPS_TEXT] * any("under" in table[p] for p in props)
    return ",".join([*changing, *maps, *(part for part in SCENE_TEXTS if part in scene_parts)])


def text_classes(table: dict) -> tuple[dict, list]:
    """(``{text key: class}``, each class's properties): every set of the text-changing
    properties, with and without each of :data:`SCENE_TEXTS`, by the text of the plain probe it makes;
    the layers' textures (:data:`MAP_UNDER`) come only with their layers, as all of those
    layers' textures or none (any of them is one text: :data:`LAYER_MAPS_TEXT`, which the
    page's program test holds for every pair); one program is written per chunk list and class."""
    changing = [p for p in table if table[p].get("text") and "under" not in table[p]]
    classes: dict = {}
    names, members = {}, []
    parts = list(SCENE_TEXTS)
    for count in range(len(changing) + 1):
        for layers in itertools.combinations(changing, count):
            # the layers' textures: any of them (those of these layers), or none
            textured = [p for p in table if table[p].get("under") in layers]
            for props in ([*layers], [*layers, *textured]) if textured else ([*layers],):
                for scene_count in range(len(parts) + 1):
                    for scene_parts in itertools.combinations(parts, scene_count):
                        probed = [*props, *(SCENE_TEXTS[part] for part in scene_parts)]
                        text = _texts(probed)
                        if text not in classes:
                            classes[text] = len(members)
                            members.append(probed)
                        names[text_key(props, table, scene_parts)] = classes[text]
    return names, members


def chunk_key(props, table: dict) -> str:
    """The name of the program (its chunk list) a primitive with ``props`` is drawn with
    (``gltf_draw.js``'s ``programFor`` names it the same way)."""
    return ",".join(sorted(p for p in props if table[p]["chunks"])) or "plain"


def _cut(text: str) -> tuple[str, str]:
    """An assembled ES stage cut around its define block: (the lines before, those after)."""
    lines = text.split("\n")
    first = next(i for i, line in enumerate(lines) if line.startswith("#define ") or line.startswith("#line"))
    last = first
    while lines[last].startswith("#define "):
        last += 1
    return "\n".join(lines[:first]), "\n".join(lines[last:])


def programs(table: dict, members: list) -> dict:
    """``{"texts": [text], "programs": {"chunk key#class": {"vertex": [head, tail],
    "fragment": [head, tail], "defaults": ...}}}`` for every chunk list the properties make
    and every text class (:func:`text_classes`' ``members``: the properties the probe takes
    for each), each head and tail an index into ``texts`` (the classes share most stages'
    texts: written once)."""
    from bumpkit.web.glsl_es import es_program

    adding = [p for p in table if table[p]["chunks"]]
    out: dict = {}
    texts: dict[str, int] = {}
    index = lambda text: texts.setdefault(text, len(texts))
    for count in range(len(adding) + 1):
        for props in itertools.combinations(adding, count):
            if "alpha_mode=MASK" in props and "alpha_mode=BLEND" in props:
                continue
            for klass, extra in enumerate(members):
                scene, binding, _ = probe((*props, *extra))
                program = es_program(binding.recipe(scene))
                out[f"{chunk_key(props, table)}#{klass}"] = {
                    "vertex": [index(t) for t in _cut(program["vertex"])],
                    "fragment": [index(t) for t in _cut(program["fragment"])], "defaults": program["defaults"]}
    return {"texts": list(texts), "programs": out}


def _sampler_data(renderer, blobs: Blobs, scene, binding, state_only: bool = False) -> dict:
    """Each material sampler the probe's program reads: its unit and texture data (the
    stand-in where the probe has no map of its kind), or only its sampling state."""
    from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
    from bumpkit.web.scene_data import texture_data

    textures = renderer.scene_textures(scene)
    members = renderer.members(renderer.programs.get(binding.recipe(scene)))
    out = {}
    for name, unit in SAMPLER_UNITS.items():
        if name in members and name not in ENVIRONMENT_SAMPLERS:
            tex = textures.get(name, **binding.texture_options.get(name, {}))
            if state_only:
                out[name] = {"min": GL_NAMES[tex.filter[0]], "mag": GL_NAMES[tex.filter[1]],
                             "repeat": [bool(tex.repeat_x), bool(tex.repeat_y)]}
            else:
                out[name] = {"unit": unit, **texture_data(tex, blobs)}
    return out


def _with_textures():
    """The probe with every glTF texture set (for the sampling state of each kind)."""
    from bumpkit.mesh.model import TextureRef
    from bumpkit.render.scene import Scene
    from bumpkit.scenes.model_scene import (
        _LIGHT,
        material_maps,
        material_params,
        material_technique,
    )

    texture = TextureRef(image=_IMAGE, source="probe")
    material = replace(_probe_material(("occlusion", "emission", "normal_map")),
                       base_color_texture=replace(texture, srgb=True), metallic_roughness_texture=texture,
                       emissive_texture=replace(texture, srgb=True))
    scene = Scene(mesh=_probe_mesh(("tangents",)), maps=material_maps(material), turns_per_cycle=0.0, light_eye=_LIGHT)
    return scene, material_technique(material).bind(material_params(material))


def gltf_data(renderer, blobs: Blobs) -> dict:
    """The content of :data:`GLTF_DATA` (module docstring)."""
    from bumpkit.gl.textures import SAMPLER_UNITS
    from bumpkit.map_kinds import MATERIAL_KINDS
    from bumpkit.render.uniforms import binding_uniforms
    from bumpkit.scenes import framing
    from bumpkit.scenes.look import with_look
    from bumpkit.scenes.model_scene import file_sampled
    from bumpkit.techniques.materials import EMISSIVE_FACTOR
    from bumpkit.web.scene_data import PRODUCTS, _numbers, stage_fields
    from bumpkit.web.variants import environment_part

    base, table = features()
    classes, members = text_classes(table)
    scene, binding, _ = probe()
    scene = with_look(scene, environment="default", background="color")
    # the emission map's stand-in; the scene behind a transmissive surface's (nothing behind;
    # pages/gltf_behind.js draws what is behind where a file has transmissive objects)
    glowing, clear = probe(("emission",)), probe(("transmission",))
    stand_ins = {**_sampler_data(renderer, blobs, glowing[0], glowing[1]), **_sampler_data(renderer, blobs, clear[0], clear[1]),
                 **_sampler_data(renderer, blobs, scene, binding)}
    sampling = _sampler_data(renderer, blobs, *_with_textures(), state_only=True)

    class _Built:  # what environment_part reads of a built scene
        pass

    built = _Built()
    built.scene = scene
    environment = environment_part(built, {"lighting": {"pbr": {"environment": True}}}, renderer, blobs)["environment"]
    stage = stage_fields(scene)
    gltf_kinds = [kind for kind in MATERIAL_KINDS if kind.gltf]
    programs_blob = blobs.put(json.dumps(programs(table, members), separators=(",", ":")).encode(), width=1)
    from bumpkit.mesh.deformation import JOINT_LIMIT, MORPH_SLOT_LIMIT
    from bumpkit.render.scene_behind import LINEAR_OUTPUT
    from bumpkit.web.gltf_layer_data import layer_data, specular_glossiness_data

    return {"base_defines": base, "features": table, "deformation_features": deformation_features(),
            "deformation_limits": {"joints": JOINT_LIMIT, "morph_slots": MORPH_SLOT_LIMIT}, "text_classes": classes, "light_features": light_features(), "lit": FILE_LIGHTS,
            "layers": layer_data(), "specular_glossiness": specular_glossiness_data(), "linear_output": dict(LINEAR_OUTPUT),
            "deformed": DEFORMED, "layer_maps": LAYER_MAPS_TEXT,
            "programs": programs_blob,
            "uniforms": _numbers(binding_uniforms(binding, scene)), "products": {k: list(v) for k, v in PRODUCTS.items()},
            "samplers": stand_ins, "sampling": sampling,
            "sampler_units": {kind.sampler: SAMPLER_UNITS[kind.sampler] for kind in gltf_kinds},
            "sampler_fields": {kind.sampler: kind.material_fields[0] for kind in gltf_kinds},
            # the fields whose first the material has gives the coordinates (a packed kind: any of its own)
            "uv_fields": {kind.sampler: list(kind.material_fields if kind.layers else kind.material_fields[:1])
                          for kind in gltf_kinds if kind.uv_transform},
            "srgb_samplers": [kind.sampler for kind in gltf_kinds if kind.colour_space == "srgb"],
            "file_sampled": [kind.sampler for kind in gltf_kinds if file_sampled(kind)],
            "emissive_maximum": EMISSIVE_FACTOR.maximum,
            "framing": {"azimuth": framing.DEFAULT_AZIMUTH, "elevation": framing.DEFAULT_ELEVATION,
                        "fovy": framing.DEFAULT_FOVY, "margin": framing.MARGIN},
            "environment": environment, "clear_color": stage["clear_color"], "cycle_seconds": stage["cycle_seconds"]}


def write_gltf_data(folder: Path, renderer, blobs: Blobs) -> str:
    """Write :data:`GLTF_DATA` into the site ``folder``; its path."""
    (folder / GLTF_DATA).parent.mkdir(exist_ok=True)
    (folder / GLTF_DATA).write_text(json.dumps(gltf_data(renderer, blobs), separators=(",", ":")), encoding="utf-8")
    return GLTF_DATA
