"""Lighting and material constants of the Blinn-Phong core (docs/lecture/01-lighting.md).

Defaults are ggsample09.frag's: L_amb = 0.2, L_diff = L_spec = 1 (alpha 0), K_amb =
K_diff = 0.6, K_spec = 0.4, K_shi = 40. Each field is the uniform of the same name in
``shaders/common/lighting.glsl``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

Vec4 = tuple[float, float, float, float]


@dataclass(frozen=True)
class Lighting:
    lamb: Vec4 = (0.2, 0.2, 0.2, 1.0)
    ldiff: Vec4 = (1.0, 1.0, 1.0, 0.0)
    lspec: Vec4 = (1.0, 1.0, 1.0, 0.0)
    kamb: Vec4 = (0.6, 0.6, 0.6, 1.0)
    kdiff: Vec4 = (0.6, 0.6, 0.6, 1.0)
    kspec: Vec4 = (0.4, 0.4, 0.4, 1.0)
    kshi: float = 40.0

    def uniforms(self) -> dict[str, object]:
        return asdict(self)
