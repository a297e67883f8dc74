"""``EXT_meshopt_compression``: buffer views stored compressed by meshoptimizer's codecs,
decoded with meshoptimizer itself (through almeshopt, the ``meshopt`` extra; INDICES in
numpy, below), then passed through the extension's filters, which are written here in
numpy.

The extension works on buffer views, not on primitives: a view that carries it names a
byte range of another buffer holding ``count`` elements of ``byteStride`` bytes,
compressed in one of three modes, and the decoded bytes are the view's contents, read by
its accessors (vertex attributes, indices, animation keys, sparse data) as any other view.

* ``ATTRIBUTES``: meshoptimizer's vertex codec (byte-wise deltas, stride a multiple of 4,
  at most 256), then the view's ``filter`` (:func:`octahedral`, :func:`quaternion`,
  :func:`exponential`; ``NONE`` keeps the bytes).
* ``TRIANGLES``: the index codec (triangle lists; 2- or 4-byte indices). almeshopt
  decodes to 32-bit indices; a 2-byte view keeps their low 16 bits, which is what
  meshoptimizer writes when asked for 2-byte indices (its state is 32-bit either way).
* ``INDICES``: the index-sequence codec (any index list: points, lines, strips, fans;
  2- or 4-byte indices, no filter), decoded in numpy
  (:func:`bumpkit.mesh.meshopt_index_sequence.decode_index_sequence`): almeshopt has no
  Python wrapper for it, and the C function is exported by its Linux build only, not by
  its Windows one (the export tables are in that module's docstring), so one decoder
  serves both platforms.

Fallback buffers: the view's own ``buffer`` holds the uncompressed data for readers
without the extension, or nothing (a buffer with no ``uri``, or one marked
``"fallback": true``). Such buffers are not read when the views are decoded; only where
the ``meshopt`` extra is missing and the fallback buffer has a ``uri`` is the view read
from it instead, as a Draco file's fallback data is (:mod:`bumpkit.mesh.gltf_draco`).

Every problem is one line naming the file and the buffer view.
"""

from __future__ import annotations

import numpy as np

from bumpkit.i18n import N_, Text
from bumpkit.mesh.meshopt_index_sequence import decode_index_sequence

EXTENSION = "EXT_meshopt_compression"
MODES = ("ATTRIBUTES", "TRIANGLES", "INDICES")
FILTERS = ("NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL")
FILTER_STRIDES = {"OCTAHEDRAL": (4, 8), "QUATERNION": (8,)}
"""The strides a filter allows (EXPONENTIAL: any multiple of 4, as ATTRIBUTES itself)."""


def compression(view) -> dict | None:
    """A buffer view's ``EXT_meshopt_compression`` object, or None."""
    found = (getattr(view, "extensions", None) or {}).get(EXTENSION)
    return found if isinstance(found, dict) else None


def fallback_buffers(document: dict, is_glb: bool) -> set[int]:
    """The buffers that hold no data bumpkit reads: those marked ``"fallback": true`` and
    those without a ``uri`` (other than a GLB file's binary chunk, buffer 0) that only
    compressed views refer to."""
    buffers = document.get("buffers") or []
    views = document.get("bufferViews") or []
    plain = {view.get("buffer") for view in views if EXTENSION not in (view.get("extensions") or {})}
    found = set()
    for index, buffer in enumerate(buffers):
        marked = ((buffer.get("extensions") or {}).get(EXTENSION) or {}).get("fallback") is True
        placeholder = buffer.get("uri") is None and not (is_glb and index == 0) and index not in plain
        if marked or placeholder:
            found.add(index)
    return found


def decode_view(doc, index: int, view, extension: dict) -> bytes:
    """Buffer view ``index``'s contents, decoded from the compressed range its extension
    names (``byteLength`` bytes); its fallback data where the ``meshopt`` extra is missing
    and the fallback buffer has a file (module docstring)."""
    from bumpkit.budget import check_memory
    from bumpkit.errors import MissingExtraError, require_extra

    where = f"bufferView {index} ({EXTENSION})"
    mode, name, count, stride = _checked(doc, where, view, extension)
    check_memory(doc.path, count * stride, Text(N_("{where}: {count} x {stride} bytes decoded"), where=where, count=count, stride=stride))
    try:
        require_extra("almeshopt", "meshopt", Text(N_("{path}: its meshopt-compressed buffer views ({extension})"),
                                                    path=doc.path, extension=EXTENSION))
    except MissingExtraError:
        doc.item("buffers", view.buffer, where)
        fallback = doc.fallback_data(view.buffer) if view.buffer in doc.fallback_buffers else doc.buffers[view.buffer]
        start = view.byteOffset or 0
        if fallback is None or start + (view.byteLength or 0) > len(fallback):
            raise
        return fallback[start:start + (view.byteLength or 0)]
    import almeshopt

    source = _source(doc, where, extension)
    if count == 0:
        return b""
    try:
        if mode == "ATTRIBUTES":
            rows = almeshopt.decode_vertex_buffer(source, count, stride, np.uint8)
            return _filtered(rows, name).tobytes()
        if mode == "INDICES":
            return decode_index_sequence(source, count, stride)
        indices = almeshopt.decode_index_buffer(source, count)
        return (indices.astype(np.uint16) if stride == 2 else indices).tobytes()  # astype: the low 16 bits
    except (RuntimeError, ValueError, IndexError):  # almeshopt: "Failed to decode ..." for a malformed stream
        raise doc.error(Text(N_("{where}: cannot decode its {mode} data ({size} bytes): the stream is corrupt or not "
                                "meshoptimizer's"), where=where, mode=mode, size=len(source))) from None


def _checked(doc, where: str, view, extension: dict) -> tuple[str, str, int, int]:
    """(mode, filter, count, byteStride) after the extension's validity rules."""
    mode, name = extension.get("mode"), extension.get("filter", "NONE")
    count, stride = extension.get("count"), extension.get("byteStride")
    if mode not in MODES:
        raise doc.error(Text(N_("{where}: mode {mode} is not one of {modes}"),
                             where=where, mode=repr(mode), modes=', '.join(MODES)))
    if name not in FILTERS:
        raise doc.error(Text(N_("{where}: filter {name} is not one of {filters}"),
                             where=where, name=repr(name), filters=', '.join(FILTERS)))
    if not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in (count, stride)) or stride == 0:
        raise doc.error(Text(N_("{where}: count {count} and byteStride {stride} must be integers (byteStride > 0)"),
                             where=where, count=repr(count), stride=repr(stride)))
    if view.byteStride is not None and view.byteStride != stride:
        raise doc.error(Text(N_("{where}: byteStride {stride} differs from the bufferView's {view_stride}"),
                             where=where, stride=stride, view_stride=view.byteStride))
    if (view.byteLength or 0) != count * stride:
        raise doc.error(Text(N_("{where}: the bufferView's byteLength {length} is not count x byteStride ({count} x "
                                "{stride})"), where=where, length=view.byteLength, count=count, stride=stride))
    if mode == "INDICES" and (stride not in (2, 4) or name != "NONE"):
        raise doc.error(Text(N_("{where}: INDICES needs byteStride 2 or 4 and no filter (byteStride {stride}, filter "
                                "{name})"), where=where, stride=stride, name=name))
    if mode == "ATTRIBUTES" and (stride % 4 or stride > 256):
        raise doc.error(Text(N_("{where}: ATTRIBUTES needs a byteStride that is a multiple of 4, at most 256 (not "
                                "{stride})"), where=where, stride=stride))
    if mode == "TRIANGLES" and (stride not in (2, 4) or count % 3 or name != "NONE"):
        raise doc.error(Text(N_("{where}: TRIANGLES needs byteStride 2 or 4, a count divisible by 3 and no filter "
                                "(byteStride {stride}, count {count}, filter {name})"),
                             where=where, stride=stride, count=count, name=name))
    if stride not in FILTER_STRIDES.get(name, (stride,)):
        raise doc.error(Text(N_("{where}: filter {name} needs byteStride {strides}, not {stride}"),
                             where=where, name=name, strides=' or '.join(map(str, FILTER_STRIDES[name])),
                             stride=stride))
    return mode, name, count, stride


def _source(doc, where: str, extension: dict) -> bytes:
    buffer = extension.get("buffer")
    doc.item("buffers", buffer, where)
    if buffer in doc.fallback_buffers:
        raise doc.error(Text(N_("{where}: its compressed data lies in buffer {buffer}, a fallback buffer, which holds "
                                "none"), where=where, buffer=buffer))
    data = doc.buffers[buffer]
    start, length = extension.get("byteOffset", 0), extension.get("byteLength")
    if not (isinstance(start, int) and isinstance(length, int) and start >= 0 and length > 0):
        raise doc.error(Text(N_("{where}: byteOffset {start} and byteLength {length} must be integers (byteLength > 0)"),
                             where=where, start=repr(start), length=repr(length)))
    if start + length > len(data):
        raise doc.error(Text(N_("{where}: its compressed bytes {start}..{end} run past the end of buffer {buffer} "
                                "({size} bytes)"),
                             where=where, start=start, end=start + length, buffer=buffer, size=len(data)))
    return bytes(data[start:start + length])


def _filtered(rows: np.ndarray, name: str) -> np.ndarray:
    """The decoded ``(count, stride)`` bytes after filter ``name``, as bytes again."""
    if name == "OCTAHEDRAL":
        dtype = np.dtype("<i1") if rows.shape[1] == 4 else np.dtype("<i2")
        return octahedral(rows.view(dtype)).view(np.uint8)
    if name == "QUATERNION":
        return quaternion(rows.view("<i2")).view(np.uint8)
    if name == "EXPONENTIAL":
        return exponential(rows.view("<i4")).view(np.uint8)
    return rows


def octahedral(encoded: np.ndarray) -> np.ndarray:
    """Unit vectors from the OCTAHEDRAL filter's ``(count, 4)`` int8 or int16 values.

    ``encoded[:, 2]`` is 1.0 as a signed normalised K-bit integer (``2^(K-1) - 1``, K in
    4..16), which sets each vector's precision; with ``x = e0 / one``, ``y = e1 / one``:

    .. math::

        z = 1 - |x| - |y|,\\quad t = \\min(z, 0),\\quad
        x \\mathrel{-}= \\operatorname{copysign}(t, x),\\quad
        y \\mathrel{-}= \\operatorname{copysign}(t, y)

    (the fold of the lower hemisphere), then ``(x, y, z)`` normalised and stored as
    ``round(c · MAX)`` with MAX = 127 (int8) or 32767 (int16); column 3 is passed
    through (a tangent's sign). A ``one`` of 0 (invalid; the result is unspecified) is
    read as 1.
    """
    top = np.iinfo(encoded.dtype).max
    one = encoded[:, 2].astype(np.float32)
    one[one == 0] = 1.0
    x = encoded[:, 0] / one
    y = encoded[:, 1] / one
    z = 1.0 - np.abs(x) - np.abs(y)
    t = np.minimum(z, 0.0)
    x = x - np.copysign(t, x)
    y = y - np.copysign(t, y)
    length = np.sqrt(x * x + y * y + z * z)  # >= 1/sqrt(3) on the octahedron: never 0
    out = np.empty_like(encoded)
    for column, value in enumerate((x, y, z)):
        out[:, column] = np.clip(np.rint(value / length * top), -top, top)
    out[:, 3] = encoded[:, 3]
    return out


def quaternion(encoded: np.ndarray) -> np.ndarray:
    """Unit quaternions from the QUATERNION filter's ``(count, 4)`` int16 values.

    Three components are stored scaled by ``sqrt(2)`` (the largest one, left out, is at
    least ``1/sqrt(2)``); ``e3 | 3`` is 1.0 at the components' precision and ``e3 & 3`` the
    index ``i`` of the left-out one:

    .. math::

        (a, b, c) = \\frac{(e_0, e_1, e_2)}{e_3 \\mathbin{|} 3} \\cdot \\frac{1}{\\sqrt 2},\\quad
        d = \\sqrt{\\max(0, 1 - a^2 - b^2 - c^2)}

    stored as int16 ``round(32767 ·)`` at ``q[(i+1) % 4] = a``, ``q[(i+2) % 4] = b``,
    ``q[(i+3) % 4] = c``, ``q[i] = d``.
    """
    one = (encoded[:, 3] | 3).astype(np.float32)
    scaled = encoded[:, :3] / one[:, None] * np.float32(1.0 / np.sqrt(2.0))
    largest = np.sqrt(np.maximum(0.0, 1.0 - np.sum(scaled * scaled, axis=1)))
    values = np.column_stack([largest, scaled])  # in the order i, i+1, i+2, i+3
    columns = (np.asarray(encoded[:, 3] & 3, np.int64)[:, None] + np.arange(4)) % 4
    out = np.empty_like(encoded)
    out[np.arange(len(encoded))[:, None], columns] = np.clip(np.rint(values * 32767.0), -32767, 32767)
    return out


def exponential(encoded: np.ndarray) -> np.ndarray:
    """Floats from the EXPONENTIAL filter's int32 values: the top 8 bits a signed
    exponent ``e``, the low 24 bits a signed mantissa ``m`` (both two's complement),

    .. math:: v = m \\cdot 2^{e}

    as float32 (``e`` is meant to lie in -100..100).
    """
    exponent = encoded >> 24
    mantissa = (encoded << 8) >> 8  # sign-extends the low 24 bits
    return np.ldexp(mantissa.astype(np.float32), exponent.astype(np.int32)).astype("<f4")
