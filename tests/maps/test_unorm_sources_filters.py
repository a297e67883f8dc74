"""Encodings at the edges, the height source channel, and the Gaussian pre-blur."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps import (
    alpha_samples,
    decode_map,
    encode_map,
    encode_unorm8,
    gaussian_blur,
    height_from_pixels,
    normal_from_height,
)
from bumpkit.maps.filters import gaussian_weights

# --- encode_map / decode_map ------------------------------------------------------------


def test_eight_bit_rgba_is_encode_unorm8_exactly():
    rng = np.random.default_rng(0)
    normal = normal_from_height(rng.integers(0, 256, (40, 50), dtype=np.uint8), method="sobel")
    assert np.array_equal(encode_map(normal, bits=8, signed=3), encode_unorm8(normal))


def test_known_samples():
    values = np.array([[[0.0, -1.0, 1.0, 0.2], [0.5, 2.0, -2.0, 1.0]]], np.float32)
    assert encode_map(values, bits=8).tolist() == [[[128, 0, 255, 51], [191, 255, 0, 255]]]
    assert encode_map(values, bits=16).tolist() == [[[32768, 0, 65535, 13107], [49151, 65535, 0, 65535]]]
    assert encode_map(values[..., :2], bits=8, signed=2).tolist() == [[[128, 0], [191, 255]]]
    assert encode_map(np.array([[0.5, 1.0]]), bits=8, signed=0).tolist() == [[128, 255]]


@pytest.mark.parametrize("bits, top", [(8, 255), (16, 65535)])
def test_round_trip_within_one_step(bits, top):
    rng = np.random.default_rng(1)
    values = np.concatenate([rng.uniform(-1, 1, (30, 30, 3)), rng.uniform(0, 1, (30, 30, 1))], axis=2).astype(np.float32)
    back = decode_map(encode_map(values, bits=bits))
    assert back.dtype == np.float32
    assert np.abs(back[..., :3] - values[..., :3]).max() <= 1.0 / top + 1e-7
    assert np.abs(back[..., 3] - values[..., 3]).max() <= 0.5 / top + 1e-7


def test_encoding_works_in_bands(monkeypatch):
    import bumpkit.maps.unorm as unorm

    values = np.random.default_rng(2).uniform(-1, 1, (37, 11, 3)).astype(np.float32)
    whole = encode_map(values)
    monkeypatch.setattr(unorm, "_BAND_TEXELS", 50)
    assert np.array_equal(encode_map(values), whole)


@pytest.mark.parametrize(
    "values, options, message",
    [
        (np.zeros((2, 2), np.uint8), {}, "float"),
        (np.full((2, 2, 3), np.nan, np.float32), {}, "non-finite"),
        (np.zeros((2, 2, 3), np.float32), {"bits": 12}, "bits"),
        (np.zeros((2, 2, 3), np.float32), {"signed": 4}, "signed"),
    ],
)
def test_encode_errors(values, options, message):
    with pytest.raises(ValueError, match=message):
        encode_map(values, **options)


# --- height source channel --------------------------------------------------------------


def test_channels_keep_their_samples():
    rgba = np.zeros((2, 3, 4), np.uint16)
    rgba[..., 0], rgba[..., 1], rgba[..., 2], rgba[..., 3] = 100, 20000, 65535, 7
    for name, want in (("r", 100), ("g", 20000), ("b", 65535), ("a", 7)):
        got = height_from_pixels(rgba, channel=name)
        assert got.dtype == np.uint16 and (got == want).all()
    luma = height_from_pixels(rgba)
    assert luma.dtype == np.float32
    np.testing.assert_allclose(luma, (0.2126 * 100 + 0.7152 * 20000 + 0.0722 * 65535) / 65535, rtol=1e-6)
    grey_rgb = np.repeat(np.array([[[9], [200]]], np.uint8), 3, axis=2)
    assert height_from_pixels(grey_rgb).dtype == np.uint8 and height_from_pixels(grey_rgb).tolist() == [[9, 200]]
    la = np.array([[[50, 255]]], np.uint8)
    assert height_from_pixels(la).tolist() == [[50]] and height_from_pixels(la, channel="g").tolist() == [[50]]
    assert alpha_samples(la).tolist() == [[255]] and alpha_samples(grey_rgb) is None


def test_channel_errors():
    with pytest.raises(ValueError, match="no alpha"):
        height_from_pixels(np.zeros((2, 2, 3), np.uint8), channel="a")
    with pytest.raises(ValueError, match="unknown height channel"):
        height_from_pixels(np.zeros((2, 2), np.uint8), channel="hue")


# --- Gaussian pre-blur -------------------------------------------------------------------


def test_weights_are_a_normalised_gaussian():
    w = gaussian_weights(1.0)
    assert w.size == 7 and w.dtype == np.float32
    assert abs(float(w.astype(np.float64).sum()) - 1.0) < 1e-6
    k = np.arange(-3, 4)
    np.testing.assert_allclose(w / w[3], np.exp(-(k**2) / 2.0), rtol=1e-6)


def test_blur_of_an_impulse_is_the_separable_kernel_and_wraps():
    image = np.zeros((9, 9), np.float32)
    image[0, 0] = 1.0
    out = gaussian_blur(image, sigma=1.0)
    w = gaussian_weights(1.0)
    full = np.outer(w, w)
    expected = np.roll(np.pad(full, ((0, 2), (0, 2))), (-3, -3), axis=(0, 1))
    np.testing.assert_allclose(out, expected, atol=1e-7)
    clamped = gaussian_blur(image, sigma=1.0, border="clamp")
    assert clamped[8, 8] == 0.0 and clamped[0, 0] > out[0, 0]
    np.testing.assert_allclose(float(out.sum()), 1.0, atol=1e-6)


def test_blur_zero_is_a_copy_and_bad_sigma_is_refused():
    image = np.arange(6, dtype=np.uint8).reshape(2, 3)
    out = gaussian_blur(image, sigma=0)
    assert out.dtype == np.float32 and out.tolist() == image.tolist()
    for bad in (-1, float("nan"), 1000, "wide"):
        with pytest.raises(ValueError, match="sigma"):
            gaussian_blur(image, sigma=bad)
