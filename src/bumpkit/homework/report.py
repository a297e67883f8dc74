"""The grading report: ``grades.csv``, ``grades.html`` and a picture pair per student.

For each student (:class:`~bumpkit.homework.grade.StudentGrade`) the CSV has a row:
``student`` (the name), ``id`` (the platform's), ``result, compiled, passed``, ``grade``
(the rubric's, :mod:`bumpkit.homework.rubric`), ``maps``, ``vertex`` (``own`` or
``shipped``: which ggsample09.vert was drawn), ``time_ratio`` (the student's frame time
over the answer's, :mod:`bumpkit.homework.speed`; empty when nothing was drawn), then
``psnr_t=T`` (dB, ``inf`` when equal) and ``max_error_t=T`` (in 1/255 steps) for each
phase T of the check, then ``hint`` (the level-1 hint, the first compile error, what
stopped the drawing, or what was found instead of one shader pair), ``notes`` (what was
decided about the hand-in: a resubmission left aside) and the two pictures' paths, relative to the report's folder: ``grades-images/NAME-frame.png`` (the
student's frame at t = 0, shrunk by box averaging to at most :data:`THUMBNAIL_WIDTH`
pixels wide) and ``grades-images/NAME-heat.png`` (the heat map of every phase side by
side, shrunk by taking the largest difference of each box, so a single wrong pixel
still shows). ``grades.html`` is the same table with the pictures shown, in the current
language; the CSV's keys and result values stay English (scripts read them), and
``labels=True`` adds a second header row naming the columns in the current language
(:func:`column_labels`). Every file is written atomically.
"""

from __future__ import annotations

import csv
import html
import io
import math
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from bumpkit.homework.check import CHECK_PHASES
from bumpkit.homework.compare import heat_ramp, max_channel_error
from bumpkit.homework.grade import RESULT_LABELS, StudentGrade, summary
from bumpkit.i18n import N_, Text, current, tr, translate

GRADES_CSV = "grades.csv"
GRADES_HTML = "grades.html"
IMAGES_FOLDER = "grades-images"
THUMBNAIL_WIDTH = 160
_HEAT_RAMP = heat_ramp()  # heat_map's colours


def phase_columns(phases: Sequence[float] = CHECK_PHASES) -> list[str]:
    return [f"{what}_t={phase:.4f}" for phase in phases for what in ("psnr", "max_error")]


CSV_COLUMNS = ["student", "id", "result", "compiled", "passed", "grade", "hint_seen", "maps", "vertex", "time_ratio", *phase_columns(),
               "hint", "notes", "thumbnail", "heat_map"]


_LABELS = {"student": N_("student"), "id": N_("id"), "result": N_("result"), "compiled": N_("compiled"),
           "passed": N_("passed"), "grade": N_("grade"), "hint_seen": N_("highest hint seen"), "maps": N_("maps"), "vertex": N_("vertex shader"),
           "time_ratio": N_("frame time (x answer)"), "hint": N_("hint"), "notes": N_("notes"),
           "thumbnail": N_("frame (t = 0)"), "heat_map": N_("heat map (every phase)")}


def column_labels(phases: Sequence[float] = CHECK_PHASES) -> dict[str, str]:
    """Each CSV column's name for a reader, in the current language."""
    labels = {key: tr(msgid) for key, msgid in _LABELS.items()}
    for phase in phases:
        labels[f"psnr_t={phase:.4f}"] = tr("PSNR at t = {phase} (dB)", phase=f"{phase:g}")
        labels[f"max_error_t={phase:.4f}"] = tr("max error at t = {phase} (/255)", phase=f"{phase:g}")
    return labels


def shrink(image: np.ndarray, factor: int, *, largest: bool = False) -> np.ndarray:
    """(H, W, C) uint8 shrunk by an integer ``factor``: the mean of each factor x factor
    box (rounded half to even), or its maximum with ``largest``; edge rows/columns that do
    not fill a box are dropped.

    Summed (or maxed) a column of the box at a time, then a row: whole-array operations
    on strided views, several times faster than one reduction over a 5-D reshape.
    """
    image = np.asarray(image)
    if factor <= 1:
        return image.copy()
    height, width = image.shape[0] // factor, image.shape[1] // factor
    image = image[: height * factor, : width * factor]
    if largest:
        columns = image[:, 0::factor].copy()
        for k in range(1, factor):
            np.maximum(columns, image[:, k::factor], out=columns)
        boxes = columns[0::factor].copy()
        for k in range(1, factor):
            np.maximum(boxes, columns[k::factor], out=boxes)
        return boxes
    columns = image[:, 0::factor].astype(np.uint32)
    for k in range(1, factor):
        columns += image[:, k::factor]
    sums = columns[0::factor].copy()
    for k in range(1, factor):
        sums += columns[k::factor]
    return np.round(sums / float(factor * factor)).astype(np.uint8)


def _factor(width: int) -> int:
    return max(1, math.ceil(width / THUMBNAIL_WIDTH))


def phase_thumbnails(grade: StudentGrade) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per phase of a student who has frames: their frame, the answer's and the heat map,
    each shrunk to at most :data:`THUMBNAIL_WIDTH` wide (the heat map by the largest
    difference of each box, so a single wrong pixel still shows); [] without frames.

    The heat map's colour of each box's largest difference is the box's largest heat
    colour, channel by channel (each channel of :func:`~bumpkit.homework.compare.heat_ramp`
    only rises with the difference), so the differences are shrunk and coloured after:
    one small lookup instead of a full-size one."""
    if not grade.frames:
        return []
    factor = _factor(grade.frames[0].shape[1])
    return [(shrink(f, factor), shrink(r, factor),
             _HEAT_RAMP[shrink(max_channel_error(np.asarray(f), np.asarray(r)), factor, largest=True)])
            for f, r in zip(grade.frames, grade.references)]


def student_pictures(grade: StudentGrade, thumbnails=None) -> tuple[np.ndarray, np.ndarray] | None:
    """The thumbnail and the heat-map strip of a student who has frames (else None);
    ``thumbnails``: their :func:`phase_thumbnails` when already made."""
    thumbnails = phase_thumbnails(grade) if thumbnails is None else thumbnails
    if not thumbnails:
        return None
    heats = [heat for _, _, heat in thumbnails]
    gap = np.full((heats[0].shape[0], 2, 4), 128, np.uint8)
    gap[..., 3] = 255
    strip = np.concatenate([part for h in heats for part in (h, gap)][:-1], axis=1)
    return thumbnails[0][0], strip


def _safe_name(name: str, taken: set[str]) -> str:
    """A file-name-safe stem for a student, unique among ``taken`` (which it joins)."""
    base = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "student"
    stem, n = base, 2
    while stem.lower() in taken:
        stem, n = f"{base}-{n}", n + 1
    taken.add(stem.lower())
    return stem


def _number(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.2f}"


def _yes_no(value: bool | None) -> str:
    return "" if value is None else ("yes" if value else "no")  # a CSV value: English, as the keys


def spreadsheet_safe(text: str) -> str:
    """``text`` with a leading ``'`` when a spreadsheet would read it as a formula (it
    starts with = + - @ or a tab/CR): a folder name comes from the student."""
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def csv_rows(grades: Sequence[StudentGrade], rubric=None) -> list[dict]:
    """The CSV's rows; ``grade`` is the :class:`~bumpkit.homework.rubric.Rubric`'s (the
    default's without one)."""
    from bumpkit.homework.rubric import Rubric, points

    rubric = rubric or Rubric()
    rows = []
    for grade in grades:
        paths = grade.pictures
        row = {"student": spreadsheet_safe(grade.name), "id": spreadsheet_safe(grade.student_id), "result": grade.result,
               "compiled": _yes_no(grade.compiled), "passed": "yes" if grade.passed else "no",
               "grade": points(rubric.grade(grade)), "hint_seen": str(grade.hint_seen), "maps": grade.maps, "vertex": grade.vertex,
               "time_ratio": "" if grade.time_ratio is None else f"{grade.time_ratio:.2f}",
               "hint": spreadsheet_safe(grade.message), "notes": spreadsheet_safe("; ".join(grade.notes)),
               "thumbnail": paths[0] if paths else "", "heat_map": paths[1] if paths else ""}
        for column in phase_columns():
            row[column] = ""
        for c in grade.comparisons:
            row[f"psnr_t={c.phase:.4f}"] = _number(c.psnr)
            row[f"max_error_t={c.phase:.4f}"] = str(c.max_error)
        rows.append(row)
    return rows


def _html(grades: Sequence[StudentGrade], rows: Sequence[dict]) -> str:
    e = html.escape
    yes_no = {"yes": tr("yes"), "no": tr("no"), "": ""}
    vertex = {"own": tr("own"), "shipped": tr("shipped"), "": ""}
    largest = tr("max")  # outside the f-string: gettext's extraction does not look inside one
    head = "".join(f"<th>t = {p:g}<br>PSNR / {e(largest)}</th>" for p in CHECK_PHASES)
    body = []
    for grade, row in zip(grades, rows):
        phases = "".join(
            f"<td>{e(row[f'psnr_t={p:.4f}'])} dB<br>{e(row[f'max_error_t={p:.4f}'])}/255</td>" if row[f"psnr_t={p:.4f}"] else "<td></td>"
            for p in CHECK_PHASES)
        pictures = "".join(f'<td><img src="{e(row[key])}" alt="{e(key)}"></td>' if row[key] else "<td></td>"
                           for key in ("thumbnail", "heat_map"))
        result = tr(RESULT_LABELS.get(grade.result, grade.result))
        notes = "".join(f"<br><i>{e(note)}</i>" for note in grade.notes)
        body.append(f'<tr class="{e(grade.result.replace(" ", "-"))}"><td>{e(grade.name)}</td><td>{e(grade.student_id)}</td><td>{e(result)}</td>'
                    f"<td>{e(yes_no[row['compiled']])}</td><td>{e(row['hint_seen'])}</td><td>{e(translate(grade.maps))}</td><td>{e(vertex[grade.vertex])}</td>"
                    f"<td>{e(row['time_ratio'])}</td>{phases}<td>{e(grade.message)}{notes}</td>{pictures}</tr>")
    title, label = e(tr("ggsample09 grades")), column_labels()
    columns = "".join(f"<th>{e(label[key])}</th>" for key in ("student", "id", "result", "compiled", "hint_seen", "maps",
                                                                 "vertex"))
    return f"""<!DOCTYPE html>
<html lang="{current()}"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 1em; }}
table {{ border-collapse: collapse; }}
td, th {{ border: 1px solid #bbb; padding: 4px 8px; vertical-align: top; }}
tr.pass td:nth-child(3) {{ background: #cfc; }}
tr.fail td:nth-child(3) {{ background: #fdc; }}
tr:not(.pass):not(.fail) td:nth-child(3) {{ background: #fbb; }}
td:nth-last-child(3) {{ max-width: 28em; }}
</style></head><body>
<h1>{title}</h1>
<p>{e(summary(list(grades)))}</p>
<table>
<tr>{columns}<th>{e(label["time_ratio"])}</th>{head}<th>{e(label["hint"])}</th><th>{e(label["thumbnail"])}</th><th>{e(label["heat_map"])}</th></tr>
{chr(10).join(body)}
</table></body></html>
"""


class ReportWriter:
    """Writes each student's pictures as soon as they are graded, then the two reports."""

    def __init__(self, folder: Path):
        from bumpkit.errors import OutputError

        self.folder = Path(folder)
        try:
            (self.folder / IMAGES_FOLDER).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(Text(N_("{folder}: cannot make the folder: {reason}"), folder=self.folder / IMAGES_FOLDER, reason=(exc.strerror or str(exc)).lower())) from exc
        self._taken: set[str] = set()

    def stems(self, names: Sequence[str]) -> list[str]:
        """The pictures' file stems for ``names`` in the class's order, fixed before any is
        graded (students graded in parallel finish in any order)."""
        return [_safe_name(name, self._taken) for name in names]

    def add(self, grade: StudentGrade, stem: str | None = None, thumbnails=None) -> StudentGrade:
        """Write the student's pictures (named ``stem``, from :meth:`stems`, else from the
        name; ``thumbnails`` their :func:`phase_thumbnails` when made); the grade without
        its frames, naming them."""
        from dataclasses import replace

        from bumpkit.io import write_picture

        stem = stem if stem is not None else _safe_name(grade.name, self._taken)
        made = student_pictures(grade, thumbnails)
        if made is None:
            return grade
        names = (f"{IMAGES_FOLDER}/{stem}-frame.png", f"{IMAGES_FOLDER}/{stem}-heat.png")
        for name, image in zip(names, made):
            write_picture(self.folder / name, image)
        return replace(grade, frames=(), references=(), pictures=names)

    def finish(self, grades: Sequence[StudentGrade], *, labels: bool = False, rubric=None,
               more: dict[str, str | bytes] | None = None) -> list[Path]:
        """Write ``grades.csv`` (with ``labels``, a second header row of
        :func:`column_labels`), ``grades.html`` and the files in ``more`` (name: text or
        bytes); returns their paths."""
        from bumpkit.io import atomic_output

        rows = csv_rows(grades, rubric)
        text = io.StringIO()
        writer = csv.DictWriter(text, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        if labels:
            writer.writerow(column_labels())
        writer.writerows(rows)
        written = []
        for name, content in ((GRADES_CSV, text.getvalue()), (GRADES_HTML, _html(grades, rows)), *(more or {}).items()):
            with atomic_output(self.folder / name) as temp:
                if isinstance(content, bytes):
                    Path(temp).write_bytes(content)
                else:
                    Path(temp).write_text(content, encoding="utf-8", newline="")
            written.append(self.folder / name)
        return written
