"""No option is silently ignored: for every option of the commands that draw a scene, in
every context (a preset, a built-in stage, a model file), giving it changes the output, or
the command refuses it (status 1 or 2) or warns about it, in one line naming the option.

The table below gives each option a value that differs from its default; a new option that
is not in the table fails :func:`test_the_table_covers_every_option`. Options that only
shape how the command runs, not what it draws, are listed apart with the reason.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np
import pytest

from bumpkit.cli import build_parser, main

DATA = Path(__file__).resolve().parents[1] / "data" / "conformance"
MODEL = DATA / "NormalTangentTest" / "NormalTangentTest.glb"
SIZE = ["--size", "48x36"]

CONTEXTS = {
    "preset": [],
    "stage": ["--mesh", "plane"],
    "model": ["--mesh", "{model}"],
}
"""What the scene is: the default preset, a built-in stage, a glTF model file."""

# option -> the arguments that give it a value other than its default ({tmp}: files made below)
VALUES = {
    "--preset": ["--preset", "relief"],
    "--technique": ["--technique", "pom"],
    "--set": ["--set", "normal_scale=0.3"],
    "--scene": ["--scene", "{tmp}/scene.toml"],
    "--time": ["--time", "0.3"],
    "--seconds": ["--seconds", "1.7"],
    "--color": ["--color", "{tmp}/color.png"],
    "--height": ["--height", "{tmp}/height.png"],
    "--normal": ["--normal", "{tmp}/normal.png"],
    "--material": ["--material", "bricks"],
    "--mesh": ["--mesh", "wall"],
    "--nz": ["--nz", "2"],
    "--normal-format": ["--normal-format", "rgba32f"],
    "--allow-external-files": ["--allow-external-files"],
    "--environment": ["--environment", "none"],
    "--background": ["--background", "env"],
    "--view": ["--view", "40,25"],
    "--distance": ["--distance", "9"],
    "--fov": ["--fov", "20"],
    "--camera": ["--camera", "0"],
    "--lighting": ["--lighting", "pbr"],
    "--fps": ["--fps", "10"],
}

IN_CONTEXT = {
    ("model", "--lighting"): ["--lighting", "blinn-phong"],  # pbr is a glTF model's own
}
"""A value other than the context's own default."""

PERMISSIONS = {
    ("model", "--allow-external-files"): "lets a model read files outside its folder (tests/mesh: the file reads them)",
}
"""Options that permit something the input may not need: applied where there is a model."""

NOT_DRAWN = {
    "--help": "prints the help",
    "--list-presets": "prints the list instead of drawing",
    "--list-techniques": "prints the list instead of drawing",
    "--size": "the picture's size (its shape changes: checked by the output tests)",
    "--output": "where the picture goes (tests/cli/test_output_names.py)",
    "--animate": "an animation instead of a picture (tests/cli/test_outputs_cli.py)",
    "--force": "permission to replace a file (tests/cli/test_outputs_cli.py)",
}


def options_of(command: str) -> set[str]:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return {action.option_strings[0] if action.option_strings[0] != "--param" else "--set"
            for action in sub.choices[command]._actions if action.option_strings}


def test_the_table_covers_every_option():
    options = {o if not o.startswith("-h") else "--help" for o in options_of("render")}
    options = {"--output" if o == "-o" else o for o in options}
    assert options - set(VALUES) - set(NOT_DRAWN) == set()


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    from bumpkit.io import write_png

    folder = tmp_path_factory.mktemp("inputs")
    y, x = np.mgrid[0:32, 0:32]
    write_png(folder / "color.png", np.stack([x * 8, y * 8, (x ^ y) * 8], axis=2).astype(np.uint8))
    write_png(folder / "height.png", (((x // 8 + y // 8) % 2) * 200 + 20).astype(np.uint8))
    assert main(["bake", "normal", str(folder / "height.png"), "-o", str(folder / "normal.png")]) == 0
    (folder / "scene.toml").write_text('technique = "relief"\nmaterial = "cobblestones"\n')
    shutil.copy(MODEL, folder / MODEL.name)
    return folder


def draw(argv, tmp_path, gl_context, capsys, name):
    out = tmp_path / f"{name}.png"
    code = main(["render", *argv, *SIZE, "-o", str(out)])
    gl_context.__enter__()  # the command made its own context current
    _, err = capsys.readouterr()
    from bumpkit.io import read_image

    return code, err, (read_image(out, channels=4) if code == 0 and out.exists() else None)


def cases():
    for context in CONTEXTS:
        for option in VALUES:
            if (context, option) not in PERMISSIONS:
                yield pytest.param(context, option, id=f"{context} {option}")


@pytest.mark.parametrize("context, option", list(cases()))
def test_an_option_changes_the_picture_or_is_refused_or_warned_about(gl_context, files, tmp_path, capsys,
                                                                     context, option):
    def filled(args):
        return [a.format(tmp=files, model=files / MODEL.name) for a in args]

    base_args = filled(CONTEXTS[context])
    if option == "--mesh" and context != "preset":
        base_args = []  # --mesh is the context itself: given once
    code, err, base = draw(base_args, tmp_path, gl_context, capsys, "base")
    assert code == 0, err
    given = IN_CONTEXT.get((context, option), VALUES[option])
    code, err, picture = draw(base_args + filled(given), tmp_path, gl_context, capsys, "with")
    lines = [line for line in err.splitlines() if line.strip()]
    named = [line for line in lines if option in line or option.lstrip("-") in line]
    if code != 0:
        assert len(lines) >= 1 and named, f"{option} refused without naming it: {err!r}"
        return
    if named:
        assert all(line.startswith("bumpkit: ") for line in named), err
        return
    assert picture is not None
    assert picture.shape != base.shape or not np.array_equal(picture, base), \
        f"{option} in the {context} context: the same picture, and no word about it"
