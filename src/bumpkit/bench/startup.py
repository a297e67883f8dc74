"""Whole-process start-up: what a user waits for, against the floor the same machine sets.

Each case runs a real ``bumpkit`` process and its floor in turn (interleaved, so a change
in the machine's load falls on both), ``runs`` times after one warm-up, and reports the
medians and their ratio:

* ``bumpkit --help`` against ``python -c "import numpy"`` (target: at most 1.5x);
* ``bumpkit render --preset ggsample09-bump`` against a process that imports numpy and
  moderngl and creates an EGL context, the least any render can do (target: at most 3x);
* ``bumpkit homework run`` (the lecture's first frame to a PNG, in a folder ``homework
  init`` wrote) against the same floor, and against the original ggsample09 program where
  one is given (target: at most 2x the original's first frame);
* the first ``bake normal`` of a 1024 x 1024 PNG after install, with empty caches (numba's
  and bumpkit's), against an absolute target of 2 s;
* ``homework check --watch``: after a save of the fragment shader, the seconds until the
  new verdict is printed (target: at most 0.3 s) and until the heat map is written.

**The original program** is not part of bumpkit. ``original`` (``bumpkit bench
--original CMD``, else ``$BUMPKIT_GGSAMPLE09``) is a command run as ``CMD OUT.png`` in
the homework folder (the original's four files): it must draw the original's first frame,
write it to ``OUT.png`` and exit with status 0, e.g. the program built from source, run
on an X display with a ``glfwSwapBuffers`` hook that captures the first frame. Without
one, the row says "original not present".

Processes run as installed: bytecode cached (``PYTHONDONTWRITEBYTECODE`` is dropped for
them, so the warm-up writes it), bumpkit's disk cache warm except for the first bake.
"""

from __future__ import annotations

import os
import queue
import shlex
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

FLOOR_IMPORT = "import numpy"
FLOOR_CONTEXT = ("import numpy, moderngl\nfrom bumpkit.gl.context import create_headless_context\n"
                 "create_headless_context()")
CONTEXT_FLOOR = "numpy + moderngl + an EGL context"
ORIGINAL_ENV = "BUMPKIT_GGSAMPLE09"
WATCH_TARGET_S = 0.3
WATCH_SAVES = 5


def _bumpkit(*args: str) -> list[str]:
    return [sys.executable, "-m", "bumpkit", *args]


def _python(code: str) -> list[str]:
    return [sys.executable, "-c", code]


def _time(argv: list[str], env: dict, cwd: Path | None = None) -> float:
    start = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=cwd, timeout=300)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed: {done.stderr.decode(errors='replace').strip()[-300:]}")
    return elapsed


def _height_png(path: Path, size: int = 1024) -> None:
    import numpy as np
    from PIL import Image

    rng = np.random.default_rng(0)
    Image.fromarray((rng.random((size, size)) * 255).astype(np.uint8)).save(path)


def original_command(given: str | None = None) -> list[str] | None:
    """The original program's command (module notes): ``given``, else ``$BUMPKIT_GGSAMPLE09``."""
    text = given if given is not None else os.environ.get(ORIGINAL_ENV, "")
    return shlex.split(text) or None


def _time_original(command: list[str], folder: Path, env: dict) -> float:
    frame = folder / "original-first-frame.png"
    frame.unlink(missing_ok=True)
    seconds = _time([*command, str(frame)], env, cwd=folder)
    if not frame.is_file():
        raise RuntimeError(f"{shlex.join(command)} exited without writing its first frame to the file it was given")
    return seconds


def _row(label: str, seconds: list[float], floor_seconds: list[float] | None = None, floor: str | None = None,
         target_ratio: float | None = None, target_s: float | None = None) -> dict:
    row = {"case": label, "seconds": statistics.median(seconds), "min_s": min(seconds), "max_s": max(seconds),
           "runs": len(seconds)}
    if floor_seconds is not None:
        row.update(floor=floor, floor_seconds=statistics.median(floor_seconds))
        row["vs_floor"] = row["seconds"] / row["floor_seconds"]
    if target_ratio is not None:
        row.update(target=f"<= {target_ratio:g}x floor", meets_target=row["vs_floor"] <= target_ratio)
    elif target_s is not None:
        row.update(target=f"<= {target_s:g} s", meets_target=row["seconds"] <= target_s)
    return row


def time_watch(folder: Path, env: dict, *, saves: int = WATCH_SAVES) -> tuple[list[float], list[float]]:
    """``homework check --watch`` in ``folder``: for each of ``saves`` saves of the fragment
    shader (a new file renamed over it, as editors save), the seconds until the new verdict
    (``PASS``/``FAIL``) is printed and until the round is over (heat map written)."""
    frag = folder / "ggsample09.frag"
    text = frag.read_text()
    proc = subprocess.Popen(_bumpkit("homework", "check", "--watch", "--force"), cwd=folder, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
    lines: queue.Queue = queue.Queue()

    def pump(stream, name: str) -> None:
        for line in stream:
            lines.put((time.perf_counter(), name, line))
        lines.put((time.perf_counter(), name, None))

    for stream, name in ((proc.stdout, "out"), (proc.stderr, "err")):
        threading.Thread(target=pump, args=(stream, name), daemon=True).start()

    def until(wanted) -> float:
        while True:
            at, name, line = lines.get(timeout=120)
            if line is None:
                raise RuntimeError("homework check --watch ended early")
            if wanted(name, line):
                return at

    def verdict(name, line):
        return name == "out" and line.startswith(("PASS", "FAIL"))

    def round_over(name, line):
        return name == "err" and "watching" in line

    to_verdict, to_end = [], []
    try:
        until(round_over)  # the first round: starting, the answer and the mistakes drawn
        for i in range(saves):
            time.sleep(0.3)  # the stamp of the last save is seen as it is before this one
            temp = folder / f".ggsample09-{i}.frag"
            temp.write_text(f"{text}\n// save {i}\n")
            saved = time.perf_counter()
            os.replace(temp, frag)
            to_verdict.append(until(verdict) - saved)
            to_end.append(until(round_over) - saved)
    finally:
        proc.send_signal(signal.SIGINT)  # Ctrl-C: the watch ends quietly
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        frag.write_text(text)
    return to_verdict, to_end


def time_startup(*, runs: int = 5, progress=None, original: str | None = None, watch_saves: int = WATCH_SAVES) -> dict:
    """The cases above; returns ``{"rows": [...]}`` for the JSON report. ``original``: the
    original program's command (else ``$BUMPKIT_GGSAMPLE09``; module notes)."""
    from bumpkit.homework.starter import init_folder

    note = progress or (lambda _msg, steps=1: None)
    command = original_command(original)
    with tempfile.TemporaryDirectory(prefix="bumpkit-startup-") as folder:
        work = Path(folder)
        env = {**os.environ, "BUMPKIT_CACHE_DIR": str(work / "cache")}
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # as installed: pip compiles the bytecode
        height = work / "height.png"
        _height_png(height)
        homework = work / "homework"
        init_folder(homework)
        help_cmd = _bumpkit("--help")
        render_cmd = _bumpkit("render", "--preset", "ggsample09-bump", "--force", "-o", str(work / "x.png"))
        run_cmd = _bumpkit("homework", "run", "--force", "-o", "bumpkit-first-frame.png")
        floor_import, floor_context = _python(FLOOR_IMPORT), _python(FLOOR_CONTEXT)

        def bake(i: int, run_env: dict) -> float:
            return _time(_bumpkit("bake", "normal", str(height), "--force", "-o", str(work / f"n{i}.png")), run_env)

        # warm-up: the OS's file cache, the bytecode, bumpkit's disk cache
        for argv in (help_cmd, floor_import, render_cmd, floor_context):
            _time(argv, env)
        _time(run_cmd, env, cwd=homework)
        bake(-1, env)
        if command is not None:
            _time_original(command, homework, env)
        t: dict[str, list[float]] = {k: [] for k in ("help", "import", "render", "context", "run", "original", "bake")}
        for i in range(runs):
            note("startup: bumpkit --help")
            t["help"].append(_time(help_cmd, env))
            t["import"].append(_time(floor_import, env))
            note("startup: render --preset ggsample09-bump")
            t["render"].append(_time(render_cmd, env))
            t["context"].append(_time(floor_context, env))
            note("startup: homework run")
            t["run"].append(_time(run_cmd, env, cwd=homework))
            if command is not None:
                t["original"].append(_time_original(command, homework, env))
            note("startup: first bake normal 1024x1024")
            # as after install: nothing cached yet
            t["bake"].append(bake(i, {**env, "NUMBA_CACHE_DIR": str(work / f"numba-{i}"),
                                      "BUMPKIT_CACHE_DIR": str(work / f"c-{i}")}))
        note("startup: homework check --watch")
        to_verdict, to_end = time_watch(homework, env, saves=watch_saves)
    rows = [
        _row("bumpkit --help", t["help"], t["import"], "python -c 'import numpy'", target_ratio=1.5),
        _row("render --preset ggsample09-bump", t["render"], t["context"], CONTEXT_FLOOR, target_ratio=3.0),
        _row("homework run", t["run"], t["context"], CONTEXT_FLOOR),
    ]
    if command is not None:
        rows.append(_row("homework run", t["run"], t["original"], "original ggsample09, first frame to PNG",
                         target_ratio=2.0))
    else:
        rows.append({"case": "homework run", "floor": "original ggsample09: not present", "target": "<= 2x floor",
                     "original_present": False})
    rows += [
        _row("first bake normal 1024x1024", t["bake"], target_s=2.0),
        _row("check --watch: save -> verdict", to_verdict, target_s=WATCH_TARGET_S),
        _row("check --watch: save -> heat map written", to_end),
    ]
    return {"rows": rows}
