"""Texture images for the model loaders, decoded by :mod:`bumpkit.io` (one reader for all).

Images come back as float32 ``(H, W, C)`` in [0, 1], row 0 at the top of the image, and
read-only, so textures sharing an image can share the array.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError, OutputError
from bumpkit.io import read_image
from bumpkit.io._text import one_line, show_path

_MAGIC_SUFFIXES = ((b"\x89PNG", ".png"), (b"\xff\xd8", ".jpg"), (b"GIF8", ".gif"), (b"BM", ".bmp"),
                   (b"RIFF", ".webp"))
_MIME_SUFFIXES = {"image/png": ".png", "image/jpeg": ".jpg", "image/webp": ".webp", "image/gif": ".gif",
                  "image/bmp": ".bmp", "image/x-tga": ".tga", "image/tga": ".tga"}


def _frozen(image: np.ndarray) -> np.ndarray:
    image = np.ascontiguousarray(image, dtype=np.float32)
    image.flags.writeable = False
    return image


def image_from_file(path: str | os.PathLike[str]) -> np.ndarray:
    """Read an image file (PNG, JPEG, TGA, BMP, GIF, WebP) as a read-only float32 array.

    Raises :class:`InputError` naming the file, as :func:`bumpkit.io.read_image` does.
    """
    return _frozen(read_image(path))


def _no_copy(owner, what: str, exc: OSError) -> OutputError:
    from bumpkit.io._text import os_reason

    return OutputError(one_line(f"{show_path(owner)}: {what}: cannot write the temporary copy it is decoded from "
                                f"in {tempfile.gettempdir()}: {os_reason(exc)}"))


def image_from_bytes(data: bytes, *, owner: str | os.PathLike[str], what: str, mime_type: str | None = None) -> np.ndarray:
    """Decode an image held in memory (a glTF buffer view or data URI).

    ``owner`` and ``what`` name it in errors: ``"<owner>: <what>: <problem>"``.
    """
    suffix = _MIME_SUFFIXES.get((mime_type or "").lower())
    if suffix is None:
        suffix = next((s for magic, s in _MAGIC_SUFFIXES if data.startswith(magic)), ".png")
    # bumpkit.io reads from files; a private temporary file keeps one decoder for all
    try:
        handle, name = tempfile.mkstemp(suffix=suffix, prefix="bumpkit-texture-")
    except OSError as exc:
        raise _no_copy(owner, what, exc) from exc
    temp = Path(name)
    try:
        try:
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
        except OSError as exc:  # a full temporary folder
            raise _no_copy(owner, what, exc) from exc
        try:
            return _frozen(read_image(temp))
        except InputError as err:
            reason = str(err)
            prefix = f"{show_path(temp)}: "
            if reason.startswith(prefix):
                reason = reason[len(prefix):]
            raise InputError(one_line(f"{show_path(owner)}: {what}: {reason}")) from None
    finally:
        temp.unlink(missing_ok=True)
