"""The ``--jobs`` part of ``bench --only bake``: its report's structure, with a stubbed timer
(timings are reported, never asserted)."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from bumpkit.bench import bake_jobs
from bumpkit.bench.bake_jobs import NOISE_FLOOR, fixed_choices, print_jobs, time_bake_jobs


class StubBatches:
    """Seconds per ``--jobs`` choice, round by round; records the order of the calls."""

    def __init__(self, seconds: dict):
        self.seconds = {key: list(values) for key, values in seconds.items()}
        self.calls = []

    def __call__(self, folder, out, jobs):
        assert sorted(p.name for p in folder.iterdir()) == [f"h{i}.png" for i in range(3)]
        self.calls.append(jobs)
        return self.seconds[jobs].pop(0)


def test_fixed_choices():
    assert fixed_choices(1) == (1, 2) and fixed_choices(2) == (1, 2) and fixed_choices(16) == (1, 2, 16)


def test_report_names_the_best_fixed_choice_and_auto_within_noise():
    stub = StubBatches({"auto": [1.00, 1.04, 0.98], 1: [1.0, 1.1, 0.9], 2: [1.6, 1.5, 1.7], 4: [2.0, 2.2, 2.1]})
    notes = []
    report = time_bake_jobs((24, 16), 3, runs=3, cores=4, run_batch=stub, progress=notes.append)
    # interleaved: every round runs every choice once, starting one further along each time
    assert stub.calls == ["auto", 1, 2, 4, 1, 2, 4, "auto", 2, 4, "auto", 1]
    assert len(notes) == 12 and notes[0] == "bake normal 3 x 24x16 --jobs auto"
    assert (report["size"], report["files"], report["cores"], report["runs"]) == ("24x16", 3, 4, 3)
    assert [row["jobs"] for row in report["choices"]] == ["auto", 1, 2, 4]
    by_jobs = {row["jobs"]: row for row in report["choices"]}
    assert by_jobs[2]["wall"]["median_ms"] == pytest.approx(1600) and by_jobs[2]["wall"]["count"] == 3
    assert report["best_fixed"] == 1
    assert report["auto_vs_best"] == pytest.approx(1.00 / 1.0)
    assert by_jobs[4]["vs_best"] == pytest.approx(2.1) and by_jobs[1]["vs_best"] == pytest.approx(1.0)
    assert report["noise"] == pytest.approx((1.1 - 0.9) / 1.0)  # the best choice's own spread
    assert report["within_noise"] is True
    assert report["auto_plan"] == "1 process x 4 threads"  # tiny files: no worker pays its start-up
    assert "--jobs J" in report["command"]


def test_report_flags_an_auto_slower_than_the_best():
    stub = StubBatches({"auto": [1.3], 1: [1.5], 2: [1.0]})
    report = time_bake_jobs((24, 16), 3, runs=1, cores=2, run_batch=stub)
    assert report["best_fixed"] == 2 and report["auto_vs_best"] == pytest.approx(1.3)
    assert report["noise"] == NOISE_FLOOR and report["within_noise"] is False
    out = io.StringIO()
    print_jobs(Console(file=out, width=200), report)
    printed = out.getvalue()
    assert "auto (1 process x 2 threads)" in printed and "1.30x" in printed and "SLOWER than" in printed
    assert "the best fixed choice (--jobs 2): SLOWER" in printed


def test_suite_runs_the_part_and_counts_its_steps(monkeypatch):
    from bumpkit.bench.suite import SuitePlan, run_suite
    from bumpkit.commands.bench import print_report

    monkeypatch.setattr(bake_jobs, "run_bake_process", lambda folder, out, jobs: 0.5 if jobs == "auto" else 0.6)
    monkeypatch.setattr(bake_jobs, "fixed_choices", lambda cores: (1, 2))
    monkeypatch.setattr("bumpkit.bench.suite.fixed_choices", lambda cores: (1, 2))
    plan = SuitePlan(parts=("bake",), bake_sizes=((32, 16),), bake_methods=("central",), bake_runs=1,
                     png_bake_size=None, png16_read_size=None, jobs_size=(24, 16), jobs_files=3, jobs_runs=2)
    calls = []
    report = run_suite(plan, progress=calls.append)
    assert len(calls) == plan.steps() == 1 * (1 + 1) + 3 * 2
    jobs = report["bake"]["jobs"]
    assert jobs["best_fixed"] == 1 and jobs["auto_vs_best"] == pytest.approx(0.5 / 0.6) and jobs["within_noise"]
    out = io.StringIO()
    print_report(Console(file=out, width=200), report)
    assert "within noise of" in out.getvalue()


def test_quick_keeps_the_batch_and_runs_one_round():
    from bumpkit.bench.bake_jobs import JOBS_FILES, JOBS_SIZE
    from bumpkit.bench.suite import SuitePlan

    full, quick = SuitePlan(), SuitePlan().quick()
    assert (full.jobs_size, full.jobs_files, full.jobs_runs) == (JOBS_SIZE, JOBS_FILES, 3) == ((2048, 2048), 6, 3)
    assert (quick.jobs_size, quick.jobs_files, quick.jobs_runs) == (JOBS_SIZE, JOBS_FILES, 1)
