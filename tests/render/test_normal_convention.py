"""One normal-map convention: every technique that shades relief from a built-in material's
maps must light it the same way up as the height-field bump, which takes the slope from the
heights itself, and every normal-map format must give the same picture.

These are generic on purpose: a technique, material or format added later is checked too.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.render import Scene, SurfaceMaps
from bumpkit.scenes.library import material, stage
from bumpkit.techniques import CATALOGUE

# materials whose heights are distinct and not flat
MATERIALS = ("planet", "bricks", "planet-noise", "cobblestones")
RELIEF_FAMILIES = ("classic-bump", "parallax")
# what the relief is compared with: the slope taken from the heights at run time
SLOPE = "height-bump"
GREY = (0.6, 0.6, 0.6, 1.0)
# diffuse only (dot3 and emboss have no specular), from the upper left of the picture
LIGHT = {"light_eye": (-2.0, 3.0, 2.0), "kspec": 0.0}
SIZE = (160, 120)
# emboss shades a one-texel difference along the light, clamped at 0 and 1 per pass: the
# same sign as the slope but a rougher picture of it
FLOOR = {"emboss": 0.3}


def relief_techniques() -> list[str]:
    """Every technique whose shading follows a map derived from the heights (normal map,
    Blinn offsets, the heights themselves), except the ggsample09 family, whose map is
    the original program's by definition (homework mode reproduces its quirks)."""
    return sorted(name for name, tech in CATALOGUE.items()
                  if tech.family in RELIEF_FAMILIES and name != SLOPE)


def isolate_shading(name: str) -> dict:
    """Parameters that leave only the relief's shading: a shallow height (so the parallax
    shift stays small), no shadows, no displacement of vertices."""
    params = dict(LIGHT)
    names = {p.name for p in CATALOGUE[name].all_parameters()}
    if "height_scale" in names:
        params.update(height_scale=0.005)
    if "height_bias" in names:
        params.update(height_bias=-0.005)
    if "shadow" in names:
        params.update(shadow="off")
    if "displacement_scale" in names:
        params.update(displacement_scale=0.0, displacement_bias=0.0)
    return params


def grey_maps(name: str, *, flat: bool = False) -> SurfaceMaps:
    base = material(name)
    height = np.full((4, 4), 0.5, np.float32) if flat else base.height
    color = np.broadcast_to(np.asarray(GREY, np.float32), (4, 4, 4)).copy()
    return SurfaceMaps(color=color, height=height, name=f"{name}-grey{'-flat' if flat else ''}", color_wrap="repeat")


_cache: dict = {}


def _maps(name: str, flat: bool) -> SurfaceMaps:
    # one SurfaceMaps object per material so that the renderer's texture cache is reused
    key = (name, flat)
    if key not in _cache:
        _cache[key] = grey_maps(name, flat=flat)
    return _cache[key]


def plane_scene(maps: SurfaceMaps, normal_format: str = "rgba8") -> Scene:
    return Scene(maps=maps, normal_format=normal_format, **stage("plane"))


def relief(renderer, technique: str, material_name: str, params: dict, normal_format: str = "rgba8") -> np.ndarray:
    """The technique's picture minus the same technique on flat heights (grey, float)."""
    bumped = renderer.render(plane_scene(_maps(material_name, False), normal_format), technique, 0.0, params)
    flat = renderer.render(plane_scene(_maps(material_name, True), normal_format), technique, 0.0, params)
    covered = (bumped[..., 3] > 0) & (flat[..., 3] > 0)
    return (bumped[..., :3].astype(np.float64) - flat[..., :3]).mean(axis=-1), covered


@pytest.mark.parametrize("material_name", MATERIALS)
@pytest.mark.parametrize("technique", relief_techniques())
def test_relief_is_lit_the_same_way_up_as_the_height_slope(renderer, technique, material_name):
    renderer.resize(SIZE)
    want, covered_want = relief(renderer, SLOPE, material_name, dict(LIGHT))
    got, covered_got = relief(renderer, technique, material_name, isolate_shading(technique))
    inside = covered_want & covered_got
    assert inside.mean() > 0.3
    a, b = want[inside], got[inside]
    assert a.std() > 0.5 and b.std() > 0.5, "no relief to compare"
    correlation = float(np.corrcoef(a, b)[0, 1])
    assert correlation > FLOOR.get(technique, 0.8), f"{technique} on {material_name}: relief correlates {correlation:.2f} with {SLOPE}'s"


def normal_techniques() -> list[str]:
    """Every technique that samples the normal map (its formats must agree), except the
    ggsample09 family: its highlight is where the height in the map's alpha is exactly 0,
    and 8-bit rounding makes zeros that float formats do not have."""
    return sorted(name for name, tech in CATALOGUE.items() if tech.reads_normal_map and tech.family != "ggsample09")


@pytest.mark.parametrize("technique", normal_techniques())
def test_every_normal_format_gives_the_same_picture(renderer, technique):
    """The decode is one (common/normal_decode.glsl): diffuse shading from an 8-bit, a
    half-float and a float map agrees within 3/255. With the default highlight (K_shi 40)
    the 8-bit map's own rounding (1/127.5 per component) shows on a few pixels: 99.5 % stay
    within 3/255 and none beyond 8/255."""
    renderer.resize(SIZE)
    maps = material("bricks")
    for kspec, share, worst_allowed in ((0.0, 1.0, 3), (CATALOGUE[technique].parameter("kspec").default, 0.995, 8)):
        params = {**isolate_shading(technique), "kspec": kspec}
        pictures = [renderer.render(plane_scene(maps, fmt), technique, 0.0, params).astype(int)
                    for fmt in ("rgba8", "rgba16f", "rgba32f")]
        for fmt, picture in zip(("rgba16f", "rgba32f"), pictures[1:]):
            error = np.abs(picture - pictures[0]).max(axis=-1)
            worst = int(error.max())
            assert worst <= worst_allowed, f"{technique}: {fmt} differs from rgba8 by up to {worst}/255 (kspec {kspec})"
            assert (error <= 3).mean() >= share, f"{technique}: {fmt} against rgba8, kspec {kspec}"
        assert np.abs(pictures[2] - pictures[1]).max() <= 1, f"{technique}: rgba16f and rgba32f differ"
