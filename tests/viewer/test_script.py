"""``--script`` files: checked line by line before any window opens."""

import pytest

from bumpkit.errors import InputError
from bumpkit.viewer.script import parse_script


def write(tmp_path, text):
    path = tmp_path / "session.txt"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_script_parses_into_typed_steps(tmp_path):
    path = write(tmp_path, '# comment\n\nframes 3\ntechnique normal-map  # trailing comment\n'
                           'param normal_scale 2.5\nsplit on\ndivider 0.3\nlight 30 -45\n'
                           'drag "param:left:normal_scale" 0.75\nkey shift+f12\nscreenshot "out dir/a.png" view\nquit\n')
    script = parse_script(path)
    assert [(s.line, s.command, s.args) for s in script.steps] == [
        (3, "frames", (3,)),
        (4, "technique", ("normal-map",)),
        (5, "param", ("normal_scale", "2.5")),    # the parameter checks the value when it runs
        (6, "split", (True,)),
        (7, "divider", (0.3,)),
        (8, "light", (30.0, -45.0)),
        (9, "drag", ("param:left:normal_scale", 0.75)),
        (10, "key", ("shift+f12",)),
        (11, "screenshot", ("out dir/a.png", "view")),
        (12, "quit", ()),
    ]


@pytest.mark.parametrize("line, message", [
    ("spin 3", "session.txt:2: unknown command 'spin'"),
    ("frames", "session.txt:2: frames takes 1 argument(s), got 0"),
    ("frames -1", "session.txt:2: frames -1: must be a whole number >= 0"),
    ("frames 1.5", "session.txt:2: frames 1.5: must be a whole number >= 0"),
    ("divider half", "session.txt:2: divider 'half': must be a number in 0..1"),
    ("divider 2", "session.txt:2: divider 2: must be a number in 0..1"),
    ("split maybe", "session.txt:2: split 'maybe': must be on or off"),
    ("phase -0.5", "session.txt:2: time -0.5: must be a finite number >= 0"),
    ("speed 9", "session.txt:2: animation speed 9: must be a number in -4..4"),
    ("resize 0 10", "session.txt:2: window size 0: must be a whole number in 1..16384"),
    ("technique no-such", "session.txt:2: unknown technique 'no-such'"),
    ("screenshot a.png sideways", "session.txt:2: screenshot kind 'sideways': choose from window, view"),
    ("key enter", "session.txt:2: key 'enter': choose from escape"),
    ('click "unclosed', "session.txt:2: No closing quotation"),
])
def test_bad_lines_name_file_and_line(tmp_path, line, message):
    with pytest.raises(InputError) as err:
        parse_script(write(tmp_path, f"frames 1\n{line}\n"))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_missing_script(tmp_path):
    with pytest.raises(InputError, match="nope.txt: script not found"):
        parse_script(tmp_path / "nope.txt")
