"""``--lighting`` (``--set lighting=...``): glTF models are drawn with glTF's BRDF unless
told otherwise, presets with the lecture's Blinn-Phong; the shorthand, ``--set``, a scene
file's [params] and the API all pick the same programs."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import main
from tests.render.model_files import write_torus


def render(capsys, tmp_path, *args, name="out.png"):
    out = tmp_path / name
    code = main([str(a) for a in ("render", *args, "--size", "64x48", "-o", out)])
    _, err = capsys.readouterr()
    assert code == 0, err
    return np.asarray(Image.open(out)).astype(int)


@pytest.fixture
def torus(tmp_path):
    return write_torus(tmp_path / "torus.glb", metallic=0.0, roughness=0.4)


def test_a_gltf_model_is_lit_by_its_own_brdf_by_default(capsys, tmp_path, torus):
    default = render(capsys, tmp_path, "--mesh", torus, name="default.png")
    pbr = render(capsys, tmp_path, "--mesh", torus, "--lighting", "pbr", name="pbr.png")
    lecture = render(capsys, tmp_path, "--mesh", torus, "--lighting", "blinn-phong", name="bp.png")
    set_form = render(capsys, tmp_path, "--mesh", torus, "--set", "lighting=blinn-phong", name="set.png")
    np.testing.assert_array_equal(default, pbr)
    np.testing.assert_array_equal(lecture, set_form)
    assert (np.abs(default - lecture).max(axis=-1) > 8).mean() > 0.05


def test_presets_keep_the_lecture_core_and_switch_with_one_flag(capsys, tmp_path):
    default = render(capsys, tmp_path, "--preset", "normal-map", name="default.png")
    lecture = render(capsys, tmp_path, "--preset", "normal-map", "--lighting", "blinn-phong", name="bp.png")
    pbr = render(capsys, tmp_path, "--preset", "normal-map", "--lighting", "pbr", name="pbr.png")
    scene = tmp_path / "scene.toml"
    scene.write_text('preset = "normal-map"\n[params]\nlighting = "pbr"\n')
    from_file = render(capsys, tmp_path, "--scene", scene, name="file.png")
    np.testing.assert_array_equal(default, lecture)
    np.testing.assert_array_equal(pbr, from_file)
    assert (np.abs(pbr - lecture).max(axis=-1) > 8).mean() > 0.05


def test_the_api_takes_the_choice_as_a_parameter(renderer):
    from bumpkit.presets import build_preset_scene

    scene = build_preset_scene("normal-map")
    renderer.resize((64, 48))
    lecture = renderer.render(scene, "normal-map", 0.0, {"lighting": "blinn-phong"})
    pbr = renderer.render(scene, "normal-map", 0.0, {"lighting": "pbr"})
    assert (np.abs(pbr.astype(int) - lecture).max(axis=-1) > 8).mean() > 0.05


def test_an_unknown_core_is_a_one_line_error(capsys, tmp_path):
    code = main(["render", "--preset", "normal-map", "--set", "lighting=phong", "-o", str(tmp_path / "x.png")])
    _, err = capsys.readouterr()
    assert code != 0 and "lighting='phong'" in err and "blinn-phong, pbr" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.png").exists()
