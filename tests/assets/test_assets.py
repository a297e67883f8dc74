"""Built-in procedural materials: layout, value policy, determinism, planet and brick rules."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.assets import BUILTIN, MaterialMaps, bricks, builtin, planet
from bumpkit.assets.noise import (
    GradientNoise3,
    fbm,
    ridged,
    tileable_fbm,
)
from bumpkit.errors import InputError

SIZES = {"planet": (512, 1024), "bricks": (512, 512), "cobblestones": (512, 512)}


@pytest.fixture(scope="module", params=sorted(BUILTIN))
def material(request: pytest.FixtureRequest) -> MaterialMaps:
    return builtin(request.param)


def _is_multiple_of_255(values: np.ndarray) -> bool:
    return bool(np.array_equal(np.round(values * 255) / 255, values))


# --- value policy shared by every material ------------------------------------------


def test_shapes_and_dtypes(material: MaterialMaps) -> None:
    h, w = SIZES[material.name]
    assert material.color.shape == (h, w, 4)
    assert material.height.shape == (h, w)
    assert material.color.dtype == np.float32
    assert material.height.dtype == np.float32


def test_values_in_unit_range_and_exact_8_bit(material: MaterialMaps) -> None:
    for values in (material.color, material.height):
        assert values.min() >= 0.0
        assert values.max() <= 1.0
        assert _is_multiple_of_255(values)
    assert np.all(material.color[..., 3] == 1.0)


def test_arrays_are_read_only(material: MaterialMaps) -> None:
    for values in (material.color, material.height):
        assert not values.flags.writeable
        with pytest.raises(ValueError):
            values[0, 0] = 0.5


def test_dataclass_is_frozen(material: MaterialMaps) -> None:
    with pytest.raises(AttributeError):
        material.name = "other"  # type: ignore[misc]


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_same_seed_gives_identical_maps(name: str) -> None:
    again = BUILTIN[name]()
    cached = builtin(name)
    assert again is not cached
    assert np.array_equal(again.color, cached.color)
    assert np.array_equal(again.height, cached.height)


def test_different_seed_gives_different_planet() -> None:
    other = planet(seed=10)
    assert not np.array_equal(other.height, builtin("planet").height)
    assert not np.array_equal(other.color, builtin("planet").color)


def test_different_seed_gives_different_bricks() -> None:
    other = bricks(seed=4)
    assert not np.array_equal(other.height, builtin("bricks").height)
    assert not np.array_equal(other.color, builtin("bricks").color)


# --- registry -------------------------------------------------------------------------


def test_registry_names() -> None:
    from bumpkit.assets import cobblestones

    assert BUILTIN == {"planet": planet, "bricks": bricks, "cobblestones": cobblestones}
    for name in BUILTIN:
        assert builtin(name).name == name


def test_builtin_is_cached() -> None:
    assert builtin("planet") is builtin("planet")
    assert builtin("bricks") is builtin("bricks")


def test_unknown_builtin_name() -> None:
    with pytest.raises(InputError) as info:
        builtin("x")
    assert str(info.value) == "unknown built-in material 'x'; choose from: bricks, cobblestones, planet"


@pytest.mark.parametrize(
    "call",
    [
        lambda: planet(seed=-1),
        lambda: planet(width=4),
        lambda: planet(height=0),
        lambda: planet(width=100.0),
        lambda: bricks(seed=-2),
        lambda: bricks(height=8),
    ],
)
def test_bad_arguments_are_input_errors(call) -> None:
    with pytest.raises(InputError):
        call()


# --- planet -----------------------------------------------------------------------------


def test_planet_sea_fraction() -> None:
    sea = builtin("planet").height == 0.0
    assert 0.5 <= sea.mean() <= 0.75


def test_planet_sea_is_blue_and_land_is_at_least_one_level() -> None:
    maps = builtin("planet")
    sea = maps.height == 0.0
    r, g, b = (maps.color[..., i] for i in range(3))
    assert np.all(b[sea] > r[sea])
    assert np.all(b[sea] >= g[sea])
    assert maps.height[~sea].min() >= np.float32(1 / 255)


def test_planet_land_has_relief() -> None:
    height = builtin("planet").height
    land = height[height > 0]
    assert 0.6 <= land.max() <= 1.0
    # Not a plateau: many distinct levels, most of them low.
    assert len(np.unique(land)) > 100
    assert np.median(land) < 0.4


def test_planet_has_deserts_greens_and_snow() -> None:
    maps = builtin("planet")
    land = maps.height > 0
    rgb = maps.color[..., :3][land]
    r, g, b = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    green = (g > r) & (g > b)
    sandy = (r > g) & (g > b) & (r > 0.6)
    white = rgb.min(axis=1) > 0.85
    for share in (green.mean(), sandy.mean(), white.mean()):
        assert share > 0.02


def test_planet_polar_rows_are_ice() -> None:
    maps = builtin("planet")
    for row in (0, -1):
        assert np.all(maps.height[row] > 0)
        assert np.all(maps.color[row, :, :3].min(axis=-1) > 0.8)


def test_planet_wraps_seamlessly_at_s_0_and_1() -> None:
    maps = builtin("planet")
    w = maps.height.shape[1]
    for values in (maps.height, maps.color[..., :3]):
        seam = np.abs(values[:, 0] - values[:, -1]).mean()
        far = np.abs(values[:, 0] - values[:, w // 2]).mean()
        neighbours = np.abs(np.diff(values, axis=1)).mean()
        assert seam < 0.1 * far
        assert seam < 2.0 * neighbours


def test_planet_does_not_pinch_at_the_poles() -> None:
    # Row 0 circles the pole at a tiny radius on the sphere, so sampling in 3-D makes it
    # nearly uniform; a map sampled in (s, t) would vary along it as much as anywhere.
    maps = builtin("planet")
    h = maps.height.shape[0]
    for values in (maps.height, maps.color[..., :3]):
        along_pole = np.abs(np.diff(values[0], axis=0)).mean()
        along_equator = np.abs(np.diff(values[h // 2], axis=0)).mean()
        assert along_pole < 0.25 * along_equator


def test_planet_small_size() -> None:
    maps = planet(seed=1, width=64, height=32)
    assert maps.color.shape == (32, 64, 4)
    assert maps.height.shape == (32, 64)
    assert _is_multiple_of_255(maps.color)
    assert _is_multiple_of_255(maps.height)
    assert maps.height.max() > 0.0
    assert np.any(maps.height == 0.0)


# --- bricks -----------------------------------------------------------------------------


def _wrap_difference(values: np.ndarray, axis: int) -> tuple[float, float]:
    first = np.take(values, 0, axis=axis)
    last = np.take(values, -1, axis=axis)
    wrap = float(np.abs(first - last).mean())
    typical = float(np.abs(np.diff(values, axis=axis)).mean())
    return wrap, typical


@pytest.mark.parametrize("axis", [0, 1])
def test_bricks_tile(axis: int) -> None:
    maps = builtin("bricks")
    for values in (maps.height, maps.color[..., :3]):
        wrap, typical = _wrap_difference(values, axis)
        assert wrap <= typical


def test_bricks_tile_when_not_square() -> None:
    maps = bricks(width=384, height=256)
    for axis in (0, 1):
        wrap, typical = _wrap_difference(maps.height, axis)
        assert wrap <= typical


def test_bricks_mortar_is_zero_and_faces_are_high() -> None:
    height = builtin("bricks").height
    h = height.shape[0]
    mortar = height == 0.0
    assert 0.08 <= mortar.mean() <= 0.3
    # Bed joints lie between the 8 courses, so the rows there are all mortar.
    for course in range(8):
        assert np.all(height[course * h // 8] == 0.0)
    faces = height[~mortar]
    assert 0.8 <= np.median(faces) <= 1.0
    assert faces.min() >= np.float32(1 / 255)


def test_bricks_mortar_is_grey_and_bricks_vary() -> None:
    maps = builtin("bricks")
    rgb = maps.color[..., :3]
    mortar = rgb[maps.height == 0.0]
    assert np.abs(mortar[:, 0] - mortar[:, 2]).mean() < 0.08
    assert np.abs(mortar - mortar.mean()).mean() < 0.1
    # Sample the middle of each brick in the top course: colours differ brick to brick.
    h, w = maps.height.shape
    centres = rgb[h // 16, (np.arange(4) * w // 4) + w // 8]
    assert len({tuple(c) for c in centres}) == 4
    assert np.all(centres[:, 0] > centres[:, 2])


def test_bricks_running_bond_offset() -> None:
    height = builtin("bricks").height
    h, w = height.shape
    mid_first = h // 16
    mid_second = 3 * h // 16
    # Head joints of one course fall at mid-brick in the next.
    assert height[mid_first, 0] == 0.0
    assert height[mid_second, 0] > 0.0
    assert height[mid_second, w // 8] == 0.0


# --- noise ------------------------------------------------------------------------------


def test_noise_is_seeded_and_bounded() -> None:
    rng = np.random.default_rng(0)
    x, y, z = rng.random((3, 20000)) * 50.0
    a = GradientNoise3(5).noise(x, y, z)
    assert np.array_equal(a, GradientNoise3(5).noise(x, y, z))
    assert not np.array_equal(a, GradientNoise3(6).noise(x, y, z))
    assert np.abs(a).max() <= np.sqrt(3) / 2
    assert 0.1 < a.std() < 0.3


def test_noise_is_zero_on_the_lattice() -> None:
    i = np.arange(-5.0, 6.0)
    assert np.all(GradientNoise3(1).noise(i, i[::-1], i * 2.0) == 0.0)


def test_noise_is_smooth() -> None:
    source = GradientNoise3(2)
    x = np.linspace(0.0, 10.0, 100001)
    values = source.noise(x, np.full_like(x, 0.3), np.full_like(x, 0.7))
    step = np.abs(np.diff(values)).max()
    assert step < 1e-3


def test_tileable_fbm_repeats() -> None:
    source = GradientNoise3(3)
    u = np.linspace(0.0, 1.0, 33)[None, :]
    v = np.linspace(0.0, 1.0, 17)[:, None]
    values = tileable_fbm(source, u, v, cells=(3, 2), octaves=3)
    assert np.allclose(values[:, 0], values[:, -1], atol=1e-12)
    assert np.allclose(values[0, :], values[-1, :], atol=1e-12)
    assert values.std() > 0.01


def test_fbm_and_ridged_ranges() -> None:
    source = GradientNoise3(4)
    x, y, z = np.random.default_rng(1).random((3, 5000)) * 4.0
    f = fbm(source, x, y, z, frequency=1.0, octaves=5)
    r = ridged(source, x, y, z, frequency=1.0, octaves=5)
    assert np.abs(f).max() < 0.9
    assert r.min() >= 0.0
    assert r.max() <= 1.0
    assert r.std() > 0.05
