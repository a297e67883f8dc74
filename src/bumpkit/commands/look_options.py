"""Options on how a scene is lit (render, view): shorthands for the shared catalogue
choices (``--lighting`` is ``--set lighting=...``), and the warnings about what a picture
shows. The environment, background and camera options are scene options
(:mod:`bumpkit.scenes.options`).

A shorthand appends a ``(NAME, VALUE)`` pair to ``args.settings`` where it stands among
the ``--set`` options, so it takes part in the usual rules: checked against the catalogue,
later options win, and a scene file's ``[params]`` fill in only what the command line left
unset.
"""

from __future__ import annotations

import argparse

from bumpkit.i18n import tr


class _SettingShorthand(argparse.Action):
    """``--NAME VALUE`` as ``--set NAME=VALUE``."""

    def __call__(self, parser, namespace, values, option_string=None):
        settings = list(getattr(namespace, "settings", None) or [])  # never the parser's shared default
        settings.append((self.dest, values))
        namespace.settings = settings


def add_look_options(parser: argparse.ArgumentParser) -> None:
    """``--lighting``, a shorthand for ``--set lighting=...`` (the environment, background
    and camera are scene options: :mod:`bumpkit.scenes.options`)."""
    from bumpkit.techniques.lighting import LIGHTING

    group = parser.add_argument_group("lighting")
    group.add_argument("--lighting", dest="lighting", choices=list(LIGHTING.options), action=_SettingShorthand,
                       default=argparse.SUPPRESS,
                       help="the lighting core: blinn-phong (the lecture's; presets' default) or pbr (glTF 2.0's BRDF; "
                            "glTF models' default); the same as --set lighting=...")


def warn_if_empty(image, scene, path) -> None:
    """One line on stderr when nothing of the scene is in the picture (clear-colour
    background only: an environment behind covers every pixel)."""
    import sys

    from bumpkit.scenes.framing import covered_share

    if scene.background == "color" and covered_share(image) == 0.0:
        said = tr("warning: {path}: nothing covers the picture: the model is outside the view or seen from behind "
                  "(single-sided); try --view AZIMUTH,ELEVATION or --distance", path=path)
        print(f"bumpkit: {said}", file=sys.stderr)


def warn_lambert_on_metal(built) -> None:
    """One line on stderr when a technique that shades with Lambert's share alone (Dot3)
    draws a metal under the glTF core: a metal has no diffuse colour, so it draws black."""
    import sys

    tech = built.technique
    if built.model is None or not tech.lambert_only:
        return
    values = built.binding.values
    lighting = values.get("lighting", tech.parameter("lighting").default)
    metallic = float(values.get("metallic", tech.parameter("metallic").default))
    if lighting == "pbr" and metallic > 0.0:
        said = tr("note: {model}: {technique} shades with the diffuse term alone, and under the glTF core a metal "
                  "(metallic {metallic}) reflects no diffuse light, so its metal parts draw black; --lighting blinn-phong "
                  "lights the base colour instead", model=built.model, technique=tech.name, metallic=f"{metallic:g}")
        print(f"bumpkit: {said}", file=sys.stderr)
