"""The rest of a glTF material on the pixels of a camera-facing quad: emission (with
KHR_materials_emissive_strength, sRGB-decoded under the glTF core) is added, occlusion
with its strength darkens the environment's light (the lecture's ambient term), an unlit
material shows its base colour; and the loader reads texCoord, KHR_texture_transform and
the material extensions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_decode, srgb_encode
from bumpkit.mesh.model import MaterialDesc, TextureRef
from bumpkit.render import Lighting, Scene
from bumpkit.render import environment as environments
from bumpkit.scenes.model_scene import material_maps, material_params, material_technique

from ..mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder
from .quad_scene import quad
from .test_pbr import SIZE

CENTRE = (32, 32)


def constant(value, channels=3) -> TextureRef:
    return TextureRef(image=np.full((2, 2, channels), value, np.float32), source="constant", srgb=channels >= 3)


def draw(renderer, material, *, environment=None, **params):
    maps = material_maps(material)
    scene = Scene(mesh=quad(), maps=maps, environment=environment, light_eye=(0.0, 0.0, 1.0))
    values = {**material_params(material), "tone_map": "none", **params}
    renderer.resize(SIZE)
    image = renderer.render(scene, material_technique(material), 0.0, values)
    return image[CENTRE[1], CENTRE[0], :3].astype(np.float64) / 255.0


@pytest.mark.parametrize("lighting", ["pbr", "blinn-phong"])
def test_emission_is_added_with_its_strength(renderer, lighting):
    glow = MaterialDesc(name="glow", lighting="pbr", base_color=(0.0, 0.0, 0.0, 1.0), metallic=0.0, roughness=1.0,
                        emissive=(0.5, 0.25, 1.0), emissive_texture=constant(0.6), emissive_strength=1.5)
    dark = {"light_intensity": 0.0, "kamb": 0.0, "kdiff": 0.0, "kspec": 0.0}
    got = draw(renderer, glow, lighting=lighting, **dark)
    factor = np.array([0.5, 0.25, 1.0]) * 1.5
    if lighting == "pbr":  # decoded, added in linear light, encoded
        expected = srgb_encode(factor * srgb_decode(0.6))
    else:  # the lecture's: as stored
        expected = np.clip(factor * 0.6, 0, 1)
    np.testing.assert_allclose(got, expected, atol=2 / 255)


def test_occlusion_with_its_strength_scales_the_environment_light(renderer):
    """A white rough dielectric in a uniform environment reflects it whole (the white
    furnace); occlusion 0.4 at strength 0.5 leaves 1 + 0.5 (0.4 - 1) = 0.7 of it."""
    for strength, share in ((1.0, 0.4), (0.5, 0.7), (0.0, 1.0)):
        material = MaterialDesc(name="ao", lighting="pbr", base_color=(1.0, 1.0, 1.0, 1.0), metallic=0.0, roughness=1.0,
                                occlusion_texture=constant(0.4, channels=1), occlusion_strength=strength)
        got = draw(renderer, material, environment=environments.uniform(1.0), light_intensity=0.0,
                   environment_intensity=0.6)
        np.testing.assert_allclose(srgb_decode(got), 0.6 * share, atol=0.01, err_msg=f"strength {strength}")


def test_occlusion_scales_the_lecture_cores_ambient_term(renderer):
    material = MaterialDesc(name="ao", lighting="pbr", base_color=(0.8, 0.8, 0.8, 1.0), metallic=0.0, roughness=1.0,
                            occlusion_texture=constant(0.5, channels=1), occlusion_strength=1.0)
    lighting = Lighting()
    got = draw(renderer, material, lighting="blinn-phong", kamb=1.0, kdiff=0.0, kspec=0.0)
    np.testing.assert_allclose(got, 0.8 * lighting.lamb[0] * 0.5, atol=2 / 255)


@pytest.mark.parametrize("lighting", ["pbr", "blinn-phong"])
def test_an_unlit_material_shows_its_base_colour(renderer, lighting):
    material = MaterialDesc(name="flat", lighting="pbr", base_color=(0.2, 0.5, 0.9, 1.0), unlit=True,
                            emissive=(1.0, 1.0, 1.0))  # unlit: emission is not drawn either
    got = draw(renderer, material, lighting=lighting, environment=environments.studio())
    base = np.array([0.2, 0.5, 0.9])  # glTF's factors are linear: the glTF core shows their encoding
    np.testing.assert_allclose(got, srgb_encode(base) if lighting == "pbr" else base, atol=2 / 255)


def test_the_loader_reads_texcoord_transforms_and_material_extensions(tmp_path):
    from bumpkit.mesh.load import load_model

    b = GltfBuilder()
    image = b.png_image(np.full((2, 2, 3), 200, np.uint8))
    texture = b.texture(image)
    transform = {"offset": [0.5, 0.25], "rotation": math.pi / 2, "scale": [2.0, 3.0], "texCoord": 1}
    material = b.material(name="m", pbrMetallicRoughness={"baseColorTexture": {"index": texture, "extensions": {
        "KHR_texture_transform": transform}}}, emissiveTexture={"index": texture, "texCoord": 1},
        emissiveFactor=[1, 1, 1], extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 4.0},
                                              "KHR_materials_unlit": {}})
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS,
                        "TEXCOORD_1": QUAD_UVS[::-1].copy()}, indices=QUAD_INDICES, material=material))
    b.json["extensionsUsed"] = ["KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_unlit"]
    b.json["extensionsRequired"] = ["KHR_texture_transform"]
    model = load_model(b.write_glb(tmp_path / "m.glb"))
    mat = model.materials[0]
    assert mat.base_color_texture.texcoord == 1 and mat.emissive_texture.texcoord == 1
    assert mat.emissive_strength == 4.0 and mat.unlit and not model.notes
    np.testing.assert_array_equal(model.meshes[0][0].uvs1, QUAD_UVS[::-1])
    m = np.asarray(mat.base_color_texture.uv_transform).reshape(3, 3)
    # u' = T R S u: (1, 0) scaled to (2, 0), turned a quarter (v runs down: (0, -2)), offset
    np.testing.assert_allclose(m @ [1.0, 0.0, 1.0], [0.5, 0.25 - 2.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(m @ [0.0, 1.0, 1.0], [0.5 + 3.0, 0.25, 1.0], atol=1e-12)
    maps = material_maps(mat)
    assert set(maps.uv_transforms) == {"color", "emissive_map"}
    np.testing.assert_allclose(maps.uv_transforms["color"][0], 0.0)  # read on TEXCOORD_1 only
    np.testing.assert_allclose(maps.uv_transforms["emissive_map"][1], np.eye(3))
