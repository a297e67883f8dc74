"""The technique catalogue: what each technique is, where the lecture teaches it, which
shader chunks make it, and the parameters it exposes (with ranges, for CLI and viewer).

A technique is data: a set of ``USE_*`` features switched on in the shared surface
programs (``shaders/programs/surface.*.glsl``), plus parameters bound to uniforms.
Adding a technique means adding a chunk and an entry here, not a new program.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bumpkit.errors import InputError
from bumpkit.gl.programs import ProgramRecipe


@dataclass(frozen=True)
class Parameter:
    """A uniform a user may set: default, inclusive range, one-line help."""

    name: str
    default: float
    minimum: float
    maximum: float
    help: str

    def check(self, value: float) -> float:
        value = float(value)
        if not (self.minimum <= value <= self.maximum):
            raise InputError(f"parameter {self.name}={value:g} is outside {self.minimum:g}..{self.maximum:g}")
        return value


@dataclass(frozen=True)
class Technique:
    name: str
    title: str
    section: str
    summary: str
    features: tuple[str, ...]
    parameters: tuple[Parameter, ...] = ()
    vertex: str = "programs/surface.vert.glsl"
    fragment: str = "programs/surface.frag.glsl"
    needs: tuple[str, ...] = field(default=("color",))

    def recipe(self, scene=None) -> ProgramRecipe:
        """The program for this technique; the scene adds features its maps imply."""
        defines = {feature: 1 for feature in self.features}
        if scene is not None and scene.normal_format != "rgba8" and "USE_NORMAL_MAP" in defines:
            defines["NORMAL_MAP_SIGNED"] = 1
        return ProgramRecipe(vertex=self.vertex, fragment=self.fragment, defines=tuple(sorted(defines.items())))

    def uniforms(self, params: dict | None = None) -> dict[str, float]:
        params = dict(params or {})
        known = {p.name: p for p in self.parameters}
        unknown = sorted(set(params) - set(known))
        if unknown:
            choices = ", ".join(known) or "none"
            raise InputError(f"technique {self.name} has no parameter {unknown[0]!r} (parameters: {choices})")
        return {name: p.check(params.get(name, p.default)) for name, p in known.items()}


NORMAL_SCALE = Parameter("normal_scale", 1.0, 0.0, 8.0, "scales the normal map's x and y before renormalising")

CATALOGUE: dict[str, Technique] = {
    t.name: t
    for t in (
        Technique(
            name="ggsample09",
            title="ggsample09 as shipped",
            section="§10",
            summary="the homework program before the homework: per-pixel Blinn-Phong with a flat normal, highlights only where the height is 0",
            features=("USE_ALBEDO_MAP", "USE_SEA_HIGHLIGHT"),
        ),
        Technique(
            name="ggsample09-bump",
            title="ggsample09 with bump mapping (the homework answer)",
            section="§5.5, §5.7, §10",
            summary="the tangent-space normal from the normal map made from the height map (nz = 10), highlights only where the height is 0",
            features=("USE_ALBEDO_MAP", "USE_NORMAL_MAP", "USE_SEA_HIGHLIGHT"),
            parameters=(NORMAL_SCALE,),
        ),
    )
}


def get_technique(name: str) -> Technique:
    try:
        return CATALOGUE[name]
    except KeyError:
        raise InputError(f"unknown technique {name!r}; choose from: {', '.join(sorted(CATALOGUE))}") from None
