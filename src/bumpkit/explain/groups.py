"""What ``output=explain`` can write: its value groups and the kinds of march sample, read
from the shader files themselves (one source: the GLSL table).

``chunks/debug_explain.frag.glsl`` lists each group on one line,
``case N: return ...;  // name: field, field, field, field`` (``-`` for an unused slot), and
``chunks/explain_record.glsl`` each sample kind as ``const float EXPLAIN_NAME = N.0;``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from bumpkit.techniques.outputs import EXPLAIN_CHUNK

RECORD_FILE = "chunks/explain_record.glsl"
_CASE = re.compile(r"^\s*case\s+(\d+)\s*:.*//\s*([a-z_]+)\s*:\s*(.+?)\s*$")
_KIND = re.compile(r"^\s*const\s+float\s+EXPLAIN_([A-Z_]+)\s*=\s*([0-9.]+)\s*;\s*//\s*(.+?)\s*$")


@dataclass(frozen=True)
class Group:
    """One draw's four values: ``index`` is the ``explain_group`` uniform."""

    index: int
    name: str
    fields: tuple[str, ...]


def read_groups(text: str) -> dict[str, Group]:
    """The groups of the chunk's ``case`` lines, by name."""
    groups: dict[str, Group] = {}
    for line in text.splitlines():
        match = _CASE.match(line)
        if match is None:
            continue
        index, name = int(match.group(1)), match.group(2)
        fields = tuple(f.strip() for f in match.group(3).split(","))
        if len(fields) != 4 or name in groups or any(g.index == index for g in groups.values()):
            raise ValueError(f"{EXPLAIN_CHUNK}: group line {line.strip()!r} is not 'case N: ... // name: four fields' "
                             "with a new name and number")
        groups[name] = Group(index, name, fields)
    return groups


def read_sample_kinds(text: str) -> dict[int, tuple[str, str]]:
    """Sample kind code -> (name, what it is), from the recorder's constants."""
    kinds = {}
    for line in text.splitlines():
        match = _KIND.match(line)
        if match is not None:
            kinds[int(float(match.group(2)))] = (match.group(1).lower(), match.group(3))
    return kinds


@lru_cache(maxsize=None)
def groups() -> dict[str, Group]:
    from bumpkit.gl.shader_source import package_shader_text

    return read_groups(package_shader_text(EXPLAIN_CHUNK))


@lru_cache(maxsize=None)
def sample_kinds() -> dict[int, tuple[str, str]]:
    from bumpkit.gl.shader_source import package_shader_text

    return read_sample_kinds(package_shader_text(RECORD_FILE))


def group(name: str) -> Group:
    try:
        return groups()[name]
    except KeyError:
        raise KeyError(f"output=explain has no group {name!r} (groups: {', '.join(groups())})") from None
