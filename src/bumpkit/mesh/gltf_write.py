"""Writing a glTF document back out, as ``.glb`` or ``.gltf``, atomically.

The JSON is written as given (every property kept). Buffers are laid out by the output
type:

* ``.glb``: every buffer goes into the one binary chunk, each starting on an 8-byte
  boundary (so every accessor stays aligned); buffer views are re-pointed at it.
* ``.gltf``: buffers stored in files stay in those files; the GLB binary chunk and new
  buffers become base64 ``data:`` URIs, so the output is a single file.

Relative URIs (external buffers and images) are rewritten relative to the output's
folder, so they still find their files.
"""

from __future__ import annotations

import base64
import copy
import json
import os
import struct
import urllib.parse
from collections.abc import Iterable
from pathlib import Path

from bumpkit.errors import OutputError
from bumpkit.io import atomic_output
from bumpkit.io._text import one_line, show_path
from bumpkit.i18n import N_, Text

_GLB_HEADER = struct.Struct("<4sII")
_CHUNK_HEADER = struct.Struct("<I4s")


def _pad(data: bytes, multiple: int, fill: bytes) -> bytes:
    return data + fill * (-len(data) % multiple)


def _is_relative_file(uri: str) -> bool:
    parsed = urllib.parse.urlparse(uri)
    return not parsed.scheme and not uri.startswith("/")


def _rebase(uri: str, source_dir: Path, target_dir: Path) -> str:
    if not _is_relative_file(uri) or source_dir.resolve() == target_dir.resolve():
        return uri
    file = source_dir / urllib.parse.unquote(uri)
    relative = os.path.relpath(file.resolve(), target_dir.resolve())
    return urllib.parse.quote(Path(relative).as_posix())


def write_gltf(path: str | os.PathLike[str], document: dict, buffers: list[bytes], *, source: str | os.PathLike[str],
               protect: Iterable[str | os.PathLike[str]] = ()) -> None:
    """Write ``document`` (glTF JSON) with ``buffers`` (the bytes of ``document["buffers"]``).

    The format follows the suffix of ``path`` (``.glb`` or ``.gltf``); ``source`` is the
    file the document came from (its folder anchors relative URIs). Never writes over a
    file in ``protect``; a failure leaves no partial output.
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".glb", ".gltf"):
        raise OutputError(Text(N_("{path}: output must be .gltf or .glb"), path=show_path(target)))
    doc = copy.deepcopy(document)
    source_dir = Path(source).parent
    target_dir = target.parent
    for image in doc.get("images", []):
        if "uri" in image and not image["uri"].startswith("data:"):
            image["uri"] = _rebase(image["uri"], source_dir, target_dir)
    if suffix == ".glb":
        payload = _as_glb(doc, buffers, source_dir, target_dir)
    else:
        payload = _as_gltf(doc, buffers, source_dir, target_dir)
    with atomic_output(target, protect=protect) as temp:
        temp.write_bytes(payload)


def _as_glb(doc: dict, buffers: list[bytes], source_dir: Path, target_dir: Path) -> bytes:
    blob = bytearray()
    starts = []
    for data, entry in zip(buffers, doc.get("buffers", [])):
        blob += b"\0" * (-len(blob) % 8)
        starts.append(len(blob))
        blob += data[: entry.get("byteLength", len(data))]
    for view in doc.get("bufferViews", []):
        view["byteOffset"] = starts[view.get("buffer", 0)] + view.get("byteOffset", 0)
        view["buffer"] = 0
        compressed = (view.get("extensions") or {}).get("EXT_meshopt_compression")
        if compressed is not None:  # its compressed bytes moved with their buffer too
            compressed["byteOffset"] = starts[compressed.get("buffer", 0)] + compressed.get("byteOffset", 0)
            compressed["buffer"] = 0
    if buffers:
        doc["buffers"] = [{"byteLength": len(blob)}]
    else:
        doc.pop("buffers", None)
    text = _pad(json.dumps(doc, separators=(",", ":"), ensure_ascii=False).encode("utf-8"), 4, b" ")
    chunks = _CHUNK_HEADER.pack(len(text), b"JSON") + text
    if buffers:
        binary = _pad(bytes(blob), 4, b"\0")
        chunks += _CHUNK_HEADER.pack(len(binary), b"BIN\0") + binary
    return _GLB_HEADER.pack(b"glTF", 2, _GLB_HEADER.size + len(chunks)) + chunks


def _as_gltf(doc: dict, buffers: list[bytes], source_dir: Path, target_dir: Path) -> bytes:
    for data, entry in zip(buffers, doc.get("buffers", [])):
        uri = entry.get("uri")
        if uri is None or uri.startswith("data:") and ";base64," not in uri:
            encoded = base64.b64encode(data[: entry.get("byteLength", len(data))]).decode("ascii")
            entry["uri"] = "data:application/octet-stream;base64," + encoded
        elif not uri.startswith("data:"):
            entry["uri"] = _rebase(uri, source_dir, target_dir)
    return json.dumps(doc, indent=2, ensure_ascii=False).encode("utf-8") + b"\n"
