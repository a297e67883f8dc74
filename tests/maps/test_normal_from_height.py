"""normal_from_height: known answers per kernel, conventions, options, dtype policy, fast = numpy."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from bumpkit.maps import (
    METHODS,
    blinn_offsets,
    height_to_normal,
    normal_from_height,
    nz_to_strength,
    strength_to_nz,
)
from bumpkit.maps.gradients import warm_up
from bumpkit.maps.normal_from_height import MATERIAL_NORMAL_MAPS, material_normal_map

BOTH = pytest.mark.parametrize("accelerated", [True, False], ids=["fast", "numpy"])

# The kernels as drawn in bumpkit.maps.kernels (x across, y down), with their norms; written
# out literally so the test does not share the implementation's tap tables.
KERNEL_X = {
    "central": (np.array([[-1, 0, 1]]), 2),
    "sobel": (np.array([[-1, 0, 1], [-2, 0, 2], [-1, 0, 1]]), 8),
    "scharr": (np.array([[-3, 0, 3], [-10, 0, 10], [-3, 0, 3]]), 32),
    "sobel5": (
        np.array(
            [
                [-1, -2, 0, 2, 1],
                [-4, -8, 0, 8, 4],
                [-6, -12, 0, 12, 6],
                [-4, -8, 0, 8, 4],
                [-1, -2, 0, 2, 1],
            ]
        ),
        128,
    ),
}


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    warm_up()


def correlate_wrap(height: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """sum_{j,i} k[j, i] h[r + j - cj, x + i - ci], wrapped, in float64."""
    out = np.zeros(height.shape, dtype=np.float64)
    cj, ci = kernel.shape[0] // 2, kernel.shape[1] // 2
    for j in range(kernel.shape[0]):
        for i in range(kernel.shape[1]):
            if kernel[j, i]:
                out += kernel[j, i] * np.roll(height, (cj - j, ci - i), axis=(0, 1))
    return out


def expected_normals(height01: np.ndarray, method: str, strength: float, y: str = "up") -> np.ndarray:
    """The documented formula in float64: normalize(-s Gx, +-s Gy, 1), Gy down the image."""
    kx, norm = KERNEL_X[method]
    gx = correlate_wrap(height01, kx) / norm
    gy = correlate_wrap(height01, kx.T) / norm
    v = np.stack([-strength * gx, (strength if y == "up" else -strength) * gy, np.ones_like(gx)], axis=-1)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# --- known answers ----------------------------------------------------------------


@BOTH
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
def test_flat_map_gives_straight_up(method, dtype, accelerated):
    height = np.full((7, 9), 3, dtype=dtype)
    out = normal_from_height(height, method=method, accelerated=accelerated)
    assert out.dtype == np.float32 and out.shape == (7, 9, 4)
    assert np.array_equal(out[..., :3], np.broadcast_to([0.0, 0.0, 1.0], (7, 9, 3)))


@BOTH
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("border", ["wrap", "clamp"])
@pytest.mark.parametrize("blur", [0.0, 1.5])
def test_one_row_or_column_is_a_map_of_identical_rows(method, border, blur, accelerated):
    """A 1xN (or Nx1, or 1x1) map is valid, the same minimum ``render --height`` takes: it
    is the map whose rows (columns) all equal it, whose differences across them are 0
    with either border; a single texel is flat, (0, 0, 1)."""
    row = (np.arange(6, dtype=np.float32) ** 2) / 25.0
    options = {"method": method, "border": border, "blur": blur, "strength": 3.0, "accelerated": accelerated}
    for line, repeated, pick in ((row[None, :], np.repeat(row[None, :], 9, 0), np.s_[4:5]),
                                 (row[:, None], np.repeat(row[:, None], 9, 1), np.s_[:, 4:5])):
        np.testing.assert_allclose(normal_from_height(line, **options), normal_from_height(repeated, **options)[pick],
                                   atol=1e-6)
        np.testing.assert_allclose(blinn_offsets(line, **options), blinn_offsets(repeated, **options)[pick], atol=1e-6)
    single = normal_from_height(np.full((1, 1), 0.7, np.float32), **options)
    np.testing.assert_array_equal(single, np.array([[[0.0, 0.0, 1.0, 0.7]]], np.float32))


@pytest.mark.parametrize("kind", MATERIAL_NORMAL_MAPS)
def test_a_single_texel_material_makes_a_flat_normal_map(kind):
    """What ``render --height one-texel.png`` draws with, for either material normal map."""
    out = material_normal_map(np.full((1, 1), 0.25, np.float32), nz=10.0, kind=kind)
    np.testing.assert_array_equal(out[..., :3], [[[0.0, 0.0, 1.0]]])


@BOTH
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("y", ["up", "down"])
def test_ramp_along_x_and_y(method, y, accelerated):
    a, s = 2.0 / 255.0, 40.0  # two grey levels per texel
    cols = np.arange(12, dtype=np.float64)
    ramp_x = np.tile(np.round(cols * a * 255).astype(np.uint8), (10, 1))
    out = normal_from_height(ramp_x, method=method, strength=s, border="clamp", y=y, accelerated=accelerated)
    want = np.array([-s * a, 0.0, 1.0]) / np.hypot(s * a, 1.0)
    # Interior texels (the clamp border bends the ramp at the edges).
    np.testing.assert_allclose(out[3:-3, 3:-3, :3], np.broadcast_to(want, (4, 6, 3)), atol=2e-7)

    ramp_down = ramp_x.T.copy()  # height grows down the image
    out = normal_from_height(ramp_down, method=method, strength=s, border="clamp", y=y, accelerated=accelerated)
    # Rising downwards = falling upwards: with y up the normal leans up the image (+y).
    ny = s * a if y == "up" else -s * a
    want = np.array([0.0, ny, 1.0]) / np.hypot(s * a, 1.0)
    np.testing.assert_allclose(out[3:-3, 3:-3, :3], np.broadcast_to(want, (6, 4, 3)), atol=2e-7)


@BOTH
@pytest.mark.parametrize("method", METHODS)
def test_single_raised_texel_is_the_kernel_response(method, accelerated):
    height = np.zeros((11, 13), np.uint8)
    height[5, 6] = 255
    s = 10.0
    offsets = blinn_offsets(height, method=method, strength=s, accelerated=accelerated)
    kx, norm = KERNEL_X[method]
    # The correlation of an impulse is the kernel mirrored about the texel.
    r = kx.shape[0] // 2
    c = kx.shape[1] // 2
    got_u = offsets[5 - r : 5 + r + 1, 6 - c : 6 + c + 1, 0]
    got_v = offsets[5 - c : 5 + c + 1, 6 - r : 6 + r + 1, 1]
    np.testing.assert_allclose(got_u, -s * kx[::-1, ::-1] / norm, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(got_v, s * kx.T[::-1, ::-1] / norm, rtol=1e-6, atol=1e-7)
    # Nothing outside the kernel's support.
    mask = np.ones(height.shape, bool)
    mask[5 - 2 : 5 + 3, 6 - 2 : 6 + 3] = False
    assert not offsets[mask].any()
    normals = normal_from_height(height, method=method, strength=s, accelerated=accelerated)
    np.testing.assert_allclose(normals[..., :3], expected_normals(height / 255.0, method, s), atol=3e-7)


@pytest.mark.parametrize("method", METHODS)
def test_random_map_matches_the_formula(method):
    rng = np.random.default_rng(7)
    height = rng.integers(0, 65536, (23, 31), dtype=np.uint16)
    out = normal_from_height(height, method=method, strength=3.0, y="down")
    np.testing.assert_allclose(out[..., :3], expected_normals(height / 65535.0, method, 3.0, "down"), atol=3e-7)
    np.testing.assert_allclose(out[..., 3], height / 65535.0, atol=1e-7)


# --- the ggsample09 route and the conventions --------------------------------------


def assert_bits_equal(a: np.ndarray, b: np.ndarray) -> None:
    assert a.dtype == b.dtype and a.shape == b.shape
    assert np.array_equal(a.view(np.uint32), b.view(np.uint32))


@BOTH
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32, np.float64])
def test_central_with_nz_is_ggsample09(dtype, accelerated):
    # Bit for bit for 8-bit heights (the homework's), whichever spelling and border inside;
    # ggsample09 converts other heights to 0..255 units first, so there only within rounding.
    rng = np.random.default_rng(3)
    if dtype in (np.uint8, np.uint16):
        height = rng.integers(0, np.iinfo(dtype).max + 1, (17, 29)).astype(dtype)
    else:
        height = rng.random((17, 29)).astype(dtype)
    for nz in (10.0, 2.5):
        expected = height_to_normal(height, nz=nz, accelerated=accelerated)
        flipped = expected.copy()
        flipped[..., 1] *= -1
        for spelling in ({"nz": nz}, {"strength": 510 / nz}):
            for y, want in (("down", expected), ("up", flipped)):
                got = normal_from_height(height, method="central", y=y, accelerated=accelerated, **spelling)
                if dtype != np.uint8:
                    np.testing.assert_allclose(got, want, rtol=0, atol=4e-6)
                    continue
                assert_bits_equal(got, want)
                clamped = normal_from_height(height, method="central", border="clamp", y=y, **spelling)
                assert_bits_equal(clamped[1:-1, 1:-1], want[1:-1, 1:-1])


def test_strength_and_nz_are_the_same_slope():
    assert nz_to_strength(10) == 51.0 and strength_to_nz(51.0) == 10.0
    height = np.random.default_rng(4).integers(0, 256, (16, 16), dtype=np.uint8)
    assert_bits_equal(normal_from_height(height, nz=4.0), normal_from_height(height, strength=510 / 4.0))
    # The default strength is ggsample09's nz = 10 (the y convention aside).
    assert_bits_equal(normal_from_height(height, y="down"), height_to_normal(height))
    with pytest.raises(ValueError, match="not both"):
        normal_from_height(height, nz=10, strength=51)


@pytest.mark.parametrize("method", METHODS)
def test_y_flip_negates_green_only(method):
    height = np.random.default_rng(5).integers(0, 256, (19, 21), dtype=np.uint8)
    up = normal_from_height(height, method=method)
    down = normal_from_height(height, method=method, y="down")
    assert np.array_equal(up[..., 1], -down[..., 1])
    assert np.array_equal(up[..., [0, 2, 3]], down[..., [0, 2, 3]])
    assert np.abs(up[..., 1]).max() > 0.1


@pytest.mark.parametrize("method", METHODS)
def test_invert_mirrors_the_slopes_and_the_alpha(method):
    height = np.random.default_rng(6).integers(0, 256, (12, 14), dtype=np.uint8)
    plain = normal_from_height(height, method=method)
    inverted = normal_from_height(height, method=method, invert=True)
    np.testing.assert_array_equal(inverted[..., :2], -plain[..., :2])
    np.testing.assert_array_equal(inverted[..., 2], plain[..., 2])
    np.testing.assert_allclose(inverted[..., 3], 1.0 - height / 255.0, atol=1e-7)
    same = normal_from_height(np.uint8(255) - height, method=method)
    np.testing.assert_allclose(inverted[..., :3], same[..., :3], atol=1e-7)


@pytest.mark.parametrize("method", METHODS)
def test_wrap_makes_opposite_borders_continuous(method):
    # A tileable height: shifting it by half a tile shifts the normals the same way, so
    # the texels along each border are computed exactly as interior ones.
    rows, cols = 24, 32
    r, x = np.mgrid[0:rows, 0:cols]
    height = (127.5 + 120 * np.sin(2 * np.pi * x / cols) * np.cos(4 * np.pi * r / rows)).round().astype(np.uint8)
    out = normal_from_height(height, method=method)
    rolled = normal_from_height(np.roll(height, (rows // 2, cols // 2), axis=(0, 1)), method=method)
    assert np.array_equal(np.roll(out, (rows // 2, cols // 2), axis=(0, 1)), rolled)
    # Across the seam the normals change no more than between interior neighbours.
    seam = np.abs(out[:, 0, :3] - out[:, -1, :3]).max()
    interior = np.abs(np.diff(out[:, :, :3], axis=1)).max()
    assert seam <= interior + 1e-6
    clamped = normal_from_height(height, method=method, border="clamp")
    radius = 2 if method == "sobel5" else 1
    inner = (slice(radius, -radius), slice(radius, -radius))
    assert np.array_equal(clamped[inner], out[inner])
    assert not np.array_equal(clamped[:, 0], out[:, 0])


def test_clamp_repeats_the_edge_texel():
    height = np.array([[0, 10, 30, 60]], np.uint8).repeat(3, axis=0)
    off = blinn_offsets(height, strength=255.0, border="clamp")
    # Clamp: h[-1] = h[0], h[4] = h[3]; central differences over two texels.
    np.testing.assert_allclose(off[1, :, 0], -np.array([10 - 0, 30 - 0, 60 - 10, 60 - 30]) / 2.0, rtol=1e-6)
    wrapped = blinn_offsets(height, strength=255.0)
    np.testing.assert_allclose(wrapped[1, :, 0], -np.array([10 - 60, 30 - 0, 60 - 10, 0 - 30]) / 2.0, rtol=1e-6)


# --- dtype policy and 16 bits ---------------------------------------------------------


def test_eight_and_sixteen_bit_inputs_agree_and_sixteen_keeps_its_precision():
    rng = np.random.default_rng(8)
    h8 = rng.integers(0, 256, (15, 15), dtype=np.uint8)
    h16 = h8.astype(np.uint16) * np.uint16(257)  # the same heights, k / 255
    for method in METHODS:
        np.testing.assert_allclose(
            normal_from_height(h16, method=method), normal_from_height(h8, method=method), atol=2e-7
        )
    # A 16-bit ramp of one sample per texel (1/65535) is below 8-bit resolution, yet
    # gives the exact slope: nothing is quantised to 8 bits before differencing.
    fine = np.tile(np.arange(30000, 30016, dtype=np.uint16), (6, 1))
    out = normal_from_height(fine, strength=65535.0, border="clamp")
    np.testing.assert_allclose(out[2, 3:-3, :3], np.broadcast_to([-1, 0, 1] / np.sqrt(2), (10, 3)), atol=2e-7)
    assert np.unique(out[2, 3:-3, 0]).size == 1


@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64, ">u2"])
def test_float_and_byte_swapped_inputs(dtype):
    base = np.random.default_rng(9).integers(0, 256, (9, 10), dtype=np.uint8)
    if dtype == ">u2":
        height = (base.astype(np.uint16) * 257).astype(">u2")
    else:
        height = (base / 255.0).astype(dtype)
    tolerance = 2e-3 if dtype == np.float16 else 3e-6  # float16 holds k / 255 to 11 bits
    np.testing.assert_allclose(normal_from_height(height), normal_from_height(base), atol=tolerance)


@pytest.mark.parametrize(
    "height, message",
    [
        (np.zeros((4, 4), np.int32), "dtype"),
        (np.zeros((4, 4, 3), np.uint8), "2-D"),
        (np.zeros((0, 5), np.uint8), "5x0 texels is empty"),
        (np.array([[0.0, np.nan], [0.0, 0.0]]), "non-finite"),
    ],
)
def test_bad_heights_raise_one_line(height, message):
    with pytest.raises(ValueError, match=message) as info:
        normal_from_height(height)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"method": "prewitt"}, "method"),
        ({"y": "left"}, "y must"),
        ({"border": "mirror"}, "border"),
        ({"strength": -1}, "strength"),
        ({"nz": 0}, "nz"),
        ({"blur": -0.5}, "blur"),
        ({"alpha": "keep"}, "alpha"),
        ({"alpha": np.zeros((3, 3))}, "does not match"),
    ],
)
def test_bad_options_raise(options, message):
    with pytest.raises(ValueError, match=message):
        normal_from_height(np.zeros((4, 4), np.uint8), **options)


def test_options_are_keyword_only():
    with pytest.raises(TypeError):
        normal_from_height(np.zeros((4, 4), np.uint8), "sobel")  # type: ignore[misc]


# --- alpha, blur, every option changes the output -----------------------------------


def test_alpha_policies():
    height = np.random.default_rng(10).integers(0, 256, (8, 8), dtype=np.uint8)
    assert normal_from_height(height, alpha="none").shape == (8, 8, 3)
    kept = np.random.default_rng(11).integers(0, 65536, (8, 8), dtype=np.uint16)
    out = normal_from_height(height, alpha=kept)
    np.testing.assert_allclose(out[..., 3], kept / 65535.0, atol=1e-7)
    with_height = normal_from_height(height)
    np.testing.assert_allclose(with_height[..., 3], height / 255.0, atol=1e-7)
    assert np.array_equal(out[..., :3], with_height[..., :3])


def test_blur_smooths_the_slopes_but_not_the_alpha():
    height = np.zeros((21, 21), np.uint8)
    height[10, 10] = 255
    sharp = normal_from_height(height, strength=2.0)
    soft = normal_from_height(height, strength=2.0, blur=1.5)
    assert np.abs(soft[..., 0]).max() < 0.5 * np.abs(sharp[..., 0]).max()
    assert np.count_nonzero(np.abs(soft[..., 0]) > 1e-4) > 4 * np.count_nonzero(np.abs(sharp[..., 0]) > 1e-4)
    assert np.array_equal(soft[..., 3], sharp[..., 3])
    flat = normal_from_height(np.full((9, 9), 77, np.uint8), blur=2.0)
    np.testing.assert_allclose(flat[..., :3], np.broadcast_to([0, 0, 1], (9, 9, 3)), atol=1e-6)


def test_every_option_changes_the_output():
    r, x = np.mgrid[0:24, 0:24]
    height = (100 + 80 * np.sin(x / 2.3) * np.cos(r / 3.1) + 20 * (x > 12)).astype(np.uint8)
    base = normal_from_height(height)
    variants = {
        "method=sobel": normal_from_height(height, method="sobel"),
        "method=scharr": normal_from_height(height, method="scharr"),
        "method=sobel5": normal_from_height(height, method="sobel5"),
        "strength": normal_from_height(height, strength=20.0),
        "nz": normal_from_height(height, nz=5.0),
        "invert": normal_from_height(height, invert=True),
        "clamp": normal_from_height(height, border="clamp"),
        "y=down": normal_from_height(height, y="down"),
        "blur": normal_from_height(height, blur=1.0),
        "alpha=kept": normal_from_height(height, alpha=np.full((24, 24), 9, np.uint8)),
    }
    for name, out in variants.items():
        assert out.shape == base.shape and not np.array_equal(out, base), name
    assert normal_from_height(height, alpha="none").shape[2] == 3


# --- fast path = numpy reference, memory ---------------------------------------------


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("border", ["wrap", "clamp"])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
@pytest.mark.parametrize("shape", [(1, 1), (1, 6), (5, 1), (2, 2), (3, 5), (33, 47)])
def test_fast_path_is_bit_identical_to_numpy(method, border, dtype, shape):
    rng = np.random.default_rng(hash((method, border, shape)) % 2**32)
    if dtype == np.float32:
        height = rng.random(shape, dtype=np.float32)
    else:
        height = rng.integers(0, np.iinfo(dtype).max + 1, shape).astype(dtype)
    for options in ({}, {"invert": True, "y": "down", "strength": 7.5}, {"blur": 0.8}):
        fast = normal_from_height(height, method=method, border=border, **options)
        slow = normal_from_height(height, method=method, border=border, accelerated=False, **options)
        assert_bits_equal(fast, slow)
        fast = blinn_offsets(height, method=method, border=border, **options)
        slow = blinn_offsets(height, method=method, border=border, accelerated=False, **options)
        assert_bits_equal(fast, slow)


@pytest.mark.parametrize("method", ["central", "sobel"])
def test_peak_memory_is_within_twice_the_output(method):
    height = np.random.default_rng(12).integers(0, 256, (1024, 1024), dtype=np.uint8)
    normal_from_height(height[:8, :8], method=method)  # compile outside the measurement
    tracemalloc.start()
    try:
        out = normal_from_height(height, method=method)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak <= 2 * out.nbytes
