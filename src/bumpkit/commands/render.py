"""``bumpkit render``: one frame of a preset to a PNG."""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.commands.scene_options import add_map_options, build_scene, input_paths


def register(sub) -> None:
    from bumpkit.cli import non_negative_time, parse_param, parse_size

    p = sub.add_parser("render", help="render one frame of a preset to PNG", description="Render one frame of a preset (default ggsample09-bump) to a PNG (RGBA; the background is the clear colour (1, 1, 1, 0)).")
    p.add_argument("--preset", default="ggsample09-bump", help="preset name (see --list-presets)")
    p.add_argument("--list-presets", action="store_true", help="list the presets and exit")
    when = p.add_mutually_exclusive_group()
    when.add_argument("--time", type=non_negative_time, default=None, metavar="T",
                      help="ggsample09's t: the fraction of the 5 s cycle, two turns per cycle (0.5 = one full turn, same picture as 0; default 0)")
    when.add_argument("--seconds", type=non_negative_time, default=None, help="the time in seconds instead (t = fmod(seconds, 5) / 5)")
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    p.add_argument("--param", type=parse_param, action="append", default=[], metavar="NAME=VALUE", help="set a technique parameter (repeatable)")
    p.add_argument("-o", "--output", type=Path, default=None, help="output PNG (default: <preset>.png)")
    add_map_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from bumpkit.presets import PRESETS, get_preset

    if args.list_presets:
        width = max(len(name) for name in PRESETS)
        for preset in PRESETS.values():
            print(f"{preset.name:<{width}}  {preset.description}")
        return 0
    from bumpkit.cli import require_file
    from bumpkit.io import write_png
    from bumpkit.render import Renderer

    preset = get_preset(args.preset)
    for path, what in ((args.color, "colour map"), (args.height, "height map")):
        require_file(path, what)
    output = args.output or Path(f"{preset.name}.png")
    renderer = Renderer(size=args.size)  # first: no OpenGL should fail before any work
    scene = build_scene(args, preset.material)
    params = {**preset.params, **dict(args.param)}
    phase = scene.phase_at(args.seconds) if args.seconds is not None else (args.time or 0.0)
    image = renderer.render(scene, preset.technique, phase, params)
    write_png(output, image, protect=input_paths(args))
    print(output)
    return 0
