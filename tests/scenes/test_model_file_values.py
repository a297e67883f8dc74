"""A value a glTF file may hold is drawn as the file says, whatever bumpkit's sliders offer:
every texture-info scale the spec allows (any number; negative turns the relief inside out)
reaches the shader's uniform unchanged within bumpkit's range, and beyond it is drawn at the
range's end with a note naming the material and the property; never an error about a
parameter the user did not set."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.mesh.model import TEXTURE_SCALE_LIMIT
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

FLAT_NORMAL = np.full((4, 4, 3), (128, 128, 255), np.uint8)


def _normal_scale(b, texture, scale):
    return {"normalTexture": {"index": texture, "scale": scale}}


def _coat_normal_scale(b, texture, scale):
    b.json.setdefault("extensionsUsed", []).append("KHR_materials_clearcoat")
    return {"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0,
                                                       "clearcoatNormalTexture": {"index": texture, "scale": scale}}}}


TEXTURE_SCALES = {  # property: (how the material says it, the uniform it sets)
    "normalTexture.scale": (_normal_scale, "normal_scale"),
    "KHR_materials_clearcoat.clearcoatNormalTexture.scale": (_coat_normal_scale, "clearcoat_normal_scale"),
}


def _model(tmp_path, material_of, scale):
    b = GltfBuilder()
    texture = b.texture(b.png_image(FLAT_NORMAL))
    material = b.material(name="bumpy", **material_of(b, texture, scale))
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=QUAD_INDICES, material=material))
    return b.write_glb(tmp_path / f"scale{scale:g}.glb")


@pytest.mark.parametrize("prop", TEXTURE_SCALES)
@pytest.mark.parametrize("scale", [-1.0, 0.0, 0.5, 9.5, -TEXTURE_SCALE_LIMIT, 12.0, -40.0])
def test_a_files_texture_scale_is_drawn_as_it_says(tmp_path, prop, scale):
    material_of, uniform = TEXTURE_SCALES[prop]
    built = scenes.build(mesh=_model(tmp_path, material_of, scale))
    drawn = float(np.clip(scale, -TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT))
    assert built.binding.values[uniform] == pytest.approx(drawn)
    said = [str(n) for n in built.notes if prop in str(n)]
    if drawn == scale:
        assert not said, said
    else:
        assert said == [f"material 'bumpy': {prop} {scale:g} is drawn as {drawn:g} "
                        f"(bumpkit draws -{TEXTURE_SCALE_LIMIT:g}..{TEXTURE_SCALE_LIMIT:g})"]


def test_the_sliders_span_what_a_file_may_say():
    """The parameters the texture scales set take every value the loader passes on."""
    from bumpkit.techniques import CATALOGUE
    from bumpkit.techniques.material_layers import CLEARCOAT_NORMAL_SCALE

    parameters = [p for t in CATALOGUE.values() for p in t.parameters if p.name == "normal_scale"]
    assert parameters and CLEARCOAT_NORMAL_SCALE.name == "clearcoat_normal_scale"
    for p in (*parameters, CLEARCOAT_NORMAL_SCALE):
        assert (p.minimum, p.maximum) == (-TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT), p.name
