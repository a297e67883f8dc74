"""Options shared by the commands that draw a scene (render, compare, demo, view, explain):
argparse's side of :mod:`bumpkit.scenes`, which assembles the scene.

The options are made from the scene options' declaration
(:data:`bumpkit.scenes.options.SCENE_OPTIONS`: flag, check, help, the commands that take
each): :func:`add_scene_options` adds a command's, :func:`scene_request` hands them to
:func:`bumpkit.scenes.request` as keywords, and a parameter value it refuses becomes a
usage error (exit status 2).
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit.i18n import N_, Text, tr, translate
from bumpkit.scenes.options import DEFAULT_PRESET, GROUPS, OPTIONS, options_of

if TYPE_CHECKING:  # the CLI's parser must not import numpy: scenes are built in run()
    from bumpkit.scenes import Built, SceneRequest


def parse_setting(text: str) -> tuple[str, str]:
    """``NAME=VALUE``; the value is checked against the parameter's range later."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(tr("setting {text} is not NAME=VALUE", text=repr(text)))
    return name.strip(), value.strip()


def _option_type(option, primitives: bool):
    """argparse's ``type`` for a scene option: its check (a refused value is argparse's
    usage error, with the check's words)."""
    from bumpkit.cli import option_type

    if option.kind == "settings" and option.each:  # each KIND=FILE checked as it comes (its own words)
        return option_type(lambda text: option.parse(text)[0], option.name)
    if option.kind == "settings":
        return parse_setting  # NAME=VALUE text; the pairs are checked by the option in the request
    if option.choices:
        # the word as given, so that argparse's choices (shell completion offers them) hold it;
        # the request makes it the option's value
        def word(text: str) -> str:
            option.parse(text)
            return text

        return option_type(word, option.name)
    return option_type(lambda text: option.parse(text, primitives=primitives), option.name)


def add_scene_option(parser, option, *, primitives: bool = False) -> argparse.Action:
    """One scene option (:class:`~bumpkit.scenes.options.SceneOption`) as argparse's."""
    if option.kind == "flag":
        return parser.add_argument(*option.all_flags, dest=option.argument, action="store_true", help=option.help)
    extra = {"action": "append", "default": []} if option.kind == "settings" else {"default": None}
    if option.choices:
        extra["choices"] = option.choices
    return parser.add_argument(*option.all_flags, dest=option.argument, type=_option_type(option, primitives),
                               metavar=option.metavar, help=option.help, **extra)


def add_scene_options(parser: argparse.ArgumentParser, command: str, *, primitives: bool = False,
                      default_preset: str | None = DEFAULT_PRESET) -> None:
    """The scene options ``bumpkit COMMAND`` takes (:func:`bumpkit.scenes.options.options_of`),
    by group; ``primitives``: ``--mesh`` takes ``primitive:NAME`` (the viewer's);
    ``default_preset``: the preset when none is named (None: the command says later)."""
    taken = options_of(command)
    parser.set_defaults(scene_options=tuple(o.name for o in taken), mesh_primitives=primitives,
                        default_preset=default_preset)
    for title in GROUPS:
        members = [o for o in taken if o.group == title]
        if not members:
            continue
        group = parser.add_mutually_exclusive_group() if members[0].exclusive else parser.add_argument_group(title)
        for option in members:
            add_scene_option(group, option, primitives=primitives)
        if title == "technique" and any(o.name == "technique" for o in members):
            group.add_argument("--list-presets", action="store_true", help="list the presets and exit")
            group.add_argument("--list-techniques", action="store_true",
                               help="list the techniques with their lecture sections and exit")


def add_external_files_option(parser: argparse.ArgumentParser) -> None:
    """``--allow-external-files`` alone, for a command that loads model files but draws no scene."""
    add_scene_option(parser, OPTIONS["allow_external_files"])


def print_listing(args) -> bool:
    """Handle --list-presets / --list-techniques; True when something was printed."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    if getattr(args, "list_presets", False):
        width = max(len(name) for name in PRESETS)
        for preset in PRESETS.values():
            print(f"{preset.name:<{width}}  {translate(preset.description)}")
        return True
    if getattr(args, "list_techniques", False):
        width = max(len(name) for name in CATALOGUE)
        for t in CATALOGUE.values():
            print(f"{t.name:<{width}}  {t.section:<16}  {translate(t.title)}")
        return True
    return False


def input_paths(args) -> list[Path]:
    short = [p for p in (args.color, args.height, getattr(args, "normal", None)) if p is not None]
    return short + [Path(p) for _, p in getattr(args, "map_files", None) or ()]


def check_inputs(args) -> None:
    from bumpkit.scenes.maps import check_map_files

    check_map_files(color=args.color, height=args.height, normal=getattr(args, "normal", None),
                    files=dict(getattr(args, "map_files", None) or ()))


@contextlib.contextmanager
def usage_errors():
    """A parameter value from the command line that its technique refuses is a usage error
    (exit status 2), as argparse's own; a scene file's stays an input error (1)."""
    from bumpkit.errors import UsageError, message
    from bumpkit.scenes import ParameterError

    try:
        yield
    except ParameterError as err:
        raise UsageError(message(err)) from None


def scene_request(args, *, stage_command: str | None = None, **overrides) -> SceneRequest:
    """:func:`bumpkit.scenes.request` with the command's scene options
    (:func:`add_scene_options`); ``overrides`` replace single keywords (compare's sides,
    demo's fixed scene). ``stage_command``: the command draws on the built-in stages only
    (:func:`stage_only`), checked first."""
    from bumpkit.scenes import request

    if stage_command is not None and getattr(args, "mesh", None) is not None:
        _refuse_non_stage(str(args.mesh), stage_command)
    choices = {name: getattr(args, OPTIONS[name].argument) for name in getattr(args, "scene_options", ())}
    choices.update(overrides)
    if args.default_preset is not None:
        choices.setdefault("default_preset", args.default_preset)
    choices.setdefault("primitives", args.mesh_primitives)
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
        raise InputError(Text(N_("{mesh}: bumpkit {command} draws on a built-in stage ({stages}); draw a model with: "
                                 "bumpkit render --mesh {mesh} --technique NAME"),
                              mesh=mesh, command=command, stages=', '.join(STAGES)))


def build_request(req: SceneRequest, *, aspect: float = 4.0 / 3.0) -> Built:
    """:meth:`SceneRequest.build`, a refused ``--set`` a usage error."""
    with usage_errors():
        return req.build(aspect=aspect)


def warn_missing_alpha(args, technique_name: str) -> None:
    """A colour map without alpha is opaque (alpha 1): say so when the technique cuts out
    or blends by alpha, since nothing will be cut or blended (the documented fallback)."""
    import sys

    from bumpkit.io.map_files import read_map_pixels
    from bumpkit.techniques import get_technique
    from bumpkit.techniques.chunks import ALPHA_CUTOUT

    if args.color is None:
        return
    tech = get_technique(technique_name)
    if tech.blend == "opaque" and ALPHA_CUTOUT not in tech.chunks:
        return
    if read_map_pixels(args.color).shape[2] in (1, 3):
        said = tr("note: {path} has no alpha channel; it is read as opaque (alpha 1), so {technique} cuts out or "
                  "blends nothing", path=args.color, technique=technique_name)
        print(f"bumpkit: {said}", file=sys.stderr)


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
        said = tr("note: {path}: {evidence}, but it is read with normal_y={declared}; if the relief looks lit from the "
                  "wrong side, add --set normal_y={convention}", path=path, evidence=evidence.describe(), declared=declared,
                  convention=evidence.convention)
        print(f"bumpkit: {said}", file=sys.stderr)
