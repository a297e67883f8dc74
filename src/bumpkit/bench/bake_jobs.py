"""``bake normal --jobs auto`` against every fixed choice, over one batch, interleaved.

The batch is :data:`JOBS_FILES` 8-bit height PNGs of :data:`JOBS_SIZE` (the issue's six
2048 x 2048 files, :func:`~bumpkit.bench.bake_methods.smooth_height`) written to a
temporary folder. Each round runs the whole command, ``python -m bumpkit bake normal DIR
-o OUT --force --jobs J``, once for ``auto`` and once for each fixed ``J`` in
:func:`fixed_choices` (1, 2 and the cores), the order rotated every round so that no
choice always runs first or last on a machine whose load drifts. The figure is the wall
clock of the process, start-up included, because that is what a user waits for.

The report names the best fixed choice (least median), gives ``auto_vs_best`` (auto's
median / the best's) and ``within_noise``: auto's median is at most the best's times
``1 + noise``, ``noise`` being the best choice's own spread, (max - min) / median, and
never under :data:`NOISE_FLOOR`.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from bumpkit.bench.stats import summarise

__all__ = ["JOBS_FILES", "JOBS_SIZE", "NOISE_FLOOR", "fixed_choices", "time_bake_jobs"]

JOBS_FILES = 6
JOBS_SIZE = (2048, 2048)

NOISE_FLOOR = 0.05
"""Differences under 5 % of the best median are noise on a shared machine."""

BatchRunner = Callable[[Path, Path, "int | str"], float]
"""``(input folder, output folder, jobs) -> seconds`` of one whole batch."""


def fixed_choices(cores: int) -> tuple[int, ...]:
    """``--jobs`` 1, 2 and the core count, each once, in increasing order."""
    return tuple(sorted({1, 2, max(1, int(cores))}))


def run_bake_process(folder: Path, out: Path, jobs: int | str) -> float:
    """Wall seconds of ``python -m bumpkit bake normal folder -o out --force --jobs jobs``."""
    argv = [sys.executable, "-m", "bumpkit", "bake", "normal", str(folder), "-o", str(out), "--force", "--jobs", str(jobs)]
    start = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=600)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"bake --jobs {jobs} failed: {done.stderr.decode(errors='replace').strip()}")
    return elapsed


def time_bake_jobs(
    size: tuple[int, int] = JOBS_SIZE,
    files: int = JOBS_FILES,
    *,
    runs: int = 3,
    cores: int | None = None,
    run_batch: BatchRunner | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict:
    """Time ``--jobs auto`` and each fixed choice ``runs`` times, interleaved (module notes).

    Returns
    -------
    dict
        ``size``, ``files``, ``cores``, ``runs``, ``command`` (with ``J`` for the choice),
        ``auto_plan`` (what auto picks for this batch), ``choices`` (one row per choice,
        auto first: ``jobs``, ``wall`` (Timing dict), ``vs_best``), ``best_fixed``,
        ``auto_vs_best``, ``noise`` and ``within_noise``. ``run_batch`` replaces
        :func:`run_bake_process` (tests time a stub).
    """
    from bumpkit.bench.machine import machine_facts
    from bumpkit.commands._bake_batch import plan_jobs  # the plan auto will make, to name it
    from bumpkit.io import write_png

    from bumpkit.bench.bake_methods import smooth_height

    note = progress or (lambda _message: None)
    run_batch = run_batch or run_bake_process
    cores = int(cores or machine_facts()["cores"])
    width, height = size
    choices: Sequence[int | str] = ("auto", *fixed_choices(cores))
    samples: dict[int | str, list[float]] = {choice: [] for choice in choices}
    with tempfile.TemporaryDirectory(prefix="bumpkit-bench-jobs-") as temp:
        folder, out = Path(temp) / "in", Path(temp) / "out"
        folder.mkdir()
        for index in range(files):
            write_png(folder / f"h{index}.png", smooth_height(width, height, index))
        for round_ in range(runs):
            shift = round_ % len(choices)
            for choice in (*choices[shift:], *choices[:shift]):
                note(f"bake normal {files} x {width}x{height} --jobs {choice}")
                samples[choice].append(run_batch(folder, out, choice))
    timings = {choice: summarise(values, "wall") for choice, values in samples.items()}
    fixed = [choice for choice in choices if choice != "auto"]
    best = min(fixed, key=lambda choice: timings[choice].median_ms)
    best_t = timings[best]
    noise = max(NOISE_FLOOR, (best_t.max_ms - best_t.min_ms) / best_t.median_ms)
    ratio = timings["auto"].median_ms / best_t.median_ms
    plan = plan_jobs("auto", cores=cores, pixels=[width * height] * files)
    return {
        "size": f"{width}x{height}",
        "files": files,
        "cores": cores,
        "runs": runs,
        "command": f"bumpkit bake normal DIR -o OUT --force --jobs J ({files} {width}x{height} 8-bit PNGs)",
        "auto_plan": plan.describe(),
        "choices": [
            {"jobs": choice, "wall": timings[choice].as_dict(), "vs_best": timings[choice].median_ms / best_t.median_ms}
            for choice in choices
        ],
        "best_fixed": best,
        "auto_vs_best": ratio,
        "noise": noise,
        "within_noise": ratio <= 1.0 + noise,
    }


def print_jobs(console, jobs: dict) -> None:
    """The part's table: one row per choice, its ratio to the best fixed choice, and the verdict."""
    from rich.table import Table

    table = Table(title=f"bake normal --jobs, {jobs['files']} x {jobs['size']} PNGs on {jobs['cores']} cores, "
                  f"baseline: the best fixed choice (--jobs {jobs['best_fixed']})")
    for col in ("--jobs", "wall ms", "min", "max", "vs best"):
        table.add_column(col, justify="left" if col == "--jobs" else "right")
    for row in jobs["choices"]:
        name = f"auto ({jobs['auto_plan']})" if row["jobs"] == "auto" else str(row["jobs"])
        wall = row["wall"]
        table.add_row(name, f"{wall['median_ms']:.0f}", f"{wall['min_ms']:.0f}", f"{wall['max_ms']:.0f}",
                      f"{row['vs_best']:.2f}x")
    console.print(table)
    verdict = "within noise of" if jobs["within_noise"] else "SLOWER than"
    console.print(f"auto is {jobs['auto_vs_best']:.2f}x the best fixed choice (--jobs {jobs['best_fixed']}): {verdict} "
                  f"it (noise {jobs['noise']:.0%}); whole processes, wall clock, {jobs['runs']} interleaved round(s).")
