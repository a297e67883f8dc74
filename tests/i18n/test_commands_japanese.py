"""Every command's refusal in Japanese (BUMPKIT_LANG=ja): for each command of ``bumpkit
--help`` a bad input (a missing file, a bad option value, an option that does not apply,
an environment without OpenGL or a display), run in-process in English and in Japanese.
The Japanese line is the catalogue's translation of the English line's msgid with the same
fields (the expected line is made from the catalogue, not written here), and the exit
status is the English one."""

from __future__ import annotations

import pytest

from bumpkit import i18n
from bumpkit.cli import COMMANDS, main
from tests.i18n.test_render_japanese import english


def _text(msgid: str, fields: dict) -> i18n.Text:
    return i18n.Text(msgid, **{k: _text(*v) if isinstance(v, tuple) else v for k, v in fields.items()})


def said(language: str, msgid: str, **fields) -> str:
    """``msgid`` in ``language``, its fields filled (a field given as (msgid, fields) is a
    message itself)."""
    with i18n.speaking(language):
        return _text(msgid, fields).shown()


def usage(prog: str, argument: str, msgid: str, **fields):
    """argparse's error line of ``prog``: ``PROG: error: argument ARG: MESSAGE``."""
    return (N_ERROR, {"prog": prog, "message": (N_ARGUMENT, {"argument": argument, "message": (msgid, fields)})})


N_ERROR = "{prog}: error: {message}"
N_ARGUMENT = "argument {argument}: {message}"
ONE_LINE = "bumpkit: {message}"
NO_CHOICE = "argument {argument}: {value} is not one of the choices ({choices})"


def one_line(msgid: str, **fields):
    return (ONE_LINE, {"message": (msgid, fields)})


CASES = [
    ("bake", ["bake", "normal", "missing.png", "-o", "out.png"], one_line("{path}: no such file", path="missing.png")),
    ("bake", ["bake", "normal", "ok.png", "-o", "out.png", "--blur", "nope"],
     usage("bumpkit bake normal", "--blur", "{text} is not a number", text="'nope'")),
    ("bake", ["bake", "mips", "ok.png", "-o", "mips", "--shininess", "2"], one_line("--shininess needs --toksvig")),
    ("tangents", ["tangents", "missing.gltf", "-o", "out.glb"], one_line("{source}: file not found", source="missing.gltf")),
    ("tangents", ["tangents", "ok.png", "-o", "out.glb"],
     one_line("{source}: not a glTF file (expected .gltf or .glb)", source="ok.png")),
    ("compare", ["compare", "phong"],
     one_line("preset {name} has no comparison preset; name B, or give --set-b", name="phong")),
    ("view", ["view"], one_line("no display: neither DISPLAY nor WAYLAND_DISPLAY is set, so no window can open (run it in "
                                "a desktop session or under xvfb-run; bumpkit render and bumpkit demo write files without "
                                "a display)")),
    ("explain", ["explain", "pom", "--pixel", "nope", "-o", "out"],
     usage("bumpkit explain", "--pixel", "pixel {text} is not X,Y, e.g. 320,240", text="'nope'")),
    ("bench", ["bench", "--gpu-report", "out", "--only", "bake"],
     one_line("--gpu-report times the render part: leave out --only or give --only render")),
    ("web", ["web"], one_line("give -o DIR (write the site) or --serve (serve it), or both")),
    ("accuracy", ["accuracy", "--angles", "x"],
     usage("bumpkit accuracy", "--angles", "angles {text} are not comma-separated numbers, e.g. 0,30,60", text="'x'")),
    ("atlas", ["atlas", "--texels", "x", "-o", "out"],
     usage("bumpkit atlas", "--texels", "texels {text} is not a whole number", text="'x'")),
    ("info", ["info"], one_line("{backend_variable}={raw} is not a context backend; choose {names} or {choices} "
                                "(or unset it)", backend_variable="BUMPKIT_GL_BACKEND", raw="'nope'",
                                names="egl, native", choices="auto")),
    ("completion", ["completion", "nope"],
     (N_ERROR, {"prog": "bumpkit completion", "message": (NO_CHOICE, {"argument": "shell", "value": "'nope'",
                                                                      "choices": "'bash', 'zsh', 'fish'"})})),
    ("homework", ["homework", "check", "--hint", "nope"],
     (N_ERROR, {"prog": "bumpkit homework check",
                "message": ("argument {argument}: {value} is not a whole number", {"argument": "--hint", "value": "'nope'"})})),
]
"""(command, argv, the expected line as (msgid, fields)): a refusal of each command that
has one of its own; render's are tests/i18n/test_render_japanese.py's. An option's value
refused by argparse is ``PROG: error: argument ARG: MESSAGE`` (bumpkit.i18n.help's words
of argparse's errors)."""

SAME_WORDS = [("demo", ["demo", "--size", "nope"]), ("render", ["render", "--size", "nope"])]
"""Commands whose refusals are the shared option checks' (bumpkit.validation): told in
Japanese without an English word left."""


BATCH_LINES = [
    ("a file that is not an image", ["bake", "normal", "junk.png", "-o", "junk-normal.png", "--force"], 1, "err"),
    ("a warning of a worker", ["bake", "mips", "noise.png", "-o", "mips", "--force"], 0, "err"),
    ("the summary line", ["bake", "normal", "ok.png", "-o", "baked.png", "--force"], 0, "out"),
]
"""bake's lines made in its worker processes (an error, a warning) and its summary: the
worker's messages come back as messages and are told in the command's language."""


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    import numpy as np
    from PIL import Image

    folder = tmp_path_factory.mktemp("commands-ja")
    Image.fromarray(np.full((4, 4), 128, np.uint8)).save(folder / "ok.png")
    Image.fromarray(np.random.default_rng(1).integers(0, 255, (8, 8, 3), np.uint8)).save(folder / "noise.png")
    (folder / "junk.png").write_text("not a picture\n")
    return folder


@pytest.fixture
def place(folder, monkeypatch):
    monkeypatch.chdir(folder)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("BUMPKIT_GL_BACKEND", "nope")  # no OpenGL context can be made: info's refusal
    i18n.use(None)
    yield folder
    i18n.use(None)


def _run(argv, language, capsys, monkeypatch) -> tuple[int, str]:
    monkeypatch.setenv(i18n.ENV, language)
    capsys.readouterr()
    try:
        code = main(list(argv))
    except SystemExit as stop:
        code = stop.code
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    return code, lines[-1] if lines else ""


def test_every_command_has_a_case():
    assert {command for command, _, _ in CASES} | {command for command, _ in SAME_WORDS} | {"render"} == set(COMMANDS)


@pytest.mark.parametrize("command, argv, expected", CASES, ids=[" ".join(argv) for _, argv, _ in CASES])
def test_a_refusal_of_each_command_is_the_catalogues_japanese(command, argv, expected, place, capsys, monkeypatch):
    msgid, fields = expected
    code_en, line_en = _run(argv, "en", capsys, monkeypatch)
    code_ja, line_ja = _run(argv, "ja", capsys, monkeypatch)
    if msgid == ONE_LINE:  # the case names the message the command says
        assert line_en == said("en", msgid, **fields)
    else:  # argparse's own English, which bumpkit's catalogue words again
        assert line_en.startswith(f"{fields['prog']}: error: argument ") and "'" in line_en
    assert line_ja == said("ja", msgid, **fields) != line_en
    assert code_ja == code_en and code_en in (1, 2, 3)


@pytest.mark.parametrize("command, argv", SAME_WORDS, ids=[" ".join(argv) for _, argv in SAME_WORDS])
def test_a_shared_refusal_is_japanese(command, argv, place, capsys, monkeypatch):
    code_en, line_en = _run(argv, "en", capsys, monkeypatch)
    code_ja, line_ja = _run(argv, "ja", capsys, monkeypatch)
    assert code_ja == code_en == 2 and line_ja.startswith(f"bumpkit {command}: エラー: ")
    assert english(line_ja, argv) == [] and english(line_en, argv)


def test_no_opengl_is_told_in_japanese(place, capsys, monkeypatch):
    """No EGL library to load: the line names it and what to install, in Japanese."""
    monkeypatch.setenv("BUMPKIT_GL_BACKEND", "egl")
    monkeypatch.setenv("BUMPKIT_LIBEGL", str(place / "no-libEGL.so"))
    code_en, line_en = _run(["info"], "en", capsys, monkeypatch)
    code_ja, line_ja = _run(["info"], "ja", capsys, monkeypatch)
    from bumpkit.gl.backends import EGL_HINT

    reason = ("{library} could not be loaded", {"library": str(place / "no-libEGL.so")})
    expected = one_line("no OpenGL: {reason}; {install_hint}", reason=reason,
                        install_hint=(EGL_HINT.msgid, {}))
    assert (line_en, line_ja) == (said("en", expected[0], **expected[1]), said("ja", expected[0], **expected[1]))
    assert code_ja == code_en == 3


@pytest.mark.parametrize("case", BATCH_LINES, ids=[name for name, *_ in BATCH_LINES])
def test_the_lines_of_bakes_workers_are_japanese(case, place, capsys, monkeypatch):
    _, argv, status, stream = case
    lines = {}
    for language in ("en", "ja"):
        monkeypatch.setenv(i18n.ENV, language)
        capsys.readouterr()
        assert main(argv) == status
        said_lines = getattr(capsys.readouterr(), stream).splitlines()
        lines[language] = said_lines[-1] if stream == "out" else said_lines[0]
    assert lines["ja"] != lines["en"] and english(lines["en"], argv, ["Mpx/s"])
    assert english(lines["ja"], argv, ["Mpx/s"]) == []


@pytest.mark.gl
def test_a_material_library_that_is_not_there_is_told_in_japanese(place, capsys, monkeypatch):
    (place / "lib.obj").write_text("mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                                   "usemtl a\nf 1/1/1 2/2/1 3/3/1\n")
    monkeypatch.delenv("BUMPKIT_GL_BACKEND")
    argv = ["render", "--mesh", "lib.obj", "-o", "lib.png", "--size", "32x24"]
    code_en, line_en = _run(argv, "en", capsys, monkeypatch)
    code_ja, line_ja = _run(argv, "ja", capsys, monkeypatch)
    expected = one_line("{path}: material library not found", path="gone.mtl")
    assert (line_en, line_ja) == (said("en", *expected[:1], **expected[1]), said("ja", *expected[:1], **expected[1]))
    assert code_ja == code_en == 1


def test_every_way_of_having_no_opengl_is_japanese(monkeypatch):
    """The one line when no context can be made, each way it is made (bumpkit.gl.context):
    an older OpenGL offered, every backend failing, one failing (its install hint): in
    Japanese, the drivers' and libraries' names kept."""
    from bumpkit.gl import context
    from bumpkit.gl.backends import EGL, NATIVE

    monkeypatch.delenv("MESA_GL_VERSION_OVERRIDE", raising=False)
    failures = [context._Failure(EGL, "EGL", i18n.Text("EGL found no device (no EGL vendor or driver)")),
                context._Failure(NATIVE, "GLX", i18n.Text("no X display: DISPLAY is unset"))]
    lines = [context._too_old(410, 330, "llvmpipe, 3.3 Mesa"), context._unavailable(failures, 410),
             context._unavailable(failures[1:], 410)]
    with i18n.speaking("ja"):
        said = [i18n.shown(line) for line in lines]
    kept = ["llvmpipe", "Mesa", "OpenGL", "EGL", "GLX", "DISPLAY", "xvfb-run", "sudo apt install", "libgl1",
            "libglx-mesa0", "libegl1", "libgl1-mesa-dri", "Debian/Ubuntu", "core", "GPU", "X"]
    assert [english(line, kept) for line in said] == [[], [], []]
    assert all(english(str(line), kept) for line in lines)  # the English lines are sentences


@pytest.mark.gl
def test_info_speaks_japanese(place, capsys, monkeypatch):
    """``bumpkit info``'s headings and words (yes, first choice) as the catalogue has them,
    the driver's own names as they are."""
    monkeypatch.delenv("BUMPKIT_GL_BACKEND")
    lines = {}
    for language in ("en", "ja"):
        monkeypatch.setenv(i18n.ENV, language)
        capsys.readouterr()
        assert main(["info"]) == 0
        lines[language] = capsys.readouterr().out.splitlines()
    assert len(lines["ja"]) == len(lines["en"]) > 8
    rows = [line.split("  ", 1) for line in lines["ja"]]
    headings, values = [key.strip() for key, _ in rows], [value.strip() for _, value in rows]
    assert said("ja", "renderer") in headings and said("ja", "OpenGL version") in headings
    assert [key for key in headings if english(key)] == []
    ours = [value for key, value in zip(headings, values) if key in (said("ja", "context"), said("ja", "compute shaders"))]
    assert len(ours) == 2 and [value for value in ours if english(value)] == []
