"""The procedural cobblestone pavement: value policy, joints, tiling, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.assets.cobblestones import cobblestones
from bumpkit.errors import InputError


@pytest.fixture(scope="module")
def stones():
    return cobblestones(size=128, stones=4)


def test_layout_and_value_policy(stones):
    assert stones.color.shape == (128, 128, 4) and stones.height.shape == (128, 128)
    for values in (stones.color, stones.height):
        assert values.dtype == np.float32 and values.min() >= 0 and values.max() <= 1
        np.testing.assert_array_equal(np.round(values * 255) / 255, values)  # exact 8-bit levels
        assert not values.flags.writeable
    assert np.all(stones.color[..., 3] == 1.0)


def test_joints_are_at_zero_and_stones_rise(stones):
    joint = stones.height == 0
    assert 0.1 < joint.mean() < 0.45
    assert stones.height.max() > 0.8


def test_tiles_without_seams(stones):
    h = stones.height.astype(np.float64)
    inner_steps = np.abs(np.diff(h, axis=1)).mean()
    seam_step = np.abs(h[:, 0] - h[:, -1]).mean()
    assert seam_step < 3 * inner_steps
    assert np.abs(h[0] - h[-1]).mean() < 3 * np.abs(np.diff(h, axis=0)).mean()


def test_deterministic_and_seeded():
    a, b = cobblestones(size=64, stones=4, seed=2), cobblestones(size=64, stones=4, seed=2)
    np.testing.assert_array_equal(a.height, b.height)
    assert not np.array_equal(a.height, cobblestones(size=64, stones=4, seed=3).height)


@pytest.mark.parametrize("kwargs, message", [({"size": 8}, "size"), ({"stones": 1}, "stones"), ({"seed": -1}, "seed")])
def test_bad_arguments(kwargs, message):
    with pytest.raises(InputError, match=message):
        cobblestones(**kwargs)
