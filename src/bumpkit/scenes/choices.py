"""The names a scene is chosen by (preset, technique, built-in material, mesh), checked as
every way in checks them: the command line's options, scene files, the API, the viewer.

Light to import (no numpy): the command line's parser uses these as option types.
"""

from __future__ import annotations

from bumpkit import validation
from bumpkit.errors import InputError, message
from bumpkit.i18n import N_, Text
from bumpkit.validation import MODEL_SUFFIXES

PRIMITIVE_PREFIX = "primitive:"
"""The viewer's meshes made by :mod:`bumpkit.mesh.primitives` (``primitive:torus``)."""


def preset_name(value) -> str:
    from bumpkit.techniques import get_preset

    return get_preset(value).name


def technique_name(value) -> str:
    from bumpkit.techniques import get_technique

    return get_technique(value).name


def material_name(value) -> str:
    from bumpkit.scenes.library import material_name as check

    return check(value)


def mesh_name(value, *, primitives: bool = False) -> str:
    """A mesh: a built-in stage, a model file (by suffix, :data:`MODEL_SUFFIXES`), or with
    ``primitives`` (the viewer) a ``primitive:NAME``; a file itself is checked when it is read."""
    from bumpkit.scenes.library import stage_name

    text = validation.name(value, "mesh") if not isinstance(value, str) else value
    if validation.is_model_file(text) or (primitives and text.startswith(PRIMITIVE_PREFIX)):
        return text
    try:
        return stage_name(text)
    except InputError as err:
        raise InputError(Text(N_("{error}, or a model file ({suffixes})"), error=message(err),
                              suffixes=", ".join(MODEL_SUFFIXES))) from None
