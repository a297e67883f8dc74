"""Adding MikkTSpace TANGENT attributes to a glTF file, leaving everything else as it was.

For each triangle primitive with POSITION, NORMAL and the texture coordinates its normal
map uses (TEXCOORD_0 when it has none), tangents are generated in the mesh's own space
(:mod:`bumpkit.mesh.tangents`). If every vertex gets a single tangent, only a TANGENT
accessor is added: the other attributes and the indices are untouched, byte for byte.
Where corners of one vertex need different tangents (mirrored UVs, seams in the tangent
frame), the vertex is split: the primitive gets new accessors in which each attribute's
stored elements (morph targets included) are copied exactly, the original vertices
first and in order, the added ones after; and new triangle indices (the primitive becomes
TRIANGLES). Primitives that already have TANGENT keep it unless asked to replace it.
All new data goes into one new buffer; existing buffers are not changed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.gltf_primitive import MODE_NAMES, TRIANGLE_MODES, primitive_triangles, primitive_where
from bumpkit.mesh.tangents import corner_tangents, split_vertices
from bumpkit.mesh.validate import validate_geometry
from bumpkit.i18n import N_, Text

ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
_FLOAT = 5126


@dataclass(frozen=True)
class PrimitiveResult:
    """What happened to one primitive: ``action`` is "generated", "kept" or "skipped"."""

    mesh: str
    primitive: int
    action: str
    reason: str = ""
    vertices: int = 0
    added_vertices: int = 0

    def describe(self) -> str:
        where = f"mesh {self.mesh!r} primitive {self.primitive}"
        if self.action == "generated" and self.added_vertices:
            return Text(N_("{where}: tangents generated for {vertices} vertices, {added} vertices added by splitting"),
                        where=where, vertices=self.vertices, added=self.added_vertices)
        if self.action == "generated":
            return Text(N_("{where}: tangents generated for {vertices} vertices, no split"), where=where,
                        vertices=self.vertices)
        if self.action == "kept":
            return Text(N_("{where}: kept ({reason})"), where=where, reason=self.reason)
        return Text(N_("{where}: skipped ({reason})"), where=where, reason=self.reason)


class _NewData:
    """The buffer that receives new buffer views, 8-byte aligned."""

    def __init__(self, document: dict, buffer_index: int):
        self.document = document
        self.buffer_index = buffer_index
        self.data = bytearray()

    def add_accessor(self, array: np.ndarray, *, component_type: int, type_: str, target: int,
                     template: dict | None = None) -> int:
        self.data += b"\0" * (-len(self.data) % 8)
        raw = np.ascontiguousarray(array).tobytes()
        views = self.document.setdefault("bufferViews", [])
        views.append({"buffer": self.buffer_index, "byteOffset": len(self.data), "byteLength": len(raw),
                      "target": target})
        self.data += raw
        accessor = {key: value for key, value in (template or {}).items()
                    if key not in ("bufferView", "byteOffset", "sparse", "count")}
        accessor.update({"bufferView": len(views) - 1, "componentType": component_type, "count": int(len(array)),
                         "type": type_})
        accessors = self.document.setdefault("accessors", [])
        accessors.append(accessor)
        return len(accessors) - 1


def add_tangents(doc: GltfDocument, *, replace: bool = False) -> tuple[dict, list[bytes], list[PrimitiveResult]]:
    """The document with TANGENTs, its buffers (one appended), and a result per primitive.

    ``doc.json`` itself is not modified.
    """
    document = _copy_json(doc.json)
    buffers = doc.stored_buffers()
    new = _NewData(document, len(buffers))
    results: list[PrimitiveResult] = []
    materials = document.get("materials", [])
    for m, mesh in enumerate(document.get("meshes", [])):
        name = mesh.get("name") or f"mesh {m}"
        for k, primitive in enumerate(mesh.get("primitives", [])):
            results.append(_primitive(doc, new, materials, name, primitive_where(name, m, k), k, primitive, replace))
    if new.data:
        document.setdefault("buffers", []).append({"byteLength": len(new.data)})
        buffers.append(bytes(new.data))
    return document, buffers, results


def _copy_json(value):
    if isinstance(value, dict):
        return {k: _copy_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy_json(v) for v in value]
    return value


def _texcoord_set(materials: list, primitive: dict) -> int:
    material = primitive.get("material")
    if material is None or not 0 <= material < len(materials):
        return 0
    return int(materials[material].get("normalTexture", {}).get("texCoord", 0))


def _primitive(doc: GltfDocument, new: _NewData, materials: list, name: str, where: str, k: int, primitive: dict,
               replace: bool) -> PrimitiveResult:
    attributes = primitive.get("attributes", {})
    mode = primitive.get("mode")
    mode = 4 if mode is None else mode
    texcoord = f"TEXCOORD_{_texcoord_set(materials, primitive)}"

    def skipped(reason: str) -> PrimitiveResult:
        return PrimitiveResult(name, k, "skipped", reason)

    if "TANGENT" in attributes and not replace:
        return PrimitiveResult(name, k, "kept", Text(N_("it has TANGENT already")))
    if not isinstance(mode, int) or mode not in TRIANGLE_MODES:
        mode_name = MODE_NAMES.get(mode) if isinstance(mode, int) else None
        return skipped(Text(N_("drawn as {mode}, not triangles"), mode=mode_name or f"mode {mode!r}"))
    for needed in ("POSITION", "NORMAL", texcoord):
        if needed not in attributes:
            return skipped(Text(N_("no {attribute}"), attribute=needed))
    positions = doc.read_accessor(attributes["POSITION"])
    normals = doc.read_accessor(attributes["NORMAL"])
    uvs = doc.read_accessor(attributes[texcoord])
    for what, values, width in (("POSITION", positions, 3), ("NORMAL", normals, 3), (texcoord, uvs, 2)):
        if values.shape[1] != width:
            raise doc.error(Text(N_("{where}: {what} has {shape} components, expected {width}"), where=where, what=what, shape=values.shape[1], width=width))
    count = len(positions)
    if len(normals) != count or len(uvs) != count:
        raise doc.error(Text(N_("{where}: attribute counts differ ({count} positions, {count2} normals, "
                                  "{count3} {texcoord})"), where=where, count=count, count2=len(normals), count3=len(uvs), texcoord=texcoord))
    triangles = primitive_triangles(doc, primitive.get("indices"), mode, count, where)
    validate_geometry(positions, triangles, source=doc.path, where=where,
                      attributes={"NORMAL": normals, texcoord: uvs})
    corners = corner_tangents(positions, normals, uvs, triangles)
    split = split_vertices(triangles, corners, count, normals)
    if "TANGENT" in attributes:
        doc.item("accessors", attributes["TANGENT"], f"{where} TANGENT")
    tangent_template = doc.json["accessors"][attributes["TANGENT"]] if "TANGENT" in attributes else None
    if split.added == 0:
        attributes["TANGENT"] = new.add_accessor(split.tangents, component_type=_FLOAT, type_="VEC4",
                                                 target=ARRAY_BUFFER, template=_plain(tangent_template))
        return PrimitiveResult(name, k, "generated", vertices=count)

    source = split.source
    for key, accessor in list(attributes.items()):
        if key == "TANGENT":
            continue
        attributes[key] = _duplicate(doc, new, accessor, source)
    for target in primitive.get("targets", []):
        for key, accessor in list(target.items()):
            target[key] = _duplicate(doc, new, accessor, source)
    attributes["TANGENT"] = new.add_accessor(split.tangents, component_type=_FLOAT, type_="VEC4",
                                             target=ARRAY_BUFFER, template=_plain(tangent_template))
    wide = len(source) > 65535
    indices = split.indices.astype(np.uint32 if wide else np.uint16)
    primitive["indices"] = new.add_accessor(indices.reshape(-1), component_type=5125 if wide else 5123,
                                            type_="SCALAR", target=ELEMENT_ARRAY_BUFFER)
    primitive["mode"] = 4
    return PrimitiveResult(name, k, "generated", vertices=len(source), added_vertices=split.added)


def _plain(template: dict | None) -> dict | None:
    """A supplied TANGENT accessor's own properties (name, extras), without its values."""
    if template is None:
        return None
    return {key: value for key, value in template.items() if key in ("name", "extras", "extensions")}


def _duplicate(doc: GltfDocument, new: _NewData, accessor: int, source: np.ndarray) -> int:
    """A copy of an accessor with its stored elements taken in the order ``source``."""
    values = doc.read_accessor(accessor, as_float=False)  # checks the accessor first
    original = doc.json["accessors"][accessor]
    type_ = original["type"]
    return new.add_accessor(values[source], component_type=original["componentType"], type_=type_,
                            target=ARRAY_BUFFER, template=original)
