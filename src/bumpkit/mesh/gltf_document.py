"""A glTF 2.0 file opened for reading: the JSON (via pygltflib), its buffers and accessors.

pygltflib parses the JSON and the GLB container; this module resolves buffers (the GLB
binary chunk, ``data:`` URIs and external files) and turns accessors into numpy arrays,
honouring bufferView and accessor offsets, ``byteStride``, normalised integers and sparse
accessors. Every problem is an :class:`~bumpkit.errors.InputError` naming the file and
the accessor, buffer view or buffer at fault.

Untrusted files: external buffers and images must lie under the glTF file's folder unless
``allow_external_files`` is given (:mod:`bumpkit.mesh.external_files`), and the memory a
file and each accessor will need is checked against the budget (:mod:`bumpkit.budget`)
before it is read or allocated: ``count x components x`` :data:`ACCESSOR_BYTES_PER_VALUE`
for an accessor, :data:`FILE_COPIES` times the size of the file.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import struct
import urllib.parse
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pygltflib

from bumpkit.budget import check_memory
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import cannot_read, describe, show_path
from bumpkit.io.image_files import input_error
from bumpkit.mesh.external_files import contained_path
from bumpkit.mesh.gltf_meshopt import compression, decode_view, fallback_buffers
from bumpkit.mesh.gltf_types import type_problem

COMPONENT_DTYPES = {
    5120: np.dtype("<i1"), 5121: np.dtype("<u1"), 5122: np.dtype("<i2"),
    5123: np.dtype("<u2"), 5125: np.dtype("<u4"), 5126: np.dtype("<f4"),
}
TYPE_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
GLB_MAGIC = b"glTF"
_NORMALISED_DIVISORS = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}
ACCESSOR_BYTES_PER_VALUE = 16
"""Memory one accessor value needs while a model is built: as 8-byte numbers (int64
indices, float64 transforms), twice."""
FILE_COPIES = 5
"""Memory a glTF file needs, in multiples of its size: the bytes, and the JSON parsed
twice (pygltflib's objects and a plain dict, each about twice the text)."""


@dataclass(frozen=True)
class AccessorLayout:
    """Where an accessor's elements lie: ``count`` elements of ``width`` components of
    ``dtype``, the first at byte ``offset`` of ``data`` (its buffer view's buffer, or the
    view's decoded bytes, :meth:`GltfDocument.view_data`), ``stride`` bytes apart
    (``data`` is None for an accessor without a bufferView: all zeros)."""

    data: bytes | None
    offset: int
    stride: int
    count: int
    width: int
    dtype: np.dtype

    @property
    def element_size(self) -> int:
        return self.width * self.dtype.itemsize


class GltfDocument:
    """A parsed ``.gltf`` or ``.glb`` file with its buffers loaded.

    Attributes
    ----------
    path
        The file, as given.
    gltf
        The pygltflib document.
    buffers
        The bytes of each buffer (the GLB binary chunk, a decoded data URI or an
        external file's contents); empty for the fallback buffers of
        ``EXT_meshopt_compression`` (:attr:`fallback_buffers`), which are not read.
    fallback_buffers
        The buffers that stand in for compressed buffer views' uncompressed data
        (:func:`~bumpkit.mesh.gltf_meshopt.fallback_buffers`).
    is_glb
        Whether the file is a binary glTF container.
    json
        The JSON exactly as stored (a plain dict), for writers that must keep every
        property of the file, known to pygltflib or not.
    decoded
        Accessors whose values a decoder made (a Draco-compressed primitive's,
        :mod:`bumpkit.mesh.gltf_draco`), by index, in their component type:
        :meth:`read_accessor` returns these instead of buffer bytes.
    """

    def __init__(self, path: str | os.PathLike[str], *, allow_external_files: bool = False):
        self.path = Path(path)
        self.allow_external_files = allow_external_files
        data = _read_bytes(self.path)
        self.is_glb = data[:4] == GLB_MAGIC
        self.gltf = self._parse(data)
        self.json = self._raw_json(data)
        problem = type_problem(self.json)
        if problem:
            raise self.error(Text(N_("not a valid glTF 2.0 file: {problem}"), problem=problem))
        self.fallback_buffers = fallback_buffers(self.json, self.is_glb)
        self.buffers = [b"" if i in self.fallback_buffers else self._load_buffer(i)
                        for i in range(len(self.gltf.buffers or []))]
        self.decoded: dict[int, np.ndarray] = {}
        self._decoded_views: dict[int, bytes] = {}

    # -- errors ------------------------------------------------------------------------
    def error(self, message: str, **fields) -> InputError:
        """An InputError ``"<file>: <message>"`` on one line: ``message`` a
        :class:`~bumpkit.i18n.Text`, or a msgid (``N_``) filled with ``fields`` into one, shown in
        the user's language."""
        return input_error(self.path, message if isinstance(message, Text) else Text(message, **fields))

    # -- parsing -----------------------------------------------------------------------
    def _parse(self, data: bytes) -> pygltflib.GLTF2:
        if self.is_glb:
            if len(data) < 20:
                raise self.error(Text(N_("truncated GLB file (no header and JSON chunk)")))
            _, version, length = struct.unpack_from("<4sII", data, 0)
            if version != 2:
                raise self.error(Text(N_("GLB container version {version}, bumpkit reads glTF 2.0 (version 2)"),
                                      version=version))
            if length > len(data):
                raise self.error(Text(N_("truncated GLB file: the header says {length} bytes, the file has {size}"),
                                      length=length, size=len(data)))
            chunk_length, chunk_type = struct.unpack_from("<I4s", data, 12)
            if chunk_type != b"JSON" or 20 + chunk_length > len(data):
                raise self.error(Text(N_("GLB file without a complete JSON chunk")))
        try:
            if self.is_glb:
                gltf = pygltflib.GLTF2.load_from_bytes(data)
            else:
                gltf = pygltflib.GLTF2.from_json(data.decode("utf-8-sig"))
        except UnicodeDecodeError:
            raise self.error(Text(N_("not a glTF file (neither GLB nor UTF-8 JSON)"))) from None
        except Exception as exc:  # pygltflib raises whatever json/dataclasses raise
            raise self.error(Text(N_("not a valid glTF 2.0 file: {problem}"), problem=describe(exc))) from None
        if gltf is None or gltf.asset is None or not str(gltf.asset.version or "").startswith("2"):
            version = getattr(getattr(gltf, "asset", None), "version", None)
            raise self.error(Text(N_("not a glTF 2.0 file (asset.version is {version})"), version=repr(version)))
        return gltf

    def _raw_json(self, data: bytes) -> dict:
        if self.is_glb:
            (length,) = struct.unpack_from("<I", data, 12)
            text = data[20:20 + length].decode("utf-8")
        else:
            text = data.decode("utf-8-sig")
        value = json.loads(text)
        if not isinstance(value, dict):
            raise self.error(Text(N_("not a valid glTF 2.0 file: the JSON is not an object")))
        return value

    def _load_buffer(self, index: int) -> bytes:
        buffer = self.gltf.buffers[index]
        uri = buffer.uri
        if uri is None:
            if not self.is_glb or index != 0:
                raise self.error(Text(N_("buffer {index} has no uri (only a GLB file's first buffer may be its binary "
                                         "chunk)"),
                                      index=index))
            data = self.gltf.binary_blob() or b""
            what = "the GLB binary chunk"
        elif uri.startswith("data:"):
            data = self.decode_data_uri(uri, f"buffer {index}")
            what = f"buffer {index}'s data URI"
        else:
            file = self.resolve_uri(uri, f"buffer {index} uri")
            if not file.is_file():
                raise self.error(Text(N_("buffer {index}: file {uri} not found"), index=index, uri=repr(uri)))
            data = _read_bytes(file, copies=1)
            what = f"buffer {index} ({uri})"
        length = buffer.byteLength or 0
        if len(data) < length:
            raise self.error(Text(N_("{what} has {size} bytes, but the file says byteLength {length}"),
                                  what=what, size=len(data), length=length))
        return data

    def fallback_data(self, index: int) -> bytes | None:
        """A fallback buffer's bytes, read now (None where it has no ``uri``): the data of
        compressed views that cannot be decoded here."""
        if self.gltf.buffers[index].uri is None:
            return None
        return self._load_buffer(index)

    def stored_buffers(self) -> list[bytes]:
        """Every buffer's bytes as the file stores them, for a writer that keeps them: a
        fallback buffer's read now where it has a file (empty where it has none)."""
        return [(self.fallback_data(i) or b"") if i in self.fallback_buffers else data
                for i, data in enumerate(self.buffers)]

    def decode_data_uri(self, uri: str, what: str) -> bytes:
        """The bytes of a ``data:[<type>][;base64],<data>`` URI."""
        head, sep, payload = uri.partition(",")
        if not sep:
            raise self.error(Text(N_("{what}: malformed data URI (no comma)"), what=what))
        try:
            if head.endswith(";base64"):
                return base64.b64decode(payload, validate=False)
            return urllib.parse.unquote_to_bytes(payload)
        except (binascii.Error, ValueError) as exc:
            raise self.error(Text(N_("{what}: bad base64 in data URI ({problem})"),
                                  what=what, problem=describe(exc))) from None

    def uri_path(self, uri: str) -> Path:
        """An external file's path: relative to the glTF file, percent-decoded (unchecked)."""
        return self.path.parent / urllib.parse.unquote(uri)

    def resolve_uri(self, uri: str, what: str = "uri") -> Path:
        """The path of an external file to be read: :meth:`uri_path`, refused when it lies
        outside the glTF file's folder and external files are not allowed (``what``, such
        as ``"buffer 0 uri"``, names it in the message)."""
        return contained_path(self.path.parent, urllib.parse.unquote(uri), owner=self.path, what=what,
                              allow=self.allow_external_files)

    # -- accessors -----------------------------------------------------------------------
    def item(self, collection: str, index, what: str):
        """``gltf.<collection>[index]``, or an error saying that ``what`` refers to a
        missing one."""
        items = getattr(self.gltf, collection) or []
        if not isinstance(index, int) or not 0 <= index < len(items):
            raise self.error(Text(N_("{what} refers to {kind} {index}, but the file has {count}"),
                                  what=what, kind=collection[:-1], index=repr(index), count=len(items)))
        return items[index]

    def view_data(self, index, what: str) -> tuple[bytes, int, int]:
        """Where buffer view ``index``'s bytes lie: (bytes, offset, length), the bytes its
        buffer's, or, for a view compressed by ``EXT_meshopt_compression``, its decoded
        contents (offset 0), decoded once. ``what`` names the referrer in errors."""
        view = self.item("bufferViews", index, what)
        extension = compression(view)
        if extension is not None:
            if index not in self._decoded_views:
                self._decoded_views[index] = decode_view(self, index, view, extension)
            data = self._decoded_views[index]
            return data, 0, len(data)
        self.item("buffers", view.buffer, f"bufferView {index}")
        if view.buffer in self.fallback_buffers:
            raise self.error(Text(N_("bufferView {index} lies in buffer {buffer}, a fallback buffer of "
                                     "EXT_meshopt_compression, which holds no data"), index=index, buffer=view.buffer))
        data = self.buffers[view.buffer]
        offset, length = view.byteOffset or 0, view.byteLength or 0
        if offset + length > len(data):
            raise self.error(Text(N_("bufferView {index} (bytes {offset}..{end}) runs past the end of buffer {buffer} ({size} "
                                     "bytes)"),
                                  index=index, offset=offset, end=offset + length, buffer=view.buffer, size=len(data)))
        return data, offset, length

    def accessor_layout(self, index: int) -> AccessorLayout:
        """Check an accessor against its buffer view and buffer; where its bytes lie."""
        acc = self.item("accessors", index, f"accessor {index}")
        name = f"accessor {index}"
        dtype = COMPONENT_DTYPES.get(acc.componentType)
        if dtype is None:
            raise self.error(Text(N_("{name}: unknown componentType {component}"),
                                  name=name, component=acc.componentType))
        width = TYPE_WIDTHS.get(acc.type)
        if width is None:
            raise self.error(Text(N_("{name}: unknown type {type}"), name=name, type=repr(acc.type)))
        count = acc.count
        if not isinstance(count, int) or count < 0:
            raise self.error(Text(N_("{name}: count {count} is not a non-negative integer"),
                                  name=name, count=repr(count)))
        check_memory(self.path, count * width * ACCESSOR_BYTES_PER_VALUE,
                     Text(N_("{name} ({count} x {type}{sparse})"), name=name, count=count, type=acc.type,
                          sparse="" if acc.bufferView is not None else Text(N_(", no bufferView"))))
        element = width * dtype.itemsize
        if acc.bufferView is None:
            return AccessorLayout(None, 0, element, count, width, dtype)
        view = self.item("bufferViews", acc.bufferView, name)
        data, view_offset, view_length = self.view_data(acc.bufferView, name)
        stride = view.byteStride or element
        if stride < element:
            raise self.error(Text(N_("bufferView {view}: byteStride {stride} is smaller than {name}'s {element}-byte "
                                     "elements"),
                                  view=acc.bufferView, stride=stride, name=name, element=element))
        offset = acc.byteOffset or 0
        needed = offset + (stride * (count - 1) + element if count else 0)
        if needed > view_length:
            raise self.error(Text(N_("{name} needs {needed} bytes of bufferView {view}, which has {view_length}: the buffer "
                                     "is shorter than its accessors"),
                                  name=name, needed=needed, view=acc.bufferView, view_length=view_length))
        return AccessorLayout(data, view_offset + offset, stride, count, width, dtype)

    def accessor_bytes(self, index: int) -> np.ndarray:
        """The accessor's elements as stored: uint8 ``(count, element_size)``, stride removed
        (sparse substitutions are not applied; see :meth:`read_accessor`)."""
        layout = self.accessor_layout(index)
        if layout.data is None:
            return np.zeros((layout.count, layout.element_size), dtype=np.uint8)
        raw = np.frombuffer(layout.data, dtype=np.uint8)
        if layout.count == 0:
            return np.zeros((0, layout.element_size), dtype=np.uint8)
        window = raw[layout.offset: layout.offset + layout.stride * (layout.count - 1) + layout.element_size]
        rows = np.lib.stride_tricks.as_strided(window, shape=(layout.count, layout.element_size),
                                               strides=(layout.stride, 1), writeable=False)
        return np.ascontiguousarray(rows)

    def read_accessor(self, index: int, *, as_float: bool = True) -> np.ndarray:
        """The accessor's values, ``(count, width)`` (sparse substitutions applied).

        With ``as_float``, floats come back as float32 and normalised integers as
        ``c / (2^bits - 1)`` (signed: ``max(c / (2^(bits-1) - 1), -1)``); other integers
        are converted to float32 unchanged. Without it, the stored dtype is kept.
        """
        if index in self.decoded:
            values, acc = self.decoded[index], self.gltf.accessors[index]
            return values if not as_float else self._as_float(index, acc, values)
        layout = self.accessor_layout(index)
        values = self.accessor_bytes(index).view(layout.dtype).reshape(layout.count, layout.width)
        acc = self.gltf.accessors[index]
        if acc.sparse is not None and (acc.sparse.count or 0) > 0:
            values = values.copy()
            positions, replacements = self._sparse(index, layout)
            values[positions] = replacements
        if not as_float:
            return values
        return self._as_float(index, acc, values)

    def _as_float(self, index: int, acc, values: np.ndarray) -> np.ndarray:
        if acc.normalized and values.dtype.kind in "iu":
            divisor = _NORMALISED_DIVISORS.get(acc.componentType)
            if divisor is None:
                raise self.error(Text(N_("accessor {index}: 32-bit integers cannot be normalized"), index=index))
            return np.maximum(values.astype(np.float32) / np.float32(divisor), np.float32(-1.0))
        return values.astype(np.float32, copy=False)

    def _sparse(self, index: int, layout: AccessorLayout) -> tuple[np.ndarray, np.ndarray]:
        sparse = self.gltf.accessors[index].sparse
        name = f"accessor {index} (sparse)"
        count = sparse.count
        if count > layout.count:
            raise self.error(Text(N_("{name}: {count} substitutions for {elements} elements"),
                                  name=name, count=count, elements=layout.count))
        if sparse.indices is None or sparse.values is None:
            raise self.error(Text(N_("{name}: needs both indices and values"), name=name))
        idx_dtype = COMPONENT_DTYPES.get(sparse.indices.componentType)
        if idx_dtype is None or idx_dtype.kind != "u":
            raise self.error(Text(N_("{name}: indices componentType {component} is not unsigned"),
                                  name=name, component=sparse.indices.componentType))
        positions = self._sparse_block(sparse.indices.bufferView, sparse.indices.byteOffset, count, 1, idx_dtype, name)
        positions = positions.reshape(-1).astype(np.int64)
        if positions.size and positions.max() >= layout.count:
            raise self.error(Text(N_("{name}: index {index} is out of range ({elements} elements)"),
                                  name=name, index=int(positions.max()), elements=layout.count))
        values = self._sparse_block(sparse.values.bufferView, sparse.values.byteOffset, count, layout.width,
                                    layout.dtype, name)
        return positions, values

    def _sparse_block(self, view_index, offset, count, width, dtype, name) -> np.ndarray:
        data, view_offset, view_length = self.view_data(view_index, name)
        start = view_offset + (offset or 0)
        size = count * width * dtype.itemsize
        if start + size > view_offset + view_length:
            raise self.error(Text(N_("{name} needs {size} bytes at bufferView {view_index}, which is shorter"),
                                  name=name, size=size, view_index=view_index))
        return np.frombuffer(data, dtype=dtype, count=count * width, offset=start).reshape(count, width)


def _read_bytes(path: Path, copies: int = FILE_COPIES) -> bytes:
    """A file's bytes, once its size times ``copies`` is found within the memory budget."""
    try:
        check_memory(path, path.stat().st_size * copies, Text(N_("reading this file")))
        return path.read_bytes()
    except FileNotFoundError:
        raise InputError(Text(N_("{path}: file not found"), path=show_path(path))) from None
    except IsADirectoryError:
        raise InputError(Text(N_("{path}: is a folder, not a file"), path=show_path(path))) from None
    except OSError as exc:
        raise cannot_read(path, exc) from None
