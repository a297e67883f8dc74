"""``bumpkit bench``: the benchmark suite, as a table and as JSON."""

from __future__ import annotations

import json
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("bench", help="measure frame times and bake throughput",
                       description="Measure the ggsample09 frame (GPU time, wall time without and with read-back) and normal-map baking; print a table and write JSON.")
    p.add_argument("--only", choices=("render", "bake"), default=None, help="run one part of the suite")
    p.add_argument("--frames", type=int, default=60, help="timed frames per measurement (default 60)")
    p.add_argument("--quick", action="store_true", help="fewer repetitions (for CI)")
    p.add_argument("--json", type=Path, default=Path("bumpkit-bench.json"), help="JSON report (default ./bumpkit-bench.json)")
    p.set_defaults(run=run)


def run(args) -> int:
    from rich.console import Console
    from rich.table import Table

    from bumpkit.bench import run_suite
    from bumpkit.io import atomic_output

    console = Console() if Console().is_terminal else Console(width=120)
    frames = max(5, args.frames if not args.quick else min(args.frames, 15))
    with console.status("benchmarking") as status:
        report = run_suite(only=args.only, frames=frames, warmup=3 if args.quick else 10, bake_runs=3 if args.quick else 7,
                           quick=args.quick, progress=lambda msg: status.update(f"benchmarking: {msg}"))
    m = report["machine"]
    console.print(f"[bold]machine[/] {m['cpu']}, {m['cores']} cores, {m['system']}, Python {m['python']}")
    if "render" in report:
        gl = report["gl"]
        console.print(f"[bold]OpenGL[/] {gl['renderer']} / {gl['version']}")
        table = Table(title="ggsample09 frame, ms per frame")
        for col in ("size", "technique", "wall", "min", "max", "+read-back", "GPU query", "vs shipped", "C++ original"):
            table.add_column(col, justify="left" if col in ("size", "technique") else "right")
        for row in report["render"]:
            for technique in ("ggsample09", "ggsample09-bump"):
                t = row[technique]
                ratio = f"{row['bump_vs_shipped_wall_ratio']:.2f}x" if technique == "ggsample09-bump" else "baseline"
                original = f"{row['original_cpp_llvmpipe_ms']:.1f}" if row["original_cpp_llvmpipe_ms"] else "-"
                table.add_row(row["size"], technique, f"{t['wall']['median_ms']:.2f}", f"{t['wall']['min_ms']:.2f}",
                              f"{t['wall']['max_ms']:.2f}", f"{t['wall_readback']['median_ms']:.2f}",
                              f"{t['gpu']['median_ms']:.2f}" + ("" if gl["timer_queries_reliable"] else "*"), ratio, original)
        console.print(table)
        console.print("wall = draw + glFinish, median of the timed frames; +read-back adds glReadPixels into numpy; "
                      "C++ original = ggsample09 on 2-core llvmpipe.")
        if not gl["timer_queries_reliable"]:
            console.print("* timer queries are unreliable on software rasterisers (llvmpipe restarts them per tile): use the wall clock.")
    if "bake" in report:
        table = Table(title="height_to_normal (ggsample09 method), 8-bit heights")
        for col in ("size", "fast Mpx/s", "path", "numpy Mpx/s", "speed-up", "fast ms", "min", "max"):
            table.add_column(col, justify="left" if col in ("size", "path") else "right")
        for row in report["bake"]:
            f = row["fast"]
            table.add_row(row["size"], f"{row['fast_mpx_s']:.0f}", "numba" if row["accelerated"] else "numpy",
                          f"{row['reference_mpx_s']:.0f}", f"{row['speedup']:.1f}x", f"{f['median_ms']:.1f}",
                          f"{f['min_ms']:.1f}", f"{f['max_ms']:.1f}")
        console.print(table)
        console.print("numpy = the reference implementation (the baseline), measured in the same run.")
    with atomic_output(args.json) as tmp:
        tmp.write_text(json.dumps(report, indent=2))
    console.print(f"wrote {args.json}")
    return 0

