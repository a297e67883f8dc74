"""The Khronos conformance models (a copy of ../shared/conformance in tests/data/conformance) load as their files say.

Models: Copyright 2017-2018 Analytical Graphics, Inc., CC-BY 4.0, model and textures by
Ed Mackey (see the folder's README). Set BUMPKIT_CONFORMANCE to use another copy.
"""

import os
from pathlib import Path

import numpy as np
import pytest

from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.model import unit_floats
from bumpkit.mesh.tangents import corner_tangents

ROOT = Path(os.environ.get("BUMPKIT_CONFORMANCE", Path(__file__).resolve().parents[1] / "data" / "conformance"))
pytestmark = pytest.mark.skipif(not ROOT.is_dir(), reason=f"conformance models not found at {ROOT}")


def model_path(name, suffix=".glb"):
    return ROOT / name / f"{name}{suffix}"


@pytest.fixture(scope="module")
def models():
    cache = {}

    def get(name, suffix=".glb"):
        key = (name, suffix)
        if key not in cache:
            cache[key] = load_model(model_path(name, suffix) if suffix != "-embedded.gltf"
                                    else ROOT / name / f"{name}-embedded.gltf")
        return cache[key]
    return get


def angle_deg(a, b):
    a = np.asarray(a, np.float64)[..., :3]
    b = np.asarray(b, np.float64)[..., :3]
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...k,...k->...", a, b)))


@pytest.mark.parametrize("name, meshes, triangles, vertices", [
    ("NormalTangentTest", 1, 7774, 3983),
    ("NormalTangentMirrorTest", 1, 5240, 2770),
    ("AlphaBlendModeTest", 9, 61, 137),
    ("TextureCoordinateTest", 5, 10, 20),
    ("TextureSettingsTest", 10, 72, 144),
])
def test_counts(models, name, meshes, triangles, vertices):
    model = models(name)
    assert (len(model.meshes), model.triangle_count, model.vertex_count) == (meshes, triangles, vertices)


def test_accessor_values_spot_checks(models):
    model = models("TextureCoordinateTest")
    by_name = {m.name: m for m, _ in model.meshes}
    # the model's README: TopLeft_TEXCOORD_0 spans about 0 .. 0.4 in both directions
    top_left = by_name["TopLeftMesh"].uvs
    np.testing.assert_allclose(top_left.max(axis=0), [0.3999999463558197, 0.3999999761581421])
    np.testing.assert_allclose(top_left.min(axis=0), [7.915305388905836e-08, 0.0], atol=1e-12)
    tangent_model = models("NormalTangentMirrorTest")
    doc = GltfDocument(model_path("NormalTangentMirrorTest"))
    lo, hi = tangent_model.bounds()
    np.testing.assert_allclose(lo, doc.json["accessors"][1]["min"], rtol=1e-6)
    np.testing.assert_allclose(hi, doc.json["accessors"][1]["max"], rtol=1e-6)


def test_embedded_gltf_equals_glb(models):
    a, b = models("TextureCoordinateTest"), models("TextureCoordinateTest", "-embedded.gltf")
    for (ma, ka), (mb, kb) in zip(a.meshes, b.meshes):
        assert ma.name == mb.name and ka == kb
        np.testing.assert_array_equal(ma.positions, mb.positions)
        np.testing.assert_array_equal(ma.uvs, mb.uvs)
    np.testing.assert_array_equal(a.materials[1].base_color_texture.image, b.materials[1].base_color_texture.image)


def test_alpha_modes_and_cutoffs(models):
    model = models("AlphaBlendModeTest")
    materials = {m.name: m for m in model.materials}
    assert {n: (m.alpha_mode, m.alpha_cutoff) for n, m in materials.items()} == {
        "MatBed": ("OPAQUE", 0.5), "MatBlend": ("BLEND", 0.5), "MatCutoff25": ("MASK", 0.25),
        "MatCutoff75": ("MASK", 0.75), "MatCutoffDefault": ("MASK", 0.5), "MatOpaque": ("OPAQUE", 0.5)}
    assert not materials["MatBed"].double_sided and materials["MatBlend"].double_sided
    # the alpha ramp texture carries alpha (RGBA); its alpha channel is the alpha map
    ramp = materials["MatCutoff25"].alpha_texture
    assert ramp is materials["MatCutoff25"].base_color_texture and ramp.image.shape == (1024, 1024, 4)
    alpha = ramp.single()
    assert alpha.min() == 0.0 and alpha.max() == 1.0
    nodes = {m.name: m for m, _ in model.meshes}
    # node TestBlend is translated by (-1.5, 0, 0): its mesh's centre moves there
    centre = (nodes["TestBlendMesh"].positions.min(0) + nodes["TestBlendMesh"].positions.max(0)) / 2
    assert centre[0] == pytest.approx(-1.5, abs=1e-5)


def test_samplers_and_double_sided(models):
    model = models("TextureSettingsTest")
    materials = {m.name: m for m in model.materials}
    wraps = {n: (m.base_color_texture.wrap_s, m.base_color_texture.wrap_t)
             for n, m in materials.items() if m.base_color_texture is not None}
    assert wraps == {
        "TextureMirrorMaterialT": ("repeat", "mirror"), "TextureMirrorMaterialS": ("mirror", "repeat"),
        "TextureRepeatMaterialT": ("clamp", "repeat"), "TextureClampMaterialT": ("repeat", "clamp"),
        "TextureRepeatMaterialS": ("repeat", "clamp"), "TextureClampMaterialS": ("clamp", "repeat"),
        "DoubleSidedMaterial": ("repeat", "repeat"), "SingleSidedMaterial": ("repeat", "repeat"),
        "LabelMaterial": ("repeat", "repeat")}
    filters = {(t.mag_filter, t.min_filter) for m in materials.values() for t in m.textures().values()}
    assert filters == {("linear", "nearest_mipmap_linear")}
    assert materials["DoubleSidedMaterial"].double_sided and not materials["SingleSidedMaterial"].double_sided
    # the root node's matrix turns the scene (z up in the file) to y up
    assert model.bounds()[1][1] == pytest.approx(4.454, abs=1e-3)


def test_texture_coordinate_orientation(models):
    """Each labelled square samples the image quadrant whose label it shows, upright: the
    uv (0, 0) corner is the image's top left (row 0), and t grows as world y falls."""
    model = models("TextureCoordinateTest")
    image = unit_floats(model.materials[model.meshes[1][1]].base_color_texture.image)
    h, w = image.shape[:2]
    dark = image[..., :3].mean(axis=2) < 0.5
    for mesh, _ in model.meshes:
        if not mesh.has_uvs:
            assert mesh.name == "BackPlaneMesh"
            continue
        p, uv = mesh.positions.astype(np.float64), mesh.uvs.astype(np.float64)
        # world x -> s and world y -> -t
        assert np.corrcoef(p[:, 0], uv[:, 0])[0, 1] > 0.99 and np.corrcoef(p[:, 1], uv[:, 1])[0, 1] < -0.99
        # the outer corner (farthest from the centre) samples the image corner where the
        # checkered L is drawn: the texel there is dark, the quadrant's centre is light
        outer = np.argmax(np.linalg.norm(p[:, :2], axis=1))
        s, t = uv[outer]
        row, col = min(int(t * h), h - 1), min(int(s * w), w - 1)
        window = dark[max(row - 24, 0):row + 24, max(col - 24, 0):col + 24]
        centre_col, centre_row = (uv.mean(axis=0) * [w, h]).astype(int)
        middle = dark[centre_row - 20:centre_row + 20, centre_col - 20:centre_col + 20]
        assert window.mean() > 0.15 and middle.mean() < 0.05, mesh.name
        vertical = "Top" if mesh.name.startswith("Top") else "Bottom"
        assert (row < h / 2) == (vertical == "Top") and (col < w / 2) == ("Left" in mesh.name)


def test_mirror_test_supplied_tangents(models):
    model = models("NormalTangentMirrorTest")
    mesh = model.meshes[0][0]
    doc = GltfDocument(model_path("NormalTangentMirrorTest"))
    supplied = doc.read_accessor(doc.json["meshes"][0]["primitives"][0]["attributes"]["TANGENT"])
    np.testing.assert_array_equal(mesh.tangents, supplied)  # used as given
    # w = -1 exactly on the triangles whose UVs are mirrored (upright ones have a
    # negative signed area in glTF's t-down orientation)
    tri = mesh.indices.astype(int)
    uv = mesh.uvs[tri].astype(np.float64)
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    mirrored = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] > 0
    w = mesh.tangents[tri, 3]
    assert np.all(w[mirrored] == -1) and np.all(w[~mirrored] == 1)
    assert mirrored.sum() == 40
    # the mirrored cells are the flat, normal-mapped quads (z = 0), on both halves
    assert np.abs(mesh.positions[tri[mirrored], 2]).max() < 1e-6
    xs = mesh.positions[tri[mirrored], 0]
    assert xs.min() < 0 < xs.max()


def test_generated_tangents_agree_with_supplied_ones(models):
    mesh = models("NormalTangentMirrorTest").meshes[0][0]
    generated = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices).tangents
    supplied = mesh.tangents[mesh.indices.astype(int)]
    assert angle_deg(generated, supplied).max() < 0.01
    np.testing.assert_array_equal(generated[..., 3], supplied[..., 3])


def test_normal_tangent_test_gets_generated_tangents(models):
    model = models("NormalTangentTest")
    mesh, k = model.meshes[0]
    assert model.materials[k].normal_texture is not None
    assert mesh.vertex_count == 3983 and mesh.tangents is not None  # generated, nothing split
    assert np.all(mesh.tangents[:, 3] == 1.0)  # no mirrored UVs in this model
    np.testing.assert_allclose(np.linalg.norm(mesh.tangents[:, :3], axis=1), 1.0, atol=1e-5)
    assert np.abs(np.einsum("ij,ij->i", mesh.tangents[:, :3], mesh.normals)).max() < 1e-4

