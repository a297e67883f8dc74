"""The page reads a material extension's numbers as the importer does: every value the schema
allows (KHR_materials_ior's 0 beside 1 and above) is taken, every other refused in one line
(gltf_draw.js materialLayers against bumpkit.mesh.gltf_material_extensions)."""

from __future__ import annotations

import json

from bumpkit.errors import InputError
from tests.mesh.test_gltf_material_extensions import one_material

IOR_VALUES = [0.0, 0.5, 1.0, 2.4, 12.0, -1.0]


def _native(tmp_path, ior):
    """The importer's ior of a file that says ``ior``, or None where it refuses it."""
    try:
        model = one_material(tmp_path, used=["KHR_materials_ior"], name=f"ior{ior:g}.glb",
                             extensions={"KHR_materials_ior": {"ior": ior}})
    except InputError:
        return None
    return model.materials[0].layers.ior


def test_the_page_takes_the_iors_the_importer_takes(own_page, tmp_path):
    want = [_native(tmp_path, ior) for ior in IOR_VALUES]
    assert want[0] == 0.0 and want[1] is None and want[-1] is None  # the schema's oneOf: 0, or 1 and above
    own_page.visit(own_page.base + "index.html", settle=0)
    got = own_page.evaluate(
        "import('./gltf_draw.js').then(async d => { const data = await d.gltfData(); "
        f"return {json.dumps(IOR_VALUES)}.map(ior => {{ try {{ return d.materialLayers(data, "
        "{ extensions: { KHR_materials_ior: { ior } }, where: 'm' }).ior; } catch (e) { return null; } }); })")
    assert got == want
