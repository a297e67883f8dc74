"""The parallax benchmark's report: every case timed, the baseline ratio computed from
the same rows."""

from __future__ import annotations

import pytest

from bumpkit.bench.parallax import ADAPTIVE, ANGLES, TARGETS, cases, format_table, ratio_cases, run_parallax_bench, targets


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


def test_ratio_cases_pair_the_baseline_with_pom_at_each_angle_and_layer_setting():
    rows = ratio_cases((8, 32, 64))
    assert {c.angle for c in rows} == set(ANGLES) == {0.0, 45.0, 60.0}
    for angle in ANGLES:
        for layers in (ADAPTIVE, 8, 32):  # 64 is beyond the tutorial's range
            at = {c.label: c for c in rows if c.angle == angle and c.layers == layers}
            assert set(at) == {"baseline: LearnOpenGL POM", "POM (textureLod)", "POM + soft shadows (16 steps)"}
            lo, hi = (8.0, 32.0) if layers == ADAPTIVE else (float(layers),) * 2
            for c in at.values():
                assert (c.params["pom_min_layers"], c.params["pom_max_layers"]) == (lo, hi)
            assert at["POM (textureLod)"].params["shadow"] == "off" and at["POM + soft shadows (16 steps)"].params["shadow"] == "soft"
    assert not [c for c in rows if c.layers == 64]


def test_bench_report(renderer):
    report = run_parallax_bench(sizes=((32, 24),), layer_counts=(8,), frames=3, warmup=0, renderer=renderer)
    assert len(report["rows"]) == len(cases((8,))) + len(ratio_cases((8,)))
    for row in report["rows"]:
        for clock in ("wall", "cpu"):
            t = row[clock]
            assert t["count"] == 3 and 0 <= t["min_ms"] <= t["median_ms"] <= t["max_ms"]
        assert row["wall"]["median_ms"] > 0 and row["size"] == "32x24"
    assert report["ratio_clock"] == ("cpu" if report["gl"]["software"] else "wall")
    (ratio,) = report["pom_vs_baseline"]
    clock = report["ratio_clock"]
    family = [r for r in report["rows"] if r["part"] == "family"]
    pom = next(r for r in family if r["label"] == "POM (textureLod)")
    base = next(r for r in family if r["label"].startswith("baseline"))
    assert ratio["ratio"] == pytest.approx(pom[clock]["median_ms"] / base[clock]["median_ms"])
    # per-round ratios: round k of pom over round k of the baseline, the median of those
    assert len(report["ratios"]) == len(ANGLES) * 2  # adaptive and L = 8 at each angle
    for r in report["ratios"]:
        at = {row["label"]: row["samples_ms"][clock] for row in report["rows"]
              if row["part"] == "ratio" and (row["angle"], row["layers"]) == (r["angle"], r["layers"])}
        per_round = sorted(a / b for a, b in zip(at["POM (textureLod)"], at["baseline: LearnOpenGL POM"]))
        assert r["pom_vs_baseline"]["median"] == pytest.approx(per_round[1]) and r["pom_vs_baseline"]["rounds"] == 3
        assert r["pom_vs_baseline"]["min"] == pytest.approx(per_round[0])
        soft = sorted(a / b for a, b in zip(at["POM + soft shadows (16 steps)"], at["POM (textureLod)"]))
        assert r["soft_vs_pom"]["median"] == pytest.approx(soft[1])
    text = format_table(report)
    assert "baseline: LearnOpenGL POM" in text and "wall, draw + glFinish" in text and "soft / pom" in text
    # the targets: the largest median of each ratio against its limit, and where it is
    for name, limit in TARGETS.items():
        target = report["targets"][name]
        worst = max(r[name]["median"] for r in report["ratios"])
        assert target["limit"] == limit and target["max"] == pytest.approx(worst)
        assert target["met"] == (worst <= limit)
        assert f"<= {limit:.1f}x in every case: {'yes' if target['met'] else 'NO'}" in text


def test_targets_name_the_case_that_misses():
    case = {"size": "640x480", "angle": 45.0, "layers": 8}
    rows = [{**case, "pom_vs_baseline": {"median": 0.9}, "soft_vs_pom": {"median": 1.2}},
            {**case, "layers": 16, "pom_vs_baseline": {"median": 1.05}, "soft_vs_pom": {"median": 1.7}}]
    got = targets(rows)
    assert got["pom_vs_baseline"] == {"limit": 1.0, "max": 1.05, "at": "640x480, 45 deg, L=16", "met": False}
    assert got["soft_vs_pom"]["met"] is False and targets(rows[:1])["soft_vs_pom"]["met"] is True
    assert targets([])["pom_vs_baseline"]["met"] is None
