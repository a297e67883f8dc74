"""Image input and output for bumpkit.

Arrays are ``(H, W, C)`` with ``C`` = 1..4 (L, LA, RGB, RGBA) and row 0 at the top of
the image. Reading raises :class:`~bumpkit.errors.InputError`, writing
:class:`~bumpkit.errors.OutputError`, each with a one-line message that starts with the
path. Outputs are written atomically and never over an input file; :func:`write_picture`
picks a picture's format from its extension (PNG, JPEG, WebP, TIFF) and refuses others.

Importing this package imports nothing else: each name's module (and with it numpy or
Pillow) is loaded when the name is first used, so a process that only moves a finished
file into place (:func:`atomic_output`) does not pay for the image libraries.
"""

import importlib

_HOMES = {
    "atomic_output": "atomic",
    "MAX_PIXELS": "images", "MAX_SIDE": "images", "LoadedImage": "images", "load_image": "images",
    "read_height": "images", "read_image": "images",
    "PICTURE_FORMATS": "picture_names", "picture_format": "picture_names", "picture_note": "pictures",
    "write_picture": "pictures",
    "write_png": "png_writer",
    "FLOAT_SUFFIXES": "float_images", "is_float_image_path": "float_images", "read_float_image": "float_images",
    "write_exr": "float_images", "write_float_image": "float_images", "write_npy": "float_images",
}
"""Where each public name lives (see the module docstring)."""

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        value = getattr(importlib.import_module(f"bumpkit.io.{_HOMES[name]}"), name)
        globals()[name] = value  # the next use is a plain attribute
        return value
    raise AttributeError(f"module 'bumpkit.io' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_HOMES])
