"""Explain's march against the same march in numpy (``reference_march.py``) and the ray
tracer: every sample the GPU reports for a pixel is the one the shader's formulas give for
that pixel's ray, the hit is what ``output=hit-uv`` writes, and the true intersection is
the tracer's (docs/lecture/index.md#beyond-bump-mapping, §6-§8)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.analysis import decode_hit_uv
from bumpkit.analysis.scenes import light_towards
from bumpkit.explain import Probe
from bumpkit.explain.march import height_level, read_march

from ..parallax.scenes import SIZE, column_scene, interior, ramp_heights, step_heights
from . import reference_march as ref

DEEP = {"height_scale": 0.1, "height_bias": -0.1}
LAYERS = {"pom_min_layers": 8.0, "pom_max_layers": 24.0}
CASES = {
    "pom": ("pom", {**DEEP, **LAYERS, "shadow": "off"}),
    "pom-refine": ("pom", {**DEEP, **LAYERS, "shadow": "off", "pom_refine": "on"}),
    "steep-parallax": ("steep-parallax", {**DEEP, **LAYERS, "shadow": "off"}),
    "relief": ("relief", {**DEEP, "shadow": "off", "relief_linear_steps": 16.0, "relief_binary_steps": 5.0}),
    "parallax": ("parallax", {"height_scale": 0.1, "height_bias": -0.05}),
    "pom-learnopengl": ("pom-learnopengl", {"height_scale": 0.1, **LAYERS}),
}
FIELDS = {"ramp": ramp_heights(slope=2.0), "step": step_heights()}


def reference(case: str, heights, probe, uv0, view, surfaces):
    technique, params = CASES[case]
    scale = params["height_scale"]
    bias = params.get("height_bias", -scale)
    if technique in ("pom", "steep-parallax"):
        return ref.pom(heights, scale, bias, uv0, view, min_layers=8, max_layers=24, interpolate=technique == "pom",
                       refine=params.get("pom_refine") == "on")
    if technique == "relief":
        return ref.relief(heights, scale, bias, uv0, view, linear_steps=16, binary_steps=5)
    if technique == "parallax":
        return ref.parallax(heights, scale, bias, uv0, view)
    return ref.pom_learnopengl(heights, scale, uv0, view, min_layers=8, max_layers=24, surfaces=surfaces)


def between_levels(probe, samples: list[dict], scale: float, bias: float) -> None:
    """Each lookup of a march that samples with texture() (its own mip level) lies within
    the values of the levels it may blend, 0 to 3, at its uv."""
    from bumpkit.analysis.height_field import bilinear

    levels = [height_level(probe, k) for k in range(4)]
    for k, sample in enumerate(samples):
        values = [scale * float(bilinear(h, *np.asarray(sample["uv"], np.float64))) + bias for h in levels]
        assert min(values) - 2e-6 <= sample["surface"] <= max(values) + 2e-6, f"sample {k}: {sample} not within {values}"


def pixels_of(mask: np.ndarray, count: int) -> list[tuple[int, int]]:
    rows, cols = np.nonzero(mask)
    picks = np.linspace(0, len(rows) - 1, count).round().astype(int)
    return [(int(cols[k]), int(rows[k])) for k in picks]


def assert_same_samples(got: list[dict], expected: list, what: str) -> None:
    assert [s.get("kind", "layer") for s in got] == [kind for *_, kind in expected], what
    for k, (sample, (uv, ray, surface, _)) in enumerate(zip(got, expected)):
        np.testing.assert_allclose(sample["uv"], uv, atol=2e-5, err_msg=f"{what}: sample {k} uv")
        assert sample["ray"] == pytest.approx(ray, abs=2e-6), f"{what}: sample {k} ray"
        assert sample["surface"] == pytest.approx(surface, abs=2e-5), f"{what}: sample {k} surface"


@pytest.mark.parametrize("field", sorted(FIELDS))
@pytest.mark.parametrize("case", sorted(CASES))
def test_march_samples_are_the_shaders_formulas(renderer, case, field):
    renderer.resize(SIZE)
    technique, params = CASES[case]
    scene = column_scene(FIELDS[field], 55.0)
    probe = Probe(renderer, scene, technique, params)
    drawn = interior(probe.frame("position_eye")[..., 3] > 0.5, margin=3)
    hit_uv = decode_hit_uv(renderer.render(scene, technique, 0.0, {**params, "output": "hit-uv"}))
    checked = 0
    for pixel in pixels_of(drawn, 10):
        uv = probe.at("uv", pixel).astype(np.float64)
        view = probe.at("view_ts", pixel).astype(np.float64)[:3]
        march = read_march(probe, pixel, uv[2:])
        heights = height_level(probe, max(int(march["lod"]), 0))
        implicit_lod = march["lod"] < 0 and technique == "pom-learnopengl"
        surfaces = [s["surface"] for s in march["samples"]] if implicit_lod else None
        if implicit_lod:
            between_levels(probe, march["samples"], params["height_scale"], -params["height_scale"])
        expected, (expected_uv, expected_e) = reference(case, heights, probe, uv[2:], view, surfaces)
        assert_same_samples(march["samples"], expected, f"{case} at {pixel}")
        np.testing.assert_allclose(march["hit"]["uv"], expected_uv, atol=2e-5)
        assert march["hit"]["elevation"] == pytest.approx(expected_e, abs=2e-5)
        # the hit explain reports is the one output=hit-uv writes (16 bits per axis)
        d = (np.asarray(march["hit"]["uv"]) % 1.0) - hit_uv[pixel[1], pixel[0]]
        assert np.all(np.abs(d - np.round(d)) <= 1.0 / 65536 + 1e-6)
        checked += 1
    assert checked == 10


@pytest.mark.parametrize("technique, shadow, starts_at_hit", [("relief", "hard", True), ("pom", "soft", True),
                                                              ("steep-parallax", "hard", False)])
def test_shadow_samples_are_the_shaders_formulas(renderer, technique, shadow, starts_at_hit):
    """The shadow ray starts at the view ray's hit elevation where the march ends on the
    surface (POM, relief), at the height map's value there after steep parallax's layers."""
    renderer.resize(SIZE)
    scene = column_scene(step_heights(), 35.0)
    scene = replace(scene, light_eye=light_towards(np.asarray(scene.base_model).reshape(4, 4), 40.0, -90.0))
    params = {**DEEP, "shadow": shadow, "shadow_steps": 12.0, "shadow_softness": 0.1}
    probe = Probe(renderer, scene, technique, params)
    drawn = interior(probe.frame("position_eye")[..., 3] > 0.5, margin=3)
    seen_blocked = seen_lit = 0
    for pixel in pixels_of(drawn, 12):
        uv = probe.at("uv", pixel).astype(np.float64)
        light = probe.at("light_ts", pixel).astype(np.float64)
        march = read_march(probe, pixel, uv[2:])
        got = march["shadow"]
        heights = height_level(probe, max(int(march["lod"]), 0))
        radius = 0.1 if shadow == "soft" else 0.0
        assert got["kind"] == shadow and got["theta"] == pytest.approx(np.arcsin(light[2]), abs=1e-3)  # GLSL's asin
        lowest = max(got["theta"] - radius, ref.SHADOW_MIN_ELEVATION)
        if got["samples"]:  # else the point is at the top of the volume: nothing can block the light
            assert got["run_per_rise"] == pytest.approx(1.0 / np.tan(lowest), rel=1e-3)
        hit_uv = np.asarray(march["hit"]["uv"])
        start = march["hit"]["elevation"] if starts_at_hit else ref.elevation_of(heights, 0.1, -0.1)(hit_uv)
        assert got["start"] == pytest.approx(start, abs=2e-5)
        expected = ref.shadow(heights, 0.1, -0.1, hit_uv, start, light[:3], steps=12, radius=radius,
                              hard=shadow == "hard", run_per_rise=got["run_per_rise"] or None)
        assert_same_samples([{"kind": "layer", **s} for s in got["samples"]], expected, f"{technique} shadow at {pixel}")
        if expected:
            horizon = max((s - got["start"]) / (np.linalg.norm(np.asarray(u) - march["hit"]["uv"])) for u, _, s, _ in expected)
            assert got["horizon"] == pytest.approx(max(horizon, 0.0), rel=1e-4, abs=1e-5)
            seen_blocked += got["horizon"] > np.tan(got["theta"])
            seen_lit += got["horizon"] < np.tan(got["theta"] - 0.1)
    assert seen_blocked and seen_lit  # the pixels include both sides of the step's shadow


@pytest.mark.parametrize("field", sorted(FIELDS))
def test_true_intersection_is_the_tracers_and_the_analytic_one(renderer, field):
    from ..parallax.analytic import hits

    renderer.resize(SIZE)
    heights = FIELDS[field]
    scene = column_scene(heights, 60.0)
    probe = Probe(renderer, scene, "relief", {**DEEP, "shadow": "off"})
    drawn = interior(probe.frame("position_eye")[..., 3] > 0.5, margin=3)
    for pixel in pixels_of(drawn, 8):
        uv = probe.at("uv", pixel).astype(np.float64)
        march = read_march(probe, pixel, uv[2:])
        truth = march["truth"]
        view = ref.per_elevation(probe.at("view_ts", pixel).astype(np.float64))
        v = np.array([view[0], -view[1], 1.0]) / np.linalg.norm([view[0], view[1], 1.0])
        exact_uv, exact_e = hits(heights, 0.1, -0.1, uv[2:][None], v[None])
        assert truth["elevation"] == pytest.approx(float(exact_e[0]), abs=1e-7)
        np.testing.assert_allclose(truth["uv"], exact_uv[0], atol=1e-7)
        # relief's binary search converges on it: within a twentieth of a texel here
        assert truth["hit_error_texels"] < 0.05


@pytest.mark.parametrize("technique", ["parallax", "steep-parallax", "pom", "relief", "pom-learnopengl"])
def test_the_hit_of_every_pixel_is_the_one_hit_uv_writes(renderer, technique):
    renderer.resize(SIZE)
    params = {**DEEP, "shadow": "off"} if technique != "pom-learnopengl" else {"height_scale": 0.1}
    params = {k: v for k, v in params.items() if k != "shadow" or technique not in ("parallax",)}
    scene = column_scene(ramp_heights(slope=2.0), 50.0)
    probe = Probe(renderer, scene, technique, params)
    drawn = probe.frame("position_eye")[..., 3] > 0.5
    found = probe.frame("march_hit")[..., :2].astype(np.float64)
    written = decode_hit_uv(renderer.render(scene, technique, 0.0, {**params, "output": "hit-uv"}))
    d = (found % 1.0) - written
    d -= np.round(d)
    assert drawn.sum() > 1000
    assert np.abs(d[drawn]).max() <= 1.0 / 65536 + 1e-6
