"""Presets: a technique on a built-in scene with chosen parameters, by name.

``bumpkit render --preset NAME`` and the demo use these; ``--list-presets`` prints them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bumpkit.errors import InputError


@dataclass(frozen=True)
class Preset:
    name: str
    technique: str
    description: str
    material: str = "planet"
    params: dict = field(default_factory=dict)


PRESETS: dict[str, Preset] = {
    p.name: p
    for p in (
        Preset("ggsample09", "ggsample09", "the homework program as shipped: textured planet, flat normal, highlights on the seas"),
        Preset("ggsample09-bump", "ggsample09-bump", "the homework answer: the planet bump-mapped from its height map (nz = 10)"),
    )
}


def get_preset(name: str) -> Preset:
    try:
        return PRESETS[name]
    except KeyError:
        raise InputError(f"unknown preset {name!r}; choose from: {', '.join(sorted(PRESETS))} (or see --list-presets)") from None
