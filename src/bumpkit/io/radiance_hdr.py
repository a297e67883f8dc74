"""Radiance ``.hdr`` (RGBE) images read into float32 RGB, for environment maps.

Neither Pillow nor imageio reads the format without a downloaded library (imageio's
``HDR-FI`` needs FreeImage), and the format is short: a text header (``#?RADIANCE`` or
``#?RGBE``, ``FORMAT=32-bit_rle_rgbe``, a blank line), a resolution line (``-Y H +X W``,
rows from the top, or ``+Y H +X W``, from the bottom), then scanlines of 4-byte RGBE
pixels, flat or run-length encoded per channel (a scanline that starts ``2 2 W/256
W%256``). A pixel is ``(r, g, b) * 2^(e - 136)`` (``e = 0``: black), as stb_image and
Radiance's own readers decode it; an ``EXPOSURE`` in the header is not undone.

Errors are :class:`~bumpkit.errors.InputError`, one line starting with the path.
"""

from __future__ import annotations

import pathlib
import re

import numpy as np

from bumpkit.io.atomic import PathLike
from bumpkit.io.image_files import MAX_PIXELS, check_size, input_error, read_head
from bumpkit.i18n import N_, Text

_RESOLUTION = re.compile(rb"^([-+])Y (\d+) \+X (\d+)$")


def read_radiance_hdr(path: PathLike, *, max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """The image as float32 ``(H, W, 3)``, row 0 at the top, linear radiance."""
    file = pathlib.Path(path)
    read_head(file)  # missing, a folder, unreadable, empty: the image readers' messages
    data = file.read_bytes()
    if not data.startswith((b"#?RADIANCE", b"#?RGBE")):
        raise input_error(file, Text(N_("not a Radiance HDR file (it must start with #?RADIANCE or #?RGBE)")))
    end = data.find(b"\n\n")
    if end < 0:
        raise input_error(file, Text(N_("the header has no end (a blank line)")))
    for line in data[:end].split(b"\n")[1:]:
        if line.startswith(b"FORMAT=") and line.strip() != b"FORMAT=32-bit_rle_rgbe":
            raise input_error(file, Text(N_("pixel format {decode} is not supported (32-bit_rle_rgbe only)"), decode=repr(line[7:].decode('ascii', 'replace'))))
    line_end = data.find(b"\n", end + 2)
    match = _RESOLUTION.match(data[end + 2:line_end if line_end >= 0 else len(data)].strip())
    if match is None:
        raise input_error(file, Text(N_("the resolution line must be '-Y HEIGHT +X WIDTH' (or +Y)")))
    height, width = int(match.group(2)), int(match.group(3))
    if height == 0 or width == 0:
        raise input_error(file, Text(N_("the image is empty (0 pixels)")))
    check_size(file, width, height, max_pixels)
    rgbe = _scanlines(file, memoryview(data)[line_end + 1:], height, width)
    if match.group(1) == b"+":
        rgbe = rgbe[::-1]
    exponent = rgbe[..., 3].astype(np.int32)
    scale = np.where(exponent > 0, np.ldexp(np.float32(1.0), exponent - 136), 0.0).astype(np.float32)
    return np.ascontiguousarray(rgbe[..., :3].astype(np.float32) * scale[..., None])


def _scanlines(file: pathlib.Path, body: memoryview, height: int, width: int) -> np.ndarray:
    out = np.empty((height, width, 4), np.uint8)
    pos = 0
    for row in range(height):
        head = bytes(body[pos:pos + 4])
        if 8 <= width < 32768 and len(head) == 4 and head[0] == 2 and head[1] == 2 and not head[2] & 0x80:
            if (head[2] << 8) | head[3] != width:
                raise input_error(file, Text(N_("scanline {row} says it is {value} pixels wide, not {width}"), row=row, value=(head[2] << 8) | head[3], width=width))
            pos += 4
            for channel in range(4):
                pos = _rle_channel(file, body, pos, out[row, :, channel], row)
        else:  # flat RGBE pixels
            size = 4 * width
            if pos + size > len(body):
                raise input_error(file, Text(N_("the pixel data ends at scanline {row} of {height} (truncated)"), row=row, height=height))
            out[row] = np.frombuffer(body[pos:pos + size], np.uint8).reshape(width, 4)
            pos += size
    return out


def _rle_channel(file: pathlib.Path, body: memoryview, pos: int, target: np.ndarray, row: int) -> int:
    x, width = 0, len(target)
    while x < width:
        if pos >= len(body):
            raise input_error(file, Text(N_("the pixel data ends in scanline {row} (truncated)"), row=row))
        count = body[pos]
        pos += 1
        if count > 128:  # a run of one value
            count -= 128
            if x + count > width:
                raise input_error(file, Text(N_("scanline {row}: a run goes past the end of the line"), row=row))
            if pos >= len(body):
                raise input_error(file, Text(N_("the pixel data ends in scanline {row} (truncated)"), row=row))
            target[x:x + count] = body[pos]
            pos += 1
        else:  # count literal values
            if count == 0 or x + count > width:
                raise input_error(file, Text(N_("scanline {row}: corrupt run-length data"), row=row))
            if pos + count > len(body):
                raise input_error(file, Text(N_("the pixel data ends in scanline {row} (truncated)"), row=row))
            target[x:x + count] = np.frombuffer(body[pos:pos + count], np.uint8)
            pos += count
        x += count
    return pos
