"""``load_model``: any supported model file to a :class:`~bumpkit.mesh.model.Model`."""

from __future__ import annotations

import os
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import show_path
from bumpkit.io.image_files import input_error
from bumpkit.mesh.model import Model
from bumpkit.validation import MODEL_SUFFIXES  # the one list (light to import)


def load_model(path: str | os.PathLike[str], *, allow_external_files: bool = False, seconds: float | None = None,
               animation: str | int | None = None, scene: int | None = None) -> Model:
    """Load a ``.gltf``, ``.glb`` or ``.obj`` file (chosen by its suffix); a glTF file
    posed by its animation at ``seconds`` (``animation``: which, by name or index; see
    :func:`~bumpkit.mesh.gltf.load_gltf`), of its ``scene`` (an index; default the file's
    own). An OBJ file neither moves nor has scenes: ``seconds``, ``animation`` or ``scene``
    on it is refused.

    Files the model names (glTF buffers and images, OBJ material libraries and their
    textures) are read only from under the model file's folder unless
    ``allow_external_files`` is true (:mod:`bumpkit.mesh.external_files`); ``data:`` URIs
    and GLB chunks are always read. Every mesh passes :mod:`bumpkit.mesh.validate`, and
    what the file would cost is checked against the memory budget (:mod:`bumpkit.budget`).

    Raises
    ------
    InputError
        The file is missing or not a file, its suffix is not one of these, or the loader
        finds a problem (see :func:`~bumpkit.mesh.gltf.load_gltf`,
        :func:`~bumpkit.mesh.obj.load_obj`).
    """
    poser = model_poser(path, allow_external_files=allow_external_files, animation=animation, scene=scene)
    if seconds is not None and isinstance(poser, _StillModel):
        raise InputError(Text(N_("{path}: an OBJ file has no animation to pose"), path=show_path(path)))
    return poser.model(0.0 if seconds is None and animation is not None else seconds)


def model_poser(path: str | os.PathLike[str], *, allow_external_files: bool = False,
                animation: str | int | None = None, scene: int | None = None):
    """The model file read once: ``.model(seconds)`` the model posed at that time of its
    animation (``animation``: which; None seconds: at rest), ``.clip`` the animation (None
    where the file has none). A glTF file's :class:`~bumpkit.mesh.gltf.GltfPoser`; an OBJ
    file does not move (its ``.model`` is the file at any time) and has no animation or
    scene to pick. The checks of :func:`load_model` (a missing file, a folder, a suffix
    bumpkit does not read) come first."""
    file = Path(path)
    if not file.exists():
        raise input_error(file, Text(N_("model file not found")))
    if not file.is_file():
        raise input_error(file, Text(N_("is not a file")))
    suffix = file.suffix.lower()
    if suffix in (".gltf", ".glb"):
        from bumpkit.mesh.gltf import GltfPoser

        return GltfPoser(file, allow_external_files=allow_external_files, animation=animation, scene=scene)
    if suffix == ".obj":
        if animation is not None:
            raise input_error(file, Text(N_("an OBJ file has no animation to pose")))
        if scene is not None:
            raise input_error(file, Text(N_("an OBJ file has no scenes to pick from")))
        return _StillModel(file, allow_external_files)
    raise input_error(file, Text(N_("unsupported model format {suffix} (bumpkit reads {suffixes})"),
                                 suffix=repr(file.suffix) if file.suffix else Text(N_("(no suffix)")),
                                 suffixes=", ".join(MODEL_SUFFIXES)))


class _StillModel:
    """An OBJ file as :func:`model_poser` gives it: the same model at every time."""

    clip = None

    def __init__(self, file: Path, allow_external_files: bool):
        self.file, self.allow_external_files = file, allow_external_files

    def model(self, seconds: float | None = None) -> Model:
        from bumpkit.mesh.obj import load_obj

        return load_obj(self.file, allow_external_files=self.allow_external_files)
