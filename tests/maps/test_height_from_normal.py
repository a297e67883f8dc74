"""height_from_normal: round trips on the built-in maps (the documented errors), warnings."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from bumpkit.assets import builtin
from bumpkit.maps import (
    NormalMapWarning,
    decode_map,
    encode_map,
    height_from_normal,
    normal_from_height,
    not_unit_fraction,
    rescale_to_unit,
    slopes_from_normals,
)


def fitted_error(original: np.ndarray, recovered: np.ndarray) -> tuple[float, float]:
    """(scale, rms error) of the least-squares fit original ~ scale * recovered + offset."""
    a = np.stack([recovered.ravel().astype(np.float64), np.ones(recovered.size)], axis=1)
    coef, *_ = np.linalg.lstsq(a, original.ravel().astype(np.float64), rcond=None)
    residual = a @ coef - original.ravel()
    return float(coef[0]), float(np.sqrt(np.mean(residual**2)))


# The documented round-trip errors (rms, in units of the full height range) on the
# built-in maps: normals kept as float32, and stored as 8-bit PNG samples.
ROUND_TRIP = [
    # material, method, border, float rms, 8-bit rms
    ("planet", "central", "wrap", 1e-4, 3e-3),
    ("planet", "central", "clamp", 1e-6, 3e-2),
    ("planet", "sobel", "wrap", 1e-3, 3e-3),
    ("planet", "sobel5", "wrap", 2e-3, 4e-3),
    ("bricks", "central", "wrap", 2e-4, 8e-3),
    ("bricks", "scharr", "wrap", 2e-4, 1e-2),
    ("bricks", "sobel", "clamp", 2e-3, 3e-2),
    ("bricks", "sobel5", "wrap", 1.2e-2, 3e-2),
]


@pytest.mark.parametrize("material, method, border, float_rms, byte_rms", ROUND_TRIP)
def test_round_trip_recovers_the_height(material, method, border, float_rms, byte_rms):
    height = builtin(material).height
    normals = normal_from_height(height, method=method, border=border)
    recovered = height_from_normal(normals, method=method, border=border)
    assert recovered.dtype == np.float32 and recovered.shape == height.shape
    assert abs(float(recovered.mean())) < 1e-6
    scale, rms = fitted_error(height, recovered)
    assert abs(scale - 1.0) < 1e-3 and rms < float_rms
    stored = decode_map(encode_map(normals, bits=8, signed=3))
    scale, rms = fitted_error(height, height_from_normal(stored, method=method, border=border))
    assert abs(scale - 1.0) < 0.1 and rms < byte_rms


def test_central_differences_are_inverted_exactly_but_for_the_checkerboards():
    rng = np.random.default_rng(0)
    height = rng.random((16, 24)).astype(np.float32)
    recovered = height_from_normal(normal_from_height(height, strength=4.0), strength=4.0)
    # Central differences cannot see the three Nyquist checkerboards: remove them
    # (and the mean) from the original, then the two agree.
    spectrum = np.fft.fft2(height.astype(np.float64))
    for ky, kx in ((0, 0), (8, 0), (0, 12), (8, 12)):
        spectrum[ky, kx] = 0.0
    visible = np.fft.ifft2(spectrum).real
    np.testing.assert_allclose(recovered, visible, atol=2e-5)


def test_the_options_match_the_forward_bake():
    height = builtin("bricks").height[:64, :64]
    for options in ({"y": "down"}, {"invert": True}, {"strength": 8.0}, {"nz": 30.0}):
        normals = normal_from_height(height, **options)
        scale, rms = fitted_error(height, height_from_normal(normals, **options))
        # (a crop does not tile: its seams add Nyquist detail central differences miss)
        assert abs(scale - 1.0) < 1e-3 and rms < 5e-3, options
    # The wrong convention gives a wrong height.
    wrong = height_from_normal(normal_from_height(height, y="down"))
    assert fitted_error(height, wrong)[1] > 10 * 5e-3
    half = height_from_normal(normal_from_height(height), strength=102.0)
    assert fitted_error(height, half)[0] == pytest.approx(2.0, rel=1e-3)


def test_slopes_from_normals_by_hand():
    n = np.array([[[-0.6, 0.0, 0.8], [0.0, 0.6, 0.8]]], np.float32)
    p, q = slopes_from_normals(n, strength=2.0)
    np.testing.assert_allclose(p, [[0.375, 0.0]], atol=1e-7)  # -nx / (s nz)
    np.testing.assert_allclose(q, [[0.0, 0.375]], atol=1e-7)  # +ny / (s nz), down the image
    p, q = slopes_from_normals(n, strength=2.0, y="down")
    np.testing.assert_allclose(q, [[0.0, -0.375]], atol=1e-7)


def test_rescale_to_unit():
    assert rescale_to_unit(np.array([[-2.0, 0.0, 6.0]])).tolist() == [[0.0, 0.25, 1.0]]
    assert not rescale_to_unit(np.full((2, 2), 3.0)).any()


def test_not_a_normal_map_warns_and_continues():
    rng = np.random.default_rng(1)
    photo = decode_map(rng.integers(0, 256, (32, 32, 3), dtype=np.uint8))
    assert not_unit_fraction(photo) > 0.5
    with pytest.warns(NormalMapWarning, match="does not look like a normal map"):
        height = height_from_normal(photo)
    assert height.shape == (32, 32) and np.isfinite(height).all()
    good = normal_from_height(builtin("bricks").height[:32, :32])
    stored = decode_map(encode_map(good, bits=8, signed=3))
    assert not_unit_fraction(stored) == 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        height_from_normal(stored)


@pytest.mark.parametrize(
    "normal, options, message",
    [
        (np.zeros((4, 4, 2), np.float32), {}, "H, W, 3"),
        (np.zeros((4, 4, 3), np.uint8), {}, "float"),
        (np.zeros((1, 4, 3), np.float32), {}, "too small"),
        (np.full((4, 4, 3), np.nan, np.float32), {}, "non-finite"),
        (np.zeros((4, 4, 3), np.float32), {"method": "roberts"}, "method"),
        (np.zeros((4, 4, 3), np.float32), {"border": "mirror"}, "border"),
        (np.zeros((4, 4, 3), np.float32), {"regularization": -1}, "regularization"),
    ],
)
def test_bad_input_raises(normal, options, message):
    with pytest.raises(ValueError, match=message):
        height_from_normal(normal, **options)
