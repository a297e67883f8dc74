"""Measured cost and accuracy for the technique pages, from the JSON that ``bumpkit bench``
and ``bumpkit atlas`` write.

The pages quote two files kept in ``docs/data/`` (both written by
``python -m bumpkit.docs_build --measure``):

* ``bench.json`` (``bumpkit bench --only render --json``): per technique and frame size,
  the median ms per frame on the run's trusted clock, the ratio to plain Phong measured
  in the same run, and the texture fetches per pixel;
* ``atlas.json`` (``bumpkit atlas``): per atlas row, PSNR, SSIM and RMSE against the truly
  displaced surface at six views, its ms per frame and its fetches, and for the
  techniques left out of the atlas the reason.

A file that is missing leaves its part of the pages out (the pages say so); the numbers
are the run's, with the machine they were measured on.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

DATA_FOLDER = "data"
BENCH_FILE = "bench.json"
ATLAS_FILE = "atlas.json"


def _load(path: Path) -> dict | None:
    if not path.is_file():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


@dataclass(frozen=True)
class Figures:
    """The two reports (either may be None)."""

    bench: dict | None = None
    atlas: dict | None = None
    bench_path: str = f"{DATA_FOLDER}/{BENCH_FILE}"
    atlas_path: str = f"{DATA_FOLDER}/{ATLAS_FILE}"

    @classmethod
    def load(cls, docs: Path) -> "Figures":
        folder = docs / DATA_FOLDER
        return cls(bench=_load(folder / BENCH_FILE), atlas=_load(folder / ATLAS_FILE))

    # --- bench ---------------------------------------------------------------------------

    def render_report(self) -> dict | None:
        if self.bench is None:
            return None
        return self.bench.get("render")

    def bench_rows(self, technique: str) -> list[dict]:
        report = self.render_report()
        if report is None:
            return []
        return [row for row in report["rows"] if row["technique"] == technique]

    def bench_source(self) -> str:
        """Where the bench's numbers come from, one sentence."""
        report = self.render_report()
        gl, machine = self.bench.get("gl", {}), self.bench.get("machine", {})
        return (f"`bumpkit bench --only render`, {report['baseline']} measured in the same run as the baseline, "
                f"median ms per frame on the {report['trusted_clock']} clock; {gl.get('renderer', '?')} "
                f"({gl.get('version', '?')}), {machine.get('cpu', '?')}, {machine.get('cores', '?')} cores")

    def baseline(self) -> str:
        return self.render_report()["baseline"]

    def baseline_row(self, size: str) -> dict:
        return next(r for r in self.bench_rows(self.baseline()) if r["size"] == size)

    @staticmethod
    def cpu_ms(row: dict) -> float:
        """The median process CPU time of a row's frames (every thread of the rasteriser)."""
        return row["clocks"]["cpu"]["median_ms"]

    # --- atlas ---------------------------------------------------------------------------

    def atlas_entries(self, technique: str) -> list[dict]:
        if self.atlas is None:
            return []
        return [entry for entry in self.atlas["entries"] if entry["technique"] == technique]

    def atlas_skipped(self, technique: str) -> str | None:
        if self.atlas is None:
            return None
        return next((s["reason"] for s in self.atlas["skipped"] if s["technique"] == technique), None)

    def atlas_views(self) -> list[dict]:
        return list(self.atlas["views"]) if self.atlas is not None else []

    def atlas_source(self) -> str:
        s, gl, machine = self.atlas["settings"], self.atlas["gl"], self.atlas["machine"]
        return (f"`bumpkit atlas`, {s['material']} height field of {s['texels']} texels, height scale "
                f"{s['height_scale']:g} texture units, views of {s['size']} pixels, cost at {s['cost_size']} on the "
                f"{s['clock']} clock; {gl['renderer']} ({gl['version']}), {machine['cpu']}, {machine['cores']} cores")


def view_label(view: dict) -> str:
    """``plane 45°`` for an atlas view."""
    return f"{view['mesh']} {view['degrees']:g}°"


def db(value) -> str:
    """A PSNR in dB; the atlas writes null for identical pictures (infinite PSNR)."""
    return "∞" if value is None else f"{value:.1f}"


__all__ = ["ATLAS_FILE", "BENCH_FILE", "DATA_FOLDER", "Figures", "db", "view_label"]
