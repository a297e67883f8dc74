"""Explain's shading values against the picture and against numpy: the Blinn-Phong terms add
up to the rendered pixel, follow lighting.glsl's formula from the reported vectors, the
normal-map texel decodes as normal_decode.glsl says, and on a plane the frame and vectors
are the analytic ones (bumpkit.analysis.plane_view)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.commands.explain import default_preset
from bumpkit.errors import InputError
from bumpkit.explain import Probe, explain, explainable_names
from bumpkit.explain.shading import read_shading
from bumpkit.presets import build_preset_scene
from bumpkit.techniques import CATALOGUE, get_preset

SIZE = (96, 72)


def preset_setup(technique: str, preset_name: str | None = None):
    preset = get_preset(preset_name or default_preset(technique))
    names = {p.name for p in CATALOGUE[technique].all_parameters()}
    return build_preset_scene(preset), {k: v for k, v in preset.params.items() if k in names}, preset.phase


def covered_pixels(probe, count: int = 6) -> list[tuple[int, int]]:
    drawn = probe.frame("position_eye")[..., 3] > 0.5
    inner = drawn.copy()
    for axis in (0, 1):
        for shift in (1, -1):
            inner &= np.roll(drawn, shift, axis=axis)
    rows, cols = np.nonzero(inner)
    picks = np.linspace(0, len(rows) - 1, count).round().astype(int)
    return [(int(cols[k]), int(rows[k])) for k in picks]


@pytest.mark.parametrize("technique", explainable_names())
def test_the_terms_add_up_to_the_rendered_pixel(renderer, technique):
    renderer.resize(SIZE)
    scene, params, phase = preset_setup(technique)
    probe = Probe(renderer, scene, technique, params, phase)
    picture = renderer.render(scene, technique, phase, params)
    for pixel in covered_pixels(probe):
        terms = probe.terms(pixel)
        total = terms["ambient"] + terms["diffuse"] + terms["specular"]
        np.testing.assert_allclose(total[:3], terms["shaded"][:3], atol=1e-6)
        rendered = picture[pixel[1], pixel[0], :3].astype(float)
        assert np.abs(np.clip(total[:3], 0, 1) * 255 - rendered).max() <= 2.0, f"{technique} at {pixel}"


@pytest.mark.parametrize("technique, preset", [("normal-map", "normal-map"), ("ggsample09-bump", "ggsample09-bump"),
                                               ("blinn", "blinn"), ("height-bump", "height-bump"),
                                               ("pom", "pom-no-shadows"), ("ggsample09", "ggsample09")])
def test_the_terms_follow_blinn_phong_from_the_reported_vectors(renderer, technique, preset):
    """lighting.glsl: ambient = albedo K_amb L_amb, diffuse = albedo lit max(N.L, 0) K_diff L_diff,
    specular = mask lit max(N.H, 0)^K_shi K_spec L_spec specular_map; in the lecture's path
    N, L, H are the tangent-space vectors the shading used (the MikkTSpace path shades in
    eye space with the same vectors turned by the interpolated frame: close, not equal)."""
    renderer.resize(SIZE)
    scene, params, phase = preset_setup(technique, preset)
    probe = Probe(renderer, scene, technique, params, phase)
    u = {k: np.asarray(probe.uniforms[k], np.float64)[:3] for k in ("ambient_term", "diffuse_factor", "specular_factor")}
    mesh_frame = scene.mesh.tangents is not None
    tolerance = 2e-3 if mesh_frame else 2e-5
    for pixel in covered_pixels(probe):
        s = read_shading(probe, pixel)
        lighting, ts = s["lighting"], s["tangent_space"]
        albedo, specular_map = np.asarray(lighting["albedo"][:3]), np.asarray(lighting["specular_color"][:3])
        n, l, h = (np.asarray(ts[k]) for k in ("normal", "light", "half"))
        lit, mask, shininess = lighting["lit"], lighting["specular_mask"], lighting["shininess"]
        terms = {k: np.asarray(v) for k, v in lighting["terms"].items()}
        np.testing.assert_allclose(terms["ambient"], albedo * u["ambient_term"], atol=1e-6)
        np.testing.assert_allclose(terms["diffuse"], albedo * lit * max(n @ l, 0.0) * u["diffuse_factor"], atol=tolerance)
        expected = mask * lit * max(n @ h, 0.0) ** shininess * u["specular_factor"] * specular_map
        np.testing.assert_allclose(terms["specular"], expected, atol=tolerance, rtol=1e-3)
        for key in ("normal", "light", "half", "view"):
            assert np.linalg.norm(ts[key]) == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("normal_format", ["rgba8", "rgba32f"])
@pytest.mark.parametrize("normal_y, normal_scale", [("up", 1.0), ("down", 2.0)])
def test_the_normal_map_texel_and_its_decode(renderer, normal_format, normal_y, normal_scale):
    """normal_decode.glsl: n = normalize((2 texel - 1 | texel) with y negated for "down" and x, y
    scaled); the texel is the map's, bilinear at the pixel's uv; the surface normal is it."""
    from bumpkit.analysis.height_field import bilinear
    from bumpkit.analysis.reference import normal_texels

    renderer.resize(SIZE)
    scene, params, phase = preset_setup("normal-map", "normal-map")
    scene = replace(scene, normal_format=normal_format)
    params = {**params, "normal_y": normal_y, "normal_scale": normal_scale}
    probe = Probe(renderer, scene, "normal-map", params, phase)
    texels = normal_texels(scene)
    for pixel in covered_pixels(probe):
        s = read_shading(probe, pixel)
        m = s["normal_map"]
        texel = np.asarray(m["texel"])
        n = texel[:3] * 2.0 - 1.0 if normal_format == "rgba8" else texel[:3].copy()
        if normal_y == "down":
            n[1] = -n[1]
        n[:2] *= normal_scale
        np.testing.assert_allclose(m["decoded"], n / np.linalg.norm(n), atol=1e-5)
        np.testing.assert_allclose(s["tangent_space"]["normal"], m["decoded"], atol=1e-6)
        u, v = s["uv"]["shaded_at"]
        expected = bilinear(texels, np.float64(u), np.float64(v))
        expected[3] = expected[3] * (255.0 if normal_format != "rgba8" else 1.0)  # float maps keep heights in 0..255
        np.testing.assert_allclose(texel, expected, atol=3e-3)
        assert m["normal_scale"] == pytest.approx(normal_scale)
        assert ("2 texel.xyz - 1" in m["decode"]) == (normal_format == "rgba8")
        assert ("n.y = -n.y" in m["decode"]) == (normal_y == "down")


@pytest.mark.parametrize("degrees", [0.0, 50.0])
def test_on_a_plane_the_frame_and_vectors_are_the_analytic_ones(renderer, degrees):
    from bumpkit.analysis.plane_view import plane_view
    from bumpkit.analysis.scenes import accuracy_scene
    from bumpkit.scenes.library import material

    renderer.resize(SIZE)
    scene = accuracy_scene(material("bricks"), degrees)
    view = plane_view(scene, SIZE)
    probe = Probe(renderer, scene, "pom", {"shadow": "off"})
    light = np.asarray(scene.light_eye, np.float64) / np.linalg.norm(scene.light_eye)
    for pixel in covered_pixels(probe):
        s = read_shading(probe, pixel)
        frame = s["frame"]
        np.testing.assert_allclose([frame["tangent_eye"], frame["bitangent_eye"], frame["normal_eye"]], view.frame, atol=1e-5)
        assert frame["handedness"] == pytest.approx(1.0, abs=1e-6)
        x, row = pixel
        np.testing.assert_allclose(s["tangent_space"]["view"], view.view_ts[row, x], atol=2e-4)
        np.testing.assert_allclose(s["eye_space"]["view"], -view.direction[row, x], atol=2e-4)
        np.testing.assert_allclose(s["eye_space"]["light"], light, atol=1e-6)
        np.testing.assert_allclose(s["tangent_space"]["light"], view.frame @ light, atol=1e-5)
        half = light - view.direction[row, x]
        np.testing.assert_allclose(s["eye_space"]["half"], half / np.linalg.norm(half), atol=2e-4)
        np.testing.assert_allclose(s["uv"]["polygon"], view.uv0[row, x], atol=1e-4)


def test_the_lecture_frame_is_the_sphere_formula_of_the_normal(renderer):
    """docs/lecture/05-bump-mapping.md#53-tangent-space: t = normalize(n.z, 0, -n.x), b = n x t; and the interpolated
    tangent-space light is that frame's view of the eye-space light (up to interpolation)."""
    renderer.resize(SIZE)
    scene, params, phase = preset_setup("ggsample09-bump")
    probe = Probe(renderer, scene, "ggsample09-bump", params, phase)
    for pixel in covered_pixels(probe):
        s = read_shading(probe, pixel)
        n = np.asarray(s["frame"]["normal_eye"])
        t = np.array([n[2], 0.0, -n[0]]) / np.hypot(n[2], n[0])
        np.testing.assert_allclose(s["frame"]["tangent_eye"], t, atol=1e-5)
        np.testing.assert_allclose(s["frame"]["bitangent_eye"], np.cross(n, t), atol=1e-5)
        assert s["frame"]["handedness"] is None
        light = np.asarray(s["eye_space"]["light"])
        np.testing.assert_allclose(s["tangent_space"]["light"], np.array([t, np.cross(n, t), n]) @ light, atol=0.03)


@pytest.mark.parametrize("technique, preset", [("pom", "pom-shadows"), ("ggsample09-bump", "ggsample09-bump")])
def test_values_read_around_a_pixel_equal_the_whole_frames(renderer, technique, preset):
    """The few-pixel draw (scissored) keeps the quads' derivatives: the march's mip level and
    everything after it are those of the whole frame."""
    renderer.resize(SIZE)
    scene, params, phase = preset_setup(technique, preset)
    probe = Probe(renderer, scene, technique, params, phase)
    for name in ("uv", "march", "march_hit", "shaded", "normal_texel"):
        whole = probe.frame(name)
        for x, row in covered_pixels(probe, 5) + [(0, 0), (SIZE[0] - 1, SIZE[1] - 1)]:
            np.testing.assert_array_equal(probe.at(name, (x, row)), whole[row, x], err_msg=f"{name} at {x},{row}")


def test_a_background_pixel_or_a_technique_without_explain_is_a_one_line_error(renderer):
    renderer.resize(SIZE)
    scene, params, phase = preset_setup("ggsample09-bump")
    with pytest.raises(InputError, match=r"pixel 0,0 shows no surface of ggsample09-bump .*--pixel \d+,\d+"):
        explain(renderer, scene, "ggsample09-bump", params, phase, (0, 0), heat_maps=False)
    with pytest.raises(InputError, match="technique phong has no explain output; explain one of: .*normal-map"):
        Probe(renderer, scene, "phong")
    with pytest.raises(InputError, match="pixel 96,3 is outside the 96x72 frame"):
        explain(renderer, scene, "ggsample09-bump", params, phase, (96, 3))
