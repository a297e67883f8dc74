"""Python and CLI conventions: light start-up, ``python -m bumpkit``, exit statuses, examples
in every ``--help``, shell completion, missing extras named."""

from __future__ import annotations

import shlex
import subprocess
import sys

import numpy as np
import pytest

from bumpkit.cli import COMMANDS, EXAMPLES, build_parser, main
from tests.core_only import CORE_ONLY

HEAVY = ("numpy", "moderngl", "glcontext", "PIL", "numba", "rich", "pygltflib", "imgui_bundle")


def _imported_after(code: str) -> list[str]:
    probe = f"import sys\n{code}\nprint(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60, check=True)
    return done.stdout.split()


def test_import_cli_and_help_import_neither_numpy_nor_opengl():
    assert _imported_after("import bumpkit.cli") == []
    code = "import bumpkit.cli, contextlib, io\nwith contextlib.redirect_stdout(io.StringIO()):\n    try:\n" \
           "        bumpkit.cli.main(['--help'])\n    except SystemExit:\n        pass"
    assert _imported_after(code) == []


# bake lists its kernels' names, which live with the kernels in bumpkit.maps (numpy);
# every bake needs numpy anyway, so its parser may import it
_PARSER_MAY_IMPORT = {"bake": ("numpy",)}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_commands_parser_imports_nothing_heavy(name):
    """Building one command's parser (what its start-up does before any work, and where
    homework's drawing process is started from) imports no numpy, OpenGL or Pillow."""
    allowed = _PARSER_MAY_IMPORT.get(name, ())
    heavy = _imported_after(f"import bumpkit.cli\nbumpkit.cli.build_parser([{name!r}])")
    assert [m for m in heavy if m not in allowed] == []


def test_python_m_bumpkit_version():
    done = subprocess.run([sys.executable, "-m", "bumpkit", "--version"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.strip().startswith("bumpkit ")


def test_the_help_summaries_are_the_commands_own():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    assert [c.dest for c in sub._choices_actions] == list(COMMANDS)
    assert {c.dest: c.help for c in sub._choices_actions} == COMMANDS


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_help_ends_with_examples_that_parse(name, capsys):
    assert 2 <= len(EXAMPLES[name]) <= 3 or name == "tangents"
    with pytest.raises(SystemExit):
        main([name, "--help"])
    text = capsys.readouterr().out
    assert text.rstrip().splitlines()[-len(EXAMPLES[name]):] == [f"  {line}" for line in EXAMPLES[name]]
    for line in EXAMPLES[name]:
        words = shlex.split(line.split("&&")[0].split(">")[0])
        words = words[words.index("bumpkit"):]  # after any VAR=value assignments
        build_parser(words[1:]).parse_args(words[1:])  # every option in an example exists


def test_usage_errors_exit_2_and_input_errors_are_value_errors(capsys):
    from bumpkit.errors import InputError

    with pytest.raises(SystemExit) as info:
        main(["render", "--size", "nope"])
    assert info.value.code == 2
    assert issubclass(InputError, ValueError)


class _Blocker:
    """A meta-path finder that makes these modules impossible to import (an extra not installed)."""

    def __init__(self, *names):
        self.names = names

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in self.names:
            raise ModuleNotFoundError(f"No module named {name!r} (blocked for the test)")
        return None


def _block(monkeypatch, *names):
    for loaded in [m for m in sys.modules if m.split(".")[0] in names]:
        monkeypatch.delitem(sys.modules, loaded)
    monkeypatch.setattr(sys, "meta_path", [_Blocker(*names), *sys.meta_path])


def test_a_missing_extra_is_one_line_and_status_3(monkeypatch, capsys, tmp_path):
    _block(monkeypatch, "imageio_ffmpeg")
    out = tmp_path / "a.mp4"
    assert main(["render", "--animate", str(out), "--size", "32x24"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'bumpkit[video]'" in err and not out.exists()


def test_the_viewer_without_its_extra_is_one_line_and_status_3(monkeypatch, capsys):
    _block(monkeypatch, "imgui_bundle")
    assert main(["view"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'bumpkit[viewer]'" in err


def test_demo_without_the_video_extra_writes_the_rest(monkeypatch, capsys, tmp_path):
    _block(monkeypatch, "imageio_ffmpeg", "imgui_bundle")
    assert main(["demo", "--size", "64x48", "--fps", "4", "--output-dir", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["compare.png", "turntable.gif"]
    assert "pip install 'bumpkit[video]'" in capsys.readouterr().err


@pytest.mark.parametrize("shell", ["bash", "zsh", "fish"])
def test_completion_scripts(shell, capsys):
    assert main(["completion", shell]) == 0
    script = capsys.readouterr().out
    assert "bumpkit" in script and "render" in script
    assert ("-l preset" if shell == "fish" else "--preset") in script


def test_bash_completion_completes_commands_and_choices(tmp_path, capsys):
    import shutil

    if shutil.which("bash") is None:
        pytest.skip("no bash")
    main(["completion", "bash"])
    script = tmp_path / "bumpkit.bash"
    script.write_text(capsys.readouterr().out)

    def complete(*words: str) -> list[str]:
        line = " ".join(("bumpkit",) + words)
        probe = (f"source {shlex.quote(str(script))}; COMP_WORDS=({line}); COMP_CWORD={len(words)}; "
                 "_bumpkit; printf '%s\\n' \"${COMPREPLY[@]}\"")
        done = subprocess.run(["bash", "-c", probe], capture_output=True, text=True, timeout=30)
        return done.stdout.split()

    assert "render" in complete("re")
    assert "--preset" in complete("render", "--pre")
    assert complete("bake", "normal", "--method", "so") == ["sobel", "sobel5"]




@pytest.mark.parametrize("argv, code", [
    (["render", "--preset", "normal-map", "--size", "64x48", "-o", "{tmp}/a.png"], 0),
    (["render", "--preset", "flames", "--size", "64x48", "--fps", "4", "--animate", "{tmp}/a.gif"], 0),
    (["compare", "gouraud-vs-phong", "--size", "64x48", "-o", "{tmp}/c.png"], 0),
    (["bake", "normal", "{tmp}/h.png", "-o", "{tmp}/n.png"], 0),
    (["render", "--animate", "{tmp}/a.mp4", "--size", "64x48"], 3),
    (["view"], 3),
    (["accuracy", "--json", "{tmp}/a.json"], 3),
])
def test_the_core_install_without_any_extra(tmp_path, argv, code):
    """What `pip install bumpkit` gives: rendering, baking, GIF; the rest names its extra."""
    from PIL import Image

    Image.fromarray(np.zeros((8, 8), np.uint8)).save(tmp_path / "h.png")
    args = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    done = subprocess.run([sys.executable, "-c", CORE_ONLY, *args], capture_output=True, text=True, timeout=300)
    assert done.returncode == code, done.stderr
    if code == 3:
        assert done.stderr.count("\n") == 1 and "pip install 'bumpkit[" in done.stderr
