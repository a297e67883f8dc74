"""Image input and output for bumpkit.

Arrays are ``(H, W, C)`` with ``C`` = 1..4 (L, LA, RGB, RGBA) and row 0 at the top of
the image. Reading raises :class:`~bumpkit.errors.InputError`, writing
:class:`~bumpkit.errors.OutputError`, each with a one-line message that starts with the
path. Outputs are written atomically and never over an input file; :func:`write_picture`
picks a picture's format from its extension (PNG, JPEG, WebP, TIFF) and refuses others.
"""

from bumpkit.io.atomic import atomic_output
from bumpkit.io.images import (
    MAX_PIXELS,
    MAX_SIDE,
    LoadedImage,
    load_image,
    read_height,
    read_image,
)
from bumpkit.io.pictures import PICTURE_FORMATS, picture_format, picture_note, write_picture
from bumpkit.io.png_writer import write_png

__all__ = [
    "MAX_PIXELS",
    "MAX_SIDE",
    "LoadedImage",
    "PICTURE_FORMATS",
    "atomic_output",
    "load_image",
    "picture_format",
    "picture_note",
    "read_height",
    "read_image",
    "write_picture",
    "write_png",
]

from bumpkit.io.float_images import (
    FLOAT_SUFFIXES,
    is_float_image_path,
    read_float_image,
    write_exr,
    write_float_image,
    write_npy,
)

__all__ += [
    "FLOAT_SUFFIXES",
    "is_float_image_path",
    "read_float_image",
    "write_exr",
    "write_float_image",
    "write_npy",
]
