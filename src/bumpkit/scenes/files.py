"""Scene files: a scene written down in TOML, each key the command line's option of the
same name, checked by the same function (:mod:`bumpkit.validation`)::

    preset = "normal-map"
    material = "bricks"
    time = 0.25
    view = [30, 20]           # or "30,20"; with distance, fov, camera (model files)
    environment = "none"      # default | none | FILE.hdr
    background = "color"      # color | env
    height = "wall-height.png"  # and color, normal: --color/--height/--normal
    [params]
    normal_scale = 2.0
    light_eye = [3.0, 3.0, 2.0]
    [maps]                    # --map KIND=FILE
    specular = "wall-spec.png"

The ``[params]`` are checked against the technique the scene is drawn with, when that is
known (:func:`bumpkit.scenes.request`). A file the scene names (``mesh = "wall.glb"``,
``environment = "sky.hdr"``, a map) is found relative to the scene file's own folder, as a glTF
file's images are relative to it: a scene and its files move together.
"""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import InputError, message
from bumpkit.i18n import N_, Text
from bumpkit.io._text import cannot_read
from bumpkit.scenes.options import BY_TOML_KEY, SCENE_FILE_KEYS, exclusive_clash

SCENE_KEYS = frozenset(SCENE_FILE_KEYS)
"""Every key a scene file may have: the scene options' names (:mod:`bumpkit.scenes.options`)."""


def _beside(scene_file: Path, name: str) -> str:
    """``name`` (a file the scene file names) relative to the scene file's folder."""
    return name if Path(name).is_absolute() else str(scene_file.parent / name)


def read_scene_file(path: str | Path, *, primitives: bool = False) -> dict:
    """A scene file's settings by option name, each checked as its option is (``[params]`` as
    ``(NAME, VALUE)`` pairs, which the technique checks). A problem is one line naming the
    file (:class:`~bumpkit.errors.InputError`). ``primitives``: ``mesh`` may be the
    viewer's ``primitive:NAME``."""
    import tomllib

    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(Text(N_("{path}: scene file not found"), path=path)) from None
    except OSError as exc:
        raise cannot_read(path, exc) from None
    except UnicodeDecodeError as exc:
        raise InputError(Text(N_("{path}: cannot read the scene file: {error}"), path=path, error=exc)) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(Text(N_("{path}: not valid TOML: {error}"), path=path, error=exc)) from None
    unknown = sorted(set(data) - SCENE_KEYS)
    if unknown:
        raise InputError(Text(N_("{path}: unknown key {key} (keys: {keys})"), path=path, key=repr(unknown[0]),
                              keys=", ".join(sorted(SCENE_KEYS))))
    clash = exclusive_clash({BY_TOML_KEY[key].name for key in data})
    if clash is not None:
        raise InputError(Text(N_("{path}: {error}"), path=path, error=clash))
    checked = {}
    try:
        for key, value in data.items():
            option = BY_TOML_KEY[key]
            checked[option.name] = option.parse(value, primitives=primitives)
            if option.beside is not None:
                checked[option.name] = option.beside(checked[option.name], lambda name: _beside(path, name))
    except InputError as err:
        raise InputError(Text(N_("{path}: {error}"), path=path, error=message(err))) from None
    return checked
