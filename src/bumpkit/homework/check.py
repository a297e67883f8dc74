"""``bumpkit homework check``: the student's frames against bumpkit's answer.

The reference is the catalogue technique ``ggsample09-bump``: bumpkit's own shaders,
which draw the same pixels as a right student answer (``normalize(texture(normal,
tc).xyz * 2.0 - 1.0)``) with the default RGBA8 normal map; with a float normal map it
reads the signed normal the original stores there. No answer shader ships in the package.
Both are drawn at :data:`CHECK_PHASES` (four quarter turns of the sphere) and compared by
:mod:`bumpkit.homework.compare`. The check passes when every phase matches within
:class:`~bumpkit.homework.compare.Thresholds`; those allow an answer written another
way (another order of operations, an equivalent decode) and reject every mistake in
:mod:`bumpkit.homework.hints`, whose :class:`~bumpkit.homework.hints.Hint` is given when
a check fails.

:func:`check_program` draws and judges in this process (trusted shaders, tests); the
command line draws a student's frames in the drawing process
(:mod:`bumpkit.homework.watchdog`) and judges them there with :func:`judge_frames`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bumpkit.homework.compare import FrameComparison, Thresholds, compare_frames, montage
from bumpkit.homework.hints import Hint, MistakeGallery, diagnose
from bumpkit.homework.scene import render_frame
from bumpkit.render import Renderer, Scene

CHECK_PHASES = (0.0, 0.0625, 0.125, 0.1875)
"""ggsample09 phases t of the check: 0, 90, 180 and 270 degrees of turn (4π t)."""

REFERENCE_TECHNIQUE = "ggsample09-bump"


def reference_frames(renderer: Renderer, scene: Scene, phases=CHECK_PHASES) -> list[np.ndarray]:
    """bumpkit's answer at each phase."""
    return [renderer.render(scene, REFERENCE_TECHNIQUE, phase) for phase in phases]


@dataclass(frozen=True)
class CheckResult:
    """The outcome of a check: per-phase numbers, the frames, a hint when failing."""

    comparisons: tuple[FrameComparison, ...]
    thresholds: Thresholds
    hint: Hint | None
    frames: tuple[np.ndarray, ...]
    references: tuple[np.ndarray, ...]

    @property
    def passed(self) -> bool:
        return all(c.passes(self.thresholds) for c in self.comparisons)

    @property
    def montage(self) -> np.ndarray:
        """One row per phase: the student's frame, the answer's, the heat map."""
        return montage(list(zip(self.frames, self.references)))

    def table(self) -> str:
        lines = [f"{'phase t':>8}  {'PSNR (dB)':>9}  {'max error':>9}  {'differing':>9}  result"]
        for c in self.comparisons:
            psnr = "inf" if math.isinf(c.psnr) else f"{c.psnr:.2f}"
            verdict = "ok" if c.passes(self.thresholds) else "DIFFERS"
            lines.append(f"{c.phase:>8.4f}  {psnr:>9}  {c.max_error:>7}/255  {c.differing_share:>8.3%}  {verdict}")
        return "\n".join(lines)


def judge_frames(renderer: Renderer, student: list[np.ndarray], scene: Scene, *, phases=CHECK_PHASES,
                 thresholds: Thresholds = Thresholds(), reference: list[np.ndarray] | None = None,
                 gallery: MistakeGallery | None = None, heat_map_name: str | None = None) -> CheckResult:
    """Compare the student's frames at ``phases`` with the answer's; diagnose a failure.

    ``reference`` are the answer's frames when already drawn; ``gallery`` a long-lived
    :class:`~bumpkit.homework.hints.MistakeGallery`; ``heat_map_name`` is only named in
    the hint (where the caller writes the montage).
    """
    reference = reference if reference is not None else reference_frames(renderer, scene, phases)
    comparisons = tuple(compare_frames(s, r, phase=p, tolerance=thresholds.pixel_tolerance)
                        for s, r, p in zip(student, reference, phases))
    hint = None
    if not all(c.passes(thresholds) for c in comparisons):
        hint = diagnose(renderer, scene, student, phases, thresholds, reference=reference,
                        heat_map_name=heat_map_name, gallery=gallery)
    return CheckResult(comparisons, thresholds, hint, tuple(student), tuple(reference))


def check_program(renderer: Renderer, program, scene: Scene, *, phases=CHECK_PHASES,
                  thresholds: Thresholds = Thresholds(), heat_map_name: str | None = None) -> CheckResult:
    """Draw ``program`` at ``phases`` in this process and judge it (:func:`judge_frames`)."""
    student = [render_frame(renderer, program, scene, phase) for phase in phases]
    return judge_frames(renderer, student, scene, phases=phases, thresholds=thresholds, heat_map_name=heat_map_name)
