"""One value check for every way in: the same bad value given as a command-line option, a
scene file key, a Python API argument and a viewer action or ``--script`` line is refused
with the same one-line message (bumpkit.validation and the parameters' own checks).

Through the command line a refused option is a usage error (exit status 2, whether
argparse or the command refuses it); a scene file is an input file (exit status 1, the
message prefixed by its path). Nothing here needs OpenGL: every value is refused before a
context is made.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Callable

import pytest

from bumpkit import validation
from bumpkit.cli import main
from bumpkit.errors import InputError
from bumpkit.render import ggsample09_scene
from bumpkit.render.camera import Camera
from bumpkit.techniques import get_preset, get_technique

SCENE = ggsample09_scene()


@dataclass
class Way:
    """The same bad value, given each way bumpkit takes one (None: that way has no such setting)."""

    message: str                                   # the one-line message, word for word
    cli: list[str] | None = None                   # ``bumpkit render`` arguments
    toml: str | None = None                        # a scene file
    api: list[Callable[[], object]] = field(default_factory=list)
    viewer: list[Callable[[object], object]] = field(default_factory=list)   # on a ViewerState
    script: str | None = None                      # a --script line


def _state(technique: str = "phong"):
    from bumpkit.viewer.state import initial_state

    return initial_state(SCENE, left=(technique, {}))


MATERIALS = "backdrop, bricks, cobblestones, flames, gloss-tiles, lattice, planet, planet-decal, planet-glass, " \
            "planet-noise, planet-specular, white"

CASES = {
    "time below 0": Way(
        "time -1: must be a finite number >= 0",
        cli=["--time", "-1"], toml="time = -1",
        api=[lambda: SCENE.model(-1), lambda: validation.phase(-1)],
        viewer=[lambda s: s.clock.scrub(-1)], script="phase -1"),
    "time nan": Way(
        "time nan: must be a finite number >= 0",
        cli=["--time", "nan"], toml="time = nan",
        api=[lambda: SCENE.model(math.nan)], viewer=[lambda s: s.clock.scrub(math.nan)], script="phase nan"),
    "time infinite": Way(
        "time inf: must be a finite number >= 0",
        cli=["--time", "inf"], toml="time = inf",
        api=[lambda: SCENE.model(math.inf)], viewer=[lambda s: s.clock.scrub(math.inf)], script="phase inf"),
    "time not a number": Way(
        "time 'abc': must be a finite number >= 0",
        cli=["--time", "abc"], toml='time = "abc"',
        api=[lambda: SCENE.model("abc")], viewer=[lambda s: s.clock.scrub("abc")], script="phase abc"),
    "time a list": Way(
        "time [1]: must be a finite number >= 0",
        toml="time = [1]", api=[lambda: SCENE.model([1])], viewer=[lambda s: s.clock.scrub([1])]),
    "time a boolean": Way(
        "time true: must be a finite number >= 0",
        toml="time = true", api=[lambda: SCENE.model(True)], viewer=[lambda s: s.clock.scrub(True)]),
    "seconds below 0": Way(
        "seconds -2: must be a finite number >= 0",
        cli=["--seconds", "-2"], toml="seconds = -2", api=[lambda: SCENE.phase_at(-2)]),
    "zero light": Way(
        "parameter light_eye=0,0,0 is a zero vector; a direction needs a non-zero component",
        cli=["--set", "light_eye=0,0,0"], toml="[params]\nlight_eye = [0, 0, 0]",
        api=[lambda: replace(SCENE, light_eye=(0.0, 0.0, 0.0)),
             lambda: get_technique("phong").resolve({"light_eye": [0, 0, 0]})],
        viewer=[lambda s: s.set_light((0, 0, 0)), lambda s: s.set_param("left", "light_eye", "0,0,0")],
        script="param light_eye 0,0,0"),
    "light not finite": Way(
        "parameter light_eye=nan,0,1 is outside -1000..1000",
        cli=["--set", "light_eye=nan,0,1"], toml="[params]\nlight_eye = [nan, 0, 1]",
        api=[lambda: replace(SCENE, light_eye=(math.nan, 0.0, 1.0))],
        viewer=[lambda s: s.set_light((math.nan, 0, 1))], script="param light_eye nan,0,1"),
    "parameter not a number": Way(
        "parameter kshi='abc' is not a number or a comma-separated vector",
        cli=["--set", "kshi=abc"], toml='[params]\nkshi = "abc"',
        api=[lambda: get_technique("phong").resolve({"kshi": "abc"})],
        viewer=[lambda s: s.set_param("left", "kshi", "abc")], script="param kshi abc"),
    "parameter of the wrong type": Way(
        "parameter kshi=[1, 'x'] is not a number or a comma-separated vector",
        toml='[params]\nkshi = [1, "x"]', api=[lambda: get_technique("phong").resolve({"kshi": [1, "x"]})],
        viewer=[lambda s: s.set_param("left", "kshi", [1, "x"])]),
    "parameter out of range": Way(
        "parameter kshi=2000 is outside 1..1024",
        cli=["--set", "kshi=2000"], toml="[params]\nkshi = 2000",
        api=[lambda: get_technique("phong").resolve({"kshi": 2000})],
        viewer=[lambda s: s.set_param("left", "kshi", 2000)], script="param kshi 2000"),
    "parameter unknown": Way(
        "technique phong has no parameter 'bogus' (parameters: "
        + ", ".join(p.name for p in __import__("bumpkit.techniques", fromlist=["CATALOGUE"]).CATALOGUE["phong"].all_parameters())
        + ")",
        cli=["--technique", "phong", "--set", "bogus=1"], toml='technique = "phong"\n[params]\nbogus = 1',
        api=[lambda: get_technique("phong").resolve({"bogus": 1})],
        viewer=[lambda s: s.set_param("left", "bogus", 1)], script="param bogus 1"),
    "choice not an option": Way(
        "choice normal_y='sideways': choose from up, down",
        cli=["--technique", "normal-map", "--set", "normal_y=sideways"],
        toml='technique = "normal-map"\n[params]\nnormal_y = "sideways"',
        api=[lambda: get_technique("normal-map").resolve({"normal_y": "sideways"})],
        viewer=[lambda s: (s.set_technique("left", "normal-map"), s.set_param("left", "normal_y", "sideways"))]),
    "texture size not a power of two": Way(
        "parameter cube_size=7 is not a power of two (1, 2, 4 ... 2048)",
        cli=["--preset", "dot3", "--set", "cube_size=7"], toml='preset = "dot3"\n[params]\ncube_size = 7',
        api=[lambda: get_technique("dot3").resolve({"cube_size": 7}),
             lambda: get_technique("dot3").texture_options({"cube_size": 7})],
        viewer=[lambda s: (s.set_technique("left", "dot3"), s.set_param("left", "cube_size", 7))]),
    "nz zero": Way(
        "nz 0: must be a number in 0.001..1e+06",
        cli=["--nz", "0"], toml="nz = 0", api=[lambda: replace(SCENE, nz=0)]),
    "normal format": Way(
        "normal format 'rgb9': choose from rgba8, rgba16f, rgba32f",
        cli=["--normal-format", "rgb9"], toml='normal_format = "rgb9"', api=[lambda: replace(SCENE, normal_format="rgb9")]),
    "material": Way(
        f"unknown built-in material 'marble'; choose from: {MATERIALS}",
        cli=["--material", "marble"], toml='material = "marble"',
        api=[lambda: __import__("bumpkit.scenes.library", fromlist=["material"]).material("marble")],
        viewer=[lambda s: s.use_material("marble")], script="material marble"),
    "material not a name": Way(
        f"unknown built-in material 3; choose from: {MATERIALS}",
        toml="material = 3", api=[lambda: __import__("bumpkit.scenes.library", fromlist=["material"]).material(3)],
        viewer=[lambda s: s.use_material(3)]),
    "stage": Way(
        "unknown stage 'moon'; choose from: sphere, sphere-low",
        cli=["--mesh", "moon"], toml='mesh = "moon"',
        api=[lambda: __import__("bumpkit.scenes.library", fromlist=["stage"]).stage("moon")]),
    "technique": Way(
        "unknown technique 'marble'; choose from: alpha-blend, blinn",
        cli=["--technique", "marble"], toml='technique = "marble"', api=[lambda: get_technique("marble")],
        viewer=[lambda s: s.set_technique("left", "marble")], script="technique marble"),
    "preset": Way(
        "unknown preset 'marble'; choose from: alpha-animation",
        cli=["--preset", "marble"], toml='preset = "marble"', api=[lambda: get_preset("marble")]),
    "size zero": Way(
        "size 0x10: each side must be 1..16384",
        cli=["--size", "0x10"], api=[lambda: __import__("bumpkit.render", fromlist=["Renderer"]).Renderer(size=(0, 10)),
                                     lambda: validation.frame_size("0x10")]),
    "size not WxH": Way(
        "size '10': must be WxH, e.g. 640x480",
        cli=["--size", "10"], api=[lambda: validation.frame_size("10")]),
    "fps zero": Way(
        "fps 0: must be a number > 0 and <= 1000",
        cli=["--fps", "0", "--animate", "OUT.gif"],
        api=[lambda: __import__("bumpkit.commands.turntable", fromlist=["turntable_frames"]).turntable_frames(
            None, SCENE, "phong", fps=0, seconds=1.0)]),
    "split not on or off": Way(
        "split 'maybe': must be on or off", viewer=[lambda s: s.set_split("maybe")], script="split maybe"),
}

def _having(way: str) -> list[str]:
    return [name for name, case in CASES.items() if getattr(case, way)]


def _exact(message: str, text: str) -> bool:
    """The message word for word; one that lists names (``choose from: ...``) is given
    here as its start, the list being long."""
    return text == message or ("; choose from: " in message and text.startswith(message))


@pytest.mark.parametrize("case", _having("cli"))
def test_the_command_line_refuses_it_as_a_usage_error(case, tmp_path, capsys):
    way = CASES[case]
    args = [a.replace("OUT", str(tmp_path / "out")) for a in way.cli]
    try:
        code = main(["render", *args, "-o", str(tmp_path / "out.png")])
    except SystemExit as usage:  # argparse
        code = usage.code
    err = capsys.readouterr().err
    assert code == 2, err
    last = err.strip().splitlines()[-1]
    assert way.message in last, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("case", _having("toml"))
def test_a_scene_file_refuses_it_naming_the_file(case, tmp_path, capsys):
    way = CASES[case]
    scene = tmp_path / "s.toml"
    scene.write_text(way.toml + "\n", encoding="utf-8")
    code = main(["render", "--scene", str(scene), "-o", str(tmp_path / "out.png")])
    err = capsys.readouterr().err
    assert code == 1 and err.count("\n") == 1, err
    assert err.startswith(f"bumpkit: {scene}: {way.message}"), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.parametrize("case", _having("api"))
def test_the_api_refuses_it_with_the_same_message(case):
    way = CASES[case]
    for call in way.api:
        with pytest.raises(InputError) as err:
            call()
        assert _exact(way.message, str(err.value)), str(err.value)


@pytest.mark.parametrize("case", sorted(set(_having("viewer")) | set(_having("script"))))
def test_the_viewer_refuses_it_with_the_same_message(case, tmp_path):
    from bumpkit.viewer.script import ScriptRunner, parse_script

    way = CASES[case]
    for action in way.viewer:
        state = _state()
        with pytest.raises(InputError) as err:
            action(state)
        assert _exact(way.message, str(err.value)), str(err.value)
    if way.script is not None:
        path = tmp_path / "session.txt"
        path.write_text(f"frames 0\n{way.script}\n", encoding="utf-8")
        with pytest.raises(InputError) as err:   # refused when the file is read, or when the line runs
            ScriptRunner(parse_script(path)).before_frame(SimpleNamespace(state=_state()))
        prefix = f"{path}:2: "
        text = str(err.value)
        assert text.startswith(prefix), text
        rest = text[len(prefix):]
        rest = rest.split(": ", 1)[1] if rest.startswith(way.script.split()[0] + ": ") else rest  # a runtime step's
        assert _exact(way.message, rest), text


def test_every_case_comes_in_at_least_two_ways():
    """A setting with one way in proves nothing about sameness."""
    for name, way in CASES.items():
        ways = [way.cli, way.toml, way.api, way.viewer, way.script]
        assert sum(bool(w) for w in ways) >= 2, name


# --- settings that cannot make a picture -------------------------------------------


@pytest.mark.parametrize("change, message", [
    ({"light_eye": (0.0, 0.0, 0.0)}, "parameter light_eye=0,0,0 is a zero vector"),
    ({"cycle_seconds": 0.0}, "cycle length 0: must be a finite number > 0"),
    ({"cycle_seconds": math.inf}, "cycle length inf: must be a finite number > 0"),
    ({"turns_per_cycle": math.nan}, "turns per cycle nan: must be a finite number"),
    ({"camera": Camera(eye=(0.0, 0.0, 0.0))}, "camera eye 0,0,0: equals its target; the camera looks nowhere"),
    ({"camera": Camera(eye=(0.0, 3.0, 0.0))}, "camera up 0,1,0: is along the line of sight"),
    ({"camera": Camera(up=(0.0, 0.0, 0.0))}, "camera up 0,0,0: is a zero vector"),
    ({"camera": Camera(eye=(0.0, math.nan, 5.0))}, "camera eye [0, nan, 5]: must be 3 finite numbers"),
    ({"camera": Camera(fovy=0.0)}, "camera fovy 0: must be a number > 0"),
    ({"camera": Camera(fovy=4.0)}, "camera fovy 4: must be a number > 0"),
    ({"camera": Camera(near=0.0)}, "camera near 0: must be a finite number > 0"),
    ({"camera": Camera(near=5.0, far=5.0)}, "camera far 5: must be beyond near (5)"),
    ({"clear_color": (1.0, 1.0, 1.0)}, "clear colour [1, 1, 1]: must be 4 finite numbers"),
    ({"clear_color": (2.0, 1.0, 1.0, 1.0)}, "clear colour 2,1,1,1: must be 4 numbers in 0..1"),
    ({"nz": -1.0}, "nz -1: must be a number in 0.001..1e+06"),
])
def test_a_scene_that_cannot_make_a_picture_is_refused(change, message):
    with pytest.raises(InputError) as err:
        replace(SCENE, **change)
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


def test_lighting_outside_the_parameters_ranges_is_refused():
    from bumpkit.render.material import Lighting

    with pytest.raises(InputError, match=r"^parameter kshi=0 is outside 1..1024$"):
        replace(SCENE, lighting=Lighting(kshi=0.0))
    with pytest.raises(InputError, match=r"^parameter kdiff=-1,0,0,1 is outside 0..1$"):
        replace(SCENE, lighting=Lighting(kdiff=(-1.0, 0.0, 0.0, 1.0)))


def test_the_scenes_bumpkit_builds_pass_the_checks():
    """Every built-in stage and preset makes a scene the checks accept (they are the
    checks' own counter-examples: a check that refused these would be wrong)."""
    from bumpkit.presets import build_preset_scene
    from bumpkit.techniques import PRESETS

    for name in PRESETS:
        build_preset_scene(name)


# --- the checks themselves --------------------------------------------------------


@pytest.mark.parametrize("value, expected", [
    ("2.5", 2.5), (2, 2.0), (0, 0.0), (" 1e3 ", 1000.0),
])
def test_a_time_takes_numbers_and_number_text(value, expected):
    assert validation.phase(value) == expected


@pytest.mark.parametrize("value", [True, None, [1], {"a": 1}, "", "1,2", -1e-300, math.nan, -math.inf])
def test_a_time_refuses_everything_else(value):
    with pytest.raises(InputError, match="^time .*: must be a finite number >= 0$"):
        validation.phase(value)


@pytest.mark.parametrize("value, expected", [
    ("640x480", (640, 480)), ("16384X1", (16384, 1)), ((32, 24), (32, 24)), ([8.0, 6.0], (8, 6)),
])
def test_frame_sizes(value, expected):
    assert validation.frame_size(value) == expected


@pytest.mark.parametrize("value, message", [
    ("640x", "size '640x': must be WxH"), ("axb", "size 'axb': must be WxH"), ((1.5, 2), "size [1.5, 2]: must be WxH"),
    ((True, 2), "size [true, 2]: must be WxH"), ("16385x1", "size 16385x1: each side must be 1..16384"),
    ((-3, 4), "size -3x4: each side must be 1..16384"),
])
def test_bad_frame_sizes(value, message):
    with pytest.raises(InputError) as err:
        validation.frame_size(value)
    assert str(err.value).startswith(message)


def test_a_renderer_takes_the_drivers_limit(monkeypatch):
    """The GL limit, where there is a context, is what the size is checked against."""
    from bumpkit.render.targets import Targets

    targets = Targets.__new__(Targets)  # a stand-in context: the check comes before any GL call
    targets.ctx = SimpleNamespace(info={"GL_MAX_RENDERBUFFER_SIZE": 4096})
    targets.final, targets.size = None, (0, 0)
    with pytest.raises(InputError, match="^size 5000x10: each side must be 1..4096$"):
        targets.resize((5000, 10))


@pytest.mark.parametrize("value, expected", [
    (True, True), (False, False), ("on", True), ("OFF", False), ("true", True), ("no", False),
])
def test_booleans(value, expected):
    assert validation.boolean(value, "split") is expected


@pytest.mark.parametrize("value", [1, 0, "1", "maybe", None, [True]])
def test_booleans_refuse_the_rest(value):
    with pytest.raises(InputError, match="^split .*: must be on or off$"):
        validation.boolean(value, "split")


def test_an_on_off_choice_takes_a_boolean_as_a_scene_file_writes_it():
    """``depth_write = true`` in TOML is ``--set depth_write=on``."""
    relief = get_technique("relief")
    assert relief.parameter("depth_write").check(True) == "on"
    assert relief.parameter("depth_write").check(False) == "off"
    assert relief.parameter("depth_write").check("on") == "on"
    with pytest.raises(InputError, match=r"^choice depth_write=1: choose from off, on$"):
        relief.parameter("depth_write").check(1)


def test_parameters_take_numpy_values():
    import numpy as np

    phong = get_technique("phong")
    assert phong.parameter("light_eye").check(np.array([1.0, 2.0, 3.0])) == (1.0, 2.0, 3.0)
    assert phong.parameter("kshi").check(np.float32(8.0)) == 8.0
    with pytest.raises(InputError, match="is not a number"):
        phong.parameter("kshi").check(np.True_)


def test_messages_stay_short_and_on_one_line():
    with pytest.raises(InputError) as err:
        validation.phase("a\nb" * 100)
    text = str(err.value)
    assert "\n" not in text and len(text) < 120


def test_a_scene_file_sets_time_seconds_and_nz_as_the_options_do(tmp_path):
    from bumpkit.cli import build_parser
    from bumpkit.commands.scene_options import scene_request

    scene = tmp_path / "s.toml"
    scene.write_text('time = 0.25\nnz = 4\nnormal_format = "rgba16f"\npreset = "pom-shadows"\n[params]\nshadow = "hard"\n',
                     encoding="utf-8")
    req = scene_request(build_parser().parse_args(["render", "--scene", str(scene)]))
    assert (req.time, req.nz, req.normal_format) == (0.25, 4.0, "rgba16f")
    assert req.file_settings == (("shadow", "hard"),) and req.params["shadow"] == "hard"
    # the command line wins, and --seconds stands for a time too
    req = scene_request(build_parser().parse_args(["render", "--scene", str(scene), "--seconds", "1", "--nz", "2",
                                                   "--set", "shadow=off"]))
    assert (req.time, req.seconds, req.nz) == (None, 1.0, 2.0)
    assert req.file_settings == () and req.params["shadow"] == "off"
    scene.write_text("time = 0.25\nseconds = 1\n", encoding="utf-8")
    with pytest.raises(InputError, match="s.toml: give time or seconds, not both"):
        scene_request(build_parser().parse_args(["render", "--scene", str(scene)]))


def test_a_texture_size_must_be_a_power_of_two_when_given():
    """Refused when the parameters are given (issue: at draw time, after the work began)."""
    size = get_technique("dot3").parameter("cube_size")
    assert [size.check(v) for v in (1, 8, "2048")] == [1.0, 8.0, 2048.0]
    for bad in (3, 7.5, 1000):
        with pytest.raises(InputError, match="is not a power of two"):
            size.check(bad)


# --- whole numbers written as text ---------------------------------------------------------

from hypothesis import given, strategies as st  # noqa: E402

WHOLE_TEXT = r" *[+-]?[0-9]+ *"


@given(st.one_of(st.text(alphabet="0123456789+-.eExX ", max_size=7), st.from_regex(WHOLE_TEXT, fullmatch=True)))
def test_whole_number_text_is_accepted_exactly_when_written_as_one(text):
    """Text is a whole number only in digits ('1e3', '3.0', '0x10' are not), for every
    option and key that takes one: sizes, counts, levels."""
    import re

    written = re.fullmatch(WHOLE_TEXT, text) is not None
    try:
        value = validation.whole_number(text, "count", low=-(10 ** 9))
    except InputError:
        assert not written or int(text) < -(10 ** 9)
    else:
        assert written and value == int(text)
    try:
        validation.frame_size(f"{text}x2")
    except InputError:
        assert not written or not 1 <= int(text) <= validation.MAX_FRAME_SIDE
    else:
        assert written


@pytest.mark.parametrize("text", ["1e3x2", "64.0x48", "64x4.8e1", "0x40x48", " 64 x 48e0"])
def test_every_size_option_refuses_a_size_not_in_whole_numbers(capsys, text):
    import argparse

    from bumpkit.cli import command_parsers, parse_size

    sized = [(prog, action) for prog, parser in command_parsers()
             for action in parser._actions if action.type is parse_size]
    assert len(sized) >= 8
    for prog, action in sized:
        with pytest.raises(argparse.ArgumentTypeError, match="must be WxH"):
            action.type(text)
