"""Image-based lighting of the glTF core (shaders/common/environment.glsl): a white
furnace, the split sum against numpy, metals that reflect something, the environment
behind the scene where the equirect mapping says, and --environment none."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_decode
from bumpkit.mesh import ggsample09_sphere
from bumpkit.mesh.model import MaterialDesc
from bumpkit.render import Scene
from bumpkit.render import environment as environments
from bumpkit.scenes.model_scene import material_technique

from .pbr_model import uniform_environment_light
from .quad_scene import constant_maps, pixel_ray, quad
from .test_pbr import PIXELS, SIZE, displayed, flat_normal_maps

TOLERANCE = 2.0 / 255.0


def sphere_scene(rgba, environment, **overrides) -> Scene:
    """The 64 x 32 sphere in a constant colour, given in linear light."""
    return Scene(mesh=ggsample09_sphere(), maps=constant_maps(rgba, 0.0, color_srgb=False), environment=environment,
                 turns_per_cycle=0.0, **overrides)


def covered(image):
    """Pixels the scene covers whole (alpha 1), in uint8 or float pictures."""
    return image[..., 3] >= (1.0 if image.dtype.kind == "f" else 255)


@pytest.mark.parametrize("roughness, metallic", [(1.0, 0.0), (0.5, 0.0), (0.3, 1.0)])
def test_white_furnace(renderer, roughness, metallic):
    """A white sphere inside a uniform environment of radiance L reflects L everywhere,
    edges included: whatever the Fresnel and the roughness, nothing is lost or gained."""
    renderer.resize(SIZE)
    scene = sphere_scene((1.0, 1.0, 1.0, 1.0), environments.uniform(1.0))
    params = {"lighting": "pbr", "roughness": roughness, "metallic": metallic, "light_intensity": 0.0,
              "environment_intensity": 0.5, "tone_map": "none"}
    image = renderer.render(scene, "phong", 0.0, params).astype(np.float64) / 255.0
    inside = covered(image)
    assert inside.mean() > 0.1
    linear = srgb_decode(image[inside][:, :3])
    np.testing.assert_allclose(linear, 0.5, atol=0.03 * 0.5)  # within 3 %


@pytest.mark.parametrize("normal, roughness, metallic, base", [
    ((0.0, 0.0, 1.0), 0.5, 1.0, (0.9, 0.6, 0.3)),
    ((0.5, 0.3, 1.0), 0.3, 1.0, (0.5, 0.5, 0.5)),
    ((-0.7, 0.2, 0.6), 0.7, 0.5, (0.2, 0.8, 0.4)),
    ((0.2, -0.8, 0.5), 0.2, 0.0, (0.7, 0.3, 0.3)),
])
def test_split_sum_in_a_uniform_environment_equals_numpy(renderer, normal, roughness, metallic, base):
    """Coloured metals and dielectrics at several n.v: the table is read at (n.v, roughness)."""
    renderer.resize(SIZE)
    radiance = 0.6
    scene = Scene(mesh=quad(), maps=flat_normal_maps((*base, 1.0), normal), normal_format="rgba32f",
                  environment=environments.uniform(radiance))
    params = {"lighting": "pbr", "roughness": roughness, "metallic": metallic, "light_intensity": 0.0, "tone_map": "none"}
    image = renderer.render(scene, "normal-map", 0.0, params).astype(np.float64) / 255.0
    lut = environments.split_sum_table()
    for px, py in PIXELS:
        v = -pixel_ray(px, py, scene, SIZE)
        expected = uniform_environment_light(lut, normal, v, base, metallic, roughness, radiance)
        np.testing.assert_allclose(image[py, px, :3], displayed(expected), atol=TOLERANCE, err_msg=f"pixel {(px, py)}")


def luminance(image) -> float:
    rgb = image[covered(image)][:, :3].astype(np.float64) / 255.0
    return float((rgb @ [0.2126, 0.7152, 0.0722]).mean())


def metal_sphere(renderer, lighting, environment="default"):
    material = MaterialDesc(name="silver", lighting="pbr", metallic=1.0, roughness=0.3)
    scene = sphere_scene((0.95, 0.93, 0.88, 1.0), environment)
    renderer.resize(SIZE)
    return renderer.render(scene, material_technique(material), 0.0,
                           {"lighting": lighting, "metallic": 1.0, "roughness": 0.3, "kspec": 1.0})


def test_a_metal_sphere_under_the_default_environment_is_not_dark(renderer):
    pbr = luminance(metal_sphere(renderer, "pbr"))
    lecture = luminance(metal_sphere(renderer, "blinn-phong"))
    assert pbr > 0.3 and pbr > 3 * lecture, (pbr, lecture)


def test_environment_none_leaves_the_directional_light_alone(renderer):
    with_light = luminance(metal_sphere(renderer, "pbr"))
    punctual = luminance(metal_sphere(renderer, "pbr", environment=None))
    assert punctual < 0.5 * with_light


def test_the_background_shows_the_environment_where_the_mapping_says(renderer):
    """Each background pixel is the environment's sharpest level in the direction the pixel
    looks (the ggsample09 camera looks down -z, so eye and world agree), opaque."""
    from bumpkit.maps.environment_light import sample_equirect

    renderer.resize(SIZE)
    env = environments.studio()
    scene = replace(sphere_scene((1.0, 1.0, 1.0, 1.0), env), background="environment")
    image = renderer.render(scene, "phong", 0.0, {"lighting": "pbr", "tone_map": "none"}).astype(np.float64) / 255.0
    assert np.all(image[..., 3] == 1.0)
    level0 = env.lighting().specular[0].astype(np.float64)
    checked = 0
    for px, py in [(2, 2), (60, 3), (5, 60), (61, 61), (32, 1), (1, 32)]:
        d = pixel_ray(px, py, scene, SIZE)
        expected = sample_equirect(level0, d)
        if expected.max() < 0.95:  # not clipped
            np.testing.assert_allclose(image[py, px, :3], displayed(expected), atol=3 / 255, err_msg=f"pixel {(px, py)}")
            checked += 1
    assert checked >= 4


def test_the_lecture_core_ignores_the_environment(renderer):
    renderer.resize(SIZE)
    lit = sphere_scene((0.8, 0.5, 0.3, 1.0), "default")
    dark = sphere_scene((0.8, 0.5, 0.3, 1.0), None)
    np.testing.assert_array_equal(renderer.render(lit, "phong", 0.0), renderer.render(dark, "phong", 0.0))


def test_gouraud_evaluates_the_same_lighting_per_vertex(renderer):
    """Gouraud under the glTF core (punctual and environment light per vertex) comes to
    the per-pixel picture on the dense 64 x 32 sphere, and differs from it on a coarse one."""
    renderer.resize(SIZE)
    params = {"lighting": "pbr", "roughness": 0.7, "metallic": 0.5}
    differences = []
    for mesh in (ggsample09_sphere(), ggsample09_sphere(8, 4)):
        scene = Scene(mesh=mesh, maps=constant_maps((0.8, 0.5, 0.3, 1.0), 0.0), turns_per_cycle=0.0)
        gouraud = renderer.render(scene, "gouraud", 0.0, params).astype(int)
        phong = renderer.render(scene, "phong", 0.0, params).astype(int)
        differences.append(np.abs(gouraud - phong)[..., :3])
    dense, coarse = differences
    assert dense.mean() < 0.5 and np.percentile(dense, 99) <= 3
    assert coarse.mean() > 4 * dense.mean()


def test_the_studio_radiance_comes_from_the_disk_cache_as_made(tmp_path, monkeypatch):
    """The built-in studio read back from the disk cache is the array made in code, bit for
    bit; the first process stores it, the next reads it instead of making it."""
    from bumpkit.maps import environment_light

    monkeypatch.setenv("BUMPKIT_CACHE_DIR", str(tmp_path))
    made = environment_light.studio_environment(environments.STUDIO_WIDTH)
    calls = []
    real = environment_light.studio_environment
    monkeypatch.setattr(environment_light, "studio_environment", lambda width: calls.append(width) or real(width))
    environments.studio.cache_clear()
    try:
        first = environments.studio()
        assert calls == [environments.STUDIO_WIDTH] and len(list(tmp_path.glob("studio-*.npz"))) == 1
        environments.studio.cache_clear()  # as a new process
        second = environments.studio()
        assert calls == [environments.STUDIO_WIDTH]  # read, not made again
    finally:
        environments.studio.cache_clear()
    for env in (first, second):
        assert env.radiance.dtype == np.float32 and not env.radiance.flags.writeable
        assert np.array_equal(env.radiance, made)
    assert environments.ibl_cache_key(second.radiance) == environments.ibl_cache_key(made)
