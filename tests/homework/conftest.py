"""Fixtures of the homework tests: a starting folder made once, shader texts, frames."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from bumpkit.homework.starter import template_text

DATA = Path(__file__).parent / "data"


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a real end-to-end timing of seconds (runs in the normal suite; "
                                       "-m 'not slow' leaves it out)")

ANSWER = DATA / "ggsample09-answer.frag"
"""The homework's answer as a student writes it: test data, never shipped in the package."""


@pytest.fixture(scope="session")
def starter_dir(tmp_path_factory) -> Path:
    """``bumpkit homework init`` output, shared read-only by the tests."""
    from bumpkit.homework import init_folder

    folder = tmp_path_factory.mktemp("starter")
    init_folder(folder)
    return folder


@pytest.fixture
def homework_dir(tmp_path, starter_dir, monkeypatch) -> Path:
    """A copy of the starting folder, as the current folder (where the original looks)."""
    folder = tmp_path / "hw"
    shutil.copytree(starter_dir, folder)
    monkeypatch.chdir(folder)
    return folder


@pytest.fixture
def shipped_frag() -> str:
    return template_text("ggsample09.frag")


@pytest.fixture
def answer_frag() -> str:
    return ANSWER.read_text(encoding="utf-8")


@pytest.fixture
def vert_file(tmp_path) -> Path:
    path = tmp_path / "ggsample09.vert"
    path.write_text(template_text("ggsample09.vert"))
    return path


@pytest.fixture(scope="module")
def scenes():
    """The homework scene with the built-in planet maps, in every normal map format."""
    from bumpkit.homework import homework_scene
    from bumpkit.render import builtin_maps
    from bumpkit.render.scene import NORMAL_FORMATS

    maps = builtin_maps("planet")
    return {fmt: homework_scene(maps, normal_format=fmt) for fmt in NORMAL_FORMATS}


@pytest.fixture
def student_check(renderer, scenes, tmp_path, vert_file):
    """``run(frag_text, normal_format="rgba8", vert_text=None)``: the check of a student's
    fragment shader (and vertex shader, else the shipped one); the programs go at the end."""
    from bumpkit.homework import build_student_program, check_program

    built = []

    def run(frag_text: str, normal_format: str = "rgba8", *, vert_text: str | None = None):
        frag = tmp_path / "ggsample09.frag"
        frag.write_text(frag_text)
        vert = vert_file
        if vert_text is not None:
            vert.write_text(vert_text)
        program = build_student_program(renderer.ctx, vert, frag)
        built.append(program)
        return check_program(renderer, program, scenes[normal_format], heat_map_name="diff.png")

    yield run
    for program in built:
        renderer.forget(program)
        program.release()


FLAT = "vec3 nn = vec3(0.0, 0.0, 1.0);"
"""The line of the shipped fragment shader the homework replaces."""


def with_normal(fragment: str, line: str) -> str:
    """The shipped fragment shader with its flat-normal line replaced by ``line``."""
    assert FLAT in fragment
    return fragment.replace(FLAT, line)


ENDLESS_LOOP = FLAT + """
  // a loop that never ends: the sum only grows (llvmpipe stops every loop after 65535
  // rounds, but eight texture fetches a round still make a frame take minutes)
  float sum = 1.0;
  while (sum > 0.0) {
""" + "\n".join(f"    sum += texture(color, tc + vec2(sum * 1e-7, {k}.0e-3)).r + 1.0;" for k in range(8)) + """
  }
  nn *= sign(sum);"""
"""The shipped shader's normal line followed by a loop that never ends on a GPU."""

CRASH_MARKER = "bumpkit-test: crash the drawing process here"
"""With BUMPKIT_TEST_CRASH_MARKER set to this, a fragment shader holding it crashes the
drawing process (SIGSEGV) as a driver would."""


@pytest.fixture(autouse=True)
def _no_language_left_behind():
    """A test that chose a language (``--lang`` in this process) leaves none to the next."""
    from bumpkit import i18n

    with i18n.speaking(None):
        yield
