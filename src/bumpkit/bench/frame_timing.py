"""Frame times of catalogue techniques, on four clocks, after warm-up.

Each timed frame is :meth:`Renderer.draw_technique` (so multi-pass, blended and
alpha-to-coverage techniques are drawn the way ``bumpkit render`` draws them). The clocks:

``gpu``
    ``GL_TIME_ELAPSED`` timer query around the draw calls: the GPU's own time. Wrong on
    software rasterisers (llvmpipe restarts the query per 64 x 64 tile and reports about
    the last tile's time), right on real GPUs.
``wall``
    wall clock around draw + ``glFinish``: what a frame costs end to end. The clock to
    trust on llvmpipe, where the "GPU" is this process's own threads.
``cpu``
    process CPU time around draw + ``glFinish``: on llvmpipe the work done by all its
    threads (steadier than the wall clock when other programs load the machine); on a
    GPU only the driver's side.
``wall_readback``
    wall clock around draw + ``glReadPixels`` into numpy (separate frames).

:func:`trusted_clock` names the one a report should quote. Several techniques are timed
round-robin (:func:`time_jobs`). Timing stops early once ``min_frames`` rounds are in
and the rounds have taken ``budget_s`` per technique: ray marchers at 1280 x 720 take a
tenth of a second a frame on llvmpipe, so a fixed 60 frames would take minutes.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

from bumpkit.bench.stats import Timing, summarise

CLOCKS = {
    "gpu": "GL timer query (GL_TIME_ELAPSED) around the draw",
    "wall": "wall, draw + glFinish",
    "cpu": "process CPU time, draw + glFinish",
    "wall_readback": "wall, draw + glReadPixels into numpy",
}


def trusted_clock(software: bool) -> str:
    """The clock to quote: the wall clock on a software rasteriser, the timer query on a GPU."""
    return "wall" if software else "gpu"


@dataclass(frozen=True)
class FramePlan:
    """How many frames to draw per technique: ``warmup`` untimed, then ``min_frames`` to
    ``frames`` timed ones per clock loop, stopping after ``budget_s`` seconds per technique."""

    frames: int = 60
    warmup: int = 10
    min_frames: int = 5
    budget_s: float = 2.0
    readback: bool = True  # False: no wall_readback loop

    def __post_init__(self):
        if self.frames < 1 or self.warmup < 0 or self.min_frames < 1 or not self.budget_s > 0:
            raise ValueError(f"frame plan needs frames >= 1, warmup >= 0, min_frames >= 1, budget > 0: {self}")

    @property
    def least(self) -> int:
        return min(self.min_frames, self.frames)

    @property
    def steps(self) -> int:
        """Progress steps of one :func:`time_jobs` call: a round of a loop is a step."""
        return (2 if self.readback else 1) * self.frames


@dataclass(frozen=True)
class FrameJob:
    """One thing to time: a technique (name or Technique) on a scene with parameters."""

    scene: object
    technique: object
    params: dict = field(default_factory=dict)


def _rounds(frame, count: int, plan: FramePlan, progress: Callable[..., None], what: str) -> None:
    """Call ``frame(k)`` for rounds k = 0, 1, ...: at least ``plan.least``, at most
    ``plan.frames``, no more once the rounds have run ``plan.budget_s`` seconds per job.
    ``progress`` hears of every round, and of the rounds skipped, as steps."""
    start = time.perf_counter()
    for k in range(plan.frames):
        if k >= plan.least and time.perf_counter() - start > plan.budget_s * count:
            progress(f"{what}: stopped after {k} frames", steps=plan.frames - k)
            return
        progress(f"{what}: frame {k + 1} of at most {plan.frames}")
        frame(k)


def time_jobs(renderer, jobs: Sequence[FrameJob], *, plan: FramePlan = FramePlan(), animate: bool = True,
              progress: Callable[..., None] | None = None) -> list[dict[str, Timing]]:
    """Timings of each job at the renderer's current size, keyed as :data:`CLOCKS`
    (without ``wall_readback`` when the plan has no read-back loop).

    Round-robin: frame k of every job is drawn before frame k + 1 of any, so a change in
    the machine's load (other programs on a shared machine) falls on all of them alike and
    the ratios between them stay fair; every job gets the same number of frames.
    ``animate`` advances the animation phase by 1/150 a frame (ggsample09's 30 fps over
    its 5 s cycle), so no frame repeats the last one exactly. ``progress(message, steps=1)``
    is told of :meth:`FramePlan.steps` steps in all.
    """
    ctx = renderer.ctx
    note = progress or (lambda _msg, steps=1: None)

    def draw(job: FrameJob, k: int) -> None:
        phase = (k / 150.0) % 1.0 if animate else 0.0
        renderer.draw_technique(job.scene, job.technique, phase, job.params)

    for job in jobs:
        for k in range(plan.warmup):
            draw(job, k)
    ctx.finish()

    query = ctx.query(time=True)
    samples = [{name: [] for name in CLOCKS} for _ in jobs]

    def timed_round(k: int) -> None:
        for job, out in zip(jobs, samples):
            start, start_cpu = time.perf_counter(), time.process_time()
            with query:
                draw(job, k)
            ctx.finish()
            out["wall"].append(time.perf_counter() - start)
            out["cpu"].append(time.process_time() - start_cpu)
            out["gpu"].append(query.elapsed / 1e9)

    def read_round(k: int) -> None:
        for job, out in zip(jobs, samples):
            start = time.perf_counter()
            draw(job, k)
            renderer.read()
            out["wall_readback"].append(time.perf_counter() - start)

    _rounds(timed_round, len(jobs), plan, note, "timing")
    if plan.readback:
        _rounds(read_round, len(jobs), plan, note, "timing with read-back")
    return [{name: summarise(values, CLOCKS[name]) for name, values in out.items() if values} for out in samples]


def time_technique(renderer, scene, technique, params: dict | None = None, *, plan: FramePlan = FramePlan(),
                   animate: bool = True) -> dict[str, Timing]:
    """:func:`time_jobs` of one job."""
    return time_jobs(renderer, [FrameJob(scene, technique, dict(params or {}))], plan=plan, animate=animate)[0]


__all__ = ["CLOCKS", "FrameJob", "FramePlan", "time_jobs", "time_technique", "trusted_clock"]
