"""The GPU side of explain mode: one technique's ``output=explain`` program, drawn into a
float target once per value group (:mod:`bumpkit.explain.groups`), for the whole frame or
for a few pixels around the one being explained.

Everything read here is what the technique's own shader computed: the same files, the
same defines, plus ``DEBUG_EXPLAIN`` (which replaces the output colour by the group's
values and makes the parallax chunks record their samples). The terms of the lighting sum
come from the same program too, drawn with the products of the lighting constants
switched off one by one (the sum is linear in each):

    ambient  = shaded(K_diff L_diff = 0, K_spec L_spec = 0)
    diffuse  = shaded(K_spec L_spec = 0) - ambient
    specular = shaded - ambient - diffuse
"""

from __future__ import annotations

import numpy as np

from bumpkit.errors import InputError
from bumpkit.explain.groups import group
from bumpkit.i18n import N_, Text

BOX = 8
"""Side of the rectangle drawn around an explained pixel (whole 2x2 quads around it)."""

ZERO = (0.0, 0.0, 0.0, 0.0)
TERM_SWITCHES = {
    "ambient": {"diffuse_factor": ZERO, "specular_factor": ZERO},
    "ambient_diffuse": {"specular_factor": ZERO},
    "all": {},
}


def explainable_names() -> list[str]:
    from bumpkit.techniques import CATALOGUE
    from bumpkit.techniques.outputs import explains

    return [name for name, tech in CATALOGUE.items() if explains(tech)]


class Probe:
    """``technique`` (a catalogue name or Technique) with ``params`` on ``scene`` at
    ``phase``, drawn by ``renderer`` with ``output=explain``."""

    def __init__(self, renderer, scene, technique, params: dict | None = None, phase: float = 0.0):
        from bumpkit.render.uniforms import technique_uniforms
        from bumpkit.techniques import get_technique
        from bumpkit.techniques.outputs import explains

        tech = get_technique(technique) if isinstance(technique, str) else technique
        if not explains(tech):
            raise InputError(Text(N_("technique {name} has no explain output; explain one of: {names}"), name=tech.name, names=', '.join(explainable_names())))
        self.renderer = renderer
        self.scene = scene
        self.technique = tech
        self.params = {k: v for k, v in dict(params or {}).items() if k != "output"}
        self.phase = float(phase)
        self.recipe = tech.recipe(scene, {**self.params, "output": "explain"})
        self.program = renderer.programs.get(self.recipe)
        self.uniforms = technique_uniforms(tech, scene, self.params)
        self.options = tech.bind(self.params).draw_options(scene.maps)  # as the renderer draws it

    def _draw(self, name: str, *, index: int = 0, switches: dict | None = None, box=None) -> np.ndarray:
        uniforms = {**self.uniforms, **(switches or {}), "explain_group": group(name).index, "explain_index": int(index)}
        return self.renderer.draw_data(self.program, self.scene, self.phase, uniforms, self.options,
                                       patches=self.technique.patches, box=box)

    def frame(self, name: str, *, index: int = 0, switches: dict | None = None) -> np.ndarray:
        """(H, W, 4) float32: group ``name`` for every pixel (zeros where nothing is drawn)."""
        return self._draw(name, index=index, switches=switches)

    def at(self, name: str, pixel: tuple[int, int], *, index: int = 0, switches: dict | None = None) -> np.ndarray:
        """(4,) float32: group ``name`` at ``pixel = (x, row)``, row 0 = top."""
        box, (bx, by) = self._box(pixel)
        return self._draw(name, index=index, switches=switches, box=box)[by, bx]

    def _box(self, pixel):
        width, height = self.renderer.size
        x, row = pixel
        x0 = min(max(0, (x // 2) * 2 - BOX // 2 + 2), max(width - BOX, 0))
        r0 = min(max(0, (row // 2) * 2 - BOX // 2 + 2), max(height - BOX, 0))
        box = (x0, r0, min(BOX, width - x0), min(BOX, height - r0))
        return box, (x - x0, row - r0)

    def terms(self, pixel: tuple[int, int]) -> dict[str, np.ndarray]:
        """The lighting sum's terms at ``pixel`` (module docstring), each (4,) float32, and
        the shaded colour they add up to."""
        drawn = {key: self.at("shaded", pixel, switches=switches) for key, switches in TERM_SWITCHES.items()}
        return {"ambient": drawn["ambient"], "diffuse": drawn["ambient_diffuse"] - drawn["ambient"],
                "specular": drawn["all"] - drawn["ambient_diffuse"], "shaded": drawn["all"]}

    def samples(self, pixel: tuple[int, int], count: int, sample: str, kind: str | None = None) -> list[np.ndarray]:
        """The first ``count`` recorded samples of group ``sample`` at ``pixel``, with the
        kind from group ``kind`` appended when given: one draw (or two) per sample."""
        out = []
        for k in range(count):
            values = self.at(sample, pixel, index=k)
            if kind is not None:
                values = np.append(values, self.at(kind, pixel, index=k)[0])
            out.append(values)
        return out
