"""The numpy ground truth itself, against closed forms (no OpenGL)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.analysis import HeightField, bilinear, decode_hit_uv, psnr, shadowed, trace, uv_error_texels
from bumpkit.analysis.plane_view import plane_view
from bumpkit.analysis.scenes import PLANE_SIZE, accuracy_scene, light_towards, tilt_about_x

from .analytic import first_hit
from .scenes import column_maps, ramp_heights, step_heights


def test_bilinear_hits_texel_centres_and_wraps():
    image = np.array([[0.0, 1.0], [2.0, 3.0]])
    # texel centres are at (j + 0.5) / W
    assert bilinear(image, np.array(0.25), np.array(0.25)) == pytest.approx(0.0)
    assert bilinear(image, np.array(0.75), np.array(0.75)) == pytest.approx(3.0)
    assert bilinear(image, np.array(0.5), np.array(0.25)) == pytest.approx(0.5)
    # u = 0 lies halfway between the last and the first column when wrapping
    assert bilinear(image, np.array(0.0), np.array(0.25)) == pytest.approx(0.5)
    assert bilinear(image, np.array(0.0), np.array(0.25), wrap=False) == pytest.approx(0.0)


def _column_field(heights, scale=0.1, bias=-0.1):
    return HeightField(np.repeat(heights[:, None], 8, axis=1), scale, bias)


@pytest.mark.parametrize("heights", [ramp_heights(), ramp_heights(slope=3.0), step_heights(), step_heights(high_near=False)],
                         ids=["ramp", "steep-ramp", "step-up", "step-down"])
def test_trace_matches_the_closed_form(heights):
    rng = np.random.default_rng(1)
    t0 = rng.uniform(0.3, 0.7, 200)
    p = rng.uniform(-1.5, 1.5, 200)  # per-elevation t step: tan of up to 56 degrees
    view = np.stack([np.zeros_like(p), -p, np.ones_like(p)], axis=-1)
    view /= np.linalg.norm(view, axis=-1, keepdims=True)
    uv0 = np.stack([np.full_like(t0, 0.5), t0], axis=-1)
    field = _column_field(heights)
    hit_uv, hit_e = trace(field, uv0, view)
    expected = np.array([first_hit(heights, 0.1, -0.1, a, b) for a, b in zip(t0, p)])
    np.testing.assert_allclose(hit_e, expected, atol=1e-9)
    np.testing.assert_allclose(hit_uv[:, 1], t0 + p * expected, atol=1e-9)
    np.testing.assert_allclose(hit_uv[:, 0], 0.5)


def test_step_shadow_ends_where_the_corner_ray_lands():
    # light from +t at 40 degrees over the step: floor (h = 0, t < 0.5) shadowed within
    # scale / tan(40 deg) of the top corner, the centre of the first high texel
    heights = step_heights()
    field = _column_field(heights)
    n = len(heights)
    corner = (n // 2 + 0.5) / n
    reach = 0.1 / math.tan(math.radians(40.0))
    light = np.array([0.0, -math.cos(math.radians(40.0)), math.sin(math.radians(40.0))])
    t = np.linspace(0.1, (n // 2 - 0.5) / n, 400)  # floor texels only
    uv = np.stack([np.full_like(t, 0.5), t], axis=-1)
    dark = shadowed(field, uv, np.full_like(t, -0.1), light)
    expected = t > corner - reach
    wrong = dark != expected
    assert not wrong[np.abs(t - (corner - reach)) > 0.25 / n].any()
    assert dark.sum() == pytest.approx(expected.sum(), abs=2)
    assert shadowed(field, np.array([[0.5, 0.8]]), np.array([0.0]), light).tolist() == [False]  # the top plateau
    assert shadowed(field, np.array([[0.5, 0.3]]), np.array([-0.1]), np.array([0.0, 0.0, -1.0])).tolist() == [True]


def test_hit_uv_encoding_round_trip():
    uv = np.array([[0.0, 0.5], [0.123456, 0.999]])
    q = np.minimum(np.floor(uv * 65536.0), 65535.0)
    hi, lo = np.floor(q / 256.0), q % 256.0
    image = np.stack([hi[:, 0], lo[:, 0], hi[:, 1], lo[:, 1]], axis=-1).astype(np.uint8)[None]
    np.testing.assert_allclose(decode_hit_uv(image)[0], uv, atol=1.0 / 65536.0)
    with pytest.raises(ValueError, match="uint8"):
        decode_hit_uv(np.zeros((2, 2, 4), np.float32))


def test_metrics():
    a = np.zeros((4, 4, 4), np.uint8)
    b = a.copy()
    b[0, 0, :3] = 16  # MSE = 16^2 * 3 / 48 = 16
    assert psnr(a, b) == pytest.approx(10 * math.log10(255.0**2 / 16.0))
    assert psnr(a, a) == math.inf
    err = uv_error_texels(np.array([0.999, 0.5]), np.array([0.001, 0.5]), (512, 256))
    assert err == pytest.approx(0.002 * 512)


@pytest.mark.parametrize("degrees", [0.0, 40.0, 65.0])
def test_plane_view_geometry(degrees):
    scene = accuracy_scene(column_maps(ramp_heights()), degrees)
    size = (80, 60)
    view = plane_view(scene, size)
    # the plane's centre is on the optical axis, between the four middle pixels (perspective
    # bends the mapping, so their mean is off by a little at an angle)
    centre = view.uv0[29:31, 39:41].mean(axis=(0, 1))
    np.testing.assert_allclose(centre, [0.5, 0.5], atol=1e-3)
    v = view.view_ts[29:31, 39:41].mean(axis=(0, 1))
    a = math.radians(degrees)
    np.testing.assert_allclose(v / np.linalg.norm(v), [0.0, -math.sin(a), math.cos(a)], atol=2e-3)
    assert view.world_per_uv == pytest.approx(PLANE_SIZE)
    assert view.covered[30, 40] and not view.covered[0, 0]


def test_accuracy_light_keeps_its_elevation_over_the_plane():
    for degrees in (0.0, 45.0, 70.0):
        model = np.asarray(tilt_about_x(degrees)).reshape(4, 4)
        light = np.asarray(light_towards(model))
        normal = model[:3, :3] @ [0.0, 0.0, 1.0]
        assert math.degrees(math.asin(light @ normal)) == pytest.approx(35.0)
