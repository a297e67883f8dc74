"""The quality-against-cost chart: the same points from either backend, labels apart,
and the schema file shipped with the package."""

import tomllib
from pathlib import Path

import numpy as np
import pytest

from bumpkit.atlas.chart import FRONT, TRUTH, draw_pillow, points_of, spread_labels, write_chart

ROOT = Path(__file__).resolve().parents[2]


def _report():
    def row(label, plane, sphere):
        return {"label": label, "by_mesh": {"plane": dict(zip(("ms", "rmse", "pareto"), plane)),
                                            "sphere": dict(zip(("ms", "rmse", "pareto"), sphere))}}

    views = [{"key": f"{m}-{a}", "mesh": m} for m in ("plane", "sphere") for a in ("0", "45", "75")]
    return {
        "settings": {"material": "blocks", "height_scale": 0.1, "cost_size": "64x48", "clock": "wall"},
        "gl": {"renderer": "test"}, "views": views,
        "entries": [row("cheap", (1.0, 30.0, True), (1.5, 8.0, True)), row("middling", (3.0, 32.0, False), (3.5, 9.0, False)),
                    row("good", (10.0, 5.0, True), (12.0, 2.0, True))],
        "truth": {"ms": 100.0, "view_ms": {v["key"]: (100.0 if v["mesh"] == "plane" else 200.0) for v in views}},
    }


def test_points_carry_each_meshs_figures():
    rows, truth = points_of(_report(), "plane")
    assert [(p.label, p.ms, p.error, p.pareto) for p in rows] == [
        ("cheap", 1.0, 30.0, True), ("middling", 3.0, 32.0, False), ("good", 10.0, 5.0, True)]
    assert (truth.ms, truth.error) == (100.0, 0.0)
    rows, truth = points_of(_report(), "sphere")
    assert [p.error for p in rows] == [8.0, 9.0, 2.0] and truth.ms == 200.0


def test_pillow_chart_has_a_panel_per_mesh_with_front_and_truth():
    image = draw_pillow(_report())
    assert image.shape == (640, 2000, 3)
    for panel in (image[:, :1000], image[:, 1000:]):
        pixels = panel.reshape(-1, 3)
        assert (pixels == FRONT).all(axis=1).sum() > 100  # the front's markers and staircase
        assert (pixels == TRUTH).all(axis=1).sum() > 50   # the ground truth's diamond


def test_labels_are_spread_apart():
    anchors = [(0.0, 100.0), (5.0, 101.0), (10.0, 102.0), (300.0, 100.0)]
    offsets = spread_labels(anchors, [80.0] * 4, 12.0)
    boxes = [(x, y + d - 6, x + 80, y + d + 6) for (x, y), d in zip(anchors, offsets)]
    for i in range(4):
        for j in range(i + 1, 4):
            a, b = boxes[i], boxes[j]
            assert not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]), (i, j)
    assert offsets[3] == 0.0  # far from the others: not moved


def test_chart_backends(tmp_path):
    from PIL import Image

    assert write_chart(_report(), tmp_path / "p.png", "pillow") == "pillow"
    assert Image.open(tmp_path / "p.png").size == (2000, 640)
    with pytest.raises(ValueError, match="backend"):
        write_chart(_report(), tmp_path / "x.png", "svg")
    pytest.importorskip("matplotlib")
    assert write_chart(_report(), tmp_path / "m.png", "matplotlib") == "matplotlib"
    image = np.asarray(Image.open(tmp_path / "m.png").convert("RGB"))
    assert image.shape == (640, 2000, 3)
    for panel in (image[:, :1000], image[:, 1000:]):
        assert (panel.reshape(-1, 3) == FRONT).all(axis=1).sum() > 20


def test_schema_file_is_package_data():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["bumpkit"]
    package = ROOT / "src" / "bumpkit"
    assert package / "atlas" / "atlas.schema.json" in {p for pattern in patterns for p in package.glob(pattern)}
    assert "matplotlib>=3.7" in config["project"]["optional-dependencies"]["atlas"]  # the chart; numba for the tracer
