"""Students' shaders drawn in the drawing process: a time limit per frame, crashes caught,
the same pixels as drawing in this process, and no process left behind."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from bumpkit.errors import GLUnavailableError, InputError
from bumpkit.homework import StudentShaderError, homework_scene
from bumpkit.homework.watchdog import (
    DEFAULT_TIME_LIMIT,
    TIME_LIMIT_ENV,
    DrawingCrashError,
    DrawingProcess,
    ShaderTimeLimitError,
    time_limit,
)
from bumpkit.homework.worker import CRASH_MARKER_ENV
from bumpkit.render import builtin_maps

from .conftest import ANSWER, CRASH_MARKER, ENDLESS_LOOP, with_normal

SIZE = (64, 48)
LIMIT = 3.0
"""Short, yet far more than a frame of the answer takes at 64x48 on a busy llvmpipe
(under 0.1 s); the endless loop takes about a minute a frame there."""


@pytest.fixture(scope="module")
def scene():
    return homework_scene(builtin_maps("planet"))


@pytest.fixture
def drawing():
    with DrawingProcess(time_limit=LIMIT) as process:
        yield process


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_time_limit_from_option_environment_or_default(monkeypatch):
    monkeypatch.delenv(TIME_LIMIT_ENV, raising=False)
    assert time_limit() == DEFAULT_TIME_LIMIT
    monkeypatch.setenv(TIME_LIMIT_ENV, "0.25")
    assert time_limit() == 0.25 and time_limit(3.0) == 3.0
    for bad in ("abc", "0", "-1", "nan", "inf"):
        monkeypatch.setenv(TIME_LIMIT_ENV, bad)
        with pytest.raises(InputError, match=f"{TIME_LIMIT_ENV}='{bad}': must be a number of seconds greater than 0"):
            time_limit()


def test_frames_are_the_ones_drawn_in_this_process(drawing, scene, renderer, vert_file):
    renderer.resize(SIZE)
    drawing.use_scene(scene, SIZE)
    drawing.build(vert_file, ANSWER)
    for phase in (0.0, 0.3):
        assert np.array_equal(drawing.frame(phase), renderer.render(scene, "ggsample09-bump", phase))
    assert "llvmpipe" in drawing.renderer_name or drawing.renderer_name


def test_judging_the_frames_kept_there_is_judging_the_frames_sent(drawing, scene, vert_file, tmp_path, shipped_frag):
    """judge(None) uses the frames drawn there since the last build: the same result as
    sending them back, and an error before they are drawn."""
    from bumpkit.homework import CHECK_PHASES, Thresholds

    drawing.use_scene(scene, SIZE)
    drawing.build(vert_file, write(tmp_path, "flat.frag", shipped_frag))
    sent = [drawing.frame(phase) for phase in CHECK_PHASES]
    by_sending = drawing.judge(sent, CHECK_PHASES, Thresholds())
    kept = drawing.judge(None, CHECK_PHASES, Thresholds())
    assert kept.comparisons == by_sending.comparisons and kept.hint == by_sending.hint and not kept.passed
    assert all(np.array_equal(a, b) for a, b in zip(kept.frames, sent))
    drawing.build(vert_file, ANSWER)  # a new build forgets the frames
    with pytest.raises(RuntimeError, match="before the frames"):
        drawing.judge(None, CHECK_PHASES, Thresholds())
    assert drawing.check(vert_file, ANSWER, phases=CHECK_PHASES, thresholds=Thresholds()).passed


def test_saving_leaves_nothing_beside_the_picture_when_the_drawing_process_dies(drawing, scene, vert_file, tmp_path,
                                                                               monkeypatch):
    """The picture is encoded in a private folder and moved into place here: a drawing
    process killed before it answers leaves no temporary file beside the picture, and
    the private folder goes too."""
    import tempfile

    drawing.use_scene(scene, SIZE)
    drawing.build(vert_file, ANSWER)
    drawing.frame(0.0, send=False)
    made, real = [], tempfile.mkdtemp
    monkeypatch.setattr(tempfile, "mkdtemp", lambda **kw: made.append(real(**kw)) or made[-1])
    drawing._proc.kill()
    drawing._proc.wait()
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(DrawingCrashError):
        drawing.save_frame(out / "frame.png")
    assert list(out.iterdir()) == [] and len(made) == 1 and not Path(made[0]).exists()


def test_without_the_answer_drawn_first_the_frames_are_the_same(scene, renderer, vert_file):
    """``answer=False`` (homework run) only skips bumpkit's first draw, not a pixel."""
    renderer.resize(SIZE)
    with DrawingProcess(time_limit=LIMIT, answer=False) as drawing:
        drawing.use_scene(scene, SIZE)
        drawing.build(vert_file, ANSWER)
        assert np.array_equal(drawing.frame(0.1), renderer.render(scene, "ggsample09-bump", 0.1))


def test_scene_files_are_loaded_there_and_a_kept_frame_is_written_there(drawing, renderer, starter_dir, vert_file,
                                                                       tmp_path):
    """SceneFiles: the maps read in the drawing process give the scene made here; a frame
    kept there and saved there is the frame sent here, bit for bit, and the background
    test comes back with it."""
    from PIL import Image

    from bumpkit.homework import homework_maps
    from bumpkit.homework.scene_files import SceneFiles

    color, height = starter_dir / "color.tga", starter_dir / "height.tga"
    here = homework_scene(homework_maps(color, height), nz=5.0)
    facts = drawing.use_scene(SceneFiles(color, height, nz=5.0), SIZE)
    assert facts == {"clear_color": tuple(here.clear_color), "cycle_seconds": here.cycle_seconds}
    drawing.build(vert_file, ANSWER)
    sent = drawing.frame(0.2)
    renderer.resize(SIZE)
    assert np.array_equal(sent, renderer.render(here, "ggsample09-bump", 0.2))
    assert drawing.frame(0.2, send=False) is None
    out = tmp_path / "frame.png"
    note, blank = drawing.save_frame(out, protect=[color])
    assert note is None and blank is False
    assert np.array_equal(np.asarray(Image.open(out)), sent)
    with pytest.raises(InputError, match="not a TGA file"):
        drawing.use_scene(SceneFiles(write(tmp_path, "bad.tga", "garbage"), None), SIZE)  # read there, raised here


def test_a_shader_that_never_finishes_is_stopped_and_the_next_one_draws(drawing, scene, vert_file, tmp_path, shipped_frag):
    loop = write(tmp_path, "loop.frag", with_normal(shipped_frag, ENDLESS_LOOP))
    drawing.use_scene(scene, SIZE)
    drawing.build(vert_file, loop)  # it compiles: only drawing it never ends
    start = time.monotonic()
    with pytest.raises(ShaderTimeLimitError) as info:
        drawing.frame(0.0)
    assert time.monotonic() - start < LIMIT + 10
    assert str(info.value) == f"your shader did not finish a frame in {LIMIT:g} s: look for a loop that never ends"
    assert drawing.kills == 1
    drawing.build(vert_file, ANSWER)  # a fresh process, given the scene again
    assert (drawing.frame(0.0)[..., 3] == 255).mean() > 0.3


def test_a_crash_of_the_drawing_process_is_one_line(monkeypatch, scene, vert_file, tmp_path, shipped_frag):
    monkeypatch.setenv(CRASH_MARKER_ENV, CRASH_MARKER)
    crashing = write(tmp_path, "crash.frag", shipped_frag + f"\n// {CRASH_MARKER}\n")
    with DrawingProcess(time_limit=LIMIT) as drawing:
        drawing.use_scene(scene, SIZE)
        drawing.build(vert_file, crashing)
        with pytest.raises(DrawingCrashError) as info:
            drawing.frame(0.0)
        assert str(info.value).startswith("the drawing process crashed (killed by SIGSEGV) while drawing your shaders")
        assert "\n" not in str(info.value)
        drawing.build(vert_file, ANSWER)  # and the next student's work goes on
        assert drawing.frame(0.0).shape == (SIZE[1], SIZE[0], 4)


def test_compile_errors_cross_over_whole(drawing, scene, vert_file, tmp_path, shipped_frag, ctx):
    from bumpkit.homework import build_student_program

    broken = write(tmp_path, "broken.frag", shipped_frag.replace("normalize(l)", "normalize(light)"))
    with pytest.raises(StudentShaderError) as here:
        build_student_program(ctx, vert_file, broken)
    drawing.use_scene(scene, SIZE)
    with pytest.raises(StudentShaderError) as there:
        drawing.build(vert_file, broken)
    assert there.value.diagnostics == here.value.diagnostics and there.value.report() == here.value.report()
    with pytest.raises(InputError, match="no such shader file"):
        drawing.build(vert_file, tmp_path / "none.frag")


def test_no_opengl_in_the_drawing_process_is_the_usual_error(monkeypatch, scene):
    monkeypatch.setenv("BUMPKIT_LIBEGL", "libbumpkit-no-such-egl.so")
    monkeypatch.setenv("BUMPKIT_GL_BACKEND", "egl")  # no native context either (GLX where DISPLAY is set)
    with DrawingProcess(time_limit=LIMIT) as drawing:
        with pytest.raises(GLUnavailableError, match="no OpenGL"):
            drawing.use_scene(scene, SIZE)


def test_the_drawing_process_dies_with_its_parent(tmp_path, vert_file, shipped_frag):
    """A parent killed outright (SIGKILL: no clean-up runs) while its drawing process is
    busy in an endless loop leaves no drawing process behind."""
    loop = write(tmp_path, "loop.frag", with_normal(shipped_frag, ENDLESS_LOOP))
    script = (
        "import os, signal, time\n"
        "from bumpkit.homework import homework_scene\n"
        "from bumpkit.homework.watchdog import DrawingProcess\n"
        "from bumpkit.render import builtin_maps\n"
        "d = DrawingProcess(time_limit=60)\n"
        "d.use_scene(homework_scene(builtin_maps('planet')), (64, 48))\n"
        f"d.build({str(vert_file)!r}, {str(loop)!r})\n"
        "d._conn.send(('frame', 0.0))\n"
        "time.sleep(0.5)\n"
        "print(d._proc.pid, flush=True)\n"
        "os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    # stderr not a pipe: the drawing process inherits it, and run() would wait for it
    parent = subprocess.run([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True, timeout=120, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    child = int(parent.stdout.split()[0])
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _alive(child):
        time.sleep(0.05)
    assert not _alive(child)


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"  # a zombie is dead, only not reaped
    except FileNotFoundError:
        return False


def test_cli_check_of_an_endless_loop_exits_1_in_bounded_time(homework_dir, capsys, shipped_frag):
    from bumpkit.cli import main

    (homework_dir / "ggsample09.frag").write_text(with_normal(shipped_frag, ENDLESS_LOOP))
    start = time.monotonic()
    code = main(["homework", "check", "--size", "64x48", "--time-limit", str(LIMIT)])
    out, err = capsys.readouterr()
    assert time.monotonic() - start < 60
    assert code == 1 and out == ""
    assert err == f"bumpkit: your shader did not finish a frame in {LIMIT:g} s: look for a loop that never ends\n"


def test_cli_watch_goes_on_after_a_loop(homework_dir, capsys, monkeypatch, shipped_frag):
    import bumpkit.homework.watcher as watch_module
    from bumpkit.cli import main

    frag = homework_dir / "ggsample09.frag"
    frag.write_text(with_normal(shipped_frag, ENDLESS_LOOP))
    pauses = []

    def pause(seconds):
        pauses.append(seconds)
        assert len(pauses) < 50, "watch did not notice the edit"
        if len(pauses) == 1:
            frag.write_text(ANSWER.read_text())

    monkeypatch.setattr(watch_module, "_sleep", pause)
    monkeypatch.setenv(TIME_LIMIT_ENV, str(LIMIT))
    code = main(["homework", "check", "--size", "64x48", "--watch", "--watch-iterations", "2"])
    out, err = capsys.readouterr()
    assert code == 0 and "PASS" in out
    assert f"bumpkit: your shader did not finish a frame in {LIMIT:g} s" in err
