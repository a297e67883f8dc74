"""A value a glTF file may hold is drawn as the file says, whatever bumpkit's sliders offer:
every number the spec allows for a material property bumpkit draws (a texture-info scale,
negative turning the relief inside out; an alphaCutoff above 1; an ior of 20) reaches the
shader's uniform unchanged within its parameter's range, and beyond it is drawn at the
range's end with a note naming the material and the parameter; never an error about a
parameter the user did not set, never a silent change (bumpkit.scenes.file_values)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.techniques.classic_bump import TEXTURE_SCALE_LIMIT
from tests.mesh.gltf_builder import (
    QUAD_INDICES,
    QUAD_NORMALS,
    QUAD_POSITIONS,
    QUAD_UVS,
    GltfBuilder,
)

FLAT_NORMAL = np.full((4, 4, 3), (128, 128, 255), np.uint8)


def _normal_scale(b, texture, scale):
    return {"normalTexture": {"index": texture, "scale": scale}}


def _coat_normal_scale(b, texture, scale):
    b.json.setdefault("extensionsUsed", []).append("KHR_materials_clearcoat")
    return {"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0,
                                                       "clearcoatNormalTexture": {"index": texture, "scale": scale}}}}


def _alpha_cutoff(b, texture, cutoff):
    return {"alphaMode": "MASK", "alphaCutoff": cutoff}


def _ior(b, texture, ior):
    b.json.setdefault("extensionsUsed", []).append("KHR_materials_ior")
    return {"extensions": {"KHR_materials_ior": {"ior": ior}}}


SCALE_VALUES = [-1.0, 0.0, 0.5, 9.5, -TEXTURE_SCALE_LIMIT, 12.0, -40.0]
PROPERTIES = {  # property: (how the material says it, the uniform it sets, values the spec allows)
    "normalTexture.scale": (_normal_scale, "normal_scale", SCALE_VALUES),
    "KHR_materials_clearcoat.clearcoatNormalTexture.scale": (_coat_normal_scale, "clearcoat_normal_scale", SCALE_VALUES),
    "alphaCutoff": (_alpha_cutoff, "alpha_threshold", [0.0, 0.25, 1.0, 1.5]),
    # 0: the schema's own value besides 1 and above (the Fresnel term 1: a mirror)
    "KHR_materials_ior.ior": (_ior, "ior", [0.0, 1.0, 2.4, 10.0, 20.0]),
}
CASES = [(prop, value) for prop, (_, _, values) in PROPERTIES.items() for value in values]


def _model(tmp_path, material_of, scale):
    b = GltfBuilder()
    texture = b.texture(b.png_image(FLAT_NORMAL))
    material = b.material(name="bumpy", **material_of(b, texture, scale))
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=QUAD_INDICES, material=material))
    return b.write_glb(tmp_path / f"scale{scale:g}.glb")


@pytest.mark.parametrize(("prop", "value"), CASES)
def test_a_files_material_value_is_drawn_as_it_says(tmp_path, prop, value):
    material_of, uniform, _ = PROPERTIES[prop]
    built = scenes.build(mesh=_model(tmp_path, material_of, value))
    parameter = next(p for p in built.binding.technique.all_parameters() if p.name == uniform)
    drawn = float(np.clip(value, parameter.minimum, parameter.maximum))
    assert built.binding.values[uniform] == pytest.approx(drawn)
    said = [str(n) for n in built.notes if uniform in str(n)]
    if drawn == value:
        assert not said, said
    else:
        assert said == [f"material 'bumpy': {uniform} {value:g} is drawn as {drawn:g} "
                        f"(bumpkit draws {parameter.minimum:g}..{parameter.maximum:g})"]


def test_the_sliders_span_what_a_file_may_say():
    """The parameters the texture scales set take every value the loader passes on."""
    from bumpkit.techniques import CATALOGUE
    from bumpkit.techniques.material_layers import CLEARCOAT_NORMAL_SCALE

    parameters = [p for t in CATALOGUE.values() for p in t.parameters if p.name == "normal_scale"]
    assert parameters and CLEARCOAT_NORMAL_SCALE.name == "clearcoat_normal_scale"
    for p in (*parameters, CLEARCOAT_NORMAL_SCALE):
        assert (p.minimum, p.maximum) == (-TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT), p.name
