"""The atlas's measures on pictures whose answer is known by hand."""

import numpy as np
import pytest

from bumpkit.atlas.build import pareto_front
from bumpkit.atlas.heatmap import FULL_SCALE, OUTSIDE, STOPS, heat_map, ramp, shrink
from bumpkit.atlas.metrics import (
    LUMA, compare, comparison_mask, erode, error_levels, gaussian_window, psnr_from_mse, rmse, ssim, ssim_map,
)


def _grey(value, shape=(24, 32)):
    out = np.zeros((*shape, 4), np.uint8)
    out[..., :3] = value
    out[..., 3] = 255
    return out


def test_identical_pictures_have_infinite_psnr_and_ssim_one():
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, (24, 32, 4), dtype=np.uint8)
    figures = compare(a, a, None)
    assert figures["psnr_db"] is None and figures["rmse"] == 0.0 and figures["squared_error"] == 0.0
    assert figures["ssim"] == pytest.approx(1.0, abs=1e-12)
    assert psnr_from_mse(0.0) == float("inf")


def test_rmse_and_psnr_by_hand():
    a, b = _grey(100), _grey(110)
    assert rmse(a, b) == pytest.approx(10.0)
    assert compare(a, b, None)["psnr_db"] == pytest.approx(20 * np.log10(255 / 10))
    mask = np.zeros((24, 32), bool)
    mask[:, :16] = True
    b2 = b.copy()
    b2[:, 16:] = 0  # outside the mask: does not count
    assert compare(a, b2, mask)["rmse"] == pytest.approx(10.0) and compare(a, b2, mask)["pixels"] == 24 * 16


def test_ssim_of_flat_pictures_is_the_luminance_term():
    # no variance: SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1)
    c1 = (0.01 * 255) ** 2
    x, y = 100.0, 140.0
    assert ssim(_grey(100), _grey(140)) == pytest.approx((2 * x * y + c1) / (x * x + y * y + c1), rel=1e-9)


def test_ssim_window_statistics_at_one_pixel():
    rng = np.random.default_rng(7)
    a = rng.integers(0, 256, (30, 30, 3), dtype=np.uint8)
    b = np.clip(a.astype(int) + rng.integers(-40, 41, a.shape), 0, 255).astype(np.uint8)
    g = gaussian_window()
    w = np.outer(g, g)
    assert g.shape == (11,) and g.sum() == pytest.approx(1.0) and g[5] == g.max()
    x, y = a.astype(float) @ LUMA, b.astype(float) @ LUMA
    r, c = 15, 12  # an interior pixel: the window needs no mirroring
    px, py = x[r - 5:r + 6, c - 5:c + 6], y[r - 5:r + 6, c - 5:c + 6]
    mx, my = (w * px).sum(), (w * py).sum()
    vx, vy = (w * (px - mx) ** 2).sum(), (w * (py - my) ** 2).sum()
    cxy = (w * (px - mx) * (py - my)).sum()
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    expected = (2 * mx * my + c1) * (2 * cxy + c2) / ((mx**2 + my**2 + c1) * (vx + vy + c2))
    assert ssim_map(a, b)[r, c] == pytest.approx(expected, rel=1e-9)


def test_ssim_drops_with_noise():
    rng = np.random.default_rng(3)
    a = rng.integers(0, 256, (40, 40, 3), dtype=np.uint8)
    noisy = [np.clip(a.astype(int) + rng.normal(0, s, a.shape), 0, 255).astype(np.uint8) for s in (5, 20, 60)]
    values = [ssim(a, n) for n in noisy]
    assert 1 > values[0] > values[1] > values[2]


def test_bad_pictures_are_refused():
    with pytest.raises(ValueError, match="different sizes"):
        compare(_grey(1), _grey(1, (10, 10)), None)
    with pytest.raises(ValueError, match="no pixels"):
        compare(_grey(1), _grey(2), np.zeros((24, 32), bool))
    with pytest.raises(ValueError, match="uint8"):
        rmse(np.zeros((4, 4, 3)), np.zeros((4, 4, 3)))


def test_erode_and_comparison_masks():
    mask = np.zeros((7, 7), bool)
    mask[1:6, 1:6] = True
    inner = erode(mask, 1)
    assert inner.sum() == 9 and inner[2:5, 2:5].all()
    a, b = _grey(50, (7, 7)), _grey(50, (7, 7))
    a[..., 3] = mask * 255
    b[..., 3] = 0
    b[0:3, :, 3] = 255
    assert (comparison_mask(a, b, "sphere") == (mask | (b[..., 3] > 0))).all()
    assert (comparison_mask(a, b, "plane") == (erode(mask) & erode(b[..., 3] > 0))).all()


def test_pareto_front_by_hand():
    points = [(1.0, 10.0), (2.0, 5.0), (3.0, 6.0), (4.0, 1.0), (2.0, 5.0), (0.5, 20.0)]
    # (3, 6) is beaten by (2, 5); the two equal points do not beat each other
    assert pareto_front(points) == [True, True, False, True, True, True]


def test_heat_map_scale_and_outside():
    assert ramp(np.array([0]))[0].tolist() == STOPS[0].tolist()
    assert ramp(np.array([FULL_SCALE]))[0].tolist() == STOPS[-1].tolist()
    assert ramp(np.array([FULL_SCALE * 3]))[0].tolist() == [255, 255, 255]
    middle = ramp(np.array([FULL_SCALE / (len(STOPS) - 1) / 2]))[0]
    assert middle.tolist() == np.round((STOPS[0] + STOPS[1]) / 2).astype(int).tolist()
    levels = np.array([[0, 64], [10, 200]])
    mask = np.array([[True, True], [False, True]])
    out = heat_map(levels, mask)
    assert out[1, 0].tolist() == list(OUTSIDE) and out[0, 0].tolist() == [0, 0, 0]


def test_shrink_keeps_the_worst_compared_error():
    levels = np.array([[1, 2, 9, 9], [3, 250, 9, 9]])
    mask = np.array([[True, True, False, False], [True, False, False, False]])
    small, small_mask = shrink(levels, mask)
    assert small.tolist() == [[3, 0]] and small_mask.tolist() == [[True, False]]


def test_error_levels_is_the_largest_channel_difference():
    a, b = _grey(10, (1, 1)), _grey(10, (1, 1))
    b[0, 0, :3] = (12, 30, 5)
    assert error_levels(a, b).tolist() == [[20]]
