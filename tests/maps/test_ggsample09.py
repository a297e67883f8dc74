"""Known answers and bit-identity for the ggsample09 height-to-normal bake."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpkit.maps import ggsample09
from bumpkit.maps import (
    accelerated_available,
    height_to_normal,
    height_to_normal_reference,
    warm_up,
)

BOTH = pytest.mark.parametrize("accelerated", [True, False], ids=["fast", "numpy"])


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    # Compile (or load from numba's cache) once, so no single test pays for the JIT.
    warm_up()


def expected_normal(nx: float, ny: float, nz: float) -> np.ndarray:
    v = np.array([nx, ny, nz], dtype=np.float64)
    return v / np.linalg.norm(v)


def assert_bits_equal(a: np.ndarray, b: np.ndarray) -> None:
    assert a.dtype == b.dtype == np.float32
    assert a.shape == b.shape
    # Compare the bit patterns: array_equal alone would accept -0.0 for +0.0.
    assert np.array_equal(a.view(np.uint32), b.view(np.uint32))


def test_accelerated_path_is_available():
    # The project depends on numba; if this fails, the fast-path tests below test numpy.
    assert accelerated_available()


# --- known answers ---------------------------------------------------------------


@BOTH
@pytest.mark.parametrize("value", [0, 77, 255])
def test_flat_map_gives_up_normal_and_height(accelerated, value):
    out = height_to_normal(np.full((4, 6), value, np.uint8), accelerated=accelerated)
    assert out.shape == (4, 6, 4) and out.dtype == np.float32
    assert np.array_equal(out[..., :3], np.broadcast_to([0, 0, 1], (4, 6, 3)))
    assert np.all(out[..., 3] == np.float32(value) / np.float32(255))


@BOTH
@pytest.mark.parametrize("a", [1, 3, 12])
def test_horizontal_ramp(accelerated, a):
    width = 20
    height = np.tile(np.arange(width, dtype=np.uint8) * a, (5, 1))
    out = height_to_normal(height, accelerated=accelerated)
    # h[x-1] - h[x+1] = -2a: the normal leans left, against the slope.
    np.testing.assert_allclose(
        out[:, 1:-1, :3], np.broadcast_to(expected_normal(-2 * a, 0, 10), (5, width - 2, 3)),
        atol=1e-6,
    )
    # The seam sees the wrapped neighbour: x = 0 reads h[W-1] on its left.
    np.testing.assert_allclose(out[:, 0, :3], [expected_normal(a * (width - 2), 0, 10)] * 5, atol=1e-6)
    np.testing.assert_allclose(out[:, -1, :3], [expected_normal(a * (width - 2), 0, 10)] * 5, atol=1e-6)
    np.testing.assert_allclose(out[..., 3], height / 255.0, atol=1e-7)


@BOTH
@pytest.mark.parametrize("a", [1, 5])
def test_vertical_ramp(accelerated, a):
    rows = 16
    height = np.tile((np.arange(rows, dtype=np.uint8) * a)[:, None], (1, 3))
    out = height_to_normal(height, accelerated=accelerated)
    # Height grows down the image; ny = h(row above) - h(row below) = -2a.
    np.testing.assert_allclose(
        out[1:-1, :, :3], np.broadcast_to(expected_normal(0, -2 * a, 10), (rows - 2, 3, 3)),
        atol=1e-6,
    )
    np.testing.assert_allclose(out[0, :, :3], [expected_normal(0, a * (rows - 2), 10)] * 3, atol=1e-6)


@BOTH
def test_nz_scales_the_tilt(accelerated):
    height = np.tile(np.arange(8, dtype=np.uint8) * 2, (3, 1))
    out = height_to_normal(height, nz=1.0, accelerated=accelerated)
    np.testing.assert_allclose(out[1, 3, :3], expected_normal(-4, 0, 1), atol=1e-6)
    out = height_to_normal(height, nz=250.0, accelerated=accelerated)
    np.testing.assert_allclose(out[1, 3, :3], expected_normal(-4, 0, 250), atol=1e-6)


@BOTH
def test_single_bump_signs(accelerated):
    height = np.zeros((7, 9), np.uint8)
    height[3, 4] = 200
    out = height_to_normal(height, accelerated=accelerated)
    tilt = expected_normal(200, 0, 10)
    # Right of the bump the height decreases to the right: +x.
    np.testing.assert_allclose(out[3, 5, :3], tilt, atol=1e-6)
    np.testing.assert_allclose(out[3, 3, :3], tilt * [-1, 1, 1], atol=1e-6)
    # Below the bump the height decreases going down: +y (y points up the image).
    np.testing.assert_allclose(out[4, 4, :3], tilt[[1, 0, 2]], atol=1e-6)
    np.testing.assert_allclose(out[2, 4, :3], tilt[[1, 0, 2]] * [1, -1, 1], atol=1e-6)
    # Central differences skip the texel itself, and diagonals are not neighbours.
    touched = {(3, 5), (3, 3), (4, 4), (2, 4)}
    for r in range(7):
        for x in range(9):
            if (r, x) not in touched:
                assert out[r, x, :3].tolist() == [0.0, 0.0, 1.0], (r, x)
    assert out[3, 4, 3] == np.float32(200) / np.float32(255)


@BOTH
@pytest.mark.parametrize("corner", [(0, 0), (0, -1), (-1, 0), (-1, -1)], ids=["tl", "tr", "bl", "br"])
def test_wrap_around_all_borders(accelerated, corner):
    rows, cols, v = 5, 7, 90
    height = np.zeros((rows, cols), np.uint8)
    r0, x0 = corner[0] % rows, corner[1] % cols
    height[r0, x0] = v
    out = height_to_normal(height, accelerated=accelerated)
    tilt = expected_normal(v, 0, 10)
    expected = {
        (r0, (x0 + 1) % cols): tilt,
        (r0, (x0 - 1) % cols): tilt * [-1, 1, 1],
        ((r0 + 1) % rows, x0): tilt[[1, 0, 2]],
        ((r0 - 1) % rows, x0): tilt[[1, 0, 2]] * [1, -1, 1],
    }
    # Each of the four lies across a border from the corner texel.
    assert sum(1 for (r, x) in expected if abs(r - r0) > 1 or abs(x - x0) > 1) == 2
    for r in range(rows):
        for x in range(cols):
            want = expected.get((r, x), np.array([0.0, 0.0, 1.0]))
            np.testing.assert_allclose(out[r, x, :3], want, atol=1e-6, err_msg=str((r, x)))


@BOTH
def test_tiny_sizes_wrap_onto_themselves(accelerated):
    # One column: left and right neighbours are the texel itself, so nx = 0.
    out = height_to_normal(np.array([[10], [50], [90]], np.uint8), accelerated=accelerated)
    np.testing.assert_allclose(out[1, 0, :3], expected_normal(0, -80, 10), atol=1e-6)
    np.testing.assert_allclose(out[0, 0, :3], expected_normal(0, 90 - 50, 10), atol=1e-6)
    # Two columns: both neighbours are the other column.
    out = height_to_normal(np.array([[0, 100]], np.uint8), accelerated=accelerated)
    assert out[..., :3].tolist() == [[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]]
    out = height_to_normal(np.array([[42]], np.uint8), accelerated=accelerated)
    assert out[0, 0].tolist() == [0.0, 0.0, 1.0, np.float32(42) / np.float32(255)]


@BOTH
def test_dtypes_agree_on_exact_grey_levels(accelerated):
    rng = np.random.default_rng(5)
    levels = rng.permutation(np.tile(np.arange(256), 2)).reshape(16, 32)
    want = height_to_normal(levels.astype(np.uint8), accelerated=accelerated)
    inputs = {
        "uint16": (levels * 257).astype(np.uint16),
        "float32": (levels / 255).astype(np.float32),
        "float64": levels / 255,
    }
    for name, h in inputs.items():
        got = height_to_normal(h, accelerated=accelerated)
        assert np.array_equal(got, want), name


@BOTH
def test_float16_is_treated_as_its_float32_value(accelerated):
    h = np.random.default_rng(2).random((9, 11)).astype(np.float16)
    assert_bits_equal(
        height_to_normal(h, accelerated=accelerated),
        height_to_normal_reference(h.astype(np.float32)),
    )


@BOTH
def test_float_within_tolerance_is_clamped(accelerated):
    h = np.array([[0.5, 1.0 + 5e-7, -5e-7, 1.0]], np.float64)
    out = height_to_normal(h, accelerated=accelerated)
    assert out[0, :, 3].tolist() == [np.float32(127.5) / np.float32(255), 1.0, 0.0, 1.0]


# --- fast path == reference, bit for bit -------------------------------------------

SHAPES = [(1, 1), (1, 2), (2, 1), (2, 2), (1, 13), (13, 1), (3, 5), (17, 31), (64, 9)]


def random_height(rng: np.random.Generator, shape, dtype) -> np.ndarray:
    if dtype == np.uint8:
        return rng.integers(0, 256, shape, dtype=np.uint8)
    if dtype == np.uint16:
        return rng.integers(0, 65536, shape, dtype=np.uint16)
    return rng.random(shape).astype(dtype)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32, np.float64, np.float16])
@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_fast_equals_reference_explicit(shape, dtype):
    rng = np.random.default_rng(hash((shape, np.dtype(dtype).str)) % 2**32)
    for nz in (10.0, 0.3, 77.7):
        h = random_height(rng, shape, dtype)
        assert_bits_equal(height_to_normal(h, nz=nz), height_to_normal_reference(h, nz=nz))


def test_fast_equals_reference_on_awkward_floats():
    # Signed zeros, subnormals and near-equal neighbours stress the float32 rounding.
    values = np.array(
        [0.0, -0.0, 1e-45, 1e-40, 1e-30, 1e-8, 0.5, np.nextafter(0.5, 1), 1 - 1e-7, 1.0],
        np.float64,
    )
    rng = np.random.default_rng(11)
    for dtype in (np.float32, np.float64):
        h = rng.choice(values, (12, 10)).astype(dtype)
        assert_bits_equal(height_to_normal(h), height_to_normal_reference(h))


def test_fast_path_accepts_views_and_foreign_byte_order():
    rng = np.random.default_rng(3)
    base = rng.integers(0, 65536, (20, 30), dtype=np.uint16)
    for h in (base.T, base[::2, 1::3], base.astype(">u2"), (base / 65535.0).astype(">f8")):
        assert_bits_equal(height_to_normal(h), height_to_normal_reference(np.array(h)))
    u8 = rng.integers(0, 256, (20, 30), dtype=np.uint8)
    assert_bits_equal(height_to_normal(u8[:, ::-1]), height_to_normal_reference(u8[:, ::-1].copy()))


def test_result_is_a_fresh_array():
    h = np.full((3, 3), 9, np.uint8)
    a, b = height_to_normal(h), height_to_normal(h)
    assert not np.shares_memory(a, b) and a.flags.c_contiguous and a.flags.writeable
    a[...] = 0  # must not poison the cached uint8 tables
    assert np.array_equal(height_to_normal(h), b)


def test_falls_back_to_numpy_without_numba(monkeypatch):
    monkeypatch.setattr(ggsample09, "_fast", lambda: None)
    h = np.random.default_rng(4).random((5, 6), dtype=np.float32)
    assert_bits_equal(height_to_normal(h), height_to_normal_reference(h))
    assert not ggsample09.accelerated_available()
    warm_up()


_dims = st.integers(1, 24)
_shapes = st.tuples(_dims, _dims)


@st.composite
def height_maps(draw):
    shape = draw(_shapes)
    kind = draw(st.sampled_from(["uint8", "uint16", "float32", "float64"]))
    dtype = np.dtype(kind)
    if dtype.kind == "u":
        elements = st.integers(0, np.iinfo(dtype).max)
    else:
        elements = st.floats(0.0, 1.0, width=dtype.itemsize * 8, allow_subnormal=True)
    return draw(hnp.arrays(dtype, shape, elements=elements))


@settings(max_examples=150, deadline=None)
@given(height=height_maps(), nz=st.floats(0.05, 500.0))
def test_property_fast_is_reference_and_unit_length(height, nz):
    fast = height_to_normal(height, nz=nz)
    assert_bits_equal(fast, height_to_normal_reference(height, nz=nz))
    assert np.isfinite(fast).all()
    length = np.sqrt((fast[..., :3].astype(np.float64) ** 2).sum(axis=-1))
    np.testing.assert_allclose(length, 1.0, atol=1e-6)
    assert (fast[..., 2] > 0).all()
    assert ((fast[..., 3] >= 0) & (fast[..., 3] <= 1)).all()


# --- validation --------------------------------------------------------------------

BAD_HEIGHTS = {
    "1-D": (np.zeros(5, np.uint8), "2-D"),
    "3-D": (np.zeros((2, 2, 1), np.uint8), "2-D"),
    "no rows": (np.zeros((0, 4), np.uint8), "empty"),
    "no columns": (np.zeros((4, 0), np.float32), "empty"),
    "NaN": (np.array([[0.5, np.nan]]), "non-finite"),
    "inf": (np.array([[0.5], [np.inf]], np.float32), "non-finite"),
    "-inf": (np.array([[-np.inf, 0.5]]), "non-finite"),
    "above 1": (np.array([[0.5, 1.0 + 2e-6]]), r"\[0, 1\]"),
    "below 0": (np.array([[-2e-6, 0.5]], np.float32), r"\[0, 1\]"),
    "int32": (np.zeros((2, 2), np.int32), "dtype"),
    "bool": (np.zeros((2, 2), bool), "dtype"),
    "complex": (np.zeros((2, 2), complex), "dtype"),
}


@BOTH
@pytest.mark.parametrize("name", list(BAD_HEIGHTS))
def test_bad_height_raises(accelerated, name):
    height, pattern = BAD_HEIGHTS[name]
    with pytest.raises(ValueError, match=pattern) as info:
        height_to_normal(height, accelerated=accelerated)
    assert "\n" not in str(info.value)
    with pytest.raises(ValueError, match=pattern):
        height_to_normal_reference(height)


@BOTH
@pytest.mark.parametrize("nz", [0.0, -1.0, float("nan"), float("inf"), 1e-9, 1e9, "ten", None])
def test_bad_nz_raises(accelerated, nz):
    with pytest.raises(ValueError, match="nz") as info:
        height_to_normal(np.zeros((2, 2), np.uint8), nz=nz, accelerated=accelerated)
    assert "\n" not in str(info.value)


def test_options_are_keyword_only():
    with pytest.raises(TypeError):
        height_to_normal(np.zeros((2, 2), np.uint8), 10.0)  # type: ignore[misc]
    with pytest.raises(TypeError):
        height_to_normal_reference(np.zeros((2, 2), np.uint8), 10.0)  # type: ignore[misc]


def test_import_pulls_in_neither_opengl_nor_numba():
    code = (
        "import sys, bumpkit.maps; "
        "print(sorted(m for m in ('moderngl', 'glcontext', 'OpenGL', 'numba') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    # numba is imported on the first accelerated call, not at import time.
    assert done.stdout.strip() == "[]"
