"""``bumpkit explain``: the folder it writes (every file listed, every figure drawn), a
second run replacing its own files, and one-line errors before any file is written."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bumpkit.cli import main
from tests.core_only import CORE_ONLY

SMALL = ["--size", "96x72"]


def read_rgb(path):
    from bumpkit.io import read_image

    return np.round(read_image(path, channels=3) * 255).astype(np.uint8)


def assert_drawn(path):
    """A figure with content: several colours, and not one of them nearly everywhere."""
    rgb = read_rgb(path)
    colours, counts = np.unique(rgb.reshape(-1, 3), axis=0, return_counts=True)
    assert len(colours) > 8, f"{path.name}: {len(colours)} colours"
    assert counts.max() < 0.97 * counts.sum(), f"{path.name}: one colour covers {counts.max() / counts.sum():.1%}"


@pytest.mark.gl
def test_a_parallax_pixel_explained(tmp_path, capsys):
    out = tmp_path / "pom"
    assert main(["explain", "pom", "--pixel", "48,50", *SMALL, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "pom at 48,50" in text and "texels from the true intersection" in text
    data = json.loads((out / "explain.json").read_text())
    assert data["schema"] == "bumpkit-explain/1" and data["technique"] == "pom" and data["pixel"] == [48, 50]
    assert sorted(p.name for p in out.iterdir()) == sorted(data["files"])
    assert {"frame.png", "shading.png", "march.png", "heat-march.png", "heat-fetches.png", "heat-hit-error.png",
            "heat-shadow.png"} <= set(data["files"])
    for name in data["files"]:
        if name.endswith(".png"):
            assert_drawn(out / name)
    march = data["march"]
    assert march["samples"] and march["hit"]
    d = np.asarray(march["hit"]["uv"]) - march["truth"]["uv"]
    assert march["truth"]["hit_error_texels"] == pytest.approx(np.hypot(*(d * 512)), rel=1e-6)  # bricks: 512 x 512
    assert march["shadow"]["kind"] == "soft" and march["shadow"]["samples"]
    assert data["picture"]["terms_sum_difference_levels"] <= 2
    assert set(data["frame_maps"]) == {"march_samples", "shadow_samples", "fetches", "hit_error_texels"}
    # the frame is the picture bumpkit render draws, with the pixel ringed
    frame = read_rgb(out / "frame.png")
    assert frame.shape == (72, 96, 3)


@pytest.mark.gl
def test_a_second_run_replaces_the_folders_files_and_drops_stale_ones(tmp_path):
    out = tmp_path / "same"
    assert main(["explain", "relief", "--pixel", "48,50", *SMALL, "-o", str(out)]) == 0
    assert (out / "march.png").exists()
    (out / "notes.txt").write_text("mine")
    assert main(["explain", "normal-map", "--pixel", "48,36", *SMALL, "--no-heat-maps", "-o", str(out)]) == 0
    data = json.loads((out / "explain.json").read_text())
    assert data["technique"] == "normal-map" and data["march"] is None and "normal_map" in data["shading"]
    assert sorted(p.name for p in out.iterdir()) == sorted(data["files"] + ["notes.txt"])  # not ours: kept
    assert "march.png" not in data["files"] and "frame_maps" not in data


@pytest.mark.gl
@pytest.mark.parametrize("args, message", [
    (["pom", "--pixel", "500,10"], "pixel 500,10 is outside the 96x72 frame"),
    (["ggsample09-bump", "--pixel", "0,0"], "pixel 0,0 shows no surface of ggsample09-bump (background); it draws within"),
    (["phong", "--pixel", "40,40"], "technique phong has no explain output; explain one of:"),
    (["pom", "--pixel", "40,40", "--set", "layers=3"], "technique pom has no parameter 'layers'"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    # a --set the technique does not take is a usage error (2), as in render
    assert main(["explain", *args, *SMALL, "-o", str(out)]) == (2 if "--set" in args else 1)
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_an_unknown_preset_is_a_usage_error_as_in_render(tmp_path, capsys):
    """--preset is the scene option render's is (bumpkit.scenes.options): refused when parsed."""
    for argv in (["explain", "pom", "--pixel", "40,40", "-o", str(tmp_path / "never")], ["render"]):
        with pytest.raises(SystemExit) as info:
            main([*argv, "--preset", "nope"])
        assert info.value.code == 2 and "argument --preset: unknown preset 'nope'" in capsys.readouterr().err
    assert not (tmp_path / "never").exists()


def test_a_file_for_the_folder_and_a_malformed_pixel(tmp_path, capsys):
    target = tmp_path / "a-file"
    target.write_text("keep")
    assert main(["explain", "pom", "--pixel", "40,40", *SMALL, "-o", str(target)]) == 1
    assert "is a file, not a folder" in capsys.readouterr().err and target.read_text() == "keep"
    with pytest.raises(SystemExit) as info:
        main(["explain", "pom", "--pixel", "40", "-o", str(tmp_path / "x")])
    assert info.value.code == 2 and "is not X,Y" in capsys.readouterr().err




@pytest.mark.gl
def test_without_the_tracer_everything_but_the_true_intersection(tmp_path):
    """The core install (no numba): the march from the GPU still, a note instead of the truth."""
    import subprocess
    import sys

    out = tmp_path / "core"
    done = subprocess.run([sys.executable, "-c", CORE_ONLY, "explain", "relief", "--pixel", "48,50", *SMALL, "-o", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "the ray tracer needs numba (pip install 'bumpkit[atlas]')" in done.stdout
    data = json.loads((out / "explain.json").read_text())
    assert data["march"]["samples"] and data["march"]["truth"] is None
    assert "heat-hit-error.png" not in data["files"] and "heat-march.png" in data["files"]


@pytest.mark.gl
def test_a_scene_file_chooses_the_preset_and_parameters_and_is_never_written(tmp_path):
    scene = tmp_path / "deep.toml"
    text = 'preset = "relief"\n[params]\nheight_scale = 0.08\nheight_bias = -0.08\n'
    scene.write_text(text)
    out = tmp_path / "out"
    assert main(["explain", "pom", "--scene", str(scene), "--pixel", "48,50", *SMALL, "--no-heat-maps", "-o", str(out)]) == 0
    data = json.loads((out / "explain.json").read_text())
    assert data["params"]["height_scale"] == 0.08 and data["params"]["light_eye"] == [-3.0, 2.0, 1.0]  # relief's preset
    assert data["march"]["height_scale"] == pytest.approx(0.08) and data["march"]["height_bias"] == pytest.approx(-0.08)
    assert scene.read_text() == text
