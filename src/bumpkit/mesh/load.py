"""``load_model``: any supported model file to a :class:`~bumpkit.mesh.model.Model`."""

from __future__ import annotations

import os
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.io._text import one_line, show_path
from bumpkit.mesh.model import Model

MODEL_SUFFIXES = (".gltf", ".glb", ".obj")


def load_model(path: str | os.PathLike[str]) -> Model:
    """Load a ``.gltf``, ``.glb`` or ``.obj`` file (chosen by its suffix).

    Raises
    ------
    InputError
        The file is missing or not a file, its suffix is not one of these, or the loader
        finds a problem (see :func:`~bumpkit.mesh.gltf.load_gltf`,
        :func:`~bumpkit.mesh.obj.load_obj`).
    """
    file = Path(path)
    if not file.exists():
        raise InputError(one_line(f"{show_path(file)}: model file not found"))
    if not file.is_file():
        raise InputError(one_line(f"{show_path(file)}: is not a file"))
    suffix = file.suffix.lower()
    if suffix in (".gltf", ".glb"):
        from bumpkit.mesh.gltf import load_gltf

        return load_gltf(file)
    if suffix == ".obj":
        from bumpkit.mesh.obj import load_obj

        return load_obj(file)
    raise InputError(one_line(f"{show_path(file)}: unsupported model format {file.suffix or '(no suffix)'!r} "
                              f"(bumpkit reads {', '.join(MODEL_SUFFIXES)})"))
