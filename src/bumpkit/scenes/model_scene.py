"""Scenes from model files (glTF 2.0, OBJ + MTL): each mesh with its material's maps and
a technique assembled from the material's features, framed by the camera.

Material rule: glTF materials are lit by glTF's own BRDF (the ``pbr`` lighting core) with
their base colour, metallic and roughness (factors and texture); with ``lighting =
blinn-phong`` the same chunk maps them onto the lecture's terms per pixel
(``bumpkit.mesh.pbr``'s rule). OBJ/MTL materials are the lecture's: K_diff = base colour
(times its texture), K_spec and K_shi from the material's specular and shininess and
their maps. Base colour and alpha are multiplied by the vertex colours where the mesh has them
(glTF COLOR_0), alpha mode OPAQUE / MASK (cutout at alphaCutoff) / BLEND (straight alpha)
with the coverage ``MaterialDesc`` defines, applied once,
normal maps in tangent space with MikkTSpace tangents (supplied ones as given, missing
ones generated).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError, message
from bumpkit.i18n import N_, Text, shown
from bumpkit.gl.textures import as_rgba
from bumpkit.map_kinds import MATERIAL_KINDS
from bumpkit.scenes.layer_maps import PACKED_KINDS, first_texture, layer_maps
from bumpkit.render.camera import Camera
from bumpkit.render.scene import NO_HEIGHTS, Scene, SceneObject, SurfaceMaps
from bumpkit.techniques.chunks import Chunk
from bumpkit.techniques.model import Technique

_LIGHT = (0.3, 0.5, 1.0)
"""A light from the front, a little above and to the right: every cell of a test board lit."""


def _resample(image: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Nearest-texel resampling of a map to another map's size (maps may differ in size)."""
    if image.shape[:2] == shape:
        return image
    rows = (np.arange(shape[0]) + 0.5) * image.shape[0] / shape[0]
    cols = (np.arange(shape[1]) + 0.5) * image.shape[1] / shape[1]
    return image[rows.astype(int)][:, cols.astype(int)]


def texture_uv_matrices(ref) -> np.ndarray:
    """(2, 3, 3) float32: what takes (uv0, 1) and (uv1, 1) to the coordinate the texture is
    read at (``shaders/common/texture_coordinates.glsl``): its KHR_texture_transform on its
    texCoord set, zero on the other."""
    transform = np.eye(3) if ref.uv_transform is None else np.asarray(ref.uv_transform, np.float64).reshape(3, 3)
    out = np.zeros((2, 3, 3), np.float32)
    out[ref.texcoord] = transform
    return out


def _glows(material) -> bool:
    """True when the glTF core adds an emission for the material (MATERIAL_EMISSION)."""
    return material.lighting == "pbr" and (material.emissive_texture is not None or any(material.emissive))


def _emission(material):
    """The emission map as stored, RGBA with opaque alpha (a 1 x 1 white map without a
    texture), or None for a material that does not glow; its factor is the uniform
    ``emissive_factor`` (:func:`material_params`)."""
    tex = material.emissive_texture
    if tex is None:
        return np.ones((1, 1, 4), np.float32) if any(material.emissive) else None
    return tex.image if tex.image.shape[2] >= 3 else as_rgba(tex.image)  # RGB(A) as it is: alpha unread


def _fill(target: np.ndarray, source: np.ndarray) -> None:
    """``target[...] = source``, uint8 samples scaled to [0, 1] where the target is float."""
    target[...] = source
    if source.dtype == np.uint8 and target.dtype != np.uint8:
        target /= np.float32(255.0)


def _colour_map(image: np.ndarray | None, alpha: np.ndarray | None) -> np.ndarray:
    """(H, W, 4): RGB = the image's colour as stored (grey spread; white without an image),
    A = ``alpha``, the coverage's texture part as stored (opaque without one); both at the
    larger of their sizes (nearest texel). uint8 where every part is 8-bit samples (the
    texels a texture uploads as they are, 4 bytes a texel), else float32 in [0, 1]. Written
    into the result: no full-size temporaries beside it. No factor is in it (the uniform
    ``base_color_factor``)."""
    parts = [p for p in (image, alpha) if p is not None]
    dtype = np.uint8 if all(p.dtype == np.uint8 for p in parts) else np.float32
    opaque = 255 if dtype == np.uint8 else 1.0
    sizes = [p.shape[:2] for p in parts] or [(1, 1)]
    shape = (max(h for h, _ in sizes), max(w for _, w in sizes))
    color = np.empty(shape + (4,), dtype)
    if image is None:
        color[..., :3] = opaque
    else:
        source = _resample(image, shape)
        _fill(color[..., :3], source[..., :1] if source.shape[2] <= 2 else source[..., :3])
    if alpha is None:
        color[..., 3] = opaque
    else:
        _fill(color[..., 3], _resample(alpha, shape))
    return color


def coverage_factor(material) -> float:
    """The coverage's constant part (``base_color_factor``'s alpha): the material's alpha, 1 for OPAQUE."""
    return 1.0 if material.alpha_mode == "OPAQUE" else float(material.alpha)


def file_sampled(kind) -> bool:
    """Whether a map of this :class:`~bumpkit.map_kinds.MapKind` is sampled as its own
    texture's sampler says (wrap, filters): every material map but the heights, which the
    parallax family reads with its own levels (Technique.height_levels)."""
    return kind.name != "height" and bool(kind.material_fields)


def material_maps(material) -> SurfaceMaps:
    """The material's maps as SurfaceMaps: the images as stored (uint8 from 8-bit files),
    the factors left to uniforms (:func:`material_params`).

    The colour map's RGB is the base colour texture (white without one); the glTF core
    reads it decoded (an sRGB texture, scenes' colour rule in render/scene_textures.py) and
    ``chunks/albedo_map.frag.glsl`` multiplies ``base_color_factor``: c = factor ⊗ texture,
    K_diff's colour, or for a glTF material c, which ``chunks/gltf_material.frag.glsl``
    lights with either core (its metallic-roughness texture goes as it is, the factors as
    uniforms). Its alpha is the coverage's texture part (the alpha texture's
    :meth:`~bumpkit.mesh.model.TextureRef.plane`, :meth:`~bumpkit.mesh.model.MaterialDesc.alpha_map`
    without the factor), not the texture's own alpha as well, so that alpha is applied
    once (the vertex part rides on the mesh's colours). Maps of different sizes meet at the
    larger size (nearest texel).
    """
    tex = material.base_color_texture
    alpha = None
    if material.alpha_mode != "OPAQUE" and material.alpha_texture is not None:
        alpha = material.alpha_texture.plane()
    image = tex.image if tex is not None else None
    if image is not None and image.dtype == np.uint8 and (
            (alpha is None and image.shape[2] == 3) or (alpha is not None and material.alpha_texture is tex
                                                       and image.shape[2] == 4)):
        color = image  # the texture's own samples already are the colour map: no copy
    else:
        color = _colour_map(image, alpha)
    normal = None
    if material.normal_texture is not None:
        image = material.normal_texture.image
        if image.dtype == np.uint8:  # the texels as stored, 0.5 n + 0.5, height 0: the rgba8 texture's
            normal = np.zeros(image.shape[:2] + (4,), np.uint8)
            normal[..., :3] = image[..., :3]
        else:  # signed, filled in place: no full-size temporaries beside the result
            normal = np.zeros(image.shape[:2] + (4,), np.float32)
            rgb = normal[..., :3]
            rgb[...] = image[..., :3]
            rgb *= np.float32(2.0)
            rgb -= np.float32(1.0)
    specular = None
    if material.specular_texture is not None:
        image = material.specular_texture.image
        scale = np.float32(1.0 / 255.0 if image.dtype == np.uint8 else 1.0)
        specular = np.multiply(as_rgba(image), np.asarray((*material.specular, 1.0), np.float32) * scale,
                               dtype=np.float32)
    gloss = material.gloss_texture.single().astype(np.float32) if material.gloss_texture is not None else None
    mr = material.metallic_roughness_texture
    # G and B are read: RGB(A) as it is (uint8 texels stay uint8, no copy), grey spread
    metallic_roughness = (mr.image if mr.image.shape[2] >= 3 else as_rgba(mr.image)) if mr is not None else None
    # the heights the parallax family marches and the bump family derives slopes from:
    # the displacement map (MTL disp) where there is one, else the bump map (MTL bump);
    # without either none (drawn as a flat field on the polygon: NO_HEIGHTS)
    heights = material.displacement_texture or material.bump_texture
    height = heights.single().astype(np.float32) if heights is not None else NO_HEIGHTS
    emission = _emission(material) if _glows(material) else None
    # the image as it is (R read; the strength is a uniform): often the metallic-roughness
    # image itself, which then makes one texture for both
    occlusion = material.occlusion_texture.image if material.occlusion_texture is not None else None
    # the kinds whose samplers read a uv set and transform (MapKind.uv_transform), each from
    # its first material texture (a packed layer map: the first it has, scenes/layer_maps.py)
    uv_transforms = {kind.sampler: texture_uv_matrices(ref) for kind in MATERIAL_KINDS if kind.uv_transform
                     for ref in (_first_texture(material, kind),)
                     if ref is not None and (ref.texcoord != 0 or ref.uv_transform is not None)}
    samplers = {kind.sampler: ref.sampling for kind in MATERIAL_KINDS if file_sampled(kind)
                for ref in (_first_texture(material, kind),) if ref is not None}
    return SurfaceMaps(color=color, height=height, name=material.name, specular=specular, gloss=gloss,
                       normal=normal, metallic_roughness=metallic_roughness,
                       uv_transforms=uv_transforms, emission=emission,
                       occlusion=occlusion, color_srgb=tex is None or tex.srgb,
                       emission_srgb=material.emissive_texture is None or material.emissive_texture.srgb,
                       color_wrap="repeat", samplers=samplers, **layer_maps(material))


def _first_texture(material, kind):
    """The texture whose sampler and coordinates a kind's map is read with: its first
    field's (a packed layer map: the first texture it has)."""
    if kind.name in PACKED_KINDS:
        return first_texture(material, kind)
    return getattr(material, kind.material_fields[0], None) if kind.material_fields else None


def material_parts(material) -> tuple[list[tuple[Chunk, tuple]], tuple[str, ...], str]:
    """(chunks with the parameters each brings, features, blend) that the material's maps
    call for."""
    from bumpkit.techniques.chunks import ALBEDO, ALPHA_CUTOUT, GLOSS_MAP, GLTF_MATERIAL, NORMAL_MAP, SPECULAR_MAP
    from bumpkit.techniques.ggsample09 import NORMAL_SCALE
    from bumpkit.techniques.material_layers import CLEARCOAT_NORMAL_SCALE, layer_parameters, material_layer_features
    from bumpkit.techniques.materials import (
        BASE_COLOR_FACTOR, EMISSIVE_FACTOR, GLOSS_PARAMETERS, OCCLUSION_STRENGTH, THRESHOLD,
    )

    parts: list[tuple[Chunk, tuple]] = [(ALBEDO, (BASE_COLOR_FACTOR,))]
    blend = "opaque"
    if material.alpha_mode == "MASK":
        parts.append((ALPHA_CUTOUT, (THRESHOLD,)))
    elif material.alpha_mode == "BLEND":
        blend = "alpha"
    features = ["MATERIAL_COLOR_FACTOR"]
    if material.lighting == "pbr":  # glTF metallic-roughness: one chunk for either core
        uniforms = (OCCLUSION_STRENGTH,) * (material.occlusion_texture is not None) + (EMISSIVE_FACTOR,) * _glows(material)
        if not material.unlit:  # the extensions' layers (techniques/material_layers.py), their textures
            layer_features = material_layer_features(material)
            uniforms += layer_parameters(material.layers, layer_features)
            uniforms += (CLEARCOAT_NORMAL_SCALE,) * ("MATERIAL_CLEARCOAT_NORMAL_MAP" in layer_features)
            features += layer_features
        parts.append((GLTF_MATERIAL, uniforms))
        if material.occlusion_texture is not None:
            features.append("MATERIAL_OCCLUSION")
        if _glows(material):
            features.append("MATERIAL_EMISSION")
    if material.unlit:
        features.append("MATERIAL_UNLIT")
    else:
        if material.specular_texture is not None:
            parts.append((SPECULAR_MAP, ()))
        if material.gloss_texture is not None:
            parts.append((GLOSS_MAP, GLOSS_PARAMETERS))
    if material.normal_texture is not None:
        parts.append((NORMAL_MAP, (NORMAL_SCALE,)))
    return parts, tuple(features), blend


def material_technique(material) -> Technique:
    """A technique made of the chunks the material's maps call for."""
    parts, features, blend = material_parts(material)
    return Technique(name=f"material:{material.name}", title=f"material {material.name}", section="§2-§5",
                     summary="a loaded model's material", chunks=tuple(c for c, _ in parts),
                     parameters=tuple(p for _, params in parts for p in params),
                     features=features, family="model", blend=blend)


TECHNIQUE_DECIDES = ("STAGE_NORMAL",)
"""Slots a catalogue technique keeps as it is on a model: its shading normal is the
technique's (a normal map only where the technique reads one)."""


def technique_on_material(technique: Technique, material) -> Technique:
    """A catalogue technique drawing a model's material: the technique's chunks, and the
    material's own in the stage slots the technique leaves free (glTF's metallic-roughness,
    occlusion and emission; OBJ's specular and gloss maps; a MASK cutout), so the
    material's maps are kept and both are lit by the one lighting core
    (``common/shading_frame.glsl``). A BLEND material makes an opaque technique blend. The
    name, family and parameters are the technique's, with the material chunks' own added."""
    from dataclasses import replace as with_fields

    parts, own_features, own_blend = material_parts(material)
    taken = {c.slot for c in technique.chunks} | set(TECHNIQUE_DECIDES)
    added = [(c, params) for c, params in parts if c not in technique.chunks and c.slot not in taken]
    # before the debug outputs, which read the finished surface
    at = next((k for k, c in enumerate(technique.chunks) if "/debug_" in c), len(technique.chunks))
    chunks = (*technique.chunks[:at], *(c for c, _ in added), *technique.chunks[at:])
    # the material's uniforms of every chunk drawn, the technique's own included (its
    # albedo_map chunk reads base_color_factor), each once
    names = {p.name for p in technique.parameters}
    parameters = technique.parameters
    for c, params in parts:
        if c in chunks:
            parameters += tuple(p for p in params if p.name not in names)
            names |= {p.name for p in params}
    features = technique.features + tuple(f for f in own_features if f not in technique.features)
    blend = technique.blend
    if own_blend == "alpha" and blend == "opaque" and not technique.passes and not technique.samples:
        blend = "alpha"
    return with_fields(technique, chunks=chunks, parameters=parameters, features=features, blend=blend)


def material_values_for(technique: Technique, material) -> dict:
    """The material's parameter values that ``technique`` has: its lighting core, factors
    and light (:func:`material_params`), so that the technique is lit as the material is."""
    return {k: v for k, v in material_params(material).items() if _has_parameter(technique, k)}


def material_params(material) -> dict:
    """The material's parameter values: its lighting core, and the Blinn-Phong or glTF
    factors: those that are not maps, and the ones that multiply the maps
    (``base_color_factor``: glTF baseColorFactor or MTL Kd with the coverage's constant
    part; ``emissive_factor``: emissiveFactor x KHR_materials_emissive_strength)."""
    from bumpkit.techniques.material_layers import layer_map_values, layer_values, material_layer_features
    from bumpkit.techniques.materials import EMISSIVE_FACTOR

    params = {"kspec": (*material.specular, 1.0), "kshi": float(min(max(material.shininess, 1.0), 1024.0)),
              "kdiff": (0.8, 0.8, 0.8, 1.0), "kamb": (0.35, 0.35, 0.35, 1.0), "light_eye": _LIGHT,
              "lighting": material.lighting,
              # clamped to the parameters' ranges, as texels holding them were
              "base_color_factor": tuple(min(max(float(c), 0.0), 1.0)
                                         for c in (*material.base_color[:3], coverage_factor(material)))}
    if material.lighting == "pbr" and material.occlusion_texture is not None:
        params["occlusion_strength"] = min(max(float(material.occlusion_strength), 0.0), 1.0)
    if _glows(material):
        params["emissive_factor"] = tuple(min(float(c) * float(material.emissive_strength), EMISSIVE_FACTOR.maximum)
                                          for c in material.emissive)
    if material.lighting == "pbr" and not material.unlit:
        features = material_layer_features(material)
        params.update(layer_values(material.layers, features), **layer_map_values(material, features))
    if material.lighting == "pbr":
        # the chunk derives K_spec per pixel (bumpkit.mesh.pbr's rule): the factor is 1
        params.update(kspec=(1.0, 1.0, 1.0, 1.0), metallic=float(material.metallic),
                      roughness=float(material.roughness))
    if material.alpha_mode == "MASK":
        params["alpha_threshold"] = float(material.alpha_cutoff)
    if material.normal_texture is not None:
        params["normal_scale"] = float(material.normal_scale)
    return params


def framing_camera(lo: np.ndarray, hi: np.ndarray, aspect: float, fovy: float = 0.5) -> Camera:
    """A camera on +z looking at the box's centre from far enough to see all of it (the
    head-on orbit of :mod:`bumpkit.scenes.framing`, ``--view 0,0``)."""
    from bumpkit.scenes.framing import frame_bounds

    return frame_bounds(lo, hi, aspect, azimuth=0.0, elevation=0.0, fovy=fovy)


def model_scene(path: Path, *, aspect: float = 4.0 / 3.0, settings=(), given_settings=(), technique: str | None = None,
                allow_external_files: bool = False, view=None, model=None, notes: list | None = None):
    """(scene, technique, params) for a model file; the first mesh is the scene's own
    object, the others static extras with their own techniques.

    ``technique`` (a catalogue name) draws the first mesh instead of its material's
    technique, on its material (:func:`technique_on_material`) and with its tangent frame.
    ``view`` (a :class:`~bumpkit.scenes.framing.ViewRequest`) chooses the camera; by
    default the file's first camera or the three-quarter orbit. ``settings`` (``(NAME,
    VALUE)`` pairs: a scene file's [params]) then ``given_settings`` (the caller's own:
    ``--set``, the library's ``params``) go to every object whose technique has the
    parameter (:func:`apply_settings`), once; a refused given one is a
    :class:`~bumpkit.scenes.settings.ParameterError` (the command line's usage error).
    ``allow_external_files`` is :func:`~bumpkit.mesh.load_model`'s; ``model``, the file
    already loaded by it (the viewer keeps it for its cameras), saves reading it twice.
    A material's value beyond its parameter's range is drawn at the range's end, with a
    note appended to ``notes`` (:func:`~bumpkit.scenes.file_values.within_ranges`).
    A material without heights keeps :data:`~bumpkit.render.scene.NO_HEIGHTS`: the
    renderer draws it flush with the polygon for the values drawn.
    """
    from bumpkit.mesh.load import load_model
    from bumpkit.scenes.file_values import within_ranges
    from bumpkit.scenes.settings import ParameterError
    from bumpkit.techniques import get_technique

    if model is None:
        model = load_model(path, allow_external_files=allow_external_files)
    chosen = get_technique(technique) if technique is not None else None
    objects, maps_of = [], {}  # (mesh, material, maps) per object; one map set per material
    for mesh, index in drawn_meshes(model, path, chosen):
        material = model.materials[index]
        if index not in maps_of:
            maps_of[index] = material_maps(material)
        objects.append((mesh, material, maps_of[index]))
    if not objects:
        raise InputError(Text(N_("{path}: the model has no triangles to draw"), path=path))
    techniques = [material_technique(material) for _, material, _ in objects]
    values = [material_params(material) for _, material, _ in objects]
    if chosen is not None:
        # a catalogue technique in the material's place keeps the material's maps, lighting
        # core and factors
        material = objects[0][1]
        techniques[0] = technique_on_material(chosen, material)
        values[0] = material_values_for(techniques[0], material)
    said = {}  # one note per material and value, however many objects share it
    for k, (technique_k, (_, material, _)) in enumerate(zip(techniques, objects)):
        values[k], moved = within_ranges(technique_k, values[k], f"material {material.name!r}")
        said.update((str(note), note) for note in moved)
    if notes is not None:
        notes.extend(said.values())
    values = apply_settings(path, list(zip(techniques, values)), settings)
    try:
        values = apply_settings(path, list(zip(techniques, values)), given_settings)
    except InputError as err:
        raise ParameterError(message(err)) from None
    from bumpkit.scenes.framing import model_camera

    camera = model_camera(model, aspect, view)
    extras = tuple(
        SceneObject(mesh=mesh, maps=maps, technique=tech, params=tuple(params.items()), double_sided=mat.double_sided)
        for (mesh, mat, maps), tech, params in list(zip(objects, techniques, values))[1:]
    )
    mesh, mat, maps = objects[0]
    scene = Scene(mesh=mesh, maps=maps, camera=camera, turns_per_cycle=0.0, extras=extras,
                  light_eye=_LIGHT, double_sided=mat.double_sided)
    return scene, techniques[0], values[0]


def drawn_meshes(model, path: Path, chosen: Technique | None) -> list[tuple]:
    """(mesh, material index) of each of the model's meshes as a scene draws it: with a
    MikkTSpace frame where its material needs one (and the first mesh where ``chosen``, the
    catalogue technique drawing it, does), vertex alpha as its material reads it."""
    from bumpkit.mesh.tangents import ensure_tangents

    out = []
    for k, (mesh, index) in enumerate(model.meshes):
        material = model.materials[index]
        if material.needs_tangents or (k == 0 and chosen is not None and chosen.needs_tangents):
            mesh = ensure_tangents(mesh, source=path)
        if mesh.colors is not None:
            mesh = replace(mesh, colors=material.vertex_alpha(mesh.colors))
        out.append((mesh, index))
    return out


def posed_scene(scene: Scene, model, path: Path, chosen: Technique | None) -> Scene:
    """``scene`` (made by :func:`model_scene` from the same file) with the meshes of
    ``model``, the file posed at another time, and its lights where the scene shines the
    file's (``--lights file|both``): each placed by its node's world matrix of that pose,
    as the meshes are. The maps, techniques, camera and the choice of lights stay."""
    meshes = [mesh for mesh, _ in drawn_meshes(model, path, chosen)]
    if len(meshes) != 1 + len(scene.extras):
        raise ValueError(f"{path}: {len(meshes)} meshes posed, the scene draws {1 + len(scene.extras)}")
    lights = tuple(model.lights) if scene.lights else ()
    if len(lights) != len(scene.lights):
        raise ValueError(f"{path}: {len(lights)} lights posed, the scene shines {len(scene.lights)}")
    return replace(scene, mesh=meshes[0], extras=tuple(replace(o, mesh=m) for o, m in zip(scene.extras, meshes[1:])),
                   lights=lights)


def _has_parameter(technique: Technique, name: str) -> bool:
    return any(p.name == name for p in technique.all_parameters())


def apply_settings(path: Path, drawn: list[tuple[Technique, dict]], settings) -> list[dict]:
    """Each object's parameter values with the settings its technique has.

    A model's objects are drawn with different techniques (one per material: cutout,
    alpha blending, normal map ...), so a setting goes to those that have it, and a name
    that none has is a one-line :class:`InputError` naming the techniques and their
    parameters. Values are checked against each technique's ranges.
    """
    from bumpkit.techniques.lighting import LIGHTING_PARAMETERS

    out = [dict(params) for _, params in drawn]
    for name, value in settings:
        takers = [k for k, (tech, _) in enumerate(drawn) if _has_parameter(tech, name)]
        if not takers:
            own: dict[tuple[str, ...], list[str]] = {}
            for tech, _ in drawn:
                names = tuple(p.name for p in tech.parameters)
                if tech.name not in own.setdefault(names, []):
                    own[names].append(tech.name)
            none = shown(Text(N_("no own parameters")))
            listing = "; ".join(f"{', '.join(techs)}: {', '.join(names) or none}" for names, techs in own.items())
            shared = ", ".join(p.name for p in LIGHTING_PARAMETERS)
            raise InputError(Text(N_("{path}: --set {name}: none of the techniques the model is drawn with has this "
                                     "parameter ({listing}; all of them: {shared})"), path=path, name=name,
                                  listing=listing, shared=shared))
        for k in takers:
            out[k][name] = value
    for (tech, _), params in zip(drawn, out):
        tech.resolve(params)  # out-of-range values fail here, before any drawing
    return out
