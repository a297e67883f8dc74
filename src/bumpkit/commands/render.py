"""``bumpkit render``: one frame of a preset to a picture (PNG, JPEG, WebP, TIFF), or an animation to MP4 / GIF."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bumpkit.commands.look_options import add_look_options, warn_if_empty, warn_lambert_on_metal
from bumpkit.commands.option_rules import excludes, needs
from bumpkit.commands.outputs import add_force_option, check_outputs, save_picture
from bumpkit.commands.scene_options import (
    add_scene_options, build_request, check_inputs, print_listing, scene_request, warn_missing_alpha,
    warn_y_convention,
)
from bumpkit.i18n import N_, Text, tr
from bumpkit.io.output_names import add_output_option


def register(sub) -> None:
    from bumpkit.cli import frame_rate, parse_size

    p = sub.add_parser("render", help="render one frame of a preset to a picture (or an animation)",
                       description="Render one frame of a preset (default ggsample09-bump) to a picture (PNG, WebP and TIFF keep alpha; the background is the clear colour (1, 1, 1, 0)), or with --animate one animation cycle to MP4 or GIF.")
    add_scene_options(p, "render")
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    add_output_option(p, "-o", "--output", kinds=("picture",), default=None, metavar="OUT",
                   help="output picture, format by extension: .png, .jpg/.jpeg (over the clear colour), .webp, .tif/.tiff "
                        "(default: <preset>.png)")
    add_output_option(p, "--animate", kinds=("animation",), default=None, metavar="OUT.mp4|OUT.gif", help="write one animation cycle instead of a frame")
    p.add_argument("--fps", type=frame_rate, default=None, help="animation frame rate (default 30)")
    needs(p, "--fps", "--animate", Text(N_("a picture has no frame rate")))
    for option in ("-o", "--time", "--seconds"):
        excludes(p, option, "--animate", Text(N_("the animation is the output")) if option == "-o"
                 else Text(N_("an animation shows the whole cycle from 0")))
    add_force_option(p)
    add_look_options(p)
    p.set_defaults(run=run)


FPS_DEFAULT = 30.0
"""An animation's frame rate unless --fps says."""


def run(args: argparse.Namespace) -> int:
    if print_listing(args):
        return 0
    from bumpkit.animation import animation_format
    from bumpkit.io import picture_format
    from bumpkit.render import Renderer

    # every choice is checked first (a preset's --set too; a model's against the techniques
    # its materials are drawn with, once it is read), then the files, then the outputs
    req = scene_request(args)
    check_inputs(args)
    if req.model is None:
        warn_missing_alpha(args, req.technique.name)
        warn_y_convention(args, req.technique.name, req.params)
    if args.animate is not None:
        animation_format(args.animate, size=args.size)
    elif args.output is not None:
        picture_format(args.output)
    protect = req.input_files
    check_outputs([args.animate if args.animate is not None else args.output], force=args.force, protect=protect)
    with Renderer(size=args.size) as renderer:  # early: no OpenGL should fail before any work
        built = build_request(req, aspect=args.size[0] / args.size[1])
        pose = built.pose_note(playing=args.animate is not None)
        for note in (*built.notes, *([pose] if pose else [])):  # the loader's (extensions not drawn), the pose
            said = tr("note: {file}: {note}", file=built.model.name, note=note)
            print(f"bumpkit: {said}", file=sys.stderr)
        if args.animate is not None:
            from bumpkit.commands.turntable import write_animation


            clip = {"scene_at": built.scene_at, "seconds": built.clip_seconds} if built.poser is not None else {}
            path = write_animation(renderer, built.scene, built.binding, args.animate, fps=args.fps or FPS_DEFAULT,
                                   protect=protect, **clip)
            print(path)
            return 0
        from bumpkit.commands.scene_options import usage_errors
        from bumpkit.scenes.applies import check_clock

        with usage_errors():
            check_clock(built, req, renderer)
        output = args.output or Path(f"{built.name}.png")
        image = built.render(renderer)
    if built.model is not None:
        warn_if_empty(image, built.scene, built.model)
        warn_lambert_on_metal(built)
    save_picture(output, image, background=built.scene.clear_color, protect=protect)
    print(output)
    return 0
