"""Frame times of the parallax family (docs/lecture/index.md#beyond-bump-mapping, §6-§9) at each layer count, with
the LearnOpenGL tutorial's POM shader restated step for step (``pom-learnopengl``,
``shaders/chunks/pom_learnopengl_baseline.frag.glsl``) as the baseline, measured in the same run on the same scene.

The scene is the stack notes' one: the 1024 x 1024 built-in bricks on a plane that fills
the frame, here turned 45 degrees from the eye, height scale 0.1 (bias -0.1, the
baseline's depth convention). "At equal layer counts" means ``pom_min_layers =
pom_max_layers = L`` for both POM shaders and L linear steps for relief and steep
parallax; shadows are off unless the row says so. Two clocks around draw + glFinish,
medians of the timed frames: the wall clock, and the process's CPU time, which on a
software rasteriser (llvmpipe renders on this process's own threads) is the work done and
barely moves when other programs load the machine, so the ratios are taken from it
there. Timer queries are wrong on llvmpipe (see :mod:`bumpkit.bench.suite`); on a GPU
the CPU clock measures only the driver's side, so use the wall clock there.

The ratios (``ratios``): at each size, view angle (:data:`ANGLES`) and layer setting (the
tutorial's own 8..32 by view angle, and equal fixed counts) the baseline, ``pom`` with
shadows off and ``pom`` with its default soft shadows are drawn in the same round-robin as
the family's rows; each round gives one ratio per pair (pom / baseline, soft / pom) from
frames drawn moments apart, and the report gives the median of those per-round ratios
with their spread, which a change of the machine's load between rounds does not move.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from dataclasses import replace
from typing import Callable

from bumpkit.bench.stats import summarise

SIZES = ((640, 480), (1280, 720))
LAYER_COUNTS = (8, 16, 32, 64)
ANGLES = (0.0, 45.0, 60.0)  # view angles of the ratio cases: head-on, 45 degrees, 60 degrees
FAMILY_ANGLE = 45.0         # the view of the family's rows
ADAPTIVE = "8..32"          # the tutorial's layer rule (and pom's default): 8 head-on to 32 at grazing angles
HEIGHT = {"height_scale": 0.1, "height_bias": -0.1}
TARGETS = {"pom_vs_baseline": 1.0, "soft_vs_pom": 1.6}
"""The ratios the report checks at every (size, angle, layer setting), medians of the
per-round ratios: ``pom`` at or under the LearnOpenGL baseline's cost, its soft shadows
at most 1.6 times the shadowless ``pom``."""
BASELINE = "baseline: LearnOpenGL POM"
POM = "POM (textureLod)"
POM_SOFT = "POM + soft shadows (16 steps)"
CLOCK = "wall, draw + glFinish"
CPU_CLOCK = "process CPU time, draw + glFinish"


@dataclass(frozen=True)
class Case:
    """One benchmarked configuration: a technique, its parameters, and its layer count."""

    label: str
    technique: str
    params: dict = field(default_factory=dict)
    layers: int | str | None = None  # a count, or ADAPTIVE
    mesh: str = "quad"  # quad | patches (coarse, tessellated) | dense (vertex displacement)
    angle: float = FAMILY_ANGLE


def cases(layer_counts=LAYER_COUNTS) -> list[Case]:
    """Every row of the benchmark: fixed-cost techniques once, the marchers per layer count."""
    out = [
        Case("normal mapping", "normal-map", {}),
        Case("parallax (v.z)", "parallax", dict(HEIGHT)),
        Case("parallax (limited)", "parallax", {**HEIGHT, "parallax_form": "limited"}),
        Case("displacement, tessellation (8 px edges)", "displacement",
             {"displacement_scale": 0.22, "displacement_bias": -0.22}, mesh="patches"),
        Case("displacement, vertex stage (256 x 256 mesh)", "displacement-vertex",
             {"displacement_scale": 0.22, "displacement_bias": -0.22}, mesh="dense"),
    ]
    for n in layer_counts:
        layers = {"pom_min_layers": float(n), "pom_max_layers": float(n)}
        out += [
            Case(BASELINE, "pom-learnopengl", {"height_scale": 0.1, **layers}, n),
            Case(POM, "pom", {**HEIGHT, **layers, "shadow": "off"}, n),
            Case("POM (textureGrad)", "pom", {**HEIGHT, **layers, "shadow": "off", "march_lookup": "grad"}, n),
            Case("POM + refinement", "pom", {**HEIGHT, **layers, "shadow": "off", "pom_refine": "on"}, n),
            Case(POM_SOFT, "pom", {**HEIGHT, **layers, "shadow": "soft"}, n),
            Case("steep parallax", "steep-parallax", {**HEIGHT, **layers}, n),
            Case("relief (+6 binary)", "relief", {**HEIGHT, "relief_linear_steps": float(n), "shadow": "off"}, n),
            Case("relief + hard shadows", "relief", {**HEIGHT, "relief_linear_steps": float(n), "shadow": "hard"}, n),
        ]
    return out


def ratio_layer_settings(layer_counts=LAYER_COUNTS) -> tuple:
    """The tutorial's adaptive rule, then the equal fixed counts up to its maximum, 32."""
    return (ADAPTIVE, *[n for n in layer_counts if n <= 32])


def ratio_cases(layer_counts=LAYER_COUNTS, angles=ANGLES) -> list[Case]:
    """The baseline, pom and pom with soft shadows at each angle and layer setting."""
    out = []
    for angle in angles:
        for n in ratio_layer_settings(layer_counts):
            lo, hi = (8.0, 32.0) if n == ADAPTIVE else (float(n), float(n))
            layers = {"pom_min_layers": lo, "pom_max_layers": hi}
            out += [
                Case(BASELINE, "pom-learnopengl", {"height_scale": 0.1, **layers}, n, angle=angle),
                Case(POM, "pom", {**HEIGHT, **layers, "shadow": "off"}, n, angle=angle),
                Case(POM_SOFT, "pom", {**HEIGHT, **layers, "shadow": "soft"}, n, angle=angle),
            ]
    return out


def _scenes(angles=ANGLES) -> dict:
    from bumpkit.analysis.scenes import accuracy_scene
    from bumpkit.assets.bricks import bricks
    from bumpkit.render.camera import Camera
    from bumpkit.render.scene import SurfaceMaps

    material = bricks(width=1024, height=1024)
    maps = SurfaceMaps(color=material.color, height=material.height, name="bricks-1024", color_wrap="repeat")
    # the 2.2-unit plane at 45 degrees seen from 2 units away covers the whole frame
    camera = Camera(eye=(0.0, 0.0, 2.0), near=0.5)
    scenes = {(mesh, FAMILY_ANGLE): replace(accuracy_scene(maps, FAMILY_ANGLE, segments=segments), camera=camera)
              for mesh, segments in (("quad", 1), ("patches", 16), ("dense", 256))}
    for angle in angles:
        scenes.setdefault(("quad", angle), replace(accuracy_scene(maps, angle), camera=camera))
    return scenes


class _Timed:
    """One case ready to draw: its program, uniforms and scene; collects its samples."""

    def __init__(self, renderer, scene, case: Case):
        from bumpkit.render.uniforms import technique_uniforms
        from bumpkit.techniques import get_technique

        tech = get_technique(case.technique)
        self.renderer, self.scene, self.case = renderer, scene, case
        self.program = renderer.programs.get(tech.recipe(scene, case.params))
        self.uniforms = technique_uniforms(tech, scene, case.params)
        self.options = tech.texture_options(case.params)
        self.patches = tech.patches
        self.wall: list[float] = []
        self.cpu: list[float] = []

    def frame(self) -> None:
        self.renderer.draw(self.program, self.scene, 0.0, self.uniforms, self.options, patches=self.patches)
        self.renderer.ctx.finish()

    def timed_frame(self) -> None:
        start, start_cpu = time.perf_counter(), time.process_time()
        self.frame()
        self.wall.append(time.perf_counter() - start)
        self.cpu.append(time.process_time() - start_cpu)

    def timings(self) -> dict:
        return {"wall": summarise(self.wall, CLOCK).as_dict(), "cpu": summarise(self.cpu, CPU_CLOCK).as_dict()}


def time_cases(renderer, scenes: dict, chosen: list[Case], *, frames: int, warmup: int,
               progress: Callable[[str], None] | None = None) -> list[dict]:
    """Time the cases at the renderer's current size, round-robin: frame k of every case
    before frame k + 1 of any, so a change in the machine's load falls on all of them."""
    note = progress or (lambda _msg: None)
    timed = [_Timed(renderer, scenes[(case.mesh, case.angle)], case) for case in chosen]
    for item in timed:
        for _ in range(warmup):
            item.frame()
    for k in range(frames):
        note(f"frame {k + 1} of {frames}")
        for item in timed:
            item.timed_frame()
    return [{**item.timings(), "samples_ms": {"wall": [t * 1000.0 for t in item.wall], "cpu": [t * 1000.0 for t in item.cpu]}}
            for item in timed]


def time_case(renderer, scene, case: Case, *, frames: int, warmup: int) -> dict:
    """``{"wall": ..., "cpu": ...}`` timings (median/min/max ms) of one case alone."""
    return time_cases(renderer, {(case.mesh, case.angle): scene}, [case], frames=frames, warmup=warmup)[0]


def _per_round(numerator: list[float], denominator: list[float]) -> dict:
    """Median, min and max over the rounds of numerator[k] / denominator[k]."""
    ratios = [a / b for a, b in zip(numerator, denominator) if b > 0]
    return {"median": statistics.median(ratios), "min": min(ratios), "max": max(ratios), "rounds": len(ratios)}


def _ratios(rows: list[dict], clock: str) -> list[dict]:
    """Per (size, angle, layers) of the ratio cases: pom / baseline and soft / pom, per round."""
    out = []
    groups = {(r["size"], r["angle"], r["layers"]): None for r in rows if r["part"] == "ratio"}
    for size, angle, layers in groups:
        pick = {r["label"]: r for r in rows
                if r["part"] == "ratio" and (r["size"], r["angle"], r["layers"]) == (size, angle, layers)}
        base, pom, soft = (pick[label]["samples_ms"][clock] for label in (BASELINE, POM, POM_SOFT))
        out.append({"size": size, "angle": angle, "layers": layers,
                    "baseline_ms": statistics.median(base), "pom_ms": statistics.median(pom),
                    "soft_ms": statistics.median(soft),
                    "pom_vs_baseline": _per_round(pom, base), "soft_vs_pom": _per_round(soft, pom)})
    return out


def run_parallax_bench(*, sizes=SIZES, layer_counts=LAYER_COUNTS, frames: int = 20, warmup: int = 3, renderer=None,
                       progress: Callable[[str], None] | None = None, angles=ANGLES) -> dict:
    """Time every :func:`cases` row and every :func:`ratio_cases` case at each size, all in
    one round-robin per size; JSON-ready.

    Returns ``{"gl": {...}, "ratio_clock": ..., "rows": [...], "pom_vs_baseline": [...],
    "ratios": [...]}``: one row per (size, case) with ``wall`` and ``cpu`` timings
    (``median_ms``, ``min_ms``, ``max_ms``, ``count``) and the samples; per (size, layer
    count) of the family's rows (45 degrees) the ratio of the medians of bumpkit's POM
    (textureLod) and the baseline; and per (size, angle, layer setting) the per-round ratios
    pom / baseline and soft shadows / pom (module docstring), all on ``ratio_clock`` (cpu on
    software rasterisers, else wall).
    """
    from bumpkit.gl import query_info
    from bumpkit.render import Renderer

    note = progress or (lambda _msg: None)
    own = renderer is None
    renderer = renderer or Renderer(size=sizes[0])
    info = query_info(renderer.ctx)
    scenes = _scenes(angles)
    family = cases(layer_counts)
    chosen = family + ratio_cases(layer_counts, angles)
    rows = []
    try:
        for size in sizes:
            renderer.resize(size)
            label = f"{size[0]}x{size[1]}"
            timings = time_cases(renderer, scenes, chosen, frames=frames, warmup=warmup,
                                 progress=lambda msg: note(f"{label}: {msg}"))
            for k, (case, timing) in enumerate(zip(chosen, timings)):
                rows.append({"size": label, "label": case.label, "technique": case.technique, "layers": case.layers,
                             "angle": case.angle, "part": "family" if k < len(family) else "ratio", **timing})
    finally:
        if own:
            renderer.release()
    clock = "cpu" if info.software else "wall"
    ratios = []
    for size in {r["size"]: None for r in rows}:
        for n in layer_counts:
            pick = {r["label"]: r[clock]["median_ms"] for r in rows
                    if r["part"] == "family" and r["size"] == size and r["layers"] == n}
            ratios.append({"size": size, "layers": n, "pom_ms": pick[POM], "baseline_ms": pick[BASELINE],
                           "ratio": pick[POM] / pick[BASELINE]})
    per_round = _ratios(rows, clock)
    return {"gl": {"renderer": info.renderer, "version": info.version, "software": info.software},
            "ratio_clock": clock, "frames": frames, "rows": rows, "pom_vs_baseline": ratios,
            "ratios": per_round, "targets": targets(per_round)}


def targets(per_round: list[dict]) -> dict:
    """Per :data:`TARGETS` ratio: its limit, the largest median over the cases, the case it
    is at, and whether every case is at or under the limit (``met``; None without cases)."""
    out = {}
    for name, limit in TARGETS.items():
        worst = max(per_round, key=lambda r: r[name]["median"], default=None)
        out[name] = {"limit": limit, "max": None if worst is None else worst[name]["median"],
                     "at": None if worst is None else f"{worst['size']}, {worst['angle']:g} deg, L={worst['layers']}",
                     "met": None if worst is None else worst[name]["median"] <= limit}
    return out


def format_table(report: dict) -> str:
    """The report as plain text: the family's rows, then the ratios."""
    lines = [f"parallax family, ms per frame (median of {report['frames']}) on {report['gl']['renderer']}",
             f"{'size':>9}  {'technique':<46} {'L':>5}  {'wall':>8} {'cpu':>8}"]
    for r in report["rows"]:
        if r.get("part", "family") != "family":
            continue
        layers = "-" if r["layers"] is None else str(r["layers"])
        lines.append(f"{r['size']:>9}  {r['label']:<46} {layers:>5}  {r['wall']['median_ms']:8.2f} {r['cpu']['median_ms']:8.2f}")
    for r in report["pom_vs_baseline"]:
        lines.append(f"{r['size']:>9}  POM / LearnOpenGL baseline at L={r['layers']}: {r['ratio']:.2f}x "
                     f"({r['pom_ms']:.2f} vs {r['baseline_ms']:.2f} ms, {report['ratio_clock']})")
    if report.get("ratios"):
        lines.append(f"per-round ratios ({report['ratio_clock']} clock, median [min..max] of {report['frames']} rounds, "
                     "interleaved):")
        lines.append(f"{'size':>9} {'angle':>5} {'L':>5}  {'baseline':>8} {'pom':>8} {'soft':>8}  "
                     f"{'pom / baseline':<22} {'soft / pom':<22}")
        for r in report["ratios"]:
            a, b = r["pom_vs_baseline"], r["soft_vs_pom"]
            lines.append(f"{r['size']:>9} {r['angle']:>5g} {r['layers']!s:>5}  {r['baseline_ms']:8.2f} {r['pom_ms']:8.2f} "
                         f"{r['soft_ms']:8.2f}  {a['median']:.3f} [{a['min']:.2f}..{a['max']:.2f}]"
                         f"{'':<6} {b['median']:.3f} [{b['min']:.2f}..{b['max']:.2f}]")
    for name, what in (("pom_vs_baseline", "pom / baseline"), ("soft_vs_pom", "soft / pom")):
        target = report.get("targets", {}).get(name)
        if target and target["met"] is not None:
            lines.append(f"target {what} <= {target['limit']:.1f}x in every case: {'yes' if target['met'] else 'NO'} "
                         f"(largest {target['max']:.3f}x, {target['at']})")
    lines.append(f"wall = {CLOCK}; cpu = {CPU_CLOCK} (the steadier clock on a shared machine with llvmpipe).")
    return "\n".join(lines)


__all__ = ["ADAPTIVE", "ANGLES", "CLOCK", "CPU_CLOCK", "Case", "LAYER_COUNTS", "SIZES", "TARGETS", "cases", "format_table",
           "ratio_cases", "ratio_layer_settings", "run_parallax_bench", "targets", "time_case", "time_cases"]
