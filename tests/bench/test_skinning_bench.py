"""The skinning entry of ``bumpkit bench``: the generated cylinder is skinned and moves as
its clip says, and the entry's ratios are its own medians' (bumpkit.bench.skinning)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.bench.skinning import (
    JOBS,
    RINGS,
    SEGMENTS,
    format_lines,
    rest_skinned_scene,
    skinned_cylinder_document,
    time_skinned_animation,
)


def test_the_cylinder_bends_with_its_clip(tmp_path):
    from bumpkit.mesh.gltf_write import write_gltf
    from bumpkit.mesh.load import load_model

    path = tmp_path / "cylinder.glb"
    document, blob = skinned_cylinder_document()
    write_gltf(path, document, [blob], source=path)
    rest, bent = (load_model(path, seconds=s).meshes[0][0] for s in (0.0, 1.0))
    assert rest.vertex_count == RINGS * SEGMENTS == 10_100
    bottom, top = rest.positions[:, 1] < 1e-6, rest.positions[:, 1] > 2 - 1e-6
    np.testing.assert_allclose(bent.positions[bottom], rest.positions[bottom], atol=1e-6)  # the root stays
    # joints 1 and 2 turn by 0.6 rad each about z: the top leans to -x
    assert bent.positions[top, 0].mean() < -0.5 and np.abs(rest.positions[top, 0].mean()) < 1e-6


def test_the_entry_reports_its_ratios(renderer):
    renderer.resize((64, 48))
    entry = time_skinned_animation(renderer, frames=2, warmup=0, rings=11, segments=10)
    assert entry["vertices"] == 110 and entry["size"] == "64x48"
    assert entry["posed_on"] == "vertex stage"
    assert set(entry["timings"]) == set(JOBS) == set(entry["ratios"])
    for job in JOBS:
        t = entry["timings"][job]
        assert t["count"] == 2 and 0 < t["min_ms"] <= t["median_ms"] <= t["max_ms"]
        assert 0 <= entry["pose_ms"][job] <= t["max_ms"]
        assert entry["ratios"][job] == pytest.approx(t["median_ms"] / entry["timings"]["turntable"]["median_ms"])
        assert entry["min_ratios"][job] == pytest.approx(t["min_ms"] / entry["timings"]["turntable"]["min_ms"])
    assert entry["animate_vs_preposed"] == pytest.approx(entry["timings"]["animate"]["median_ms"]
                                                         / entry["timings"]["preposed"]["median_ms"])
    lines = format_lines(entry)
    assert "(--animate posed in the vertex stage)" in lines[0] and len(lines) == 4 + len(JOBS)
    assert lines[2 + JOBS.index("animate")].split()[-2] == f"{entry['ratios']['animate']:.2f}x"
    assert lines[-1].startswith(f"  rest skinned / turntable: {entry['ratios']['rest_skinned']:.2f}x")


def test_the_rest_skinned_job_draws_the_turntables_picture_through_the_skin(renderer, tmp_path):
    """rest_skinned's ratio is the vertex stage's own cost only if it draws the same
    picture as the turntable, through the skin's program, with joints at identity."""
    from bumpkit import scenes
    from bumpkit.mesh.gltf_write import write_gltf
    from bumpkit.techniques.model import scene_defines

    path = tmp_path / "cylinder.glb"
    document, blob = skinned_cylinder_document(rings=11, segments=10)
    write_gltf(path, document, [blob], source=path)
    renderer.resize((64, 48))
    built = scenes.build(mesh=path, aspect=64 / 48)
    rest = rest_skinned_scene(built)
    assert "USE_SKINNING" in scene_defines(rest) and "USE_SKINNING" not in scene_defines(built.scene)
    np.testing.assert_allclose(rest.pose.joint_matrices, np.broadcast_to(np.eye(4), (3, 4, 4)), atol=1e-6)
    phase = built.scene.phase_at(0.4)
    skinned, static = (np.asarray(renderer.render(s, built.binding, phase)).astype(int) for s in (rest, built.scene))
    assert (static[..., 3] > 0).mean() > 0.05 and np.abs(skinned - static).max() <= 1
