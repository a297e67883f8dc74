"""Scenes by keywords: the library's way to what ``bumpkit render`` draws, without the
command line.

A scene is chosen by a preset (technique + built-in material + stage + parameter values),
which ``technique``, ``material``, ``mesh`` (a stage or a glTF / OBJ model file),
``color`` / ``height`` / ``normal`` image files, ``params`` and a TOML ``scene_file``
override piece by piece::

    from bumpkit import scenes
    from bumpkit.render import Renderer

    built = scenes.build(preset="pom-shadows", material="bricks", params={"height_scale": 0.08})
    wall = scenes.build(mesh="wall.glb", technique="pom", height="bricks_height.png")
    with Renderer(size=(640, 480)) as renderer:
        picture = built.render(renderer)           # (H, W, 4) uint8, straight alpha

* The keywords are the scene options (:data:`SCENE_OPTIONS`, :mod:`bumpkit.scenes.options`):
  each is also a command-line option, a scene file's key and, most, a viewer control.
* :func:`request` checks every choice at once (names, values, the scene file, the
  technique's parameters) and reads nothing else; :meth:`SceneRequest.build` reads the
  maps or the model and returns a :class:`Built` scene: ``scene``, ``technique``,
  ``params``, ``binding`` (the parameters resolved once), ``phase``. :func:`build` does both.
* :func:`surface_maps` is a built-in material with image files in place of its maps;
  :func:`read_scene_file` a checked scene file; :func:`technique_values` a preset's
  technique and values with settings applied.

Every problem is a one-line :class:`~bumpkit.errors.InputError`; a parameter value the
caller gave that its technique refuses is a :class:`ParameterError` (the command line's
usage error). Importing this package does not import numpy.
"""

import importlib

_HOMES = {
    "SCENE_KEYS": "files", "read_scene_file": "files", "surface_maps": "maps", "DEFAULT_NZ": "assembly",
    "DEFAULT_PRESET": "assembly", "Built": "assembly", "SceneRequest": "assembly", "build": "assembly",
    "request": "assembly", "ParameterError": "settings", "checked_settings": "settings", "technique_values": "settings",
    "SCENE_OPTIONS": "options",
}
"""Where each public name lives; a submodule is imported when a name of it is first used,
so a command imports only what it needs."""

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        return getattr(importlib.import_module(f"bumpkit.scenes.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'bumpkit.scenes' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_HOMES])
