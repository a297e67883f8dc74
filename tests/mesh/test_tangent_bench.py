"""The tangent benchmark reports what it measured, per mesh size."""

from bumpkit.bench.tangents import TARGET_MS, time_tangents, torus_for


def test_torus_sizes():
    for size in (2_000, 100_000, 1_000_000):
        assert abs(torus_for(size).triangle_count - size) / size < 0.02


def test_report_rows():
    rows = time_tangents((2_000, 8_000), runs=2, warmup=0)
    assert [r["triangles"] for r in rows] == [torus_for(2_000).triangle_count, torus_for(8_000).triangle_count]
    for row in rows:
        timing = row["timing"]
        assert timing["count"] == 2 and 0 < timing["min_ms"] <= timing["median_ms"] <= timing["max_ms"]
        assert row["vertices_out"] == row["vertices_in"]  # a torus needs no split
        assert row["mtriangles_per_s"] > 0 and "target_ms" not in row
    assert TARGET_MS == {1_000_000: 2000.0}
