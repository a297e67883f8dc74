"""Every catalogue technique on the ggsample09 frame, timed at each size against plain Phong.

The scene is the homework's (docs/lecture/10-ggsample09.md): the 64 x 32 sphere with the built-in
planet maps under ggsample09's camera and light, turning as the animation turns it. Each
technique runs with its catalogue defaults (so POM has its soft shadows and relief its
hard ones); ``displacement-vertex`` alone is drawn on the 256 x 128 sphere its preset uses,
because moving the 64 x 32 sphere's vertices shows nothing. Per row:

* timings on the four clocks of :mod:`bumpkit.bench.frame_timing` (median, min, max);
* ``ms``: the median on the trusted clock (wall on llvmpipe, timer query on a GPU) and
  ``vs_baseline``, that over the baseline's (``phong``) at the same size, same clock;
* ``fetches``: texture fetches per pixel, measured (:mod:`bumpkit.bench.fetches`).
"""

from __future__ import annotations

from typing import Callable, Sequence

from bumpkit.bench.fetches import METHOD as FETCH_METHOD
from bumpkit.bench.fetches import FetchCounter
from bumpkit.bench.frame_timing import CLOCKS, FrameJob, FramePlan, time_jobs, trusted_clock

RENDER_SIZES = ((640, 480), (1280, 720))
BASELINE = "phong"
ORIGINAL_MS = {(640, 480): 3.4, (1280, 720): 6.0}
"""The original C++ ggsample09 per frame on 2-core llvmpipe (the foundation issue's target)."""
DENSE_SPHERE = (256, 128)
SCENE = ("ggsample09 frame: the 64 x 32 sphere with the built-in planet maps, ggsample09's camera and light, "
         "turning; catalogue defaults; displacement-vertex on a 256 x 128 sphere")


def technique_names(techniques: Sequence[str] | None = None) -> list[str]:
    """The techniques to time, baseline first: all of the catalogue unless named."""
    from bumpkit.techniques import CATALOGUE, get_technique

    names = list(CATALOGUE) if techniques is None else [get_technique(n).name for n in techniques]
    return [BASELINE] + [n for n in dict.fromkeys(names) if n != BASELINE]


def render_steps(sizes, techniques, plan: FramePlan) -> int:
    """Progress steps of :func:`run_render_suite`: per size the timing rounds and one
    fetch count per technique."""
    return len(sizes) * (plan.steps + len(technique_names(techniques)))


def bench_scenes() -> dict[str, object]:
    """The benchmark's scenes by mesh kind (``sphere``, ``dense``), sharing one map set."""
    from bumpkit.mesh import ggsample09_sphere
    from bumpkit.render.scene import Scene, builtin_maps

    maps = builtin_maps("planet")
    return {"sphere": Scene(mesh=ggsample09_sphere(), maps=maps),
            "dense": Scene(mesh=ggsample09_sphere(*DENSE_SPHERE), maps=maps)}


def mesh_for(technique: str) -> str:
    """The scene kind a technique is timed on (:func:`bench_scenes`)."""
    return "dense" if technique == "displacement-vertex" else "sphere"


def run_render_suite(renderer, *, sizes: Sequence[tuple[int, int]] = RENDER_SIZES, techniques: Sequence[str] | None = None,
                     plan: FramePlan = FramePlan(), progress: Callable[..., None] | None = None) -> dict:
    """Time each technique at each size, all of a size round-robin (baseline among them);
    returns the JSON-ready ``render`` section. ``progress(message, steps=1)`` is told of
    :func:`render_steps` steps in all."""
    from bumpkit.gl import query_info
    from bumpkit.techniques import get_technique

    note = progress or (lambda _msg, steps=1: None)
    software = query_info(renderer.ctx).software
    clock = trusted_clock(software)
    names = technique_names(techniques)
    scenes = bench_scenes()
    counter = FetchCounter(renderer)
    rows = []
    try:
        for size in sizes:
            renderer.resize(size)
            label = f"{size[0]}x{size[1]}"
            jobs = [FrameJob(scenes[mesh_for(name)], name) for name in names]
            timings = time_jobs(renderer, jobs, plan=plan,
                                progress=lambda msg, steps=1: note(f"render {label}, {len(jobs)} techniques, {msg}", steps=steps))
            baseline_ms = timings[0][clock].median_ms  # the baseline is first
            for job, timing in zip(jobs, timings):
                note(f"render {label}: fetches of {job.technique}")
                tech = get_technique(job.technique)
                fetches = counter.count(job.scene, job.technique, phase=0.0)
                ms = timing[clock].median_ms
                rows.append({
                    "size": label, "technique": tech.name, "title": tech.title, "section": tech.section, "family": tech.family,
                    "mesh": "sphere 256 x 128" if mesh_for(tech.name) == "dense" else "sphere 64 x 32",
                    "clocks": {k: t.as_dict() for k, t in timing.items()},
                    "ms": ms, "baseline_ms": baseline_ms, "vs_baseline": ms / baseline_ms,
                    "fetches": fetches.as_dict(),
                })
    finally:
        counter.release()
    return {
        "scene": SCENE, "baseline": BASELINE, "trusted_clock": clock, "clocks": dict(CLOCKS),
        "timer_queries_reliable": not software, "fetch_method": FETCH_METHOD,
        "plan": {"frames": plan.frames, "warmup": plan.warmup, "min_frames": plan.min_frames, "budget_s": plan.budget_s},
        "sizes": [{"size": f"{w}x{h}", "original_cpp_llvmpipe_ms": ORIGINAL_MS.get((w, h))} for w, h in sizes],
        "rows": rows,
    }


__all__ = ["BASELINE", "ORIGINAL_MS", "RENDER_SIZES", "SCENE", "bench_scenes", "mesh_for", "render_steps", "run_render_suite",
           "technique_names"]
