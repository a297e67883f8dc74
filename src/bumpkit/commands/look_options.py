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
import math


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


def parse_view(text: str) -> tuple[float, float]:
    """``AZIMUTH,ELEVATION`` in degrees; elevation within -90..90."""
    parts = text.split(",")
    try:
        azimuth, elevation = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"view {text!r} is not AZIMUTH,ELEVATION (degrees, e.g. 30,20)") from None
    if not all(map(math.isfinite, (azimuth, elevation))) or not -90.0 <= elevation <= 90.0:
        raise argparse.ArgumentTypeError(f"view {text!r}: the elevation must be within -90..90 degrees")
    return azimuth, elevation


def _positive(kind: str, upper: float | None = None):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{kind} {text!r} is not a number") from None
        if not (math.isfinite(value) and value > 0 and (upper is None or value < upper)):
            bound = f"between 0 and {upper:g}" if upper is not None else "positive"
            raise argparse.ArgumentTypeError(f"{kind} {text!r} must be {bound}")
        return value
    return parse


def add_camera_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("camera")
    group.add_argument("--view", type=parse_view, default=None, metavar="AZIMUTH,ELEVATION",
                       help="orbit view in degrees: azimuth 0 from the front (+z), 90 from the right (+x); elevation 90 "
                            "from above (models: default 30,20, or the file's first camera)")
    group.add_argument("--distance", type=_positive("distance"), default=None,
                       help="camera distance from the model's centre (default: the nearest that shows all of it)")
    group.add_argument("--fov", type=_positive("field of view", 180.0), default=None, metavar="DEGREES",
                       help="vertical field of view (default about 28.6, ggsample09's 0.5 rad)")
    group.add_argument("--camera", type=int, default=None, metavar="N", help="the model file's camera N (0 = the first)")


def view_request(args):
    """The :class:`~bumpkit.render.framing.ViewRequest` of the camera options."""
    from bumpkit.render.framing import ViewRequest

    view = getattr(args, "view", None)
    return ViewRequest(azimuth=view[0] if view else None, elevation=view[1] if view else None,
                       distance=getattr(args, "distance", None), fov=getattr(args, "fov", None),
                       camera=getattr(args, "camera", None))


def apply_stage_view(args, scene):
    """A preset's scene with its camera moved as asked (``--camera`` needs a model file)."""
    from dataclasses import replace

    from bumpkit.errors import InputError
    from bumpkit.render.framing import orbit_camera

    request = view_request(args)
    if request.camera is not None:
        raise InputError("--camera picks a camera of a model file (--mesh MODEL.gltf)")
    return replace(scene, camera=orbit_camera(scene.camera, request)) if request.orbit else scene


def warn_if_empty(image, scene, path) -> None:
    """One line on stderr when nothing of the scene is in the picture (clear-colour
    background only: an environment behind covers every pixel)."""
    import sys

    from bumpkit.render.framing import covered_share

    if scene.background == "color" and covered_share(image) == 0.0:
        print(f"bumpkit: warning: {path}: nothing covers the picture: the model is outside the view or seen from "
              "behind (single-sided); try --view AZIMUTH,ELEVATION or --distance", file=sys.stderr)
