"""The glTF lighting core (shaders/common/pbr.glsl), its directional light alone
(environment none; tests/render/test_environment.py has the rest): pixels of a camera-facing quad equal
the specification's BRDF evaluated in numpy (tests/render/pbr_model.py), glTF's
metallic-roughness texture reaches it through its B and G channels, the same material
under the lecture's core follows bumpkit.mesh.pbr's rule, and every technique of the bump
and parallax families draws a glTF model with either core."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_encode
from bumpkit.mesh import pbr as pbr_rule
from bumpkit.mesh.model import MaterialDesc, TextureRef
from bumpkit.render import Lighting, Scene, SurfaceMaps
from bumpkit.scenes.model_scene import material_technique
from bumpkit.techniques import CATALOGUE

from .lighting_model import blinn_phong
from .model_files import write_torus
from .pbr_model import punctual, unit
from .quad_scene import constant_maps, pixel_ray, quad, quad_pixel

SIZE = (64, 64)
TOLERANCE = 2.0 / 255.0
PIXELS = [(32, 32), (22, 24), (42, 40), (26, 42), (40, 22)]  # all on the quad (it spans about 17..47)
# (tangent-space normal, light direction, roughness, metallic, base colour)
SAMPLES = [
    ((0.0, 0.0, 1.0), (0.3, 0.4, 1.0), 0.5, 0.0, (0.8, 0.5, 0.3)),
    ((0.3, -0.2, 1.0), (-0.5, 0.6, 0.8), 0.35, 0.0, (0.2, 0.6, 0.9)),
    ((0.0, 0.0, 1.0), (0.1, -0.2, 1.0), 0.8, 1.0, (0.95, 0.64, 0.54)),
    ((-0.4, 0.1, 1.0), (0.2, 0.2, 1.0), 0.6, 0.5, (0.5, 0.5, 0.5)),
    ((0.2, 0.3, 1.0), (1.0, 0.0, 0.3), 1.0, 0.0, (0.9, 0.9, 0.9)),
    ((0.0, 0.5, 1.0), (0.0, 0.3, 1.0), 0.25, 1.0, (0.56, 0.57, 0.58)),
]
LIGHT = 2.0  # E, below the default so that no sample point clips at 1


def flat_normal_maps(rgba, normal_ts) -> SurfaceMaps:
    """Constant maps whose colour is given in linear light (the BRDF's c as it is) and a
    constant tangent-space normal."""
    n = np.broadcast_to(np.append(unit(normal_ts), 0.0).astype(np.float32), (4, 4, 4)).copy()
    return constant_maps(rgba, 0.0, normal=n, color_srgb=False)


def displayed(linear):
    """The picture's value of a linear radiance with tone mapping off: sRGB-encoded."""
    return srgb_encode(linear)


def eye_view(scene, px, py) -> np.ndarray:
    """Unit vector from the quad's point under pixel (px, py) to the eye."""
    return -pixel_ray(px, py, scene, SIZE)


@pytest.mark.parametrize("normal, light, roughness, metallic, base", SAMPLES)
def test_brdf_equals_the_specification_at_sample_points(renderer, normal, light, roughness, metallic, base):
    renderer.resize(SIZE)
    scene = Scene(mesh=quad(), maps=flat_normal_maps((*base, 1.0), normal), light_eye=light, normal_format="rgba32f",
                  environment=None)
    params = {"lighting": "pbr", "roughness": roughness, "metallic": metallic, "light_intensity": LIGHT, "tone_map": "none"}
    image = renderer.render(scene, "normal-map", 0.0, params).astype(np.float64) / 255.0
    inside = 0
    for px, py in PIXELS:
        expected = punctual(normal, light, eye_view(scene, px, py), base, metallic, roughness, LIGHT)
        inside += int(np.all((expected > 0.02) & (expected < 0.98)))
        np.testing.assert_allclose(image[py, px, :3], displayed(expected), atol=TOLERANCE, err_msg=f"pixel {(px, py)}")
    assert inside >= 3, "the sample points must not all clip"


def test_the_core_is_not_blinn_phong(renderer):
    """The check above can fail: the lecture's core gives other pixels at the same point."""
    renderer.resize(SIZE)
    normal, light, roughness, metallic, base = SAMPLES[0]
    scene = Scene(mesh=quad(), maps=flat_normal_maps((*base, 1.0), normal), light_eye=light, normal_format="rgba32f",
                  environment=None)
    image = renderer.render(scene, "normal-map", 0.0, {"light_intensity": LIGHT}).astype(np.float64) / 255.0
    expected = punctual(normal, light, eye_view(scene, 32, 32), base, metallic, roughness, LIGHT)
    assert np.abs(image[32, 32, :3] - displayed(expected)).max() > 0.05


def metallic_roughness_material(texel) -> tuple[MaterialDesc, SurfaceMaps]:
    mr = np.broadcast_to(np.float32(texel), (4, 4, 4)).copy()
    material = MaterialDesc(name="mr", lighting="pbr", metallic=0.9, roughness=0.7,
                            metallic_roughness_texture=TextureRef(image=mr, source="mr"))
    return material, constant_maps((0.9, 0.6, 0.3, 1.0), 0.0, metallic_roughness=mr, color_srgb=False)


TEXEL = (0.1, 0.6, 0.8, 1.0)  # R (occlusion) unused, G roughness, B metallic


def test_metallic_roughness_texture_feeds_the_core_through_b_and_g(renderer):
    renderer.resize(SIZE)
    material, maps = metallic_roughness_material(TEXEL)
    scene = Scene(mesh=quad(), maps=maps, light_eye=(0.2, 0.3, 1.0), environment=None)
    params = {"lighting": "pbr", "metallic": 0.9, "roughness": 0.7, "light_intensity": LIGHT, "tone_map": "none"}
    image = renderer.render(scene, material_technique(material), 0.0, params).astype(np.float64) / 255.0
    for px, py in PIXELS:
        expected = punctual((0, 0, 1), scene.light_eye, eye_view(scene, px, py), (0.9, 0.6, 0.3), 0.9 * 0.8, 0.7 * 0.6,
                            LIGHT)
        np.testing.assert_allclose(image[py, px, :3], displayed(expected), atol=TOLERANCE)


def test_metallic_roughness_under_the_lecture_core_follows_the_mesh_pbr_rule(renderer):
    """K_diff = c (1 - m), K_spec = 0.04 (1 - m) + c m, K_shi = clamp(2 / r^4 - 2, 1, 1024),
    per pixel, with m and r the factors times the texture."""
    renderer.resize(SIZE)
    material, maps = metallic_roughness_material(TEXEL)
    lighting = Lighting(kspec=(1.0, 1.0, 1.0, 1.0))
    scene = Scene(mesh=quad(), maps=maps, light_eye=(0.2, 0.3, 1.0), lighting=lighting)
    params = {"lighting": "blinn-phong", "metallic": 0.9, "roughness": 0.7}
    image = renderer.render(scene, material_technique(material), 0.0, params).astype(np.float64) / 255.0
    c, m, r = np.array([0.9, 0.6, 0.3]), 0.9 * 0.8, 0.7 * 0.6
    albedo = (*pbr_rule.diffuse_from_metallic(c, m), 1.0)
    specular = (*pbr_rule.specular_from_metallic(c, m), 1.0)
    for px, py in PIXELS:
        q = quad_pixel(scene, px, py, SIZE)
        expected = blinn_phong(albedo, (0, 0, 1), q.l, q.h(), lighting=lighting, specular=specular,
                               shininess=pbr_rule.roughness_to_shininess(r))
        np.testing.assert_allclose(image[py, px, :3], np.clip(expected[:3], 0, 1), atol=TOLERANCE)


BUMP_AND_PARALLAX = sorted(name for name, t in CATALOGUE.items() if t.family in ("classic-bump", "parallax"))


@pytest.fixture(scope="module")
def torus_model(tmp_path_factory) -> Path:
    return write_torus(tmp_path_factory.mktemp("pbr") / "torus.glb", metallic=0.3, roughness=0.6)


@pytest.mark.parametrize("technique", BUMP_AND_PARALLAX)
def test_every_bump_and_parallax_technique_draws_a_gltf_model_with_either_core(renderer, torus_model, technique):
    from bumpkit.scenes.model_scene import model_scene

    renderer.resize(SIZE)
    pictures = {}
    for lighting in ("blinn-phong", "pbr"):
        scene, tech, params = model_scene(torus_model, aspect=1.0, technique=technique, settings=[("lighting", lighting)])
        assert params["lighting"] == lighting
        pictures[lighting] = renderer.render(scene, tech, 0.0, params)
        assert (pictures[lighting][..., 3] > 0).mean() > 0.2, lighting  # the ring fills a good part of the frame
    difference = np.abs(pictures["pbr"].astype(int) - pictures["blinn-phong"]).max(axis=-1)
    assert (difference > 8).mean() > 0.05, "the two cores light the model differently"
