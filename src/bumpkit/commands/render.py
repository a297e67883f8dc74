"""``bumpkit render``: one frame of a preset to a picture (PNG, JPEG, WebP, TIFF), or an animation to MP4 / GIF."""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.commands.look_options import (
    add_look_options, apply_scene_look, apply_stage_view, environment_paths, view_request, warn_if_empty,
)
from bumpkit.commands.outputs import add_force_option, check_outputs, save_picture
from bumpkit.commands.scene_options import (
    add_external_files_option, add_map_options, add_technique_options, apply_scene_file, build_scene, check_inputs,
    input_paths, model_file, model_scene_with_settings, print_listing, resolve_technique, warn_missing_alpha,
    warn_y_convention,
)


def register(sub) -> None:
    from bumpkit.cli import frame_rate, non_negative_seconds, non_negative_time, parse_size

    p = sub.add_parser("render", help="render one frame of a preset to a picture (or an animation)",
                       description="Render one frame of a preset (default ggsample09-bump) to a picture (PNG, WebP and TIFF keep alpha; the background is the clear colour (1, 1, 1, 0)), or with --animate one animation cycle to MP4 or GIF.")
    add_technique_options(p)
    when = p.add_mutually_exclusive_group()
    when.add_argument("--time", type=non_negative_time, default=None, metavar="T",
                      help="ggsample09's t: the fraction of the 5 s cycle, two turns per cycle (0.5 = one full turn, same picture as 0; default: the preset's)")
    when.add_argument("--seconds", type=non_negative_seconds, default=None, help="the time in seconds instead (t = fmod(seconds, 5) / 5)")
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    p.add_argument("-o", "--output", type=Path, default=None, metavar="OUT",
                   help="output picture, format by extension: .png, .jpg/.jpeg (over the clear colour), .webp, .tif/.tiff "
                        "(default: <preset>.png)")
    p.add_argument("--animate", type=Path, default=None, metavar="OUT.mp4|OUT.gif", help="write one animation cycle instead of a frame")
    p.add_argument("--fps", type=frame_rate, default=30.0, help="animation frame rate (default 30)")
    add_force_option(p)
    add_map_options(p)
    add_external_files_option(p)
    add_look_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if print_listing(args):
        return 0
    from bumpkit.animation import animation_format
    from bumpkit.io import picture_format
    from bumpkit.render import Renderer
    from bumpkit.techniques import get_preset

    apply_scene_file(args)
    preset = get_preset(args.preset)
    model = model_file(args)
    # a model's --set is checked against the techniques its materials are drawn with (below)
    technique, params = resolve_technique(args, preset) if model is None else (None, {})
    check_inputs(args)
    if isinstance(technique, str):
        warn_missing_alpha(args, technique)
        warn_y_convention(args, technique, params)
    if args.animate is not None:
        animation_format(args.animate, size=args.size)
    elif args.output is not None:
        picture_format(args.output)
    check_outputs([args.animate if args.animate is not None else args.output], force=args.force,
                  protect=[*input_paths(args), *environment_paths(args)])
    renderer = Renderer(size=args.size)  # early: no OpenGL should fail before any work
    if model is not None:
        scene, technique, params = model_scene_with_settings(args, model, aspect=args.size[0] / args.size[1],
                                                             view=view_request(args))
    else:
        scene = apply_stage_view(args, build_scene(args, preset))
    scene = apply_scene_look(args, scene)
    if args.animate is not None:
        from bumpkit.commands.demo import write_animation

        path = write_animation(renderer, scene, technique, args.animate, fps=args.fps, params=params, protect=[*input_paths(args), *environment_paths(args)])
        print(path)
        return 0
    if args.seconds is not None:
        phase = scene.phase_at(args.seconds)
    else:
        phase = preset.phase if args.time is None else args.time
    output = args.output or Path(f"{model.stem if model is not None else preset.name}.png")
    image = renderer.render(scene, technique, phase, params)
    if model is not None:
        warn_if_empty(image, scene, model)
    save_picture(output, image, background=scene.clear_color, protect=[*input_paths(args), *environment_paths(args)])
    print(output)
    return 0
