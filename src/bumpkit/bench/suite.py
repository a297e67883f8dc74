"""Render and bake benchmarks, each figure with a baseline from the same run.

Render: the ggsample09-bump frame, with ggsample09 as shipped (same scene, no normal map)
as the baseline. Three clocks per size: GPU time from timer queries (``GL_TIME_ELAPSED``;
on llvmpipe these are wrong, as it restarts them per 64x64 tile, so the report marks
them unreliable there), wall time of draw + ``glFinish`` without read-back, and wall time
with ``glReadPixels`` into numpy.

Bake: :func:`bumpkit.maps.height_to_normal` (fast path) against the numpy reference, in
megapixels per second.
"""

from __future__ import annotations

import time
from typing import Callable

import numpy as np

from bumpkit.bench.machine import machine_facts
from bumpkit.bench.stats import Timing, summarise

RENDER_SIZES = ((640, 480), (1280, 720))
BAKE_SIZES = ((1024, 512), (4096, 4096))
ORIGINAL_MS = {(640, 480): 3.4, (1280, 720): 6.0}
"""The original C++ ggsample09 per frame on 2-core llvmpipe (the issue's target)."""


def _wall(fn: Callable[[], None], *, runs: int, warmup: int) -> list[float]:
    for _ in range(warmup):
        fn()
    samples = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return samples


def time_render(renderer, scene, technique: str, *, frames: int, warmup: int) -> dict[str, Timing]:
    """Per-frame timings of one technique at the renderer's current size."""
    from bumpkit.render.renderer import technique_uniforms
    from bumpkit.techniques import get_technique

    ctx = renderer.ctx
    tech = get_technique(technique)
    program = renderer.programs.get(tech.recipe(scene))
    uniforms = technique_uniforms(tech, scene)

    frame_index = [0]

    def draw():
        # advance the animation so no frame is a repeat the driver could shortcut
        renderer.draw(program, scene, frame_index[0] / 150.0, uniforms)
        frame_index[0] += 1

    def draw_finish():
        draw()
        ctx.finish()

    def draw_read():
        draw()
        renderer.read()

    query = ctx.query(time=True)
    gpu = []
    for i in range(warmup + frames):
        with query:
            draw()
        ctx.finish()
        if i >= warmup:
            gpu.append(query.elapsed / 1e9)
    return {
        "gpu": summarise(gpu, "GL timer query"),
        "wall": summarise(_wall(draw_finish, runs=frames, warmup=warmup), "wall, draw + glFinish"),
        "wall_readback": summarise(_wall(draw_read, runs=frames, warmup=warmup), "wall, draw + read-back"),
    }


def time_bake(size: tuple[int, int], *, runs: int, reference_runs: int, seed: int = 0) -> dict:
    """Mpx/s of the fast height_to_normal and of the numpy reference on a random uint8 map."""
    from bumpkit.maps import accelerated_available, height_to_normal, height_to_normal_reference, warm_up

    w, h = size
    height = np.random.default_rng(seed).integers(0, 256, (h, w), dtype=np.uint8)
    warm_up()
    fast = summarise(_wall(lambda: height_to_normal(height), runs=runs, warmup=1), "wall")
    ref = summarise(_wall(lambda: height_to_normal_reference(height), runs=reference_runs, warmup=0), "wall")
    mpx = w * h / 1e6
    return {
        "size": f"{w}x{h}",
        "accelerated": accelerated_available(),
        "fast": fast.as_dict(),
        "reference": ref.as_dict(),
        "fast_mpx_s": mpx / (fast.median_ms / 1000.0),
        "reference_mpx_s": mpx / (ref.median_ms / 1000.0),
        "speedup": ref.median_ms / fast.median_ms,
    }


def run_suite(*, only: str | None = None, frames: int = 60, warmup: int = 10, bake_runs: int = 7, quick: bool = False,
              progress: Callable[[str], None] | None = None) -> dict:
    """Run the benchmarks; returns a JSON-ready report."""
    report: dict = {"machine": machine_facts()}
    note = progress or (lambda _msg: None)
    if only in (None, "render"):
        from bumpkit.gl import query_info
        from bumpkit.render import Renderer, ggsample09_scene

        scene = ggsample09_scene()
        renderer = Renderer(size=RENDER_SIZES[0])
        info = query_info(renderer.ctx)
        report["gl"] = {"renderer": info.renderer, "version": info.version, "software": info.software,
                        "timer_queries_reliable": not info.software}
        rows = []
        for size in RENDER_SIZES:
            renderer.resize(size)
            entry = {"size": f"{size[0]}x{size[1]}", "original_cpp_llvmpipe_ms": ORIGINAL_MS.get(size)}
            for technique in ("ggsample09", "ggsample09-bump"):
                note(f"render {technique} {size[0]}x{size[1]}")
                timings = time_render(renderer, scene, technique, frames=frames, warmup=warmup)
                entry[technique] = {k: t.as_dict() for k, t in timings.items()}
            base = entry["ggsample09"]["wall"]["median_ms"]
            entry["bump_vs_shipped_wall_ratio"] = entry["ggsample09-bump"]["wall"]["median_ms"] / base
            rows.append(entry)
        report["render"] = rows
        renderer.release()
    if only in (None, "bake"):
        report["bake"] = []
        for size in BAKE_SIZES:
            note(f"bake height_to_normal {size[0]}x{size[1]}")
            big = size[0] * size[1] > 4_000_000
            report["bake"].append(time_bake(size, runs=3 if (quick and big) else bake_runs,
                                            reference_runs=1 if (quick or big) else 3))
    return report
