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

    group = parser.add_argument_group("lighting")
    group.add_argument("--lighting", dest="lighting", choices=list(LIGHTING.options), action=_SettingShorthand,
                       default=argparse.SUPPRESS,
                       help="the lighting core: blinn-phong (the lecture's; presets' default) or pbr (glTF 2.0's BRDF; "
                            "glTF models' default); the same as --set lighting=...")
