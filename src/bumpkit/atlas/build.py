"""Draw the atlas: every row at every view next to the ground truth, measured.

Ground truth. The surface truly displaced: the view's mesh subdivided into
``TRUTH_VERTICES_PER_TEXEL`` vertices per texel each way and drawn with the catalogue's
``displacement-vertex`` technique, so each vertex moves along its normal by the height
map, and the picture is lit by the same lighting code, light and normal map as every
row. It is rasterised by the same Renderer, so plane and sphere get one ground truth of
one kind; on the plane it is checked against the numpy ray tracer of
:mod:`bumpkit.analysis` (the exact bilinear height field, no mesh), and that agreement
goes into the report (``truth.tracer_check``) as the ground truth's own error bar. The
tracer cannot be the truth for the sphere: it traces a flat polygon's height field.

Per row and view: PSNR, SSIM and RMSE against the truth over
:func:`~bumpkit.atlas.metrics.comparison_mask`; texture fetches per pixel
(:mod:`bumpkit.bench.fetches`); the frame time at ``cost_size`` (round-robin with the
other rows and the truth, :func:`bumpkit.bench.frame_timing.time_jobs`, on the trusted
clock). A row's summary pools its squared errors over the six views (RMSE, PSNR),
averages SSIM, ms and fetches, and says whether it is on the Pareto front of error
against ms (no row is both cheaper and closer).

Pooled, the sphere's silhouette swamps what the atlas is for: there every technique
without displacement keeps a round outline, so its error is mostly outline. Each row
therefore also has ``by_mesh``: the same figures per mesh, with its own Pareto front, and
on the sphere the error of the interior (pixels both pictures cover, less a pixel at the
edge) apart from the silhouette term (the share of covered pixels only one picture
covers, and the RMSE over all of them as before). The chart draws plane and sphere side
by side from these.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from bumpkit.atlas.entries import ENTRIES, Entry, skipped
from bumpkit.atlas.metrics import compare, comparison_mask, covered, erode, psnr_from_mse
from bumpkit.atlas.scenes import ANGLES, TRUTH_VERTICES_PER_TEXEL, SceneSet, Surface, View, views
from bumpkit.bench.frame_timing import FrameJob, FramePlan, time_jobs, trusted_clock

TRUTH_TECHNIQUE = "displacement-vertex"
SCHEMA_ID = "bumpkit-atlas/2"


@dataclass(frozen=True)
class AtlasOptions:
    size: tuple[int, int] = (240, 180)
    cost_size: tuple[int, int] = (640, 480)
    cost: FramePlan = field(default_factory=lambda: FramePlan(frames=20, warmup=2, min_frames=5, budget_s=0.5,
                                                               readback=False))
    angles: tuple = ANGLES
    entries: tuple[Entry, ...] = ENTRIES
    truth_vertices_per_texel: int = TRUTH_VERTICES_PER_TEXEL
    tracer_check: bool = True

    def steps(self) -> int:
        """Progress steps of :func:`build_atlas`."""
        n = len(views(self.angles))
        plane_views = sum(1 for v in views(self.angles) if v.mesh == "plane")
        return n * (1 + len(self.entries) + self.cost.steps) + (plane_views if self.tracer_check else 0)


@dataclass
class Atlas:
    """The report (JSON-ready) and the pictures behind it, keyed by view key."""

    report: dict
    views: list[View]
    truth: dict[str, np.ndarray]
    pictures: dict[str, dict[str, np.ndarray]]  # entry label -> view key -> picture
    masks: dict[str, dict[str, np.ndarray]]


def pareto_front(points: list[tuple[float, float]]) -> list[bool]:
    """For (cost, error) points: True where no other point has cost <= and error <= with
    one of them strictly smaller (lower is better on both axes)."""
    out = []
    for i, (c, e) in enumerate(points):
        dominated = any(c2 <= c and e2 <= e and (c2 < c or e2 < e) for j, (c2, e2) in enumerate(points) if j != i)
        out.append(not dominated)
    return out


def _tracer_check(renderer, scene_set: SceneSet, view: View, truth: np.ndarray) -> dict:
    from bumpkit.analysis import HeightField, psnr, reference_image
    from bumpkit.render.uniforms import technique_uniforms
    from bumpkit.techniques import get_technique

    s = scene_set.surface.height_scale
    base = scene_set.scene(view)
    params = scene_set.displacement(view)
    uniforms = technique_uniforms(get_technique(TRUTH_TECHNIQUE), base, params)
    ref = reference_image(base, renderer.size, HeightField(scene_set.surface.maps.height, s, -s), uniforms, normal_y="up")
    mask = erode(ref.view.covered, 1) & erode(covered(truth), 1)
    value = float(psnr(truth, ref.image, mask))
    return {"view": view.key, "psnr_db": None if value == float("inf") else value, "pixels": int(mask.sum())}


def build_atlas(renderer, surface: Surface, options: AtlasOptions = AtlasOptions(), *,
                progress: Callable[..., None] | None = None) -> Atlas:
    """Draw and measure everything; the renderer is left at ``options.size``."""
    from bumpkit.bench.fetches import METHOD as FETCH_METHOD
    from bumpkit.bench.fetches import FetchCounter
    from bumpkit.bench.machine import machine_facts
    from bumpkit.gl import query_info
    from bumpkit.techniques import get_technique

    note = progress or (lambda _msg, steps=1: None)
    info = query_info(renderer.ctx)
    clock = trusted_clock(info.software)
    scene_set = SceneSet(surface, truth_vertices_per_texel=options.truth_vertices_per_texel)
    all_views = views(options.angles)
    counter = FetchCounter(renderer)
    truth: dict[str, np.ndarray] = {}
    pictures: dict[str, dict[str, np.ndarray]] = {e.label: {} for e in options.entries}
    masks: dict[str, dict[str, np.ndarray]] = {e.label: {} for e in options.entries}
    per_view: dict[str, list[dict]] = {e.label: [] for e in options.entries}
    truth_cost: dict[str, float] = {}
    tracer = []
    try:
        for view in all_views:
            renderer.resize(options.size)
            note(f"{view.key}: ground truth")
            truth_scene = scene_set.scene(view, "truth")
            truth_params = scene_set.displacement(view)
            truth[view.key] = renderer.render(truth_scene, TRUTH_TECHNIQUE, 0.0, truth_params)
            jobs = []
            for entry in options.entries:
                note(f"{view.key}: {entry.label}")
                scene = scene_set.scene(view, entry.mesh_segments(view))
                params = entry.resolve(scene_set, view)
                image = renderer.render(scene, entry.technique, 0.0, params)
                mask = comparison_mask(image, truth[view.key], view.mesh)
                figures = compare(image, truth[view.key], mask)
                if view.mesh == "sphere":
                    figures.update(_interior_and_silhouette(image, truth[view.key]))
                figures["fetches_per_pixel"] = counter.count(scene, entry.technique, params).mean
                per_view[entry.label].append({"view": view.key, **figures})
                pictures[entry.label][view.key] = image
                masks[entry.label][view.key] = mask
                jobs.append(FrameJob(scene, entry.technique, params))
            jobs.append(FrameJob(truth_scene, TRUTH_TECHNIQUE, truth_params))
            renderer.resize(options.cost_size)
            timings = time_jobs(renderer, jobs, plan=options.cost, animate=False,
                                progress=lambda msg, steps=1: note(f"{view.key}: cost, {msg}", steps=steps))
            for entry, timing in zip(options.entries, timings):
                per_view[entry.label][-1]["ms"] = timing[clock].median_ms
            truth_cost[view.key] = timings[-1][clock].median_ms
        renderer.resize(options.size)
        if options.tracer_check:
            for view in all_views:
                if view.mesh == "plane":
                    note(f"{view.key}: ground truth against the ray tracer")
                    tracer.append(_tracer_check(renderer, scene_set, view, truth[view.key]))
    finally:
        counter.release()

    rows = []
    for entry in options.entries:
        tech = get_technique(entry.technique)
        figures = per_view[entry.label]
        total = sum(f["squared_error"] for f in figures)
        pixels = sum(f["pixels"] for f in figures)
        error = float(np.sqrt(total / (3 * pixels)))
        psnr_db = psnr_from_mse(total / (3 * pixels))
        rows.append({
            "label": entry.label, "technique": entry.technique, "title": tech.title, "section": tech.section,
            "family": tech.family,
            "params": {mesh: entry.resolve(scene_set, next(v for v in all_views if v.mesh == mesh))
                       for mesh in dict.fromkeys(v.mesh for v in all_views)},
            "views": [{k: v for k, v in f.items() if k != "squared_error"} for f in figures],
            "summary": {"rmse": error, "psnr_db": None if psnr_db == float("inf") else psnr_db,
                        "ssim": float(np.mean([f["ssim"] for f in figures])),
                        "ms": float(np.mean([f["ms"] for f in figures])),
                        "fetches_per_pixel": float(np.mean([f["fetches_per_pixel"] for f in figures]))},
        })
    front = pareto_front([(r["summary"]["ms"], r["summary"]["rmse"]) for r in rows])
    for row, on_front in zip(rows, front):
        row["summary"]["pareto"] = on_front
    meshes = list(dict.fromkeys(v.mesh for v in all_views))
    for row in rows:
        row["by_mesh"] = {mesh: _mesh_summary([f for f in per_view[row["label"]] if _mesh_of(f, all_views) == mesh], mesh)
                          for mesh in meshes}
    for mesh in meshes:
        mesh_front = pareto_front([(r["by_mesh"][mesh]["ms"], r["by_mesh"][mesh]["rmse"]) for r in rows])
        for row, on_front in zip(rows, mesh_front):
            row["by_mesh"][mesh]["pareto"] = on_front
    for row in rows:
        for f in row["views"]:
            f.pop("interior_squared_error", None)

    w, h = surface.texels
    report = {
        "schema": SCHEMA_ID,
        "machine": machine_facts(),
        "gl": {"renderer": info.renderer, "version": info.version, "software": info.software},
        "settings": {
            "size": f"{options.size[0]}x{options.size[1]}", "cost_size": f"{options.cost_size[0]}x{options.cost_size[1]}",
            "material": surface.maps.name, "texels": f"{w}x{h}", "height_scale": surface.height_scale, "nz": surface.nz,
            "clock": clock, "cost_frames": options.cost.frames, "fetch_method": FETCH_METHOD,
        },
        "views": [{"key": v.key, "mesh": v.mesh, "angle": v.angle_name, "degrees": v.degrees} for v in all_views],
        "truth": {
            "technique": TRUTH_TECHNIQUE, "vertices_per_texel": scene_set.density,
            "triangles": {mesh: scene_set.truth_triangles(mesh) for mesh in dict.fromkeys(v.mesh for v in all_views)},
            "ms": float(np.mean(list(truth_cost.values()))), "view_ms": truth_cost, "tracer_check": tracer,
        },
        "entries": rows,
        "skipped": skipped(),
    }
    return Atlas(report=report, views=all_views, truth=truth, pictures=pictures, masks=masks)


def _interior_and_silhouette(image: np.ndarray, truth: np.ndarray) -> dict:
    """The sphere's two terms: the interior's error and the silhouette's share."""
    a, b = covered(image), covered(truth)
    interior = erode(a, 1) & erode(b, 1)
    union = a | b
    inside = compare(image, truth, interior)
    return {"interior_rmse": inside["rmse"], "interior_pixels": inside["pixels"],
            "interior_squared_error": inside["squared_error"],
            "silhouette_share": float((a ^ b).sum() / max(1, union.sum()))}


def _mesh_of(figures: dict, all_views) -> str:
    return next(v.mesh for v in all_views if v.key == figures["view"])


def _mesh_summary(figures: list[dict], mesh: str) -> dict:
    """One mesh's figures pooled: on the sphere the interior's error is the one charted."""
    def pooled(total_key: str, pixels_key: str) -> float:
        """The mean squared error over all the figures' pixels."""
        return sum(f[total_key] for f in figures) / (3 * sum(f[pixels_key] for f in figures))

    everything = pooled("squared_error", "pixels")
    summary = {"ms": float(np.mean([f["ms"] for f in figures])),
               "ssim": float(np.mean([f["ssim"] for f in figures])),
               "fetches_per_pixel": float(np.mean([f["fetches_per_pixel"] for f in figures]))}
    charted = everything
    if mesh == "sphere":
        charted = pooled("interior_squared_error", "interior_pixels")
        summary.update(rmse=float(np.sqrt(charted)), all_pixels_rmse=float(np.sqrt(everything)),
                       silhouette_share=float(np.mean([f["silhouette_share"] for f in figures])))
    else:
        summary["rmse"] = float(np.sqrt(everything))
    p = psnr_from_mse(charted)
    summary["psnr_db"] = None if p == float("inf") else p
    return summary


__all__ = ["Atlas", "AtlasOptions", "SCHEMA_ID", "TRUTH_TECHNIQUE", "build_atlas", "pareto_front"]
