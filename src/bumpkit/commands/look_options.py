"""Options on how a scene is lit and seen (render, view): shorthands for the shared
catalogue choices (``--lighting`` is ``--set lighting=...``).

A shorthand appends a ``(NAME, VALUE)`` pair to ``args.settings`` where it stands among
the ``--set`` options, so it takes part in the usual rules: checked against the catalogue,
later options win, and a scene file's ``[params]`` fill in only what the command line left
unset.
"""

from __future__ import annotations

import argparse


class _SettingShorthand(argparse.Action):
    """``--NAME VALUE`` as ``--set NAME=VALUE``."""

    def __call__(self, parser, namespace, values, option_string=None):
        settings = list(getattr(namespace, "settings", None) or [])  # never the parser's shared default
        settings.append((self.dest, values))
        namespace.settings = settings


def add_look_options(parser: argparse.ArgumentParser) -> None:
    from bumpkit.techniques.lighting import LIGHTING

    add_scene_look_options(parser)
    group = parser.add_argument_group("lighting")
    group.add_argument("--lighting", dest="lighting", choices=list(LIGHTING.options), action=_SettingShorthand,
                       default=argparse.SUPPRESS,
                       help="the lighting core: blinn-phong (the lecture's; presets' default) or pbr (glTF 2.0's BRDF; "
                            "glTF models' default); the same as --set lighting=...")


def add_scene_look_options(parser: argparse.ArgumentParser) -> None:
    """``--environment`` and ``--background``: what the glTF core's image-based light is
    and what shows behind the scene (properties of the scene, not of a technique)."""
    group = parser.add_argument_group("environment")
    group.add_argument("--environment", default=None, metavar="FILE|default|none",
                       help="the pbr core's image-based light: an equirectangular .hdr or .exr file, default (the "
                            "built-in studio) or none (the directional light only)")
    group.add_argument("--background", choices=("color", "env"), default=None,
                       help="behind the scene: color (the clear colour, alpha 0; default) or env (the environment, opaque)")


def environment_choice(value: str | None):
    """A scene's ``environment`` for ``--environment``: "default", None, or a loaded file."""
    from pathlib import Path

    if value is None or value == "default":
        return "default"
    if value == "none":
        return None
    from bumpkit.render.environment import load_environment

    return load_environment(Path(value))


def apply_scene_look(args, scene):
    """The scene with the command line's environment and background."""
    from dataclasses import replace

    from bumpkit.errors import InputError

    environment = environment_choice(getattr(args, "environment", None))
    background = {"env": "environment", "color": "color", None: scene.background}[getattr(args, "background", None)]
    if background == "environment" and environment is None:
        raise InputError("--background env needs an environment (not --environment none)")
    return replace(scene, environment=environment, background=background)


def environment_paths(args) -> list:
    """The environment file named, as an input to protect from being overwritten."""
    from pathlib import Path

    value = getattr(args, "environment", None)
    return [Path(value)] if value not in (None, "default", "none") else []
