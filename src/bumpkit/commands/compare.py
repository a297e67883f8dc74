"""``bumpkit compare``: the lecture's "without / with" layout for any two presets or
settings, side by side with a caption over each."""

from __future__ import annotations

from pathlib import Path

from bumpkit.commands.outputs import add_force_option, check_outputs, save_picture
from bumpkit.commands.scene_options import (
    add_scene_options, build_request, check_inputs, input_paths, parse_setting, scene_request,
)
from bumpkit.io.output_names import add_output_option
from bumpkit.i18n import N_, Text, tr


def register(sub) -> None:
    from bumpkit.cli import non_negative_time, parse_size, preset_name

    p = sub.add_parser("compare", help="render two presets (or two settings of one) side by side, labelled",
                       description="Render A and B side by side with captions. With one preset, B is the preset's own 'without' picture (its compare_with) and A is shown on the right.")
    p.add_argument("a", metavar="A", type=preset_name, help="preset name (see bumpkit render --list-presets)")
    p.add_argument("b", metavar="B", type=preset_name, nargs="?", default=None,
                   help="second preset (default: A's comparison preset; or A again with --set-b)")
    p.add_argument("--set", dest="settings", type=parse_setting, action="append", default=[], metavar="NAME=VALUE", help="a parameter for both sides")
    p.add_argument("--set-a", type=parse_setting, action="append", default=[], metavar="NAME=VALUE", help="a parameter for A only")
    p.add_argument("--set-b", type=parse_setting, action="append", default=[], metavar="NAME=VALUE", help="a parameter for B only")
    p.add_argument("--time", type=non_negative_time, default=None, metavar="T", help="ggsample09's t for both (default: A's preset phase)")
    p.add_argument("--size", type=parse_size, default=(480, 360), metavar="WxH", help="size of each picture (default 480x360)")
    add_output_option(p, "-o", "--output", kinds=("picture",), default=None, metavar="OUT",
                   help="output picture: .png, .jpg/.jpeg, .webp or .tif/.tiff (default: compare-A-B.png)")
    add_force_option(p)
    add_scene_options(p, "compare")
    p.set_defaults(run=run)


def _side(args, preset, settings):
    """One side's scene request: the preset with the maps options and its settings."""
    return scene_request(args, preset=preset.name, technique=None, params=settings, scene_file=None, time=None,
                         seconds=None, stage_command="compare")


def _label(preset, technique: str, settings) -> str:
    extra = ", ".join(f"{k}={v}" for k, v in settings)
    name = preset.name if technique == preset.technique else f"{preset.name} / {technique}"
    return f"{name} ({extra})" if extra else name


def run(args) -> int:
    from bumpkit.compose import labelled_grid
    from bumpkit.errors import InputError, UsageError
    from bumpkit.io import picture_format
    from bumpkit.render import Renderer
    from bumpkit.techniques import get_preset

    first = get_preset(args.a)
    if args.b is None and not args.set_b:
        if first.compare_with is None:
            raise InputError(Text(N_("preset {name} has no comparison preset; name B, or give --set-b"), name=first.name))
        left, right = get_preset(first.compare_with), first
        left_settings, right_settings = args.settings + args.set_b, args.settings + args.set_a
    else:
        left, right = first, get_preset(args.b) if args.b else first
        left_settings, right_settings = args.settings + args.set_a, args.settings + args.set_b
    sides = [(_side(args, left, left_settings), left_settings), (_side(args, right, right_settings), right_settings)]
    check_inputs(args)
    if args.output is not None:
        picture_format(args.output)
    check_outputs([args.output], force=args.force, protect=input_paths(args))
    images, labels = [], []
    phase = first.phase if args.time is None else args.time
    with Renderer(size=args.size) as renderer:
        built_sides = [build_request(req) for req, _ in sides]
        from bumpkit.scenes.applies import moves

        if args.time is not None and not any(moves(b.scene, b.binding, renderer) for b in built_sides):
            raise UsageError(Text(N_("time {time} (--time): nothing in either scene moves (no object turns and "
                                       "no program reads the clock), so every time draws the same pictures"), time=format(args.time, "g")))
        for (req, settings), built in zip(sides, built_sides):
            images.append(renderer.render(built.scene, built.binding, phase))
            labels.append(_label(req.preset, req.technique.name, settings))
    output = args.output or Path(f"compare-{left.name}-{right.name}.png")
    save_picture(output, labelled_grid(images, labels), protect=input_paths(args))
    print(output)
    print(difference_line(images[0], images[1]))
    return 0


def difference_line(a, b) -> str:
    """How far apart the two pictures are, over the pixels either one covers: the error of
    one method against another (e.g. Dot3's cube map against the ALU path)."""
    import numpy as np

    from bumpkit.analysis.metrics import psnr

    covered = (a[..., 3] > 0) | (b[..., 3] > 0)
    if not covered.any():
        return tr("difference: nothing drawn on either side")
    diff = np.abs(a[..., :3].astype(np.int16) - b[..., :3].astype(np.int16))[covered]
    value = psnr(a, b, covered)
    return tr("difference (A vs B, {covered} covered pixels): mean {mean}/255, max {max}/255, PSNR {psnr} dB",
              covered=int(covered.sum()), mean=f"{diff.mean():.2f}", max=int(diff.max()), psnr=f"{value:.1f}")
