"""``strength`` and ``nz`` are two spellings of one setting: the same bits, whatever the route.

The docs (``docs/conventions.md#slope-strength-and-nz``) state ``nz = 510 / strength``; the
tests below write that relation out literally rather than calling the library's converter,
so that a converter drifting from the docs fails here too.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpkit.maps import METHODS, blinn_offsets, normal_from_height
from bumpkit.maps.conventions import STRENGTH_RANGE
from bumpkit.maps.gradients import warm_up


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    warm_up()


def docs_nz(strength: float) -> float:
    """The docs' relation, as a user would type it: nz = 510 / strength."""
    return 510.0 / strength


@st.composite
def height_maps(draw):
    shape = draw(st.tuples(st.integers(1, 12), st.integers(1, 12)))
    dtype = np.dtype(draw(st.sampled_from(["uint8", "uint16", "float32", "float64"])))
    if dtype.kind == "u":
        elements = st.integers(0, np.iinfo(dtype).max)
    else:
        elements = st.floats(0.0, 1.0, width=dtype.itemsize * 8)
    return draw(hnp.arrays(dtype, shape, elements=elements))


strengths = st.one_of(
    st.floats(*STRENGTH_RANGE),
    st.floats(0.5, 2000.0),  # where real maps are
    st.sampled_from([51.0, 20.0, 7.5, 255.0, 65535.0]),
)

options = st.fixed_dictionaries(
    {
        "method": st.sampled_from(METHODS),
        "border": st.sampled_from(["wrap", "clamp"]),
        "y": st.sampled_from(["up", "down"]),
        "invert": st.booleans(),
        "blur": st.sampled_from([0.0, 0.7]),
        "accelerated": st.booleans(),
    }
)


def assert_same_bits(a: np.ndarray, b: np.ndarray) -> None:
    assert a.dtype == b.dtype == np.float32 and a.shape == b.shape
    assert np.array_equal(a.view(np.uint32), b.view(np.uint32))


@settings(max_examples=300, deadline=None)
@given(height=height_maps(), strength=strengths, opts=options)
def test_normal_map_by_strength_equals_by_its_nz(height, strength, opts):
    by_strength = normal_from_height(height, strength=strength, **opts)
    by_nz = normal_from_height(height, nz=docs_nz(strength), **opts)
    assert_same_bits(by_strength, by_nz)


@settings(max_examples=200, deadline=None)
@given(height=height_maps(), strength=strengths, opts=options)
def test_blinn_offsets_by_strength_equal_by_its_nz(height, strength, opts):
    by_strength = blinn_offsets(height, strength=strength, **opts)
    by_nz = blinn_offsets(height, nz=docs_nz(strength), **opts)
    assert_same_bits(by_strength, by_nz)


@settings(max_examples=100, deadline=None)
@given(height=height_maps(), nz=st.floats(0.0625, 1024.0, width=32), opts=options)
def test_an_nz_typed_as_a_float32_and_its_strength_agree_too(height, nz, opts):
    # The other direction (strength = 510 / nz) rounds twice, yet lands on the same setting
    # for every nz a float32 holds (the "10" of ggsample09, any short decimal in a file).
    assert_same_bits(normal_from_height(height, nz=nz, **opts), normal_from_height(height, strength=510.0 / nz, **opts))


@pytest.mark.parametrize("accelerated", [True, False], ids=["fast", "numpy"])
def test_the_default_is_nz_10_and_strength_51(accelerated):
    height = np.random.default_rng(24).integers(0, 256, (40, 56), dtype=np.uint8)
    default = normal_from_height(height, accelerated=accelerated)
    assert_same_bits(default, normal_from_height(height, nz=10, accelerated=accelerated))
    assert_same_bits(default, normal_from_height(height, strength=51, accelerated=accelerated))
    assert not np.array_equal(default, normal_from_height(height, strength=52, accelerated=accelerated))


@pytest.mark.parametrize("spelling", [{"strength": STRENGTH_RANGE[1] * 2}, {"nz": 510.0 / (STRENGTH_RANGE[0] / 2)}])
def test_one_range_for_both_spellings(spelling):
    name = next(iter(spelling))
    with pytest.raises(ValueError, match=name):
        normal_from_height(np.zeros((3, 3), np.uint8), **spelling)
