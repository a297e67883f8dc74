"""The atlas on a tiny steep height field: the ground truth agrees with itself and with
the ray tracer, relief mapping beats bump mapping at a grazing angle, the files are
written and the JSON follows its schema."""

import json
from dataclasses import replace

import numpy as np
import pytest

from bumpkit.atlas import AtlasOptions, build_atlas, select, surface, validate, views, write_atlas
from bumpkit.atlas.build import TRUTH_TECHNIQUE, pareto_front
from bumpkit.atlas.metrics import compare, comparison_mask
from bumpkit.atlas.scenes import SceneSet
from bumpkit.bench.frame_timing import FramePlan
from bumpkit.cli import main

SIZE = (64, 48)
TINY_COST = FramePlan(frames=1, warmup=0, min_frames=1, budget_s=1e-3, readback=False)


def blocks(texels: int = 32, cell: int = 8, groove: int = 2):
    """Raised square blocks (h = 1, red) between grooves (h = 0, pale): steep everywhere."""
    k = np.arange(texels) % cell
    ground = (k[:, None] < groove) | (k[None, :] < groove)
    height = np.where(ground, 0.0, 1.0).astype(np.float32)
    color = np.empty((texels, texels, 4), np.float32)
    color[...] = (0.75, 0.2, 0.15, 1.0)
    color[ground] = (0.9, 0.9, 0.85, 1.0)
    return color, height


@pytest.fixture(scope="module")
def steep():
    color, height = blocks()
    return surface(color, height, 0.1, name="blocks")


@pytest.fixture
def atlas(renderer, steep):
    options = AtlasOptions(size=SIZE, cost_size=SIZE, cost=TINY_COST, entries=select(["normal-map", "relief"]))
    return build_atlas(renderer, steep, options)


def test_ground_truth_against_itself(renderer, steep):
    renderer.resize(SIZE)
    scene_set = SceneSet(steep)
    for view in views():
        scene = scene_set.scene(view, "truth")
        first = renderer.render(scene, TRUTH_TECHNIQUE, 0.0, scene_set.displacement(view))
        again = renderer.render(scene, TRUTH_TECHNIQUE, 0.0, scene_set.displacement(view))
        figures = compare(first, again, comparison_mask(first, again, view.mesh))
        assert figures["psnr_db"] is None and figures["rmse"] == 0.0  # infinite PSNR
        assert figures["ssim"] == pytest.approx(1.0)


def test_relief_beats_bump_mapping_at_a_grazing_angle(atlas):
    rows = {r["technique"]: r for r in atlas.report["entries"]}
    for mesh in ("plane", "sphere"):
        key = f"{mesh}-75"
        bump = next(v for v in rows["normal-map"]["views"] if v["view"] == key)
        relief = next(v for v in rows["relief"]["views"] if v["view"] == key)
        assert bump["psnr_db"] < relief["psnr_db"] - 3.0, (mesh, bump["psnr_db"], relief["psnr_db"])
    assert rows["normal-map"]["summary"]["rmse"] > rows["relief"]["summary"]["rmse"]


def test_truth_agrees_with_the_ray_tracer_on_the_plane(atlas):
    checks = atlas.report["truth"]["tracer_check"]
    assert [c["view"] for c in checks] == ["plane-0", "plane-45", "plane-75"]
    assert all(c["psnr_db"] is None or c["psnr_db"] > 30.0 for c in checks), checks


def test_report_numbers_are_consistent(atlas):
    report = atlas.report
    assert [v["key"] for v in report["views"]] == ["plane-0", "plane-45", "plane-75", "sphere-0", "sphere-45", "sphere-75"]
    for row in report["entries"]:
        figures = row["views"]
        pooled = np.sqrt(sum(f["rmse"] ** 2 * f["pixels"] for f in figures) / sum(f["pixels"] for f in figures))
        assert row["summary"]["rmse"] == pytest.approx(pooled)
        assert row["summary"]["ssim"] == pytest.approx(np.mean([f["ssim"] for f in figures]))
        assert row["summary"]["ms"] == pytest.approx(np.mean([f["ms"] for f in figures]))
        # normal mapping reads two maps per pixel; relief at least its 6 halvings more
        fetches = [f["fetches_per_pixel"] for f in figures]
        assert fetches == [2.0] * 6 if row["technique"] == "normal-map" else min(fetches) >= 2 + 1 + 6
        params = row["params"]
        if row["technique"] == "relief":
            assert params["plane"]["height_scale"] == 0.1 and params["plane"]["height_bias"] == -0.1
            assert params["plane"]["shadow"] == "off"
    front = pareto_front([(r["summary"]["ms"], r["summary"]["rmse"]) for r in report["entries"]])
    assert [r["summary"]["pareto"] for r in report["entries"]] == front
    triangles = report["truth"]["triangles"]
    assert triangles == {"plane": 2 * 64 * 64, "sphere": 2 * (4 * 2 * 32) * (2 * 2 * 32)}
    assert {s["technique"] for s in report["skipped"]} >= {"gouraud", "cutout", "ggsample09-bump"}


def test_each_mesh_has_its_own_summary_and_front_and_the_sphere_its_interior(atlas):
    rows = atlas.report["entries"]
    for mesh in ("plane", "sphere"):
        keys = [v["key"] for v in atlas.report["views"] if v["mesh"] == mesh]
        for row in rows:
            figures = [f for f in row["views"] if f["view"] in keys]
            summary = row["by_mesh"][mesh]
            assert summary["ms"] == pytest.approx(np.mean([f["ms"] for f in figures]))
            if mesh == "plane":
                pooled = np.sqrt(sum(f["rmse"] ** 2 * f["pixels"] for f in figures) / sum(f["pixels"] for f in figures))
            else:
                pooled = np.sqrt(sum(f["interior_rmse"] ** 2 * f["interior_pixels"] for f in figures)
                                 / sum(f["interior_pixels"] for f in figures))
                union = np.sqrt(sum(f["rmse"] ** 2 * f["pixels"] for f in figures) / sum(f["pixels"] for f in figures))
                assert summary["all_pixels_rmse"] == pytest.approx(union)
                assert all(f["interior_pixels"] < f["pixels"] and 0 <= f["silhouette_share"] < 1 for f in figures)
            assert summary["rmse"] == pytest.approx(pooled)
        front = pareto_front([(r["by_mesh"][mesh]["ms"], r["by_mesh"][mesh]["rmse"]) for r in rows])
        assert [r["by_mesh"][mesh]["pareto"] for r in rows] == front
    # bump mapping keeps the sphere round: its error there is mostly the silhouette
    bump = next(r for r in rows if r["technique"] == "normal-map")["by_mesh"]["sphere"]
    assert bump["all_pixels_rmse"] > bump["rmse"]


def test_files_are_written_and_the_json_follows_the_schema(atlas, tmp_path):
    from PIL import Image

    paths = write_atlas(atlas, tmp_path / "out", chart_backend="pillow")
    report = json.loads(paths["json"].read_text())
    assert validate(report) == []
    assert report["files"]["chart_backend"] == "pillow"
    assert json.loads(paths["schema"].read_text())["$id"] == report["schema"]
    sheet = Image.open(paths["contact_sheet"])
    assert sheet.width > 6 * SIZE[0] and sheet.height > 3 * SIZE[1]  # truth + 2 rows, 6 views
    assert Image.open(paths["chart"]).size == (2000, 640)  # plane and sphere side by side
    html = paths["html"].read_text()
    assert 'src="atlas.png"' in html and 'src="quality-vs-cost.png"' in html and "relief" in html
    broken = dict(report, entries=[dict(report["entries"][0], summary={})])
    assert any("missing required 'rmse'" in e for e in validate(broken))


def test_every_surface_technique_is_a_row_or_skipped_with_a_reason():
    from bumpkit.atlas.entries import ENTRIES, SURFACE_FAMILIES, skipped
    from bumpkit.techniques import CATALOGUE

    rows = {e.technique for e in ENTRIES}
    assert {n for n, t in CATALOGUE.items() if t.family in SURFACE_FAMILIES} <= rows
    left_out = {s["technique"] for s in skipped()}
    assert rows | left_out == set(CATALOGUE) and not rows & left_out
    assert all(s["reason"] for s in skipped())


@pytest.mark.gl
def test_atlas_command(tmp_path, capsys):
    out = tmp_path / "atlas"
    args = ["atlas", "-o", str(out), "--size", "64x48", "--cost-size", "64x48", "--texels", "16", "--quick",
            "--techniques", "phong,parallax", "--chart", "pillow"]
    assert main(args) == 0
    report = json.loads((out / "atlas.json").read_text())
    assert validate(report) == []
    assert [r["label"] for r in report["entries"]] == ["Phong, no surface detail (floor)", "parallax (v.z)",
                                                      "parallax (limited)"]
    assert report["settings"]["texels"] == "16x16" and report["settings"]["size"] == "64x48"
    printed = capsys.readouterr().out
    assert "parallax (limited)" in printed and "index.html" in printed


def test_atlas_command_errors(tmp_path, capsys):
    a_file = tmp_path / "taken"
    a_file.write_text("")
    assert main(["atlas", "-o", str(a_file), "--size", "64x48"]) == 1
    assert "it is a file, not a folder" in capsys.readouterr().err
    assert main(["atlas", "-o", str(tmp_path / "x"), "--techniques", "cutout"]) == 1
    assert "the atlas has no row 'cutout'" in capsys.readouterr().err
    assert main(["atlas", "-o", str(tmp_path / "y"), "--height", str(tmp_path / "missing.png")]) == 1
    assert "missing.png" in capsys.readouterr().err
    from bumpkit.io import write_png

    write_png(tmp_path / "wide.png", np.zeros((16, 32), np.uint8))
    assert main(["atlas", "-o", str(tmp_path / "z"), "--height", str(tmp_path / "wide.png")]) == 1
    err = capsys.readouterr().err
    assert "wide.png: 32x16 texels; the atlas needs a square height map" in err and len(err.strip().splitlines()) == 1


def test_every_row_draws_the_surface_in_every_view(renderer, steep):
    """No technique of the atlas comes out empty on a mesh (the LearnOpenGL baseline once
    discarded the whole sphere, whose uv repeats the map): each row covers at least half
    of what the truth covers in every view (grazing planes differ at their far edge)."""
    from bumpkit.atlas.entries import ENTRIES
    from bumpkit.atlas.metrics import covered

    renderer.resize(SIZE)
    scene_set = SceneSet(steep)
    for view in views():
        truth = covered(renderer.render(scene_set.scene(view, "truth"), TRUTH_TECHNIQUE, 0.0,
                                        scene_set.displacement(view)))
        for entry in ENTRIES:
            scene = scene_set.scene(view, entry.mesh_segments(view))
            image = covered(renderer.render(scene, entry.technique, 0.0, entry.resolve(scene_set, view)))
            shared = (image & truth).sum()
            assert shared >= 0.5 * truth.sum(), (entry.label, view.key, int(shared), int(truth.sum()))
