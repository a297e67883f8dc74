"""Frame times of the parallax family (techniques.md §6-§9) at each layer count, with a
LearnOpenGL-style POM shader (``pom-learnopengl``, ``shaders/chunks/pom_learnopengl_baseline.frag.glsl``)
as the baseline, measured in the same run on the same scene.

The scene is the stack notes' one: the 1024 x 1024 built-in bricks on a plane that fills
the frame, here turned 45 degrees from the eye, height scale 0.1 (bias -0.1, the
baseline's depth convention). "At equal layer counts" means ``pom_min_layers =
pom_max_layers = L`` for both POM shaders and L linear steps for relief and steep
parallax; shadows are off unless the row says so. The clock is the wall clock around
draw + glFinish (median of the timed frames): timer queries are wrong on llvmpipe (see
:mod:`bumpkit.bench.suite`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from dataclasses import replace
from typing import Callable

from bumpkit.bench.stats import summarise

SIZES = ((640, 480), (1280, 720))
LAYER_COUNTS = (8, 16, 32, 64)
HEIGHT = {"height_scale": 0.1, "height_bias": -0.1, "normal_y": "down"}
CLOCK = "wall, draw + glFinish"


@dataclass(frozen=True)
class Case:
    """One benchmarked configuration: a technique, its parameters, and its layer count."""

    label: str
    technique: str
    params: dict = field(default_factory=dict)
    layers: int | None = None
    mesh: str = "quad"  # quad | patches (coarse, tessellated) | dense (vertex displacement)


def cases(layer_counts=LAYER_COUNTS) -> list[Case]:
    """Every row of the benchmark: fixed-cost techniques once, the marchers per layer count."""
    out = [
        Case("normal mapping", "normal-map", {"normal_y": "down"}),
        Case("parallax (v.z)", "parallax", dict(HEIGHT)),
        Case("parallax (limited)", "parallax", {**HEIGHT, "parallax_form": "limited"}),
        Case("displacement, tessellation (8 px edges)", "displacement",
             {"displacement_scale": 0.22, "displacement_bias": -0.22, "normal_y": "down"}, mesh="patches"),
        Case("displacement, vertex stage (256 x 256 mesh)", "displacement-vertex",
             {"displacement_scale": 0.22, "displacement_bias": -0.22, "normal_y": "down"}, mesh="dense"),
    ]
    for n in layer_counts:
        layers = {"pom_min_layers": float(n), "pom_max_layers": float(n)}
        out += [
            Case("baseline: LearnOpenGL POM", "pom-learnopengl", {"height_scale": 0.1, "normal_y": "down", **layers}, n),
            Case("POM (textureLod)", "pom", {**HEIGHT, **layers, "shadow": "off"}, n),
            Case("POM (textureGrad)", "pom", {**HEIGHT, **layers, "shadow": "off", "march_lookup": "grad"}, n),
            Case("POM + soft shadows (16 steps)", "pom", {**HEIGHT, **layers, "shadow": "soft"}, n),
            Case("steep parallax", "steep-parallax", {**HEIGHT, **layers}, n),
            Case("relief (+6 binary)", "relief", {**HEIGHT, "relief_linear_steps": float(n), "shadow": "off"}, n),
            Case("relief + hard shadows", "relief", {**HEIGHT, "relief_linear_steps": float(n), "shadow": "hard"}, n),
        ]
    return out


def _scenes() -> dict:
    from bumpkit.analysis.scenes import accuracy_scene
    from bumpkit.assets.bricks import bricks
    from bumpkit.render.camera import Camera
    from bumpkit.render.scene import SurfaceMaps

    material = bricks(width=1024, height=1024)
    maps = SurfaceMaps(color=material.color, height=material.height, name="bricks-1024", color_wrap="repeat")
    # the 2.2-unit plane at 45 degrees seen from 2 units away covers the whole frame
    camera = Camera(eye=(0.0, 0.0, 2.0), near=0.5)
    return {mesh: replace(accuracy_scene(maps, 45.0, segments=segments), camera=camera)
            for mesh, segments in (("quad", 1), ("patches", 16), ("dense", 256))}


def time_case(renderer, scene, case: Case, *, frames: int, warmup: int) -> dict:
    """Median/min/max ms per frame of one case at the renderer's current size."""
    from bumpkit.render.renderer import technique_uniforms
    from bumpkit.techniques import get_technique

    tech = get_technique(case.technique)
    program = renderer.programs.get(tech.recipe(scene, case.params))
    uniforms = technique_uniforms(tech, scene, case.params)
    options = tech.texture_options(case.params)

    def frame():
        renderer.draw(program, scene, 0.0, uniforms, options, patches=tech.patches)
        renderer.ctx.finish()

    for _ in range(warmup):
        frame()
    samples = []
    for _ in range(frames):
        start = time.perf_counter()
        frame()
        samples.append(time.perf_counter() - start)
    return summarise(samples, CLOCK).as_dict()


def run_parallax_bench(*, sizes=SIZES, layer_counts=LAYER_COUNTS, frames: int = 20, warmup: int = 3, renderer=None,
                       progress: Callable[[str], None] | None = None) -> dict:
    """Time every :func:`cases` row at each size; JSON-ready.

    Returns ``{"gl": {...}, "clock": ..., "rows": [...], "pom_vs_baseline": [...]}``: one
    row per (size, case) with ``median_ms``/``min_ms``/``max_ms``/``count``, and per
    (size, layer count) the ratio of bumpkit's POM (textureLod) to the baseline.
    """
    from bumpkit.gl import query_info
    from bumpkit.render import Renderer

    note = progress or (lambda _msg: None)
    own = renderer is None
    renderer = renderer or Renderer(size=sizes[0])
    info = query_info(renderer.ctx)
    scenes = _scenes()
    rows = []
    try:
        for size in sizes:
            renderer.resize(size)
            for case in cases(layer_counts):
                note(f"{case.label} L={case.layers} {size[0]}x{size[1]}")
                timing = time_case(renderer, scenes[case.mesh], case, frames=frames, warmup=warmup)
                rows.append({"size": f"{size[0]}x{size[1]}", "label": case.label, "technique": case.technique,
                             "layers": case.layers, **timing})
    finally:
        if own:
            renderer.release()
    ratios = []
    for size in {r["size"]: None for r in rows}:
        for n in layer_counts:
            pick = {r["label"]: r["median_ms"] for r in rows if r["size"] == size and r["layers"] == n}
            ratios.append({"size": size, "layers": n, "pom_ms": pick["POM (textureLod)"],
                           "baseline_ms": pick["baseline: LearnOpenGL POM"],
                           "ratio": pick["POM (textureLod)"] / pick["baseline: LearnOpenGL POM"]})
    return {"gl": {"renderer": info.renderer, "version": info.version, "software": info.software},
            "clock": CLOCK, "frames": frames, "rows": rows, "pom_vs_baseline": ratios}


def format_table(report: dict) -> str:
    """The report as plain text, one line per row, the baseline ratios last."""
    lines = [f"parallax family, ms per frame ({report['clock']}, median of {report['frames']}) on {report['gl']['renderer']}"]
    for r in report["rows"]:
        layers = "-" if r["layers"] is None else str(r["layers"])
        lines.append(f"{r['size']:>9}  {r['label']:<46} L={layers:>3}  {r['median_ms']:8.2f}  "
                     f"(min {r['min_ms']:.2f}, max {r['max_ms']:.2f})")
    for r in report["pom_vs_baseline"]:
        lines.append(f"{r['size']:>9}  POM / LearnOpenGL baseline at L={r['layers']}: {r['ratio']:.2f}x "
                     f"({r['pom_ms']:.2f} vs {r['baseline_ms']:.2f} ms)")
    return "\n".join(lines)


__all__ = ["CLOCK", "Case", "LAYER_COUNTS", "SIZES", "cases", "format_table", "run_parallax_bench", "time_case"]
