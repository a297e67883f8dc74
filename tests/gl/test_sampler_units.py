"""The map kinds (``bumpkit.map_kinds.MAP_KINDS``) are the one source of the samplers: every
sampler a shader declares is a registered kind with the same unit and type, and every kind is
declared where its programs read it, with no other declaration."""

from __future__ import annotations

import re
from importlib.resources import files

import pytest

from bumpkit.gl.shader_source import assemble, sampler_declarations
from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
from bumpkit.map_kinds import BY_SAMPLER, MAP_KINDS, TEXTURE_UNITS, MapKind

DECLARATION = re.compile(r"^\s*uniform\s+([iu]?sampler\w+)\s+(\w+)\s*;(?:\s*//\s*unit\s+(\d+))?", re.MULTILINE)


def _walk(folder):
    for entry in folder.iterdir():
        if entry.is_dir():
            yield from _walk(entry)
        else:
            yield entry


def file_declarations():
    """(file, type, name, unit) of every sampler declared in a shader file as it is stored."""
    root = files("bumpkit") / "shaders"
    for path in sorted((p for p in _walk(root) if p.name.endswith(".glsl")), key=lambda p: str(p)):
        for match in DECLARATION.finditer(path.read_text(encoding="utf-8")):
            yield path.name, match.group(1), match.group(2), match.group(3)


def _assembled(name: str, chunks=("chunks/specular_map.frag.glsl",)) -> list[tuple[str, str, int]]:
    """(type, name, unit) of the samplers the assembled ``name`` declares, with ``chunks``."""
    text = assemble(name, chunks=chunks).text
    return [(t, n, int(u)) for t, n, u in DECLARATION.findall(text)]


def test_the_generated_declarations_are_every_material_and_derived_kind_with_its_unit_and_type():
    declared = {(t, n, int(u)) for t, n, u in DECLARATION.findall(sampler_declarations())}
    expected = {(k.glsl, k.sampler, k.unit) for k in MAP_KINDS.values() if k.owner != "environment"}
    assert declared == expected
    assert len(declared) == len(MAP_KINDS) - len(ENVIRONMENT_SAMPLERS)


@pytest.mark.parametrize("program", ["programs/surface.frag.glsl", "programs/background.frag.glsl"])
def test_an_assembled_program_declares_each_sampler_once_as_its_kind_says(program):
    found = _assembled(program)
    assert len(found) >= (11 if program.startswith("programs/surface") else 2), found
    names = [n for _, n, _ in found]
    assert len(names) == len(set(names)), f"{program}: a sampler declared twice: {names}"
    for glsl, name, unit in found:
        kind = BY_SAMPLER[name]
        assert (glsl, unit) == (kind.glsl, kind.unit), f"{program}: {name} is {glsl} on unit {unit}; its kind says {kind}"


def test_every_sampler_a_file_declares_is_a_kind_with_that_unit_and_type_and_every_kind_is_declared():
    found = list(file_declarations())
    environment = {(t, n, int(u)) for f, t, n, u in found if f in ("environment.glsl", "brdf_lut.glsl")}
    assert environment == {(k.glsl, k.sampler, k.unit) for k in MAP_KINDS.values() if k.owner == "environment"}
    for file, glsl, name, unit in found:
        assert name in BY_SAMPLER, f"{file}: sampler {name} is no map kind (bumpkit.map_kinds.MAP_KINDS)"
        assert glsl == BY_SAMPLER[name].glsl, f"{file}: {name} is a {glsl}, its kind a {BY_SAMPLER[name].glsl}"
        if unit is not None:
            assert int(unit) == BY_SAMPLER[name].unit, f"{file}: {name} says unit {unit}, its kind {BY_SAMPLER[name].unit}"
    # the material and derived kinds are declared by samplers.glsl's pragma alone, not by hand
    assert not [n for f, _, n, _ in found if BY_SAMPLER.get(n) and BY_SAMPLER[n].owner != "environment"]


def test_the_unit_table_is_the_kinds_and_no_two_share_a_unit():
    assert SAMPLER_UNITS == {k.sampler: k.unit for k in MAP_KINDS.values()}
    assert list(SAMPLER_UNITS.values()) == sorted(SAMPLER_UNITS.values())
    assert len(set(SAMPLER_UNITS.values())) == len(SAMPLER_UNITS), "two samplers share a unit"
    assert SAMPLER_UNITS["color"] == 0 and SAMPLER_UNITS["normal"] == 1  # ggsample09's
    assert max(SAMPLER_UNITS.values()) < TEXTURE_UNITS == 16  # what WebGL2 guarantees a stage


def test_a_kind_added_is_declared_where_programs_are_assembled(monkeypatch):
    from bumpkit import map_kinds as kinds

    extra = MapKind("sheen", "sheen_map", 14, "a throwaway kind")
    monkeypatch.setitem(kinds.MAP_KINDS, "sheen", extra)
    assert ("sampler2D", "sheen_map", 14) in _assembled("programs/surface.frag.glsl")


def test_a_record_with_an_unknown_word_is_refused():
    with pytest.raises(ValueError, match="map kind x: format 'rgb5'"):
        MapKind("x", "x_map", 20, "x", format="rgb5")
    with pytest.raises(ValueError, match="map kind x: a special format names its builder"):
        MapKind("x", "x_map", 20, "x", builder="color")
