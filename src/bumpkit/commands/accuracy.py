"""``bumpkit accuracy``: the parallax family against a ray-traced height field (PSNR and
hit-texel error per technique and view angle), as a table and as JSON."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from bumpkit.commands.outputs import add_force_option, check_outputs
from bumpkit.errors import InputError
from bumpkit.io.output_names import add_output_option, path_argument
from bumpkit.i18n import N_, shown, Text, tr


MAX_ANGLE = 85.0
JSON_FILE = "bumpkit-accuracy.json"
"""The default report: accuracy's own, replaced by the next run."""


def _angles(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("angles {text} are not comma-separated numbers, e.g. 0,30,60"), text=repr(text)))) from None
    if not values or any(not 0.0 <= v <= MAX_ANGLE for v in values):
        raise argparse.ArgumentTypeError(shown(Text(N_("angles {text}: each must be 0..{max_angle} degrees from the "
                                                   "normal"), text=repr(text), max_angle=format(MAX_ANGLE, "g"))))
    return values


def _layers(text: str) -> tuple[int, int]:
    try:
        low, high = (int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("layers {text} are not MIN,MAX, e.g. 8,32"), text=repr(text)))) from None
    if not 1 <= low <= high <= 256:
        raise argparse.ArgumentTypeError(shown(Text(N_("layers {text}: need 1 <= MIN <= MAX <= 256"), text=repr(text))))
    return low, high


def register(sub) -> None:
    from bumpkit.cli import height_scale, parse_size

    p = sub.add_parser("accuracy", help="parallax family against a ray-traced height field (PSNR, hit-texel error)",
                       description="Draw each parallax-family technique on a plane at several view angles and compare it "
                                   "with the truly displaced surface ray traced in numpy: PSNR of the picture and the "
                                   "distance, in texels, between the texel shown and the true hit.")
    p.add_argument("--material", default="bricks", help="built-in material whose maps are used (default bricks)")
    p.add_argument("--height", type=path_argument, metavar="IMG", help="height map image instead of the material's")
    p.add_argument("--color", type=path_argument, metavar="IMG", help="colour map image instead of the material's")
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    p.add_argument("--angles", type=_angles, default=(0.0, 30.0, 45.0, 60.0, 70.0), metavar="A,B,...",
                   help="view angles from the plane's normal, degrees (default 0,30,45,60,70)")
    p.add_argument("--height-scale", type=height_scale, default=0.05, help="relief depth in texture units (default 0.05)")
    p.add_argument("--layers", type=_layers, default=(8, 32), metavar="MIN,MAX", help="POM layer counts (default 8,32)")
    add_output_option(p, "--json", kinds=("report",), default=None, help=Text(N_("JSON report (default ./{json_file})"), json_file=JSON_FILE))
    add_force_option(p)
    p.set_defaults(run=run)


def _maps(args):
    from bumpkit.cli import require_file
    from bumpkit.io.map_files import read_color_map, read_height_map
    from bumpkit.scenes.library import material
    from bumpkit.render.scene import SurfaceMaps

    base = material(args.material)
    for path, what in ((args.color, "colour map"), (args.height, "height map")):
        require_file(path, what)
    color = read_color_map(args.color) if args.color is not None else base.color
    height = read_height_map(args.height, unit=True) if args.height is not None else base.height
    if height.shape[0] < 2 or height.shape[1] < 2:
        raise InputError(Text(N_("{height}: a height map needs at least 2 x 2 texels"), height=args.height))
    return SurfaceMaps(color=color, height=height, name=base.name, color_wrap="repeat")


def run(args: argparse.Namespace) -> int:
    from bumpkit.errors import require_extra

    require_extra("numba", "atlas", Text(N_("bumpkit accuracy (its ray tracer)")))
    from bumpkit.analysis.accuracy import format_report, measure
    from bumpkit.io import atomic_output
    from bumpkit.render import Renderer

    protect = [p for p in (args.color, args.height) if p is not None]
    check_outputs([args.json], force=args.force, protect=protect)
    path = args.json if args.json is not None else Path(JSON_FILE)
    with Renderer(size=args.size) as renderer:  # first: no OpenGL should fail before any work
        maps = _maps(args)
        report = measure(renderer, maps, angles=args.angles, height_scale=args.height_scale, layers=args.layers)
    print(format_report(report))
    with atomic_output(path, protect=protect) as tmp:
        tmp.write_text(json.dumps(report, indent=2))
    print(tr("wrote {path}", path=path))
    return 0
