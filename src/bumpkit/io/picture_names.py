"""Picture formats by extension, without the image libraries (a command checks its output
names before anything heavy loads); :mod:`bumpkit.io.pictures` writes them."""

from __future__ import annotations

import pathlib

from bumpkit.errors import OutputError
from bumpkit.io._text import one_line, show_path
from bumpkit.i18n import N_, Text

__all__ = ["PICTURE_CHOICES", "PICTURE_FORMATS", "picture_format"]

PICTURE_FORMATS: dict[str, str] = {
    ".png": "PNG", ".jpg": "JPEG", ".jpeg": "JPEG", ".webp": "WEBP", ".tif": "TIFF", ".tiff": "TIFF",
}
"""Picture extension (lower case) -> the format written (Pillow's name for it)."""

PICTURE_CHOICES = ", ".join(PICTURE_FORMATS)


def picture_format(path) -> str:
    """The format of a picture named ``path``: ``"PNG"``, ``"JPEG"``, ``"WEBP"`` or ``"TIFF"``.

    Raises
    ------
    OutputError
        ``"<path>: cannot write a picture as '.xyz' (choose .png, .jpg, ...)"``: the
        extension is none of :data:`PICTURE_FORMATS`. Commands call this before any work.
    """
    suffix = pathlib.Path(path).suffix
    kind = PICTURE_FORMATS.get(suffix.lower())
    if kind is None:
        if suffix:
            raise OutputError(Text(N_("{path}: cannot write a picture as {suffix} (choose {choices})"),
                                   path=show_path(path), suffix=one_line(repr(suffix)), choices=PICTURE_CHOICES))
        raise OutputError(Text(N_("{path}: cannot write a picture without an extension (choose {choices})"),
                               path=show_path(path), choices=PICTURE_CHOICES))
    return kind
