"""The atlas's rows: every surface-detail technique of the catalogue, with the parameters
that tie it to the shared surface (:mod:`bumpkit.atlas.scenes`), and the techniques left
out, with the reason.

Each row keeps its catalogue defaults except where the surface fixes a value: the height
scale and bias of the parallax family (``height_scale = s``, ``height_bias = -s``; the
LearnOpenGL baseline's depth ``1 - h`` is the same surface), the displacement in the
view's object units, ``bump_nz`` of height-field bump mapping. Self-shadowing is off:
the ground truth is a rasterised mesh, which casts no shadows on itself, so a technique's
shadow would count as an error it does not make. Rows whose technique needs vertices get
the mesh the catalogue's own presets and benchmark give it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from bumpkit.i18n import N_, Text

FLOOR = "phong"
"""Plain per-pixel Phong, no surface detail: the floor every technique should beat."""


@dataclass(frozen=True)
class Entry:
    label: str
    technique: str
    params: dict = field(default_factory=dict)
    height: str = "none"  # none | relief (scale and bias) | learnopengl (scale) | displacement | bump (nz)
    meshes: dict = field(default_factory=dict)  # mesh kind -> segments, when not the view's base mesh

    def resolve(self, scene_set, view) -> dict:
        """The parameter values of this row in ``view`` of ``scene_set``'s surface."""
        s = scene_set.surface.height_scale
        params = dict(self.params)
        if self.height == "relief":
            params.update(height_scale=s, height_bias=-s)
        elif self.height == "learnopengl":
            params.update(height_scale=s)
        elif self.height == "displacement":
            params.update(scene_set.displacement(view))
        elif self.height == "bump":
            params.update(bump_nz=scene_set.surface.nz)
        return params

    def mesh_segments(self, view) -> tuple[int, ...] | str:
        return self.meshes.get(view.mesh, "base")


_NO_SHADOW = {"shadow": "off"}

ENTRIES = (
    Entry("Phong, no surface detail (floor)", FLOOR),
    Entry("height-field bump", "height-bump", height="bump"),
    Entry("emboss", "emboss"),
    Entry("Blinn's method", "blinn"),
    Entry("normal mapping", "normal-map"),
    Entry("Dot3 (cube map)", "dot3"),
    Entry("parallax (v.z)", "parallax", height="relief"),
    Entry("parallax (limited)", "parallax", {"parallax_form": "limited"}, height="relief"),
    Entry("steep parallax", "steep-parallax", _NO_SHADOW, height="relief"),
    Entry("POM", "pom", _NO_SHADOW, height="relief"),
    Entry("baseline: LearnOpenGL POM", "pom-learnopengl", height="learnopengl"),
    Entry("relief", "relief", _NO_SHADOW, height="relief"),
    Entry("displacement (tessellation)", "displacement", height="displacement", meshes={"plane": (16,), "sphere": (64, 32)}),
    Entry("displacement (vertex stage)", "displacement-vertex", height="displacement",
          meshes={"plane": (256,), "sphere": (256, 128)}),
)

SURFACE_FAMILIES = ("classic-bump", "parallax")
"""Catalogue families whose every technique is a row."""

_REASONS = {
    "ggsample09": "the homework program as shipped: a flat normal, no surface detail (phong is the floor)",
    "ggsample09-bump": "normal mapping plus ggsample09's sea-highlight mask, a material rule: normal mapping stands for it",
}
_MATERIAL_REASON = "material or alpha mapping: it changes colour, highlight or coverage, not the surface's shape"


def skipped() -> list[dict]:
    """Every catalogue technique that is not a row, with the reason."""
    from bumpkit.techniques import CATALOGUE

    used = {e.technique for e in ENTRIES}
    return [{"technique": name, "reason": _REASONS.get(name, _MATERIAL_REASON)}
            for name, tech in CATALOGUE.items() if name not in used]


def select(labels_or_techniques=None) -> tuple[Entry, ...]:
    """The rows named by label or technique (all when None), in atlas order."""
    if labels_or_techniques is None:
        return ENTRIES
    wanted = set(labels_or_techniques)
    chosen = tuple(e for e in ENTRIES if e.label in wanted or e.technique in wanted)
    known = {e.label for e in ENTRIES} | {e.technique for e in ENTRIES}
    unknown = sorted(wanted - known)
    if unknown:
        from bumpkit.errors import InputError

        raise InputError(Text(N_("the atlas has no row {names}; choose from: {names2}"), names=', '.join(map(repr, unknown)), names2=', '.join(sorted({e.technique for e in ENTRIES}))))
    return chosen


__all__ = ["ENTRIES", "FLOOR", "SURFACE_FAMILIES", "Entry", "select", "skipped"]
