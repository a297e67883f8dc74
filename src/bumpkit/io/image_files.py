"""An image file before its pixels: whether it can be read at all (a file, not a pipe or a
folder, not empty), its first bytes, a PNG's header, and the limits on its size. Every
problem is a one-line :class:`~bumpkit.errors.InputError` that starts with the path."""

from __future__ import annotations

import os
import pathlib
import stat
import struct
from typing import NamedTuple

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import cannot_read, one_line, show_path
from bumpkit.io.image_bytes import ImageBytes

PathLike = str | os.PathLike[str]

MAX_PIXELS: int = 16384 * 16384
"""Largest image (width x height) :func:`~bumpkit.io.images.load_image` accepts by default."""

MAX_SIDE: int = 32768
"""Largest width or height :func:`~bumpkit.io.images.load_image` accepts."""

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HEAD_BYTES = 64


def input_error(path: PathLike, what: str) -> InputError:
    """The error for an unreadable input: ``"<path>: <what>"`` on one line (``what`` a
    :class:`~bumpkit.i18n.Text` where homework mode shows it in the student's language)."""
    return InputError(Text(N_("{path}: {what}"), path=show_path(path), what=one_line(what) if not isinstance(what, Text)
                           else what))


def not_a_file(path: PathLike) -> str | None:
    """Why ``path`` is not a file bumpkit can read, for a pipe or a device (None otherwise).

    Inputs are read more than once (their header, then their pixels; a height map is also
    looked at as a colour image), which a pipe such as bash's ``<(cat h.png)`` cannot
    give, and opening a named pipe with no writer would wait for ever: refused unopened.
    """
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return None  # missing or unreadable: the open that follows says which
    if stat.S_ISFIFO(mode):
        return Text(N_("is a pipe, not a file: bumpkit reads its inputs more than once, so save it to a file first"))
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) or stat.S_ISSOCK(mode):
        return Text(N_("is a device or socket, not a file"))
    return None


def read_head(path: pathlib.Path, size: int = HEAD_BYTES) -> bytes:
    """The first ``size`` bytes of an image file (or :class:`~bumpkit.io.image_bytes.ImageBytes`);
    missing, unreadable or empty files and pipes raise."""
    if isinstance(path, ImageBytes):
        head = path.head(size)
        if not head:
            raise input_error(path, Text(N_("empty (0 bytes), not an image")))
        return head
    special = not_a_file(path)
    if special is not None:
        raise input_error(path, special)
    head = read_image_bytes(path, size)
    if not head:
        raise input_error(path, Text(N_("empty file (0 bytes), not an image")))
    return head


class PngHeader(NamedTuple):
    width: int
    height: int
    bit_depth: int
    colour_type: int


def parse_png_header(path: pathlib.Path, head: bytes) -> PngHeader:
    """The IHDR fields that matter here; IHDR must be the first chunk."""
    if len(head) < 33 or head[12:16] != b"IHDR":
        raise input_error(path, Text(N_("truncated or corrupt PNG file (no IHDR header)")))
    return PngHeader(*struct.unpack(">IIBB", head[16:26]))


def check_size(path: pathlib.Path, width: int, height: int, max_pixels: int) -> None:
    """Refuse a zero-size (or, from a float header, negative-size) image, or one over the limits."""
    if width <= 0 or height <= 0:
        raise input_error(path, Text(N_("zero-size image ({width}x{height} pixels)"), width=width, height=height))
    if width * height > max_pixels:
        raise input_error(path, Text(N_("{width}x{height} pixels exceeds the limit of {max_pixels} pixels"), width=width, height=height, max_pixels=max_pixels))
    if max(width, height) > MAX_SIDE:
        raise input_error(path, Text(N_("{width}x{height} pixels: a side exceeds the limit of {max_side} pixels"), width=width, height=height, max_side=MAX_SIDE))


def read_image_bytes(path: PathLike, size: int = -1) -> bytes:
    """The first ``size`` bytes of an image file (all of them by default), a missing file,
    a folder or an unreadable one being a one-line :class:`InputError` naming it."""
    try:
        with open(path, "rb") as stream:
            return stream.read(size)
    except FileNotFoundError:
        raise input_error(path, Text(N_("no such file"))) from None
    except IsADirectoryError:
        raise input_error(path, Text(N_("is a folder, not an image file"))) from None
    except OSError as exc:
        raise cannot_read(path, exc) from exc
