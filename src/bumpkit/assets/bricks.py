"""A procedural running-bond brick wall that tiles on both axes.

Eight courses of 2:1 bricks, each course shifted by half a brick from the one below. The
joints are mortar grooves at height exactly 0; each brick face rises from the groove over
a rounded (quarter-circle) bevel to about 0.85, with its own slight tilt and a weathered,
noisy surface. Row 0 is the top of the image (t grows downwards); the pattern repeats
across both edges, so it can be sampled with wrap-around (``GL_REPEAT``) without seams.
"""

from __future__ import annotations

import numpy as np

from bumpkit.assets.noise import (
    GradientNoise3,
    MaterialMaps,
    frozen,
    levels_to_float,
    quantise_levels,
    smoothstep,
    tileable_fbm,
)
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

__all__ = ["bricks"]

_COURSES = 8
# Joint half-width and bevel width, as fractions of a course's height.
_MORTAR = 0.055
_BEVEL = 0.11
_FACE = 0.84
_MORTAR_RGB = (172, 168, 158)


def bricks(*, seed: int = 3, width: int = 512, height: int = 512) -> MaterialMaps:
    """Generate a tileable brick wall's colour and height maps.

    Parameters
    ----------
    seed : int
        Non-negative; the same seed gives bit-identical maps.
    width, height : int
        Map size in texels (16..16384). There are always 8 courses; a course holds as
        many 2:1 bricks as fit ``width`` (at least 1), so the wall tiles horizontally too.

    Returns
    -------
    MaterialMaps
        ``color`` (H, W, 4) RGBA and ``height`` (H, W), float32 multiples of 1/255, row 0
        = top. Mortar joints have height 0 and grey colour; brick faces reach about
        0.8-0.95, coloured per brick (reds, browns, a few darker clinkers). Alpha is 1.
    """
    _check_args(seed, width, height)
    rng = np.random.default_rng([seed, 7])
    surface = GradientNoise3([seed, 8])

    course_px = height / _COURSES
    per_course = max(1, round(width / (2.0 * course_px)))
    brick_px = width / per_course

    # Texel centres in brick units: u across (per_course bricks per tile), v down.
    u = (np.arange(width, dtype=np.float64) + 0.5) / width
    v = (np.arange(height, dtype=np.float64) + 0.5) / height
    # A row and a column that broadcast: the noise then does its per-axis work once per
    # row or column instead of once per texel.
    uu = u[None, :]
    vv = v[:, None]
    course = np.floor(vv * _COURSES).astype(np.intp)
    shift = 0.5 * (course % 2)
    along = uu * per_course + shift
    column = np.floor(along).astype(np.intp)
    brick_id = course * per_course + column % per_course

    # Distances (in texels) from the texel to the nearest joint line, along and across.
    fx = along - column
    fy = vv * _COURSES - course
    dx = np.minimum(fx, 1.0 - fx) * brick_px
    dy = np.minimum(fy, 1.0 - fy) * course_px
    # Joint edges wobble a little so the bricks do not look machine-cut.
    wobble = tileable_fbm(surface, uu, vv, cells=(per_course * 4, _COURSES * 2), octaves=1)
    mortar = (_MORTAR + 0.12 * _MORTAR * wobble) * course_px
    bevel = _BEVEL * course_px
    # Rounded-rectangle profile: the depth into the bevel zone from both edges combines
    # like a distance, which rounds the corners instead of mitring them.
    px = np.maximum(bevel - (dx - mortar), 0.0)
    py = np.maximum(bevel - (dy - mortar), 0.0)
    inside = (dx > mortar) & (dy > mortar)
    into = np.clip(1.0 - np.sqrt(px * px + py * py) / bevel, 0.0, 1.0)
    profile = np.sqrt(1.0 - (1.0 - into) ** 2)

    count = _COURSES * per_course
    tilt = rng.random((count, 2)) * 2.0 - 1.0
    lift = rng.random(count) * 2.0 - 1.0
    grain = tileable_fbm(
        surface, uu, vv, cells=(per_course * 2, _COURSES), octaves=4, layer=3.0
    )
    pits = tileable_fbm(
        surface, uu, vv, cells=(per_course * 8, _COURSES * 4), octaves=2, layer=7.0
    )
    face = (
        _FACE
        + 0.03 * lift[brick_id]
        + 0.025 * (tilt[brick_id, 0] * (fx - 0.5) + tilt[brick_id, 1] * (fy - 0.5))
        + 0.06 * grain
        - 0.12 * smoothstep(0.2, 0.38, pits)
    )
    relief = np.where(inside, np.clip(face, 0.05, 1.0) * profile, 0.0)
    levels = np.where(inside, np.maximum(quantise_levels(relief), 1), 0)

    base = _brick_palette(rng, count)[brick_id]
    shade = 1.0 + 0.18 * grain[..., None] - 0.25 * smoothstep(0.2, 0.38, pits)[..., None]
    # Edges catch less light and more grime than the middle of the face.
    edge_dark = 1.0 - 0.15 * (1.0 - smoothstep(0.2, 0.9, into))[..., None]
    brick_rgb = base * shade * edge_dark
    # The pitting noise doubles as the mortar's sandy speckle: it is never seen on both.
    mortar_rgb = np.array(_MORTAR_RGB, dtype=np.float64) / 255.0 * (1.0 + 0.3 * pits)[..., None]
    rgb = np.where(inside[..., None], brick_rgb, mortar_rgb)

    color = np.ones((height, width, 4), dtype=np.float32)
    color[..., :3] = levels_to_float(quantise_levels(rgb))
    return MaterialMaps(
        name="bricks",
        color=frozen(color),
        height=frozen(levels_to_float(levels)),
    )


def _brick_palette(rng: np.random.Generator, count: int) -> np.ndarray:
    # Per-brick colour: a red-brown base varied in lightness and warmth, with an
    # occasional dark over-fired brick.
    reds = np.array([[150, 64, 44], [166, 82, 52], [132, 56, 42], [176, 96, 64]], dtype=np.float64)
    pick = rng.integers(0, len(reds), count)
    light = 0.9 + 0.25 * rng.random(count)
    dark = rng.random(count) < 0.08
    rgb = reds[pick] * light[:, None] / 255.0
    rgb[dark] *= 0.68
    return rgb


def _check_args(seed: int, width: int, height: int) -> None:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(Text(N_("bricks seed must be a non-negative integer, got {seed}"), seed=repr(seed)))
    for label, value in (("width", width), ("height", height)):
        integral = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
        if not integral or not 16 <= value <= 16384:
            raise InputError(Text(N_("bricks {label} must be an integer in 16..16384, got {value}"), label=label, value=repr(value)))
