"""The accuracy report: every technique against the ray-traced ground truth, and the
``bumpkit accuracy`` command around it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bumpkit.analysis.accuracy import entries, format_report, measure
from bumpkit.analysis.reference import reference_image
from bumpkit.analysis.scenes import accuracy_scene
from bumpkit.analysis import HeightField
from bumpkit.cli import main
from bumpkit.render.uniforms import technique_uniforms
from bumpkit.render.scene import SurfaceMaps
from bumpkit.techniques import get_technique


@pytest.fixture(scope="module")
def small_bricks():
    from bumpkit.assets.bricks import bricks

    m = bricks(width=128, height=128)
    return SurfaceMaps(color=m.color, height=m.height, name="bricks-128", color_wrap="repeat")


@pytest.mark.parametrize("degrees", [0.0, 50.0])
def test_reference_shading_is_the_renderers(renderer, small_bricks, degrees):
    """With a flat height field the reference and normal mapping are the same picture:
    only filtering differences remain (the GPU weighs texels with 8-bit fractions, which
    the specular power amplifies at a few sharp mortar edges)."""
    renderer.resize((96, 72))
    scene = accuracy_scene(small_bricks, degrees)
    params = {}
    uniforms = technique_uniforms(get_technique("normal-map"), scene, params)
    ref = reference_image(scene, (96, 72), HeightField(small_bricks.height, 0.0, 0.0), uniforms)
    image = renderer.render(scene, "normal-map", 0.0, params)
    covered = ref.view.covered
    assert np.array_equal(covered, image[..., 3] > 0)
    difference = np.abs(image[..., :3].astype(int) - ref.image[..., :3])[covered]
    assert np.mean(difference.max(axis=-1) <= 3) > 0.995 and difference.mean() < 0.5


def test_accuracy_ranks_the_techniques(renderer, small_bricks):
    renderer.resize((96, 72))
    report = measure(renderer, small_bricks, angles=(0.0, 60.0), height_scale=0.05)
    rows = {(r["angle"], r["label"]): r for r in report["rows"]}
    assert len(report["rows"]) == 2 * len(entries(0.05, -0.05))
    mean = {key: r["hit_error_texels"]["mean"] for key, r in rows.items()}
    grazing = {label: mean[(60.0, label)] for _, label in rows}
    for label in ("POM", "relief", "displacement (vertex, 256 x 256)"):
        assert grazing[label] < 0.6
        assert grazing[label] < grazing["parallax (v.z)"] / 3 < grazing["bump (normal map)"] / 3
    # equal layer counts: bumpkit's POM beats the LearnOpenGL baseline
    assert grazing["POM"] < grazing["baseline: LearnOpenGL POM"]
    assert rows[(60.0, "POM")]["psnr_db"] > rows[(60.0, "baseline: LearnOpenGL POM")]["psnr_db"]
    assert rows[(60.0, "POM")]["psnr_db"] > rows[(60.0, "bump (normal map)")]["psnr_db"] + 5
    for angle in (0.0, 60.0):
        for label in ("steep parallax", "POM", "relief"):
            assert rows[(angle, label)]["psnr_shadowed_db"] > 20
    text = format_report(report)
    assert "baseline: LearnOpenGL POM" in text and "PSNR" in text


def test_accuracy_command(tmp_path, capsys):
    out = tmp_path / "accuracy.json"
    assert main(["accuracy", "--size", "48x36", "--angles", "0,50", "--layers", "4,16", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["size"] == "48x36" and report["angles"] == [0.0, 50.0] and report["layers"] == [4, 16]
    assert {r["technique"] for r in report["rows"]} >= {"parallax", "pom", "relief", "displacement", "pom-learnopengl"}
    assert "hit mean" in capsys.readouterr().out


def test_accuracy_command_rejects_bad_input(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["accuracy", "--angles", "0,95"])
    assert "0..85" in capsys.readouterr().err
    missing = tmp_path / "none.png"
    assert main(["accuracy", "--height", str(missing), "--json", str(tmp_path / "a.json")]) != 0
    err = capsys.readouterr().err
    assert err.startswith("bumpkit: ") and "none.png" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "a.json").exists()
