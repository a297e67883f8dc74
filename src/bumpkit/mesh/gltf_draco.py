"""``KHR_draco_mesh_compression``: a primitive whose vertices and triangles are one Draco
bitstream in a buffer view, decoded with Google's Draco library (through DracoPy, the
``draco`` extra).

The extension names the buffer view and, for each attribute semantic, the Draco
attribute's unique id; the primitive's accessors keep their count, type and component
type but have no buffer view of their own: they describe the decoded data. So the decoded
arrays are handed to the document as the accessors' values
(:attr:`~bumpkit.mesh.gltf_document.GltfDocument.decoded`), and everything after that
(normalised integers, the count checks, triangles, MikkTSpace tangents) reads them as it
reads any accessor. A file that also carries uncompressed fallback data (the extension
only in ``extensionsUsed``, the accessors with buffer views) is read from the fallback.
"""

from __future__ import annotations

import numpy as np

from bumpkit.i18n import N_, Text

EXTENSION = "KHR_draco_mesh_compression"


def draco_extension(primitive) -> dict | None:
    """The primitive's ``KHR_draco_mesh_compression`` object, or None."""
    extensions = getattr(primitive, "extensions", None) or {}
    found = extensions.get(EXTENSION)
    return found if isinstance(found, dict) else None


def needs_decoding(doc, primitive) -> bool:
    """True when the primitive is Draco-compressed and its POSITION has no fallback data."""
    if draco_extension(primitive) is None:
        return False
    position = primitive.attributes.POSITION if primitive.attributes is not None else None
    accessors = doc.gltf.accessors or []
    return not (isinstance(position, int) and 0 <= position < len(accessors)
                and accessors[position].bufferView is not None)


def decode_primitive(doc, primitive, where: str) -> None:
    """Decode a compressed primitive's bitstream into ``doc.decoded``: each attribute's
    accessor and the indices' accessor get the decoded values, in the accessor's
    component type. Problems are one line naming the file and the primitive."""
    from bumpkit.errors import require_extra

    require_extra("DracoPy", "draco", Text(N_("{path}: its Draco-compressed meshes ({extension})"), path=doc.path,
                                            extension=EXTENSION))
    import DracoPy

    extension = draco_extension(primitive)
    view_index = extension.get("bufferView")
    view = doc.item("bufferViews", view_index, f"{where} {EXTENSION}")
    doc.item("buffers", view.buffer, f"bufferView {view_index}")
    data = doc.buffers[view.buffer]
    start = view.byteOffset or 0
    if data is None or start + view.byteLength > len(data):
        raise doc.error(Text(N_("{where}: {extension} bufferView {view_index} lies outside its buffer"),
                             where=where, extension=EXTENSION, view_index=view_index))
    try:
        mesh = DracoPy.decode(bytes(data[start:start + view.byteLength]))
    except Exception as exc:  # DracoPy raises plain Exceptions with Draco's own words
        raise doc.error(Text(N_("{where}: cannot decode its Draco bitstream (bufferView {view_index}): {exc}"),
                             where=where, view_index=view_index, exc=exc)) from None
    by_id = {attribute["unique_id"]: attribute for attribute in getattr(mesh, "attributes", None) or []}
    ids = extension.get("attributes") or {}
    for semantic, accessor in _semantics(primitive).items():
        if semantic not in ids:
            continue  # the accessor has data of its own (the extension compresses the others)
        if ids[semantic] not in by_id:
            raise doc.error(Text(N_("{where}: {semantic} is Draco attribute {attribute}, which the bitstream lacks"),
                                 where=where, semantic=semantic, attribute=repr(ids[semantic])))
        _hand_over(doc, accessor, np.asarray(by_id[ids[semantic]]["data"]), f"{where} {semantic}")
    if primitive.indices is not None:
        faces = np.asarray(mesh.faces)
        _hand_over(doc, primitive.indices, faces.reshape(-1, 1), f"{where} indices")


def _semantics(primitive) -> dict[str, int]:
    attributes = primitive.attributes
    names = attributes.__dict__ if hasattr(attributes, "__dict__") else {}
    return {name: index for name, index in names.items() if isinstance(index, int)}


def _hand_over(doc, accessor: int, values: np.ndarray, what: str) -> None:
    """The decoded ``values`` as accessor ``accessor``'s, checked against its count and
    width and cast to its component type (the decoder may widen integers)."""
    from bumpkit.mesh.gltf_document import COMPONENT_DTYPES, TYPE_WIDTHS

    acc = doc.item("accessors", accessor, what)
    values = values.reshape(len(values), -1)
    width = TYPE_WIDTHS.get(acc.type)
    if len(values) != acc.count or values.shape[1] != width:
        raise doc.error(Text(N_("{what}: the Draco bitstream decodes {count} x {components} values, accessor {accessor} "
                                "says {elements} x {width}"),
                             what=what, count=len(values), components=values.shape[1], accessor=accessor,
                             elements=acc.count, width=width))
    dtype = COMPONENT_DTYPES.get(acc.componentType)
    if dtype is None:
        raise doc.error(Text(N_("accessor {accessor}: unknown componentType {component}"),
                             accessor=accessor, component=acc.componentType))
    doc.decoded[accessor] = np.ascontiguousarray(values.astype(dtype, copy=False))
