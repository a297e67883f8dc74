"""Blinn's (b_u, b_v) map: the same normal as the normal map, values by hand."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.assets import builtin
from bumpkit.maps import METHODS, blinn_offsets, normal_from_height, offsets_to_normals


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("options", [{}, {"y": "down", "strength": 7.0}, {"invert": True, "border": "clamp", "blur": 0.7}])
def test_perturbed_normal_equals_the_normal_map(method, options):
    # N' = N + b_u u + b_v v with the tangent-space basis N = z, u = x, v = y.
    height = builtin("bricks").height[:96, :128]
    offsets = blinn_offsets(height, method=method, **options)
    assert offsets.dtype == np.float32 and offsets.shape == (96, 128, 2)
    n, u, v = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    perturbed = n + offsets[..., :1] * u + offsets[..., 1:] * v
    perturbed /= np.linalg.norm(perturbed, axis=-1, keepdims=True)
    normals = normal_from_height(height, method=method, **options)[..., :3]
    np.testing.assert_allclose(perturbed, normals, atol=3e-7)
    # offsets_to_normals does the same in float32; the normal map computes that direction
    # in ggsample09's form (x, y, 1/k), so the two agree to about an ulp of 1.
    np.testing.assert_allclose(offsets_to_normals(offsets), normals, rtol=0, atol=2.5e-7)
    assert np.abs(offsets).max() > 0.5


def test_offsets_by_hand():
    # h = 0, 10, 30 grey levels across; central differences with wrap; strength 51.
    height = np.array([[0, 10, 30]] * 3, np.uint8)
    b = blinn_offsets(height)
    s = 51.0 / 255.0
    np.testing.assert_allclose(b[0, :, 0], [-s * (10 - 30) / 2, -s * (30 - 0) / 2, -s * (0 - 10) / 2], rtol=1e-6)
    assert not b[..., 1].any()
    # A height rising down the image leans the normal up the image: b_v > 0 for y up.
    down = blinn_offsets(height.T.copy())
    np.testing.assert_allclose(down[:, 0, 1], [s * (10 - 30) / 2, s * (30 - 0) / 2, s * (0 - 10) / 2], rtol=1e-6)
    np.testing.assert_array_equal(blinn_offsets(height.T.copy(), y="down")[..., 1], -down[..., 1])


def test_offsets_to_normals_checks_its_input():
    with pytest.raises(ValueError, match="shape"):
        offsets_to_normals(np.zeros((2, 2, 3), np.float32))
