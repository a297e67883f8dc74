"""The contact sheet: rows are the ground truth and the techniques, columns the views
(plane and sphere, each head-on, 45 degrees and grazing).

Each cell is the picture with, beside it, the error heat map against the ground truth at
half size (:mod:`bumpkit.atlas.heatmap`) over that view's PSNR and SSIM. The truth row
carries, for the plane, its own agreement with the numpy ray tracer. The left column
names the row with its pooled RMSE and its cost; a bar under the title shows the heat
map's scale.
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from bumpkit.atlas.heatmap import FULL_SCALE, heat_map, legend, shrink
from bumpkit.atlas.metrics import error_levels
from bumpkit.text_drawing import font as _font, wrap as _wrap

BACKGROUND = (255, 255, 255)
INK = (20, 20, 20)
MUTED = (110, 110, 110)


def _rgb(image: np.ndarray) -> Image.Image:
    """An (H, W, 4) picture over the sheet's white, as the pictures' clear colour is white."""
    rgb = image[..., :3].astype(np.float32)
    if image.shape[2] == 4:
        a = image[..., 3:4].astype(np.float32) / 255.0
        rgb = rgb * a + np.float32(BACKGROUND) * (1.0 - a)
    return Image.fromarray(np.round(rgb).astype(np.uint8))


def _db(value) -> str:
    return "inf dB" if value is None else f"{value:.1f} dB"


def angle_caption(view) -> str:
    """``head-on, 0 deg``; just ``45 deg`` where the name is the number."""
    degrees = f"{view.degrees:g} deg"
    return degrees if view.angle_name.startswith(f"{view.degrees:g}") else f"{view.angle_name}, {degrees}"


def contact_sheet(atlas) -> np.ndarray:
    """The sheet of an :class:`~bumpkit.atlas.build.Atlas` as (H, W, 3) uint8."""
    report = atlas.report
    w, h = (int(v) for v in report["settings"]["size"].split("x"))
    font_size = max(10, min(18, h // 11))
    font, small = _font(font_size), _font(max(9, font_size - 2))
    line = font_size + 4
    gap = max(4, w // 40)
    label_width = max(150, 9 * font_size)
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    notes_width = max(w // 2, int(probe.textlength("PSNR 88.8 dB", font=small)) + 6)
    cell = w + notes_width + gap
    top = 3 * line + 2 * gap
    header = 2 * line
    rows = [("ground truth: the displaced mesh", None)] + [(row["label"], row) for row in report["entries"]]
    width = label_width + len(atlas.views) * cell + gap
    height = top + header + len(rows) * (h + gap) + gap
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)

    s, truth = report["settings"], report["truth"]
    title = (f"bumpkit atlas: {s['material']} {s['texels']} texels, height scale {s['height_scale']:g}, "
             f"{s['size']} views, ms per frame at {s['cost_size']} ({s['clock']} clock) on {report['gl']['renderer']}")
    draw.text((gap, gap), title, fill=INK, font=font)
    draw.text((gap, gap + line), f"ground truth: {TRUTH_WORDS}, {truth['vertices_per_texel']} vertices per texel",
              fill=MUTED, font=small)
    bar_y = gap + 2 * line
    bar_w = min(240, width // 4)
    draw.text((gap, bar_y), "error (largest channel difference):  0", fill=MUTED, font=small)
    x0 = gap + int(draw.textlength("error (largest channel difference):  0 ", font=small)) + 4
    sheet.paste(Image.fromarray(legend(bar_w, font_size)), (x0, bar_y))
    draw.text((x0 + bar_w + 6, bar_y), f"{FULL_SCALE}+ levels; grey: not compared", fill=MUTED, font=small)

    for i, view in enumerate(atlas.views):
        x = label_width + i * cell
        draw.text((x, top), f"{view.mesh}", fill=INK, font=font)
        draw.text((x, top + line), angle_caption(view), fill=MUTED, font=small)

    tracer = {c["view"]: c for c in truth["tracer_check"]}
    for r, (label, row) in enumerate(rows):
        y = top + header + r * (h + gap)
        name_lines = _wrap(draw, label, font, label_width - 2 * gap)
        if row is None:
            facts = [f"{truth['ms']:.1f} ms"]
        else:
            summary = row["summary"]
            facts = [f"RMSE {summary['rmse']:.1f}", f"SSIM {summary['ssim']:.3f}", f"{summary['ms']:.1f} ms"]
            if summary["pareto"]:
                facts.append("Pareto front")
        lines = [(t, INK, font) for t in name_lines] + [(t, MUTED, small) for t in facts]
        for k, (text, colour, face) in enumerate(lines[: max(1, h // line)]):
            draw.text((gap, y + k * line), text, fill=colour, font=face)
        for i, view in enumerate(atlas.views):
            x = label_width + i * cell
            truth_picture = atlas.truth[view.key]
            picture = truth_picture if row is None else atlas.pictures[row["label"]][view.key]
            sheet.paste(_rgb(picture), (x, y))
            note_y = y + h // 2 + 2
            if row is None:
                check = tracer.get(view.key)
                notes = ["vs ray tracer", _db(check["psnr_db"])] if check else ["(no tracer", "for a sphere)"]
            else:
                figures = next(f for f in row["views"] if f["view"] == view.key)
                mask = atlas.masks[row["label"]][view.key]
                heat = heat_map(*shrink(error_levels(picture, truth_picture), mask))
                sheet.paste(Image.fromarray(heat), (x + w, y))
                notes = [f"PSNR {_db(figures['psnr_db'])}", f"SSIM {figures['ssim']:.3f}"]
            for k, text in enumerate(notes):
                draw.text((x + w + 3, note_y + k * line), text, fill=INK, font=small)
    return np.asarray(sheet)


TRUTH_WORDS = "the height field as a finely tessellated mesh, displaced in the vertex stage, same lighting"

__all__ = ["contact_sheet"]
