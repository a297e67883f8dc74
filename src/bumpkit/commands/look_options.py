"""Options on how a scene is lit and seen (render, view): shorthands for the shared
catalogue choices (``--lighting`` is ``--set lighting=...``), the environment and
background, and the camera (``--view``, ``--distance``, ``--fov``, ``--camera``).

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


def add_look_options(parser: argparse.ArgumentParser, *, camera: bool = True) -> None:
    """The lighting, environment and (``camera``) camera options; the viewer has its own camera."""
    from bumpkit.techniques.lighting import LIGHTING

    add_scene_look_options(parser)
    if camera:
        add_camera_options(parser)
    group = parser.add_argument_group("lighting")
    group.add_argument("--lighting", dest="lighting", choices=list(LIGHTING.options), action=_SettingShorthand,
                       default=argparse.SUPPRESS,
                       help="the lighting core: blinn-phong (the lecture's; presets' default) or pbr (glTF 2.0's BRDF; "
                            "glTF models' default); the same as --set lighting=...")


def add_scene_look_options(parser: argparse.ArgumentParser) -> None:
    """``--environment`` and ``--background``: what the glTF core's image-based light is
    and what shows behind the scene (properties of the scene, not of a technique)."""
    from bumpkit.validation import BACKGROUNDS

    group = parser.add_argument_group("environment")
    group.add_argument("--environment", default=None, metavar="FILE|default|none",
                       help="the pbr core's image-based light: an equirectangular .hdr or .exr file, default (the "
                            "built-in studio) or none (the directional light only)")
    group.add_argument("--background", choices=tuple(BACKGROUNDS), default=None,
                       help="behind the scene: color (the clear colour, alpha 0; default) or env (the environment, opaque)")


def _checked(check, name: str):
    from bumpkit.cli import option_type

    return option_type(check, name)


def add_camera_options(parser: argparse.ArgumentParser) -> None:
    """``--view``, ``--distance``, ``--fov``, ``--camera``: checked as a scene file's keys
    of the same names are (:mod:`bumpkit.validation`)."""
    from bumpkit import validation

    parser.set_defaults(camera_options=True)
    group = parser.add_argument_group("camera")
    group.add_argument("--view", type=_checked(validation.view, "view"), default=None, metavar="AZIMUTH,ELEVATION",
                       help="orbit view in degrees: azimuth 0 from the front (+z), 90 from the right (+x); elevation 90 "
                            "from above (models: default 30,20, or the file's first camera)")
    group.add_argument("--distance", type=_checked(validation.distance, "distance"), default=None,
                       help="camera distance from the model's centre (default: the nearest that shows all of it)")
    group.add_argument("--fov", type=_checked(validation.field_of_view, "field of view"), default=None, metavar="DEGREES",
                       help="vertical field of view (default about 28.6, ggsample09's 0.5 rad)")
    group.add_argument("--camera", type=int, default=None, metavar="N", help="the model file's camera N (0 = the first)")


def warn_if_empty(image, scene, path) -> None:
    """One line on stderr when nothing of the scene is in the picture (clear-colour
    background only: an environment behind covers every pixel)."""
    import sys

    from bumpkit.scenes.framing import covered_share

    if scene.background == "color" and covered_share(image) == 0.0:
        print(f"bumpkit: warning: {path}: nothing covers the picture: the model is outside the view or seen from "
              "behind (single-sided); try --view AZIMUTH,ELEVATION or --distance", file=sys.stderr)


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
        print(f"bumpkit: note: {built.model}: {tech.name} shades with the diffuse term alone, and under the glTF "
              f"core a metal (metallic {metallic:g}) reflects no diffuse light, so its metal parts draw black; "
              "--lighting blinn-phong lights the base colour instead", file=sys.stderr)
