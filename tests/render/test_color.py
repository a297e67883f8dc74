"""Colour done right under the glTF core (docs/reference/lighting.md#colour): colour maps are sRGB-decoded,
light is added in linear light, the picture is tone mapped and sRGB-encoded; the lecture's
core uses the maps' values as stored and writes what it computes."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps.color_space import display, srgb_decode, srgb_encode
from bumpkit.render import Scene

from .pbr_model import punctual
from .quad_scene import constant_maps, pixel_ray, quad
from .test_pbr import PIXELS, SIZE

GREY = 0.5  # a 50 % grey as an 8-bit sRGB texture stores it: 128 / 255 after upload
HEAD_ON = (0.0, 0.0, 1.0)


def grey_quad(value=GREY) -> Scene:
    return Scene(mesh=quad(), maps=constant_maps((value, value, value, 1.0), 0.0), light_eye=HEAD_ON, environment=None)


@pytest.mark.parametrize("light", [1.0, 0.5, 0.25])
def test_a_grey_srgb_texture_reads_back_as_the_encoding_of_its_linear_value(renderer, light):
    """Under a light of `light` units (E = light x pi: unit light makes a white matte surface
    reflect 1), tone mapping off: the pixel is srgb_encode(what the BRDF reflects of the
    texture's linear value, decode(0.5) = 0.214), not the stored 0.5 x light."""
    renderer.resize(SIZE)
    scene = grey_quad()
    params = {"lighting": "pbr", "roughness": 1.0, "metallic": 0.0, "light_intensity": light * np.pi, "tone_map": "none"}
    image = renderer.render(scene, "phong", 0.0, params).astype(np.float64) / 255.0
    stored = np.round(GREY * 255) / 255  # what the 8-bit texture holds
    linear = srgb_decode(stored)
    for px, py in PIXELS:
        v = -pixel_ray(px, py, scene, SIZE)
        reflected = punctual(HEAD_ON, HEAD_ON, v, [linear] * 3, 0.0, 1.0, light * np.pi)
        np.testing.assert_allclose(image[py, px, :3], srgb_encode(reflected), atol=1.5 / 255)
        if light < 1.0:  # neither the stored value lit as it is nor a missing decode or encode
            assert abs(image[py, px, 0] - stored * light) > 0.05
            assert abs(image[py, px, 0] - reflected[0]) > 0.05


@pytest.mark.parametrize("tone_map", ["aces", "neutral", "none"])
def test_tone_mappers_equal_numpy(renderer, tone_map):
    """Bright light on a white matte quad: the shoulder of each tone map (numpy reference)."""
    renderer.resize(SIZE)
    scene = grey_quad(1.0)
    for light in (0.3, 1.0, 2.5, 6.0):
        params = {"lighting": "pbr", "roughness": 1.0, "light_intensity": light * np.pi, "tone_map": tone_map}
        image = renderer.render(scene, "phong", 0.0, params).astype(np.float64) / 255.0
        for px, py in PIXELS[:2]:
            v = -pixel_ray(px, py, scene, SIZE)
            linear = punctual(HEAD_ON, HEAD_ON, v, [1.0, 1.0, 1.0], 0.0, 1.0, light * np.pi)
            np.testing.assert_allclose(image[py, px, :3], display(linear[None], tone_map)[0], atol=1.5 / 255,
                                       err_msg=f"{tone_map} at light {light}")


def test_the_tone_maps_differ_where_they_should():
    bright = np.array([[2.0, 1.0, 0.5]])
    assert np.all(display(np.array([[0.3, 0.2, 0.1]]), "neutral") - display(np.array([[0.3, 0.2, 0.1]]), "none") < 0.02)
    assert display(bright, "none")[0, 0] == pytest.approx(1.0) and display(bright, "neutral")[0, 0] < 0.99
    assert np.abs(display(bright, "aces") - display(bright, "neutral")).max() > 0.02


def test_the_lecture_core_uses_stored_values(renderer):
    """Blinn-Phong on the same texture: K_diff x the stored 0.5, nothing decoded or encoded."""
    from bumpkit.render import Lighting

    renderer.resize(SIZE)
    lighting = Lighting(kamb=(0.0, 0.0, 0.0, 1.0), kdiff=(1.0, 1.0, 1.0, 1.0), kspec=(0.0, 0.0, 0.0, 1.0))
    scene = Scene(mesh=quad(), maps=constant_maps((GREY, GREY, GREY, 1.0), 0.0), light_eye=HEAD_ON, lighting=lighting)
    image = renderer.render(scene, "phong", 0.0).astype(np.float64) / 255.0
    np.testing.assert_allclose(image[32, 32, :3], np.round(GREY * 255) / 255, atol=1 / 255)


def grey_material(factor: float, *, srgb: bool = True, bits: int = 8):
    """A glTF material of a uniform texture (8-bit level 128, or the float 128 / 255 a
    16-bit file would give) times a grey ``factor``."""
    from bumpkit.mesh.model import MaterialDesc, TextureRef

    image = np.full((2, 2, 3), 128, np.uint8) if bits == 8 else np.full((2, 2, 3), 128 / 255, np.float32)
    texture = TextureRef(image=image, source="grey", srgb=srgb)
    return MaterialDesc(name="m", base_color=(factor, factor, factor, 1.0), base_color_texture=texture, lighting="pbr")


def test_gltf_base_colour_is_the_factor_times_the_decoded_texture(renderer):
    """baseColorFactor is a uniform (``base_color_factor``) that multiplies the texel after the
    sampler decodes it: c = f x decode(128 / 255), so 0.5 x 0.216 = 0.108, where decoding the
    stored product would give decode(64 / 255) = 0.051; changing it changes the pixel by the
    formula and rebuilds no texture. A texture not marked sRGB is read as stored; a float
    one (16-bit files) takes the float path, decoded in numpy, to the same pixels."""
    from bumpkit.scenes.model_scene import material_maps, material_params, material_technique

    renderer.resize(SIZE)
    lit = {"lighting": "pbr", "roughness": 1.0, "metallic": 0.0, "light_intensity": np.pi, "tone_map": "none",
           "light_eye": HEAD_ON}
    for srgb, bits in ((True, 8), (False, 8), (True, 16)):
        material = grey_material(0.5, srgb=srgb, bits=bits)
        maps = material_maps(material)
        assert maps.color[0, 0, 0] == (128 if bits == 8 else np.float32(128 / 255))  # as stored, no factor in it
        scene = Scene(mesh=quad(), maps=maps, light_eye=HEAD_ON, environment=None)
        technique = material_technique(material)
        texel = srgb_decode(128 / 255) if srgb else 128 / 255
        made = None
        for factor in (0.5, 0.8, 1.0):
            params = {**material_params(material), **lit, "base_color_factor": (factor, factor, factor, 1.0)}
            image = renderer.render(scene, technique, 0.0, params).astype(np.float64) / 255.0
            for px, py in PIXELS:
                v = -pixel_ray(px, py, scene, SIZE)
                reflected = punctual(HEAD_ON, HEAD_ON, v, [factor * texel] * 3, 0.0, 1.0, np.pi)
                np.testing.assert_allclose(image[py, px, :3], srgb_encode(reflected), atol=1.5 / 255,
                                           err_msg=f"factor {factor}, srgb {srgb}, {bits} bits")
            textures = renderer.scene_textures(scene)
            if made is None:
                made = dict(textures._textures)
            assert textures._textures == made  # the same texture objects: no texel was rebuilt
