"""Binary data of the site (vertex buffers, texels) as content-addressed files, and its
JSON documents compressed.

Each array is stored once under ``data/<sha1>.bin`` however many presets use it (the
bricks' maps serve twenty). The bytes are gzip-compressed, after a byte shuffle for 2-
and 4-byte values: byte k of every value first, then byte k + 1, ... (the exponents of
a float map sit together and compress), and then, where it makes the file smaller, a
byte delta of stride s: ``d[i] = b[i] - b[i - s] (mod 256)`` (a smooth map's neighbours
differ little: a pixel's channel and the one a pixel before, s = 4 for RGBA8; the page
undoes both, ``pages/data.js``). The name
ends in ``.bin``, not ``.gz``, so that no static host adds ``Content-Encoding: gzip``
and has the browser unpack it behind the page's back (the page also takes bytes that
arrive unpacked: it looks for gzip's magic number).
"""

from __future__ import annotations

import gzip
import hashlib
import json
import zlib
from pathlib import Path

import numpy as np

DELTA_STRIDES = (1, 2, 4, 8)
"""The byte strides tried for the delta (after the shuffle): one RGBA8 texel is 4 bytes,
an interleaved vertex of float attributes 8 planes' bytes apart in practice."""


def shuffle(data: bytes, width: int) -> bytes:
    """The bytes of ``width``-byte values regrouped by byte position (``width`` 1: as is)."""
    if width == 1:
        return data
    return np.frombuffer(data, np.uint8).reshape(-1, width).T.tobytes()


def delta(data: bytes, stride: int) -> bytes:
    """``d[i] = b[i] - b[i - stride] (mod 256)``, the first ``stride`` bytes as they are."""
    b = np.frombuffer(data, np.uint8)
    out = b.copy()
    out[stride:] -= b[:-stride]
    return out.tobytes()


def undelta(data: bytes, stride: int) -> bytes:
    """The inverse of :func:`delta`: a running sum (mod 256) of every ``stride``-th byte."""
    b = np.frombuffer(data, np.uint8)
    n = -(-len(b) // stride) * stride
    padded = np.zeros(n, np.uint8)
    padded[:len(b)] = b
    return np.cumsum(padded.reshape(-1, stride), axis=0, dtype=np.uint8).reshape(-1)[:len(b)].tobytes()


def _smallest_filter(shuffled: bytes) -> int:
    """The delta stride (0: none) whose bytes a quick deflate packs smallest: level 1 ranks
    the strides as level 9 does, at a fraction of its time."""
    sizes = {0: len(zlib.compress(shuffled, 1))}
    for stride in DELTA_STRIDES:
        if stride < len(shuffled):
            sizes[stride] = len(zlib.compress(delta(shuffled, stride), 1))
    return min(sizes, key=lambda stride: (sizes[stride], stride))


def unpack(packed: bytes, desc: dict) -> bytes:
    """The raw bytes of a file :meth:`Blobs.put` wrote, from its descriptor (as the page
    reads them: gunzip, undo the delta, undo the shuffle)."""
    data = gzip.decompress(packed)
    if desc.get("delta"):
        data = undelta(data, desc["delta"])
    width = desc["width"]
    if width == 1:
        return data
    return np.frombuffer(data, np.uint8).reshape(width, -1).T.tobytes()


def descriptors(node) -> list[dict]:
    """The descriptors :meth:`Blobs.put` returned (``{"file", "packed", ...}``) anywhere in a
    document made of them (a frame, a library part)."""
    if isinstance(node, dict):
        if "file" in node and "packed" in node:
            return [node]
        return [d for value in node.values() for d in descriptors(value)]
    if isinstance(node, list):
        return [d for value in node for d in descriptors(value)]
    return []


class Blobs:
    """Writes arrays into ``folder/data/``; :meth:`put` returns the descriptor the page reads."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        (self.folder / "data").mkdir(parents=True, exist_ok=True)
        self.written: dict[str, int] = {}  # name -> bytes on disk
        self.strides: dict[str, int] = {}  # name -> its delta's stride (0: none)

    def put(self, array: np.ndarray | bytes, *, width: int) -> dict:
        """``{"file": "data/<sha1>.bin", "width": width, "bytes": n, "packed": m}`` and
        ``"delta": s`` where a delta was taken: the raw bytes of ``array`` (``width`` bytes
        per value: 1 uint8, 2 half float, 4 float32 or uint32), ``m`` the file's size."""
        raw = array if isinstance(array, bytes) else np.ascontiguousarray(array).tobytes()
        if len(raw) % width:
            raise ValueError(f"{len(raw)} bytes are not whole {width}-byte values")
        name = f"data/{hashlib.sha1(raw).hexdigest()}.bin"
        if name not in self.written:
            shuffled = shuffle(raw, width)
            stride = _smallest_filter(shuffled)
            packed = gzip.compress(delta(shuffled, stride) if stride else shuffled, compresslevel=9, mtime=0)
            (self.folder / name).write_bytes(packed)
            self.written[name], self.strides[name] = len(packed), stride
        stride = self.strides[name]
        return {"file": name, "width": width, "bytes": len(raw), "packed": self.written[name],
                **({"delta": stride} if stride else {})}

    def withdraw(self, names) -> None:
        """Delete files :meth:`put` wrote (``data/<sha1>.bin`` names) that nothing will refer to."""
        for name in names:
            (self.folder / name).unlink()
            del self.written[name], self.strides[name]


JSON_SUFFIX = ".json.gz"
"""A JSON document of the site is gzip-compressed (a frame's programs are GLSL text: a
fifth of its size): ``frames/NAME.json.gz``. A host that unpacks it on the way is fine too
(the page looks for gzip's magic number)."""


def write_json(folder: Path, stem: str, data) -> str:
    """``folder/stem.json.gz`` with ``data`` as compact JSON (UTF-8, not ASCII-escaped);
    returns the path the page fetches, relative to the site."""
    from bumpkit.web.page_texts import written

    written(data)  # its texts, for the site's reasons in every language
    path = stem + JSON_SUFFIX
    text = json.dumps(data, ensure_ascii=False, separators=(",", ":"))
    (Path(folder) / path).write_bytes(gzip.compress(text.encode("utf-8"), compresslevel=9, mtime=0))
    return path


def read_json(folder: Path, path: str):
    """A document :func:`write_json` wrote, by the path it returned."""
    return json.loads(gzip.decompress((Path(folder) / path).read_bytes()).decode("utf-8"))
