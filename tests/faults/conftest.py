"""The fault tests' tools: the CLI in a subprocess with the fault hooks, and its processes."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
HOOKS = Path(__file__).resolve().parent / "hooks"


def cli(args, *, cwd: Path, faults: dict[str, str] | None = None, **popen) -> subprocess.Popen:
    """``python -m bumpkit.cli ARGS`` in ``cwd``, the fault hooks on its path (and so in
    the workers it spawns), driven by ``faults`` (``BUMPKIT_FAULT_*`` variables)."""
    env = {key: value for key, value in os.environ.items() if not key.startswith("BUMPKIT_FAULT_")}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO / "src"), str(HOOKS)])
    env.update(faults or {})
    popen.setdefault("stdout", subprocess.PIPE)
    popen.setdefault("stderr", subprocess.PIPE)
    return subprocess.Popen([sys.executable, "-m", "bumpkit.cli", *map(str, args)], cwd=cwd, env=env, **popen)


def wait_until_paused(process: subprocess.Popen, ready: Path, count: int = 1, timeout: float = 60.0) -> list[int]:
    """The pids that paused (``count`` of them), once they all have; fails if the
    process ends first or nothing pauses in ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        paused = [int(p.name) for p in ready.iterdir() if p.name.isdigit()]
        if len(paused) >= count:
            return paused
        if process.poll() is not None:
            out, err = process.communicate()
            pytest.fail(f"ended with {process.returncode} before pausing: {err.decode(errors='replace')[-2000:]}")
        time.sleep(0.02)
    process.kill()
    pytest.fail(f"nothing paused within {timeout} s")


@dataclass(frozen=True)
class Proc:
    pid: int
    started: int  # clock ticks after boot: tells a pid from a later one that reuses it
    command: str


def _stat(pid: int) -> tuple[int, str, int] | None:
    """(parent pid, state, start time) from /proc/PID/stat, None when there is no such process."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2:].split()  # after "pid (comm) "
    return int(fields[1]), fields[0], int(fields[19])


def descendants(pid: int) -> list[Proc]:
    """Every living process below ``pid`` (children, their children, ...), from /proc."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            stat = _stat(int(entry.name))
            if stat is not None:
                children.setdefault(stat[0], []).append(int(entry.name))
    found, todo = [], list(children.get(pid, ()))
    while todo:
        child = todo.pop()
        stat = _stat(child)
        if stat is None or stat[1] == "Z":
            continue
        try:
            command = Path(f"/proc/{child}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            command = "?"
        found.append(Proc(child, stat[2], command.strip()))
        todo.extend(children.get(child, ()))
    return found


def still_alive(processes: list[Proc], timeout: float = 10.0) -> list[Proc]:
    """Those of ``processes`` still running (zombies count as gone) after up to ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        left = []
        for proc in processes:
            stat = _stat(proc.pid)
            if stat is not None and stat[1] != "Z" and stat[2] == proc.started:
                left.append(proc)
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.05)
