"""The frame-timing harness on a stand-in renderer: round-robin order, frame counts,
the time budget, and which clock is trusted."""

import pytest

from bumpkit.bench.frame_timing import CLOCKS, FrameJob, FramePlan, time_jobs, trusted_clock


class _Query:
    elapsed = 2_000_000  # 2 ms in ns

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class _Context:
    def __init__(self):
        self.finishes = 0

    def query(self, time=False):
        assert time
        return _Query()

    def finish(self):
        self.finishes += 1


class _Renderer:
    def __init__(self):
        self.ctx = _Context()
        self.calls = []
        self.reads = 0

    def draw_technique(self, scene, technique, phase, params):
        self.calls.append((technique, round(phase * 150)))

    def read(self):
        self.reads += 1


def test_round_robin_with_warm_up_and_read_back():
    renderer = _Renderer()
    steps = []
    jobs = [FrameJob("scene", "a"), FrameJob("scene", "b")]
    plan = FramePlan(frames=3, warmup=1, min_frames=1, budget_s=100.0)
    timings = time_jobs(renderer, jobs, plan=plan, progress=lambda msg, steps_=1, **kw: steps.append(kw.get("steps", 1)))
    order = [name for name, _ in renderer.calls]
    assert order == ["a", "b"] + ["a", "b"] * 3 + ["a", "b"] * 3  # warm-up, timed rounds, read-back rounds
    assert [k for _, k in renderer.calls[2:8]] == [0, 0, 1, 1, 2, 2]  # the animation advances per round
    assert renderer.reads == 6 and sum(steps) == plan.steps == 6
    for timing in timings:
        assert set(timing) == set(CLOCKS)
        assert all(t.count == 3 for t in timing.values())
        assert timing["gpu"].median_ms == pytest.approx(2.0)


def test_budget_stops_rounds_but_keeps_the_minimum():
    renderer = _Renderer()
    plan = FramePlan(frames=50, warmup=0, min_frames=2, budget_s=1e-9, readback=False)
    (timing,) = time_jobs(renderer, [FrameJob("scene", "a")], plan=plan, animate=False)
    assert timing["wall"].count == 2 and "wall_readback" not in timing
    assert {k for _, k in renderer.calls} == {0}  # not animated: phase 0 throughout


def test_trusted_clock_and_plan_checks():
    assert trusted_clock(True) == "wall" and trusted_clock(False) == "gpu"
    with pytest.raises(ValueError, match="frame plan"):
        FramePlan(frames=0)
