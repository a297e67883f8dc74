"""Explain mode leaves the default programs alone: everything it adds to the shaders is
behind ``#ifdef DEBUG_EXPLAIN`` (the recorder, the output chunk, every call in the
parallax loops), so a program without ``output=explain`` is the one it was."""

from __future__ import annotations

import re

import pytest

from ..gl.test_catalogue import glsl_files

_EXPLAIN = re.compile(r"\b(explain_\w+|EXPLAIN_\w+)\b")
_OPEN = re.compile(r"^\s*#\s*(ifdef|ifndef|if)\b\s*(.*)$")
_END = re.compile(r"^\s*#\s*endif\b")
_ELSE = re.compile(r"^\s*#\s*(else|elif)\b")
WHOLE_FILES = ("explain_record.glsl", "debug_explain.frag.glsl")


def outside_debug_explain(text: str, *, every_line: bool) -> list[str]:
    """Lines outside any ``#ifdef DEBUG_EXPLAIN`` branch that mention explain's names (or,
    with ``every_line``, any code at all). Includes are not code: the files they bring are
    checked themselves (the recorder is all inside its ``#ifdef``)."""
    stack: list[bool] = []  # per open conditional: is this branch DEBUG_EXPLAIN's
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        code = line.split("//", 1)[0].strip()
        opened = _OPEN.match(line)
        if opened:
            stack.append(opened.group(1) == "ifdef" and opened.group(2).split()[:1] == ["DEBUG_EXPLAIN"])
            continue
        if _ELSE.match(line):
            stack[-1] = False
            continue
        if _END.match(line):
            stack.pop()
            continue
        if any(stack) or not code or code.startswith("#include"):
            continue
        if every_line or _EXPLAIN.search(code):
            found.append(f"{number}: {line.strip()}")
    return found


@pytest.mark.parametrize("name", sorted(glsl_files()))
def test_explain_code_is_only_behind_ifdef_debug_explain(name):
    text = glsl_files()[name]
    assert outside_debug_explain(text, every_line=name in WHOLE_FILES) == [], name


def test_the_check_sees_a_call_left_outside():
    text = "void f() {\n#ifdef DEBUG_EXPLAIN\n  explain_march_sample(a, b, c, d);\n#endif\n  explain_march_sample(a, b, c, d);\n}\n"
    assert outside_debug_explain(text, every_line=False) == ["5: explain_march_sample(a, b, c, d);"]
    assert outside_debug_explain("#ifdef DEBUG_EXPLAIN\n#else\nexplain_x();\n#endif\n", every_line=False) == ["3: explain_x();"]


def test_the_parallax_chunks_do_record_their_samples():
    texts = glsl_files()
    for name in ("parallax_occlusion.frag.glsl", "relief.frag.glsl", "parallax.frag.glsl",
                 "height_field_shadow.frag.glsl", "pom_learnopengl_baseline.frag.glsl"):
        assert "explain_march_sample(" in texts[name] or "explain_shadow_sample(" in texts[name], name
