"""Shader assembly: includes, defines after #version, #line mapping to files."""

import pytest

from bumpkit.errors import ShaderCompileError
from bumpkit.gl.programs import build_program
from bumpkit.gl.shader_source import assemble, map_driver_log

FILES = {
    "main.frag": '#version 410 core\n#include "a.glsl"\n#include "a.glsl"\nout vec4 fc;\nvoid main() { fc = vec4(A_VALUE); }\n',
    "a.glsl": "// a\nconst float A_VALUE = 0.5;\n",
    "broken.frag": '#version 410 core\n#include "bad.glsl"\nout vec4 fc;\nvoid main() { fc = vec4(1.0); }\n',
    "bad.glsl": "// line 1\n// line 2\nfloat f() { return undeclared_thing; }\n",
    "vert": "#version 410 core\nvoid main() { gl_Position = vec4(0.0); }\n",
}


def read(name):
    return FILES[name]


def test_defines_follow_version_and_files_are_numbered():
    src = assemble("main.frag", defines={"USE_X": 1, "SCALE": 2.5}, read=read)
    lines = src.text.splitlines()
    assert lines[0] == "#version 410 core"
    assert lines[1:3] == ["#define SCALE 2.5", "#define USE_X 1"]
    assert src.files == ["main.frag", "a.glsl", "a.glsl"]
    # a double include is harmless thanks to the generated guard
    assert src.text.count("#ifndef BUMPKIT_INCLUDED_A_GLSL") == 2


def test_include_cycle_is_reported():
    files = {"x": '#version 410 core\n#include "y"\n', "y": '#include "x"\n'}
    with pytest.raises(ValueError, match="cycle"):
        assemble("x", read=files.__getitem__)


def test_compiles_and_double_include_links(ctx):
    vs = assemble("vert", read=read)
    fs = assemble("main.frag", read=read)
    program = build_program(ctx, {"vertex_shader": vs, "fragment_shader": fs})
    program.release()


def test_compile_error_names_the_included_file_and_line(ctx):
    vs = assemble("vert", read=read)
    fs = assemble("broken.frag", read=read)
    with pytest.raises(ShaderCompileError) as info:
        build_program(ctx, {"vertex_shader": vs, "fragment_shader": fs})
    message = str(info.value)
    assert message.startswith("bad.glsl:3:"), message
    assert "undeclared_thing" in message
    assert "\n" not in message


def test_map_driver_log_understands_mesa_and_nvidia():
    src = assemble("main.frag", read=read)
    assert map_driver_log("0:7(3): error: boom", src) == ["main.frag:7: error: boom"]
    assert map_driver_log("0(100002) : error C1008: undefined", src) == ["a.glsl:2: error C1008: undefined"]
