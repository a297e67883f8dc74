"""``--environment FILE|default|none`` and ``--background env|color`` on ``bumpkit render``."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import main
from tests.io.test_radiance_hdr import write_hdr

BLUE = (0.2, 0.4, 0.8)


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def blue_environment(tmp_path):
    """A uniform equirect .hdr (64 x 32) of radiance BLUE, as RGBE with exponent 128."""
    pixels = np.zeros((32, 64, 4), np.uint8)
    pixels[..., :3] = np.round(np.array(BLUE) * 256).astype(np.uint8)
    pixels[..., 3] = 128
    path = tmp_path / "blue.hdr"
    write_hdr(path, pixels, rle=True)
    return path


def white_map(tmp_path):
    path = tmp_path / "white.png"
    Image.fromarray(np.full((4, 4, 3), 255, np.uint8)).save(path)
    return path


def render(capsys, tmp_path, *args, name="out.png"):
    out = tmp_path / name
    code, _, err = run(capsys, "render", "--preset", "phong", "--lighting", "pbr", "--size", "48x48", "-o", out, *args)
    assert code == 0, err
    return np.asarray(Image.open(out)).astype(np.float64) / 255.0


def test_an_environment_file_lights_a_white_matte_sphere_with_its_colour(capsys, tmp_path):
    image = render(capsys, tmp_path, "--environment", blue_environment(tmp_path), "--color", white_map(tmp_path),
                   "--set", "light_intensity=0", "--set", "roughness=1", "--set", "tone_map=none")
    from bumpkit.maps.color_space import srgb_encode

    stored = np.round(np.array(BLUE) * 256) / 256  # RGBE with exponent 128: c / 256
    np.testing.assert_allclose(image[24, 24, :3], srgb_encode(stored), atol=0.02)


def test_none_and_default(capsys, tmp_path):
    default = render(capsys, tmp_path, name="default.png")
    named = render(capsys, tmp_path, "--environment", "default", name="named.png")
    none = render(capsys, tmp_path, "--environment", "none", name="none.png")
    np.testing.assert_array_equal(default, named)
    inside = default[..., 3] == 1
    assert none[inside][:, :3].mean() < default[inside][:, :3].mean() - 0.05  # no light from around


def test_background_env_is_opaque_and_color_is_not(capsys, tmp_path):
    env = render(capsys, tmp_path, "--background", "env", name="env.png")
    plain = render(capsys, tmp_path, "--background", "color", name="plain.png")
    assert np.all(env[..., 3] == 1.0)
    assert plain[0, 0, 3] == 0.0


@pytest.mark.parametrize("args, message", [
    (("--environment", "missing.hdr"), "missing.hdr: environment file not found"),
    (("--environment", "flat.png"), "must be an equirectangular .hdr or .exr"),
    (("--environment", "none", "--background", "env"), "--background env needs an environment"),
])
def test_bad_environment_options_are_one_line(capsys, tmp_path, args, message):
    (tmp_path / "flat.png").write_bytes(b"x")
    args = tuple(str(tmp_path / a) if a.endswith((".hdr", ".png")) else a for a in args)
    code, out, err = run(capsys, "render", "--preset", "phong", "-o", tmp_path / "out.png", *args)
    assert code == 1 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out.png").exists()


def test_a_non_2_to_1_environment_is_refused(capsys, tmp_path):
    path = tmp_path / "square.hdr"
    write_hdr(path, np.full((16, 16, 4), 128, np.uint8), rle=True)
    code, _, err = run(capsys, "render", "--preset", "phong", "--environment", path, "-o", tmp_path / "o.png")
    assert code == 1 and "twice as wide as high" in err
