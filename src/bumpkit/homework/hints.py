"""Hints for a failing check: which usual mistake the student's frames look like.

Each :class:`Mistake` is a variant of the answer (``templates/mistakes.frag.glsl`` with
the mistake's defines) drawn with the shipped vertex shader. When the student's frames
match a variant within the check's thresholds (and the answer they do not), its hint is
the diagnosis; among several, the closest (highest mean PSNR) wins. A picture with
nothing drawn is recognised first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bumpkit.homework.compare import Thresholds, compare_frames
from bumpkit.homework.scene import is_blank, render_frame
from bumpkit.homework.starter import MISTAKES_FILE, template_text
from bumpkit.render import Renderer, Scene

RGBA8_DECODE = {"DECODE_SCALE": 2.0, "DECODE_BIAS": -1.0}
SIGNED_DECODE = {"DECODE_SCALE": 1.0, "DECODE_BIAS": 0.0}

NOTHING_DRAWN = ("nothing was drawn (every pixel is the background): does ggsample09.vert still set "
                 "gl_Position = mc * pv, and does ggsample09.frag write fc?")


def correct_decode(normal_format: str) -> str:
    """The GLSL that turns the normal map's texel into n, for a normal map format."""
    if normal_format == "rgba8":
        return "nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0)"
    return "nn = normalize(texture(normal, tc).xyz)"


@dataclass(frozen=True)
class Mistake:
    """A typical wrong answer: the defines that draw it and what to tell the student.

    ``formats`` limits it to some normal map formats (``()`` = all); ``hint`` may use
    ``{decode}`` (the right decode for the format) and ``{format}``.
    """

    name: str
    hint: str
    defines: dict = field(default_factory=dict)
    formats: tuple[str, ...] = ()

    def applies_to(self, normal_format: str) -> bool:
        return not self.formats or normal_format in self.formats

    def all_defines(self, normal_format: str) -> dict:
        base = dict(RGBA8_DECODE if normal_format == "rgba8" else SIGNED_DECODE)
        base.update(self.defines)
        return base

    def message(self, normal_format: str) -> str:
        return self.hint.format(decode=correct_decode(normal_format), format=normal_format)


MISTAKES = (
    Mistake("flat", "your result equals the shipped shader: the normal map is not used (nn is still vec3(0, 0, 1)); "
            "take the normal from it: {decode}", {"MISTAKE_FLAT": 1}),
    Mistake("green-inverted", "green channel looks inverted: the y of your normal has the wrong sign; "
            "use the map's y as it is ({decode})", {"NORMAL_SIGN": "vec3(1.0, -1.0, 1.0)"}),
    Mistake("red-inverted", "red channel looks inverted: the x of your normal has the wrong sign; "
            "use the map's x as it is ({decode})", {"NORMAL_SIGN": "vec3(-1.0, 1.0, 1.0)"}),
    Mistake("red-green-inverted", "red and green channels look inverted: x and y of your normal have the wrong sign, "
            "so the bumps are lit from the wrong side ({decode})", {"NORMAL_SIGN": "vec3(-1.0, -1.0, 1.0)"}),
    Mistake("not-decoded", "the normal map's texel is used as the normal without decoding: an 8-bit map stores "
            "0.5 n + 0.5, so decode it: {decode}", dict(SIGNED_DECODE), formats=("rgba8",)),
    Mistake("decoded-signed", "with --normal-format {format} the normal map stores the signed normal itself (as the "
            "original does with a float texture): do not apply * 2.0 - 1.0; {decode}", dict(RGBA8_DECODE),
            formats=("rgba16f", "rgba32f")),
    Mistake("not-normalized", "the decoded normal is not normalised: 8-bit texels give it a length a little off 1, "
            "which the highlight's power of 40 turns into visible errors; normalise it: {decode}",
            {"MISTAKE_NOT_NORMALIZED": 1}, formats=("rgba8",)),
    Mistake("highlight-everywhere", "highlights appear on land too: keep step(texture(normal, tc).w, 0.0) so that only "
            "the seas (height 0) shine", {"MISTAKE_HIGHLIGHT_EVERYWHERE": 1}),
)


class MistakeGallery:
    """Programs of the mistakes, built once per renderer and format."""

    def __init__(self, renderer: Renderer):
        self.renderer = renderer
        self._programs: dict[tuple[str, str], object] = {}

    def program(self, mistake: Mistake, normal_format: str):
        key = (mistake.name, normal_format)
        if key not in self._programs:
            from bumpkit.gl.programs import build_program
            from bumpkit.gl.shader_source import assemble

            sources = {
                "vertex_shader": assemble("ggsample09.vert", read=template_text),
                "fragment_shader": assemble(MISTAKES_FILE, defines=mistake.all_defines(normal_format), read=template_text),
            }
            self._programs[key] = build_program(self.renderer.ctx, sources)
        return self._programs[key]

    def frames(self, mistake: Mistake, scene: Scene, phases) -> list[np.ndarray]:
        program = self.program(mistake, scene.normal_format)
        return [render_frame(self.renderer, program, scene, phase) for phase in phases]

    def release(self) -> None:
        for program in self._programs.values():
            self.renderer.forget(program)
            program.release()
        self._programs.clear()


def closest_mistake(gallery: MistakeGallery, scene: Scene, student: list[np.ndarray], phases, thresholds: Thresholds) -> Mistake | None:
    """The mistake whose frames the student's match at every phase (closest first)."""
    best, best_psnr = None, -math.inf
    for mistake in MISTAKES:
        if not mistake.applies_to(scene.normal_format):
            continue
        comparisons = [compare_frames(s, m, phase=p, tolerance=thresholds.pixel_tolerance)
                       for s, m, p in zip(student, gallery.frames(mistake, scene, phases), phases)]
        if all(c.passes(thresholds) for c in comparisons):
            psnr = float(np.mean([min(c.psnr, 1000.0) for c in comparisons]))
            if psnr > best_psnr:
                best, best_psnr = mistake, psnr
    return best


def diagnose(renderer: Renderer, scene: Scene, student: list[np.ndarray], phases, thresholds: Thresholds, *, heat_map_name: str | None = None) -> str:
    """The hint for frames that failed the check."""
    if all(is_blank(frame, scene) for frame in student):
        return NOTHING_DRAWN
    gallery = MistakeGallery(renderer)
    try:
        mistake = closest_mistake(gallery, scene, student, phases, thresholds)
    finally:
        gallery.release()
    if mistake is not None:
        return mistake.message(scene.normal_format)
    where = f"the heat map {heat_map_name}" if heat_map_name else "a heat map (--diff)"
    return f"your frames differ from the reference answer in a way bumpkit does not recognise; {where} shows where (bright = large difference)"
