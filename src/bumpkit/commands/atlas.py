"""``bumpkit atlas -o DIR``: every surface-detail technique against the truly displaced
surface on a plane and the sphere at three view angles (:mod:`bumpkit.atlas`)."""

from __future__ import annotations

import argparse
from dataclasses import replace

from bumpkit.errors import InputError
from bumpkit.io.output_names import add_output_option, path_argument
from bumpkit.i18n import N_, shown, Text, tr


MATERIALS = ("bricks", "cobblestones")
MAX_TEXELS = 384


def _texels(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("texels {text} is not a whole number"), text=repr(text)))) from None
    if not 16 <= value <= MAX_TEXELS:
        raise argparse.ArgumentTypeError(shown(Text(N_("texels {text} must be 16..{max_texels} (the truth mesh grows "
                                                   "with its square)"), text=repr(text), max_texels=MAX_TEXELS)))
    return value


def register(sub) -> None:
    from bumpkit.cli import height_scale, parse_size, technique_names

    p = sub.add_parser("atlas", help="every surface-detail technique against the truly displaced surface: pictures, "
                                     "PSNR/SSIM, cost",
                       description="Draw every bump, parallax and displacement technique on a plane and on the sphere at "
                                   "three view angles next to the ground truth (the height field as a finely tessellated, "
                                   "displaced mesh, same lighting); measure PSNR, SSIM, ms per frame and texture fetches; "
                                   "write a contact sheet, a quality-against-cost chart, an HTML page and JSON into DIR.")
    add_output_option(p, "-o", "--output", kinds=("folder",), required=True, metavar="DIR", help="folder for the atlas's files")
    p.add_argument("--size", type=parse_size, default=(240, 180), metavar="WxH", help="pixels per view (default 240x180)")
    p.add_argument("--cost-size", type=parse_size, default=(640, 480), metavar="WxH",
                   help="frame size the cost is timed at (default 640x480)")
    p.add_argument("--material", choices=MATERIALS, default="bricks", help="built-in tileable material (default bricks)")
    p.add_argument("--texels", type=_texels, default=192, help="side of the built-in maps in texels (default 192)")
    p.add_argument("--height", type=path_argument, metavar="IMG", help="a tileable height map instead of the material's")
    p.add_argument("--color", type=path_argument, metavar="IMG", help="a tileable colour map instead of the material's")
    p.add_argument("--height-scale", type=height_scale, default=0.05, help="relief depth in texture units (default 0.05)")
    p.add_argument("--techniques", type=technique_names, default=None, metavar="A,B,...",
                   help="only these rows (technique names or row labels)")
    p.add_argument("--chart", choices=("auto", "matplotlib", "pillow"), default="auto",
                   help="how to draw the chart (auto: matplotlib when installed)")
    p.add_argument("--quick", action="store_true", help="fewer timed frames (for CI); the same pictures and measures")
    p.set_defaults(run=run)


def _surface(args):
    from bumpkit.atlas import surface
    from bumpkit.cli import require_file
    from bumpkit.io.map_files import read_color_map, read_height_map

    for path, what in ((args.color, "colour map"), (args.height, "height map")):
        require_file(path, what)
    if args.material == "bricks":
        from bumpkit.assets.bricks import bricks

        base = bricks(width=args.texels, height=args.texels)
    else:
        from bumpkit.assets.cobblestones import cobblestones

        base = cobblestones(size=args.texels)
    color = read_color_map(args.color) if args.color is not None else base.color
    height = read_height_map(args.height, unit=True) if args.height is not None else base.height
    if height.shape[0] != height.shape[1]:
        raise InputError(Text(N_("{height}: {shape}x{shape2} texels; the atlas needs a square height map (one "
                                   "height scale and one normal-map slope for both axes)"), height=args.height, shape=height.shape[1], shape2=height.shape[0]))
    if height.shape[0] < 16:
        raise InputError(Text(N_("{height}: the atlas needs a height map of at least 16 x 16 texels"), height=args.height))
    if max(height.shape) > MAX_TEXELS:
        raise InputError(Text(N_("{height}: {shape}x{shape2} texels; at most {max_texels} a side (the truth "
                                   "sphere has 2 x 2 vertices per texel of a map repeated 4 x 2 times)"), height=args.height, shape=height.shape[1], shape2=height.shape[0], max_texels=MAX_TEXELS))
    name = args.height.name if args.height is not None else args.material
    return surface(color, height, args.height_scale, name=name)


def options_from_args(args):
    from bumpkit.atlas import AtlasOptions, select

    options = AtlasOptions(size=args.size, cost_size=args.cost_size, entries=select(args.techniques))
    if args.quick:
        options = replace(options, cost=replace(options.cost, frames=3, warmup=1, min_frames=1, budget_s=0.1))
    return options


def _print_summary(console, report: dict, paths: dict) -> None:
    from rich.table import Table

    s = report["settings"]
    table = Table(title=f"atlas: {s['material']}, height scale {s['height_scale']:g}, {s['size']} views, "
                        f"cost at {s['cost_size']} ({s['clock']} clock)")
    for col in ("technique", "RMSE", "PSNR dB", "SSIM", "ms", "fetches/px", "plane RMSE", "sphere interior", "silhouette"):
        table.add_column(col, justify="left" if col == "technique" else "right")
    for row in sorted(report["entries"], key=lambda r: r["summary"]["ms"]):
        m = row["summary"]
        by = row["by_mesh"]
        plane = f"{by['plane']['rmse']:.2f}{' *' if by['plane']['pareto'] else ''}" if "plane" in by else "-"
        sphere = f"{by['sphere']['rmse']:.2f}{' *' if by['sphere']['pareto'] else ''}" if "sphere" in by else "-"
        silhouette = f"{100 * by['sphere']['silhouette_share']:.1f} %" if "sphere" in by else "-"
        table.add_row(row["label"], f"{m['rmse']:.2f}", "inf" if m["psnr_db"] is None else f"{m['psnr_db']:.1f}",
                      f"{m['ssim']:.3f}", f"{m['ms']:.2f}", f"{m['fetches_per_pixel']:.1f}", plane, sphere, silhouette)
    console.print(table)
    console.print(tr("per-mesh RMSE pools that mesh's views (* on its Pareto front); on the sphere the interior, "
                     "the silhouette term apart"))
    checks = ", ".join(f"{c['view']} {c['psnr_db']:.1f} dB" for c in report["truth"]["tracer_check"] if c["psnr_db"])
    if checks:
        console.print(tr("ground truth against the ray tracer (plane): {checks}", checks=checks))
    console.print(tr("wrote {page} ({sheet}, {chart} via {backend}, {data})", page=paths['html'],
                     sheet=paths['contact_sheet'].name, chart=paths['chart'].name,
                     backend=report['files']['chart_backend'], data=paths['json'].name))


def run(args: argparse.Namespace) -> int:
    from bumpkit.errors import require_extra

    require_extra("numba", "atlas", Text(N_("bumpkit atlas (its ray tracer)")))
    from rich.console import Console

    from bumpkit.atlas import build_atlas, write_atlas
    from bumpkit.commands.progress import progress_bar
    from bumpkit.atlas.output import prepare_folder
    from bumpkit.render import Renderer

    options = options_from_args(args)
    surface = _surface(args)
    prepare_folder(args.output)  # a bad folder fails before minutes of drawing
    console = Console() if Console().is_terminal else Console(width=140)
    with Renderer(size=options.size) as renderer:
        with progress_bar(console, elapsed=True) as bar:
            total = options.steps()
            task = bar.add_task(tr("atlas"), total=total)
            done = [0]

            def progress(message: str, steps: int = 1) -> None:
                bar.update(task, completed=min(done[0], total), description=tr("atlas: {message}", message=message))
                done[0] += steps

            atlas = build_atlas(renderer, surface, options, progress=progress)
            bar.update(task, completed=total)
    protect = [p for p in (args.color, args.height) if p is not None]
    paths = write_atlas(atlas, args.output, chart_backend=args.chart, protect=protect)
    _print_summary(console, atlas.report, paths)
    return 0
