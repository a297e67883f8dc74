"""Lighting and material constants of the Blinn-Phong core (docs/lecture/01-lighting.md).

Defaults are ggsample09.frag's (L_amb = 0.2, L_diff = L_spec = 1 (alpha 0), K_amb =
K_diff = 0.6, K_spec = 0.4, K_shi = 40), taken from the catalogue's shared parameters
(:data:`bumpkit.techniques.lighting.LIGHTING_PARAMETERS`), their one source. Each field is
the uniform of the same name in ``shaders/common/lighting.glsl``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from bumpkit.techniques.lighting import LIGHTING_PARAMETERS

Vec4 = tuple[float, float, float, float]

_DEFAULT = {p.name: p.default for p in LIGHTING_PARAMETERS}
"""The one source of the defaults: the catalogue's shared parameters (``--set kamb=...``)."""


@dataclass(frozen=True)
class Lighting:
    lamb: Vec4 = _DEFAULT["lamb"]
    ldiff: Vec4 = _DEFAULT["ldiff"]
    lspec: Vec4 = _DEFAULT["lspec"]
    kamb: Vec4 = _DEFAULT["kamb"]
    kdiff: Vec4 = _DEFAULT["kdiff"]
    kspec: Vec4 = _DEFAULT["kspec"]
    kshi: float = _DEFAULT["kshi"]

    def uniforms(self) -> dict[str, object]:
        return asdict(self)
