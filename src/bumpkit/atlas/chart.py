"""Quality against cost, one panel per mesh (plane, sphere) side by side: each row's RMSE
against the ground truth (8-bit levels, lower is better; on the sphere the interior's,
without the silhouette term, see :mod:`bumpkit.atlas.build`) over its mean ms per frame
(log scale), that mesh's Pareto front drawn as a staircase through the rows no other row
beats on both, the ground truth's own cost marked at error 0.

Drawn with matplotlib when it is installed (``pip install 'bumpkit[atlas]'``), otherwise
with Pillow, so the atlas always has its chart; both draw the same points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from bumpkit.text_drawing import font as _font

SIZE = (1000, 640)
FRONT = (200, 40, 40)
OTHER = (120, 120, 140)
TRUTH = (30, 110, 60)
INK = (20, 20, 20)


@dataclass(frozen=True)
class Point:
    label: str
    ms: float
    error: float
    pareto: bool


def meshes_of(report: dict) -> list[str]:
    """The meshes the report's views use, in order (one chart panel each)."""
    return list(dict.fromkeys(v["mesh"] for v in report["views"]))


def points_of(report: dict, mesh: str) -> tuple[list[Point], Point]:
    """The rows' points on ``mesh`` and the ground truth's, from an atlas report."""
    rows = [Point(r["label"], r["by_mesh"][mesh]["ms"], r["by_mesh"][mesh]["rmse"], r["by_mesh"][mesh]["pareto"])
            for r in report["entries"]]
    keys = [v["key"] for v in report["views"] if v["mesh"] == mesh]
    truth_ms = float(np.mean([report["truth"]["view_ms"][k] for k in keys]))
    return rows, Point("ground truth (displaced mesh)", truth_ms, 0.0, False)


def _axis_titles(report: dict, mesh: str) -> tuple[str, str, str]:
    s = report["settings"]
    views = sum(1 for v in report["views"] if v["mesh"] == mesh)
    what = "interior (both cover), silhouette apart" if mesh == "sphere" else "pixels both cover"
    return (f"{mesh}: {s['material']}, height scale {s['height_scale']:g}",
            f"ms per frame at {s['cost_size']} ({s['clock']} clock, {report['gl']['renderer']}), log scale",
            f"RMSE against the ground truth, 8-bit levels, {views} views, {what}")


def _ms_ticks(lo: float, hi: float) -> list[float]:
    ticks = []
    for exponent in range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1):
        for mantissa in (1, 2, 5):
            value = mantissa * 10.0 ** exponent
            if lo <= value <= hi:
                ticks.append(value)
    return ticks


def _error_ticks(hi: float) -> list[float]:
    raw = hi / 5
    magnitude = 10 ** math.floor(math.log10(raw)) if raw > 0 else 1
    step = next(m * magnitude for m in (1, 2, 5, 10) if m * magnitude >= raw)
    return [k * step for k in range(int(hi // step) + 1)]


def spread_labels(anchors: list[tuple[float, float]], widths: list[float], height: float,
                  obstacles: list[tuple[float, float, float, float]] = ()) -> list[float]:
    """Vertical offsets (pixels, y down) for labels written right of each anchor so that
    no two label boxes overlap, nor a label an obstacle box (the markers): each label,
    from the top down, takes the smallest shift (0, +h, -h, +2h, ...) that clears the
    boxes already placed."""
    placed: list[tuple[float, float, float, float]] = list(obstacles)
    offsets = [0.0] * len(anchors)
    for i in sorted(range(len(anchors)), key=lambda k: anchors[k][1]):
        x, y = anchors[i]
        for step in range(0, 4 * len(anchors) + 1):
            shift = (step + 1) // 2 * height * (1 if step % 2 else -1) if step else 0.0
            box = (x, y + shift - height / 2, x + widths[i], y + shift + height / 2)
            if not any(box[0] < b[2] and b[0] < box[2] and box[1] < b[3] and b[1] < box[3] for b in placed):
                break
        placed.append(box)
        offsets[i] = shift
    return offsets


def _front_staircase(points: list[Point]) -> list[tuple[float, float]]:
    front = sorted((p for p in points if p.pareto), key=lambda p: p.ms)
    steps = []
    for a, b in zip(front, front[1:]):
        steps += [(a.ms, a.error), (b.ms, a.error)]
    if front:
        steps.append((front[-1].ms, front[-1].error))
    return steps


def draw_pillow(report: dict) -> np.ndarray:
    """The chart as (H, W, 3) uint8, drawn with Pillow: the meshes' panels side by side."""
    return np.concatenate([_pillow_panel(report, mesh) for mesh in meshes_of(report)], axis=1)


def _pillow_panel(report: dict, mesh: str) -> np.ndarray:
    rows, truth = points_of(report, mesh)
    title, xlabel, ylabel = _axis_titles(report, mesh)
    width, height = SIZE
    left, right, top, bottom = 90, 250, 50, 70
    image = Image.new("RGB", SIZE, (255, 255, 255))
    draw = ImageDraw.Draw(image)
    font, small = _font(16), _font(13)
    all_ms = [p.ms for p in rows] + [truth.ms]
    lo, hi = min(all_ms) / 1.25, max(all_ms) * 1.25
    e_hi = max(p.error for p in rows) * 1.1 or 1.0

    def x_of(ms: float) -> float:
        return left + (math.log10(ms) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)) * (width - left - right)

    def y_of(error: float) -> float:
        return height - bottom - error / e_hi * (height - top - bottom)

    draw.rectangle((left, top, width - right, height - bottom), outline=INK)
    for ms in _ms_ticks(lo, hi):
        x = x_of(ms)
        draw.line((x, height - bottom, x, height - bottom + 5), fill=INK)
        draw.line((x, top, x, height - bottom), fill=(235, 235, 235))
        draw.text((x, height - bottom + 8), f"{ms:g}", fill=INK, font=small, anchor="mt")
    for error in _error_ticks(e_hi):
        y = y_of(error)
        draw.line((left - 5, y, left, y), fill=INK)
        draw.text((left - 8, y), f"{error:g}", fill=INK, font=small, anchor="rm")
    draw.text((width / 2, 12), title, fill=INK, font=font, anchor="mt")
    draw.text(((left + width - right) / 2, height - 28), xlabel, fill=INK, font=small, anchor="mt")
    draw.text((10, top - 30), ylabel, fill=INK, font=small)
    stairs = [(x_of(ms), y_of(e)) for ms, e in _front_staircase(rows)]
    if len(stairs) > 1:
        draw.line(stairs, fill=FRONT, width=2)
    anchors = [(x_of(p.ms) + 8, y_of(p.error)) for p in rows]
    markers = [(x_of(p.ms) - 6, y_of(p.error) - 6, x_of(p.ms) + 6, y_of(p.error) + 6) for p in rows]
    offsets = spread_labels(anchors, [draw.textlength(p.label, font=small) for p in rows], 15, markers)
    for p, (ax, ay), dy in zip(rows, anchors, offsets):
        colour = FRONT if p.pareto else OTHER
        if dy:
            draw.line((ax - 3, ay, ax, ay + dy), fill=colour)
        draw.text((ax + 1, ay + dy), p.label, fill=colour, font=small, anchor="lm")
    for p in sorted(rows, key=lambda p: p.pareto):
        x, y = x_of(p.ms), y_of(p.error)
        colour = FRONT if p.pareto else OTHER
        draw.ellipse((x - 5, y - 5, x + 5, y + 5), fill=colour if p.pareto else (255, 255, 255), outline=colour, width=2)
    x, y = x_of(truth.ms), y_of(0.0)
    draw.polygon([(x, y - 7), (x + 7, y), (x, y + 7), (x - 7, y)], fill=TRUTH)
    draw.text((x + 9, y - 10), truth.label, fill=TRUTH, font=small, anchor="lm")
    kx, ky = width - right + 15, top + 10
    draw.ellipse((kx, ky, kx + 10, ky + 10), fill=FRONT)
    draw.text((kx + 16, ky + 5), "Pareto front", fill=INK, font=small, anchor="lm")
    draw.ellipse((kx, ky + 22, kx + 10, ky + 32), outline=OTHER, width=2)
    draw.text((kx + 16, ky + 27), "beaten on both", fill=INK, font=small, anchor="lm")
    return np.asarray(image)


def draw_matplotlib(report: dict, path: Path) -> None:
    """The chart written to ``path`` (PNG) with matplotlib's Agg backend."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    meshes = meshes_of(report)
    figure = Figure(figsize=(len(meshes) * SIZE[0] / 100, SIZE[1] / 100), dpi=100)
    for index, mesh in enumerate(meshes):
        _matplotlib_panel(figure.add_subplot(1, len(meshes), index + 1), report, mesh)
    figure.tight_layout()
    figure.savefig(path, format="png")


def _matplotlib_panel(ax, report: dict, mesh: str) -> None:
    from matplotlib.ticker import FuncFormatter

    rows, truth = points_of(report, mesh)
    title, xlabel, ylabel = _axis_titles(report, mesh)
    ax.set_xscale("log")
    stairs = np.array(_front_staircase(rows))
    if len(stairs) > 1:
        ax.plot(stairs[:, 0], stairs[:, 1], color=np.array(FRONT) / 255, linewidth=1.5, label="Pareto front")
    for p in rows:
        colour = np.array(FRONT if p.pareto else OTHER) / 255
        ax.scatter([p.ms], [p.error], s=36, color=colour if p.pareto else "white", edgecolors=[colour], zorder=3)
    ax.set_ylim(bottom=-0.03 * max(p.error for p in rows), top=max(p.error for p in rows) * 1.1)
    ax.set_xlim(min(p.ms for p in rows + [truth]) / 1.25, max(p.ms for p in rows + [truth]) * 1.25)
    # place the labels in display pixels (y up there), 8-point text about 11 pixels high at 100 dpi
    pixels = ax.transData.transform([(p.ms, p.error) for p in rows])
    markers = [(x - 5, -y - 5, x + 5, -y + 5) for x, y in pixels]
    offsets = spread_labels([(x + 6, -y) for x, y in pixels], [5.2 * len(p.label) for p in rows], 12, markers)
    for p, dy in zip(rows, offsets):
        colour = np.array(FRONT if p.pareto else OTHER) / 255
        ax.annotate(p.label, (p.ms, p.error), xytext=(6, -dy * 72 / 100), textcoords="offset points", va="center",
                    fontsize=8, color=colour, arrowprops={"arrowstyle": "-", "color": colour, "lw": 0.5} if dy else None)
    ax.scatter([truth.ms], [0.0], marker="D", color=np.array(TRUTH) / 255, zorder=3)
    ax.annotate(truth.label, (truth.ms, 0.0), xytext=(6, 6), textcoords="offset points", fontsize=8,
                color=np.array(TRUTH) / 255)
    ax.set_xlabel(xlabel, fontsize=9)
    ax.set_ylabel(ylabel, fontsize=9)
    ax.set_title(title, fontsize=11)
    ax.xaxis.set_major_formatter(FuncFormatter(lambda value, _pos: f"{value:g}"))
    ax.grid(True, which="both", alpha=0.2)
    ax.legend(loc="upper right", fontsize=8)


def matplotlib_available() -> bool:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def write_chart(report: dict, path: Path, backend: str = "auto") -> str:
    """Write the chart PNG to ``path``; returns the backend used (matplotlib | pillow)."""
    from bumpkit.io import atomic_output, write_png

    if backend not in ("auto", "matplotlib", "pillow"):
        raise ValueError(f"chart backend must be auto, matplotlib or pillow, got {backend!r}")
    if backend == "matplotlib" or (backend == "auto" and matplotlib_available()):
        with atomic_output(path) as tmp:
            draw_matplotlib(report, tmp)
        return "matplotlib"
    write_png(path, draw_pillow(report))
    return "pillow"


__all__ = ["Point", "draw_matplotlib", "draw_pillow", "matplotlib_available", "meshes_of", "points_of", "spread_labels", "write_chart"]
