"""A full disk (ENOSPC), the file size limit (EFBIG) or any error in the middle of a write,
for every writer: the complete new file or nothing (the old file, if there was one),
never a temporary file; one line, ``<file>: cannot write: <cause>``.

Three ways to make a disk full, from the most portable to the most real:

* the fake file system layer (``hooks/bumpkit_faults.py``), in this process, any user;
* ``RLIMIT_FSIZE`` (``ulimit -f``) in a subprocess: real EFBIG from the kernel, inside
  C libraries too (OpenEXR, libtiff, ffmpeg), any user;
* a 1 MiB tmpfs, filled up: real ENOSPC, for root only (skipped otherwise).
"""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bumpkit.errors import InputError, OutputError
from tests.faults.hooks import bumpkit_faults as faults
from tests.faults.writers import WRITERS

REPO = Path(__file__).resolve().parents[2]
AVAILABLE = [w for w in WRITERS if w.available()]
PYTHON_IO = [w for w in AVAILABLE if w.python_io]
FULL = "no space left on device"
TOO_LARGE = "file too large"


def ids(writers):
    return [w.name for w in writers]


@pytest.fixture(scope="module")
def sizes(tmp_path_factory) -> dict[str, int]:
    """Each writer's output size when nothing fails (and a check that it is whole)."""
    folder = tmp_path_factory.mktemp("sizes")
    found = {}
    for writer in PYTHON_IO:
        path = folder / f"out{writer.suffix}"
        writer.write(path)
        writer.check(path)
        found[writer.name] = path.stat().st_size
        path.unlink()
    return found


def assert_refused(caught, path: Path, cause: str) -> None:
    assert str(caught.value) == f"{path}: cannot write: {cause}"


@pytest.mark.parametrize("share", [0.0, 0.5, 0.999], ids=["nothing-free", "half-fits", "all-but-a-byte"])
@pytest.mark.parametrize("writer", PYTHON_IO, ids=ids(PYTHON_IO))
def test_a_disk_that_fills_up_leaves_nothing(tmp_path, writer, share, sizes):
    path = tmp_path / f"out{writer.suffix}"
    with faults.full_disk(int(sizes[writer.name] * share)), pytest.raises(OutputError) as caught:
        writer.write(path)
    assert_refused(caught, path, FULL)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("writer", PYTHON_IO, ids=ids(PYTHON_IO))
def test_a_full_disk_keeps_the_old_file(tmp_path, writer, sizes):
    path = tmp_path / f"out{writer.suffix}"
    path.write_bytes(b"the previous version")
    with faults.full_disk(sizes[writer.name] // 2, code=errno.EFBIG), pytest.raises(OutputError) as caught:
        writer.write(path)
    assert_refused(caught, path, TOO_LARGE)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
    assert path.read_bytes() == b"the previous version"


@pytest.mark.parametrize("writer", PYTHON_IO, ids=ids(PYTHON_IO))
def test_the_fake_disk_lets_a_write_that_fits_through(tmp_path, writer, sizes):
    # the control: exactly the output's size free is enough, and the file is whole
    path = tmp_path / f"out{writer.suffix}"
    with faults.full_disk(sizes[writer.name]):
        writer.write(path)
    writer.check(path)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


@pytest.mark.parametrize("at", ["fsync", "replace"])
@pytest.mark.parametrize("writer", AVAILABLE, ids=ids(AVAILABLE))
def test_a_full_disk_reported_late_leaves_nothing(tmp_path, writer, at):
    # NFS and delayed allocation report a full disk when the data is flushed, or renamed
    path = tmp_path / f"out{writer.suffix}"
    with faults.full_disk(0, at=at), pytest.raises(OutputError) as caught:
        writer.write(path)
    assert_refused(caught, path, FULL)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("writer", PYTHON_IO, ids=ids(PYTHON_IO))
def test_any_exception_halfway_passes_through_and_leaves_nothing(tmp_path, writer, sizes):
    path = tmp_path / f"out{writer.suffix}"
    with faults.full_disk(sizes[writer.name] // 2, raising=RuntimeError("boom")), pytest.raises(RuntimeError, match="boom"):
        writer.write(path)
    assert list(tmp_path.iterdir()) == []


# --- RLIMIT_FSIZE: real EFBIG, C libraries included -------------------------------------------

RUNNER = """
import json, sys
from pathlib import Path
from bumpkit.errors import BumpkitError
from tests.faults.writers import BY_NAME
folder, results = Path(sys.argv[1]), {}
for name in sys.argv[2:]:
    writer = BY_NAME[name]
    path = folder / name / f"out{writer.suffix}"
    path.parent.mkdir()
    try:
        writer.write(path)
        results[name] = "written"
    except BumpkitError as err:
        results[name] = str(err)
    except BaseException as exc:
        results[name] = f"{type(exc).__name__}: {exc}"
print(json.dumps(results))
"""

LIMIT = 8192  # bytes: below every writer's output


def _limited():
    import resource

    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))


@pytest.mark.skipif(sys.platform == "win32", reason="RLIMIT_FSIZE is POSIX")
def test_the_file_size_limit_in_every_writer(tmp_path):
    names = [w.name for w in AVAILABLE]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "src"), str(REPO)])}
    done = subprocess.run([sys.executable, "-c", RUNNER, str(tmp_path), *names], env=env, cwd=REPO,
                          preexec_fn=_limited, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    results = json.loads(done.stdout)
    for name in names:
        path = tmp_path / name / f"out{next(w.suffix for w in AVAILABLE if w.name == name)}"
        assert results[name] == f"{path}: cannot write: {TOO_LARGE}", name
        assert list(path.parent.iterdir()) == [], name
    # C libraries' own complaints (libtiff's, ffmpeg's) do not leak onto the terminal
    assert [line for line in done.stderr.splitlines() if not line.startswith("note: numba")] == []


# --- a real full disk: a small tmpfs (root only) ------------------------------------------------

PAGE = 4096


@pytest.fixture(scope="module")
def tmpfs(tmp_path_factory):
    if sys.platform != "linux" or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root on Linux")
    folder = tmp_path_factory.mktemp("tmpfs")
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(folder)], capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip() or mounted.returncode}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], check=False)


def _fill(folder: Path, leave: int) -> Path:
    """Fill the file system of ``folder`` up, leaving ``leave`` bytes (whole pages)."""
    filler = folder / "filler"
    with open(filler, "wb", buffering=0) as stream:
        try:
            while True:
                stream.write(b"\0" * PAGE)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    os.truncate(filler, filler.stat().st_size - leave)
    return filler


@pytest.mark.parametrize("writer", AVAILABLE, ids=ids(AVAILABLE))
def test_a_real_full_disk(tmpfs, writer):
    folder = tmpfs / writer.name
    folder.mkdir()
    filler = _fill(tmpfs, PAGE)
    path = folder / f"out{writer.suffix}"
    try:
        with pytest.raises(OutputError) as caught:
            writer.write(path)
        assert_refused(caught, path, FULL)
        assert list(folder.iterdir()) == []
        filler.unlink()
        writer.write(path)  # the same write, with room: whole
        writer.check(path)
    finally:
        filler.unlink(missing_ok=True)
        for leftover in folder.iterdir():
            leftover.unlink()
        folder.rmdir()


def test_an_embedded_texture_decodes_from_its_bytes_with_a_full_temporary_folder(tmp_path, monkeypatch):
    """Embedded images are decoded from memory: a full temporary folder does not matter and
    nothing is written there; the samples are the picture's, and a corrupt one is a
    one-line error naming the model and the image."""
    import tempfile

    import numpy as np

    from bumpkit.io import write_png
    from bumpkit.mesh.texture_images import image_from_bytes

    picture = np.arange(48, dtype=np.uint8).reshape(4, 4, 3)
    data = write_png(tmp_path / "t.png", picture).read_bytes()
    private = tmp_path / "tmp"
    private.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(private))
    with faults.full_disk(0, folder=private):
        decoded = image_from_bytes(data, owner="model.glb", what="image 0")
        with pytest.raises(InputError) as caught:
            image_from_bytes(data[:40], owner="model.glb", what="image 1")
    np.testing.assert_array_equal(decoded, picture)
    assert str(caught.value).startswith("model.glb: image 1: ") and "\n" not in str(caught.value)
    assert list(private.iterdir()) == []


# --- the same through the command line: one line, status 1, nothing left ---------------------

COMMANDS = {
    "render": (lambda d: ["render", "--size", "64x48", "-o", d / "out.png"], "out.png"),
    "tangents": (lambda d: ["tangents", REPO / "tests/data/conformance/NormalTangentTest/NormalTangentTest.glb",
                            "-o", d / "out.glb"], "out.glb"),
    "homework-init": (lambda d: ["homework", "init", d / "hw"], "hw/ggsample09.vert"),
    "homework-run": (lambda d: ["homework", "run", "--size", "64x48", "--vert", REPO / "src/bumpkit/homework/templates/ggsample09.vert",
                                "--frag", REPO / "src/bumpkit/homework/templates/ggsample09.frag", "-o", d / "out.png"], "out.png"),
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_full_disk_through_the_command_line(tmp_path, command):
    from tests.faults.conftest import cli

    arguments, name = COMMANDS[command]
    process = cli(arguments(tmp_path), cwd=tmp_path, faults={"BUMPKIT_FAULT_FREE": "0"})
    out, err = process.communicate(timeout=120)
    assert process.returncode == 1
    said = [line for line in err.decode().splitlines() if not line.startswith("note: ")]  # notes on defaults may come first
    assert said == [f"bumpkit: {tmp_path / name}: cannot write: {FULL}"]
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == []
