"""Every technique compiles with every material feature, and every USE_* the GLSL tests
is one the catalogue can switch on (and the other way round)."""

import re
from importlib import resources

import pytest

from bumpkit.render.scene import NORMAL_FORMATS
from bumpkit.techniques import CATALOGUE, get_technique
from bumpkit.errors import InputError


def all_glsl_text() -> str:
    root = resources.files("bumpkit").joinpath("shaders")
    texts = []
    stack = [root]
    while stack:
        node = stack.pop()
        for child in node.iterdir():
            if child.is_dir():
                stack.append(child)
            elif child.name.endswith(".glsl"):
                texts.append(child.read_text())
    return "\n".join(texts)


class _FakeScene:
    def __init__(self, normal_format):
        self.normal_format = normal_format


@pytest.mark.parametrize("name", sorted(CATALOGUE))
@pytest.mark.parametrize("normal_format", NORMAL_FORMATS)
def test_every_combination_compiles(renderer, name, normal_format):
    program = renderer.programs.get(get_technique(name).recipe(_FakeScene(normal_format)))
    assert "fc" in program or program.glo > 0


def test_defines_tested_in_glsl_are_produced_by_python_and_back():
    tested = set(re.findall(r"#\s*if(?:n?def)?\s+(?:defined\s*\(\s*)?((?:USE|NORMAL_MAP)_[A-Z0-9_]+)", all_glsl_text()))
    produced = {f for t in CATALOGUE.values() for f in t.features} | {"NORMAL_MAP_SIGNED"}
    assert tested == produced


def test_unknown_technique_and_parameter_errors():
    with pytest.raises(InputError, match="unknown technique 'nope'"):
        get_technique("nope")
    with pytest.raises(InputError, match="no parameter 'bogus'"):
        get_technique("ggsample09-bump").uniforms({"bogus": 1})
    with pytest.raises(InputError, match="outside"):
        get_technique("ggsample09-bump").uniforms({"normal_scale": 100})
