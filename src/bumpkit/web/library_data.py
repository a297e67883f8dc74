"""The built-in stages, materials and techniques as parts the page puts together:
``playground.html?stage=S&material=M&technique=T`` draws what ``bumpkit render --mesh S
--material M --technique T`` draws (the default preset's settings, as that command uses).

Every one of the 10 x 12 x 40 combinations as a frame of its own would be thousands of
files; the frame is made of three parts instead, each written once:

- ``library/stage-S.json.gz``: the stage's mesh, camera, placement, clear colour and static
  objects (each drawn in full, as a preset's frame draws them);
- ``library/material-M.json.gz``: the material's textures, one per sampler and texture
  options (``texture_key``), read back from the native renderer as a preset's are;
- ``library/technique-T-K.json.gz``: the technique's frame (:func:`bumpkit.web.scene_data.frame_data`:
  programs, uniforms, parameters, choices and their programs) for the scene features ``K``
  that change its program (:func:`bumpkit.techniques.model.scene_defines`: a mesh with
  tangents or not), each sampler of its object naming the texture it reads by key.

The page (``pages/library.js``) takes the technique's frame, puts the stage's mesh, camera
and objects into it and each sampler's texture from the material. That is the native
frame because nothing else of a built scene depends on the pair: the program reads the
stage and material only through ``scene_defines``, the uniforms only the preset's lighting,
a texture only its material and options (a test checks the frames against native).
"""

from __future__ import annotations

import json
from pathlib import Path

from bumpkit.i18n import N_, Text
from bumpkit.web.blobs import Blobs, descriptors, write_json
from bumpkit.web.glsl_es import NotDrawable

LIBRARY_PRESET = "ggsample09-bump"
"""The preset whose settings a stage, material and technique are drawn with: ``bumpkit
render``'s default, so ``--mesh S --material M --technique T`` alone draws the same."""


def texture_key(sampler: str, options: dict) -> str:
    """The name a texture goes by in a material's file: the sampler and the options it was
    made with (``normal{"material_normal_map":"up"}``)."""
    return sampler + json.dumps(dict(sorted(options.items())), separators=(",", ":"))


def features_key(defines: dict) -> str:
    """The scene features that change a program, as a file-name part (``plain``: none)."""
    return "-".join(f"{name}_{value}".lower() for name, value in sorted(defines.items())) or "plain"


def write_library(folder: Path, renderer, blobs: Blobs) -> dict:
    """Write the parts under ``folder/library/``; the index the page reads (``site.json``'s
    ``library``): the stages, materials and techniques with their files, those not drawn
    with the reason (``not_drawn``; ``pairs_not_drawn``: technique -> material -> why), the
    default preset's stage, material and technique, and each preset's stage and material
    (``preset_scenes``, for the compare split)."""
    from bumpkit.techniques import PRESETS

    (folder / "library").mkdir()
    before = set(blobs.written)  # the presets' frames'
    default = PRESETS[LIBRARY_PRESET]
    index = {"preset": LIBRARY_PRESET, "stage": default.mesh, "material": default.material,
             "technique": default.technique, "stages": {}, "materials": {}, "techniques": {}, "not_drawn": {},
             "pairs_not_drawn": {}, "preset_scenes": {name: [p.mesh, p.material] for name, p in PRESETS.items()}}
    referred: set[str] = set()  # the blob files the parts written so far read
    features = _write_stages(folder, index, renderer, blobs, referred)
    wanted, reads = _write_techniques(folder, index, features, renderer, blobs, referred)
    for material, part in _material_parts(wanted, renderer, blobs, before | referred).items():
        index["materials"][material] = write_json(folder, f"library/material-{material}", part)
        referred |= blob_files(part)
        for name, keys in reads.items():
            why = next((part["textures"][k]["why"] for k in sorted(keys) if "why" in part["textures"][k]), None)
            if why is not None:
                index["pairs_not_drawn"].setdefault(name, {})[material] = why
    # the frames a technique's part was cut from also wrote their scene's textures: only
    # the materials' files refer to textures, so those nothing reads go
    blobs.withdraw(set(blobs.written) - before - referred)
    return index


def _write_stages(folder: Path, index: dict, renderer, blobs: Blobs, referred: set) -> dict[str, str]:
    """Each stage's part (or why it is not drawn); ``{stage: its features key}``."""
    from bumpkit import scenes
    from bumpkit.scenes.names import STAGE_NAMES
    from bumpkit.techniques.model import scene_defines

    features = {}
    for stage in STAGE_NAMES:
        built = scenes.build(preset=LIBRARY_PRESET, mesh=stage, material=index["material"])
        features[stage] = features_key(scene_defines(built.scene))
        try:
            part = _stage_part(built, renderer, blobs)
        except NotDrawable as reason:
            index["not_drawn"][f"stage={stage}"] = reason.text
            continue
        index["stages"][stage] = write_json(folder, f"library/stage-{stage}", {**part, "features": features[stage]})
        referred |= blob_files(part)
    return features


def _write_techniques(folder: Path, index: dict, features: dict, renderer, blobs: Blobs, referred: set):
    """Each technique's part for each features key (or why it is not drawn); the textures
    they read, ``{key: (sampler, options)}``, and ``{technique: the texture keys it reads}``."""
    from bumpkit import scenes
    from bumpkit.techniques import CATALOGUE

    wanted: dict[str, tuple[str, dict]] = {}
    reads: dict[str, set[str]] = {}
    for name in CATALOGUE:
        files = {}
        for key in sorted(set(features.values())):
            stage = next(s for s, k in features.items() if k == key)
            built = scenes.build(preset=LIBRARY_PRESET, mesh=stage, material=index["material"], technique=name)
            try:
                frame, textures = _technique_part(built, renderer, blobs)
            except NotDrawable as reason:
                index["not_drawn"][f"technique={name}"] = reason.text
                break
            wanted.update(textures)
            reads.setdefault(name, set()).update(textures)
            referred |= blob_files(frame)
            files[key] = write_json(folder, f"library/technique-{name}-{key}", frame)
        else:
            index["techniques"][name] = files
    return wanted, {name: keys for name, keys in reads.items() if name in index["techniques"]}


def blob_files(node) -> set[str]:
    """The blob files (``data/<sha1>.bin``) a part's descriptors name."""
    return {d["file"] for d in descriptors(node)}


TEXTURE_BUDGET = 512 * 1024
"""The most bytes (compressed) the materials' textures may add to the site beyond what its
presets already hold: the site stays under 10 MB with room for the other pages. The
textures are taken smallest first; a material and technique whose texture is left out
are listed with the reason (the native renderer draws them)."""


def _material_parts(wanted: dict, renderer, blobs: Blobs, held: set[str]) -> dict:
    """``{material: {"textures": {key: texture data or {"why": reason}}}}``: each material's
    texture for every key a technique reads, within :data:`TEXTURE_BUDGET` beyond the blob
    files ``held`` (the presets')."""
    from bumpkit import scenes
    from bumpkit.scenes.names import MATERIAL_NAMES

    parts, refers = {}, {}  # refers: (material, key) -> the blob files its texture reads
    for material in MATERIAL_NAMES:
        textures = renderer.scene_textures(scenes.build(preset=LIBRARY_PRESET, material=material).scene)
        parts[material] = {"textures": {}}
        for key, (sampler, options) in wanted.items():
            data = _material_texture(textures, sampler, options, blobs)
            parts[material]["textures"][key] = data
            refers[material, key] = blob_files(data) - held
    def size(files) -> int:
        return sum(blobs.written[f] for f in files)

    kept: set[str] = set()
    for (material, key), files in sorted(refers.items(), key=lambda item: size(item[1])):
        cost = size(files - kept)  # a texture several materials share (the planet's) is paid for once
        if size(kept) + cost <= TEXTURE_BUDGET:
            kept |= files
            continue
        parts[material]["textures"][key] = {
            "why": Text(N_("not in the site: its {sampler} texture ({kib} KiB) would take the site past its size "
                           "budget (bumpkit render draws it)"), sampler=key.split('{')[0], kib=cost // 1024)}
    return parts


def _material_texture(textures, sampler: str, options: dict, blobs: Blobs) -> dict:
    """The texture's data, or ``{"why": ...}`` where the native renderer cannot make it
    either (``bumpkit render`` stops with the same error for that material and technique)."""
    import moderngl

    from bumpkit.web.scene_data import texture_data

    try:
        return texture_data(textures.get(sampler, **options), blobs)
    except moderngl.Error as exc:
        return {"why": Text(N_("bumpkit render fails on it too ({sampler}: {error})"), sampler=sampler, error=str(exc))}


def _stage_part(built, renderer, blobs: Blobs) -> dict:
    """The stage's share of a frame: its static objects' draws, the turning object's mesh
    and whether it is drawn double-sided, its camera, placement and clear colour
    (:func:`~bumpkit.web.scene_data.stage_fields`)."""
    from bumpkit.web.scene_data import (
        mesh_data,
        stage_fields,
        static_draws,
        why_not_drawn,
    )

    reason = why_not_drawn(built)
    if reason is not None:
        raise NotDrawable(reason)
    scene = built.scene
    return {"extras": static_draws(scene, renderer, blobs), "mesh": mesh_data(scene.mesh, blobs),
            "double_sided": bool(scene.double_sided), **stage_fields(scene)}


def _technique_part(built, renderer, blobs: Blobs) -> tuple[dict, dict]:
    """The technique's frame without the stage's objects, each sampler of its object
    ``{"unit", "key"}`` (the texture in the material's file); and the textures it reads,
    ``{key: (sampler, options)}``."""
    from bumpkit.web.scene_data import frame_data, stage_fields

    frame = frame_data(built, renderer, blobs)
    options = built.binding.draw_options(built.scene.maps)
    wanted = {}
    draws = []
    for draw in (d for d in frame["draws"] if d["main"]):
        samplers = {}
        for sampler, info in draw["samplers"].items():
            key = texture_key(sampler, dict(options.get(sampler, {})))
            wanted[key] = (sampler, dict(options.get(sampler, {})))
            samplers[sampler] = {"unit": info["unit"], "key": key}
        # the program as a compressed blob: fifty techniques' GLSL as text would be a fifth of the site
        program = blobs.put(json.dumps(draw["program"], separators=(",", ":")).encode(), width=1)
        draws.append({**{k: v for k, v in draw.items() if k not in ("mesh", "program")}, "samplers": samplers,
                      "program_blob": program})
    stage = stage_fields(built.scene)
    return {**{k: v for k, v in frame.items() if k not in stage}, "draws": draws}, wanted
