"""A teacher's settings for a homework folder: ``bumpkit-homework.toml`` beside the files.

The file sits in the folder of the student's ``ggsample09.frag``::

    # bumpkit-homework.toml
    max_hint = 1      # hints up to level 1 only (what the picture shows, not the fix)
    lang = "ja"       # the class's language (bumpkit.i18n.choose: --lang and BUMPKIT_LANG win)
    record_hints = true  # keep the highest hint level shown in bumpkit-hints.toml

``max_hint`` caps the hint level of ``homework check`` (:mod:`bumpkit.homework.hints`):
the level shown is the lowest of ``--hint``, ``--max-hint`` and ``max_hint``, so the
teacher's file wins over a higher ``--hint``. ``record_hints`` makes a failing check keep
the highest level it showed beside the shader, for a rubric's ``hint_points``
(:mod:`bumpkit.homework.hint_record`). They are classroom conveniences, not locks:
the student owns the folder. ``homework grade`` reads the file in the submissions folder
(for ``lang``).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.homework.names import HINT_LEVELS, SETTINGS_FILE
from bumpkit.i18n import N_, LanguageError, Text, check_language, tr
from bumpkit.io._text import cannot_read

_KEYS = {"max_hint": N_("the highest hint level homework check shows (1, 2 or 3)"),
         "lang": N_("the language of homework mode's messages (en or ja)"),
         "record_hints": N_("true: homework check keeps the highest hint level it showed in bumpkit-hints.toml")}


@dataclass(frozen=True)
class TeacherSettings:
    """What the teacher's file sets; ``source`` is the file (None: there is none)."""

    max_hint: int = max(HINT_LEVELS)
    source: Path | None = None
    lang: str | None = None
    record_hints: bool = False


def read_settings(folder: Path) -> TeacherSettings:
    """The settings in ``folder/bumpkit-homework.toml``; defaults when there is no file.

    Raises InputError (one line naming the file) for a file that is not TOML, an unknown
    key or a value out of range.
    """
    path = Path(folder) / SETTINGS_FILE
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return TeacherSettings()
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    except UnicodeDecodeError as exc:
        raise InputError(tr("{path}: cannot read: {error}", path=path, error=exc)) from exc
    except tomllib.TOMLDecodeError as exc:
        raise InputError(tr("{path}: not valid TOML: {error}", path=path, error=exc)) from exc
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        known = "; ".join(f"{k}: {tr(v)}" for k, v in _KEYS.items())
        raise InputError(tr("{path}: unknown setting {names} (known: {known})", path=path, names=", ".join(unknown),
                            known=known))
    max_hint = data.get("max_hint", max(HINT_LEVELS))
    if isinstance(max_hint, bool) or not isinstance(max_hint, int) or max_hint not in HINT_LEVELS:
        raise InputError(tr("{path}: max_hint = {value}: must be 1, 2 or 3", path=path, value=repr(max_hint)))
    lang = data.get("lang")
    if lang is not None:
        try:
            lang = check_language(lang, "lang = ")
        except LanguageError as err:
            raise InputError(Text(N_("{path}: {err}"), path=path, err=err)) from None
    record_hints = data.get("record_hints", False)
    if not isinstance(record_hints, bool):
        raise InputError(tr("{path}: record_hints = {value}: must be true or false", path=path,
                            value=repr(record_hints)))
    return TeacherSettings(max_hint=max_hint, source=path, lang=lang, record_hints=record_hints)


def hint_level(asked: int, *, max_hint: int | None = None, settings: TeacherSettings = TeacherSettings()) -> tuple[int, str | None]:
    """The level to show: the lowest of ``asked`` (``--hint``), ``max_hint``
    (``--max-hint``) and the teacher's file; and, when that is below ``asked``, a note
    saying what capped it."""
    caps = [(settings.max_hint, tr("max_hint = {level} in {file}", level=settings.max_hint, file=settings.source))
            ] if settings.source else []
    if max_hint is not None:
        caps.append((max_hint, f"--max-hint {max_hint}"))
    level, why = asked, None
    for cap, reason in caps:
        if cap < level:
            level, why = cap, reason
    if why is None:
        return level, None
    return level, tr("note: hints above level {level} are off here ({why})", level=level, why=why)
