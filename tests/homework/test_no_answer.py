"""No file that ships is the answer: each shader file of the installed package, copied over
the student's ggsample09.frag, fails ``homework check``."""

from __future__ import annotations

from importlib import resources

import pytest

from bumpkit.homework import StudentShaderError, build_student_program, check_program, homework_scene
from bumpkit.render import builtin_maps

from .conftest import ANSWER

SHADER_SUFFIXES = (".glsl", ".frag", ".vert")


def shipped_shader_files():
    """(package path, text) of every shader file under bumpkit/, through importlib.resources."""
    found = []

    def walk(node, prefix):
        for child in node.iterdir():
            if child.is_dir():
                walk(child, f"{prefix}{child.name}/")
            elif child.name.endswith(SHADER_SUFFIXES):
                found.append((prefix + child.name, child.read_text(encoding="utf-8")))

    walk(resources.files("bumpkit"), "bumpkit/")
    return sorted(found)


SHIPPED = shipped_shader_files()


def test_the_walk_finds_the_package_shaders():
    names = [name for name, _ in SHIPPED]
    assert "bumpkit/homework/templates/ggsample09.frag" in names
    assert "bumpkit/homework/templates/mistakes.frag.glsl" in names
    assert len(names) > 30  # every technique's chunks and programs
    assert not any("answer" in name for name in names)


@pytest.fixture(scope="module")
def scene():
    return homework_scene(builtin_maps("planet"))


def test_the_answer_in_the_tests_passes(renderer, scene, vert_file):
    """The same check that every shipped file fails lets the answer pass."""
    program = build_student_program(renderer.ctx, vert_file, ANSWER)
    try:
        assert check_program(renderer, program, scene).passed
    finally:
        renderer.forget(program)
        program.release()


@pytest.mark.parametrize("name, text", SHIPPED, ids=[name for name, _ in SHIPPED])
def test_no_shipped_shader_passes_the_check(renderer, scene, vert_file, tmp_path, name, text):
    frag = tmp_path / "ggsample09.frag"
    frag.write_text(text, encoding="utf-8")
    try:
        program = build_student_program(renderer.ctx, vert_file, frag)
    except StudentShaderError:
        return  # does not even build as a student's fragment shader
    try:
        assert not check_program(renderer, program, scene).passed, f"{name} is the answer"
    finally:
        renderer.forget(program)
        program.release()
