"""``bumpkit bench``: the benchmark suite (:mod:`bumpkit.bench.suite`) as tables and JSON."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from bumpkit.bench.parts import PARTS
from bumpkit.commands.outputs import add_force_option, check_outputs
from bumpkit.io.output_names import add_output_option, path_argument
from bumpkit.i18n import N_, Text, tr


JSON_FILE = "bumpkit-bench.json"
"""The default report: bench's own, replaced by the next run."""


def _sizes(text: str) -> tuple[tuple[int, int], ...]:
    from bumpkit.cli import parse_size

    return tuple(parse_size(part) for part in text.split(","))


def register(sub) -> None:
    from bumpkit.cli import positive_int, technique_names

    p = sub.add_parser("bench", help="frame time and fetches of every technique, bake and tangent throughput",
                       description="Time every catalogue technique at 640x480 and 1280x720 against plain Phong (timer "
                                   "query, wall and CPU clocks, fetches per pixel), the parallax family per layer count "
                                   "against a LearnOpenGL-style POM, a 100k-triangle glTF model with glTF's BRDF and "
                                   "image-based light against Blinn-Phong (and the environment's prefilter, cold and "
                                   "cached), map baking against the numpy reference, tangent "
                                   "generation per mesh size and render --mesh of Draco and meshopt files against the "
                                   "plain file; print tables and write JSON.")
    p.add_argument("--only", choices=PARTS, default=None, help="run one part of the suite")
    p.add_argument("--frames", type=positive_int, default=60, help="most timed frames per measurement (default 60)")
    p.add_argument("--sizes", type=_sizes, default=None, metavar="WxH,...",
                   help="frame sizes of the render parts (default 640x480,1280x720)")
    p.add_argument("--techniques", type=technique_names, default=None, metavar="A,B,...",
                   help="time only these techniques (phong, the baseline, is always timed)")
    p.add_argument("--quick", action="store_true", help="fewer repetitions (for CI); the same sizes and baselines")
    add_output_option(p, "--json", kinds=("report",), default=None, help=Text(N_("JSON report (default ./{json_file})"), json_file=JSON_FILE))
    add_output_option(p, "--gpu-report", kinds=("folder",), default=None, metavar="DIR",
                   help="for a GPU machine: every technique at 1920x1080 and 3840x2160 on the timer query and wall "
                        "clocks, written to DIR/bumpkit-gpu-report.json and .md (the README's GPU column)")
    p.add_argument("--original", default=None, metavar="CMD",
                   help="the original ggsample09 program for the start-up part: run as `CMD OUT.png` in a folder with "
                        "its files, it draws the first frame to OUT.png and exits (default $BUMPKIT_GGSAMPLE09; "
                        "without one, homework run is timed against its floor only)")
    models = p.add_argument_group("model part: render --mesh against pyrender, whole process")
    models.add_argument("--models", type=path_argument, default=None, metavar="DIR",
                        help="folder of the models to time (DamagedHelmet.glb, WaterBottle.glb, Avocado.glb, Duck.glb; "
                             "default $BUMPKIT_BENCH_MODELS; without one, a small torus made in code stands in, as in "
                             "--quick)")
    models.add_argument("--peer-venv", type=path_argument, default=None, metavar="DIR",
                        help="the venv with pyrender that runs the peer (default $BUMPKIT_PEER_VENV, else "
                             "~/.cache/bumpkit/pyrender-venv); without it bumpkit is timed alone")
    models.add_argument("--make-peer-venv", type=path_argument, nargs="?", const=True, default=None, metavar="DIR",
                        help="build that venv (pyrender 0.1.45, numpy 1.26, PyOpenGL 3.1.7, pyglet 1.5, trimesh "
                             "pinned; at DIR or the default) and exit")
    models.add_argument("--save-model-references", action="store_true",
                        help="store this run's renders as DIR/reference/NAME-480x480.png, the pictures later runs' "
                             "PSNR is measured against")
    add_force_option(p)
    p.set_defaults(run=run)


def plan_from_args(args):
    """The :class:`~bumpkit.bench.suite.SuitePlan` the options ask for."""
    from bumpkit.bench.suite import SuitePlan
    from bumpkit.techniques import get_technique

    plan = SuitePlan()
    if args.quick:
        plan = plan.quick()
    plan = replace(plan, frames=replace(plan.frames, frames=min(plan.frames.frames, args.frames)))
    if args.only:
        plan = replace(plan, parts=(args.only,))
    if getattr(args, "original", None):
        plan = replace(plan, original=args.original)
    if args.sizes:
        plan = replace(plan, render_sizes=args.sizes)
    if getattr(args, "models", None) or getattr(args, "peer_venv", None) or getattr(args, "save_model_references", False):
        plan = replace(plan, peer=replace(plan.peer, models_dir=args.models, peer_venv=args.peer_venv,
                                          save_references=args.save_model_references))
    if args.techniques:
        for name in args.techniques:
            get_technique(name)  # an unknown name fails before any work
        plan = replace(plan, techniques=args.techniques)
    if getattr(args, "gpu_report", None) is not None:
        from bumpkit.bench.gpu_report import GPU_SIZES

        plan = replace(plan, parts=("render",), render_sizes=args.sizes or GPU_SIZES)
    return plan


def _render_table(console, report: dict) -> None:
    from rich.table import Table

    render, gl = report["render"], report["gl"]
    clock = render["trusted_clock"]
    mark = "" if render["timer_queries_reliable"] else "*"
    table = Table(title=f"techniques, ms per frame ({render['scene'].split(':')[0]}), baseline {render['baseline']}")
    columns = ("size", "technique", "§", f"ms ({clock})", "min", "max", f"vs {render['baseline']}", "fetches/px", "max",
               f"GPU query{mark}", "wall", "cpu", "+read-back")
    for col in columns:
        table.add_column(col, justify="left" if col in ("size", "technique", "§") else "right")
    previous = None
    for row in render["rows"]:
        c, f = row["clocks"], row["fetches"]
        if previous is not None and row["size"] != previous:
            table.add_section()
        previous = row["size"]
        ratio = "baseline" if row["technique"] == render["baseline"] else f"{row['vs_baseline']:.2f}x"
        table.add_row(row["size"], row["technique"], row["section"], f"{row['ms']:.2f}", f"{c[clock]['min_ms']:.2f}",
                      f"{c[clock]['max_ms']:.2f}", ratio, f"{f['per_pixel_mean']:.1f}", str(f["per_pixel_max"]),
                      f"{c['gpu']['median_ms']:.2f}", f"{c['wall']['median_ms']:.2f}", f"{c['cpu']['median_ms']:.2f}",
                      f"{c['wall_readback']['median_ms']:.2f}")
    console.print(table)
    original = ", ".join(f"{s['size']} {s['original_cpp_llvmpipe_ms']:.1f} ms" for s in render["sizes"]
                         if s["original_cpp_llvmpipe_ms"])
    console.print(f"ms = median of the timed frames on the {clock} clock ({render['clocks'][clock]}); min/max on the same "
                  f"clock; wall = draw + glFinish; cpu = process CPU time; +read-back adds glReadPixels. "
                  f"fetches/px: {render['fetch_method']}."
                  + (f" The original C++ ggsample09 on 2-core llvmpipe: {original}." if original else ""))
    if not render["timer_queries_reliable"]:
        console.print(tr("* timer queries are wrong on {renderer} (a software rasteriser restarts them per tile): "
                         "trust the wall clock.", renderer=gl['renderer']))


def _bake_tables(console, bake: dict) -> None:
    from rich.table import Table

    table = Table(title="normal-map baking (normal_from_height), baseline: the numpy reference")
    for col in ("method", "size", "fast Mpx/s", "path", "numpy Mpx/s", "speed-up", "fast ms", "min", "max"):
        table.add_column(col, justify="left" if col in ("method", "size", "path") else "right")
    for row in bake["methods"]:
        f = row["fast"]
        table.add_row(row["method"], row["size"], f"{row['fast_mpx_s']:.0f}", "numba" if row["accelerated"] else "numpy",
                      f"{row['reference_mpx_s']:.0f}", f"{row['speedup']:.1f}x", f"{f['median_ms']:.1f}",
                      f"{f['min_ms']:.1f}", f"{f['max_ms']:.1f}")
    console.print(table)
    table = Table(title="ggsample09's height_to_normal, baseline: its numpy reference")
    for col in ("size", "fast Mpx/s", "path", "numpy Mpx/s", "speed-up", "fast ms", "min", "max"):
        table.add_column(col, justify="left" if col in ("size", "path") else "right")
    for row in bake["ggsample09"]:
        f = row["fast"]
        table.add_row(row["size"], f"{row['fast_mpx_s']:.0f}", "numba" if row["accelerated"] else "numpy",
                      f"{row['reference_mpx_s']:.0f}", f"{row['speedup']:.1f}x", f"{f['median_ms']:.1f}",
                      f"{f['min_ms']:.1f}", f"{f['max_ms']:.1f}")
    console.print(table)
    console.print(tr("wall clock, 8-bit random heights; the numpy reference is measured in the same run."))
    if "png" in bake:
        _png_tables(console, bake)
    if "jobs" in bake:
        from bumpkit.bench.bake_jobs import print_jobs

        print_jobs(console, bake["jobs"])


def _png_tables(console, bake: dict) -> None:
    from rich.table import Table

    png = bake["png"]
    table = Table(title=f"bake normal {png['size']} to PNG, baseline: bumpkit's earlier encoder (5 filters, zlib 6, "
                  "1 thread)")
    for col in ("encoder", "whole ms", "encode ms", "encode share", "MB"):
        table.add_column(col, justify="left" if col == "encoder" else "right")
    for name in ("fast", "small", "earlier", "pillow-1"):
        whole = png["whole"].get(name)
        table.add_row(name, f"{whole['median_ms']:.0f}" if whole else "-", f"{png['encode'][name]['median_ms']:.0f}",
                      f"{png['encode_share'][name]:.0%}" if name in png["encode_share"] else "-",
                      f"{png['bytes'][name] / 1e6:.2f}")
    console.print(table)
    console.print(tr("fast against the earlier encoder: {whole}x the whole bake, {encoding}x the encoding; pillow-1 = "
                     "Pillow compress_level 1, 8-bit only.", whole=format(png['speedup'], ".2f"), encoding=format(png['encode_speedup'], ".1f")))
    read = bake.get("png16_read")
    if read:
        fast = f"{read['fast']['median_ms']:.0f} ms (pyspng)" if read["fast"] else tr("pyspng not installed")
        speedup = f", {read['speedup']:.0f}x" if read["speedup"] else ""
        console.print(tr("read {size} RGBA16 PNG ({megabytes} MB): {fast}; baseline pypng {baseline} ms{speedup}.",
                         size=read['size'], megabytes=format(read['bytes'] / 1e6, ".1f"), fast=fast, baseline=format(read['reference']['median_ms'], ".0f"), speedup=speedup))


def _tangent_table(console, tangents: dict) -> None:
    from rich.table import Table

    table = Table(title="MikkTSpace tangents + vertex splitting (tori)")
    for col in ("triangles", "vertices in", "vertices out", "ms", "min", "max", "Mtri/s", "target"):
        table.add_column(col, justify="right")
    for row in tangents["rows"]:
        t = row["timing"]
        target = "-"
        if "target_ms" in row:
            target = f"< {row['target_ms']:.0f} ms: {'yes' if row['meets_target'] else 'NO'}"
        table.add_row(f"{row['triangles']:,}", f"{row['vertices_in']:,}", f"{row['vertices_out']:,}", f"{t['median_ms']:.1f}",
                      f"{t['min_ms']:.1f}", f"{t['max_ms']:.1f}", f"{row['mtriangles_per_s']:.2f}", target)
    console.print(table)


def _startup_table(console, startup: dict) -> None:
    from rich.table import Table

    table = Table(title="start-up: whole processes against their floor (median s)")
    for col in ("command", "s", "min", "max", "floor", "floor s", "ratio", "target"):
        table.add_column(col, justify="right" if col not in ("command", "floor") else "left")
    for row in startup["rows"]:
        if "seconds" not in row:  # a baseline that is not there (the original program)
            table.add_row(row["case"], "-", "-", "-", row["floor"], "-", "-", row.get("target", "-"))
            continue
        ratio = f"{row['vs_floor']:.2f}x" if "vs_floor" in row else "-"
        target = f"{row['target']}: {'yes' if row['meets_target'] else 'NO'}" if "target" in row else "-"
        table.add_row(row["case"], f"{row['seconds']:.2f}", f"{row['min_s']:.2f}", f"{row['max_s']:.2f}",
                      row.get("floor") or "-", f"{row['floor_seconds']:.2f}" if "floor_seconds" in row else "-", ratio,
                      target)
    console.print(table)


def print_report(console, report: dict) -> None:
    """The report's tables, header first (machine and GL renderer)."""
    m = report["machine"]
    console.print(tr("[bold]machine[/] {cpu}, {cores} cores, {system}, Python {python}", cpu=m['cpu'], cores=m['cores'],
                     system=m['system'], python=m['python']))
    if "gl" in report:
        gl = report["gl"]
        console.print(tr("[bold]OpenGL[/] {renderer} / {version}; trusted clock: {clock}", renderer=gl['renderer'],
                         version=gl['version'], clock=gl['trusted_clock']))
    if "render" in report:
        _render_table(console, report)
    if "parallax" in report:
        from bumpkit.bench.parallax import format_table

        console.print(format_table(report["parallax"]), highlight=False, markup=False)
    if "model" in report:
        from bumpkit.bench.model_peer import format_whole_process
        from bumpkit.bench.model_shading import format_table as model_table

        console.print(model_table(report["model"]), highlight=False, markup=False)
        if "whole_process" in report["model"]:
            console.print(format_whole_process(report["model"]["whole_process"]), highlight=False, markup=False)
    if "bake" in report:
        _bake_tables(console, report["bake"])
    if "tangents" in report:
        _tangent_table(console, report["tangents"])
    if "startup" in report:
        _startup_table(console, report["startup"])
    if "grade" in report:
        from bumpkit.bench.grade_class import format_table as grade_table

        console.print(grade_table(report["grade"]), highlight=False, markup=False)
    if "web" in report:
        from bumpkit.bench.web_pages import format_table as web_table

        console.print(web_table(report["web"]), highlight=False, markup=False)
    if "compressed" in report:
        from bumpkit.bench.compressed_models import format_table as compressed_table

        console.print(compressed_table(report["compressed"]), highlight=False, markup=False)


def run(args) -> int:
    from rich.console import Console

    from bumpkit.bench.suite import run_suite
    from bumpkit.commands.progress import progress_bar
    from bumpkit.io import atomic_output

    console = Console() if Console().is_terminal else Console(width=160)
    if args.make_peer_venv is not None:
        from bumpkit.bench.peer_venv import default_peer_venv, make_peer_venv

        venv = default_peer_venv() if args.make_peer_venv is True else args.make_peer_venv
        make_peer_venv(venv, echo=lambda line: console.print(line, highlight=False, markup=False))
        console.print(tr("made the pyrender peer at {venv}", venv=venv))
        return 0
    plan = plan_from_args(args)
    markdown = None
    if args.gpu_report is not None:
        from bumpkit.bench import gpu_report

        if args.only not in (None, "render"):
            from bumpkit.errors import InputError

            raise InputError(Text(N_("--gpu-report times the render part: leave out --only or give --only "
                                       "render")))
        args.gpu_report.mkdir(parents=True, exist_ok=True)
        path = args.json or args.gpu_report / gpu_report.JSON_FILE
        markdown = args.gpu_report / gpu_report.MARKDOWN_FILE
        check_outputs([args.json], own=[path, markdown], force=args.force)
    else:
        check_outputs([args.json], force=args.force)
        path = args.json if args.json is not None else Path(JSON_FILE)
    with progress_bar(console, elapsed=True) as bar:
        total = plan.steps()
        task = bar.add_task(tr("benchmarking"), total=total)
        done = [0]

        def progress(message: str, steps: int = 1) -> None:
            # a step is announced before its work: the bar shows what is done so far
            bar.update(task, completed=min(done[0], total), description=tr("bench: {message}", message=message))
            done[0] += steps

        report = run_suite(plan, progress=progress)
        bar.update(task, completed=total)
    print_report(console, report)
    with atomic_output(path) as tmp:
        tmp.write_text(json.dumps(report, indent=2))
    console.print(tr("wrote {path}", path=path))
    if markdown is not None:
        from bumpkit.bench.gpu_report import markdown_table

        with atomic_output(markdown) as tmp:
            tmp.write_text(markdown_table(report))
        console.print(tr("wrote {path}", path=markdown))
    return 0
