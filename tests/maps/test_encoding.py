"""8-bit encoding of normal maps: known bytes, clipping, round trips, errors."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps import decode_unorm8, encode_unorm8, height_to_normal


def texels(*rows) -> np.ndarray:
    return np.array([list(rows)], dtype=np.float32)


def test_encode_known_values():
    # Components chosen exactly representable, so float32 rounding cannot move a byte.
    nm = texels([0, 0, 1, 0.2], [-1, 1, 0, 1.0], [0.5, -0.75, 0.25, 0.0])
    out = encode_unorm8(nm)
    assert out.dtype == np.uint8 and out.shape == (1, 3, 4)
    # 127.5 rounds half to even: 128; 191.25 -> 191, 31.875 -> 32, 159.375 -> 159.
    assert out.tolist() == [[[128, 128, 255, 51], [0, 255, 128, 255], [191, 32, 159, 0]]]


def test_encode_clips_instead_of_wrapping():
    out = encode_unorm8(texels([1.5, -1.5, 1.0000001, 2.0], [0, 0, 0, -0.5]))
    assert out.tolist() == [[[255, 0, 255, 255], [128, 128, 128, 0]]]


def test_encode_accepts_float64_and_leaves_input_alone():
    nm = np.array([[[0.0, 0.0, 1.0, 0.5]]])
    before = nm.copy()
    assert encode_unorm8(nm).tolist() == [[[128, 128, 255, 128]]]
    assert np.array_equal(nm, before)


def test_decode_known_values():
    out = decode_unorm8(np.array([[[0, 255, 128, 51]]], np.uint8))
    assert out.dtype == np.float32
    np.testing.assert_allclose(out[0, 0], [-1.0, 1.0, 128 / 255 * 2 - 1, 0.2], atol=1e-7)
    assert out[0, 0, 0] == -1.0 and out[0, 0, 1] == 1.0


def test_every_byte_survives_decode_then_encode():
    v = np.arange(256, dtype=np.uint8)
    rgba = np.stack([v, v[::-1], v, v[::-1]], axis=-1)[np.newaxis]
    assert np.array_equal(encode_unorm8(decode_unorm8(rgba)), rgba)


def test_round_trip_within_one_step():
    rng = np.random.default_rng(8)
    n = rng.normal(size=(40, 50, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    nm = np.concatenate([n, rng.random((40, 50, 1))], axis=-1).astype(np.float32)
    back = decode_unorm8(encode_unorm8(nm))
    err = np.abs(back - nm)
    assert err[..., :3].max() <= 1 / 255 + 1e-6
    assert err[..., 3].max() <= 0.5 / 255 + 1e-6


def test_round_trip_of_a_baked_map():
    h = np.random.default_rng(9).integers(0, 256, (16, 16), dtype=np.uint8)
    nm = height_to_normal(h)
    back = decode_unorm8(encode_unorm8(nm))
    assert np.abs(back - nm).max() <= 1 / 255 + 1e-6
    # The height channel of a uint8 source is recovered exactly.
    assert np.array_equal(encode_unorm8(nm)[..., 3], h)


@pytest.mark.parametrize(
    "bad, pattern",
    [
        (np.zeros((4, 4, 3), np.float32), "shape"),
        (np.zeros((4, 4), np.float32), "shape"),
        (np.zeros((0, 4, 4), np.float32), "empty"),
        (np.zeros((2, 2, 4), np.uint8), "float"),
        (np.full((2, 2, 4), np.nan, np.float32), "non-finite"),
        (np.full((2, 2, 4), np.inf), "non-finite"),
    ],
)
def test_encode_rejects(bad, pattern):
    with pytest.raises(ValueError, match=pattern) as info:
        encode_unorm8(bad)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "bad, pattern",
    [
        (np.zeros((4, 4, 3), np.uint8), "shape"),
        (np.zeros((4, 0, 4), np.uint8), "empty"),
        (np.zeros((2, 2, 4), np.float32), "uint8"),
        (np.zeros((2, 2, 4), np.uint16), "uint8"),
    ],
)
def test_decode_rejects(bad, pattern):
    with pytest.raises(ValueError, match=pattern):
        decode_unorm8(bad)
