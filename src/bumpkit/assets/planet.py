"""A procedural planet in the layout of the ggsample09 homework textures.

The maps are equirectangular, in the sphere's own texture mapping (docs/lecture/10-ggsample09.md): for
column x and row r of a W x H map, ``s = (x + 0.5) / W``, ``t = (r + 0.5) / H``,
``phi = pi t``, ``theta = -2 pi s`` and the texel shows the sphere point
``(sin phi cos theta, cos phi, sin phi sin theta)``. Row 0 is the top of the image and the
north pole (y = +1); t grows downwards. All noise is sampled in 3-D at those points, so the
maps join seamlessly at s = 0 / 1 and do not pinch at the poles.

The height map follows the original program's convention that seas are exactly 0 (the
shader adds its specular highlight only there, ``step(alpha, 0.0)``) and land is at least
1/255, so the two stay apart until texture filtering blends them at the coast.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.assets.noise import (
    GradientNoise3,
    MaterialMaps,
    frozen,
    levels_to_float,
    quantise,
    quantise_levels,
    ridged_sum,
    smoothstep,
)
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

__all__ = ["planet"]

# Share of the sphere's area covered by continents; polar ice adds a few per cent. By
# texel count (the equirectangular layout over-represents the poles) land comes out at
# roughly 35-45 %.
_CONTINENT_AREA = 0.30
# Lattice cells narrower than this many texels alias instead of adding detail.
_MIN_CELL_TEXELS = 1.5
_MIN_OCTAVES = 4
# Samples per lattice cell needed before an octave may be evaluated on a coarser grid and
# interpolated: the error then averages under 5 % of the octave's amplitude, less than the
# next octave adds, and too small to see in the summed field.
_SAMPLES_PER_CELL = 4.0
_MAX_DECIMATION = 16
# |noise| <= sqrt(3)/2 for 3-D gradient noise with unit gradients; rounded up.
_NOISE_BOUND = 0.9


def planet(*, seed: int = 9, width: int = 1024, height: int = 512) -> MaterialMaps:
    """Generate the planet's colour and height maps (equirectangular, ggsample09 layout).

    Parameters
    ----------
    seed : int
        Non-negative; the same seed gives bit-identical maps on any machine.
    width, height : int
        Map size in texels, 8..16384 each; the original textures are 1024 x 512.

    Returns
    -------
    MaterialMaps
        ``color`` (H, W, 4) RGBA and ``height`` (H, W), float32 multiples of 1/255, with
        row 0 = top = north pole (t grows downwards). Seas have height exactly 0 and blue
        colours shaded by depth; land has height >= 1/255, rising inland to ridged
        mountain ranges whose highest peak is 230/255, coloured by elevation and latitude
        (beaches, greens, deserts, brown mountains, snow). Ice caps around both poles
        count as land. Alpha is 1.

    Raises
    ------
    InputError
        For a negative seed or a size out of range.
    """
    _check_args(seed, width, height)
    grid = _SphereGrid(width, height)
    shape_noise = GradientNoise3([seed, 1])
    relief_noise = GradientNoise3([seed, 2])
    climate_noise = GradientNoise3([seed, 3])

    above = _continents(grid, shape_noise)
    land_mask = above > 0.0
    polar = np.abs(grid.y)
    climate = grid.fbm(climate_noise, 1.5, 4, gain=0.55)
    # The ice edge wanders between about 70 and 80 degrees of latitude.
    ice_edge = np.minimum(0.965 + 0.12 * climate, 0.99)
    solid_mask = land_mask | (polar > ice_edge)
    solid = np.flatnonzero(solid_mask)
    water = np.flatnonzero(~solid_mask)

    # Everything below works on flat arrays over the land (and ice) texels only.
    lat = polar.reshape(-1)[solid // width]
    edge = ice_edge.reshape(-1)[solid]
    is_ice = lat > edge
    up = above.reshape(-1)[solid]
    # Inland distance proxy: 0 at the coast, 1 at the top few per cent of the field.
    inland_scale = max(float(np.quantile(up[up > 0.0][::5], 0.97)), 1e-9)
    inland = np.clip(up / inland_scale, 0.0, 1.0)

    ridge_octaves = grid.octaves_at(relief_noise, 2.0, 7, solid)
    ridges = ridged_sum(ridge_octaves, 0.5, 2.2)
    belts = grid.fbm(relief_noise, 1.2, 3, first=10).reshape(-1)[solid]
    rise = smoothstep(0.02, 0.3, inland)
    # Mountains stand on the crests of the ridged field, inside belts of a slower noise
    # (ranges, not a uniform rash of peaks), and away from the coast.
    mountains = smoothstep(0.4, 0.95, ridges) * smoothstep(-0.15, 0.15, belts) * rise
    lowland = 0.05 * np.sqrt(inland) + 0.05 * inland + 0.1 * ridges * rise
    detail = 0.012 * (ridge_octaves[-1] + ridge_octaves[-2])
    relief = lowland + 0.8 * mountains * np.sqrt(mountains) + detail
    ice_relief = (
        0.04
        + 0.25 * (lat - edge)
        + 0.04 * (ridge_octaves[2] + 0.5 * ridge_octaves[3])
        + 0.3 * detail
    )
    relief = np.where(is_ice, np.maximum(ice_relief, relief), relief)
    peak = max(float(relief.max()), 1e-9)
    levels = np.zeros(width * height, dtype=np.intp)
    # Land starts at level 1 so that it never reads as sea (height 0).
    levels[solid] = 1 + quantise_levels(relief * (0.9 * 254.0 / 255.0 / peak))

    rgb = np.empty((width * height, 3))
    depth = -above.reshape(-1)[water]
    depth_scale = max(float(np.quantile(depth[::5], 0.9)), 1e-9)
    ripple = grid.fbm(shape_noise, 3.0, 3, first=16).reshape(-1)[water]
    rgb[water] = _sea_colors(depth / depth_scale, ripple)
    moisture = climate.reshape(-1)[solid]
    elevation = levels[solid] / 255.0
    land_rgb = _land_colors(elevation, inland, lat, moisture, ridge_octaves[-1])
    rgb[solid] = np.where(is_ice[:, None], _ice_colors(ridge_octaves[-2]), land_rgb)

    color = np.ones((height, width, 4), dtype=np.float32)
    color[..., :3] = quantise(rgb).reshape(height, width, 3)
    return MaterialMaps(
        name="planet",
        color=frozen(color),
        height=frozen(levels_to_float(levels).reshape(height, width)),
    )


def _continents(grid: _SphereGrid, source: GradientNoise3) -> np.ndarray:
    """The continent field minus sea level, (H, W): > 0 on land, <= 0 at sea.

    fBm whose coarse octaves are domain-warped into peninsulas and gulfs. The fine octaves
    can move the coastline only within a narrow band of the coarse field, so they are
    evaluated in that band alone; elsewhere they would change nothing that is used.
    """
    warp = _warp_field(grid, source)
    plan = grid.plan(1.1, 8)
    norm = sum(0.5**k for k, _, _ in plan)
    coarse: dict[int, np.ndarray] = {}
    fine = []
    for k, f, d in plan:
        if d > 1:
            part = (0.5**k / norm) * grid.octave(source, k, f, d, warp=warp)
            coarse[d] = coarse[d] + part if d in coarse else part
        else:
            fine.append((k, f))
    field = grid.collapse(coarse)
    field -= grid.area_quantile(field, 1.0 - _CONTINENT_AREA)
    reach = _NOISE_BOUND * sum(0.5**k / norm for k, _ in fine)
    coast = np.flatnonzero(np.abs(field) < reach)
    flat = field.reshape(-1)
    for k, f in fine:
        flat[coast] += (0.5**k / norm) * grid.octave_at(source, k, f, coast)
    return field


def _check_args(seed: int, width: int, height: int) -> None:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(Text(N_("planet seed must be a non-negative integer, got {seed}"), seed=repr(seed)))
    for label, value in (("width", width), ("height", height)):
        integral = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
        if not integral or not 8 <= value <= 16384:
            raise InputError(Text(N_("planet {label} must be an integer in 8..16384, got {value}"), label=label, value=repr(value)))


def _sin_cos_turns(turns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sin and cos of ``2 pi turns`` by range reduction and Taylor polynomials.

    Plain float64 arithmetic only, so the result is the same on every machine, which
    vectorised libm ``sin``/``cos`` do not promise.
    """
    u = turns - np.floor(turns + 0.5)
    # Fold [-1/2, 1/2) into [-1/4, 1/4] with sin(pi - a) = sin a, cos(pi - a) = -cos a.
    folded = np.abs(u) > 0.25
    u = np.where(folded, np.where(u > 0.0, 0.5 - u, -0.5 - u), u)
    a = u * (2.0 * math.pi)
    a2 = a * a
    sin_poly = np.zeros_like(a)
    cos_poly = np.zeros_like(a)
    # |a| <= pi/2: the terms up to a^25 / 25! leave an error below 1e-20.
    for n in range(12, -1, -1):
        sin_poly = sin_poly * a2 + (-1.0) ** n / math.factorial(2 * n + 1)
        cos_poly = cos_poly * a2 + (-1.0) ** n / math.factorial(2 * n)
    return a * sin_poly, np.where(folded, -cos_poly, cos_poly)


class _SphereGrid:
    """Sphere points of the texel centres, at full size and on coarser grids.

    Grid ``d`` has about W/d x H/d texels in the same mapping. An octave whose lattice
    cells span many texels is evaluated on the coarsest grid that still has
    ``_SAMPLES_PER_CELL`` samples per cell and interpolated back bilinearly (wrapping
    around in s, clamped in t). That costs a fraction of direct evaluation and differs
    from it by a few per cent of the octave's amplitude, most in the rows nearest the
    poles, where t is clamped and the ice cap lies anyway.
    """

    def __init__(self, width: int, height: int) -> None:
        self.width = width
        self.height = height
        self._points: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._resamplers: dict[tuple[int, ...], tuple[np.ndarray, ...]] = {}
        self.x, self.y, self.z = self.points(1)
        t = (np.arange(height, dtype=np.float64) + 0.5) / height
        self.row_area, _ = _sin_cos_turns(t * 0.5)

    def size(self, d: int) -> tuple[int, int]:
        if d == 1:
            return self.height, self.width
        return max(2, round(self.height / d)), max(4, round(self.width / d))

    def points(self, d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x, y, z) of grid ``d``'s texel centres; y is (rows, 1) and broadcasts."""
        if d not in self._points:
            rows, cols = self.size(d)
            t = (np.arange(rows, dtype=np.float64) + 0.5) / rows
            s = (np.arange(cols, dtype=np.float64) + 0.5) / cols
            sin_phi, cos_phi = _sin_cos_turns(t * 0.5)
            sin_theta, cos_theta = _sin_cos_turns(-s)
            self._points[d] = (
                sin_phi[:, None] * cos_theta[None, :],
                cos_phi[:, None],
                sin_phi[:, None] * sin_theta[None, :],
            )
        return self._points[d]

    def plan(self, frequency: float, count: int) -> list[tuple[int, float, int]]:
        """(octave index, frequency, grid) for up to ``count`` octaves, frequency doubling.

        Octaves finer than ``_MIN_CELL_TEXELS`` at the equator are dropped, except that
        the first ``_MIN_OCTAVES`` are always kept (small maps still get every field).
        """
        result = []
        f = frequency
        for k in range(count):
            cell = self.width / (2.0 * math.pi * f)
            if cell < _MIN_CELL_TEXELS and k >= _MIN_OCTAVES:
                break
            d = 1
            while (
                d * 2 <= _MAX_DECIMATION
                and cell / (d * 2) >= _SAMPLES_PER_CELL
                and self.height / (d * 2) >= 4
            ):
                d *= 2
            result.append((k, f, d))
            f *= 2.0
        return result

    def octave(
        self,
        source: GradientNoise3,
        k: int,
        frequency: float,
        d: int,
        *,
        warp: dict[int, tuple[np.ndarray, ...]] | None = None,
    ) -> np.ndarray:
        """Octave ``k`` of ``source`` on grid ``d``, optionally at warped points."""
        x, y, z = self.points(d)
        if warp is not None:
            wx, wy, wz = self._warp_on(warp, d)
            x, y, z = x + wx, y + wy, z + wz
        return source.octave(k, x, y, z, frequency)

    def octave_at(
        self, source: GradientNoise3, k: int, frequency: float, where: np.ndarray
    ) -> np.ndarray:
        """Octave ``k`` at full size, only at the flat texel indices ``where``."""
        x = self.x.reshape(-1)[where]
        y = self.y.reshape(-1)[where // self.width]
        z = self.z.reshape(-1)[where]
        return source.octave(k, x, y, z, frequency)

    def octaves_at(
        self, source: GradientNoise3, frequency: float, count: int, where: np.ndarray
    ) -> list[np.ndarray]:
        """Each octave's raw noise at the flat texel indices ``where``."""
        result = []
        for k, f, d in self.plan(frequency, count):
            if d == 1:
                result.append(self.octave_at(source, k, f, where))
            else:
                full = self.resize(self.octave(source, k, f, d), 1)
                result.append(full.reshape(-1)[where])
        return result

    def fbm(
        self,
        source: GradientNoise3,
        frequency: float,
        count: int,
        *,
        gain: float = 0.5,
        first: int = 0,
    ) -> np.ndarray:
        """Normalised fBm at full size (H, W); see :func:`bumpkit.assets.noise.fbm`."""
        plan = self.plan(frequency, count)
        norm = sum(gain**k for k, _, _ in plan)
        parts: dict[int, np.ndarray] = {}
        for k, f, d in plan:
            part = (gain**k / norm) * self.octave(source, first + k, f, d)
            parts[d] = parts[d] + part if d in parts else part
        return self.collapse(parts)

    def collapse(self, parts: dict[int, np.ndarray]) -> np.ndarray:
        """Sum arrays on several grids into one at full size.

        Coarsest first: each partial sum is interpolated only up to the next grid, so a
        single full-size interpolation serves them all.
        """
        order = sorted(parts, reverse=True)
        total = parts[order[0]]
        for finer in order[1:]:
            total = self.resize(total, finer) + parts[finer]
        return self.resize(total, 1) if order[-1] != 1 else total

    def resize(self, coarse: np.ndarray, d: int) -> np.ndarray:
        """Bilinear interpolation of a grid array onto grid ``d``: wrap in s, clamp in t."""
        rows, cols = self.size(d)
        crows, ccols = coarse.shape
        if (crows, ccols) == (rows, cols):
            return coarse
        key = (crows, ccols, rows, cols)
        if key not in self._resamplers:
            cx = (np.arange(cols) + 0.5) * (ccols / cols) - 0.5
            c0 = np.floor(cx)
            wx = cx - c0
            c0 = c0.astype(np.intp) % ccols
            cy = (np.arange(rows) + 0.5) * (crows / rows) - 0.5
            r0 = np.floor(cy)
            wy = (cy - r0)[:, None]
            r0 = r0.astype(np.intp)
            self._resamplers[key] = (
                c0,
                (c0 + 1) % ccols,
                wx,
                np.clip(r0, 0, crows - 1),
                np.clip(r0 + 1, 0, crows - 1),
                wy,
            )
        c0, c1, wx, r0, r1, wy = self._resamplers[key]
        left = coarse[:, c0]
        across = left + wx * (coarse[:, c1] - left)
        top = across[r0]
        return top + wy * (across[r1] - top)

    def _warp_on(
        self, warp: dict[int, tuple[np.ndarray, ...]], d: int
    ) -> tuple[np.ndarray, ...]:
        # The warp is given on one coarse grid; other grids get it interpolated, once.
        if d not in warp:
            base = warp[max(warp)]
            warp[d] = tuple(self.resize(component, d) for component in base)
        return warp[d]

    def area_quantile(self, field: np.ndarray, q: float) -> float:
        """The value below which a share ``q`` of the sphere's area lies.

        Estimated from every 4th texel each way, each weighted by sin(phi), the relative
        area of its row.
        """
        sample = field[::4, ::4]
        weights = np.broadcast_to(self.row_area[::4, None], sample.shape).reshape(-1)
        values = sample.reshape(-1)
        order = np.argsort(values, kind="stable")
        cumulative = np.cumsum(weights[order])
        index = int(np.searchsorted(cumulative, q * cumulative[-1]))
        return float(values[order[min(index, len(values) - 1)]])


def _warp_field(grid: _SphereGrid, source: GradientNoise3) -> dict[int, tuple[np.ndarray, ...]]:
    # A smooth displacement of the sphere points, computed once on a coarse grid; the
    # other grids interpolate it.
    d = 8
    x, y, z = grid.points(d)
    components = []
    for axis in range(3):
        value = np.zeros(x.shape)
        amplitude = 0.22
        f = 1.3
        for k in range(3):
            value += amplitude * source.octave(20 + 3 * axis + k, x, y, z, f)
            amplitude *= 0.5
            f *= 2.0
        components.append(value)
    return {d: tuple(components)}


def _ramp(value: np.ndarray, stops: list[tuple[float, tuple[int, int, int]]]) -> np.ndarray:
    """Piecewise-linear colour ramp over ``stops`` = (position, 8-bit RGB); (N, 3)."""
    positions = [p for p, _ in stops]
    return np.stack(
        [np.interp(value, positions, [c[i] / 255.0 for _, c in stops]) for i in range(3)],
        axis=-1,
    )


def _sea_colors(depth: np.ndarray, ripple: np.ndarray) -> np.ndarray:
    # Depth is 0 at the coast and about 1 over the deep basins; a faint ripple keeps the
    # open ocean from looking flat.
    shade = np.clip(depth + 0.15 * ripple, 0.0, 1.5)
    return _ramp(
        shade,
        [
            (0.00, (70, 168, 184)),
            (0.05, (44, 128, 170)),
            (0.22, (24, 82, 144)),
            (0.55, (15, 52, 110)),
            (1.00, (9, 32, 82)),
            (1.50, (6, 24, 64)),
        ],
    )


def _mix(a: np.ndarray, b: np.ndarray, amount: np.ndarray) -> np.ndarray:
    return a + (b - a) * amount[:, None]


def _land_colors(
    elevation: np.ndarray,
    inland: np.ndarray,
    latitude: np.ndarray,
    moisture: np.ndarray,
    grain: np.ndarray,
) -> np.ndarray:
    """Biome colours, (N, 3): all inputs are flat arrays over the land texels."""
    # Drier in the subtropics (|y| about 0.3-0.55) and wherever the climate noise says so.
    subtropic = smoothstep(0.18, 0.32, latitude) * (1.0 - smoothstep(0.5, 0.62, latitude))
    wetness = 3.0 * moisture - 0.45 * subtropic + 0.27
    rgb = _ramp(
        wetness,
        [
            (-0.45, (206, 170, 116)),
            (-0.3, (214, 186, 132)),
            (-0.16, (176, 160, 96)),
            (-0.02, (112, 134, 58)),
            (0.15, (62, 108, 40)),
            (0.4, (34, 82, 32)),
        ],
    )
    # Colder greens and then tundra towards the poles.
    rgb = _mix(rgb, _rgb(50, 84, 50), smoothstep(0.62, 0.78, latitude))
    tundra = smoothstep(0.8, 0.92, latitude)
    rgb = _mix(rgb, _rgb(124, 124, 98), tundra)
    beach = (1.0 - smoothstep(0.0, 0.012, inland)) * (inland > 0.0)
    rgb = _mix(rgb, _rgb(224, 208, 160), beach * (1.0 - tundra))
    rock = _ramp(
        elevation,
        [
            (0.0, (128, 106, 76)),
            (0.3, (116, 94, 68)),
            (0.55, (98, 82, 66)),
            (0.9, (124, 118, 112)),
        ],
    )
    rgb = _mix(rgb, rock, smoothstep(0.1, 0.3, elevation))
    # The snow line falls towards the poles.
    snow_line = 0.6 - 0.3 * smoothstep(0.5, 0.95, latitude)
    rgb = _mix(rgb, _rgb(244, 246, 250), smoothstep(snow_line, snow_line + 0.1, elevation))
    return rgb * (1.0 + 0.07 * grain)[:, None]


def _ice_colors(grain: np.ndarray) -> np.ndarray:
    return _rgb(236, 242, 248) * (1.0 + 0.04 * grain)[:, None]


def _rgb(r: int, g: int, b: int) -> np.ndarray:
    return np.array([r, g, b], dtype=np.float64) / 255.0
