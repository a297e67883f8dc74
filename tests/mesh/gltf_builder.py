"""Builds small glTF files for the tests: JSON plus one buffer, written as .glb or .gltf."""

from __future__ import annotations

import base64
import io
import json
import struct
from pathlib import Path

import numpy as np
from PIL import Image

DTYPE_CODES = {np.dtype("int8"): 5120, np.dtype("uint8"): 5121, np.dtype("int16"): 5122,
               np.dtype("uint16"): 5123, np.dtype("uint32"): 5125, np.dtype("float32"): 5126}
TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}


class GltfBuilder:
    def __init__(self):
        self.json: dict = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}], "nodes": [],
                           "meshes": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.blob = bytearray()

    def view(self, data: bytes, *, stride: int | None = None, target: int | None = None) -> int:
        self.blob += b"\0" * (-len(self.blob) % 4)
        view = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        if target:
            view["target"] = target
        self.blob += data
        self.json["bufferViews"].append(view)
        return len(self.json["bufferViews"]) - 1

    def accessor(self, array, *, view: int | None = None, offset: int = 0, count: int | None = None,
                 type_: str | None = None, normalized: bool = False, minmax: bool = False, **extra) -> int:
        array = np.asarray(array)
        width = 1 if array.ndim == 1 else array.shape[1]
        if view is None:
            view = self.view(np.ascontiguousarray(array).tobytes())
        entry = {"bufferView": view, "byteOffset": offset, "componentType": DTYPE_CODES[array.dtype],
                 "count": int(count if count is not None else len(array)), "type": type_ or TYPES[width]}
        if normalized:
            entry["normalized"] = True
        if minmax:
            entry["min"] = np.atleast_1d(array.min(axis=0)).tolist()
            entry["max"] = np.atleast_1d(array.max(axis=0)).tolist()
        entry.update(extra)
        self.json["accessors"].append(entry)
        return len(self.json["accessors"]) - 1

    def mesh(self, attributes: dict, *, indices=None, mode=None, material=None, name=None) -> int:
        primitive = {"attributes": {k: (v if isinstance(v, int) else self.accessor(v, minmax=k == "POSITION"))
                                    for k, v in attributes.items()}}
        if indices is not None:
            primitive["indices"] = indices if isinstance(indices, int) else self.accessor(np.asarray(indices).reshape(-1))
        if mode is not None:
            primitive["mode"] = mode
        if material is not None:
            primitive["material"] = material
        self.json["meshes"].append({"primitives": [primitive], **({"name": name} if name else {})})
        return len(self.json["meshes"]) - 1

    def node(self, *, mesh=None, children=None, root=True, **transform) -> int:
        node = {k: v for k, v in transform.items()}
        if mesh is not None:
            node["mesh"] = mesh
        if children:
            node["children"] = children
        self.json["nodes"].append(node)
        index = len(self.json["nodes"]) - 1
        if root:
            self.json["scenes"][0]["nodes"].append(index)
        return index

    def png_image(self, pixels: np.ndarray, *, uri: str | None = None) -> int:
        stream = io.BytesIO()
        Image.fromarray(pixels).save(stream, format="PNG")
        images = self.json.setdefault("images", [])
        if uri == "data":
            images.append({"uri": "data:image/png;base64," + base64.b64encode(stream.getvalue()).decode()})
        elif uri is not None:
            images.append({"uri": uri})
            self.external_images = getattr(self, "external_images", {})
            self.external_images[uri] = stream.getvalue()
        else:
            images.append({"bufferView": self.view(stream.getvalue()), "mimeType": "image/png"})
        return len(images) - 1

    def texture(self, image: int, *, sampler: dict | None = None) -> int:
        entry = {"source": image}
        if sampler is not None:
            self.json.setdefault("samplers", []).append(sampler)
            entry["sampler"] = len(self.json["samplers"]) - 1
        self.json.setdefault("textures", []).append(entry)
        return len(self.json["textures"]) - 1

    def material(self, **properties) -> int:
        self.json.setdefault("materials", []).append(properties)
        return len(self.json["materials"]) - 1

    def _document(self, buffer_uri) -> dict:
        doc = json.loads(json.dumps(self.json))
        doc["buffers"] = [{"byteLength": len(self.blob), **({"uri": buffer_uri} if buffer_uri else {})}]
        return doc

    def _write_images(self, folder: Path) -> None:
        for uri, data in getattr(self, "external_images", {}).items():
            (folder / uri).write_bytes(data)

    def write_glb(self, path: Path) -> Path:
        text = json.dumps(self._document(None)).encode()
        text += b" " * (-len(text) % 4)
        blob = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
        body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(blob), b"BIN\0") + blob
        path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
        self._write_images(path.parent)
        return path

    def write_gltf(self, path: Path, *, embed: bool = False) -> Path:
        if embed:
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()
        else:
            uri = path.stem + ".bin"
            (path.parent / uri).write_bytes(bytes(self.blob))
        path.write_text(json.dumps(self._document(uri)))
        self._write_images(path.parent)
        return path


QUAD_POSITIONS = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
QUAD_NORMALS = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
QUAD_UVS = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)  # glTF: (0, 0) is the image's top left
QUAD_INDICES = np.array([0, 1, 2, 0, 2, 3], np.uint16)


def quad_builder(**mesh_options) -> GltfBuilder:
    """One upright textured quad facing +z, in a node at the scene root."""
    b = GltfBuilder()
    m = b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
               indices=QUAD_INDICES, **mesh_options)
    b.node(mesh=m)
    return b
