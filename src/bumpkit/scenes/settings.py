"""Parameter values for a technique: a preset's, a scene file's ``[params]`` and the
caller's, each checked by the technique's parameter (:meth:`Parameter.check`) before
anything is drawn."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

from bumpkit.errors import InputError, message
from bumpkit.i18n import N_, Text

Settings = Mapping[str, object] | Iterable[tuple[str, object]]
"""Parameter values: a mapping, or ``(NAME, VALUE)`` pairs in order (later ones win)."""


class ParameterError(InputError):
    """A parameter value the caller gave is refused by the technique it is for (an unknown
    name, a value out of range). The command line reports it as a usage error."""


def setting_pairs(settings: Settings | None) -> list[tuple[str, object]]:
    """``settings`` as ``(NAME, VALUE)`` pairs, in order."""
    if settings is None:
        return []
    items = settings.items() if isinstance(settings, Mapping) else settings
    pairs = []
    for item in items:
        name, value = item
        if not isinstance(name, str):
            raise ParameterError(Text(N_("parameter name {name}: must be text"), name=repr(name)))
        pairs.append((name, value))
    return pairs


def checked_settings(technique, params: Settings | None = None, *, file_params: Settings | None = None,
                     scene_file: Path | None = None) -> dict:
    """The scene file's then the caller's settings, each checked by the technique's
    parameter: a file's bad value is an :class:`InputError` naming the file, the caller's
    a :class:`ParameterError`."""
    out = {}
    for name, value in setting_pairs(file_params):
        try:
            out[name] = technique.parameter(name).check(value)
        except InputError as err:
            raise InputError(Text(N_("{path}: {error}"), path=scene_file, error=message(err)) if scene_file is not None
                             else message(err)) from None
    for name, value in setting_pairs(params):
        try:
            out[name] = technique.parameter(name).check(value)
        except InputError as err:
            raise ParameterError(message(err)) from None
    return out


def technique_values(preset, technique=None, params: Settings | None = None, *, file_params: Settings | None = None,
                     scene_file: Path | None = None):
    """(technique, values): ``technique`` (a name; default the preset's) with the preset's
    values when it is the preset's own technique, then the scene file's and the caller's
    (:func:`checked_settings`); the whole set is bound once, so a combination the technique
    refuses fails here."""
    from bumpkit.techniques import get_technique

    tech = get_technique(technique or preset.technique)
    values = dict(preset.params) if tech.name == preset.technique else {}
    values.update(checked_settings(tech, params, file_params=file_params, scene_file=scene_file))
    tech.bind(values)
    return tech, values
