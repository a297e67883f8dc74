"""``bumpkit bench`` end to end: every part's documented keys, each figure with the
baseline measured in the same run and the ratio computed from the same rows."""

import json
import os
import sys
from pathlib import Path

import pytest

from bumpkit.bench.suite import PARTS, SuitePlan, run_suite
from bumpkit.cli import main

CLOCKS = ("gpu", "wall", "cpu", "wall_readback")


def _check_timing(t, most):
    assert 1 <= t["count"] <= most
    assert 0 <= t["min_ms"] <= t["median_ms"] <= t["max_ms"]


@pytest.mark.gl
def test_bench_render_part_report(tmp_path, capsys):
    out = tmp_path / "bench.json"
    args = ["bench", "--only", "render", "--quick", "--frames", "4", "--sizes", "48x36,64x48",
            "--techniques", "normal-map,relief", "--json", str(out)]
    assert main(args) == 0
    report = json.loads(out.read_text())
    assert report["parts"] == ["render"] and report["machine"]["cores"] >= 1
    gl, render = report["gl"], report["render"]
    assert gl["renderer"] and gl["trusted_clock"] == ("wall" if gl["software"] else "gpu")
    assert render["baseline"] == "phong" and render["trusted_clock"] == gl["trusted_clock"]
    assert [s["size"] for s in render["sizes"]] == ["48x36", "64x48"]
    rows = render["rows"]
    assert [(r["size"], r["technique"]) for r in rows] == [
        (s, t) for s in ("48x36", "64x48") for t in ("phong", "normal-map", "relief")]
    for row in rows:
        for clock in CLOCKS:
            _check_timing(row["clocks"][clock], 4)
        assert row["ms"] == row["clocks"][render["trusted_clock"]]["median_ms"] > 0
        base = next(r for r in rows if r["size"] == row["size"] and r["technique"] == "phong")
        assert row["baseline_ms"] == base["ms"]
        assert row["vs_baseline"] == pytest.approx(row["ms"] / base["ms"])
        assert row["fetches"]["pixels"] > 0
    by_name = {r["technique"]: r["fetches"] for r in rows if r["size"] == "64x48"}
    # phong samples the colour map once, normal mapping adds the normal map
    assert by_name["phong"]["per_pixel_mean"] == by_name["phong"]["per_pixel_max"] == 1
    assert by_name["normal-map"]["per_pixel_mean"] == by_name["normal-map"]["per_pixel_max"] == 2
    # relief's defaults: 1 + up to 32 linear + 6 binary + colour + normal + up to 1 + 16 shadow lookups
    assert 2 + 1 + 6 < by_name["relief"]["per_pixel_mean"] <= by_name["relief"]["per_pixel_max"] <= 58
    printed = capsys.readouterr().out
    assert "baseline" in printed and "relief" in printed and "fetches/px" in printed
    assert f"ms ({render['trusted_clock']})" in printed


def test_bench_rejects_unknown_technique(capsys):
    assert main(["bench", "--only", "render", "--techniques", "no-such"]) == 1
    assert "unknown technique 'no-such'" in capsys.readouterr().err


def test_bake_part_has_reference_baselines():
    calls = []
    plan = SuitePlan(parts=("bake",), bake_sizes=((64, 32), (32, 16)), bake_methods=("central", "sobel"), bake_runs=2,
                     png_bake_size=(96, 64), png16_read_size=(40, 24), png_runs=2, jobs_size=None)
    report = run_suite(plan, progress=calls.append)
    assert len(calls) == plan.steps() == 2 * (2 + 1) + 2 + 1 and "jobs" not in report["bake"]
    bake = report["bake"]
    assert bake["baseline"] == "numpy reference"
    assert [(r["method"], r["size"]) for r in bake["methods"]] == [
        ("central", "64x32"), ("sobel", "64x32"), ("central", "32x16"), ("sobel", "32x16")]
    for row in bake["methods"] + bake["ggsample09"]:
        assert row["fast_mpx_s"] > 0 and row["reference_mpx_s"] > 0
        assert row["speedup"] == pytest.approx(row["reference"]["median_ms"] / row["fast"]["median_ms"])
    assert [r["size"] for r in bake["ggsample09"]] == ["64x32", "32x16"]
    png = bake["png"]
    assert png["size"] == "96x64" and set(png["whole"]) == {"fast", "small", "earlier"}
    assert set(png["encode"]) == {"fast", "small", "earlier", "pillow-1"} and png["whole"]["fast"]["count"] == 2
    assert png["bytes"]["small"] <= png["bytes"]["fast"]
    for name, share in png["encode_share"].items():
        assert share == pytest.approx(png["encode"][name]["median_ms"] / png["whole"][name]["median_ms"])
    assert png["speedup"] == pytest.approx(png["whole"]["earlier"]["median_ms"] / png["whole"]["fast"]["median_ms"])
    read = bake["png16_read"]
    assert read["size"] == "40x24" and read["reference"]["count"] == 1
    if read["fast"] is not None:
        assert read["speedup"] == pytest.approx(read["reference"]["median_ms"] / read["fast"]["median_ms"])


def test_tangent_part_rows():
    calls = []
    plan = SuitePlan(parts=("tangents",), tangent_sizes=(200, 800), tangent_runs=1)
    report = run_suite(plan, progress=calls.append)
    assert len(calls) == plan.steps() == 2
    rows = report["tangents"]["rows"]
    assert len(rows) == 2 and rows[0]["triangles"] < rows[1]["triangles"]
    for row in rows:
        _check_timing(row["timing"], 1)
        assert row["mtriangles_per_s"] == pytest.approx(row["triangles"] / 1e6 / (row["timing"]["median_ms"] / 1000))
    assert "gl" not in report


@pytest.mark.gl
def test_parallax_part_ratio_to_its_baseline(renderer):
    calls = []
    plan = SuitePlan(parts=("parallax",), render_sizes=((32, 24),), parallax_layers=(8,), parallax_frames=1,
                     parallax_warmup=0)
    report = run_suite(plan, progress=lambda msg, steps=1: calls.append(steps), renderer=renderer)
    assert calls  # run_parallax_bench reports its own steps
    (ratio,) = report["parallax"]["pom_vs_baseline"]
    assert ratio["layers"] == 8 and ratio["ratio"] == pytest.approx(ratio["pom_ms"] / ratio["baseline_ms"])


@pytest.mark.gl
def test_render_part_steps_add_up(renderer):
    from bumpkit.bench.frame_timing import FramePlan

    steps = []
    plan = SuitePlan(parts=("render",), render_sizes=((32, 24),), techniques=("normal-map",),
                     frames=FramePlan(frames=3, warmup=0, min_frames=1, budget_s=1e-6))
    report = run_suite(plan, progress=lambda msg, steps_=1, **kw: steps.append(kw.get("steps", steps_)), renderer=renderer)
    # the budget is spent after the first round: one frame each, the skipped rounds still count as steps
    assert sum(steps) == plan.steps() == 2 * 3 + 2
    assert all(r["clocks"]["wall"]["count"] == 1 for r in report["render"]["rows"])


def test_plan_parts_are_checked():
    with pytest.raises(ValueError, match="benchmark parts"):
        SuitePlan(parts=("render", "nonsense"))
    quick = SuitePlan().quick()
    assert quick.render_sizes == ((640, 480), (1280, 720)) and set(quick.parts) == set(PARTS)
    assert quick.frames.frames <= 15 and quick.parallax_layers == (8, 32)


def test_time_bake_has_reference_baseline():
    from bumpkit.bench.suite import time_bake

    row = time_bake((256, 128), runs=2, reference_runs=1)
    assert row["size"] == "256x128"
    assert row["fast_mpx_s"] > 0 and row["reference_mpx_s"] > 0
    assert row["speedup"] == pytest.approx(row["reference"]["median_ms"] / row["fast"]["median_ms"])


def test_startup_part_times_whole_processes_against_their_floors(monkeypatch):
    import shlex

    from bumpkit.bench.startup import ORIGINAL_ENV, time_startup

    # a stand-in for the original program: writes a "first frame" to the file it is given
    original = shlex.join([sys.executable, "-c", "import sys; open(sys.argv[1], 'wb').write(b'frame')"])
    monkeypatch.setenv(ORIGINAL_ENV, original)
    rows = time_startup(runs=1, watch_saves=1)["rows"]
    cases = [(row["case"], row.get("floor")) for row in rows]
    assert cases == [("bumpkit --help", "python -c 'import numpy'"),
                     ("render --preset ggsample09-bump", "numpy + moderngl + an EGL context"),
                     ("homework run", "numpy + moderngl + an EGL context"),
                     ("homework run", "original ggsample09, first frame to PNG"),
                     ("first bake normal 1024x1024", None),
                     ("check --watch: save -> verdict", None),
                     ("check --watch: save -> heat map written", None)]
    for row in rows:
        assert row["seconds"] > 0 and row["min_s"] <= row["seconds"] <= row["max_s"]
        if "floor_seconds" in row:
            assert row["vs_floor"] == pytest.approx(row["seconds"] / row["floor_seconds"])
    targets = {(row["case"], row.get("floor")): row.get("target") for row in rows}
    assert targets[("homework run", "original ggsample09, first frame to PNG")] == "<= 2x floor"
    assert targets[("check --watch: save -> verdict", None)] == "<= 0.3 s"
    assert rows[5]["seconds"] <= rows[6]["seconds"]  # the verdict comes before the heat map


def test_startup_without_the_original_says_so_and_a_silent_original_is_an_error(monkeypatch, tmp_path):
    import io
    import shlex

    from rich.console import Console

    from bumpkit.bench import startup
    from bumpkit.commands.bench import _startup_table

    monkeypatch.delenv(startup.ORIGINAL_ENV, raising=False)
    assert startup.original_command() is None
    assert startup.original_command("prog --flag") == ["prog", "--flag"]
    silent = shlex.join([sys.executable, "-c", "pass"])
    with pytest.raises(RuntimeError, match="without writing its first frame"):
        startup._time_original(startup.original_command(silent), tmp_path, dict(os.environ))
    shown = io.StringIO()
    _startup_table(Console(file=shown, width=200), {"rows": [
        {"case": "homework run", "floor": "original ggsample09: not present", "target": "<= 2x floor"}]})
    assert "original ggsample09: not present" in shown.getvalue()


def test_gpu_report_writes_json_and_a_markdown_table(tmp_path, capsys):
    import json

    from bumpkit.cli import main

    out = tmp_path / "gpu"
    assert main(["bench", "--gpu-report", str(out), "--quick", "--frames", "3", "--techniques", "normal-map",
                 "--sizes", "64x48,96x72"]) == 0
    report = json.loads((out / "bumpkit-gpu-report.json").read_text())
    assert report["parts"] == ["render"] and {r["size"] for r in report["render"]["rows"]} == {"64x48", "96x72"}
    from bumpkit.bench.gpu_report import MARKDOWN_FILE

    table = (out / MARKDOWN_FILE).read_text()
    assert report["gl"]["renderer"] in table and "bumpkit bench --gpu-report" in table
    rows = [line for line in table.splitlines() if line.startswith("| `")]
    assert [r.split("|")[1].strip() for r in rows] == ["`phong`", "`normal-map`"]
    assert all(len(r.split("|")) == 2 + 2 + 3 * 2 for r in rows)  # two edge bars, name, section, 3 per size


def test_gpu_report_defaults_to_1080p_and_4k():
    from types import SimpleNamespace

    from bumpkit.bench.gpu_report import GPU_SIZES
    from bumpkit.commands.bench import plan_from_args

    args = SimpleNamespace(quick=True, frames=3, only=None, sizes=None, techniques=None, gpu_report=Path("x"))
    plan = plan_from_args(args)
    assert plan.parts == ("render",) and plan.render_sizes == GPU_SIZES == ((1920, 1080), (3840, 2160))
