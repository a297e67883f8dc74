"""ggsample09's normal map as 8-bit texels by table (maps/ggsample09_unorm8.py) is
``encode_unorm8(ggsample09_normal_map(h))`` texel for texel, for every kind of height the
float map takes: whole 8-bit levels (the table) and every other (the float path)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpkit.maps import encode_unorm8, ggsample09_normal_map
from bumpkit.maps import ggsample09_unorm8 as module
from bumpkit.maps.ggsample09_unorm8 import ggsample09_normal_map_unorm8

from .test_ggsample09 import height_maps


def expected(height, nz):
    return encode_unorm8(ggsample09_normal_map(height, nz=nz))


@st.composite
def eight_bit_levels(draw):
    """Whole 8-bit levels as every reader gives them: uint8, or k / 255 as float16/32/64."""
    levels = draw(hnp.arrays(np.uint8, st.tuples(st.integers(1, 24), st.integers(1, 24))))
    kind = draw(st.sampled_from(["uint8", "float16", "float32", "float64"]))
    if kind == "uint8":
        return levels
    return (levels.astype(np.float64) / 255.0).astype(kind)


@settings(max_examples=200, deadline=None)
@given(height=eight_bit_levels(), nz=st.floats(0.05, 500.0))
def test_eight_bit_levels_give_the_encoded_float_map(height, nz):
    got = ggsample09_normal_map_unorm8(height, nz=nz)
    assert got.dtype == np.uint8 and got.shape == (*height.shape, 4)
    np.testing.assert_array_equal(got, expected(height, nz))


@settings(max_examples=100, deadline=None)
@given(height=height_maps(), nz=st.floats(0.05, 500.0))
def test_every_other_height_gives_the_encoded_float_map(height, nz):
    np.testing.assert_array_equal(ggsample09_normal_map_unorm8(height, nz=nz), expected(height, nz))


def test_the_table_path_is_taken_for_levels_and_not_for_other_floats(monkeypatch):
    calls = []
    real = module._encoded_table
    monkeypatch.setattr(module, "_encoded_table", lambda *a: calls.append(a) or real(*a))
    rng = np.random.default_rng(3)
    levels = rng.integers(0, 256, (32, 48), dtype=np.uint8)
    for height in (levels, levels / np.float32(255.0)):
        np.testing.assert_array_equal(ggsample09_normal_map_unorm8(height), expected(height, 10.0))
    assert len(calls) == 2
    ggsample09_normal_map_unorm8(levels / np.float32(255.0) + np.float32(1e-3) * (levels < 128))
    ggsample09_normal_map_unorm8(levels.astype(np.uint16) * 257)
    assert len(calls) == 2  # a float off the levels, and 16-bit heights: the float path


def test_every_difference_and_the_extremes():
    """Maps whose neighbours differ by every amount -255..255 across, then down."""
    triples = [(d, 0, 0) for d in range(256)] + [(0, 0, d) for d in range(1, 256)]
    row = np.array(triples, np.uint8).reshape(-1)  # the middle of a triple: dx = +-d
    across = np.broadcast_to(row, (3, row.size)).copy()
    differences = (np.roll(across, 1, axis=1).astype(int) - np.roll(across, -1, axis=1))[0, 1::3]
    assert set(differences.tolist()) == set(range(-255, 256))
    for h in (across, across.T.copy(), np.zeros((3, 3), np.uint8), np.full((2, 5), 255, np.uint8)):
        for nz in (1e-6, 0.5, 10.0, 1e6):
            np.testing.assert_array_equal(ggsample09_normal_map_unorm8(h, nz=nz), expected(h, nz))


@pytest.mark.parametrize("bad, words", [(np.zeros((0, 3), np.uint8), "empty"), (np.full((2, 2), np.nan, np.float32), "non-finite"),
                                        (np.zeros((2, 2), np.int32), "dtype"), (np.zeros((2, 2), np.uint8), "nz")])
def test_bad_input_is_refused_as_the_float_map_refuses_it(bad, words):
    nz = -1.0 if words == "nz" else 10.0
    with pytest.raises(ValueError, match=words):
        ggsample09_normal_map_unorm8(bad, nz=nz)
