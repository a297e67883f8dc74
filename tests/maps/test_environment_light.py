"""The image-based lighting maps against brute-force integrals of their definitions:
irradiance from nine spherical harmonics, the GGX-prefiltered chain, the split-sum table;
the equirect mapping; the disk cache; the built-in studio is the same every time."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps import environment_light as ibl


def hemisphere_grid(n: int = 400):
    """Directions and solid angles of a (theta, phi) grid over the whole sphere."""
    theta = (np.arange(n) + 0.5) / n * np.pi
    phi = (np.arange(2 * n) + 0.5) / (2 * n) * 2 * np.pi
    t, p = np.meshgrid(theta, phi, indexing="ij")
    d = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], axis=-1)
    return d.reshape(-1, 3), (np.sin(t) * (np.pi / n) * (np.pi / n)).reshape(-1)


def test_equirect_mapping_round_trips_and_puts_minus_z_in_the_middle():
    d = ibl.equirect_directions(8, 16)
    u, v = ibl.direction_to_uv(d)
    np.testing.assert_allclose(u, np.broadcast_to((np.arange(16) + 0.5) / 16, (8, 16)), atol=1e-12)
    np.testing.assert_allclose(v, np.broadcast_to(((np.arange(8) + 0.5) / 8)[:, None], (8, 16)), atol=1e-12)
    assert ibl.direction_to_uv(np.array([0.0, 0.0, -1.0]))[0] == pytest.approx(0.5)
    assert ibl.direction_to_uv(np.array([1.0, 0.0, 0.0]))[0] == pytest.approx(0.75)
    assert ibl.direction_to_uv(np.array([0.0, 1.0, 0.0]))[1] == pytest.approx(0.0)
    assert ibl.equirect_solid_angles(32, 64).sum() * 64 == pytest.approx(4 * np.pi)


def test_uniform_radiance_is_one_everywhere():
    white = np.ones((32, 64, 3), np.float32)
    np.testing.assert_allclose(ibl.sh9_evaluate(ibl.sh9_irradiance(white), ibl.equirect_directions(4, 8)), 1.0, atol=1e-3)
    for level in ibl.prefilter_ggx(white, width=32, samples=32):
        np.testing.assert_allclose(level, 1.0, atol=1e-5)


def test_irradiance_equals_the_cosine_integral_of_the_studio():
    """E(n) / pi = (1 / pi) int L(l) max(n.l, 0) dl, within the nine coefficients' band
    limit: a few % of the mean for this smooth studio."""
    radiance = ibl.studio_environment(128)
    coefficients = ibl.sh9_irradiance(radiance)
    d, dw = hemisphere_grid(200)
    light = ibl.sample_equirect(radiance.astype(np.float64), d)
    for n in ([0, 1, 0], [0, -1, 0], [0.6, 0.0, 0.8], [-0.5, 0.5, -0.7]):
        n = np.asarray(n, float) / np.linalg.norm(n)
        exact = (light * (np.maximum(d @ n, 0.0) * dw)[:, None]).sum(axis=0) / np.pi
        approx = ibl.sh9_evaluate(coefficients, n)
        np.testing.assert_allclose(approx, exact, atol=0.06 * exact.mean() + 0.01)


def test_prefiltered_levels_equal_the_ggx_convolution():
    """Level k at direction r, by the definition with n = v = r (l's density is D(h) / 4):
    P(r) = int L(l) D(h) (r.l) dl / int D(h) (r.l) dl, brute force on a grid."""
    radiance = ibl.studio_environment(256)
    levels = ibl.prefilter_ggx(radiance, levels=5, width=256, samples=128)
    d, dw = hemisphere_grid(300)
    light = ibl.sample_equirect(radiance.astype(np.float64), d)
    for k in (2, 4):
        alpha = ibl.roughness_alpha(k / 4)
        level = levels[k]
        for r in ([0.55, 0.6, 0.6], [0.0, 0.2, -1.0], [0.3, -0.8, 0.5]):
            r = np.asarray(r) / np.linalg.norm(r)
            h = d + r
            h /= np.linalg.norm(h, axis=1, keepdims=True)
            nl = d @ r
            weight = ibl.ggx_distribution(h @ r, alpha) * np.maximum(nl, 0) * dw
            exact = (light * weight[:, None]).sum(axis=0) / weight.sum()
            got = ibl.sample_equirect(level.astype(np.float64), r)
            np.testing.assert_allclose(got, exact, rtol=0.08, atol=0.03)


@pytest.mark.parametrize("nv, roughness", [(0.99, 0.99), (0.5, 0.5), (0.08, 0.63), (0.94, 0.3), (0.16, 0.3)])  # the grid resolves lobes from r = 0.3
def test_split_sum_table_equals_the_specular_integral(nv, roughness):
    """F0 A + B = int F D Vis (n.l) dl with Schlick's F: A and B by quadrature over l."""
    size = 64
    lut = ibl.brdf_lut(size)
    i, j = int(nv * size), int(roughness * size)
    nv_c, r_c = (i + 0.5) / size, (j + 0.5) / size
    alpha = ibl.roughness_alpha(r_c)
    v = np.array([np.sqrt(1 - nv_c * nv_c), 0.0, nv_c])
    d, dw = hemisphere_grid(600)
    d = d[:, [0, 2, 1]]  # the grid's pole on +z, the normal
    h = d + v
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    nl = np.clip(d[:, 2], 0, 1)
    f = ibl.ggx_distribution(h[:, 2], alpha) * ibl.smith_visibility(nl, nv_c, alpha) * nl * dw
    fc = (1 - np.clip(h @ v, 0, 1)) ** 5
    np.testing.assert_allclose(lut[j, i], [((1 - fc) * f).sum(), (fc * f).sum()], rtol=0.02, atol=2e-3)


def test_the_studio_is_the_same_every_time_and_has_somewhere_bright():
    a, b = ibl.studio_environment(64), ibl.studio_environment(64)
    np.testing.assert_array_equal(a, b)
    assert a.dtype == np.float32 and a.shape == (32, 64, 3)
    assert a.max() > 5 * np.median(a)  # softboxes for highlights
    assert a[:16].mean() > a[16:].mean()  # the sky is brighter than the floor


def test_the_disk_cache_returns_what_was_computed_without_computing_again(tmp_path, monkeypatch):
    from bumpkit import cache

    monkeypatch.setenv("BUMPKIT_CACHE_DIR", str(tmp_path / "cache"))
    calls = []

    def compute():
        calls.append(1)
        return {"x": np.arange(6.0).reshape(2, 3)}

    key = cache.cache_key("test", np.ones(3), 5)
    first = cache.cached_arrays(key, compute)
    second = cache.cached_arrays(key, compute)
    assert len(calls) == 1 and list((tmp_path / "cache").glob("test-*.npz"))
    np.testing.assert_array_equal(first["x"], second["x"])
    assert cache.cache_key("test", np.ones(3), 6) != key and cache.cache_key("test", np.zeros(3), 5) != key
    (tmp_path / "cache" / f"{key}.npz").write_bytes(b"garbage")  # a broken entry: computed again
    np.testing.assert_array_equal(cache.cached_arrays(key, compute)["x"], first["x"])
    assert len(calls) == 2


def test_an_unwritable_cache_only_means_computing(tmp_path, monkeypatch):
    from bumpkit import cache

    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("BUMPKIT_CACHE_DIR", str(blocker / "cache"))
    assert cache.cached_arrays("k", lambda: {"x": np.ones(2)})["x"].sum() == 2
