"""Where the parallax family lands on the height field, against closed-form hits
(docs/lecture/index.md#beyond-bump-mapping, §6-§8): step and ramp fields varying along t, seen at known angles."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.analysis import decode_hit_uv
from bumpkit.analysis.plane_view import plane_view

from .analytic import hit_t, hits, profile
from .scenes import SIZE, TEXELS, column_maps, column_scene, interior, ramp_heights, step_heights

DEEP = {"height_scale": 0.1, "height_bias": -0.1}
CENTRED = {"height_scale": 0.1, "height_bias": -0.05}
FIELDS = {"ramp": ramp_heights(), "step-up": step_heights(), "step-down": step_heights(high_near=False)}


def hit_uv(renderer, scene, technique, params):
    renderer.resize(SIZE)
    return decode_hit_uv(renderer.render(scene, technique, 0.0, {**params, "output": "hit-uv"}))


@pytest.mark.parametrize("degrees", [30.0, 65.0])
@pytest.mark.parametrize("field", sorted(FIELDS))
@pytest.mark.parametrize("technique", ["pom", "relief"])
def test_relief_and_pom_hit_within_one_texel(renderer, technique, field, degrees):
    heights = FIELDS[field]
    scene = column_scene(heights, degrees)
    view = plane_view(scene, SIZE)
    expected, _ = hits(heights, 0.1, -0.1, view.uv0, view.view_ts)
    got = hit_uv(renderer, scene, technique, {**DEEP, "shadow": "off"})
    inside = interior(view.covered)
    error = np.hypot(*(got - expected)[inside].T) * TEXELS
    assert inside.sum() > 1000
    assert error.max() <= 1.0
    assert error.mean() < 0.05
    # the rays do move: at these angles the hit is texels away from where they cross the polygon
    assert np.abs(expected - view.uv0)[inside].max() * TEXELS > 3.0


def test_steep_parallax_stays_within_one_layer(renderer):
    heights = FIELDS["ramp"]
    scene = column_scene(heights, 50.0)
    view = plane_view(scene, SIZE)
    expected = hit_t(heights, 0.1, -0.1, view.uv0, view.view_ts)
    got = hit_uv(renderer, scene, "steep-parallax", {**DEEP, "pom_min_layers": 8.0, "pom_max_layers": 8.0})
    inside = interior(view.covered)
    error = np.abs(got[..., 1] - expected)[inside]
    # one layer is height_scale / 8 of elevation, tan(angle) of t per unit of elevation
    layer = 0.1 / 8 * np.abs(view.view_ts[..., 1] / view.view_ts[..., 2])[inside]
    assert np.all(error <= layer * 1.05 + 1e-4)
    assert error.mean() > 0.2 * layer.mean()  # no interpolation: it is visibly worse than POM


def test_parallax_error_grows_with_steepness(renderer):
    """§6: steep height changes give large errors. Ramps of growing slope, the error
    measured where both the polygon point and the true hit lie on the ramp."""
    means = []
    for slope in (0.5, 1.0, 2.0, 4.0):
        heights = ramp_heights(slope=slope)
        scene = column_scene(heights, 50.0)
        view = plane_view(scene, SIZE)
        expected = hit_t(heights, 0.1, -0.05, view.uv0, view.view_ts)
        got = hit_uv(renderer, scene, "parallax", CENTRED)
        on_ramp = interior(view.covered) & (np.abs(expected - 0.5) < 0.4 / slope) & (np.abs(view.uv0[..., 1] - 0.5) < 0.4 / slope)
        assert on_ramp.sum() > 300
        means.append(float(np.mean(np.abs(got[..., 1] - expected)[on_ramp]) * TEXELS))
        pom = hit_uv(renderer, scene, "pom", {**CENTRED, "shadow": "off"})
        assert np.abs(pom[..., 1] - expected)[on_ramp].max() * TEXELS < 0.05
    assert means == sorted(means)
    assert means[-1] > 10 * means[0]


@pytest.mark.parametrize("degrees", [5.0, 20.0, 45.0, 70.0])
def test_parallax_forms_differ_by_the_v_z_factor(renderer, degrees):
    """offset = e v.xy / v.z against e v.xy: they differ by e v.xy (1 / v.z - 1), which
    vanishes head-on and grows without bound towards grazing angles."""
    heights = FIELDS["ramp"]
    scene = column_scene(heights, degrees)
    view = plane_view(scene, SIZE)
    vz = hit_uv(renderer, scene, "parallax", CENTRED)[..., 1]
    limited = hit_uv(renderer, scene, "parallax", {**CENTRED, "parallax_form": "limited"})[..., 1]
    inside = interior(view.covered)
    e = profile(heights, 0.1, -0.05)(view.uv0[..., 1])
    v = view.view_ts
    predicted = e * -v[..., 1] * (1.0 / v[..., 2] - 1.0)
    np.testing.assert_allclose((vz - limited)[inside], predicted[inside], atol=0.02 / TEXELS)
    difference = np.abs(vz - limited)[inside].mean() * TEXELS
    if degrees <= 20.0:
        assert difference < 0.05
    if degrees >= 70.0:
        assert difference > 1.0


def test_texture_grad_and_lod_lookups_agree(renderer):
    heights = FIELDS["step-down"]
    scene = column_scene(heights, 55.0)
    view = plane_view(scene, SIZE)
    inside = interior(view.covered)
    lod = hit_uv(renderer, scene, "pom", {**DEEP, "shadow": "off", "march_lookup": "lod"})
    grad = hit_uv(renderer, scene, "pom", {**DEEP, "shadow": "off", "march_lookup": "grad"})
    assert np.abs(lod - grad)[inside].max() * TEXELS < 0.05


def test_lod_fade_turns_pom_into_normal_mapping(renderer):
    """With the fade starting at mip level 0 a minified height map fades POM out
    completely (pixels of plain normal mapping); starting at level 16 it never fades."""
    from bumpkit.analysis.scenes import accuracy_scene
    from bumpkit.scenes.library import material

    renderer.resize((48, 36))  # the 512 x 512 bricks minified: height map level about 3
    scene = accuracy_scene(material("bricks"), 40.0)
    params = {**DEEP, "shadow": "soft"}
    bump = renderer.render(scene, "normal-map", 0.0)
    faded = renderer.render(scene, "pom", 0.0, {**params, "lod_fade_start": 0.0, "lod_fade_range": 0.001})
    np.testing.assert_array_equal(faded, bump)
    kept = renderer.render(scene, "pom", 0.0, {**params, "lod_fade_start": 16.0})
    covered = bump[..., 3] > 0
    assert np.abs(kept.astype(int) - bump)[covered].mean() > 5.0


def test_column_maps_shade_flat_where_asked():
    maps = column_maps(step_heights(), flat_normals=True)
    assert maps.normal.shape == (TEXELS, TEXELS, 4)
    np.testing.assert_array_equal(maps.normal[..., 2], 1.0)
    np.testing.assert_array_equal(maps.normal[..., 3], maps.height)


def test_pom_refinement_moves_the_hit_closer_on_a_curved_field(renderer):
    """Waves along t: between two layers the surface is curved, so the two-sample
    interpolation misses a little and one regula-falsi step takes most of that back."""
    t = (np.arange(TEXELS) + 0.5) / TEXELS
    heights = (0.5 + 0.5 * np.sin(2.0 * np.pi * 4.0 * t)).astype(np.float32)
    scene = column_scene(heights, 55.0)
    view = plane_view(scene, SIZE)
    expected = hit_t(heights, 0.1, -0.1, view.uv0, view.view_ts)
    inside = interior(view.covered)
    errors = []
    for refine in ("off", "on"):
        got = hit_uv(renderer, scene, "pom", {**DEEP, "shadow": "off", "pom_min_layers": 6.0, "pom_max_layers": 6.0,
                                              "pom_refine": refine})
        errors.append(float(np.abs(got[..., 1] - expected)[inside].mean() * TEXELS))
    assert errors[0] > 0.02  # there is something to take back
    assert errors[1] < 0.2 * errors[0]
