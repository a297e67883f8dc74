"""SIGINT, SIGTERM and SIGHUP at several points of a write, and to a worker pool's parent.

The CLI runs in a subprocess with the fault hooks (``hooks/``): a write pauses at a
chosen point and says so, the test sends the signal there, then checks that the output
is whole or absent, that no temporary file is left, that no child process (ffmpeg,
pool workers, multiprocessing's resource tracker) lives on, the exit status (128 + N)
and the single line on stderr.
"""

from __future__ import annotations

import os
import shutil
import signal

import numpy as np
import pytest

from tests.faults.conftest import REPO, cli, descendants, still_alive, wait_until_paused

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGHUP") or not os.path.exists("/proc/self/stat"),
                                reason="POSIX signals, processes looked up in /proc")

GLB = REPO / "tests" / "data" / "conformance" / "NormalTangentTest" / "NormalTangentTest.glb"


def _usable(signum: int) -> None:
    if signal.getsignal(signum) is signal.SIG_IGN:
        pytest.skip(f"{signal.Signals(signum).name} is ignored here, and bumpkit keeps an inherited ignore")


@pytest.fixture
def folders(tmp_path):
    from bumpkit.io import write_png

    inputs, out, ready = tmp_path / "in", tmp_path / "out", tmp_path / "ready"
    for folder in (inputs, out, ready):
        folder.mkdir()
    rng = np.random.default_rng(5)
    for name in ("a", "b"):
        write_png(inputs / f"{name}.png", rng.integers(0, 65535, size=(96, 96), endpoint=True).astype(np.uint16), bits=16)
    shutil.copy(GLB, inputs / "model.glb")
    return inputs, out, ready


def _png_is_whole(path) -> None:
    from PIL import Image

    with Image.open(path) as image:
        image.load()
        assert image.size == (96, 96)


COMMANDS = {
    # name: (arguments, output file name, check of a whole output)
    "bake-png": (lambda i, o: ["bake", "normal", i / "a.png", "-o", o / "n.png"], "n.png", _png_is_whole),
    "tangents-glb": (lambda i, o: ["tangents", i / "model.glb", "-o", o / "t.glb"], "t.glb", None),
    "render-mp4": (lambda i, o: ["render", "--size", "64x48", "--fps", "10", "--animate", o / "a.mp4"], "a.mp4", None),
}

CASES = [
    # command, where the write pauses, the signal, whether the output is there afterwards;
    # every point of a write and every signal at least once
    ("bake-png", "created", signal.SIGTERM, False),
    ("bake-png", "mid", signal.SIGINT, False),
    ("bake-png", "written", signal.SIGHUP, False),
    ("bake-png", "renamed", signal.SIGTERM, True),
    ("tangents-glb", "mid", signal.SIGHUP, False),
    ("render-mp4", "frame", signal.SIGTERM, False),
]


@pytest.mark.parametrize("command, point, signum, kept", CASES,
                         ids=[f"{c}-{p}-{signal.Signals(s).name}" for c, p, s, _ in CASES])
def test_a_signal_during_a_write(folders, command, point, signum, kept):
    _usable(signum)
    inputs, out, ready = folders
    arguments, name, check = COMMANDS[command]
    process = cli(arguments(inputs, out), cwd=inputs,
                  faults={"BUMPKIT_FAULT_PAUSE": point, "BUMPKIT_FAULT_READY": str(ready)})
    try:
        wait_until_paused(process, ready)
        children = descendants(process.pid)
        process.send_signal(signum)
        _, err = process.communicate(timeout=30)
    finally:
        process.kill()
    assert process.returncode == 128 + signum
    expected = f"bumpkit: interrupted by {signal.Signals(signum).name}"
    if not kept:
        expected += f"; {out / name} was not written"
    assert err.decode().splitlines() == [expected]
    assert [p.name for p in out.iterdir()] == ([name] if kept else [])
    if kept and check is not None:
        check(out / name)
    assert still_alive(children) == []
    if command == "render-mp4" and point == "frame":
        assert any("ffmpeg" in child.command for child in children)  # there was one to end


@pytest.fixture
def pool_run(folders):
    """``bake --jobs 2`` on two maps, both workers paused halfway through their outputs."""
    inputs, out, ready = folders
    process = cli(["bake", "normal", inputs / "a.png", inputs / "b.png", "-o", out, "--jobs", "2"], cwd=inputs,
                  faults={"BUMPKIT_FAULT_PAUSE": "mid", "BUMPKIT_FAULT_READY": str(ready)})
    try:
        workers = wait_until_paused(process, ready, count=2)
        family = descendants(process.pid)
        yield process, out, workers, family
    finally:
        process.kill()
        for leftover in still_alive(descendants(process.pid), timeout=0):
            os.kill(leftover.pid, signal.SIGKILL)


def test_sigterm_to_a_pool_ends_workers_and_resource_tracker(pool_run):
    process, out, workers, family = pool_run
    assert {p.pid for p in family} >= set(workers)
    assert any("resource_tracker" in p.command for p in family)  # there is one to end
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 128 + signal.SIGTERM
    assert err.decode().splitlines() == ["bumpkit: interrupted by SIGTERM"]
    assert still_alive(family) == []
    assert list(out.iterdir()) == []


def test_sigkill_to_a_pool_parent_still_ends_its_workers(pool_run):
    process, out, workers, family = pool_run
    process.kill()
    process.wait(timeout=10)
    assert still_alive(family) == []
    assert list(out.iterdir()) == []  # each worker removed its temporary file as it went


def test_a_worker_that_dies_is_an_error_not_a_hang(pool_run):
    process, out, workers, family = pool_run
    os.kill(workers[0], signal.SIGKILL)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 1
    lines = err.decode().splitlines()
    assert lines == ["bumpkit: bake: a worker process ended unexpectedly (killed, or out of memory?)"]
    assert still_alive(family) == []
    # the killed worker could not remove its temporary file: the parent did
    assert list(out.iterdir()) == []
