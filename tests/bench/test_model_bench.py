"""``bumpkit bench --only model``: the pbr + IBL vs Blinn-Phong ratio from the same rows, the
model as the issue sizes it, and an IBL cache hit that is checked rather than assumed."""

import json

import pytest

from bumpkit.bench.model_shading import JOBS, bench_model_document, time_ibl_prefilter
from bumpkit.cli import main


@pytest.mark.gl
def test_model_part_runs_quick_and_reports_the_ratio(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "--only", "model", "--quick", "--frames", "3", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["parts"] == ["model"]
    model = report["model"]
    assert model["size"] == "1280x720" and model["triangles"] == 100_000
    assert model["clock"] == report["gl"]["trusted_clock"]
    for job in JOBS:
        timing = model["timings"][job][model["clock"]]
        assert 1 <= timing["count"] <= 3 and 0 < timing["min_ms"] <= timing["median_ms"] <= timing["max_ms"]
    assert model["pbr_ms"] == model["timings"]["pbr"][model["clock"]]["median_ms"]
    assert model["blinn_phong_ms"] == model["timings"]["blinn-phong"][model["clock"]]["median_ms"]
    assert model["ratio"] == pytest.approx(model["pbr_ms"] / model["blinn_phong_ms"])
    ibl = model["ibl"]
    assert ibl["environment"].startswith("1024x512")
    assert ibl["cache_hit"] is True
    assert ibl["first_s"] > 0 and ibl["second_s"] > 0
    assert ibl["speedup"] == pytest.approx(ibl["first_s"] / ibl["second_s"])
    whole = model["whole_process"]  # --quick: the torus stands in for the models (tests/bench/test_model_peer.py)
    assert whole["size"] == "480x480" and whole["runs"] == 1 and [r["bumpkit"]["runs"] for r in whole["rows"]] == [1]
    printed = capsys.readouterr().out
    assert "pbr + IBL / blinn-phong" in printed and "disk cache hit" in printed
    assert "render --mesh, whole process at 480x480" in printed


def test_ibl_cache_hit_is_measured_not_assumed(monkeypatch):
    import bumpkit.cache

    assert time_ibl_prefilter(64)["cache_hit"] is True
    monkeypatch.setattr(bumpkit.cache, "cache_dir", lambda: None)  # nothing stored: both runs compute
    assert time_ibl_prefilter(64)["cache_hit"] is False


def test_the_bench_model_is_a_normal_mapped_pbr_torus(tmp_path):
    from bumpkit.mesh.load import load_model
    from bumpkit.mesh.gltf_write import write_gltf

    document, blob = bench_model_document((25, 20), map_side=32)
    path = tmp_path / "torus.glb"
    write_gltf(path, document, [blob], source=path)
    model = load_model(path)
    (mesh, index), = model.meshes
    material = model.materials[index]
    assert mesh.triangle_count == 2 * 25 * 20
    assert material.lighting == "pbr" and material.normal_texture is not None
    assert material.normal_texture.image.shape[:2] == (32, 32)
    assert (material.metallic, material.roughness) == (1.0, pytest.approx(0.35))
