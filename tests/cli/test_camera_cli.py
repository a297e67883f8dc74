"""``--view``, ``--distance``, ``--fov``, ``--camera`` on ``bumpkit render``, and the warning
when nothing covers the picture."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import main
from tests.render.test_framing import camera_model, horizontal_plane


def run(capsys, *args):
    try:
        code = main([str(a) for a in args])
    except SystemExit as exit:  # argparse's own errors: usage and one line, status 2
        code = exit.code
    out, err = capsys.readouterr()
    return code, out, err


def render(capsys, tmp_path, *args, name="out.png"):
    out = tmp_path / name
    code, _, err = run(capsys, "render", "--size", "64x48", "-o", out, *args)
    assert code == 0, err
    return np.asarray(Image.open(out)), err


def covered(image) -> float:
    return float((image[..., 3] > 0).mean())


def test_views_of_a_plane_and_the_warning_from_below(capsys, tmp_path):
    plane = horizontal_plane(tmp_path)
    above, err = render(capsys, tmp_path, "--mesh", plane, name="above.png")
    assert covered(above) > 0.1 and "warning" not in err
    top, _ = render(capsys, tmp_path, "--mesh", plane, "--view", "0,90", name="top.png")
    assert covered(top) > covered(above)  # seen straight down it is a square filling the frame's height
    below, err = render(capsys, tmp_path, "--mesh", plane, "--view", "0,-30", name="below.png")
    assert covered(below) == 0.0
    assert err.count("\n") == 1 and "warning" in err and "nothing covers the picture" in err and "plane.glb" in err


def test_distance_and_fov_change_the_size(capsys, tmp_path):
    plane = horizontal_plane(tmp_path)
    near, _ = render(capsys, tmp_path, "--mesh", plane, "--view", "0,90", "--distance", "6", name="near.png")
    far, _ = render(capsys, tmp_path, "--mesh", plane, "--view", "0,90", "--distance", "12", name="far.png")
    wide, _ = render(capsys, tmp_path, "--mesh", plane, "--view", "0,90", "--distance", "6", "--fov", "60", name="wide.png")
    assert covered(near) == pytest.approx(4 * covered(far), rel=0.15)
    assert covered(wide) < 0.5 * covered(near)


def test_camera_n_and_the_default_file_camera(capsys, tmp_path):
    model = camera_model(tmp_path)
    default, _ = render(capsys, tmp_path, "--mesh", model, name="default.png")
    chosen, _ = render(capsys, tmp_path, "--mesh", model, "--camera", "0", name="chosen.png")
    np.testing.assert_array_equal(default, chosen)


def test_view_moves_a_presets_camera(capsys, tmp_path):
    front, _ = render(capsys, tmp_path, "--preset", "phong", name="front.png")
    same, _ = render(capsys, tmp_path, "--preset", "phong", "--view", "0,0", name="same.png")
    side, _ = render(capsys, tmp_path, "--preset", "phong", "--view", "60,30", name="side.png")
    np.testing.assert_array_equal(front, same)  # the ggsample09 camera is the front view at its distance
    assert np.abs(front.astype(int) - side).max() > 40


@pytest.mark.parametrize("args, message", [
    (("--preset", "phong", "--view", "30"), "is not AZIMUTH,ELEVATION"),
    (("--preset", "phong", "--view", "0,120"), "elevation must be within -90..90"),
    (("--preset", "phong", "--distance", "-1"), "must be positive"),
    (("--preset", "phong", "--fov", "200"), "must be between 0 and 180"),
    (("--preset", "phong", "--camera", "0"), "--camera picks a camera of a model file"),
])
def test_bad_camera_options_are_one_line(capsys, tmp_path, args, message):
    code, _, err = run(capsys, "render", "-o", tmp_path / "x.png", *args)
    assert code != 0 and message in err, err
    assert not (tmp_path / "x.png").exists()


def test_a_camera_index_the_file_lacks(capsys, tmp_path):
    code, _, err = run(capsys, "render", "--mesh", camera_model(tmp_path), "--camera", "2", "-o", tmp_path / "x.png")
    assert code == 1 and "the file has cameras 0..0" in err and err.count("\n") == 1
