"""`bumpkit render` in Japanese (BUMPKIT_LANG=ja): what it says about a model or a scene.

Every kind of message the render command prints about its scene and its model file: a
value each of its options refuses and every option rule (read from the parser itself, so
that a new option is covered as it comes); a scene option given where it changes nothing;
each kind of bad model file (missing, a folder, not a model, a broken GLB, broken JSON, a
required extension, a missing buffer or texture, a bad OBJ line); an extra that is not installed
(exit status 3); and the notes of a drawn model (an extension in extensionsUsed that
bumpkit does not draw, which lights light it). Each line is told without an English
sentence left: the option names, values, file names and glTF's own names stay as they are
(:func:`english` of the homework errors' test)."""

from __future__ import annotations

import re
import sys

import pytest

from bumpkit import i18n
from bumpkit.cli import build_parser, command_parsers, main
from tests.homework.test_japanese_errors import _refused_value, _without_usage
from tests.homework.test_japanese_errors import english as english_words
from tests.mesh.gltf_builder import quad_builder

GLTF_NAMES = re.compile(r"\b\w+=\S+|\bbumpkit(?:\.\w+)+|\b(?:KHR|EXT)_\w+|\b[a-z]+(?:_[a-z0-9]+)+\b|\S+\|\S+"
                        r"|\b[a-z]+[A-Z]\w*\b|\b[a-z]+\.[a-z]\w*\b|\bglTF(?: 2\.0)?\b|\bGLB\b|\bOBJ\b|\bJSON\b|\bTOML\b"
                        r"|\bglTF default material\b|\bmaterial:[^;:,)（）、。]+"
                        r"|\b(?:buffer|mesh|node|accessor|texture|image|material|camera|skin|animation) \d+|\buri\b"
                        r"|\bmesh '[^']*' primitive \d+|\b[a-z]+:[a-z]+(?:;[a-z]+)*\b"
                        r"|\((?:directional|point|spot)\)|\bDraco(?:Py)?\b|\bmeshopt\b|\bbumpkit(?: \w+)?\b|\bpip install\b"
                        r"|\by-(?:up|down)\b|\b(?:OpenGL|DirectX|Blender)\b")
"""What a model's message keeps as it is besides :func:`english_words`'s: glTF's names
(extensionsUsed, KHR_lights_punctual, asset.version, buffer 0, mesh 'a' primitive 0, uri,
a light's type), a URL's syntax (name:x;y;z), a material's name and its parameters
(base_color_factor), keyword=value, alternatives (default|both), bumpkit's modules and
commands, a normal map's Y conventions (y-up, DirectX)."""


def bumpkit_names() -> set[str]:
    """The names bumpkit gives its choices, which a message quotes as they are: techniques,
    presets, built-in materials and stages, scene options (as keywords), parameters and their
    choices, map kinds, the choices of --lights and --background (read from their registries)."""
    from bumpkit.map_kinds import MAP_KINDS
    from bumpkit.scenes.library import MATERIALS, STAGES
    from bumpkit.scenes.options import SCENE_OPTIONS
    from bumpkit.techniques import CATALOGUE, LIGHTING_PARAMETERS, PRESETS
    from bumpkit.validation import BACKGROUNDS, LIGHT_CHOICES

    names = set(CATALOGUE) | set(PRESETS) | set(MATERIALS) | set(STAGES) | set(MAP_KINDS) | set(LIGHT_CHOICES)
    names |= set(BACKGROUNDS) | {o.name for o in SCENE_OPTIONS} | {o.flag.lstrip("-") for o in SCENE_OPTIONS}
    for parameter in [p for t in CATALOGUE.values() for p in t.all_parameters()] + list(LIGHTING_PARAMETERS):
        names.add(parameter.name)
        names |= set(getattr(parameter, "options", None) or ())
    return names


NAMES = bumpkit_names()


def english(line: str, given: list[str] = (), quoted: list[str] = ()) -> list[str]:
    """The English words of ``line`` (:func:`english_words`) once glTF's and bumpkit's own
    names, and ``quoted`` (a parser's own words, which bumpkit quotes), are taken out."""
    for text in quoted:
        line = line.replace(text, " ")
    line = GLTF_NAMES.sub(" ", line)
    line = re.sub(r"[\w:-]+", lambda m: " " if m.group() in NAMES else m.group(), line)
    return english_words(line, [part for word in given for part in word.split("=")])


def _render_parser():
    return next(parser for words, parser in command_parsers(build_parser(["render"])) if words == ("render",))


def option_cases() -> list[tuple[str, list[str]]]:
    """A refused value of each option of `bumpkit render`, each option rule broken, and an
    unknown option."""
    from bumpkit.commands.option_rules import rules_of

    parser = _render_parser()
    found = [("unknown option", ["render", "--nope"])]
    for action in parser._actions:
        if not action.option_strings or action.nargs == 0 or action.help == "==SUPPRESS==":
            continue
        flag = action.option_strings[-1]
        if _refused_value(action) is not None:
            found.append((f"{flag} nope", ["render", flag, "nope"]))
    for kind, option, other, why, unless in rules_of(parser):
        value = [] if parser._option_string_actions[option].nargs == 0 else ["1"]
        if kind == "needs":
            found.append((f"{option} without {other}", ["render", option, *value]))
        else:
            found.append((f"{option} with {other}", ["render", option, *value, other, "x.mp4"]))
    return found


SCENE_CASES = [
    ("--lights on a stage", ["render", "--lights", "file"]),
    ("--camera on a stage", ["render", "--camera", "0"]),
    ("--animation on a stage", ["render", "--animation", "0"]),
    ("--file-scene on a stage", ["render", "--file-scene", "0"]),
    ("--allow-external-files on a stage", ["render", "--allow-external-files"]),
    ("--preset with a model", ["render", "--mesh", "ok.glb", "--preset", "ggsample09-bump"]),
    ("--height with a model", ["render", "--mesh", "ok.glb", "--height", "ok.png"]),
    ("--nz with a model", ["render", "--mesh", "ok.glb", "--nz", "3"]),
    ("--environment under blinn-phong", ["render", "--mesh", "ok.glb", "--environment", "none", "--lighting", "blinn-phong"]),
    ("--animation of a still model", ["render", "--mesh", "ok.glb", "--animation", "0"]),
    ("--time on a still model", ["render", "--mesh", "ok.glb", "--time", "0.3"]),
    ("--seconds on a still model", ["render", "--mesh", "ok.glb", "--seconds", "2"]),
    ("--lights file on a model without lights", ["render", "--mesh", "ok.glb", "--lights", "file"]),
    ("--set a parameter no material takes", ["render", "--mesh", "ok.glb", "--set", "nope=1"]),
    ("--map a kind the technique does not read", ["render", "--map", "emission=ok.png"]),
    ("--camera a model does not have", ["render", "--mesh", "ok.glb", "--camera", "3"]),
    ("--camera with --view", ["render", "--mesh", "ok.glb", "--camera", "0", "--view", "30,20"]),
    ("--animate to a format bumpkit does not write", ["render", "--animate", "out.avi"]),
    ("--background env without an environment", ["render", "--background", "env", "--environment", "none"]),
    ("--file-scene a model does not have", ["render", "--mesh", "ok.glb", "--file-scene", "4"]),
]
"""A scene choice where it changes nothing (bumpkit.scenes.applies), and what a model has not."""

FILE_CASES = [
    ("a model that is not there", ["render", "--mesh", "missing.glb"]),
    ("a model that is a folder", ["render", "--mesh", "folder.glb"]),
    ("a model of an unknown kind", ["render", "--mesh", "model.xyz"]),
    ("a GLB that is not one", ["render", "--mesh", "junk.glb"]),
    ("a GLB cut short", ["render", "--mesh", "short.glb"]),
    ("a glTF of broken JSON", ["render", "--mesh", "junk.gltf"]),
    ("a glTF of another version", ["render", "--mesh", "version.gltf"]),
    ("a required extension", ["render", "--mesh", "required.glb"]),
    ("a buffer file that is not there", ["render", "--mesh", "nobin.gltf"]),
    ("a file outside the model's folder", ["render", "--mesh", "outside.gltf"]),
    ("a texture file that is not there", ["render", "--mesh", "notexture.gltf"]),
    ("an OBJ with a bad line", ["render", "--mesh", "bad.obj"]),
    ("an OBJ without faces", ["render", "--mesh", "empty.obj"]),
    ("a Draco model without DracoPy", ["render", "--mesh", "draco.glb"]),
]
"""Each kind of bad model file (bumpkit.mesh), the missing extra's exit status 3 too."""

NOTE_CASES = [
    ("an extension bumpkit does not draw", ["render", "--mesh", "optional.glb", "-o", "out.png", "--size", "32x24"]),
    ("the lights a model is lit by", ["render", "--mesh", "lit.glb", "-o", "lit.png", "--size", "32x24"]),
    ("a colour map without alpha for a cutout", ["render", "--preset", "cutout", "--color", "ok.png", "-o", "cut.png",
                                                  "--size", "32x24"]),
    ("a normal map of the other Y convention", ["render", "--preset", "normal-map", "--normal", "ydown.png", "-o", "y.png",
                                                "--size", "32x24"]),
    ("the lights a technique leaves out", ["render", "--mesh", "lit.glb", "--technique", "gouraud", "-o", "lit2.png",
                                           "--size", "32x24"]),
]
"""A model drawn: the notes it prints (exit status 0)."""

CASES = option_cases() + SCENE_CASES + FILE_CASES


def _write_models(folder) -> None:
    import numpy as np
    from PIL import Image

    quad_builder().write_glb(folder / "ok.glb")
    Image.fromarray(np.full((4, 4, 3), 128, np.uint8)).save(folder / "ok.png")
    (folder / "folder.glb").mkdir()
    (folder / "model.xyz").write_text("x\n")
    (folder / "junk.glb").write_bytes(b"not a GLB at all, just text\n")
    (folder / "short.glb").write_bytes((folder / "ok.glb").read_bytes()[:40])
    (folder / "junk.gltf").write_text("{not json")
    (folder / "version.gltf").write_text('{"asset": {"version": "1.0"}}')
    for name, used, required in (("optional.glb", ["EXT_nothing_drawn"], None),
                                 ("required.glb", ["EXT_nothing_drawn"], ["EXT_nothing_drawn"])):
        b = quad_builder()
        b.json["extensionsUsed"] = used
        if required:
            b.json["extensionsRequired"] = required
        b.write_glb(folder / name)
    b = quad_builder()  # its positions only in a Draco bitstream: DracoPy must decode them
    draco = "KHR_draco_mesh_compression"
    b.json["extensionsUsed"] = b.json["extensionsRequired"] = [draco]
    primitive = b.json["meshes"][0]["primitives"][0]
    primitive["extensions"] = {draco: {"bufferView": 0, "attributes": {"POSITION": 0}}}
    del b.json["accessors"][primitive["attributes"]["POSITION"]]["bufferView"]
    b.write_glb(folder / "draco.glb")
    b = quad_builder()  # lit by its own light
    b.json["extensionsUsed"] = ["KHR_lights_punctual"]
    b.json["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "name": "sun0"}]}}
    b.node(extensions={"KHR_lights_punctual": {"light": 0}})
    b.write_glb(folder / "lit.glb")
    quad_builder().write_gltf(folder / "nobin.gltf")
    (folder / "nobin.bin").unlink()
    b = quad_builder()
    b.write_gltf(folder / "outside.gltf")
    text = (folder / "outside.gltf").read_text().replace('"outside.bin"', '"../outside.bin"')
    (folder / "outside.gltf").write_text(text)
    b = quad_builder(material=0)
    b.material(pbrMetallicRoughness={"baseColorTexture": {"index": b.texture(b.png_image(np.zeros((2, 2, 3), np.uint8),
                                                                                      uri="gone.png"))}})
    b.write_gltf(folder / "notexture.gltf")
    (folder / "gone.png").unlink()
    from bumpkit.maps import encode_unorm8, normal_from_height
    from bumpkit.scenes.library import material

    ydown = normal_from_height(material("bricks").height, y="down")
    Image.fromarray(encode_unorm8(ydown)[..., :3]).save(folder / "ydown.png")
    (folder / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 nine\n")
    (folder / "empty.obj").write_text("v 0 0 0\n")


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("render-ja")
    _write_models(folder)
    return folder


@pytest.fixture
def japanese(folder, monkeypatch):
    monkeypatch.chdir(folder)
    monkeypatch.setenv(i18n.ENV, "ja")
    # DracoPy absent, as where the extra is not installed
    monkeypatch.setitem(sys.modules, "DracoPy", None)
    i18n.use(None)
    yield folder
    i18n.use(None)


def _json_says(argv) -> list[str]:
    """What Python's JSON parser says of each file named in ``argv`` that is not JSON: a
    message quotes it as the parser's own words (as homework mode quotes the driver's)."""
    import json
    from pathlib import Path

    said = []
    for word in argv:
        path = Path(word)
        if path.suffix in (".gltf", ".glb") and path.is_file():
            try:
                json.loads(path.read_bytes().decode("utf-8", "replace"))
            except ValueError as exc:
                said.append(str(exc))
    return said


def _run(argv, capsys) -> tuple[int, str]:
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as stop:
        code = stop.code
    return code, capsys.readouterr().err


def test_the_cases_cover_every_kind_of_message():
    names = [name for name, _ in CASES]
    assert len(option_cases()) > 20
    for part in ("--size nope", "--lights nope", "--technique nope", "--fps without --animate", "--time with --animate"):
        assert part in names, part


@pytest.mark.gl
@pytest.mark.parametrize("case", CASES, ids=[name for name, _ in CASES])
def test_a_refusal_of_bumpkit_render_is_told_in_japanese(case, japanese, capsys):
    name, argv = case
    code, err = _run(argv, capsys)
    assert code in (1, 2, 3) and err.strip(), (argv, code, err)
    said = _without_usage(err.splitlines())
    assert len([line for line in said if line.startswith("bumpkit")]) == 1, err  # one line naming the file/option
    assert said and [line for line in said if english(line, argv, _json_says(argv))] == [], argv
    if name == "a Draco model without DracoPy":
        assert code == 3


@pytest.mark.gl
@pytest.mark.parametrize("case", NOTE_CASES, ids=[name for name, _ in NOTE_CASES])
def test_the_notes_of_a_drawn_model_are_japanese(case, japanese, capsys):
    _, argv = case
    code, err = _run(argv, capsys)
    assert code == 0, err
    notes = [line for line in err.splitlines() if line.strip()]
    assert notes and all(line.startswith("bumpkit: 注意: ") for line in notes), err
    assert [line for line in notes if english(line, argv)] == []


def test_the_english_finder_keeps_gltf_names_and_finds_sentences():
    assert english("bumpkit: 注意: a.glb: extensionsUsed の EXT_foo は描きません") == []
    assert english("bumpkit: 注意: a.glb: ignored optional extension(s): EXT_foo") == ["ignored", "optional", "extension"]
