"""Write an atlas to a folder: contact sheet, chart, JSON with its schema, HTML page.

Every file is written atomically (a reader never sees half of one); the page and the
JSON come last, so once they are there the images they name are too. The report is
checked against the schema before it is written: a report that breaks its own schema is
a bug, not an output.
"""

from __future__ import annotations

import json
from pathlib import Path

from bumpkit.io.folders import prepare_output_folder

FILES = {"contact_sheet": "atlas.png", "chart": "quality-vs-cost.png", "html": "index.html", "json": "atlas.json",
         "schema": "atlas.schema.json"}


def prepare_folder(folder: Path) -> Path:
    """Make ``folder`` (and its parents) unless it is there; refuse a file of that name."""
    return prepare_output_folder(folder, "the atlas")


def write_atlas(atlas, folder: Path, *, chart_backend: str = "auto", protect=()) -> dict[str, Path]:
    """Write the atlas's files into ``folder``; returns their paths by :data:`FILES` key.
    Sets ``atlas.report["files"]``. No file replaces one of ``protect`` (the inputs)."""
    from bumpkit.atlas.chart import write_chart
    from bumpkit.atlas.page import atlas_html
    from bumpkit.atlas.schema import schema_text, validate
    from bumpkit.atlas.sheet import contact_sheet
    from bumpkit.io import atomic_output, write_png

    from bumpkit.io.atomic import check_not_protected

    folder = prepare_folder(folder)
    paths = {key: folder / name for key, name in FILES.items()}
    for path in paths.values():
        check_not_protected(path, protect)
    write_png(paths["contact_sheet"], contact_sheet(atlas))
    backend = write_chart(atlas.report, paths["chart"], chart_backend)
    atlas.report["files"] = {**FILES, "chart_backend": backend}
    problems = validate(atlas.report)
    if problems:
        raise RuntimeError("the atlas report breaks its schema: " + "; ".join(problems[:5]))
    for key, text in (("schema", schema_text()), ("json", json.dumps(atlas.report, indent=2, allow_nan=False)),
                      ("html", atlas_html(atlas.report))):
        with atomic_output(paths[key]) as tmp:
            tmp.write_text(text, encoding="utf-8")
    return paths


__all__ = ["FILES", "prepare_folder", "write_atlas"]
