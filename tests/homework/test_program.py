"""Students' files built as they are; every error named with file, line, column and source."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.homework import StudentShaderError, build_student_program, homework_scene, render_frame
from bumpkit.render import builtin_maps

from .conftest import with_normal


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def build_error(ctx, vert, frag) -> StudentShaderError:
    with pytest.raises(StudentShaderError) as info:
        build_student_program(ctx, vert, frag)
    return info.value


def test_error_on_line_17_is_reported_at_line_17(ctx, tmp_path, vert_file):
    lines = ["#version 410 core"] + [f"// comment line {n}" for n in range(2, 14)]
    lines += ["in vec3 l;", "out vec4 fc;", "void main() {", "  vec3 nn = normalise(l);", "  fc = vec4(nn, 1.0);", "}"]
    assert lines[16] == "  vec3 nn = normalise(l);"
    frag = write(tmp_path, "student.frag", "\n".join(lines) + "\n")
    err = build_error(ctx, vert_file, frag)
    first = err.diagnostics[0]
    assert (first.file, first.line, first.severity) == (frag, 17, "error")
    assert first.source_line == "  vec3 nn = normalise(l);"
    assert "normalise" in first.message
    if first.column is not None:  # Mesa gives columns, NVIDIA does not
        assert first.column == first.source_line.index("normalise") + 1
    where = f"student.frag:17:{first.column}" if first.column is not None else "student.frag:17"
    assert str(err).startswith(f"{where}: error: ")
    assert str(err).endswith("(line 17: `vec3 nn = normalise(l);`)")
    report = err.report()
    assert "   17 |   vec3 nn = normalise(l);\n" in report
    if first.column is not None:
        assert "      |             ^" in report  # under the n of normalise
    assert report.endswith("student.frag does not compile (1 error)")


def test_vertex_errors_name_the_vertex_file(ctx, tmp_path, shipped_frag):
    from bumpkit.homework.starter import template_text

    vert_text = template_text("ggsample09.vert").replace("tc = tv;", "tc = tvv;")
    line = vert_text.split("\n").index("  tc = tvv;") + 1
    vert = write(tmp_path, "v.vert", vert_text)
    frag = write(tmp_path, "f.frag", shipped_frag)
    first = build_error(ctx, vert, frag).diagnostics[0]
    assert (first.file, first.line, first.source_line) == (vert, line, "  tc = tvv;")


def test_missing_fc_output_is_named(ctx, tmp_path, vert_file, shipped_frag):
    text = shipped_frag.replace("out vec4 fc;", "out vec4 colour;").replace("  fc = ", "  colour = ")
    frag = write(tmp_path, "f.frag", text)
    (problem,) = build_error(ctx, vert_file, frag).diagnostics
    assert "no fragment output named `fc`" in problem.message and "`out vec4 colour`" in problem.message
    assert problem.source_line == "out vec4 colour;"


def test_wrong_sampler_and_matrix_types_are_named(ctx, tmp_path, shipped_frag):
    from bumpkit.homework.starter import template_text

    frag_text = shipped_frag.replace("uniform sampler2D normal;", "uniform sampler3D normal;").replace(
        "texture(normal, tc).w", "texture(normal, vec3(tc, 0.0)).w")
    vert_text = template_text("ggsample09.vert").replace("uniform mat4 mg;", "uniform mat3 mg;").replace(
        "(mg * nv).xyz", "mg * nv.xyz")
    err = build_error(ctx, write(tmp_path, "v.vert", vert_text), write(tmp_path, "f.frag", frag_text))
    messages = {d.source_line.split("//")[0].strip(): d.message for d in err.diagnostics}
    assert "is a sampler3D" in messages["uniform sampler3D normal;"]
    assert "declare `uniform sampler2D normal;`" in messages["uniform sampler3D normal;"]
    assert "is a mat3" in messages["uniform mat3 mg;"]


def test_link_error_names_the_variable_in_both_files(ctx, tmp_path, vert_file, shipped_frag):
    text = shipped_frag.replace("in vec2 tc;", "in vec3 tc;").replace("(color, tc)", "(color, tc.xy)").replace("(normal, tc)", "(normal, tc.xy)")
    err = build_error(ctx, vert_file, write(tmp_path, "f.frag", text))
    assert err.what == "the shaders do not link"
    assert "`tc'" in err.diagnostics[0].message or "tc" in err.diagnostics[0].message


def test_missing_file_says_how_to_get_one(ctx, tmp_path, vert_file):
    with pytest.raises(InputError, match=r"ggsample09.frag: no such shader file \(run `bumpkit homework init DIR`"):
        build_student_program(ctx, vert_file, tmp_path / "ggsample09.frag")


def test_unused_inputs_are_fine(renderer, tmp_path):
    """A shader that ignores nv, tv, mw, mg and both samplers still draws (as in the original)."""
    vert = write(tmp_path, "v.vert", "#version 410 core\nin vec4 pv;\nuniform mat4 mc;\nvoid main() { gl_Position = mc * pv; }\n")
    frag = write(tmp_path, "f.frag", "#version 410 core\nout vec4 fc;\nvoid main() { fc = vec4(0.2, 0.4, 0.6, 1.0); }\n")
    program = build_student_program(renderer.ctx, vert, frag)
    try:
        frame = render_frame(renderer, program, homework_scene(builtin_maps("planet")), 0.0)
    finally:
        program.release()
    sphere = frame[..., 3] == 255
    # the unit sphere at distance 5 with a 0.5 rad field of view covers a disc of
    # radius tan(asin(1/5)) / tan(0.25) of the half height: 0.2041 / 0.2553 = 0.80
    expected = np.pi * (0.7995 * 60) ** 2 / (160 * 120)
    assert abs(sphere.mean() - expected) < 0.01
    assert (frame[sphere][:, :3] == [51, 102, 153]).all()


def test_shipped_answer_line_is_a_one_line_replacement(shipped_frag, answer_frag):
    """The answer differs from the shipped file only in its header and the normal."""
    answer_body = answer_frag[answer_frag.index("// Light"):]
    shipped_body = shipped_frag[shipped_frag.index("// Light"):]
    expected = with_normal(shipped_body, "vec3 nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0);")
    assert answer_body.replace("  // the surface normal in tangent space, decoded from the normal map\n", "") == expected.replace(
        "  // the surface normal in tangent space: still flat", "")


def test_include_is_an_error_at_its_line_even_in_a_comment(ctx, tmp_path, vert_file, shipped_frag):
    """The original resolves no #include; moderngl would fail on one with a KeyError."""
    lines = shipped_frag.split("\n")
    lines.insert(2, '#include "common/surface.glsl"')
    lines.insert(4, '// was: #include "mine.glsl"')
    err = build_error(ctx, vert_file, write(tmp_path, "f.frag", "\n".join(lines)))
    first, second = err.diagnostics
    assert (first.line, first.column, first.source_line) == (3, 1, '#include "common/surface.glsl"')
    assert first.message.startswith('#include "common/surface.glsl": ggsample09 compiles each file as it is')
    assert (second.line, second.column) == (5, 9) and "even in a comment" in second.message
    assert err.report().endswith("the shaders use #include (2 errors)")
