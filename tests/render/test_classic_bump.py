"""The classic bump family (docs/lecture/05-bump-mapping.md) on a quad with ramp height fields, each
method's shading against its own formula in numpy."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.mesh import ggsample09_sphere
from bumpkit.render import Scene

from .quad_scene import SIZE, constant_maps, quad, quad_expected, quad_pixel

TOL = 2.0 / 255.0
PIXELS = [(80, 60), (70, 50), (95, 72), (60, 66)]
ALBEDO = (0.7, 0.6, 0.5, 1.0)


def ramp(axis: str, step: int = 2, size: int = 128) -> np.ndarray:
    """Heights in 0..255 units growing by ``step`` per texel along x (columns) or y (rows, downwards)."""
    i = np.arange(size)
    h = np.tile((step * i)[None, :], (8, 1)) if axis == "x" else np.tile((step * i)[:, None], (1, 8))
    return (h / 255.0).astype(np.float32)


def render(renderer, scene, technique, params=None, phase=0.0):
    renderer.resize(SIZE)
    return renderer.render(scene, technique, phase, params).astype(np.float64) / 255.0


def check(image, scene, normal, *, mask=1.0, pixels=PIXELS, albedo=ALBEDO):
    for px, py in pixels:
        expected = np.clip(quad_expected(scene, px, py, albedo, normal, mask), 0, 1)
        np.testing.assert_allclose(image[py, px], expected, atol=TOL, err_msg=f"pixel {px},{py}")


@pytest.mark.parametrize("axis, convention, expected", [
    ("x", "up", (-4.0, 0.0, 10.0)),
    ("y", "up", (0.0, 4.0, 10.0)),     # heights grow down the image: the slope faces up (+b)
    ("y", "down", (0.0, -4.0, 10.0)),  # ggsample09's sign
])
def test_height_field_bump_matches_the_slope(renderer, axis, convention, expected):
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, ramp(axis)), light_eye=(0.3, -0.5, 1.0))
    image = render(renderer, scene, "height-bump", {"height_y": convention})
    check(image, scene, expected)


def test_y_flip_reverses_the_shading_gradient(renderer):
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, ramp("y")), light_eye=(0.0, 1.0, 0.6))
    up = render(renderer, scene, "height-bump", {"height_y": "up"})
    down = render(renderer, scene, "height-bump", {"height_y": "down"})
    flat = render(renderer, scene, "phong")
    assert up[60, 80, 0] > flat[60, 80, 0] + 0.05 > down[60, 80, 0] + 0.1


def test_blinn_perturbs_n_by_the_offsets(renderer):
    from bumpkit.maps.blinn_offsets import blinn_offsets

    height = ramp("x", step=3)
    offsets = blinn_offsets(height, nz=10.0, y="up")
    b_u, b_v = offsets[4, 64]
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, height), light_eye=(0.4, 0.2, 1.0))
    image = render(renderer, scene, "blinn")
    # N' = N + b_u u + b_v v with N = (0,0,1), u = (1,0,0), v = (0,1,0) in tangent space
    check(image, scene, (b_u, b_v, 1.0))
    assert b_u == pytest.approx(-6.0 / 10.0, rel=1e-5)  # central difference 2 x 3 units over nz 10


@pytest.mark.parametrize("convention, ny", [("up", 4.0), ("down", -4.0)])
def test_normal_map_y_convention_and_formats(renderer, convention, ny):
    """The map bumpkit makes from a vertical ramp (heights growing down the image) is +Y up:
    ny = H(below) - H(above) = +4, the slope faces up the image (the frame's +b);
    normal_y=down reads it as a DirectX map, upside down."""
    height = ramp("y")
    for fmt in ("rgba8", "rgba16f", "rgba32f"):
        scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, height), normal_format=fmt, light_eye=(0.0, 0.8, 0.7))
        image = render(renderer, scene, "normal-map", {"normal_y": convention})
        check(image, scene, (0.0, ny, 10.0))


def test_ggsample09_reads_the_original_programs_own_map(renderer):
    """ggsample09-bump alone gets the original's map, ny = H(above) - H(below) = -4 on the
    same ramp: the quirk homework mode reproduces."""
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, ramp("y")), light_eye=(0.0, 0.8, 0.7))
    renderer.resize(SIZE)
    image = renderer.render(scene, "ggsample09-bump", 0.0, {"kspec": 0.0}).astype(np.float64) / 255.0
    expected = renderer.render(scene, "normal-map", 0.0, {"normal_y": "down", "kspec": 0.0}).astype(np.float64) / 255.0
    np.testing.assert_allclose(image[40:80, 60:100], expected[40:80, 60:100], atol=TOL)


def test_normal_map_strength_scales_xy(renderer):
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, ramp("x")), normal_format="rgba32f", light_eye=(-0.6, 0.1, 1.0))
    image = render(renderer, scene, "normal-map", {"normal_scale": 2.5})
    check(image, scene, (-4.0 * 2.5, 0.0, 10.0))


def test_emboss_matches_its_formula(renderer):
    """h(p) - h(p + shift) with shift = (l'x, -l'y) / r: on a ramp of c per texel along x the
    difference is -l'x c; then the untextured diffuse surface is added (no specular)."""
    height = ramp("x", step=1)  # c = 1/255 per texel
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, height), light_eye=(3.0, 0.5, 1.0), turns_per_cycle=0.0)
    scale = 40.0
    image = render(renderer, scene, "emboss", {"emboss_scale": scale})
    lt = scene.lighting
    for px, py in PIXELS:
        l = quad_pixel(scene, px, py).l
        emboss = scale * (-l[0] * (1.0 / 255.0))
        diffuse = np.multiply(lt.kamb, lt.lamb) + max(l[2], 0.0) * np.multiply(lt.kdiff, lt.ldiff)
        expected = np.clip(diffuse[:3] + emboss, 0, 1)
        np.testing.assert_allclose(image[py, px, :3], expected, atol=TOL, err_msg=f"pixel {px},{py}")
        assert image[py, px, 3] == 1.0


def test_emboss_with_head_on_light_equals_the_flat_render(renderer):
    rng = np.random.default_rng(4)
    height = (rng.integers(0, 256, (32, 32)) / 255.0).astype(np.float32)
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, height), light_eye=(0.0, 0.0, 1.0), turns_per_cycle=0.0)
    embossed = render(renderer, scene, "emboss", {"emboss_scale": 8.0})
    flat = render(renderer, scene, "emboss", {"emboss_scale": 0.0})
    inside = embossed[35:85, 55:105]
    np.testing.assert_allclose(inside, flat[35:85, 55:105], atol=1.5 / 255)
    oblique = render(renderer, Scene(mesh=quad(), maps=scene.maps, light_eye=(3.0, 2.0, 1.0), turns_per_cycle=0.0), "emboss",
                     {"emboss_scale": 8.0})
    assert np.std(oblique[35:85, 55:105, 0]) > 10 * np.std(inside[..., 0]) + 1e-3  # relief appears off-axis


def test_dot3_alu_path_is_the_diffuse_formula(renderer):
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, ramp("x")), light_eye=(0.3, 0.4, 1.0))
    image = render(renderer, scene, "dot3", {"dot3_light": "alu"})
    lt = scene.lighting
    n = np.array([-4.0, 0.0, 10.0]) / np.linalg.norm([-4.0, 0.0, 10.0])
    n8 = np.round((0.5 * n + 0.5) * 255) / 255 * 2 - 1  # the 8-bit texel, not renormalised (combiner style)
    for px, py in PIXELS:
        l = quad_pixel(scene, px, py).l
        expected = np.asarray(ALBEDO) * (np.multiply(lt.kamb, lt.lamb) + max(float(n8 @ l), 0) * np.multiply(lt.kdiff, lt.ldiff))
        np.testing.assert_allclose(image[py, px], np.clip(expected, 0, 1), atol=TOL)


def test_dot3_cube_error_falls_as_the_cube_grows(renderer):
    scene = Scene(mesh=ggsample09_sphere(), maps=constant_maps(ALBEDO, ramp("x")))
    renderer.resize(SIZE)
    alu = renderer.render(scene, "dot3", 0.1, {"dot3_light": "alu"}).astype(np.float64)
    mask = alu[..., 3] > 0
    errors = []
    for size in (2, 8, 32, 256):
        cube = renderer.render(scene, "dot3", 0.1, {"cube_size": size}).astype(np.float64)
        errors.append(np.abs(cube - alu)[mask][:, :3].mean())
    assert errors == sorted(errors, reverse=True) and errors[0] > 4 * errors[-1]
    assert errors[-1] < 0.5  # 8-bit steps: a 256-texel cube is within half a step on average


def test_cube_size_must_be_a_power_of_two(renderer):
    scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, 0.0))
    renderer.resize(SIZE)
    with pytest.raises(InputError, match="power of two"):
        renderer.render(scene, "dot3", 0.0, {"cube_size": 12})


def test_presets_read_generated_normal_maps_the_right_way_up(renderer):
    """The normal map bumpkit makes from a material's heights is +Y up: the normal-map preset
    must shade the bricks like the height-field bump (which derives the slope itself), and
    reading it as a DirectX map (normal_y=down) must turn the relief upside down."""
    from bumpkit import scenes

    built = scenes.build(preset="normal-map")
    technique, params, scene = built.technique.name, built.params, built.scene
    renderer.resize((160, 120))
    light = {"light_eye": params["light_eye"]}
    mapped = renderer.render(scene, technique, 0.0, params).astype(float)
    flipped = renderer.render(scene, technique, 0.0, {**params, "normal_y": "down"}).astype(float)
    slope = renderer.render(scene, "height-bump", 0.0, light).astype(float)
    inside = slope[..., 3] > 0
    right, wrong = np.abs(mapped - slope)[inside].mean(), np.abs(flipped - slope)[inside].mean()
    assert right < 0.7 * wrong
