"""One pixel explained: the data (``explain.json``) and the figures, from the GPU.

:func:`explain` draws the technique's picture (as ``bumpkit render`` does), then its
``output=explain`` program (:class:`~bumpkit.explain.probe.Probe`) for the shading, the
march and the per-frame maps; :func:`write_report` writes the folder.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError
from bumpkit.explain.frame_maps import FrameMaps, frame_maps
from bumpkit.explain.march import HeightModel, height_level, height_model, read_march
from bumpkit.explain.probe import Probe
from bumpkit.explain.shading import read_shading
from bumpkit.i18n import N_, Text

SCHEMA = "bumpkit-explain/1"
JSON_FILE = "explain.json"
FRAME_FILE = "frame.png"
SHADING_FILE = "shading.png"
MARCH_FILE = "march.png"


@dataclass
class Report:
    data: dict                         # explain.json
    picture: np.ndarray                # (H, W, 4) uint8, the frame as bumpkit render draws it
    projection: np.ndarray             # the camera's projection matrix (eye -> clip)
    model: HeightModel | None = None   # the height model of a marching technique
    levels: dict[int, np.ndarray] = field(default_factory=dict)  # height texels by mip level
    maps: FrameMaps | None = None

    def file_names(self) -> list[str]:
        from bumpkit.explain.heat_figure import FILES

        names = [JSON_FILE, FRAME_FILE, SHADING_FILE]
        if self.data.get("march"):
            names.append(MARCH_FILE)
        if self.maps is not None:
            names += [FILES[name] for name in self.maps.maps]
        return names


def check_pixel(pixel: tuple[int, int], size: tuple[int, int]) -> None:
    x, row = pixel
    if not (0 <= x < size[0] and 0 <= row < size[1]):
        raise InputError(Text(N_("pixel {x},{row} is outside the {size}x{size2} frame (x 0..{value} from the "
                                   "left, y 0..{value2} from the top)"), x=x, row=row, size=size[0], size2=size[1], value=size[0] - 1, value2=size[1] - 1))


def _where_drawn(probe) -> str:
    drawn = probe.frame("position_eye")[..., 3] > 0.5
    if not drawn.any():
        return "the technique draws nothing in this frame"
    rows, cols = np.nonzero(drawn)
    middle = np.argmin(np.hypot(rows - rows.mean(), cols - cols.mean()))
    return (f"it draws within x {cols.min()}..{cols.max()}, y {rows.min()}..{rows.max()}, "
            f"e.g. --pixel {cols[middle]},{rows[middle]}")


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def explain_pixel(probe, pixel) -> dict:
    """What the probe's program computed at ``pixel = (x, row)``: explain.json's technique,
    shading and march (no picture, no heat maps: what the viewer recomputes live)."""
    tech = probe.technique
    pixel = (int(pixel[0]), int(pixel[1]))
    check_pixel(pixel, probe.renderer.size)
    try:
        shading = read_shading(probe, pixel)
    except InputError as err:
        raise InputError(Text(N_("{err}; {where_drawn}"), err=err, where_drawn=_where_drawn(probe))) from None
    return {
        "schema": SCHEMA, "technique": tech.name, "title": tech.title, "section": tech.section, "family": tech.family,
        "params": {k: _plain(tech.parameter(k).check(v)) for k, v in probe.params.items()},
        "phase": probe.phase, "size": list(probe.renderer.size), "pixel": list(pixel),
        "shading": shading, "march": read_march(probe, pixel, shading["uv"]["polygon"]), "notes": [],
    }


def explain(renderer, scene, technique, params: dict | None = None, phase: float = 0.0, pixel=(0, 0), *,
            heat_maps: bool = True) -> Report:
    """Explain ``pixel = (x, row)`` (row 0 = top) of ``technique`` drawn on ``scene``."""
    from bumpkit.techniques import get_technique

    tech = get_technique(technique) if isinstance(technique, str) else technique
    params = {k: v for k, v in dict(params or {}).items() if k != "output"}
    pixel = (int(pixel[0]), int(pixel[1]))
    check_pixel(pixel, renderer.size)
    probe = Probe(renderer, scene, tech, params, phase)
    data = explain_pixel(probe, pixel)
    picture = renderer.render(scene, tech, phase, params)
    rgba8 = [int(c) for c in picture[pixel[1], pixel[0]]]
    terms = data["shading"]["lighting"]["terms"]
    total = np.clip(np.sum([terms[name] for name in terms], axis=0), 0.0, 1.0)
    notes = data["notes"]
    over = False
    if scene.extras:
        alone = renderer.render(replace(scene, extras=()), tech, phase, params)
        over = bool(np.any(alone[pixel[1], pixel[0]] != picture[pixel[1], pixel[0]]))
        if over:
            notes.append(Text(N_("another object of the scene is drawn over this pixel: the picture is not "
                                   "this surface's alone")))
    data["picture"] = {"rgba8": rgba8, "terms_sum_rgb8": [int(v) for v in np.round(total * 255.0)],
                       "terms_sum_difference_levels": int(np.max(np.abs(np.round(total * 255.0) - rgba8[:3]))),
                       "other_objects_over_pixel": over}
    report = Report(data=data, picture=picture, projection=scene.camera.projection(renderer.aspect),
                    model=height_model(probe))
    if report.model is not None:
        report.levels[0] = height_level(probe, 0)
        lod = int(data["march"]["lod"])
        if lod > 0:
            report.levels[lod] = height_level(probe, lod)
        if data["march"]["truth"] is None and data["march"]["samples"]:
            notes.append(Text(N_("no true intersection: the ray tracer needs numba (pip install "
                                   "'bumpkit[atlas]')")))
    if heat_maps:
        report.maps = frame_maps(probe)
        data["frame_maps"] = report.maps.summary()
        notes.extend(report.maps.notes)
    data["files"] = report.file_names()
    return report


def figures(report: Report) -> dict[str, np.ndarray]:
    """File name -> picture, for every figure of the report."""
    from bumpkit.explain.heat_figure import FILES, heat_figure
    from bumpkit.explain.march_figure import march_figure
    from bumpkit.explain.shading_figure import shading_figure

    pixel = tuple(report.data["pixel"])
    out = {FRAME_FILE: marked_frame(report.picture, pixel), SHADING_FILE: shading_figure(report.data, report.picture,
                                                                                         report.projection)}
    if report.data.get("march"):
        out[MARCH_FILE] = march_figure(report.data, report.levels)
    if report.maps is not None:
        for name, values in report.maps.maps.items():
            out[FILES[name]] = heat_figure(name, values, report.maps.drawn, pixel)
    return out


def marked_frame(picture: np.ndarray, pixel: tuple[int, int]) -> np.ndarray:
    """The frame (RGBA, as rendered) with a ring around the explained pixel."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(np.ascontiguousarray(picture), "RGBA")
    draw = ImageDraw.Draw(image)
    x, y = pixel[0] + 0.5, pixel[1] + 0.5
    for radius, colour in ((8, (0, 0, 0, 255)), (7, (255, 0, 200, 255))):
        draw.ellipse((x - radius, y - radius, x + radius, y + radius), outline=colour, width=2)
    return np.asarray(image).copy()


def write_report(report: Report, folder: Path, *, protect=()) -> list[Path]:
    """Write ``explain.json`` and the figures into ``folder`` (made if missing); each file
    atomically. Returns the paths written."""
    import json

    from bumpkit.io import atomic_output, write_picture

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, image in figures(report).items():
        written.append(write_picture(folder / name, image, protect=protect))
    path = folder / JSON_FILE
    with atomic_output(path, protect=protect) as tmp:
        tmp.write_text(json.dumps(report.data, indent=2) + "\n", encoding="utf-8")
    return [path, *written]
