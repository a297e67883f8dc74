"""Normal-map mips: unit vectors at every level, the Toksvig length and factor, sizes."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.assets import builtin
from bumpkit.maps import mip_sizes, normal_from_height, normal_mip_chain, toksvig_factor
from bumpkit.maps.mips import MIN_LENGTH


def test_sizes_follow_opengl():
    assert mip_sizes(8, 4) == [(8, 4), (4, 2), (2, 1), (1, 1)]
    assert mip_sizes(5, 3) == [(5, 3), (2, 1), (1, 1)]
    assert mip_sizes(1, 1) == [(1, 1)]
    assert mip_sizes(64, 64, levels=3) == [(64, 64), (32, 32), (16, 16)]


def test_two_by_two_average_by_hand():
    a = np.array([0.6, 0.0, 0.8])
    b = np.array([-0.6, 0.0, 0.8])
    normal = np.array([[a, b], [a, b]], np.float32)
    level0, level1 = normal_mip_chain(normal, toksvig=True)
    assert level1.shape == (1, 1, 4)
    np.testing.assert_allclose(level1[0, 0], [0.0, 0.0, 1.0, 0.8], atol=1e-7)  # mean (0, 0, 0.8)
    np.testing.assert_allclose(level0[..., 3], 1.0)
    m = 40.0
    _, with_factor = normal_mip_chain(normal, toksvig=True, shininess=m)
    np.testing.assert_allclose(with_factor[0, 0, 3], 0.8 / (0.8 + m * 0.2), rtol=1e-6)


def test_levels_average_unnormalised_vectors_of_the_whole_footprint():
    normal = normal_from_height(builtin("bricks").height, method="sobel")[..., :3]
    chain = normal_mip_chain(normal, toksvig=True)
    assert [level.shape[:2] for level in chain] == mip_sizes(512, 512)
    for k, level in enumerate(chain):
        assert level.dtype == np.float32
        np.testing.assert_allclose(np.linalg.norm(level[..., :3], axis=-1), 1.0, atol=1e-6)
        length = level[..., 3]
        assert (length > 0).all() and (length <= 1).all()
        # Level k is the plain mean over its 2^k x 2^k footprint of unit normals.
        f = 2**k
        unit = normal.astype(np.float64)
        unit /= np.linalg.norm(unit, axis=-1, keepdims=True)
        mean = unit.reshape(512 // f, f, 512 // f, f, 3).mean(axis=(1, 3))
        np.testing.assert_allclose(level[..., :3] * length[..., None], mean, atol=2e-6)
    # Bumpy bricks shorten the average: the last levels lose length.
    assert chain[-1][0, 0, 3] < 0.99 and chain[1][..., 3].min() < chain[0][..., 3].min()


def test_odd_sides_use_an_area_weighted_box():
    rng = np.random.default_rng(2)
    normal = rng.normal(size=(3, 5, 3)).astype(np.float32)
    normal[..., 2] = np.abs(normal[..., 2]) + 1
    unit = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    level1 = normal_mip_chain(normal, toksvig=True, levels=2)[1]
    assert level1.shape == (1, 2, 4)
    # 5 columns -> 2: each output covers 2.5 columns; 3 rows -> 1: all three.
    w = np.array([[1, 1, 0.5, 0, 0], [0, 0, 0.5, 1, 1]]) / 2.5
    want = np.einsum("kx,rxc->kc", w, unit) / 3
    np.testing.assert_allclose(level1[0, :, :3] * level1[0, :, 3:], want, atol=1e-6)


def test_alpha_is_averaged_along_and_cancelling_normals_stay_defined():
    normal = np.zeros((2, 2, 4), np.float32)
    normal[..., 0] = [[1, -1], [1, -1]]
    normal[..., 3] = [[0.0, 1.0], [0.5, 0.5]]
    chain = normal_mip_chain(normal)
    assert chain[0].shape == (2, 2, 4)
    np.testing.assert_allclose(chain[1][0, 0], [0, 0, 1, 0.5])
    toks = normal_mip_chain(normal[..., :3], toksvig=True)
    assert toks[1][0, 0, 3] == pytest.approx(MIN_LENGTH)
    assert normal_mip_chain(normal[..., :3])[1].shape == (1, 1, 3)


def test_toksvig_factor():
    assert toksvig_factor(np.float32(1.0), 40.0) == 1.0
    np.testing.assert_allclose(toksvig_factor(np.array([0.5]), 10.0), [0.5 / (0.5 + 5)], rtol=1e-6)
    f = toksvig_factor(np.linspace(0.0, 1.0, 11), 80.0)
    assert (f > 0).all() and (f <= 1).all() and (np.diff(f) > 0).all()
    with pytest.raises(ValueError, match="shininess"):
        toksvig_factor(np.ones(1), 0.0)


@pytest.mark.parametrize(
    "normal, options, message",
    [
        (np.zeros((4, 4, 2), np.float32), {}, "H, W, 3"),
        (np.zeros((4, 4, 3), np.uint8), {}, "float"),
        (np.zeros((4, 4, 3), np.float32), {"levels": 0}, "levels"),
        (np.zeros((4, 4, 3), np.float32), {"shininess": 10.0}, "toksvig"),
        (np.full((4, 4, 3), np.inf, np.float32), {}, "non-finite"),
    ],
)
def test_bad_input(normal, options, message):
    with pytest.raises(ValueError, match=message):
        normal_mip_chain(normal, **options)
