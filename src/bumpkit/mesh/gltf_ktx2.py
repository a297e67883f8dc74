"""KTX2 texture images with Basis Universal data (``KHR_texture_basisu``), decoded to RGBA8
by Basis Universal's transcoder (through alktx2, the ``ktx2`` extra).

A texture's ``KHR_texture_basisu`` source is used in place of its PNG/JPEG ``source``
(:mod:`bumpkit.mesh.gltf`); the image is an ``image/ktx2`` buffer view, data URI or
``.ktx2`` file. The decoded samples are the ones stored, in the file's transfer function:
they are used exactly as a PNG's samples are, so the material slot decides the colour
space (base colour and emissive as sRGB, the others linear), as glTF prescribes and as
the extension requires the KTX2 data format descriptor to agree.

Orientation: glTF's images have row 0 at the top, which is KTX2's default (``KTXorientation``
``rd``: x right, y down) and what the extension requires; the transcoder returns the rows
as stored. A file whose ``KTXorientation`` says ``u`` (y up) or ``l`` (x left) is flipped
to ``rd``, so that such a file still shows its picture the right way up.
"""

from __future__ import annotations

import struct

import numpy as np

from bumpkit.budget import check_memory
from bumpkit.errors import InputError, require_extra
from bumpkit.i18n import N_, Text
from bumpkit.io import load_image
from bumpkit.io.image_bytes import ImageBytes

EXTENSION = "KHR_texture_basisu"
MAGIC = b"\xabKTX 20\xbb\r\n\x1a\n"
_HEADER = struct.Struct("<12s9I4I2Q")
"""identifier, vkFormat, typeSize, pixelWidth, pixelHeight, pixelDepth, layerCount,
faceCount, levelCount, supercompressionScheme; dfd offset and length, kvd offset and
length (uint32); sgd offset and length (uint64)."""
DECODE_COPIES = 3
"""Memory the decoding needs, in multiples of the RGBA8 picture: the transcoded pixels,
the PNG alktx2 makes of them and the pixels read back."""


def is_ktx2(data: bytes) -> bool:
    """Whether ``data`` starts with the KTX 2.0 file identifier."""
    return data[:12] == MAGIC


def decode_ktx2(data: bytes, label: str) -> np.ndarray:
    """The RGBA8 picture ``(H, W, 4)`` of a KTX2 file's first level, layer and face, row 0
    at the top. ``label`` (``"<file>: <image>"``) names it in errors."""
    width, height, orientation = _header(data, label)
    check_memory(label, width * height * 4 * DECODE_COPIES, Text(N_("decoding its {width} x {height} KTX2 image"), width=width, height=height))
    require_extra("alktx2", "ktx2", Text(N_("{label}: its KTX2 texture ({extension})"),
                                         label=label, extension=EXTENSION))
    import alktx2

    try:
        png, _ = alktx2.decode_ktx2_to_bytes(bytes(data), format="png")
    except (RuntimeError, ValueError) as exc:  # alktx2 raises RuntimeError subclasses with basisu's words
        raise InputError(Text(N_("{label}: cannot decode its KTX2 image: {exc}"), label=label, exc=exc)) from None
    pixels = load_image(ImageBytes(png, label, ".png")).pixels  # RGBA8, as alktx2 writes it
    if pixels.shape[:2] != (height, width):
        raise InputError(Text(N_("{label}: the KTX2 image decodes to {decoded_width} x {decoded_height}, its header says "
                                          "{width} x {height}"),
                              label=label, decoded_width=pixels.shape[1], decoded_height=pixels.shape[0], width=width,
                              height=height))
    if "u" in orientation[1:2]:
        pixels = pixels[::-1]
    if "l" in orientation[:1]:
        pixels = pixels[:, ::-1]
    return np.ascontiguousarray(pixels)


def _header(data: bytes, label: str) -> tuple[int, int, str]:
    """(width, height, KTXorientation or "rd") from the header and the key/value data."""
    if len(data) < _HEADER.size or not is_ktx2(data):
        raise InputError(Text(N_("{label}: not a KTX2 file (no KTX 2.0 identifier)"), label=label))
    fields = _HEADER.unpack_from(data)
    width, height = fields[3], fields[4]
    kvd_offset, kvd_length = fields[12], fields[13]
    if width == 0 or height == 0 or kvd_offset + kvd_length > len(data):
        raise InputError(Text(N_("{label}: a broken KTX2 header ({width} x {height}, key/value data at "
                                          "{kvd_offset}..{kvd_end} of {size} bytes)"),
                              label=label, width=width, height=height, kvd_offset=kvd_offset,
                              kvd_end=kvd_offset + kvd_length, size=len(data)))
    return width, height, _orientation(data[kvd_offset:kvd_offset + kvd_length])


def _orientation(kvd: bytes) -> str:
    """The ``KTXorientation`` value of KTX2 key/value data (entries of a uint32 length,
    ``key\\0value``, padded to 4 bytes), or ``"rd"``, KTX2's default."""
    at = 0
    while at + 4 <= len(kvd):
        (length,) = struct.unpack_from("<I", kvd, at)
        key, _, value = kvd[at + 4:at + 4 + length].partition(b"\0")
        if key == b"KTXorientation":
            return value.split(b"\0")[0].decode("ascii", "replace") or "rd"
        at += 4 + length + (-length % 4)
    return "rd"
