"""``bumpkit homework grade``: every student's folder checked as ``homework check`` does.

A submissions folder holds one folder per student, each with its own
``ggsample09.vert`` and ``ggsample09.frag`` (and, if the student changed them, its own
``color.tga`` / ``height.tga``: the answer is then drawn with those maps too, unless the
teacher asks for the built-in ones). Every student's program runs in the drawing process
under the time limit (:mod:`bumpkit.homework.watchdog`): a shader that never finishes a
frame, a crash of the driver, a compile error or an unreadable file is that student's
result (:data:`RESULTS`), and grading goes on with the next one.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bumpkit.errors import BumpkitError, GLUnavailableError, InputError
from bumpkit.homework.compare import FrameComparison, Thresholds
from bumpkit.homework.maps import DEFAULT_COLOR, DEFAULT_HEIGHT
from bumpkit.homework.program import FRAGMENT_FILE, VERTEX_FILE
from bumpkit.i18n import N_, shown, tr
from bumpkit.io._text import cannot_read
from bumpkit.validation import DEFAULT_NZ

RESULTS = ("pass", "fail", "too slow", "compile error", "time limit", "crash", "missing files", "bad input")
"""A student's result: the check passes; it fails on the frames (or a value the shaders
never write); a frame takes more than
:attr:`~bumpkit.homework.compare.Thresholds.max_time_ratio` times the answer's (a loop
that may never end on a GPU, whatever the frames look like); the shaders do not build; a
step took longer than the time limit; the drawing process died; ggsample09.vert or .frag
is not there; a file cannot be read (an empty shader, a corrupt map). They are the CSV's
values (scripts read them); :data:`RESULT_LABELS` are what a reader sees."""

RESULT_LABELS = {"pass": N_("pass"), "fail": N_("fail"), "too slow": N_("too slow"), "compile error": N_("compile error"),
                 "time limit": N_("time limit"), "crash": N_("crash"), "missing files": N_("missing files"),
                 "bad input": N_("bad input")}
"""Each result's msgid (the English is the result itself)."""


@dataclass(frozen=True)
class StudentGrade:
    """One student's outcome. ``frames`` and ``references`` (the check's four phases) are
    kept until the report has drawn its pictures from them (then ``pictures`` names them
    and the frames are dropped: a class of students fits in memory)."""

    name: str
    folder: Path
    result: str
    message: str = ""
    compiled: bool | None = None
    maps: str = "built-in"
    time_ratio: float | None = None  # the student's frame time over the answer's, when drawn
    comparisons: tuple[FrameComparison, ...] = ()
    frames: tuple[np.ndarray, ...] = field(default=(), repr=False)
    references: tuple[np.ndarray, ...] = field(default=(), repr=False)
    pictures: tuple[str, str] | None = None  # (thumbnail, heat map), once written

    @property
    def passed(self) -> bool:
        return self.result == "pass"


def student_folders(submissions: Path, *, skip: tuple[Path, ...] = ()) -> list[Path]:
    """The student folders in ``submissions``, sorted by name (hidden ones and ``skip``,
    the grader's own output folder, left out). Raises InputError when there are none."""
    submissions = Path(submissions)
    if not submissions.is_dir():
        raise InputError(tr("{path}: is a file, not a folder of submissions", path=submissions) if submissions.exists()
                         else tr("{path}: no such folder of submissions", path=submissions))
    skipped = {p.resolve() for p in skip}
    folders = sorted((p for p in submissions.iterdir() if p.is_dir() and not p.name.startswith(".")
                      and p.resolve() not in skipped), key=lambda p: p.name)
    if not folders:
        raise InputError(tr("{path}: no student folders (one folder per student, each with {vert} and {frag})",
                            path=submissions, vert=VERTEX_FILE, frag=FRAGMENT_FILE))
    return folders


def _own_maps(folder: Path) -> tuple[Path | None, Path | None]:
    color, height = folder / DEFAULT_COLOR, folder / DEFAULT_HEIGHT
    return (color if color.is_file() else None), (height if height.is_file() else None)


def maps_label(color: Path | None, height: Path | None) -> str:
    """Which maps a student was drawn with, in the current language."""
    own = [p.name for p in (color, height) if p is not None]
    if not own:
        return tr("built-in")
    if len(own) == 2:
        return tr("own {files}", files=" + ".join(own))
    return tr("own {file} (the other built-in)", file=own[0])


def _digest(path: Path | None) -> str | None:
    if path is None:
        return None
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        raise cannot_read(path, exc) from exc


class _Scenes:
    """The scene of each map set, by the files' contents: students who kept the maps
    ``homework init`` wrote share one scene (so the drawing process keeps the answer's
    and the mistakes' frames); the last :data:`KEPT` are kept."""

    KEPT = 4

    def __init__(self, nz: float, normal_format: str):
        self.nz, self.normal_format = nz, normal_format
        self._scenes: OrderedDict[tuple, object] = OrderedDict()

    def scene(self, color: Path | None, height: Path | None):
        from bumpkit.homework.maps import homework_maps
        from bumpkit.homework.scene import homework_scene

        key = (_digest(color), _digest(height))
        if key not in self._scenes:
            self._scenes[key] = homework_scene(homework_maps(color, height), nz=self.nz, normal_format=self.normal_format)
            while len(self._scenes) > self.KEPT:
                self._scenes.popitem(last=False)
        self._scenes.move_to_end(key)
        return self._scenes[key]


def grade_student(drawing, folder: Path, scenes: _Scenes, *, size: tuple[int, int], builtin_maps: bool = False,
                  thresholds: Thresholds = Thresholds()) -> StudentGrade:
    """Check one student's folder in ``drawing`` (a :class:`~bumpkit.homework.watchdog.DrawingProcess`)."""
    from bumpkit.homework.check import CHECK_PHASES
    from bumpkit.homework.diagnostics import StudentShaderError
    from bumpkit.homework.watchdog import DrawingCrashError, ShaderTimeLimitError

    name = folder.name
    vert, frag = folder / VERTEX_FILE, folder / FRAGMENT_FILE
    missing = [p.name for p in (vert, frag) if not p.is_file()]
    if missing:
        message = (tr("no {file} in {folder}", file=missing[0], folder=folder) if len(missing) == 1 else
                   tr("no {vert} or {frag} in {folder}", vert=missing[0], frag=missing[1], folder=folder))
        return StudentGrade(name, folder, "missing files", message)
    color, height = (None, None) if builtin_maps else _own_maps(folder)
    label = maps_label(color, height)
    compiled = None
    try:
        drawing.use_scene(scenes.scene(color, height), size)
        drawing.build(vert, frag)
        compiled = True
        for phase in CHECK_PHASES:
            drawing.frame(phase, send=False)  # kept there: only the result crosses
        result = drawing.judge(None, CHECK_PHASES, thresholds)
    except StudentShaderError as err:
        return StudentGrade(name, folder, "compile error", str(err), compiled=False, maps=label)
    except ShaderTimeLimitError as err:
        return StudentGrade(name, folder, "time limit", str(err), compiled=compiled, maps=label)
    except DrawingCrashError as err:
        return StudentGrade(name, folder, "crash", str(err), compiled=compiled, maps=label)
    except GLUnavailableError:
        raise  # the grader's machine, not the student's work
    except BumpkitError as err:
        return StudentGrade(name, folder, "bad input", " ".join(str(err).split()), compiled=compiled, maps=label)
    verdict = "pass" if result.passed else "too slow" if result.too_slow else "fail"
    return StudentGrade(name, folder, verdict, shown(result.hint.text(1)) if result.hint else "",
                        compiled=True, maps=label,
                        time_ratio=result.speed.ratio if result.speed is not None else None,
                        comparisons=result.comparisons, frames=result.frames, references=result.references)


def grade_all(drawing, folders: list[Path], *, size: tuple[int, int], nz: float = DEFAULT_NZ, normal_format: str = "rgba8",
              builtin_maps: bool = False, on_student: Callable[[str], None] | None = None) -> Iterator[StudentGrade]:
    """Grade each folder in turn (``on_student(name)`` before each); yields as it goes."""
    scenes = _Scenes(nz, normal_format)
    for folder in folders:
        if on_student is not None:
            on_student(folder.name)
        yield grade_student(drawing, folder, scenes, size=size, builtin_maps=builtin_maps)


def summary(grades: list[StudentGrade]) -> str:
    """``6 students: 1 pass, 1 fail, ...`` (results in :data:`RESULTS` order, zeros left out)."""
    counts = {result: sum(g.result == result for g in grades) for result in RESULTS}
    parts = tr(", ").join(tr("{count} {result}", count=n, result=tr(RESULT_LABELS[result])) for result, n in counts.items() if n)
    if len(grades) == 1:
        return tr("1 student: {results}", results=parts)
    return tr("{count} students: {results}", count=len(grades), results=parts)
