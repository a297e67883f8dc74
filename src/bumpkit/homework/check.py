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

Two more things fail a check whatever the frames look like, each with its own hint:

* a frame far slower than the answer's (:mod:`bumpkit.homework.speed`: more than
  :attr:`~bumpkit.homework.compare.Thresholds.max_time_ratio` times), a loop that may
  never end on a GPU although llvmpipe cuts it short;
* a value the shaders read and never write (:mod:`bumpkit.homework.unwritten`: ``fc``,
  or an ``in`` the vertex shader does not hand over), whose picture is undefined.

The hint is the first that applies of: too slow, an unwritten value, nothing drawn, the
closest usual mistake, a description of the difference (:data:`NAMED_MISTAKES` lists
every name a hint can give).

:func:`check_program` draws and judges in this process (trusted shaders, tests); the
command line draws a student's frames in the drawing process
(:mod:`bumpkit.homework.watchdog`) and judges them there with :func:`judge_frames`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from bumpkit.homework.compare import FrameComparison, Thresholds, compare_frames, montage
from bumpkit.homework.diagnostics import StudentSource
from bumpkit.homework.hints import HINT_LEVELS, MISTAKES, NOTHING_DRAWN, Hint, MistakeGallery, correct_decode, diagnose
from bumpkit.homework.scene import render_frame
from bumpkit.homework.speed import TOO_SLOW, FrameSpeed, timed, too_slow_hint
from bumpkit.homework.unwritten import NAMES as UNWRITTEN_NAMES, unwritten_hint
from bumpkit.i18n import cell_width, pad, tr
from bumpkit.render import Renderer, Scene

CHECK_PHASES = (0.0, 0.0625, 0.125, 0.1875)
"""ggsample09 phases t of the check: 0, 90, 180 and 270 degrees of turn (4π t)."""

REFERENCE_TECHNIQUE = "ggsample09-bump"

NAMED_MISTAKES = (TOO_SLOW, *UNWRITTEN_NAMES, NOTHING_DRAWN.mistake, *(m.name for m in MISTAKES))
"""Every name a failing check's hint can give (in the order they are tried), besides
None for a difference bumpkit does not recognise."""


def reference_frames(renderer: Renderer, scene: Scene, phases=CHECK_PHASES) -> list[np.ndarray]:
    """bumpkit's answer at each phase."""
    return timed_reference(renderer, scene, phases)[0]


def timed_reference(renderer: Renderer, scene: Scene, phases=CHECK_PHASES) -> tuple[list[np.ndarray], tuple[float, ...]]:
    """bumpkit's answer at each phase, and the seconds each frame took (drawn and read
    back, as :func:`~bumpkit.homework.scene.render_frame` does the student's)."""
    drawn = [timed(lambda p=phase: renderer.render(scene, REFERENCE_TECHNIQUE, p)) for phase in phases]
    return [frame for frame, _ in drawn], tuple(seconds for _, seconds in drawn)


@dataclass(frozen=True)
class CheckResult:
    """The outcome of a check: per-phase numbers, the frames, the frames' speed against the
    answer's (None when not timed), a hint when failing; ``unwritten`` is the hint for a
    value the shaders read and never write (None when there is none)."""

    comparisons: tuple[FrameComparison, ...]
    thresholds: Thresholds
    hint: Hint | None
    frames: tuple[np.ndarray, ...]
    references: tuple[np.ndarray, ...]
    speed: FrameSpeed | None = None
    unwritten: Hint | None = None

    @property
    def frames_match(self) -> bool:
        return all(c.passes(self.thresholds) for c in self.comparisons)

    @property
    def too_slow(self) -> bool:
        return self.speed is not None and self.speed.too_slow(self.thresholds.max_time_ratio)

    @property
    def passed(self) -> bool:
        return self.frames_match and not self.too_slow and self.unwritten is None

    def verdict_lines(self) -> list[str]:
        """``PASS: ...``, or a ``FAIL: ...`` line for each reason (as ``homework check``
        prints them, in the current language)."""
        needed = self.thresholds.describe()
        if self.passed:
            return [tr("PASS: your frames match the answer ({needed})", needed=needed)]
        lines = []
        if not self.frames_match:
            lines.append(tr("FAIL: your frames differ from the answer (needed: {needed})", needed=needed))
        if self.too_slow:
            lines.append(tr("FAIL: your shader takes {ratio} the answer's time to draw a frame (needed: at most "
                            "{limit}x)", ratio=self.speed.shown(), limit=f"{self.thresholds.max_time_ratio:g}"))
        if self.unwritten is not None:
            lines.append(tr("FAIL: your shaders read a value they never write, which a GPU leaves undefined"))
        return lines

    def report(self, level: int, note: str | None = None) -> list[str]:
        """What ``homework check`` prints, in the current language: the table, the
        verdicts, then for a failure the hints up to ``level`` and ``note`` (why the level
        is capped) or where more is."""
        lines = [self.table(), *self.verdict_lines()]
        if not self.passed:
            lines.extend(self.hint.lines(level))
            if note:
                lines.append(note)
            elif level < max(HINT_LEVELS):
                lines.append(tr("(more with --hint {level})", level=level + 1))
        return lines

    @property
    def montage(self) -> np.ndarray:
        """One row per phase: the student's frame, the answer's, the heat map."""
        return montage(list(zip(self.frames, self.references)))

    def table(self) -> str:
        """The phase table; each cell padded to the columns a terminal shows (Japanese
        headings are two columns a character)."""
        heads = (tr("phase t"), tr("PSNR (dB)"), tr("max error"), tr("differing"), tr("result"))
        rows = []
        for c in self.comparisons:
            psnr = "inf" if math.isinf(c.psnr) else f"{c.psnr:.2f}"
            verdict = tr("ok") if c.passes(self.thresholds) else tr("DIFFERS")
            rows.append((f"{c.phase:.4f}", psnr, f"{c.max_error}/255", f"{c.differing_share:.3%}", verdict))
        widths = [max([least] + [cell_width(row[i]) for row in [heads, *rows]]) for i, least in enumerate((8, 9, 11, 8))]
        return "\n".join("  ".join([*(pad(cell, widths[i], ">") for i, cell in enumerate(row[:4])), row[4]]).rstrip()
                         for row in [heads, *rows])


def judge_frames(renderer: Renderer, student: list[np.ndarray], scene: Scene, *, phases=CHECK_PHASES,
                 thresholds: Thresholds = Thresholds(), reference: list[np.ndarray] | None = None,
                 gallery: MistakeGallery | None = None, heat_map_name: str | None = None,
                 sources: Mapping[str, StudentSource] | None = None, seconds: Sequence[float] | None = None,
                 answer_seconds: Sequence[float] | None = None) -> CheckResult:
    """Compare the student's frames at ``phases`` with the answer's; diagnose a failure.

    ``reference`` are the answer's frames when already drawn; ``gallery`` a long-lived
    :class:`~bumpkit.homework.hints.MistakeGallery`; ``heat_map_name`` is only named in
    the hint (where the caller writes the montage). ``sources`` are the student's files as
    compiled (``program.extra`` of :func:`~bumpkit.homework.program.build_student_program`),
    for the unwritten values and the loops a hint names. ``seconds`` are the student's frame
    times, ``answer_seconds`` the answer's drawn the same way (timed here when not given);
    without ``seconds`` nothing is timed.
    """
    if reference is None or (seconds is not None and answer_seconds is None):
        reference, timings = timed_reference(renderer, scene, phases)
        answer_seconds = timings if answer_seconds is None else answer_seconds
    comparisons = tuple(compare_frames(s, r, phase=p, tolerance=thresholds.pixel_tolerance)
                        for s, r, p in zip(student, reference, phases))
    speed = FrameSpeed(tuple(seconds), tuple(answer_seconds)) if seconds is not None else None
    unwritten = unwritten_hint(sources) if sources is not None else None
    result = CheckResult(comparisons, thresholds, None, tuple(student), tuple(reference), speed, unwritten)
    hint = None
    if result.too_slow:
        hint = too_slow_hint(speed, sources, correct_decode(scene.normal_format))
    elif unwritten is not None:
        hint = unwritten
    elif not result.frames_match:
        hint = diagnose(renderer, scene, student, phases, thresholds, reference=reference,
                        heat_map_name=heat_map_name, gallery=gallery)
    return CheckResult(comparisons, thresholds, hint, tuple(student), tuple(reference), speed, unwritten)


def check_program(renderer: Renderer, program, scene: Scene, *, phases=CHECK_PHASES,
                  thresholds: Thresholds = Thresholds(), heat_map_name: str | None = None) -> CheckResult:
    """Draw ``program`` at ``phases`` in this process, timing each frame, and judge it
    (:func:`judge_frames`, which draws and times the answer right after)."""
    drawn = [timed(lambda p=phase: render_frame(renderer, program, scene, p)) for phase in phases]
    return judge_frames(renderer, [frame for frame, _ in drawn], scene, phases=phases, thresholds=thresholds,
                        heat_map_name=heat_map_name, sources=getattr(program, "extra", None),
                        seconds=[seconds for _, seconds in drawn])
