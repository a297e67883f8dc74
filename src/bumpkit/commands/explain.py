"""``bumpkit explain TECHNIQUE --pixel X,Y -o DIR``: what a technique computes at one pixel
of its frame, read back from the GPU (:mod:`bumpkit.explain`), as figures and JSON."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from bumpkit.io.output_names import add_output_option
from bumpkit.i18n import N_, shown, Text, tr


HELP = N_("what a technique computes at one pixel: tangent frame, lighting terms, the march (figures, JSON)")


def parse_pixel(text: str) -> tuple[int, int]:
    """``X,Y`` -> (x, y): whole numbers >= 0, x from the left, y from the top."""
    try:
        x, y = (int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("pixel {text} is not X,Y, e.g. 320,240"), text=repr(text)))) from None
    if x < 0 or y < 0:
        raise argparse.ArgumentTypeError(shown(Text(N_("pixel {text}: x and y count from 0"), text=repr(text))))
    return x, y


def register(sub) -> None:
    from bumpkit.cli import parse_size
    from bumpkit.commands.scene_options import add_scene_options

    p = sub.add_parser("explain", help=HELP,
                       description="Draw a technique's frame, then its own shader with output=explain, and write what "
                                   "it computed at one pixel into DIR: explain.json (every number), frame.png (the "
                                   "pixel ringed), shading.png (the tangent frame, L, V, H in eye and tangent space, "
                                   "the normal-map texel and its decode, the Blinn-Phong terms), for the parallax "
                                   "family march.png (the height field's cross-section along the view ray with every "
                                   "sample, the hit against the true intersection, the shadow ray), and heat maps of "
                                   "the whole frame (lookups, texture fetches, hit error per pixel). The files in DIR "
                                   "are the command's own: a second run replaces them.")
    p.add_argument("technique", metavar="TECHNIQUE", help="the technique to explain (one with output=explain: the bump "
                                                          "and parallax families)")
    p.add_argument("--pixel", type=parse_pixel, required=True, metavar="X,Y",
                   help="the pixel, x from the left and y from the top of the frame (as in the written PNG)")
    add_output_option(p, "-o", "--output", kinds=("folder",), required=True, metavar="DIR", help="folder for the explanation's files")
    add_scene_options(p, "explain", default_preset=None)  # the technique's own preset: default_preset()
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    p.add_argument("--no-heat-maps", dest="heat_maps", action="store_false",
                   help="skip the per-frame heat maps (the fetch count and the ray trace of every pixel)")
    p.set_defaults(run=run)


def default_preset(technique: str) -> str:
    """The technique's first preset, else the first of its family's, else ggsample09's scene."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    family = CATALOGUE[technique].family
    own = [p.name for p in PRESETS.values() if p.technique == technique]
    kin = [p.name for p in PRESETS.values() if CATALOGUE[p.technique].family == family]
    from bumpkit.scenes.options import DEFAULT_PRESET

    return (own + kin + [DEFAULT_PRESET])[0]


def _folder(path: Path) -> Path:
    from bumpkit.io.folders import prepare_output_folder

    return prepare_output_folder(path, "the explanation")


def _scene_request(args, technique):
    from bumpkit.commands.scene_options import scene_request

    return scene_request(args, technique=technique.name, default_preset=default_preset(technique.name))


def _scene_and_params(args, req, technique, renderer):
    from bumpkit.commands.scene_options import build_request, usage_errors
    from bumpkit.scenes import checked_settings
    from bumpkit.scenes.applies import check_clock

    built = build_request(req, aspect=args.size[0] / args.size[1])
    params = built.params
    if built.model is None:
        # the preset's values that the explained technique has (a kin preset's too), then
        # the scene file's and the command line's
        names = {p.name for p in technique.all_parameters()}
        params = {k: v for k, v in req.preset.params.items() if k in names}
        with usage_errors():
            params.update(checked_settings(technique, req.settings, file_params=req.file_settings,
                                           scene_file=req.scene_file))
    technique.bind(params)  # unknown names and out-of-range values fail before any drawing
    with usage_errors():
        check_clock(replace(built, technique=technique, params=params), req, renderer)
    return built.scene, params, built.phase


def run(args: argparse.Namespace) -> int:
    from bumpkit.commands.outputs import check_outputs
    from bumpkit.commands.scene_options import check_inputs, input_paths
    from bumpkit.errors import InputError
    from bumpkit.explain import explain, explainable_names, write_report
    from bumpkit.explain.heat_figure import FILES
    from bumpkit.explain.report import FRAME_FILE, JSON_FILE, MARCH_FILE, SHADING_FILE, check_pixel
    from bumpkit.render import Renderer
    from bumpkit.techniques import get_technique
    from bumpkit.techniques.outputs import explains

    technique = get_technique(args.technique)
    if not explains(technique):
        raise InputError(Text(N_("technique {name} has no explain output; explain one of: {names}"), name=technique.name, names=', '.join(explainable_names())))
    req = _scene_request(args, technique)
    check_pixel(args.pixel, args.size)
    check_inputs(args)
    protect = input_paths(args) + ([args.scene_file] if args.scene_file is not None else [])
    own = [args.output / name for name in (JSON_FILE, FRAME_FILE, SHADING_FILE, MARCH_FILE, *FILES.values())]
    check_outputs(own=own, protect=protect)
    with Renderer(size=args.size) as renderer:  # early: no OpenGL should fail before any work
        scene, params, phase = _scene_and_params(args, req, technique, renderer)
        report = explain(renderer, scene, technique, params, phase, args.pixel, heat_maps=args.heat_maps)
        folder = _folder(args.output)
        written = write_report(report, folder, protect=protect)
    for stale in set(own) - set(written):  # the command's own files from an earlier run
        if stale.is_file():
            stale.unlink()
    print(summary(report.data))
    for note in report.data["notes"]:
        print(tr("note: {note}", note=note))
    print(tr("wrote {count} files into {output}: {names}", count=len(written), output=args.output, names=', '.join(p.name for p in written)))
    return 0


def summary(data: dict) -> str:
    """One line: what the pixel shows and how the terms add up, and the march's result."""
    x, y = data["pixel"]
    picture = data["picture"]
    line = (f"{data['technique']} at {x},{y}: pixel {tuple(picture['rgba8'])}, ambient + diffuse + specular within "
            f"{picture['terms_sum_difference_levels']}/255 of it")
    march = data.get("march")
    if march and march["samples"]:
        u, v = march["hit"]["uv"]
        line += f"; hit ({u:.4f}, {v:.4f}) after {len(march['samples'])} samples"
        if march["truth"] is not None:
            line += f", {march['truth']['hit_error_texels']:.3f} texels from the true intersection"
    return line
