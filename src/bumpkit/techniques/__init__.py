"""The technique catalogue: what each technique is, where the lecture teaches it, which
shader chunks make it, and the parameters it exposes (with ranges, for CLI and viewer).

A technique is data: a set of ``USE_*`` features switched on in the shared surface
programs (``shaders/programs/surface.*.glsl``), plus parameters bound to uniforms.
Adding a technique means adding a chunk and an entry in one family module here.
"""

from __future__ import annotations

from bumpkit.errors import InputError
from bumpkit.techniques import classic_bump, ggsample09, materials, parallax
from bumpkit.techniques.lighting import LIGHTING_PARAMETERS
from bumpkit.techniques.model import Choice, Parameter, Pass, Preset, Technique, index, scene_defines
from bumpkit.validation import shown
from bumpkit.i18n import N_, Text

FAMILIES = (ggsample09, materials, classic_bump, parallax)

CATALOGUE: dict[str, Technique] = index([t for f in FAMILIES for t in f.TECHNIQUES], "technique")
PRESETS: dict[str, Preset] = index([p for f in FAMILIES for p in f.PRESETS], "preset")


def get_technique(name: str) -> Technique:
    """The catalogue's technique of that name; anything else (a non-name too) is refused."""
    if not isinstance(name, str) or name not in CATALOGUE:
        raise InputError(Text(N_("unknown technique {name}; choose from: {choices}"), name=shown(name),
                              choices=", ".join(sorted(CATALOGUE))))
    return CATALOGUE[name]


def get_preset(name: str) -> Preset:
    """The preset of that name; anything else is refused."""
    if not isinstance(name, str) or name not in PRESETS:
        raise InputError(Text(N_("unknown preset {name}; choose from: {choices} (or see --list-presets)"),
                              name=shown(name),
                              choices=", ".join(sorted(PRESETS))))
    return PRESETS[name]


__all__ = [
    "CATALOGUE", "PRESETS", "LIGHTING_PARAMETERS", "Choice", "Parameter", "Pass", "Preset", "Technique",
    "get_preset", "get_technique", "scene_defines",
]
