"""Every technique compiles with every material feature and every choice
(docs/architecture.md#every-combination-compiles), and the defines the GLSL tests are exactly those Python can produce."""

import re
from importlib import resources

import pytest

from bumpkit.errors import InputError
from bumpkit.techniques import CATALOGUE, Choice, get_technique
from tests.gl.recipes import (combination_recipes, constants_recipe, material_recipes, material_techniques,
                              pbr_core_recipes)


def glsl_files() -> dict[str, str]:
    root = resources.files("bumpkit").joinpath("shaders")
    out, stack = {}, [root]
    while stack:
        node = stack.pop()
        for child in node.iterdir():
            if child.is_dir():
                stack.append(child)
            elif child.name.endswith(".glsl"):
                out[child.name] = child.read_text()
    return out


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_combination_compiles(renderer, name):
    technique = get_technique(name)
    recipes = combination_recipes(technique)
    for recipe in recipes:
        assert renderer.programs.get(recipe).glo > 0
    assert len(recipes) >= 4
    # and once with the lighting compiled in, as Renderer(specialise=True) draws it
    assert renderer.programs.get(constants_recipe(technique)).glo > 0


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_technique_compiles_with_the_pbr_core(renderer, name):
    """The shared ``lighting`` choice with glTF's BRDF (:func:`tests.gl.recipes.pbr_core_recipes`)."""
    for recipe in pbr_core_recipes(get_technique(name)):
        assert renderer.programs.get(recipe).glo > 0


def test_defines_tested_in_glsl_are_produced_by_python_and_back():
    texts = glsl_files()
    tested, defined = set(), set()
    for text in texts.values():
        tested |= set(re.findall(r"#\s*if(?:n?def)?\s+(?:defined\s*\(\s*)?([A-Z][A-Z0-9_]+)", text))
        defined |= set(re.findall(r"#\s*define\s+([A-Z][A-Z0-9_]+)", text))
    from bumpkit.techniques.model import RECIPE_DEFINES, SCENE_DEFINES

    from bumpkit.render.scene_behind import LINEAR_OUTPUT

    # the renderer's, see render/renderer.py (and the pass behind transmissive surfaces)
    produced = set(SCENE_DEFINES) | set(RECIPE_DEFINES) | {"LIGHTING_CONSTANTS"} | set(LINEAR_OUTPUT)
    for t in CATALOGUE.values():
        produced |= set(t.features)
        for p in t.all_parameters():  # the shared lighting choices too
            if isinstance(p, Choice):
                for defines in p.options.values():
                    produced |= set(defines)
        for p in t.passes:
            produced |= set(p.defines)
    for t in material_techniques():  # a loaded model's materials
        produced |= set(t.features)
    external = tested - defined  # what only Python can switch on
    assert external == produced - defined


@pytest.mark.parametrize("lighting", ["blinn-phong", "pbr"])
def test_every_material_technique_compiles_with_either_core(renderer, lighting):
    for recipe in material_recipes(lighting):
        assert renderer.programs.get(recipe).glo > 0


def test_every_chunk_file_is_used_by_a_technique():
    techniques = [*CATALOGUE.values(), *material_techniques()]
    used = {c.rsplit("/", 1)[-1] for t in techniques for c in t.chunks}
    chunk_files = {name for name in glsl_files() if name.endswith((".frag.glsl", ".vert.glsl", ".tesc.glsl", ".tese.glsl"))}
    programs = {child.name for child in resources.files("bumpkit").joinpath("shaders", "programs").iterdir()}
    assert chunk_files - programs <= used | {n for n in chunk_files if n.startswith(("displacement", "programs"))}


def test_the_normal_map_is_decoded_in_one_place():
    """Only common/normal_decode.glsl turns normal-map texels into normals; other files may
    read the map's alpha (the height, ggsample09's highlight mask) and nothing else."""
    sampling = re.compile(r"texture\w*\(\s*normal\s*,[^;]*")
    for name, text in glsl_files().items():
        if name == "normal_decode.glsl":
            continue
        for call in sampling.findall(text):
            assert re.search(r"\)\s*\.\s*[wa]\b", call), f"{name} decodes the normal map itself: {call.strip()}"
    readers = {name for name, t in CATALOGUE.items() if t.reads_normal_map}
    assert {"normal-map", "dot3", "pom", "ggsample09-bump"} <= readers and "phong" not in readers


def test_unknown_technique_and_parameter_errors():
    with pytest.raises(InputError, match="unknown technique 'nope'"):
        get_technique("nope")
    with pytest.raises(InputError, match="no parameter 'bogus'.*kshi"):
        get_technique("ggsample09-bump").uniforms({"bogus": 1})
    with pytest.raises(InputError, match="outside"):
        get_technique("ggsample09-bump").uniforms({"normal_scale": 100})
    with pytest.raises(InputError, match="takes 4 numbers"):
        get_technique("ggsample09").uniforms({"kdiff": "1,2"})


def test_vector_parameters_accept_grey_shorthand_and_lists():
    t = get_technique("ggsample09")
    assert t.uniforms({"kspec": "0.5"})["kspec"] == (0.5, 0.5, 0.5, 0.5)
    assert t.uniforms({"kdiff": "0.1,0.2,0.3,1"})["kdiff"] == (0.1, 0.2, 0.3, 1.0)
    assert "kshi" not in t.uniforms({})  # shared lighting values come from the scene unless set
