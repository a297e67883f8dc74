"""One rule for every output a command names (bumpkit.io.output_names): a suffix writes the
format it names or is a one-line error listing the option's choices; a folder is made only
by an option that writes folders, and only for a name without a suffix; an empty name is
refused. Checked over every output option of every command, with every suffix."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest

from bumpkit.cli import build_parser, command_parsers, main
from bumpkit.errors import OutputError
from bumpkit.io.output_names import (
    FOLDER, OUTPUT_KINDS, OUTPUT_KINDS_DEFAULT, output_choices, output_kind, path_argument,
)

SUFFIXES = sorted({s for _, suffixes in OUTPUT_KINDS.values() for s in suffixes}
                  | {".tga", ".bmp", ".txt", ".svg", ".pdf", ".TGA", ".PNG", ""})


def declared_outputs():
    """(command words, dest, option, kinds) for every output option the commands declare."""
    for prog, parser in command_parsers():
        for dest, (option, kinds) in (parser.get_default(OUTPUT_KINDS_DEFAULT) or {}).items():
            yield prog, dest, option, kinds


OUTPUT_WORDS = ("output", "json", "diff", "animate", "gpu_report", "screenshot", "dir")


def test_every_option_that_names_an_output_is_declared_with_its_kinds():
    declared = {(prog, dest) for prog, dest, _, _ in declared_outputs()}
    for prog, parser in command_parsers():
        for action in parser._actions:
            looks_like_output = "-o" in action.option_strings or any(w in action.dest for w in OUTPUT_WORDS)
            if looks_like_output and action.type is path_argument:
                assert (prog, action.dest) in declared, f"bumpkit {' '.join(prog)} {action.dest}: not declared"


def test_every_path_option_refuses_an_empty_name():
    for prog, parser in command_parsers():
        for action in parser._actions:
            if action.type is Path:
                pytest.fail(f"bumpkit {' '.join(prog)} {action.dest}: type=Path takes '' as the current folder")
            if action.type is path_argument:
                with pytest.raises(argparse.ArgumentTypeError, match="empty name"):
                    action.type("")


# the smallest command line that parses, with OUT as the declared output
COMMAND_LINES = {
    (("render",), "output"): lambda out: ["render", "-o", out],
    (("render",), "animate"): lambda out: ["render", "--animate", out],
    (("compare",), "output"): lambda out: ["compare", "ggsample09-bump", "-o", out],
    (("demo",), "output_dir"): lambda out: ["demo", "--no-view", "--output-dir", out],
    (("view",), "screenshot_dir"): lambda out: ["view", "--screenshot-dir", out],
    (("bake", "normal"), "output"): lambda out: ["bake", "normal", "h.png", "-o", out],
    (("bake", "blinn"), "output"): lambda out: ["bake", "blinn", "h.png", "-o", out],
    (("bake", "height"), "output"): lambda out: ["bake", "height", "n.png", "-o", out],
    (("bake", "mips"), "output"): lambda out: ["bake", "mips", "n.png", "-o", out],
    (("bake", "cubemap"), "output"): lambda out: ["bake", "cubemap", "--size", "4", "-o", out],
    (("tangents",), "output"): lambda out: ["tangents", "m.glb", "-o", out],
    (("homework", "init"), "dir"): lambda out: ["homework", "init", out],
    (("homework", "run"), "output"): lambda out: ["homework", "run", "-o", out],
    (("homework", "run"), "animate"): lambda out: ["homework", "run", "--animate", out],
    (("homework", "check"), "diff"): lambda out: ["homework", "check", "--diff", out],
    (("homework", "grade"), "output_dir"): lambda out: ["homework", "grade", "subs", "-o", out],
    (("explain",), "output"): lambda out: ["explain", "pom", "--pixel", "1,1", "-o", out],
    (("accuracy",), "json"): lambda out: ["accuracy", "--json", out],
    (("atlas",), "output"): lambda out: ["atlas", "-o", out],
    (("web",), "output"): lambda out: ["web", "-o", out],
    (("bench",), "json"): lambda out: ["bench", "--json", out],
    (("bench",), "gpu_report"): lambda out: ["bench", "--gpu-report", out],
}


def test_the_table_here_covers_every_declared_output():
    assert {(prog, dest) for prog, dest, _, _ in declared_outputs()} == set(COMMAND_LINES)


def cases():
    for prog, dest, option, kinds in declared_outputs():
        for suffix in SUFFIXES:
            yield pytest.param(prog, dest, option, kinds, suffix, id=f"{' '.join(prog)} {option} out{suffix}")


def accepted(kinds, suffix) -> bool:
    if suffix == "":
        return FOLDER in kinds
    return any(suffix.lower() in OUTPUT_KINDS[kind][1] for kind in kinds if kind != FOLDER)


@pytest.mark.parametrize("prog, dest, option, kinds, suffix", list(cases()))
def test_every_output_option_with_every_suffix(tmp_path, monkeypatch, capsys, prog, dest, option, kinds, suffix):
    """A refused name: status 1, one line naming the file, the option and every choice,
    before the command starts, nothing created. An accepted one reaches the command."""
    monkeypatch.chdir(tmp_path)
    started = []
    argv = [str(a) for a in COMMAND_LINES[(prog, dest)]("out" + suffix)]
    args = build_parser(argv).parse_args(argv)
    monkeypatch.setattr(args, "run", lambda a: started.append(a) or 0)
    monkeypatch.setattr("bumpkit.cli.build_parser", lambda argv=None: _Fixed(args))
    code = main(argv)
    err = capsys.readouterr().err
    if accepted(kinds, suffix):
        assert code == 0 and started, err
    else:
        assert code == 1 and not started
        assert err.count("\n") == 1 and err.startswith(f"bumpkit: out{suffix}: {option} writes ")
        assert f"(choose {output_choices(kinds)})" in err
    assert list(tmp_path.iterdir()) == []


class _Fixed:
    """A parser that returns these parsed arguments (the command's own run replaced)."""

    def __init__(self, args):
        self.args = args

    def parse_args(self, argv):
        return self.args


def test_an_existing_folder_is_a_folder_whatever_its_name(tmp_path):
    folder = tmp_path / "maps.v2"
    folder.mkdir()
    assert output_kind(folder, ("map", FOLDER), "-o") == FOLDER
    with pytest.raises(OutputError, match=r"maps\.v3: -o writes a map or a folder, not '\.v3'"):
        output_kind(tmp_path / "maps.v3", ("map", FOLDER), "-o")


def test_an_empty_name_is_a_usage_error_naming_the_option(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        main(["render", "-o", ""])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "argument -o/--output: '' is an empty name" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".tga", ".tif", ".jpg", ".bmp"])
def test_bake_refuses_a_picture_suffix_it_does_not_write_and_makes_no_folder(tmp_path, monkeypatch, capsys, suffix):
    from bumpkit.io import write_png

    monkeypatch.chdir(tmp_path)
    write_png(tmp_path / "photo.png", np.tile(np.arange(16, dtype=np.uint8) * 16, (16, 1)))
    assert main(["bake", "normal", "photo.png", "-o", f"n{suffix}"]) == 1
    assert ".png, .exr, .npy" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["photo.png"]


@pytest.mark.parametrize("name, written", [("n.png", "n.png"), ("n.exr", "n.exr"), ("n.npy", "n.npy"),
                                           ("n", "n/photo_normal.png")])
def test_bake_writes_what_the_name_says(tmp_path, monkeypatch, name, written):
    from bumpkit.io import write_png

    monkeypatch.chdir(tmp_path)
    write_png(tmp_path / "photo.png", np.tile(np.arange(16, dtype=np.uint8) * 16, (16, 1)))
    assert main(["bake", "normal", "photo.png", "-o", name]) == 0
    magic = {".png": b"\x89PNG", ".exr": b"\x76\x2f\x31\x01", ".npy": b"\x93NUMPY"}
    data = (tmp_path / written).read_bytes()
    assert data.startswith(magic[(tmp_path / written).suffix])


# every way a command with a choice of kinds can be asked for a folder: several inputs, a
# folder of inputs, the cube map's faces, the mip chain
FOLDER_WRITERS = {
    "bake normal, two inputs": lambda out: ["bake", "normal", "a.png", "b.png", "-o", out],
    "bake normal, a folder of inputs": lambda out: ["bake", "normal", "inputs", "-o", out],
    "bake height, two inputs": lambda out: ["bake", "height", "a.png", "b.png", "-o", out],
    "bake mips": lambda out: ["bake", "mips", "a.png", "-o", out],
    "bake cubemap faces": lambda out: ["bake", "cubemap", "--size", "4", "-o", out],
    "bake cubemap faces, by name": lambda out: ["bake", "cubemap", "--size", "4", "--layout", "faces", "-o", out],
}


@pytest.mark.parametrize("suffix", [".png", ".exr", ".npy", ".tga"])
@pytest.mark.parametrize("command", FOLDER_WRITERS)
def test_no_command_makes_a_folder_whose_name_has_a_suffix(tmp_path, monkeypatch, capsys, command, suffix):
    from bumpkit.io import write_png

    monkeypatch.chdir(tmp_path)
    (tmp_path / "inputs").mkdir()
    for name in ("a.png", "b.png", "inputs/c.png"):
        write_png(tmp_path / name, np.full((8, 8, 3), (128, 128, 255), np.uint8))
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(FOLDER_WRITERS[command](f"out{suffix}")) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"out{suffix}" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before
