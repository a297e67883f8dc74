"""Driver logs turned into file:line:column diagnostics with the offending source line."""

from __future__ import annotations

from pathlib import Path

import pytest

from bumpkit.homework.diagnostics import (
    Diagnostic,
    StudentShaderError,
    StudentSource,
    code_only,
    diagnostics_from_log,
    source_column,
)

FRAG = Path("work/my.frag")
VERT = Path("work/my.vert")


def sources(frag_text: str, vert_text: str = "#version 410 core\nout vec2 tc;\nvoid main() {}\n"):
    return {"vertex_shader": StudentSource(VERT, vert_text), "fragment_shader": StudentSource(FRAG, frag_text)}


@pytest.mark.parametrize(
    "line, mesa_column, expected",
    [
        ("y;", 1, 1),
        (" y;", 2, 2),
        ("  y;", 2, 3),          # two blanks count as one
        ("\t\ty;", 2, 3),
        ("fc = y;", 6, 6),
        ("fc  =  y;", 6, 8),
        ("fc = /* abc */y;", 6, 15),   # a comment is a blank too
        ("fc =/* a */ /* b */ y;", 6, 21),
        ("  fc = vec4(y);", 12, 13),
    ],
)
def test_mesa_columns_map_back_to_the_file(line, mesa_column, expected):
    # the (line, reported column) pairs are what Mesa 22 printed for these lines
    source = f"#version 410 core\nvoid main() {{\n{line}\n}}\n"
    assert source_column(source, 3, mesa_column) == expected


def test_block_comment_spanning_lines_is_blank():
    source = "a /* one\ntwo */ b c\n"
    assert code_only(source) == "a       \n       b c\n"
    assert source_column(source, 2, 2) == 8  # "two */ " is one blank run, b is next


def test_mesa_log_becomes_diagnostics_with_notes():
    text = "#version 410 core\nout vec4 fc;\nvoid main(){\n  vec3 x = 1.0;\n  fc = texture(q, vec2(0));\n}\n"
    log = (
        "GLSL Compiler failed\n\nfragment_shader\n===============\n"
        "0:4(2): error: initializer of type float cannot be assigned to variable of type vec3\n"
        "0:5(15): error: `q' undeclared\n"
        "0:5(7): error: no matching function for call to `texture(error, vec2)'; candidates are:\n"
        + "".join(f"0:5(7): error:    vec4 texture(sampler{i}D, float)\n" for i in range(6))
    )
    found = diagnostics_from_log(log, sources(text))
    assert [(d.file, d.line, d.column) for d in found] == [(FRAG, 4, 3), (FRAG, 5, 16), (FRAG, 5, 8)]
    assert found[1].message == "`q' undeclared"
    assert found[1].source_line == "  fc = texture(q, vec2(0));"
    assert found[2].notes == ("vec4 texture(sampler0D, float)", "vec4 texture(sampler1D, float)",
                              "vec4 texture(sampler2D, float)", "vec4 texture(sampler3D, float)", "...")


def test_nvidia_and_colon_forms_give_lines():
    text = "a\nb\nc\n"
    nvidia = "GLSL Compiler failed\n\nvertex_shader\n=============\n0(2) : error C1008: undefined variable \"lx\"\n"
    amd = "GLSL Compiler failed\n\nvertex_shader\n=============\nERROR: 0:3: 'lx' : undeclared identifier\n"
    src = sources("x", text)
    (nv,) = diagnostics_from_log(nvidia, src)
    (am,) = diagnostics_from_log(amd, src)
    assert (nv.file, nv.line, nv.column, nv.message, nv.source_line) == (VERT, 2, None, 'undefined variable "lx"', "b")
    assert (am.file, am.line, am.column, am.message, am.source_line) == (VERT, 3, None, "'lx' : undeclared identifier", "c")


def test_link_error_points_at_both_declarations():
    frag = "#version 410 core\nin vec3 tc;\nout vec4 fc;\nvoid main() {}\n"
    log = ("GLSL Linker failed\n\nProgram\n=======\n"
           "error: vertex shader output `tc' declared as type `vec2', but fragment shader input declared as type `vec3'\n")
    (link,) = diagnostics_from_log(log, sources(frag))
    assert (link.file, link.line, link.source_line) == (VERT, 2, "out vec2 tc;")
    assert link.message.startswith("link error: vertex shader output `tc'")
    assert link.notes == ("see my.frag:2: in vec3 tc;",)


def test_caret_sits_under_the_column_with_tabs_copied():
    d = Diagnostic("`nm' undeclared", file=FRAG, line=17, column=12, source_line="\tvec3 nn = nm;")
    assert d.format() == (
        "my.frag:17:12: error: `nm' undeclared\n"
        "   17 | \tvec3 nn = nm;\n"
        "      | \t          ^"
    )


def test_error_is_one_line_and_report_has_everything():
    first = Diagnostic("`nm' undeclared", file=FRAG, line=17, column=13, source_line="  vec3 nn = nm;")
    second = Diagnostic("`nl' used uninitialized", file=FRAG, line=20, column=5, severity="warning", source_line="  x = nl;")
    err = StudentShaderError([second, first], "my.frag does not compile")
    assert str(err) == "my.frag:17:13: error: `nm' undeclared (line 17: `vec3 nn = nm;`)"
    report = err.report().splitlines()
    assert report[0] == "my.frag:20:5: warning: `nl' used uninitialized"
    assert report[3] == "my.frag:17:13: error: `nm' undeclared"
    assert report[-1] == "my.frag does not compile (1 error)"
