"""``bumpkit view``'s options become the viewer's starting state (no window needed)."""

import pytest

from bumpkit.cli import build_parser
from bumpkit.commands.view import view_options
from bumpkit.errors import InputError


def options(*argv):
    return view_options(build_parser().parse_args(["view", *argv]))


def test_defaults_are_renders():
    opts = options()
    assert opts.left == ("ggsample09-bump", {}) and opts.split is False
    assert opts.right[0] == "ggsample09"                  # the preset's "without", for when split is turned on
    assert opts.view_size == (640, 480) and opts.window_size() == (640 + 340, 480)
    assert opts.phase == 0.125 and opts.playing and opts.stage_name == "sphere" and opts.mesh is None


def test_split_starts_without_on_the_left_and_with_on_the_right():
    opts = options("--preset", "bump-none-vs-normal", "--split")
    assert opts.split
    assert opts.left == ("phong", {}) and opts.right == ("normal-map", {})
    opts = options("--technique", "normal-map", "--set", "normal_scale=2", "--compare", "ggsample09")
    assert opts.left == ("ggsample09", {}) and opts.right == ("normal-map", {"normal_scale": 2.0})  # checked, typed
    opts = options("--preset", "emboss", "--split")            # no "without": compare parameter sets
    assert opts.left == opts.right and opts.left[1]["light_eye"] == (6.0, 2.0, 1.5)


def test_preset_light_lights_the_half():
    state = options("--preset", "emboss").initial_state()
    assert state.left.light == (6.0, 2.0, 1.5) and state.mesh_name == "plane"


def test_time_mesh_and_checks():
    opts = options("--time", "0.3", "--paused", "--mesh", "plane")
    assert opts.phase == 0.3 and not opts.playing and opts.stage_name == "plane" and opts.mesh is None
    opts = options("--mesh", "primitive:torus")
    assert opts.mesh == "primitive:torus" and opts.stage_name == "sphere"
    with pytest.raises(SystemExit) as usage:  # a name the command line gives is checked as it is parsed
        options("--compare", "no-such")
    assert usage.value.code == 2
    with pytest.raises(InputError, match="normal_scale=99 is outside"):
        options("--technique", "normal-map", "--set", "normal_scale=99")
