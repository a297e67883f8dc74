"""Scenes from model files (glTF 2.0, OBJ + MTL): each mesh with its material's maps and
a technique assembled from the material's features, framed by the camera.

Material rule (the lecture's Blinn-Phong, not glTF's PBR; the conformance checks do not
depend on it): K_diff = base colour (times its texture), K_spec and K_shi from the
material's specular and shininess (which ``bumpkit.mesh.pbr`` derives from metallic and
roughness), K_diff and alpha multiplied by the vertex colours where the mesh has them
(glTF COLOR_0), alpha mode OPAQUE / MASK (cutout at alphaCutoff) / BLEND (straight alpha)
with the coverage ``MaterialDesc`` defines, applied once,
normal maps in tangent space with MikkTSpace tangents (supplied ones as given, missing
ones generated).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError
from bumpkit.gl.textures import as_rgba
from bumpkit.render.camera import Camera
from bumpkit.render.scene import Scene, SceneObject, SurfaceMaps
from bumpkit.techniques.model import Technique

_LIGHT = (0.3, 0.5, 1.0)
"""A light from the front, a little above and to the right: every cell of a test board lit."""


GLOSS_RANGE = (1.0, 1024.0)
"""K_shi of gloss 0 and 1 for maps made from roughness (the log gloss mapping)."""


def _resample(image: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Nearest-texel resampling of a map to another map's size (maps may differ in size)."""
    if image.shape[:2] == shape:
        return image
    rows = (np.arange(shape[0]) + 0.5) * image.shape[0] / shape[0]
    cols = (np.arange(shape[1]) + 0.5) * image.shape[1] / shape[1]
    return image[rows.astype(int)][:, cols.astype(int)]


def _metallic_roughness(material, color: np.ndarray):
    """Per-texel K_diff colour, K_spec map and gloss map from glTF's metallic-roughness
    texture (G roughness, B metallic, times the factors), by ``bumpkit.mesh.pbr``'s rule;
    the gloss is K_shi on the log scale of GLOSS_RANGE."""
    from bumpkit.mesh.pbr import diffuse_from_metallic, roughness_to_shininess, specular_from_metallic

    if color.shape[:2] == (1, 1):
        color = np.broadcast_to(color, material.metallic_roughness_texture.image.shape[:2] + (4,))
    mr = _resample(as_rgba(material.metallic_roughness_texture.image), color.shape[:2])
    metal = mr[..., 2] * material.metallic
    rough = mr[..., 1] * material.roughness
    diffuse = np.concatenate([diffuse_from_metallic(color[..., :3], metal), color[..., 3:]], axis=2)
    specular = np.concatenate([specular_from_metallic(color[..., :3], metal), np.ones_like(color[..., 3:])], axis=2)
    lo, hi = GLOSS_RANGE
    gloss = np.log(roughness_to_shininess(rough) / lo) / np.log(hi / lo)
    return diffuse.astype(np.float32), specular.astype(np.float32), gloss.astype(np.float32)


def _colour_map(image: np.ndarray | None, factor, alpha: np.ndarray) -> np.ndarray:
    """float32 (H, W, 4): RGB = the image's colour (grey spread; white without an image)
    times ``factor``, A = ``alpha``; both at the larger of their sizes (nearest texel).
    Written into the result, so a large texture needs no float copies beside it."""
    size = image.shape[:2] if image is not None else (1, 1)
    shape = (max(size[0], alpha.shape[0]), max(size[1], alpha.shape[1]))
    color = np.empty(shape + (4,), np.float32)
    rgb = color[..., :3]
    if image is None:
        rgb[...] = 1.0
    else:
        source = _resample(image, shape)
        rgb[...] = source[..., :1] if source.shape[2] <= 2 else source[..., :3]
    rgb *= np.asarray(factor, np.float32)
    color[..., 3] = _resample(alpha, shape)
    return color


def material_maps(material) -> SurfaceMaps:
    """The material's maps as SurfaceMaps; factors are multiplied into the images.

    The colour map's RGB is K_diff's colour (base colour ⊗ its texture); its alpha is the
    coverage's texture part, :meth:`~bumpkit.mesh.model.MaterialDesc.alpha_map`, and not
    the texture's own alpha as well, so that alpha is applied once (the vertex part rides
    on the mesh's colours). Maps of different sizes meet at the larger size (nearest texel).
    """
    tex = material.base_color_texture
    color = _colour_map(tex.image if tex is not None else None, material.base_color[:3], material.alpha_map())
    normal = None
    if material.normal_texture is not None:
        image = material.normal_texture.image
        # filled in place: no full-size temporaries beside the result
        normal = np.zeros(image.shape[:2] + (4,), np.float32)
        rgb = normal[..., :3]
        rgb[...] = image[..., :3]
        rgb *= np.float32(2.0)
        rgb -= np.float32(1.0)
    specular = None
    if material.specular_texture is not None:
        specular = np.multiply(as_rgba(material.specular_texture.image),
                               np.asarray((*material.specular, 1.0), np.float32), dtype=np.float32)
    gloss = material.gloss_texture.single().astype(np.float32) if material.gloss_texture is not None else None
    if material.metallic_roughness_texture is not None:
        color, specular, gloss = _metallic_roughness(material, color)
    elif material.metallic > 0.0:
        color = color.copy()
        color[..., :3] *= 1.0 - material.metallic
    height = (material.bump_texture.single().astype(np.float32) if material.bump_texture is not None
              else np.zeros((1, 1), np.float32))
    wrap_s, wrap_t, filt = "repeat", "repeat", "linear"
    if tex is not None:
        wrap_s, wrap_t, filt = tex.wrap_s, tex.wrap_t, tex.mag_filter
    return SurfaceMaps(color=np.asarray(color, dtype=np.float32), height=height, name=material.name, specular=specular, gloss=gloss,
                       normal=normal, color_wrap=wrap_s, color_wrap_t=wrap_t if wrap_t != wrap_s else None, color_filter=filt)


def material_technique(material) -> Technique:
    """A technique made of the chunks the material's maps call for."""
    from bumpkit.techniques.ggsample09 import NORMAL_SCALE
    from bumpkit.techniques.materials import THRESHOLD

    chunks = ["chunks/albedo_map.frag.glsl"]
    parameters = []
    blend = "opaque"
    if material.alpha_mode == "MASK":
        chunks.append("chunks/alpha_cutout.frag.glsl")
        parameters.append(THRESHOLD)
    elif material.alpha_mode == "BLEND":
        blend = "alpha"
    from bumpkit.techniques.materials import GLOSS_PARAMETERS

    per_texel = material.metallic_roughness_texture is not None
    if material.specular_texture is not None or per_texel:
        chunks.append("chunks/specular_map.frag.glsl")
    if material.gloss_texture is not None or per_texel:
        chunks.append("chunks/gloss_map.frag.glsl")
        parameters.extend(GLOSS_PARAMETERS)
    if material.normal_texture is not None:
        chunks.append("chunks/normal_map.frag.glsl")
        parameters.append(NORMAL_SCALE)
    return Technique(name=f"material:{material.name}", title=f"material {material.name}", section="§2-§5",
                     summary="a loaded model's material", chunks=tuple(chunks), parameters=tuple(parameters),
                     family="model", blend=blend)


def material_params(material) -> dict:
    params = {"kspec": (*material.specular, 1.0), "kshi": float(min(max(material.shininess, 1.0), 1024.0)),
              "kdiff": (0.8, 0.8, 0.8, 1.0), "kamb": (0.35, 0.35, 0.35, 1.0), "light_eye": _LIGHT}
    if material.metallic_roughness_texture is not None:
        params.update(kspec=(1.0, 1.0, 1.0, 1.0), gloss_min=GLOSS_RANGE[0], gloss_max=GLOSS_RANGE[1])
    if material.alpha_mode == "MASK":
        params["alpha_threshold"] = float(material.alpha_cutoff)
    if material.normal_texture is not None:
        params["normal_scale"] = float(material.normal_scale)
    return params


def framing_camera(lo: np.ndarray, hi: np.ndarray, aspect: float, fovy: float = 0.5) -> Camera:
    """A camera on +z looking at the box's centre from far enough to see all of it."""
    centre = (lo + hi) / 2.0
    half = (hi - lo) / 2.0
    fit_y = half[1] / math.tan(fovy / 2.0)
    fit_x = half[0] / (math.tan(fovy / 2.0) * aspect)
    distance = max(fit_x, fit_y) * 1.08 + half[2]
    eye = (float(centre[0]), float(centre[1]), float(centre[2] + distance))
    near = max(distance - 2.0 * np.linalg.norm(half) - 1e-3, distance * 0.05)
    far = distance + 2.0 * np.linalg.norm(half) + 1.0
    return Camera(eye=eye, target=tuple(float(c) for c in centre), fovy=fovy, near=float(near), far=float(far))


def model_scene(path: Path, *, aspect: float = 4.0 / 3.0, settings=(), technique: str | None = None,
                allow_external_files: bool = False):
    """(scene, technique, params) for a model file; the first mesh is the scene's own
    object, the others static extras with their own techniques.

    ``technique`` (a catalogue name) draws the first mesh instead of its material's
    technique. ``settings`` (``(NAME, VALUE)`` pairs: ``--set``, a scene file's [params])
    go to every object whose technique has the parameter (:func:`apply_settings`).
    ``allow_external_files`` is :func:`~bumpkit.mesh.load_model`'s.
    """
    from bumpkit.mesh.load import load_model
    from bumpkit.mesh.tangents import ensure_tangents
    from bumpkit.techniques import get_technique

    model = load_model(path, allow_external_files=allow_external_files)
    objects, maps_of = [], {}  # (mesh, material, maps) per object; one map set per material
    for mesh, index in model.meshes:
        material = model.materials[index]
        if material.needs_tangents:
            mesh = ensure_tangents(mesh, source=path)
        if mesh.colors is not None:
            mesh = replace(mesh, colors=material.vertex_alpha(mesh.colors))
        if index not in maps_of:
            maps_of[index] = material_maps(material)
        objects.append((mesh, material, maps_of[index]))
    if not objects:
        raise InputError(f"{path}: the model has no triangles to draw")
    techniques = [material_technique(material) for _, material, _ in objects]
    values = [material_params(material) for _, material, _ in objects]
    if technique is not None:
        techniques[0], values[0] = get_technique(technique), {}
    values = apply_settings(path, list(zip(techniques, values)), settings)
    lo, hi = model.bounds()
    camera = framing_camera(lo, hi, aspect)
    extras = tuple(
        SceneObject(mesh=mesh, maps=maps, technique=tech, params=tuple(params.items()), double_sided=mat.double_sided)
        for (mesh, mat, maps), tech, params in list(zip(objects, techniques, values))[1:]
    )
    mesh, mat, maps = objects[0]
    scene = Scene(mesh=mesh, maps=maps, camera=camera, turns_per_cycle=0.0, extras=extras,
                  light_eye=_LIGHT, double_sided=mat.double_sided)
    return scene, techniques[0], values[0]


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
            listing = "; ".join(f"{', '.join(techs)}: {', '.join(names) or 'no own parameters'}"
                                for names, techs in own.items())
            shared = ", ".join(p.name for p in LIGHTING_PARAMETERS)
            raise InputError(f"{path}: --set {name}: none of the techniques the model is drawn with has this parameter "
                             f"({listing}; all of them: {shared})")
        for k in takers:
            out[k][name] = value
    for (tech, _), params in zip(drawn, out):
        tech.resolve(params)  # out-of-range values fail here, before any drawing
    return out
