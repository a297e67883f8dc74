"""``bumpkit bench`` runs end to end and its report holds every figure with its baseline."""

import json

import pytest

from bumpkit.cli import main


@pytest.mark.gl
def test_bench_quick_render_report(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "--only", "render", "--quick", "--frames", "5", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["machine"]["cores"] >= 1
    assert report["gl"]["renderer"]
    sizes = [row["size"] for row in report["render"]]
    assert sizes == ["640x480", "1280x720"]
    for row in report["render"]:
        for technique in ("ggsample09", "ggsample09-bump"):
            for clock in ("gpu", "wall", "wall_readback"):
                t = row[technique][clock]
                assert t["count"] == 5
                assert 0 <= t["min_ms"] <= t["median_ms"] <= t["max_ms"]
            assert row[technique]["wall"]["median_ms"] > 0
        assert row["bump_vs_shipped_wall_ratio"] == pytest.approx(
            row["ggsample09-bump"]["wall"]["median_ms"] / row["ggsample09"]["wall"]["median_ms"])
    printed = capsys.readouterr().out
    assert "ggsample09-bump" in printed and "baseline" in printed


def test_bake_timing_has_reference_baseline():
    from bumpkit.bench.suite import time_bake

    row = time_bake((256, 128), runs=2, reference_runs=1)
    assert row["size"] == "256x128"
    assert row["fast_mpx_s"] > 0 and row["reference_mpx_s"] > 0
    assert row["speedup"] == pytest.approx(row["reference"]["median_ms"] / row["fast"]["median_ms"])
