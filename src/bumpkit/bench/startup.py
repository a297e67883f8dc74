"""Whole-process start-up: what a user waits for, against the floor the same machine sets.

Each case runs a real ``bumpkit`` process and a floor process in turn (interleaved, so a
change in the machine's load falls on both), ``runs`` times after one warm-up, and reports
the medians and their ratio:

* ``bumpkit --help`` against ``python -c "import numpy"`` (target: at most 1.5x);
* ``bumpkit render --preset ggsample09-bump`` against a process that imports numpy and
  moderngl and creates an EGL context, the least any render can do (target: at most 3x);
* the first ``bake normal`` of a 1024 x 1024 PNG after install, with empty caches (numba's
  and bumpkit's), against an absolute target of 2 s.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FLOOR_IMPORT = "import numpy"
FLOOR_CONTEXT = ("import numpy, moderngl\nfrom bumpkit.gl.context import create_headless_context\n"
                 "create_headless_context()")


def _bumpkit(*args: str) -> list[str]:
    return [sys.executable, "-m", "bumpkit", *args]


def _python(code: str) -> list[str]:
    return [sys.executable, "-c", code]


def _time(argv: list[str], env: dict) -> float:
    start = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, timeout=300)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed: {done.stderr.decode(errors='replace').strip()[-300:]}")
    return elapsed


def _height_png(path: Path, size: int = 1024) -> None:
    import numpy as np
    from PIL import Image

    rng = np.random.default_rng(0)
    Image.fromarray((rng.random((size, size)) * 255).astype(np.uint8)).save(path)


def time_startup(*, runs: int = 5, progress=None) -> dict:
    """The three cases above; returns ``{"rows": [...]}`` for the JSON report."""
    note = progress or (lambda _msg, steps=1: None)
    rows = []
    with tempfile.TemporaryDirectory(prefix="bumpkit-startup-") as folder:
        work = Path(folder)
        env = {**os.environ, "BUMPKIT_CACHE_DIR": str(work / "cache")}
        height = work / "height.png"
        _height_png(height)
        cases = [
            ("bumpkit --help", lambda i: _bumpkit("--help"), _python(FLOOR_IMPORT), "python -c 'import numpy'", 1.5, None),
            ("render --preset ggsample09-bump", lambda i: _bumpkit("render", "--preset", "ggsample09-bump", "--force",
                                                                   "-o", str(work / "x.png")),
             _python(FLOOR_CONTEXT), "numpy + moderngl + an EGL context", 3.0, None),
            ("first bake normal 1024x1024", lambda i: _bumpkit("bake", "normal", str(height), "--force",
                                                               "-o", str(work / f"n{i}.png")),
             None, None, None, 2.0),
        ]
        for label, measured, floor, _, _, _ in cases:  # warm-up: the OS's file cache, bumpkit's disk cache
            _time(measured(-1), env)
            if floor is not None:
                _time(floor, env)
        times: dict[str, tuple[list[float], list[float]]] = {label: ([], []) for label, *_ in cases}
        for i in range(runs):
            for label, measured, floor, _, _, _ in cases:
                note(f"startup: {label}")
                run_env = env
                if label.startswith("first bake"):  # as after install: nothing cached yet
                    run_env = {**env, "NUMBA_CACHE_DIR": str(work / f"numba-{i}"), "BUMPKIT_CACHE_DIR": str(work / f"c-{i}")}
                times[label][0].append(_time(measured(i), run_env))
                if floor is not None:
                    times[label][1].append(_time(floor, env))
        for label, _, floor, floor_label, target_ratio, target_s in cases:
            seconds, floor_seconds = times[label]
            row = {"case": label, "seconds": statistics.median(seconds), "min_s": min(seconds), "max_s": max(seconds),
                   "runs": runs}
            if floor is not None:
                row.update(floor=floor_label, floor_seconds=statistics.median(floor_seconds))
                row["vs_floor"] = row["seconds"] / row["floor_seconds"]
                row.update(target=f"<= {target_ratio:g}x floor", meets_target=row["vs_floor"] <= target_ratio)
            else:
                row.update(target=f"<= {target_s:g} s", meets_target=row["seconds"] <= target_s)
            rows.append(row)
    return {"rows": rows}
