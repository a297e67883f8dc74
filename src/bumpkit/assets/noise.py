"""Seeded, vectorised gradient noise and the 8-bit texel helpers the generators share.

Everything here is reproducible bit for bit on any machine: the seed drives numpy's
``default_rng`` only to draw a permutation table, unit gradients and per-octave offsets,
and the noise itself uses nothing but IEEE-exact float64 operations (``+ - * /``,
``floor``, ``abs``, ``sqrt``) and integer table look-ups. No ``sin``/``exp``/``log`` is
evaluated on arrays, since vectorised transcendental functions may differ in the last bit
between CPUs and libraries.

Conventions shared by the generators:

* images are ``(H, W)`` or ``(H, W, C)``; row 0 is the top of the image (for the planet,
  the north pole, y = +1), so the texture coordinate t grows downwards;
* every value of a :class:`MaterialMaps` array is an exact multiple of 1/255 (float32), so
  uploading it as an 8-bit texture is lossless.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "GradientNoise3",
    "MaterialMaps",
    "fbm",
    "fbm_sum",
    "frozen",
    "levels_to_float",
    "quantise",
    "quantise_levels",
    "ridged",
    "ridged_sum",
    "smoothstep",
    "tileable_fbm",
]

_TABLE = 256


@dataclass(frozen=True)
class MaterialMaps:
    """A procedural material: a colour map and a height map of the same size.

    Attributes
    ----------
    name : str
        The material's name (``"planet"``, ``"bricks"``).
    color : ndarray, float32, shape (H, W, 4)
        RGBA in [0, 1], each value an exact multiple of 1/255. Row 0 is the top of the
        image (t = 0; the north pole of a sphere map).
    height : ndarray, float32, shape (H, W)
        Height in [0, 1], each value an exact multiple of 1/255, same row order.

    The arrays are read-only: built-in materials are cached and shared between callers.
    """

    name: str
    color: np.ndarray
    height: np.ndarray


def frozen(array: np.ndarray) -> np.ndarray:
    """Return ``array`` marked read-only (it is shared through caches)."""
    array.flags.writeable = False
    return array


def quantise_levels(values: np.ndarray) -> np.ndarray:
    """Round values in [0, 1] (clipped) to integer levels 0..255, as ``intp``."""
    levels = np.floor(np.clip(values, 0.0, 1.0) * 255.0 + 0.5)
    return levels.astype(np.intp)


def quantise(values: np.ndarray) -> np.ndarray:
    """Round values in [0, 1] (clipped) to the nearest k/255, as float32.

    The division is done in float32 so that ``np.round(v * 255) / 255 == v`` holds
    exactly for the result, whatever later code does the same round trip.
    """
    return levels_to_float(quantise_levels(values))


def levels_to_float(levels: np.ndarray) -> np.ndarray:
    """Integer levels 0..255 to float32 k/255."""
    return levels.astype(np.float32) / np.float32(255)


def smoothstep(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    """GLSL ``smoothstep``: 0 below ``edge0``, 1 above ``edge1``, C1 cubic between."""
    u = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


class GradientNoise3:
    """Perlin's improved 3-D gradient noise, seeded, evaluated on whole arrays at once.

    ``noise(x, y, z)`` is C2-smooth (quintic fade), zero at every lattice point, and lies
    within +-sqrt(3)/2 (the bound is reached only at a cell centre with all eight
    gradients aligned; the standard deviation is about 0.19). The lattice repeats every
    256 cells, or every ``period[i]`` cells along axis i when a period is given, which is
    how a flat texture is made to tile.
    """

    def __init__(self, seed: int | Sequence[int]) -> None:
        rng = np.random.default_rng(seed)
        perm = rng.permutation(_TABLE)
        # Unit gradients by rejection from the cube: uniform on the sphere without any
        # transcendental function (normal deviates would go through log and exp).
        # (Explicit sums rather than einsum or norm, whose summation order may vary.)
        c = rng.random((8 * _TABLE, 3)) * 2.0 - 1.0
        r2 = c[:, 0] * c[:, 0] + c[:, 1] * c[:, 1] + c[:, 2] * c[:, 2]
        chosen = (r2 > 1e-2) & (r2 <= 1.0)
        gradients = (c[chosen] / np.sqrt(r2[chosen])[:, None])[:_TABLE]
        # The last hash step and the gradient look-up are merged: table[h + Z] is the
        # gradient of perm[h + Z], which saves one gather per lattice corner.
        doubled = np.concatenate([perm, perm])
        self._perm = doubled
        self._gx = np.ascontiguousarray(gradients[doubled, 0])
        self._gy = np.ascontiguousarray(gradients[doubled, 1])
        self._gz = np.ascontiguousarray(gradients[doubled, 2])
        # Offsets keep the lattice points (where every octave is 0) of successive octaves
        # from lining up at the origin.
        self.offsets = rng.random((32, 3)) * 256.0

    def noise(
        self,
        x: np.ndarray,
        y: np.ndarray,
        z: np.ndarray,
        *,
        period: Sequence[int | None] | None = None,
    ) -> np.ndarray:
        """Gradient noise at the points (x, y, z): float64 arrays that broadcast together.

        ``period[i]`` (None: 256) is the lattice period along axis i, in cells.
        """
        periods = tuple(period) if period is not None else (None, None, None)
        cells = []
        for coord, p in zip((x, y, z), periods, strict=True):
            base = np.floor(coord)
            frac = coord - base
            i0 = base.astype(np.intp)
            if p is None:
                i0 &= _TABLE - 1
                i1 = i0 + 1
            else:
                i1 = np.mod(i0 + 1, p) & (_TABLE - 1)
                i0 = np.mod(i0, p) & (_TABLE - 1)
            cells.append((i0, i1, frac))
        (x0, x1, fx), (y0, y1, fy), (z0, z1, fz) = cells
        perm = self._perm
        hx = (perm[x0], perm[x1])
        hxy = [[perm[hx[i] + yk] for yk in (y0, y1)] for i in (0, 1)]
        dx = (fx, fx - 1.0)
        dy = (fy, fy - 1.0)
        dz = (fz, fz - 1.0)
        u, v, w = _fade(fx), _fade(fy), _fade(fz)
        gx, gy, gz = self._gx, self._gy, self._gz
        along_z = []
        for i in (0, 1):
            for j in (0, 1):
                h = hxy[i][j]
                k0 = h + z0
                k1 = h + z1
                c0 = gx[k0] * dx[i] + gy[k0] * dy[j] + gz[k0] * dz[0]
                c1 = gx[k1] * dx[i] + gy[k1] * dy[j] + gz[k1] * dz[1]
                along_z.append(c0 + w * (c1 - c0))
        a0 = along_z[0] + v * (along_z[1] - along_z[0])
        a1 = along_z[2] + v * (along_z[3] - along_z[2])
        return a0 + u * (a1 - a0)

    def octave(
        self,
        index: int,
        x: np.ndarray,
        y: np.ndarray,
        z: np.ndarray,
        frequency: float,
    ) -> np.ndarray:
        """Noise at ``frequency`` times the points, shifted by octave ``index``'s offset."""
        off = self.offsets[index % len(self.offsets)]
        return self.noise(x * frequency + off[0], y * frequency + off[1], z * frequency + off[2])


def _fade(t: np.ndarray) -> np.ndarray:
    # Perlin's quintic 6t^5 - 15t^4 + 10t^3: zero first and second derivatives at the
    # cell faces, so the summed octaves show no lattice creases.
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def fbm_sum(octaves: Sequence[np.ndarray], gain: float = 0.5) -> np.ndarray:
    """Fractional Brownian motion from raw octaves (frequency doubling each time).

    .. math:: f = \\frac{\\sum_k g^k n_k}{\\sum_k g^k}

    so the result has the scale of a single octave.
    """
    total = np.zeros(np.shape(octaves[0]))
    amplitude = 1.0
    norm = 0.0
    for octave in octaves:
        total += amplitude * octave
        norm += amplitude
        amplitude *= gain
    return total / norm


def ridged_sum(
    octaves: Sequence[np.ndarray], gain: float = 0.5, sharpness: float = 2.2
) -> np.ndarray:
    """Musgrave's ridged multifractal in [0, 1] from raw octaves.

    Each octave contributes ``max(1 - s |n|, 0)^2``: sharp crests where the noise crosses
    0. It is weighted by the previous octave's signal (times 2, at most 1) so that detail
    gathers on the ridges instead of filling the valleys.
    """
    total = np.zeros(np.shape(octaves[0]))
    weight = np.ones(np.shape(octaves[0]))
    amplitude = 1.0
    norm = 0.0
    for octave in octaves:
        signal = np.maximum(1.0 - sharpness * np.abs(octave), 0.0)
        signal = signal * signal * weight
        weight = np.minimum(signal * 2.0, 1.0)
        total += amplitude * signal
        norm += amplitude
        amplitude *= gain
    return total / norm


def fbm(
    source: GradientNoise3,
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    *,
    frequency: float,
    octaves: int,
    gain: float = 0.5,
) -> np.ndarray:
    """fBm of ``octaves`` octaves at the points (x, y, z); see :func:`fbm_sum`."""
    return fbm_sum(
        [source.octave(k, x, y, z, frequency * 2.0**k) for k in range(octaves)], gain
    )


def ridged(
    source: GradientNoise3,
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    *,
    frequency: float,
    octaves: int,
    gain: float = 0.5,
    sharpness: float = 2.2,
) -> np.ndarray:
    """Ridged multifractal at the points (x, y, z); see :func:`ridged_sum`."""
    return ridged_sum(
        [source.octave(k, x, y, z, frequency * 2.0**k) for k in range(octaves)],
        gain,
        sharpness,
    )


def tileable_fbm(
    source: GradientNoise3,
    u: np.ndarray,
    v: np.ndarray,
    *,
    cells: tuple[int, int],
    octaves: int,
    gain: float = 0.5,
    layer: float = 0.0,
) -> np.ndarray:
    """fBm over a texture that repeats in u and v, both in [0, 1) per tile.

    Octave k has ``cells * 2**k`` lattice cells across the tile, with the lattice wrapped
    at that period, so the noise at u = 1 equals the noise at u = 0. ``layer`` picks an
    independent 2-D slice (it is the z coordinate).
    """
    parts = []
    for k in range(octaves):
        cx, cy = cells[0] * 2**k, cells[1] * 2**k
        # Whole-cell offsets decorrelate the octaves without breaking the period.
        off = np.floor(source.offsets[k % len(source.offsets)])
        parts.append(
            source.noise(
                u * cx + off[0],
                v * cy + off[1],
                np.full((1,) * np.ndim(u), layer + off[2] + 0.5 * k + 0.25),
                period=(cx, cy, None),
            )
        )
    return fbm_sum(parts, gain)
