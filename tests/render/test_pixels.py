"""Rendered pixels against the lighting formula evaluated in numpy (within 2/255)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.mesh import ggsample09_sphere
from bumpkit.render import Scene

from .lighting_model import blinn_phong, normalize, sphere_basis
from .quad_scene import SIZE, constant_maps, pixel_ray, quad, quad_expected

TOL = 2.0 / 255.0


@pytest.mark.parametrize("technique", ["ggsample09", "ggsample09-bump"])
def test_flat_quad_matches_formula(renderer, technique):
    albedo = (0.8, 0.45, 0.2, 1.0)
    scene = Scene(mesh=quad(), maps=constant_maps(albedo, 0.0))
    renderer.resize(SIZE)
    image = renderer.render(scene, technique, 0.0).astype(np.float64) / 255.0
    checked = 0
    for px, py in [(80, 60), (70, 50), (95, 72), (60, 66), (100, 45)]:
        expected = np.clip(quad_expected(scene, px, py, albedo, [0, 0, 1], 1.0), 0, 1)
        np.testing.assert_allclose(image[py, px], expected, atol=TOL, err_msg=f"pixel {px},{py}")
        checked += 1
    assert checked == 5
    assert image[2, 2].tolist() == [1.0, 1.0, 1.0, 0.0]  # the clear colour (1, 1, 1, 0)


@pytest.mark.parametrize("normal_format", ["rgba8", "rgba16f", "rgba32f"])
def test_ramp_normal_map_matches_formula(renderer, normal_format):
    """Height H = 2x (0..255 units) across a 128-wide map: the normal is normalize(-4, 0, nz)
    except next to the wrap seam; land (height > 0) gets no highlight."""
    albedo = (0.3, 0.6, 0.9, 1.0)
    x = np.arange(128)
    height = np.tile((2 * x)[None, :] / 255.0, (8, 1)).astype(np.float32)
    scene = Scene(mesh=quad(), maps=constant_maps(albedo, height), normal_format=normal_format)
    renderer.resize(SIZE)
    image = renderer.render(scene, "ggsample09-bump", 0.0).astype(np.float64) / 255.0
    n = normalize([-4.0, 0.0, 10.0])
    for px, py in [(80, 60), (70, 50), (95, 72)]:
        expected = np.clip(quad_expected(scene, px, py, albedo, n, 0.0), 0, 1)
        np.testing.assert_allclose(image[py, px], expected, atol=TOL, err_msg=f"pixel {px},{py}")
    flat = renderer.render(scene, "ggsample09", 0.0).astype(np.float64) / 255.0
    expected_flat = np.clip(quad_expected(scene, 80, 60, albedo, [0, 0, 1], 0.0), 0, 1)
    np.testing.assert_allclose(flat[60, 80], expected_flat, atol=TOL)
    assert abs(flat[60, 80, 0] - image[60, 80, 0]) > 5 / 255  # the bump changes the shading


def test_signed_and_unorm_normal_maps_agree_within_one_step(renderer):
    rng = np.random.default_rng(1)
    height = (rng.integers(0, 40, (64, 64)) / 255.0).astype(np.float32)
    maps = constant_maps((0.7, 0.7, 0.7, 1.0), height)
    renderer.resize(SIZE)
    images = [renderer.render(Scene(mesh=quad(), maps=maps, normal_format=f), "ggsample09-bump").astype(int)
              for f in ("rgba8", "rgba32f")]
    diff = np.abs(images[0] - images[1])
    assert diff.max() <= 2 and diff.mean() < 0.5


def sphere_hit(scene: Scene, px, py, size):
    """First intersection of the pixel's ray with the unit sphere at the origin (model = eye
    rotation), in eye space; None if it misses."""
    d = pixel_ray(px, py, scene, size)
    o = np.array([0.0, 0.0, 0.0])
    centre = np.array([0.0, 0.0, -5.0])
    oc = o - centre
    b = d @ oc
    disc = b * b - (oc @ oc - 1.0)
    if disc < 0:
        return None
    return o + d * (-b - np.sqrt(disc)) - centre  # point on the sphere relative to its centre


def test_sphere_pixels_at_known_phase(renderer):
    """Constant maps on the ggsample09 sphere at t = 0.3 s: per-vertex l and h interpolate,
    so compare away from the highlight where that error is below a step."""
    albedo = (0.9, 0.5, 0.3, 1.0)
    scene = Scene(mesh=ggsample09_sphere(), maps=constant_maps(albedo, 0.0))
    renderer.resize(SIZE)
    image = renderer.render(scene, "ggsample09", 0.3).astype(np.float64) / 255.0
    light = np.asarray(scene.light_eye, float)
    checked = 0
    for px, py in [(60, 70), (70, 80), (85, 75), (65, 50), (95, 85)]:
        n = sphere_hit(scene, px, py, SIZE)
        assert n is not None
        m = sphere_basis(n)
        v = -(m @ normalize(n + [0, 0, -5.0]))
        l = normalize(m @ light)
        h = normalize(l + v)
        expected = np.clip(blinn_phong(albedo, [0, 0, 1], l, h, 1.0, scene.lighting), 0, 1)
        np.testing.assert_allclose(image[py, px], expected, atol=TOL, err_msg=f"pixel {px},{py}")
        checked += 1
    assert checked == 5


def test_silhouette_matches_analytic_projection(renderer):
    size = (200, 150)
    scene = Scene(mesh=ggsample09_sphere(), maps=constant_maps((0.5, 0.5, 0.5, 1.0), 0.0))
    renderer.resize(size)
    alpha = renderer.render(scene, "ggsample09", 0.0)[..., 3] > 0
    # A sphere of radius 1 seen from distance 5 projects to a circle of angular radius
    # asin(1/5); in NDC y that is tan(asin(0.2)) / tan(fovy / 2).
    r_ndc = np.tan(np.arcsin(0.2)) / np.tan(scene.camera.fovy / 2)
    r_px = r_ndc * size[1] / 2
    yy, xx = np.mgrid[0:size[1], 0:size[0]]
    dist = np.hypot(xx + 0.5 - size[0] / 2, yy + 0.5 - size[1] / 2)
    analytic = dist <= r_px
    mismatch = alpha != analytic
    # the 64x32 polygon lies inside the true circle by at most r (1 - cos(pi / 64)) < 0.05 px here
    assert np.all(np.abs(dist[mismatch] - r_px) < 1.0), np.abs(dist[mismatch] - r_px).max()
    assert mismatch.sum() < 0.02 * analytic.sum()
    assert abs(alpha.sum() - analytic.sum()) < 2 * np.pi * r_px
