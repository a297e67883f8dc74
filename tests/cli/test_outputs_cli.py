"""Every command that writes a file by name: the file is what its name says, an unknown name
is refused before any work, and one overwrite policy holds (docs/conventions.md#overwriting):

* a file you name that exists is refused unless ``--force``; an input never is replaced;
* a file the command names itself (default names, demo's and atlas's folders) is replaced
  by the next run.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

import bumpkit.render
from bumpkit.cli import build_parser, main
from bumpkit.homework.program import FRAGMENT_FILE, VERTEX_FILE
from bumpkit.homework.starter import template_text

SIZE = "64x48"
# magic numbers from the format specifications
MAGIC = {
    ".png": lambda b: b[:8] == b"\x89PNG\r\n\x1a\n",
    ".jpg": lambda b: b[:3] == b"\xff\xd8\xff",
    ".jpeg": lambda b: b[:3] == b"\xff\xd8\xff",
    ".webp": lambda b: b[:4] == b"RIFF" and b[8:12] == b"WEBP",
    ".tif": lambda b: b[:4] in (b"II*\x00", b"MM\x00*"),
    ".tiff": lambda b: b[:4] in (b"II*\x00", b"MM\x00*"),
    ".gif": lambda b: b[:6] == b"GIF89a",
    ".mp4": lambda b: b[4:8] == b"ftyp",
}
PICTURES = [".png", ".jpg", ".jpeg", ".webp", ".tif", ".tiff"]
OLD = b"an earlier file, not to be lost"


@pytest.fixture
def run(capsys, request):
    """``bumpkit ARGS...`` in this process: (exit status, stdout, stderr)."""

    def invoke(*args):
        code = main([str(a) for a in args])
        if request.node.get_closest_marker("gl"):
            # the command made its own context, and EGL makes the newest one current: put the
            # session's back, or the shared renderer of later tests draws into the wrong one
            request.getfixturevalue("gl_context").__enter__()
        out, err = capsys.readouterr()
        return code, out, err

    return invoke


@pytest.fixture
def hw(tmp_path, monkeypatch):
    """A homework folder with the shipped shaders (the built-in planet maps), as the current folder."""
    folder = tmp_path / "hw"
    folder.mkdir()
    for name in (VERTEX_FILE, FRAGMENT_FILE):
        (folder / name).write_text(template_text(name))
    monkeypatch.chdir(folder)
    return folder


@pytest.fixture
def no_work(monkeypatch):
    """Any rendering, benchmarking or tangent generation fails the test: refusals come first."""

    def forbidden(*args, **kwargs):
        raise AssertionError("the command started its work before refusing its output")

    monkeypatch.setattr(bumpkit.render, "Renderer", forbidden)
    monkeypatch.setattr("bumpkit.bench.suite.run_suite", forbidden)
    monkeypatch.setattr("bumpkit.mesh.gltf_tangents.add_tangents", forbidden)


def a_gltf(folder):
    from tests.mesh.gltf_builder import quad_builder

    return quad_builder().write_glb(folder / "quad.glb")


# command name -> argv with OUT as the output; picture writers first, then animations
PICTURE_COMMANDS = {
    "render -o": lambda out: ["render", "--size", SIZE, "-o", out],
    "compare -o": lambda out: ["compare", "ggsample09-bump", "--size", SIZE, "-o", out],
    "homework run -o": lambda out: ["homework", "run", "--size", SIZE, "-o", out],
    "homework check --diff": lambda out: ["homework", "check", "--size", SIZE, "--diff", out],
}
ANIMATION_COMMANDS = {
    "render --animate": lambda out: ["render", "--size", SIZE, "--fps", "2", "--animate", out],
    "homework run --animate": lambda out: ["homework", "run", "--size", SIZE, "--fps", "2", "--duration", "1",
                                           "--animate", out],
}


def exit_ok(code, err):
    # homework check exits 1 when the shaders do not match the answer, as the shipped ones do not
    return code == 0 or (code == 1 and "bumpkit:" not in err)


@pytest.mark.parametrize("suffix", PICTURES)
@pytest.mark.parametrize("command", PICTURE_COMMANDS)
def test_every_picture_is_what_its_name_says(gl_context, hw, run, command, suffix):
    out = hw / f"out{suffix.upper() if suffix == '.jpg' else suffix}"
    code, _, err = run(*PICTURE_COMMANDS[command](out))
    assert exit_ok(code, err), err
    assert MAGIC[suffix](out.read_bytes()[:16]), out.read_bytes()[:16]
    with Image.open(out) as image:
        assert image.size[0] >= 64 and image.size[1] >= 48


@pytest.mark.parametrize("suffix", [".gif", ".mp4", ".GIF"])
@pytest.mark.parametrize("command", ANIMATION_COMMANDS)
def test_every_animation_is_what_its_name_says_and_lasts_its_length(gl_context, hw, run, command, suffix):
    out = hw / f"out{suffix}"
    code, _, err = run(*ANIMATION_COMMANDS[command](out))
    assert code == 0, err
    assert MAGIC[suffix.lower()](out.read_bytes()[:16])
    seconds = 1.0 if command.startswith("homework") else 5.0  # --duration 1, or render's one cycle
    if suffix.lower() == ".gif":
        with Image.open(out) as gif:
            total = 0
            for index in range(gif.n_frames):
                gif.seek(index)
                total += gif.info["duration"]
        assert total == 1000 * seconds
    else:
        import imageio_ffmpeg

        assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == 2 * seconds


@pytest.mark.gl
def test_render_jpeg_is_the_picture_over_the_clear_colour_with_a_note(tmp_path, run):
    png, jpg = tmp_path / "a.png", tmp_path / "a.jpg"
    assert run("render", "--size", SIZE, "-o", png)[0] == 0
    code, out, err = run("render", "--size", SIZE, "-o", jpg)
    assert code == 0 and out.strip() == str(jpg)
    notes = [line for line in err.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "a.jpg" in notes[0] and "alpha" in notes[0] and "(1, 1, 1)" in notes[0]
    rgba = np.asarray(Image.open(png)).astype(float)
    a = rgba[..., 3:] / 255.0
    want = rgba[..., :3] * a + 255.0 * (1.0 - a)  # render's clear colour is (1, 1, 1, 0)
    got = np.asarray(Image.open(jpg)).astype(float)
    assert np.abs(got - want).mean() < 2.0
    assert (rgba[0, 0, 3], *np.round(got[0, 0])) == (0, 255, 255, 255)


BAD_NAMES = {
    "render -o": (lambda out: ["render", "--size", SIZE, "-o", out], ["x.xyz", "x.gif", "x", "x.mp4"], ".png"),
    "render --animate": (lambda out: ["render", "--size", SIZE, "--animate", out], ["x.avi", "x.png"], ".mp4"),
    "compare -o": (lambda out: ["compare", "ggsample09-bump", "-o", out], ["x.bmp", "x.pdf"], ".png"),
    "homework run -o": (lambda out: ["homework", "run", "-o", out], ["x.tga", "x.svg"], ".png"),
    "homework run --animate": (lambda out: ["homework", "run", "--animate", out], ["x.webm"], ".mp4"),
    "homework check --diff": (lambda out: ["homework", "check", "--diff", out], ["x.txt"], ".png"),
}


@pytest.mark.parametrize("command, name", [(c, n) for c, (_, names, _) in BAD_NAMES.items() for n in names])
def test_unknown_names_are_refused_before_any_work(hw, run, no_work, command, name):
    argv, _, choice = BAD_NAMES[command]
    before = sorted(p.name for p in hw.iterdir())
    code, out, err = run(*argv(hw / name))
    assert code == 1
    assert err.count("\n") == 1 and err.startswith("bumpkit: ") and name in err
    assert choice in err and (".jpg" in err if choice == ".png" else ".gif" in err)
    assert sorted(p.name for p in hw.iterdir()) == before


@pytest.mark.parametrize("argv", [["render", "--size", "65x48", "--animate"], ["homework", "run", "--size", "64x47", "--animate"]])
def test_odd_mp4_sizes_are_refused_before_any_work(hw, run, no_work, argv):
    code, _, err = run(*argv, hw / "a.mp4")
    assert code == 1 and "even width and height" in err and err.count("\n") == 1
    assert not (hw / "a.mp4").exists()


# --- the overwrite policy ------------------------------------------------------------------

NAMED = {
    "render -o": lambda f: ["render", "--size", SIZE, "-o", f / "a.png"],
    "render --animate": lambda f: ["render", "--size", SIZE, "--fps", "1", "--animate", f / "a.gif"],
    "compare -o": lambda f: ["compare", "ggsample09-bump", "--size", SIZE, "-o", f / "a.webp"],
    "homework run -o": lambda f: ["homework", "run", "--size", SIZE, "-o", f / "a.tif"],
    "homework run --animate": lambda f: ["homework", "run", "--size", SIZE, "--fps", "2", "--duration", "1",
                                         "--animate", f / "a.mp4"],
    "homework check --diff": lambda f: ["homework", "check", "--size", SIZE, "--diff", f / "a.jpg"],
    "tangents -o": lambda f: ["tangents", a_gltf(f), "-o", f / "a.glb"],
    "bench --json": lambda f: ["bench", "--only", "tangents", "--json", f / "a.json"],
    "accuracy --json": lambda f: ["accuracy", "--size", SIZE, "--angles", "0", "--layers", "2,2", "--json", f / "a.json"],
    "bake normal -o": lambda f: ["bake", "normal", a_height(f), "-o", f / "a.png"],
}


def a_height(folder):
    from bumpkit.io import write_png

    return write_png(folder / "h.png", np.tile(np.arange(16, dtype=np.uint8) * 16, (16, 1)))


def named_output(argv) -> str:
    return str(argv[-1])


@pytest.mark.parametrize("command", NAMED)
def test_a_named_file_that_exists_is_refused_before_any_work(hw, run, no_work, command):
    argv = NAMED[command](hw)
    target = hw / named_output(argv)
    target.write_bytes(OLD)
    code, _, err = run(*argv)
    assert code == 1, err
    assert err.count("\n") == 1 and str(target) in err and "already exists" in err and "--force" in err
    assert target.read_bytes() == OLD


def _cheap_bench_and_accuracy(monkeypatch):
    """The JSON commands' measurements replaced by a stand-in: what is checked is the file."""
    monkeypatch.setattr("bumpkit.bench.suite.run_suite", lambda plan, progress=None: {"machine": _machine()})
    monkeypatch.setattr("bumpkit.commands.bench.print_report", lambda console, report: None)
    monkeypatch.setattr("bumpkit.analysis.accuracy.measure", lambda *a, **k: {"rows": []})
    monkeypatch.setattr("bumpkit.analysis.accuracy.format_report", lambda report: "accuracy")


def _machine():
    return {"cpu": "x", "cores": 1, "system": "y", "python": "3"}


@pytest.mark.parametrize("command", NAMED)
def test_force_replaces_a_named_file(gl_context, hw, run, monkeypatch, command):
    _cheap_bench_and_accuracy(monkeypatch)
    argv = NAMED[command](hw)
    target = hw / named_output(argv)
    target.write_bytes(OLD)
    code, _, err = run(*argv, "--force")
    assert exit_ok(code, err), err
    data = target.read_bytes()
    assert data != OLD
    suffix = target.suffix.lower()
    if suffix in MAGIC:
        assert MAGIC[suffix](data[:16])
    elif suffix == ".json":
        json.loads(data)
    else:
        assert data[:4] == b"glTF"


def test_an_input_is_never_replaced_even_with_force(hw, run, no_work):
    height = a_height(hw)
    before = height.read_bytes()
    for argv in (["render", "--height", height, "-o", height, "--force"],
                 ["homework", "run", "--height", height, "-o", height, "--force"],
                 ["bake", "normal", height, "-o", height, "--force"]):
        code, _, err = run(*argv)
        assert code == 1 and "refusing to overwrite an input" in err, err
        assert height.read_bytes() == before


OWN = {
    "render": ["render", "--size", SIZE],
    "compare": ["compare", "ggsample09-bump", "--size", SIZE],
    "homework run": ["homework", "run", "--size", SIZE],
    "homework check": ["homework", "check", "--size", SIZE],
    "bench": ["bench", "--only", "tangents"],
    "accuracy": ["accuracy", "--size", SIZE, "--angles", "0", "--layers", "2,2"],
    "demo": ["demo", "--no-view", "--size", SIZE, "--fps", "2", "--seconds", "1"],
}


@pytest.mark.parametrize("command", OWN)
def test_a_command_replaces_its_own_files_when_run_again(gl_context, hw, run, monkeypatch, command):
    _cheap_bench_and_accuracy(monkeypatch)
    for attempt in range(2):
        code, _, err = run(*OWN[command])
        assert exit_ok(code, err), f"run {attempt + 1}: {err}"
    written = sorted(p.name for p in hw.rglob("*") if p.is_file() and p.name not in (VERTEX_FILE, FRAGMENT_FILE))
    expected = {
        "render": ["ggsample09-bump.png"],
        "compare": ["compare-ggsample09-ggsample09-bump.png"],
        "homework run": ["ggsample09.png"],
        "homework check": ["ggsample09-diff.png"],
        "bench": ["bumpkit-bench.json"],
        "accuracy": ["bumpkit-accuracy.json"],
        "demo": ["compare.png", "turntable.gif", "turntable.mp4"],
    }[command]
    assert written == expected


def test_view_refuses_a_script_output_that_exists_unless_forced(tmp_path):
    from bumpkit.commands.view import view_options
    from bumpkit.errors import OutputError

    shot, state = tmp_path / "shot.png", tmp_path / "state.json"
    shot.write_bytes(OLD)
    script = tmp_path / "s.txt"
    script.write_text(f"frames 1\nscreenshot {shot}\nsave-state {state}\nquit\n")
    with pytest.raises(OutputError, match="shot.png: already exists.*--force"):
        view_options(build_parser().parse_args(["view", "--script", str(script)]))
    assert view_options(build_parser().parse_args(["view", "--script", str(script), "--force"])).script is not None
    assert shot.read_bytes() == OLD  # only checked: nothing is written before the window runs


def test_view_script_screenshot_names_are_pictures(tmp_path):
    from bumpkit.errors import InputError
    from bumpkit.viewer.script import parse_script

    script = tmp_path / "s.txt"
    script.write_text("frames 1\nscreenshot shot.bmp view\n")
    with pytest.raises(InputError) as caught:
        parse_script(script)
    message = str(caught.value)
    assert message.startswith(f"{script}:2: ") and "shot.bmp" in message and ".png" in message and ".jpg" in message
    script.write_text("screenshot shot.webp view\nscreenshot shot.JPEG\n")
    assert [s.args[0] for s in parse_script(script).steps] == ["shot.webp", "shot.JPEG"]
