"""The material extensions' textures (clearcoatTexture, sheenColorTexture, ...): a texture
black on the plane's left half and white on its right draws, on the right, the frame of
the factors alone and, on the left, the frame of the factor times 0 (factor x texel,
KHR_materials_* READMEs), through the model path as `bumpkit render --mesh` draws it; the
layers' textures packed into the layers of two texture arrays (bumpkit.scenes.layer_maps)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.mesh import load_model

from ..mesh.gltf_builder import GltfBuilder
from .test_file_lights import PLANE, SIZE, plane_point

HALVES = np.zeros((8, 8, 4), np.uint8)
HALVES[:, 4:] = 255  # u < 0.5 black, u > 0.5 white, every channel


def textured_plane(path, extensions: dict, slot: tuple[str, str] | None = None, *, base=(0.8, 0.6, 0.4)):
    """A 4 x 4 plane facing +z with the extensions, ``slot`` (extension, texture) holding
    :data:`HALVES`."""
    b = GltfBuilder()
    extensions = {name: dict(props) for name, props in extensions.items()}
    if slot is not None:
        extensions[slot[0]][slot[1]] = {"index": b.texture(b.png_image(HALVES))}
    material = b.material(name="layered", extensions=extensions, pbrMetallicRoughness={
        "baseColorFactor": [*base, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5})
    b.json["extensionsUsed"] = list(extensions)
    b.node(mesh=b.mesh({"POSITION": PLANE, "NORMAL": np.tile(np.float32([0, 0, 1]), (4, 1)),
                        "TEXCOORD_0": np.float32([[0, 1], [1, 1], [1, 0], [0, 0]])},
                       indices=np.uint16([0, 1, 2, 0, 2, 3]), material=material))
    return b.write_glb(path)


def picture(renderer, path):
    built = scenes.build(mesh=str(path), view=(0, 0), aspect=SIZE[0] / SIZE[1])
    renderer.resize(SIZE)
    return built.render(renderer).astype(int), built


DARK = (0.02, 0.02, 0.02)  # a dark base, where a layer's reflection shows most
COAT = {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.2}
TRANSMISSION = {"KHR_materials_transmission": {"transmissionFactor": 1.0}}
VOLUME = {"thicknessFactor": 1.0, "attenuationDistance": 0.3, "attenuationColor": [0.9, 0.4, 0.1]}
GLOSSY = {"diffuseFactor": [0.6, 0.4, 0.3, 1.0], "specularFactor": [0.5, 0.4, 0.2], "glossinessFactor": 0.8}
CASES = {
    # name: (extensions, textured slot, the extensions that the texel 0 makes)
    "clearcoat": ({"KHR_materials_clearcoat": COAT}, ("KHR_materials_clearcoat", "clearcoatTexture"),
                  {"KHR_materials_clearcoat": {**COAT, "clearcoatFactor": 0.0}}),
    "clearcoat roughness": ({"KHR_materials_clearcoat": {**COAT, "clearcoatRoughnessFactor": 0.7}},
                            ("KHR_materials_clearcoat", "clearcoatRoughnessTexture"),
                            {"KHR_materials_clearcoat": {**COAT, "clearcoatRoughnessFactor": 0.0}}),
    "sheen colour": ({"KHR_materials_sheen": {"sheenColorFactor": [1.0, 0.8, 0.6], "sheenRoughnessFactor": 0.8}},
                     ("KHR_materials_sheen", "sheenColorTexture"), {}),
    "specular": ({"KHR_materials_specular": {"specularFactor": 1.0, "specularColorFactor": [4.0, 2.0, 1.0]}},
                 ("KHR_materials_specular", "specularTexture"),
                 {"KHR_materials_specular": {"specularFactor": 0.0, "specularColorFactor": [4.0, 2.0, 1.0]}}),
    "transmission": (TRANSMISSION, ("KHR_materials_transmission", "transmissionTexture"), {}),
    "thickness": ({**TRANSMISSION, "KHR_materials_volume": VOLUME}, ("KHR_materials_volume", "thicknessTexture"),
                  {**TRANSMISSION, "KHR_materials_volume": {**VOLUME, "attenuationColor": [1.0, 1.0, 1.0]}}),
    "specular-glossiness": ({"KHR_materials_pbrSpecularGlossiness": GLOSSY},
                            ("KHR_materials_pbrSpecularGlossiness", "specularGlossinessTexture"),
                            {"KHR_materials_pbrSpecularGlossiness": {**GLOSSY, "specularFactor": [0.0, 0.0, 0.0],
                                                                     "glossinessFactor": 0.0}}),
}


def halves(camera):
    """(left, right): masks of the pixels well inside each half of the plane (the seam and
    the edges left out: filtering mixes the texels there)."""
    left = np.zeros(SIZE[::-1], bool)
    right = np.zeros(SIZE[::-1], bool)
    for row in range(SIZE[1]):
        for x in range(SIZE[0]):
            p = plane_point(camera, x, row)
            if abs(p[1]) < 1.7 and 0.4 < abs(p[0]) < 1.7:
                (right if p[0] > 0 else left)[row, x] = True
    return left, right


@pytest.mark.parametrize("case", list(CASES))
def test_a_half_black_texture_draws_the_factor_times_its_texel(renderer, tmp_path, case):
    extensions, slot, at_zero = CASES[case]
    base = (0.9, 0.8, 0.7) if "KHR_materials_transmission" in extensions else DARK  # what shows through; or the layer
    textured, built = picture(renderer, textured_plane(tmp_path / "textured.glb", extensions, slot, base=base))
    factors, _ = picture(renderer, textured_plane(tmp_path / "factors.glb", extensions, base=base))
    zero, _ = picture(renderer, textured_plane(tmp_path / "zero.glb", at_zero, base=base))
    left, right = halves(built.scene.camera)
    assert left.sum() > 100 and right.sum() > 100
    assert np.abs(factors - zero)[left].max() > 8, "the layer changes nothing: the check could not fail"
    assert np.abs(textured - factors)[right].max() <= 1, f"{case}: the right half is not the factors' frame"
    assert np.abs(textured - zero)[left].max() <= 1, f"{case}: the left half is not the frame of the factor x 0"


def test_the_layers_textures_are_read_through_their_map_kinds_into_two_packed_arrays(tmp_path):
    """Each slot fills its layer and channel of the packed arrays from the channel its
    extension reads (layer 0 of ``layer``: R clearcoat's R, G clearcoat roughness's G, B
    transmission's R, A thickness's G; layer 1: RGB the coat normal's RGB; layer 0 of
    ``layer_color``: RGB the sheen colour's RGB decoded from sRGB, A the sheen roughness's
    A; layer 1: the specular layer's, beside the sheen's), the channels no texture gives
    the layer's fill; nothing is left out, so no note."""
    from bumpkit.maps.color_space import srgb_decode
    from bumpkit.scenes.layer_maps import layer_maps

    b = GltfBuilder()
    ramp = np.zeros((2, 2, 4), np.uint8)
    ramp[..., 0], ramp[..., 1], ramp[..., 2], ramp[..., 3] = 50, 100, 150, 200
    index = b.texture(b.png_image(ramp))
    info = {"index": index}
    extensions = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatTexture": info,
                                              "clearcoatRoughnessTexture": info, "clearcoatNormalTexture": info},
                  "KHR_materials_transmission": {"transmissionFactor": 1.0, "transmissionTexture": info},
                  "KHR_materials_volume": {"thicknessFactor": 1.0, "thicknessTexture": info},
                  "KHR_materials_sheen": {"sheenColorFactor": [1, 1, 1], "sheenColorTexture": info,
                                          "sheenRoughnessTexture": info},
                  "KHR_materials_specular": {"specularTexture": info}}
    material = b.material(name="all", extensions=extensions)
    b.json["extensionsUsed"] = list(extensions)
    b.node(mesh=b.mesh({"POSITION": PLANE, "NORMAL": np.tile(np.float32([0, 0, 1]), (4, 1)),
                        "TEXCOORD_0": np.float32([[0, 1], [1, 1], [1, 0], [0, 0]])},
                       indices=np.uint16([0, 1, 2, 0, 2, 3]), material=material))
    model = load_model(b.write_glb(tmp_path / "all.glb"))
    packed = layer_maps(model.materials[0])
    assert packed["layer"].shape == (2, 2, 2, 4) and packed["layer_color"].shape == (2, 2, 2, 4)
    np.testing.assert_allclose(packed["layer"][0, 0, 0], np.array([50, 100, 50, 100]) / 255, atol=1e-6)
    np.testing.assert_allclose(packed["layer"][1, 0, 0], [50 / 255, 100 / 255, 150 / 255, 1.0], atol=1e-6)
    colour = [*srgb_decode(np.array([50, 100, 150]) / 255), 200 / 255]
    np.testing.assert_allclose(packed["layer_color"][0, 0, 0], colour, atol=1e-6)
    np.testing.assert_allclose(packed["layer_color"][1, 0, 0], [1.0, 1.0, 1.0, 200 / 255], atol=1e-6)
    assert model.materials[0].specular_weight_texture is not None
    assert model.notes == []


@pytest.mark.parametrize("kind, case", [("layer", "clearcoat"), ("layer_color", "sheen colour")])
def test_map_layer_replaces_the_packed_textures_and_is_refused_where_none_is_drawn(renderer, tmp_path, kind, case):
    """``--map layer=FILE`` (and ``layer_color``) stands for the packed layer textures: on a
    material that draws one it changes the picture, on one that draws none it is refused in
    one line (an option that does not apply)."""
    from bumpkit.scenes.applies import NotApplicable
    from tests.scenes.test_map_option import write_png

    extensions, slot, _ = CASES[case]
    textured = textured_plane(tmp_path / "textured.glb", extensions, slot, base=DARK)
    black = write_png(tmp_path / "black.png", np.zeros((4, 4, 4), np.uint8))
    own, _ = picture(renderer, textured)
    given = scenes.build(mesh=str(textured), view=(0, 0), aspect=SIZE[0] / SIZE[1], map_files={kind: black})
    assert np.abs(np.asarray(given.render(renderer)).astype(int) - own).max() > 8  # the black map takes the layer away
    plain = textured_plane(tmp_path / "plain.glb", extensions, None, base=DARK)
    with pytest.raises(NotApplicable, match=rf"^map {kind}=.*black\.png \(--map\): stands for the textures of the "
                                            r"material's layers \(.*\), and .* draws none of them$"):
        scenes.build(mesh=str(plain), map_files={kind: black})
