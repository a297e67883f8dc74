"""Built-in maps for the first half of the lecture (docs/lecture/02-material-mapping.md, docs/lecture/03-alpha-mapping.md): specular and
gloss maps, a decal with alpha, a cutout lattice, a flame flip-book, a noise field, a
backdrop. Deterministic, procedural, float32, row 0 = top of the image.
"""

from __future__ import annotations

import numpy as np

from bumpkit.assets.noise import GradientNoise3, frozen, quantise, tileable_fbm


def _grid(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Texel centres: u along columns, v down the rows, both in (0, 1)."""
    v, u = np.meshgrid((np.arange(height) + 0.5) / height, (np.arange(width) + 0.5) / width, indexing="ij")
    return u, v


def _rgba(rgb: np.ndarray, alpha: np.ndarray | float = 1.0) -> np.ndarray:
    alpha = np.broadcast_to(np.asarray(alpha, np.float64), rgb.shape[:2])
    return frozen(quantise(np.concatenate([rgb, alpha[..., None]], axis=2)).astype(np.float32))


def planet_specular(height: np.ndarray, *, sea: float = 1.0, land: float = 0.08) -> np.ndarray:
    """Specular colour map matching the planet: shiny seas (height exactly 0), matt land."""
    level = np.where(height <= 0.0, sea, land)
    return _rgba(np.repeat(level[..., None], 3, axis=2))


def emblem_decal(width: int = 1024, height: int = 512, *, centre=(0.75, 0.5), radius: float = 0.075) -> np.ndarray:
    """A gold five-pointed star in a red ring, alpha 1 inside and 0 outside (a one-texel
    soft edge). Placed on an equirectangular map; its circle is measured in longitude
    texels so it stays round near the equator."""
    u, v = _grid(width, height)
    # distances in units of the map's height, so a circle is round in texels
    x = (u - centre[0]) * width / height
    y = (v - centre[1])
    r = np.hypot(x, y) / radius
    angle = np.arctan2(x, -y)
    star_radius = 0.32 + 0.38 * (0.5 + 0.5 * np.cos(5 * angle)) ** 3
    texel = 1.0 / (radius * height)
    star = np.clip((star_radius - r) / texel + 0.5, 0, 1)
    ring = np.clip((0.12 - np.abs(r - 0.88)) / texel + 0.5, 0, 1)
    gold, red = np.array([0.98, 0.78, 0.2]), np.array([0.8, 0.08, 0.1])
    rgb = red * ring[..., None] + gold * star[..., None]
    alpha = np.clip(star + ring, 0, 1)
    rgb = np.where(alpha[..., None] > 0, rgb / np.maximum(alpha[..., None], 1e-6), 0.0)
    return _rgba(rgb, alpha)


def lattice(size: int = 256, *, cells: int = 6, bar: float = 0.28) -> np.ndarray:
    """A wooden lattice: bars with alpha 1, square holes with alpha 0, and a smooth alpha
    ramp two texels wide at the edges (so alpha-to-coverage and filtering have an edge to
    work on). Tileable."""
    u, v = _grid(size, size)
    fu, fv = np.abs((u * cells) % 1.0 - 0.5), np.abs((v * cells) % 1.0 - 0.5)
    edge = (0.5 - bar / 2)
    ramp = 2.0 * cells / size
    alpha = np.clip((np.maximum(fu, fv) - edge) / ramp + 0.5, 0, 1)
    grain = 0.85 + 0.15 * np.sin(40 * np.pi * (u + 0.3 * v))
    rgb = np.stack([0.55 * grain, 0.36 * grain, 0.2 * grain], axis=-1)
    return _rgba(rgb, alpha)


def checker_backdrop(size: int = 256, *, cells: int = 8) -> np.ndarray:
    """A grey checkerboard to see cutouts and transparency against."""
    u, v = _grid(size, size)
    check = ((np.floor(u * cells) + np.floor(v * cells)) % 2).astype(np.float64)
    rgb = np.repeat((0.35 + 0.4 * check)[..., None], 3, axis=2) * np.array([0.9, 0.95, 1.0])
    return _rgba(rgb)


def gloss_tiles(size: int = 250, *, cells: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(colour, specular, gloss) of glazed and unglazed tiles: the gloss alternates 0.95 /
    0.45 per tile, and every tile has a rim at 0.3; the colour is the same everywhere, so
    only the highlight's size tells the tiles apart. An odd count puts a glazed tile in
    the middle, where the "plane" stage's mirror light puts the highlight."""
    u, v = _grid(size, size)
    tu, tv = np.floor(u * cells), np.floor(v * cells)
    glazed = (tu + tv) % 2 == 0
    fu, fv = np.abs((u * cells) % 1.0 - 0.5), np.abs((v * cells) % 1.0 - 0.5)
    rim = np.maximum(fu, fv) > 0.44
    gloss = np.where(rim, 0.3, np.where(glazed, 0.95, 0.45))
    color = _rgba(np.broadcast_to(np.array([0.35, 0.42, 0.55]), (size, size, 3)))
    specular = _rgba(np.ones((size, size, 3)))
    return color, specular, frozen(quantise(gloss).astype(np.float32))


def noise_field(size: int = 256, *, seed: int = 5) -> np.ndarray:
    """Tileable fBm in [0, 1], for the animated threshold (dissolve, burn)."""
    u, v = _grid(size, size)
    n = tileable_fbm(GradientNoise3(seed), u, v, cells=(4, 4), octaves=5)
    n = (n - n.min()) / (n.max() - n.min())
    return frozen(quantise(n).astype(np.float32))


def flame_sheet(frame: int = 64, *, rows: int = 4, columns: int = 4, seed: int = 11) -> np.ndarray:
    """A flip-book of rows x columns flame frames (frame 0 top-left, row by row): a tear
    shape licked by noise that rises with time; white-yellow core to red rim; alpha 0
    outside the flame. The sequence loops: frame k's noise is sampled on a circle."""
    source = GradientNoise3(seed)
    y, x = np.meshgrid((np.arange(frame) + 0.5) / frame, (np.arange(frame) + 0.5) / frame, indexing="ij")
    sheet = np.zeros((rows * frame, columns * frame, 4), np.float64)
    count = rows * columns
    for k in range(count):
        angle = 2 * np.pi * k / count
        n = source.noise(x * 4 + np.cos(angle) * 1.5, (y + k / count) * 4 + np.sin(angle) * 1.5, np.full_like(x, 0.5))
        width = 0.32 * (1.0 - y) ** 0.6 * (y > 0.08) + 0.0
        dx = np.abs(x - 0.5 + 0.08 * n)
        body = np.clip((width - dx) * 12.0 + 0.35 * n - 0.25 * (1 - y), 0, 1)
        heat = np.clip(body * (0.4 + 0.9 * y), 0, 1)
        rgb = np.stack([np.ones_like(heat), 0.15 + 0.85 * heat ** 1.5, 0.05 + 0.8 * heat ** 4], axis=-1)
        r, c = divmod(k, columns)
        # computed tip-down, stored tip-up: row 0 is the top of the frame
        sheet[r * frame:(r + 1) * frame, c * frame:(c + 1) * frame, :3] = rgb[::-1]
        sheet[r * frame:(r + 1) * frame, c * frame:(c + 1) * frame, 3] = body[::-1]
    return frozen(quantise(sheet).astype(np.float32))
