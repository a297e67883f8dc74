"""Shader assembly: includes (each file once per program), defines after #version, #line
mapping to files, and each package file read once per process."""

import collections
import re

import pytest

from bumpkit.errors import ShaderCompileError
from bumpkit.gl import shader_source
from bumpkit.gl.programs import build_program
from bumpkit.gl.shader_source import (
    assemble, layer_declarations, map_driver_log, package_shader_text, sampler_declarations,
)
from bumpkit.techniques import CATALOGUE, get_technique
from tests.gl.recipes import every_recipe, material_recipes, pbr_core_recipes

MAX_LINES = 1520
"""The most lines an assembled stage may have (issue 25: the POM fragment stage had 9,795;
the largest now, every material layer with the explain output, is about 1,510)."""

FILES = {
    "main.frag": '#version 410 core\n#include "a.glsl"\n#include "a.glsl"\nout vec4 fc;\nvoid main() { fc = vec4(A_VALUE); }\n',
    "a.glsl": "// a\nconst float A_VALUE = 0.5;\n",
    "broken.frag": '#version 410 core\n#include "a.glsl"\n#include "b.glsl"\nout vec4 fc;\nvoid main() { fc = vec4(1.0); }\n',
    "b.glsl": '// b\n#include "a.glsl"\n#include "bad.glsl"\n',
    "bad.glsl": '#include "a.glsl"\n// line 2\nfloat f() { return undeclared_thing; }\n',
    "vert": "#version 410 core\nvoid main() { gl_Position = vec4(0.0); }\n",
}


def read(name):
    return FILES[name]


def test_defines_follow_version_and_each_file_is_pasted_once():
    src = assemble("main.frag", defines={"USE_X": 1, "SCALE": 2.5}, read=read)
    lines = src.text.splitlines()
    assert lines[0] == "#version 410 core"
    assert lines[1:3] == ["#define SCALE 2.5", "#define USE_X 1"]
    assert src.files == ["main.frag", "a.glsl"]
    assert src.text.count("const float A_VALUE") == 1
    assert "// a.glsl: included above" in lines  # the second include: one line, so the numbering stays


def test_include_cycle_is_reported():
    files = {"x": '#version 410 core\n#include "y"\n', "y": '#include "x"\n'}
    with pytest.raises(ValueError, match="cycle"):
        assemble("x", read=files.__getitem__)


BRANCHES = {
    "top": '#version 410 core\n'
           '#ifdef LIGHTING_PBR\n#include "pbr"\n#endif\n'
           '#if defined(A) && !defined(B)\n#include "ab"\n#elif C == 2\n#include "c"\n#else\n#include "other"\n#endif\n'
           '#ifndef A\n#include "not_a"\n#endif\n'
           '#include "pbr"\n',
    **{name: f"// {name}\n" for name in ("pbr", "ab", "c", "other", "not_a")},
}


@pytest.mark.parametrize("defines, pasted", [
    ({}, ["top", "other", "not_a", "pbr"]),
    ({"LIGHTING_PBR": 1}, ["top", "pbr", "other", "not_a"]),
    ({"A": 1}, ["top", "ab", "pbr"]),
    ({"A": 1, "B": 1, "C": 2}, ["top", "c", "pbr"]),
    ({"A": 1, "B": 1, "C": 3}, ["top", "other", "pbr"]),
])
def test_an_include_in_a_branch_the_defines_leave_out_is_not_pasted(defines, pasted):
    """Where the file is first asked for in a branch that is compiled, it is pasted there,
    and nowhere else (LIGHTING_PBR: first in the #ifdef, else at the last line)."""
    assert assemble("top", defines=defines, read=BRANCHES.__getitem__).files == pasted


def test_an_include_the_injector_cannot_decide_is_left_to_the_guard(ctx):
    """A branch on a macro that a file defines is the driver's to decide: the file is pasted
    in it and again later, each paste inside its #ifndef guard, and the program links."""
    files = {
        **FILES,
        "main.frag": '#version 410 core\n#include "flag.glsl"\n#ifdef FLAG\n#include "a.glsl"\n#endif\n'
                     '#include "a.glsl"\nout vec4 fc;\nvoid main() { fc = vec4(A_VALUE); }\n',
        "flag.glsl": "#define FLAG 1\n",
    }
    src = assemble("main.frag", read=files.__getitem__)
    assert src.files == ["main.frag", "flag.glsl", "a.glsl", "a.glsl"]
    assert src.text.count("#ifndef BUMPKIT_INCLUDED_A_GLSL") == 2
    build_program(ctx, {"vertex_shader": assemble("vert", read=read), "fragment_shader": src}).release()


def test_compiles_and_double_include_links(ctx):
    vs = assemble("vert", read=read)
    fs = assemble("main.frag", read=read)
    program = build_program(ctx, {"vertex_shader": vs, "fragment_shader": fs})
    program.release()


def test_compile_error_names_the_included_file_and_line(ctx):
    """bad.glsl comes third, after two includes of a.glsl left as comment lines."""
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


# --- the catalogue's programs ------------------------------------------------------------

def assemble_stages(recipe, read=package_shader_text):
    defines = dict(recipe.defines)
    return {stage: assemble(name, defines=defines, chunks=recipe.stage_chunks(stage), read=read)
            for stage, name in recipe.stages().items()}


@pytest.fixture(scope="module")
def catalogue_programs():
    """Every recipe (tests/gl/recipes.py) assembled, from texts read afresh and counted:
    (recipes, their stages, reads per file)."""
    reads = collections.Counter()
    original = shader_source.read_package_shader

    def counting(name):
        reads[name] += 1
        return original(name)

    shader_source.forget_shader_texts()
    shader_source.read_package_shader = counting
    try:
        recipes = every_recipe()
        return recipes, [assemble_stages(r) for r in recipes], reads
    finally:
        shader_source.read_package_shader = original


def test_no_assembled_stage_is_over_the_budget(catalogue_programs):
    recipes, programs, _ = catalogue_programs
    assert len(recipes) > 1000
    sizes = {(r, stage): src.text.count("\n") for r, stages in zip(recipes, programs) for stage, src in stages.items()}
    largest = max(sizes, key=sizes.get)
    assert sizes[largest] <= MAX_LINES, (largest, sizes[largest])


def test_no_file_is_pasted_twice_into_a_stage(catalogue_programs):
    recipes, programs, _ = catalogue_programs
    for recipe, stages in zip(recipes, programs):
        for stage, src in stages.items():
            twice = [name for name, n in collections.Counter(src.files).items() if n > 1]
            assert twice == [], (recipe, stage, twice)
            for name in src.files[1:]:
                guard = "BUMPKIT_INCLUDED_" + re.sub(r"[^A-Za-z0-9]", "_", name).upper()
                assert src.text.count(f"#ifndef {guard}\n") == 1, (recipe, stage, name)


def test_each_file_is_read_once_per_process(catalogue_programs, monkeypatch):
    """Every program assembled twice (the fixture's pass, then this one): each file read
    from the package once, by the fixture's pass."""
    recipes, _, reads = catalogue_programs
    assert reads and set(reads.values()) == {1}, [name for name, n in reads.items() if n > 1]
    assert {"common/material.glsl", "programs/surface.frag.glsl", "chunks/parallax_occlusion.frag.glsl"} <= set(reads)
    again = collections.Counter()
    monkeypatch.setattr(shader_source, "read_package_shader", lambda name: again.update([name]) or "")
    for recipe in recipes:
        assemble_stages(recipe)
    assert again == {}


_LINE = re.compile(r"^\s*#\s*line\s+(\d+)\s*$")
_INSERTED = re.compile(r"^(#ifndef|#define|#endif //) BUMPKIT_INCLUDED_\w+$")


def driver_lines(src):
    """(the line number a driver gives, line) for each line of an assembled stage, following
    ``#line N`` as GLSL 4.1 does (the next line is line N); the define block and the
    include guards, which no file holds, left out."""
    number, defines = 1, False
    for line in src.text.splitlines():
        if _LINE.match(line):
            number, defines = int(_LINE.match(line).group(1)), False
            continue
        if not defines and not _INSERTED.match(line):
            yield number, line
        defines = defines or line.startswith("#version")
        number += 1


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_line_maps_back_to_its_file(name):
    """A driver's line number names the file and the line that holds the text: for each
    technique's default program, with the glTF core, and (once) every model material.
    An include left out is one comment line, standing where the #include was."""
    technique = get_technique(name)
    recipes = [technique.recipe(), pbr_core_recipes(technique)[0]]
    if name == sorted(CATALOGUE)[0]:
        recipes += material_recipes("pbr")
    for recipe in recipes:
        for stage, src in assemble_stages(recipe).items():
            for number, line in driver_lines(src):
                fname, local = src.locate(number)
                original = package_shader_text(fname).splitlines()[local - 1]
                skipped = re.match(r"^// (\S+): (included above|in a branch these defines leave out)$", line)
                if skipped:
                    assert re.match(r'\s*#\s*(include\s+"|pragma\s+bumpkit\s+chunks)', original), (fname, local, line)
                elif re.match(r"\s*#\s*pragma\s+bumpkit\s+samplers\s*$", original):  # made from the map kinds
                    assert line in sampler_declarations().splitlines(), (fname, local, line)
                elif re.match(r"\s*#\s*pragma\s+bumpkit\s+layers\s*$", original):  # the arrays' layers, likewise
                    assert line in layer_declarations().splitlines(), (fname, local, line)
                else:
                    assert original == line, (recipe, stage, fname, local)


def test_a_rebuild_reads_the_files_again(ctx, monkeypatch):
    """Hot reload (viewer/hot_reload.py) rebuilds through ProgramCache.rebuild: the texts
    kept in memory must not hide the edit."""
    from bumpkit.gl.programs import ProgramCache

    reads = collections.Counter()
    original = shader_source.read_package_shader
    monkeypatch.setattr(shader_source, "read_package_shader", lambda name: reads.update([name]) or original(name))
    cache = ProgramCache(ctx)
    recipe = get_technique("normal-map").recipe()
    try:
        cache.get(recipe)
        reads.clear()
        cache.get(recipe)
        assert reads == {}
        cache.rebuild(recipe)
        assert set(reads) == set(cache.files(recipe)) and set(reads.values()) == {1}
    finally:
        cache.release()
