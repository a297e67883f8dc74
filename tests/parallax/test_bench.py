"""The parallax benchmark's report: every case timed, the baseline ratio computed from
the same rows."""

from __future__ import annotations

import pytest

from bumpkit.bench.parallax import cases, format_table, run_parallax_bench


def test_cases_cover_each_technique_and_layer_count():
    rows = cases((8, 32))
    techniques = {c.technique for c in rows}
    assert techniques == {"normal-map", "parallax", "steep-parallax", "pom", "pom-learnopengl", "relief", "displacement",
                          "displacement-vertex"}
    for n in (8, 32):
        at = [c for c in rows if c.layers == n]
        assert {c.label for c in at} >= {"baseline: LearnOpenGL POM", "POM (textureLod)", "relief (+6 binary)"}
        for c in at:
            if c.technique in ("pom", "pom-learnopengl", "steep-parallax"):
                assert c.params["pom_min_layers"] == c.params["pom_max_layers"] == n
            if c.technique == "relief":
                assert c.params["relief_linear_steps"] == n


def test_bench_report(renderer):
    report = run_parallax_bench(sizes=((32, 24),), layer_counts=(8,), frames=2, warmup=0, renderer=renderer)
    assert len(report["rows"]) == len(cases((8,)))
    for row in report["rows"]:
        for clock in ("wall", "cpu"):
            t = row[clock]
            assert t["count"] == 2 and 0 <= t["min_ms"] <= t["median_ms"] <= t["max_ms"]
        assert row["wall"]["median_ms"] > 0 and row["size"] == "32x24"
    assert report["ratio_clock"] == ("cpu" if report["gl"]["software"] else "wall")
    (ratio,) = report["pom_vs_baseline"]
    clock = report["ratio_clock"]
    pom = next(r for r in report["rows"] if r["label"] == "POM (textureLod)")
    base = next(r for r in report["rows"] if r["label"].startswith("baseline"))
    assert ratio["ratio"] == pytest.approx(pom[clock]["median_ms"] / base[clock]["median_ms"])
    text = format_table(report)
    assert "baseline: LearnOpenGL POM" in text and "wall, draw + glFinish" in text
