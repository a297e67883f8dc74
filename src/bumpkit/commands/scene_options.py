"""Options shared by the commands that draw a scene (render, compare, demo, view, explain):
argparse's side of :mod:`bumpkit.scenes`, which assembles the scene.

A picture is chosen by a preset (technique + built-in material + stage + parameters),
which ``--technique``, ``--material``, ``--mesh``, ``--color`` / ``--height`` and
``--set NAME=VALUE`` override piece by piece; :func:`scene_request` hands the options to
:func:`bumpkit.scenes.request` as keywords, and a parameter value it refuses becomes a usage
error (exit status 2).
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit.io.output_names import path_argument
from bumpkit.validation import DEFAULT_NZ, MODEL_SUFFIXES, NORMAL_FORMATS


if TYPE_CHECKING:  # the CLI's parser must not import numpy: scenes are built in run()
    from bumpkit.scenes import Built, SceneRequest


def parse_setting(text: str) -> tuple[str, str]:
    """``NAME=VALUE``; the value is checked against the parameter's range later."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"setting {text!r} is not NAME=VALUE")
    return name.strip(), value.strip()


def mesh_option(text: str, *, primitives: bool = False) -> str:
    """``--mesh``: a built-in stage, a model file (by suffix), or with ``primitives`` a
    ``primitive:NAME`` (the viewer's); the file itself is checked when it is read."""
    from bumpkit.scenes.choices import mesh_name

    return mesh_name(text, primitives=primitives)


def add_map_options(parser: argparse.ArgumentParser, *, primitives: bool = False) -> None:
    from bumpkit.cli import material_name, normal_format, nz_value, option_type
    from bumpkit.scenes.names import MATERIAL_NAMES, STAGE_NAMES

    parser.set_defaults(mesh_primitives=primitives)
    group = parser.add_argument_group("maps and mesh")
    group.add_argument("--color", type=path_argument, metavar="IMG", help="colour map (PNG/TGA/JPEG) instead of the material's")
    group.add_argument("--height", type=path_argument, metavar="IMG",
                       help="height map instead of the material's; a colour image is read as its luminance (Rec. 709) unless R = G = B")
    group.add_argument("--normal", type=path_argument, metavar="IMG",
                       help="tangent-space normal map (0.5 n + 0.5, +Y up) instead of the one made from the height map")
    group.add_argument("--material", type=material_name, default=None, metavar="NAME", help=f"built-in maps: {', '.join(MATERIAL_NAMES)} (on a model file: its first mesh's colour, height and normal maps)")
    group.add_argument("--mesh", type=option_type(lambda text: mesh_option(text, primitives=primitives), "mesh"),
                       default=None, metavar="STAGE|FILE",
                       help=f"built-in stage ({', '.join(STAGE_NAMES)}) or a model file ({', '.join(MODEL_SUFFIXES)}) framed by the camera")
    group.add_argument("--nz", type=nz_value, default=None,
                       help=f"z share of the normal made from the height map (default {DEFAULT_NZ:g}, as ggsample09)")
    group.add_argument("--normal-format", type=normal_format, default=None, metavar="|".join(NORMAL_FORMATS),
                       help="internal format of the normal map texture (default: the preset's, rgba8)")


def add_external_files_option(parser: argparse.ArgumentParser) -> None:
    """``--allow-external-files``, for the commands that load model files."""
    parser.add_argument("--allow-external-files", action="store_true",
                        help="let a model read buffers, textures and material libraries outside its own folder "
                             "(../ paths, absolute paths, links pointing out); refused by default")


def add_technique_options(parser: argparse.ArgumentParser, *, default_preset: str = "ggsample09-bump") -> None:
    from bumpkit.cli import preset_name, technique_name

    parser.set_defaults(default_preset=default_preset)
    group = parser.add_argument_group("technique")
    group.add_argument("--preset", type=preset_name, default=default_preset, help=f"preset name (default {default_preset}; see --list-presets)")
    group.add_argument("--technique", type=technique_name, default=None, help="technique instead of the preset's (see --list-techniques)")
    group.add_argument("--set", "--param", dest="settings", type=parse_setting, action="append", default=[], metavar="NAME=VALUE",
                       help="set a parameter (repeatable); vectors as comma lists, e.g. --set light_eye=0,0,1")
    group.add_argument("--scene", type=path_argument, default=None, metavar="FILE.toml",
                       help="a scene file: preset, technique, material, mesh, and a [params] table (options given here win)")
    group.add_argument("--list-presets", action="store_true", help="list the presets and exit")
    group.add_argument("--list-techniques", action="store_true", help="list the techniques with their lecture sections and exit")


def print_listing(args) -> bool:
    """Handle --list-presets / --list-techniques; True when something was printed."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    if getattr(args, "list_presets", False):
        width = max(len(name) for name in PRESETS)
        for preset in PRESETS.values():
            print(f"{preset.name:<{width}}  {preset.description}")
        return True
    if getattr(args, "list_techniques", False):
        width = max(len(name) for name in CATALOGUE)
        for t in CATALOGUE.values():
            print(f"{t.name:<{width}}  {t.section:<16}  {t.title}")
        return True
    return False


def input_paths(args) -> list[Path]:
    return [p for p in (args.color, args.height, getattr(args, "normal", None)) if p is not None]


def check_inputs(args) -> None:
    from bumpkit.scenes.maps import check_map_files

    check_map_files(color=args.color, height=args.height, normal=getattr(args, "normal", None))


@contextlib.contextmanager
def usage_errors():
    """A parameter value from the command line that its technique refuses is a usage error
    (exit status 2), as argparse's own; a scene file's stays an input error (1)."""
    from bumpkit.errors import UsageError
    from bumpkit.scenes import ParameterError

    try:
        yield
    except ParameterError as err:
        raise UsageError(str(err)) from None


def camera_choices(args) -> dict:
    """The camera options (``--view``, ``--distance``, ``--fov``, ``--camera``) of a command
    that has them (:func:`~bumpkit.commands.look_options.add_camera_options`)."""
    if not getattr(args, "camera_options", False):
        return {}
    return {"view": args.view, "distance": args.distance, "fov": args.fov, "camera": args.camera}


def scene_request(args, *, stage_command: str | None = None, **overrides) -> SceneRequest:
    """:func:`bumpkit.scenes.request` with the command's options; ``overrides`` replace
    single keywords (compare's sides, demo's fixed scene). The preset is the scene file's
    when the command line left it at the command's default. ``stage_command``: the
    command draws on the built-in stages only (:func:`stage_only`), checked first."""
    from bumpkit.scenes import request

    if stage_command is not None and getattr(args, "mesh", None) is not None:
        _refuse_non_stage(str(args.mesh), stage_command)

    default = getattr(args, "default_preset", None)
    given = getattr(args, "preset", None)
    choices = {
        "preset": given if given != default else None, "technique": getattr(args, "technique", None),
        "material": getattr(args, "material", None), "mesh": getattr(args, "mesh", None), "color": args.color,
        "height": args.height, "normal": getattr(args, "normal", None), "nz": getattr(args, "nz", None),
        "normal_format": getattr(args, "normal_format", None), "params": list(getattr(args, "settings", [])),
        "scene_file": getattr(args, "scene", None), "time": getattr(args, "time", None),
        "seconds": getattr(args, "seconds", None), "environment": getattr(args, "environment", None),
        "background": getattr(args, "background", None),
        "allow_external_files": getattr(args, "allow_external_files", False),
        "primitives": getattr(args, "mesh_primitives", False), **camera_choices(args),
    }
    if default is not None:
        choices["default_preset"] = default
    choices.update(overrides)
    with usage_errors():
        return request(**choices)


def stage_only(req: SceneRequest, command: str) -> SceneRequest:
    """Refuse a model file for a command that draws presets on the built-in stages."""
    if req.mesh is not None:
        _refuse_non_stage(req.mesh, command)
    return req


def _refuse_non_stage(mesh: str, command: str) -> None:
    from bumpkit.errors import InputError
    from bumpkit.scenes.library import STAGES

    if mesh not in STAGES:
        raise InputError(f"{mesh}: bumpkit {command} draws on a built-in stage ({', '.join(STAGES)}); "
                         f"draw a model with: bumpkit render --mesh {mesh} --technique NAME")


def build_request(req: SceneRequest, *, aspect: float = 4.0 / 3.0) -> Built:
    """:meth:`SceneRequest.build`, a refused ``--set`` a usage error."""
    with usage_errors():
        return req.build(aspect=aspect)


ALPHA_CHUNKS = ("chunks/alpha_cutout.frag.glsl",)


def warn_missing_alpha(args, technique_name: str) -> None:
    """A colour map without alpha is opaque (alpha 1): say so when the technique cuts out
    or blends by alpha, since nothing will be cut or blended (the documented fallback)."""
    import sys

    from bumpkit.io.map_files import read_map_pixels
    from bumpkit.techniques import get_technique

    if args.color is None:
        return
    tech = get_technique(technique_name)
    if tech.blend == "opaque" and not any(c in tech.chunks for c in ALPHA_CHUNKS):
        return
    if read_map_pixels(args.color).shape[2] in (1, 3):
        print(f"bumpkit: note: {args.color} has no alpha channel; it is read as opaque (alpha 1), "
              f"so {technique_name} cuts out or blends nothing", file=sys.stderr)


def warn_y_convention(args, technique_name: str, params: dict) -> None:
    """Say so when the ``--normal`` map's slopes fit the other Y convention than the one it
    is read with (``normal_y``): the relief would be lit from the wrong side."""
    import sys

    from bumpkit.maps import guess_y_convention
    from bumpkit.scenes.maps import read_normal_file
    from bumpkit.techniques import get_technique

    path = getattr(args, "normal", None)
    if path is None:
        return
    tech = get_technique(technique_name)
    if not tech.reads_normal_map or not any(p.name == "normal_y" for p in tech.parameters):
        return
    declared = str(params.get("normal_y", tech.parameter("normal_y").default))
    evidence = guess_y_convention(read_normal_file(path)[..., :3])
    if evidence.convention is not None and evidence.convention != declared:
        print(f"bumpkit: note: {path}: {evidence.describe()}, but it is read with normal_y={declared}; "
              f"if the relief looks lit from the wrong side, add --set normal_y={evidence.convention}", file=sys.stderr)
