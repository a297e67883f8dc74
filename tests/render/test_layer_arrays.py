"""The layers of the two texture arrays the material extensions' textures are packed into
(bumpkit.map_kinds ``layer`` and ``layer_color``): the coat's own normal texture
(KHR_materials_clearcoat's clearcoatNormalTexture) tilts the coat's lobe and Fresnel as the
extension's formula says, n_c = TBN normalize((2 texel - 1) (scale, scale, 1)), and a
material with both the sheen's and the specular layer's textures draws both, each where its
texture says."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_encode
from bumpkit.mesh.material_layers import MaterialLayers
from bumpkit.mesh.model import MaterialDesc, TextureRef

from . import layers_model
from .pbr_model import unit
from .test_file_lights import PLANE, SIZE, plane_point
from .test_layer_textures import DARK, picture
from .test_material_layers import HEAD_ON, LIGHT, OBLIQUE, assert_radiance, draw
from ..mesh.gltf_builder import GltfBuilder

BASE = (0.5, 0.3, 0.2)


def coated(normal_texel=None, *, scale: float = 1.0) -> MaterialDesc:
    """A rough base under a glossy coat, the coat's normal texture a constant ``normal_texel``
    (RGB in 0..1) or none."""
    texture = None
    if normal_texel is not None:
        texture = TextureRef(image=np.broadcast_to(np.float32([*normal_texel, 1.0]), (4, 4, 4)).copy(), source="coat")
    return MaterialDesc(name="coated", lighting="pbr", base_color=(*BASE, 1.0), roughness=0.8,
                        clearcoat_normal_texture=texture, clearcoat_normal_scale=scale,
                        layers=MaterialLayers(clearcoat=1.0, clearcoat_roughness=0.25))


@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_the_coat_normal_texture_tilts_the_coats_lobe_and_fresnel(renderer, scale):
    """Under an oblique light, a coat normal leaning towards the half vector: the base is lit
    by the surface's normal, the coat's lobe and Fresnel by n_c (numpy, layers_model)."""
    v = np.array([0.0, 0.0, 1.0])
    lean = unit(unit(OBLIQUE) + v) * np.array([0.8, 0.8, 1.0])  # near the half vector
    texel = unit(lean) * 0.5 + 0.5
    got, v = draw(renderer, coated(texel, scale=scale), light=OBLIQUE)
    n_coat = unit((2 * texel - 1) * np.array([scale, scale, 1.0]))
    below = layers_model.punctual(HEAD_ON, OBLIQUE, v, BASE, 0.0, 0.8, LIGHT)
    assert_radiance(got, layers_model.clearcoat_over(below, n_coat, OBLIQUE, v, 1.0, 0.25, LIGHT))
    flat = layers_model.clearcoat_over(below, HEAD_ON, OBLIQUE, v, 1.0, 0.25, LIGHT)
    assert np.abs(srgb_encode(got) - srgb_encode(np.clip(flat, 0, 1))).max() > 10 / 255  # the check could fail
    plain, _ = draw(renderer, coated(), light=OBLIQUE)
    assert_radiance(plain, flat)  # without the texture: the surface's normal, as before


def test_a_flat_coat_normal_texture_draws_the_coat_of_the_surfaces_normal(renderer):
    flat, _ = draw(renderer, coated((0.5, 0.5, 1.0)), light=OBLIQUE)
    plain, _ = draw(renderer, coated(), light=OBLIQUE)
    np.testing.assert_allclose(srgb_encode(flat), srgb_encode(plain), atol=1 / 255)


HALVES = np.zeros((8, 8, 4), np.uint8)
HALVES[:, 4:] = 255  # u < 0.5 black, u > 0.5 white, every channel
ROWS = np.zeros((8, 8, 4), np.uint8)
ROWS[4:] = 255  # image rows 0..3 (glTF's v < 0.5: the plane's y > 0) black, the rest white


def layered_plane(path, extensions: dict, textures: dict[tuple[str, str], np.ndarray | dict]):
    """A 4 x 4 plane facing +z (tests/render/test_layer_textures.py's) with the extensions,
    each (extension, slot) in ``textures`` holding its image (or a texture info's
    properties with the image under ``image``)."""
    b = GltfBuilder()
    extensions = {name: dict(props) for name, props in extensions.items()}
    for (extension, slot), image in textures.items():
        info = dict(image) if isinstance(image, dict) else {"image": image}
        extensions[extension][slot] = {**info, "index": b.texture(b.png_image(info.pop("image")))}
        extensions[extension][slot].pop("image", None)
    material = b.material(name="layered", extensions=extensions, pbrMetallicRoughness={
        "baseColorFactor": [*DARK, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5})
    b.json["extensionsUsed"] = list(extensions)
    b.node(mesh=b.mesh({"POSITION": PLANE, "NORMAL": np.tile(np.float32([0, 0, 1]), (4, 1)),
                        "TANGENT": np.tile(np.float32([1, 0, 0, 1]), (4, 1)),
                        "TEXCOORD_0": np.float32([[0, 1], [1, 1], [1, 0], [0, 0]])},
                       indices=np.uint16([0, 1, 2, 0, 2, 3]), material=material))
    return b.write_glb(path)


def regions(camera):
    """Masks of the plane's pixels well inside each half: (u < 0.5, u > 0.5, y > 0, y < 0)
    (the seams and edges left out: filtering mixes the texels there)."""
    masks = np.zeros((4, SIZE[1], SIZE[0]), bool)
    for row in range(SIZE[1]):
        for x in range(SIZE[0]):
            p = plane_point(camera, x, row)
            inside = abs(p[0]) < 1.7 and abs(p[1]) < 1.7
            if inside and abs(p[0]) > 0.4:
                masks[0 if p[0] < 0 else 1, row, x] = True
            if inside and abs(p[1]) > 0.4:
                masks[2 if p[1] > 0 else 3, row, x] = True
    return masks


def test_a_files_coat_normal_texture_tilts_the_coat_where_it_says(renderer, tmp_path):
    """Through the model path (`bumpkit render --mesh`): a coat normal texture flat on the
    plane's left half and tilted on its right, with its scale, leaves the left half the
    frame of the coat without the texture and changes the right."""
    tilted = np.zeros((8, 8, 4), np.uint8)
    tilted[..., 3] = 255
    tilted[:, :4, :3] = (128, 128, 255)
    tilted[:, 4:, :3] = np.round((unit(np.array([0.6, 0.3, 1.0])) * 0.5 + 0.5) * 255)
    coat = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.15}}
    path = layered_plane(tmp_path / "normal.glb", coat,
                         {("KHR_materials_clearcoat", "clearcoatNormalTexture"): {"image": tilted, "scale": 0.7}})
    textured, built = picture(renderer, path)
    plain, _ = picture(renderer, layered_plane(tmp_path / "plain.glb", coat, {}))
    left, right, _, _ = regions(built.scene.camera)
    assert left.sum() > 100 and right.sum() > 100
    assert "MATERIAL_CLEARCOAT_NORMAL_MAP" in built.technique.features and not built.notes
    assert built.params["clearcoat_normal_scale"] == pytest.approx(0.7)
    assert np.abs(textured - plain)[left].max() <= 1, "the flat half is not the coat of the surface's normal"
    assert np.abs(textured - plain)[right].max() > 8, "the tilted half does not move the coat's highlight"


def test_sheen_and_specular_textures_are_both_drawn_each_where_it_says(renderer, tmp_path):
    """Sheen colour black on the left half, specular weight black on the top half: the frame
    of both textures is the sheen-textured frame (specular by its factors) where the
    specular texel is white and differs where it is black, and the specular-textured frame
    (sheen by its factors) where the sheen texel is white and differs where it is black."""
    layers = {"KHR_materials_sheen": {"sheenColorFactor": [1.0, 0.9, 0.8], "sheenRoughnessFactor": 0.6},
              "KHR_materials_specular": {"specularFactor": 1.0, "specularColorFactor": [4.0, 3.0, 2.0]}}
    sheen = (("KHR_materials_sheen", "sheenColorTexture"), HALVES)
    specular = (("KHR_materials_specular", "specularTexture"), ROWS)
    both, built = picture(renderer, layered_plane(tmp_path / "both.glb", layers, dict([sheen, specular])))
    sheen_only, _ = picture(renderer, layered_plane(tmp_path / "sheen.glb", layers, dict([sheen])))
    specular_only, _ = picture(renderer, layered_plane(tmp_path / "specular.glb", layers, dict([specular])))
    left, right, top, bottom = regions(built.scene.camera)
    assert {"MATERIAL_SHEEN_MAP", "MATERIAL_SPECULAR_MAP"} <= set(built.technique.features)
    assert not any("not read" in note for note in built.notes)
    assert np.abs(both - sheen_only)[bottom].max() <= 1
    assert np.abs(both - sheen_only)[top].max() > 8, "the specular texture is not drawn"
    assert np.abs(both - specular_only)[right].max() <= 1
    assert np.abs(both - specular_only)[left].max() > 8, "the sheen texture is not drawn"
