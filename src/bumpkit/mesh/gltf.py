"""glTF 2.0 (``.gltf`` with external or embedded buffers, and ``.glb``) to a :class:`Model`.

What is read:

* **Geometry**: POSITION, NORMAL, TEXCOORD_0, TEXCOORD_1, TANGENT and COLOR_0; indices (u8/u16/u32, or none);
  the attributes' integer forms of ``KHR_mesh_quantization`` (normalised or not: a node's
  scale undoes the quantisation); Draco-compressed primitives
  (``KHR_draco_mesh_compression``, :mod:`bumpkit.mesh.gltf_draco`, the ``draco`` extra);
  meshopt-compressed buffer views (``EXT_meshopt_compression``, :mod:`bumpkit.mesh.gltf_meshopt`,
  the ``meshopt`` extra);
  TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN (strips and fans are turned into triangles,
  dropping the degenerate ones a strip uses to restart); POINTS and LINES are refused.
  A primitive without NORMAL gets flat normals (each triangle its own vertices) and its
  TANGENT is ignored, as the specification says.
* **Scene graph**: the default scene (else the first, else every root node) is flattened
  into world-space meshes: positions by the node's world matrix ``M``, normals by
  ``(M⁻¹)ᵀ``, tangents' xyz by ``M`` (renormalised). Where ``det M < 0`` (a mirroring
  node) the triangle winding is reversed, so that front faces stay counter-clockwise, and
  the tangents' w is negated, because ``cross(M n, M t) = det(M) M⁻ᵀ cross(n, t)``: the
  bitangent ``w · cross(n, t)`` must keep following the texture's up direction. Nodes with
  a singular matrix (scale 0, used to hide things) are skipped.
* **Cameras**: the scene's camera nodes, with their world matrices, type, ``yfov``,
  ``znear``, ``zfar`` and ``aspectRatio`` (:class:`~bumpkit.mesh.model.CameraDesc`, in
  ``Model.cameras``; :mod:`bumpkit.scenes.framing` uses them).
* **Lights**: ``KHR_lights_punctual`` on the scene's nodes (:mod:`bumpkit.mesh.gltf_lights`,
  in ``Model.lights``), placed by the same world matrices as the meshes, so a posed
  model's lights are where the pose puts their nodes.
* **Tangents**: supplied TANGENTs are kept as given. A primitive whose material has a
  normal map and no TANGENT gets MikkTSpace tangents computed in the mesh's own space
  (before the node transform), as glTF prescribes (:mod:`bumpkit.mesh.tangents`).
* **Materials**: base colour factor and texture (its alpha channel, where it has one, is
  the alpha map: coverage = factor alpha · texture alpha · COLOR_0 alpha, once, see
  :class:`~bumpkit.mesh.model.MaterialDesc`), metallic-roughness (lit by glTF's BRDF, or mapped onto Blinn-Phong by :mod:`bumpkit.mesh.pbr`), normal
  texture and scale, occlusion and strength, emissive, alphaMode / alphaCutoff,
  doubleSided, and each texture's sampler (wrapS/wrapT, magFilter/minFilter). Images are
  decoded from buffer views, data URIs or external files; KTX2 images
  (``KHR_texture_basisu``, :mod:`bumpkit.mesh.gltf_ktx2`, the ``ktx2`` extra) as PNGs are.
  The material extensions' layers (ior, specular, clearcoat, sheen, transmission, volume)
  and specular-glossiness (converted) are read by :mod:`bumpkit.mesh.gltf_material_extensions`.

Texture coordinates are used as stored: glTF's (0, 0) is the top-left of the image, which
is bumpkit's orientation too (t = 0 is image row 0).
"""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np

from bumpkit.i18n import N_, Text
from bumpkit.io._text import show_path
from bumpkit.mesh.gltf_animation import pick_clip, read_clips
from bumpkit.mesh.gltf_deform import joint_matrices, morph_weights, morphed, skinned
from bumpkit.map_kinds import gltf_texture_slots
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.gltf_lights import scene_lights
from bumpkit.mesh.gltf_material_extensions import DRAWN_EXTENSIONS, apply_material_extensions, extension_texture_info
from bumpkit.mesh.gltf_nodes import local_matrix, to_world, world_matrices
from bumpkit.mesh.gltf_draco import decode_primitive, needs_decoding
from bumpkit.mesh.gltf_texture_transform import texture_transform
from bumpkit.mesh.gltf_volume_scale import scaled_volume_material
from bumpkit.mesh.gltf_primitive import MODE_NAMES, check_mode, primitive_triangles, primitive_where, triangulate
from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.model import CameraDesc, MaterialDesc, Model, TextureRef
from bumpkit.mesh.pbr import roughness_to_shininess, specular_from_metallic
from bumpkit.mesh.tangents import generate_tangents
from bumpkit.mesh.texture_images import image_from_bytes, image_from_file
from bumpkit.mesh.validate import validate_geometry, validate_mesh

WRAP_NAMES = {10497: "repeat", 33071: "clamp", 33648: "mirror"}
FILTER_NAMES = {
    9728: "nearest", 9729: "linear",
    9984: "nearest_mipmap_nearest", 9985: "linear_mipmap_nearest",
    9986: "nearest_mipmap_linear", 9987: "linear_mipmap_linear",
}
__all__ = ["MODE_NAMES", "GltfPoser", "load_gltf", "triangulate"]
SUPPORTED_EXTENSIONS = frozenset({"KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_unlit",
                                  "KHR_draco_mesh_compression", "KHR_mesh_quantization", "EXT_texture_webp",
                                  "EXT_meshopt_compression", "KHR_texture_basisu", "KHR_lights_punctual",
                                  *DRAWN_EXTENSIONS})
"""Extensions bumpkit implements; a file that *requires* any other is refused."""

DEFAULT_MATERIAL_NAME = "glTF default material"


def load_gltf(path: str | os.PathLike[str], *, allow_external_files: bool = False, seconds: float | None = None,
              animation: str | int | None = None, scene: int | None = None) -> Model:
    """Read a ``.gltf`` or ``.glb`` file into world-space meshes and materials.

    ``allow_external_files`` lets buffer and image URIs lead outside the file's folder
    (refused by default, :mod:`bumpkit.mesh.external_files`). ``seconds``: the meshes
    posed by the file's animation at that time (``animation``: its name or index, else
    the first; :mod:`bumpkit.mesh.gltf_animation`); without it, the nodes as stored. Morph
    targets (with the mesh's and node's default weights) and skins are applied either way
    (:mod:`bumpkit.mesh.gltf_deform`). ``scene``: the file's scene of that index instead of
    its default one.

    Raises
    ------
    InputError
        One line naming the file and the problem: malformed JSON or GLB, a buffer shorter
        than its accessors, an index out of range, a missing buffer or texture file (with
        the texture and material that use it), points or lines, an unsupported required
        extension; a URI outside the folder; a primitive the geometry rules refuse
        (:mod:`bumpkit.mesh.validate`: empty, non-finite, out of range, zero area); more
        than the memory budget.
    """
    chosen = animation is not None
    poser = GltfPoser(path, allow_external_files=allow_external_files, animation=animation, scene=scene)
    return poser.model(0.0 if seconds is None and chosen else seconds)


class GltfPoser:
    """A glTF file read once (its buffers, images and animations) and posed at any time
    of one of its animations (``animation``: a name or index, else the first)."""

    def __init__(self, path: str | os.PathLike[str], *, allow_external_files: bool = False,
                 animation: str | int | None = None, scene: int | None = None):
        doc = GltfDocument(path, allow_external_files=allow_external_files)
        self.clips = read_clips(doc)
        self.clip = pick_clip(self.clips, animation, show_path(doc.path))
        self._loader = _GltfLoader(doc, scene=scene)

    def model(self, seconds: float | None = None) -> Model:
        """The model posed at ``seconds`` of the clip; None (or a file without animations):
        at rest, its nodes as stored."""
        clip = self.clip if seconds is not None else None
        self._loader.pose = clip.pose(seconds) if clip is not None else {}
        self._loader.notes = []
        model = self._loader.load()
        return replace(model, animations=[(c.name, c.duration) for c in self.clips],
                       posed=(clip.name, float(seconds)) if clip is not None else None)


class _GltfLoader:
    def __init__(self, doc: GltfDocument, pose: dict[int, dict[str, np.ndarray]] | None = None,
                 scene: int | None = None):
        self.doc = doc
        self.pose = pose or {}
        self.scene = scene  # the scene drawn: None, the file's default
        self.gltf = doc.gltf
        self.notes: list[str] = []
        self._images: dict[int, np.ndarray] = {}
        self.rest_nodes: frozenset[int] = frozenset()  # meshes left at rest: posed in the vertex stage
        self.drawn: list[tuple[int, int]] = []  # (node, primitive) of each mesh load() gives, in order

    # -- top level -----------------------------------------------------------------------
    def load(self) -> Model:
        required = set(self.gltf.extensionsRequired or []) - SUPPORTED_EXTENSIONS
        if required:
            raise self.doc.error(N_("requires the glTF extension(s) {extensions}, which bumpkit does not support"),
                                 extensions=', '.join(sorted(required)))
        unsupported = set(self.gltf.extensionsUsed or []) - SUPPORTED_EXTENSIONS
        if unsupported:
            self.notes.append(Text(N_("ignored optional extension(s): {extensions}"),
                                   extensions=", ".join(sorted(unsupported))))
        materials = [self._material(i, m) for i, m in enumerate(self.gltf.materials or [])]
        default_index = None
        meshes: list[tuple[Mesh, int]] = []
        local_cache: dict[tuple, Mesh] = {}
        scaled_materials: dict[tuple, int] = {}
        worlds = dict(self._scene_nodes())
        self.drawn = []
        for node_index, world in self._mesh_nodes():
            node = self.gltf.nodes[node_index]
            mesh_def = self.doc.item("meshes", node.mesh, f"node {node_index}")
            targets = max((len(p.targets or []) for p in mesh_def.primitives or []), default=0)
            rest = node_index in self.rest_nodes  # its vertices as stored, in its own space
            weights = None if rest else morph_weights(self.doc, node_index, node.mesh,
                                                      self.pose.get(node_index, {}).get("weights"), targets)
            joints = joint_matrices(self.doc, node.skin, worlds.get) if node.skin is not None and not rest else None
            for k, primitive in enumerate(mesh_def.primitives or []):
                material_index = primitive.material
                if material_index is None:
                    if default_index is None:
                        default_index = len(materials)
                        materials.append(_default_material())
                    material_index = default_index
                elif not isinstance(material_index, int) or not 0 <= material_index < len(materials):
                    raise self.doc.error(N_("mesh {mesh} primitive {primitive} uses material {index}, but the file "
                                            "has {count}"),
                                         mesh=node.mesh, primitive=k, index=repr(material_index), count=len(materials))
                if node.skin is None:  # a volume's thickness scales with its node (gltf_volume_scale)
                    material_index = scaled_volume_material(materials, material_index, world, scaled_materials)
                # a skinned mesh is placed by its joints (the node's own transform is ignored)
                key = (node.mesh, k, None if rest else weights.tobytes(), node_index if joints is not None else None)
                where = primitive_where(mesh_def.name, node.mesh, k)
                if key not in local_cache:
                    name = _primitive_name(mesh_def.name, node.mesh, k, len(mesh_def.primitives))
                    local_cache[key] = self._primitive(primitive, name, where, materials[material_index],
                                                       weights=weights, joints=joints)
                with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused just below
                    placed = to_world(local_cache[key], world if joints is None and not rest else np.eye(4))
                if placed is not local_cache[key]:
                    validate_mesh(placed, source=self.doc.path, where=f"node {node_index} {where}")
                meshes.append((placed, material_index))
                self.drawn.append((node_index, k))
        if not meshes:
            raise self.doc.error(N_("no triangle meshes in the scene"))
        return Model(meshes=meshes, materials=materials, source=self.doc.path, notes=self.notes,
                     cameras=self._cameras(), lights=scene_lights(self.doc, worlds.items(), self.pose))

    # -- scene graph ---------------------------------------------------------------------
    def _cameras(self) -> list[CameraDesc]:
        """The cameras on the scene's nodes, depth first, with their nodes' world matrices."""
        out = []
        for index, world in self._scene_nodes():
            node = self.gltf.nodes[index]
            if node.camera is None:
                continue
            camera = self.doc.item("cameras", node.camera, f"node {index}")
            name = camera.name or node.name or f"camera {node.camera}"
            if camera.type == "orthographic":
                out.append(CameraDesc(name=name, world=world, kind="orthographic"))
                continue
            p = camera.perspective
            if camera.type != "perspective" or p is None or not p.yfov or p.yfov <= 0:
                raise self.doc.error(N_("camera {camera} ({name}): not a perspective camera with a positive yfov"),
                                     camera=node.camera, name=name)
            out.append(CameraDesc(name=name, world=world, yfov=float(p.yfov), znear=float(p.znear or 0.01),
                                  zfar=float(p.zfar) if p.zfar else None,
                                  aspect_ratio=float(p.aspectRatio) if p.aspectRatio else None))
        return out

    def _mesh_nodes(self) -> list[tuple[int, np.ndarray]]:
        """(node, world matrix) for every node with a mesh in the scene, depth first."""
        found = []
        for index, world in self._scene_nodes():
            if self.gltf.nodes[index].mesh is None:
                continue
            if abs(np.linalg.det(world[:3, :3])) < 1e-12:
                self.notes.append(Text(N_("node {index} ({name}): skipped, its matrix is singular"),
                                       index=index, name=self.gltf.nodes[index].name or Text(N_("unnamed"))))
            else:
                found.append((index, world))
        return found

    def _scene_nodes(self) -> list[tuple[int, np.ndarray]]:
        """(node, world matrix) for every node of the scene, depth first, posed by :attr:`pose`."""
        return world_matrices(self.doc, self.scene_roots(),
                              lambda index, node: local_matrix(node, self.doc, index, self.pose.get(index)))

    def scene_roots(self) -> list[int]:
        """The root nodes of the scene drawn: the one asked for, else the default, else the first,
        else every node that is no node's child."""
        nodes = self.gltf.nodes or []
        scenes = self.gltf.scenes or []
        if self.scene is not None:
            if not 0 <= self.scene < len(scenes):
                raise self.doc.error(Text(N_("has no scene {scene} (it has {count}: 0..{last})"), scene=self.scene,
                                          count=len(scenes), last=len(scenes) - 1)
                                     if scenes else Text(N_("has no scene {scene} (it has none)"), scene=self.scene))
            return list(scenes[self.scene].nodes or [])
        if scenes:
            scene_index = self.gltf.scene if self.gltf.scene is not None else 0
            return list(self.doc.item("scenes", scene_index, "the default scene").nodes or [])
        children = {c for n in nodes for c in (n.children or [])}
        return [i for i in range(len(nodes)) if i not in children]

    # -- geometry ------------------------------------------------------------------------
    def _primitive(self, primitive, name: str, where: str, material: MaterialDesc, *, weights=None,
                   joints=None) -> Mesh:
        doc = self.doc
        mode = check_mode(doc, primitive.mode, where)
        attributes = primitive.attributes
        if attributes is None or attributes.POSITION is None:
            raise doc.error(N_("{where} has no POSITION attribute"), where=where)
        if needs_decoding(doc, primitive):
            decode_primitive(doc, primitive, where)
        positions = self._attribute(attributes.POSITION, 3, f"{where} POSITION")
        count = len(positions)
        normals = self._attribute(attributes.NORMAL, 3, f"{where} NORMAL", count)
        uvs = self._attribute(attributes.TEXCOORD_0, 2, f"{where} TEXCOORD_0", count)
        uvs1 = self._attribute(attributes.TEXCOORD_1, 2, f"{where} TEXCOORD_1", count)
        tangents = self._attribute(attributes.TANGENT, 4, f"{where} TANGENT", count)
        colors = self._colors(attributes.COLOR_0, f"{where} COLOR_0", count)
        if weights is not None:
            positions, normals, tangents = morphed(doc, primitive, where, weights, positions, normals, tangents)
        if joints is not None:
            positions, normals, tangents = skinned(doc, primitive, where, joints, positions, normals, tangents)
        triangles = primitive_triangles(doc, primitive.indices, mode, count, where)
        validate_geometry(positions, triangles, source=doc.path, where=where,
                          attributes={"NORMAL": normals, "TEXCOORD_0": uvs, "TANGENT": tangents, "COLOR_0": colors})

        has_uvs = uvs is not None
        uvs = uvs if has_uvs else np.zeros((count, 2), dtype=np.float32)
        if normals is None:
            corners = triangles.reshape(-1)
            positions, normals, uvs, triangles = _flat_shaded(positions, uvs, triangles)
            tangents = None
            colors = colors[corners] if colors is not None else None
            uvs1 = uvs1[corners] if uvs1 is not None else None
        if colors is not None:
            colors = np.ascontiguousarray(np.clip(colors, 0.0, 1.0), dtype=np.float32)
        mesh = Mesh(positions=positions, normals=normals, uvs=uvs, indices=triangles.astype(np.uint32),
                    tangents=tangents, name=name, has_uvs=has_uvs, colors=colors, uvs1=uvs1)
        if tangents is None and has_uvs and material.normal_texture is not None:
            mesh = generate_tangents(mesh)
        return mesh

    def _attribute(self, accessor, width: int, what: str, count: int | None = None) -> np.ndarray | None:
        if accessor is None:
            return None
        values = self.doc.read_accessor(accessor)
        if values.shape[1] != width:
            raise self.doc.error(N_("{what} (accessor {accessor}) has {components} components, expected {width}"),
                                 what=what, accessor=accessor, components=values.shape[1], width=width)
        if count is not None and len(values) != count:
            raise self.doc.error(N_("{what} (accessor {accessor}) has {count} elements, POSITION has {positions}"),
                                 what=what, accessor=accessor, count=len(values), positions=count)
        return np.ascontiguousarray(values, dtype=np.float32)

    def _colors(self, accessor, what: str, count: int) -> np.ndarray | None:
        """COLOR_0 as (N, 4) linear RGBA: VEC3 (alpha 1) or VEC4, float or normalised
        unsigned byte / short, as the specification allows."""
        if accessor is None:
            return None
        acc = self.doc.item("accessors", accessor, what)
        if acc.componentType != 5126 and not (acc.componentType in (5121, 5123) and acc.normalized):
            raise self.doc.error(N_("{what} (accessor {accessor}) must be float or normalized unsigned byte/short"),
                                 what=what, accessor=accessor)
        values = self.doc.read_accessor(accessor)
        if values.shape[1] not in (3, 4):
            raise self.doc.error(N_("{what} (accessor {accessor}) has {components} components, expected 3 or 4"),
                                 what=what, accessor=accessor, components=values.shape[1])
        if len(values) != count:
            raise self.doc.error(N_("{what} (accessor {accessor}) has {count} elements, POSITION has {positions}"),
                                 what=what, accessor=accessor, count=len(values), positions=count)
        if values.shape[1] == 3:
            values = np.hstack([values, np.ones((count, 1), np.float32)])
        return np.ascontiguousarray(values, dtype=np.float32)  # clipped once validated: clip hides infinity

    # -- materials -----------------------------------------------------------------------
    def _material(self, index: int, m) -> MaterialDesc:
        name = m.name or f"material {index}"
        pbr = m.pbrMetallicRoughness
        base = tuple(float(c) for c in (pbr.baseColorFactor if pbr and pbr.baseColorFactor else (1, 1, 1, 1)))
        metallic = float(pbr.metallicFactor) if pbr and pbr.metallicFactor is not None else 1.0
        roughness = float(pbr.roughnessFactor) if pbr and pbr.roughnessFactor is not None else 1.0
        # every texture slot from the map kinds (bumpkit.map_kinds): pbrMetallicRoughness's or the material's own
        textures = {field: self._texture(_slot_of(m, pbr, slot), name, slot, srgb=kind.is_colour(field))
                    for kind, field, slot in gltf_texture_slots()}
        base_texture = textures["base_color_texture"]
        normal = m.normalTexture
        occlusion = m.occlusionTexture
        alpha_mode = m.alphaMode or "OPAQUE"
        if alpha_mode not in ("OPAQUE", "MASK", "BLEND"):
            raise self.doc.error(N_("material {name}: alphaMode {mode} is not OPAQUE, MASK or BLEND"),
                                 name=repr(name), mode=repr(alpha_mode))
        has_alpha_channel = base_texture is not None and base_texture.image.shape[2] in (2, 4)
        material = MaterialDesc(
            **textures,
            name=name,
            base_color=base,
            specular=tuple(float(c) for c in specular_from_metallic(base[:3], metallic)),
            shininess=roughness_to_shininess(roughness),
            alpha_texture=base_texture if has_alpha_channel else None,
            alpha_mode=alpha_mode,
            alpha_cutoff=float(m.alphaCutoff) if m.alphaCutoff is not None else 0.5,
            double_sided=bool(m.doubleSided),
            normal_scale=float(normal.scale) if normal is not None and normal.scale is not None else 1.0,
            occlusion_strength=float(occlusion.strength) if occlusion is not None and occlusion.strength is not None
            else 1.0,
            emissive=tuple(float(c) for c in (m.emissiveFactor or (0.0, 0.0, 0.0))),
            metallic=metallic,
            roughness=roughness,
            lighting="pbr",
            emissive_strength=self._emissive_strength(m, name),
            unlit="KHR_materials_unlit" in (m.extensions or {}),
        )
        # the layers of the material extensions, and specular-glossiness converted (mesh/gltf_material_extensions.py)
        return apply_material_extensions(material, m.extensions, where=f"material {name!r}", error=self.doc.error,
                                         texture=lambda info, slot: self._texture(info, name, slot, srgb=True),
                                         notes=self.notes)

    def _emissive_strength(self, m, name: str) -> float:
        extension = (m.extensions or {}).get("KHR_materials_emissive_strength")
        if extension is None:
            return 1.0
        try:
            strength = float(extension.get("emissiveStrength", 1.0))
        except (TypeError, ValueError):
            strength = -1.0
        if not (np.isfinite(strength) and strength >= 0.0):
            raise self.doc.error(N_("material {name}: KHR_materials_emissive_strength must be a number >= 0"),
                                 name=repr(name))
        return strength

    def _texture(self, info, material: str, slot: str, *, srgb: bool = False) -> TextureRef | None:
        if info is None or info.index is None:
            return None
        where = f"material {material!r} {slot}"
        texture = self.doc.item("textures", info.index, where)
        # EXT_texture_webp and KHR_texture_basisu name a WebP or KTX2 image beside (or instead of) the PNG/JPEG
        extensions = texture.extensions or {}
        named = [(extensions.get(name) or {}).get("source") for name in ("EXT_texture_webp", "KHR_texture_basisu")]
        source = next((index for index in named if index is not None), texture.source)
        if source is None:
            raise self.doc.error(N_("{where}: texture {index} has no image source bumpkit can read"),
                                 where=where, index=info.index)
        sampler = self.doc.item("samplers", texture.sampler, f"texture {info.index}") \
            if texture.sampler is not None else None
        image = self._image(source, where)
        wrap_s = WRAP_NAMES.get(sampler.wrapS if sampler and sampler.wrapS is not None else 10497)
        wrap_t = WRAP_NAMES.get(sampler.wrapT if sampler and sampler.wrapT is not None else 10497)
        mag = FILTER_NAMES.get(sampler.magFilter) if sampler and sampler.magFilter is not None else "linear"
        minf = FILTER_NAMES.get(sampler.minFilter) if sampler and sampler.minFilter is not None \
            else "linear_mipmap_linear"
        if None in (wrap_s, wrap_t, mag, minf) or mag not in ("nearest", "linear"):
            raise self.doc.error(N_("texture {index}: sampler {sampler} has an invalid wrap or filter value"),
                                 index=info.index, sampler=texture.sampler)
        texcoord, transform = int(info.texCoord or 0), None
        extension = (info.extensions or {}).get("KHR_texture_transform")
        if extension is not None:
            texcoord, transform = texture_transform(self.doc, extension, texcoord, where)
        if texcoord not in (0, 1):
            self.notes.append(Text(N_("{where}: TEXCOORD_{texcoord} is not read; TEXCOORD_0 is used"),
                                   where=where, texcoord=texcoord))
            texcoord = 0
        return TextureRef(image=image, source=self._image_label(source), wrap_s=wrap_s, wrap_t=wrap_t,
                          mag_filter=mag, min_filter=minf, texcoord=texcoord, srgb=srgb, uv_transform=transform)

    def _image_label(self, index: int) -> str:
        image = self.gltf.images[index]
        if image.uri and not image.uri.startswith("data:"):
            return image.uri
        return f"gltf image {index}" + (f" ({image.name})" if image.name else "")

    def _image(self, index: int, where: str) -> np.ndarray:
        if index in self._images:
            return self._images[index]
        image = self.doc.item("images", index, where)
        what = f"{where}: image {index}"
        if image.bufferView is not None:
            data, start, length = self.doc.view_data(image.bufferView, what)
            pixels = image_from_bytes(data[start:start + length], owner=self.doc.path, what=what,
                                      mime_type=image.mimeType)
        elif image.uri and image.uri.startswith("data:"):
            pixels = image_from_bytes(self.doc.decode_data_uri(image.uri, what), owner=self.doc.path, what=what,
                                      mime_type=image.mimeType)
        elif image.uri:
            file = self.doc.resolve_uri(image.uri, f"{what} uri")
            if not file.is_file():
                raise self.doc.error(N_("{what}: texture file {uri} not found"), what=what, uri=repr(image.uri))
            pixels = image_from_file(file)
        else:
            raise self.doc.error(N_("{what} has neither a uri nor a bufferView"), what=what)
        self._images[index] = pixels
        return pixels


def _default_material() -> MaterialDesc:
    """glTF's default material (base colour 1, metallic 1, roughness 1) in bumpkit terms."""
    return MaterialDesc(name=DEFAULT_MATERIAL_NAME, base_color=(1.0, 1.0, 1.0, 1.0),
                        specular=tuple(float(c) for c in specular_from_metallic((1.0, 1.0, 1.0), 1.0)),
                        shininess=roughness_to_shininess(1.0), metallic=1.0, roughness=1.0, lighting="pbr")


def _slot_of(material, pbr, slot: str):
    """A material's texture info in ``slot``: pbrMetallicRoughness's where it has the slot, else the material's
    (``EXTENSION/slot``: its extension's)."""
    if "/" in slot:
        return extension_texture_info(material.extensions, slot)
    if pbr is not None and hasattr(pbr, slot):
        return getattr(pbr, slot)
    return getattr(material, slot, None)


def _primitive_name(mesh_name: str | None, mesh_index: int, k: int, total: int) -> str:
    base = mesh_name or f"mesh {mesh_index}"
    return base if total == 1 else f"{base}/{k}"






def _flat_shaded(positions, uvs, triangles):
    """One vertex per corner, each with its triangle's normal (zero-area triangles: +z)."""
    corners = triangles.reshape(-1)
    p = positions[corners].reshape(-1, 3, 3)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.where(length > 0, normal / np.where(length > 0, length, 1), [0.0, 0.0, 1.0])
    normals = np.repeat(normal, 3, axis=0).astype(np.float32)
    return positions[corners], normals, uvs[corners], np.arange(len(corners)).reshape(-1, 3)

