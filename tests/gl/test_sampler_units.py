"""The sampler-unit table (``bumpkit.gl.textures.SAMPLER_UNITS``) is the one source of the
units: every sampler any shader declares has one, and the GLSL declarations say the same."""

from __future__ import annotations

import re
from importlib.resources import files

from bumpkit.gl.textures import SAMPLER_UNITS

DECLARATION = re.compile(r"^\s*uniform\s+(?:[iu]?sampler\w+)\s+(\w+)\s*;(?:\s*//\s*unit\s+(\d+))?", re.MULTILINE)


def declarations():
    root = files("bumpkit") / "shaders"
    for path in sorted(p for p in _walk(root) if p.name.endswith(".glsl")):
        for match in DECLARATION.finditer(path.read_text(encoding="utf-8")):
            yield path.name, match.group(1), match.group(2)


def _walk(folder):
    for entry in folder.iterdir():
        if entry.is_dir():
            yield from _walk(entry)
        else:
            yield entry


def test_every_declared_sampler_has_a_unit_and_the_comments_agree():
    found = list(declarations())
    assert len(found) >= 12, found
    for file, name, unit in found:
        assert name in SAMPLER_UNITS, f"{file}: sampler {name} has no unit in SAMPLER_UNITS"
        if unit is not None:
            assert int(unit) == SAMPLER_UNITS[name], f"{file}: {name} says unit {unit}, the table {SAMPLER_UNITS[name]}"
    assert len(set(SAMPLER_UNITS.values())) == len(SAMPLER_UNITS), "two samplers share a unit"
