"""``bumpkit tangents``: TANGENT written, every other attribute kept byte for byte (or copied
exactly where vertices split), inputs never overwritten, outputs atomic."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from bumpkit.cli import main
from bumpkit.errors import InputError
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.tangents import corner_tangents
from tests.mesh.gltf_builder import QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder, quad_builder

CONFORMANCE = Path(os.environ.get("BUMPKIT_CONFORMANCE", Path(__file__).resolve().parents[1] / "data" / "conformance"))


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def primitive_bytes(doc: GltfDocument, mesh=0, primitive=0):
    p = doc.json["meshes"][mesh]["primitives"][primitive]
    attributes = {k: doc.accessor_bytes(v) for k, v in p["attributes"].items()}
    indices = doc.accessor_bytes(p["indices"]) if "indices" in p else None
    return p, attributes, indices


def mirrored_pair(tmp_path, suffix=".glb") -> Path:
    """Two quads sharing an edge, the right one's UVs mirrored: the shared vertices split.
    Extra attributes (COLOR_0 as normalised u8, a morph target) must be copied exactly."""
    b = GltfBuilder()
    positions = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], np.float32)
    uvs = np.array([[0, 1], [1, 1], [0, 1], [0, 0], [1, 0], [0, 0]], np.float32)
    colours = np.arange(24, dtype=np.uint8).reshape(6, 4)
    target = b.accessor(np.full((6, 3), 0.5, np.float32) * np.arange(6, dtype=np.float32)[:, None])
    m = b.mesh({"POSITION": positions, "NORMAL": np.tile(QUAD_NORMALS[:1], (6, 1)), "TEXCOORD_0": uvs,
                "COLOR_0": b.accessor(colours, normalized=True)},
               indices=np.array([0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4], np.uint16), name="Pair")
    b.json["meshes"][m]["primitives"][0]["targets"] = [{"POSITION": target}]
    b.node(mesh=m)
    return b.write_glb(tmp_path / f"pair{suffix}") if suffix == ".glb" else b.write_gltf(tmp_path / "pair.gltf")


@pytest.mark.skipif(not CONFORMANCE.is_dir(), reason="conformance models not found")
@pytest.mark.parametrize("out_name", ["out.glb", "out.gltf"])
def test_round_trip_keeps_every_other_attribute_byte_for_byte(tmp_path, capsys, out_name):
    source = CONFORMANCE / "NormalTangentTest" / "NormalTangentTest.glb"
    out = tmp_path / out_name
    code, stdout, err = run(capsys, "tangents", source, "-o", out)
    assert code == 0, err
    assert stdout.splitlines()[-1] == str(out)
    assert "tangents generated for 3983 vertices, no split" in stdout
    before, after = GltfDocument(source), GltfDocument(out)
    _, attrs0, idx0 = primitive_bytes(before)
    p1, attrs1, idx1 = primitive_bytes(after)
    assert set(attrs1) == set(attrs0) | {"TANGENT"}
    for name, data in attrs0.items():
        assert np.array_equal(attrs1[name], data), name
    assert np.array_equal(idx0, idx1)
    # images, materials and everything else in the JSON are as they were
    for key in ("materials", "textures", "samplers", "images", "nodes", "scenes", "asset"):
        assert after.json.get(key) == before.json.get(key), key
    for k in range(len(before.json["images"])):
        view0 = before.json["bufferViews"][before.json["images"][k]["bufferView"]]
        view1 = after.json["bufferViews"][after.json["images"][k]["bufferView"]]
        blob0 = before.buffers[view0["buffer"]][view0["byteOffset"]:view0["byteOffset"] + view0["byteLength"]]
        blob1 = after.buffers[view1["buffer"]][view1["byteOffset"]:view1["byteOffset"] + view1["byteLength"]]
        assert blob0 == blob1
    # the written tangents are the generated ones
    tangents = after.read_accessor(p1["attributes"]["TANGENT"])
    mesh = load_model(source).meshes[0][0]
    np.testing.assert_array_equal(tangents, mesh.tangents)


def test_split_duplicates_the_other_attributes_exactly(tmp_path, capsys):
    source = mirrored_pair(tmp_path)
    out = tmp_path / "split.gltf"
    code, stdout, err = run(capsys, "tangents", source, "-o", out)
    assert code == 0, err
    assert "2 vertices added by splitting" in stdout
    before, after = GltfDocument(source), GltfDocument(out)
    p0, attrs0, _ = primitive_bytes(before)
    p1, attrs1, _ = primitive_bytes(after)
    tri0 = before.read_accessor(p0["indices"], as_float=False).reshape(-1, 3)
    tri1 = after.read_accessor(p1["indices"], as_float=False).reshape(-1, 3)
    assert len(tri1) == len(tri0) and after.json["accessors"][p1["attributes"]["POSITION"]]["count"] == 8
    for name, data in attrs0.items():
        copied = attrs1[name]
        assert np.array_equal(copied[:6], data), name  # originals first, in order
        # every corner still points at a byte-identical copy of its original vertex
        assert np.array_equal(copied[tri1.reshape(-1)], data[tri0.reshape(-1)]), name
    target0 = before.accessor_bytes(p0["targets"][0]["POSITION"])
    target1 = after.accessor_bytes(p1["targets"][0]["POSITION"])
    assert np.array_equal(target1[tri1.reshape(-1)], target0[tri0.reshape(-1)])
    accessor = after.json["accessors"][p1["attributes"]["COLOR_0"]]
    assert accessor["normalized"] is True and accessor["componentType"] == 5121
    tangents = after.read_accessor(p1["attributes"]["TANGENT"])
    w = tangents[tri1, 3]
    assert np.all(w[:2] == 1) and np.all(w[2:] == -1)  # left quad upright, right quad mirrored


def test_tangents_survive_a_second_pass_unchanged(tmp_path, capsys):
    first, second = tmp_path / "a.glb", tmp_path / "b.glb"
    assert run(capsys, "tangents", mirrored_pair(tmp_path), "-o", first)[0] == 0
    code, stdout, _ = run(capsys, "tangents", first, "-o", second)
    assert code == 0 and "kept (it has TANGENT already)" in stdout
    a, b = GltfDocument(first), GltfDocument(second)
    _, attrs_a, _ = primitive_bytes(a)
    _, attrs_b, _ = primitive_bytes(b)
    assert all(np.array_equal(attrs_a[k], attrs_b[k]) for k in attrs_a)
    code, stdout, _ = run(capsys, "tangents", first, "-o", tmp_path / "c.glb", "--replace")
    assert code == 0 and "tangents generated for 8 vertices, no split" in stdout


def test_external_buffers_and_images_keep_working_from_another_folder(tmp_path, capsys):
    b = quad_builder(material=0)
    b.material(name="N", normalTexture={"index": b.texture(b.png_image(np.full((2, 2, 3), 128, np.uint8),
                                                                       uri="normal map.png"))})
    source = b.write_gltf(tmp_path / "q.gltf")
    (tmp_path / "out").mkdir()
    out = tmp_path / "out" / "q.gltf"
    assert run(capsys, "tangents", source, "-o", out)[0] == 0
    written = json.loads(out.read_text())
    assert written["buffers"][0]["uri"] == "../q.bin"
    assert written["images"][0]["uri"] == "../normal%20map.png"
    assert written["buffers"][1]["uri"].startswith("data:application/octet-stream;base64,")
    # the written file refers to files outside its own folder: read only when allowed
    with pytest.raises(InputError, match=r"buffer 0 uri '\.\./q\.bin' lies outside the model's folder .*"
                                         r"--allow-external-files"):
        load_model(out)
    model = load_model(out, allow_external_files=True)
    np.testing.assert_allclose(model.meshes[0][0].tangents, np.tile([1, 0, 0, 1], (4, 1)))
    assert model.materials[0].normal_texture.image.shape == (2, 2, 3)


def test_primitives_without_uvs_are_skipped_and_reported(tmp_path, capsys):
    b = GltfBuilder()
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS}, indices=np.array([0, 1, 2], np.uint8),
                       name="Bare"))
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "TEXCOORD_0": QUAD_UVS}, name="NoNormals",
                       indices=np.array([0, 1, 2], np.uint8)))
    code, stdout, _ = run(capsys, "tangents", b.write_glb(tmp_path / "b.glb"), "-o", tmp_path / "o.glb")
    assert code == 0
    assert "mesh 'Bare' primitive 0: skipped (no TEXCOORD_0)" in stdout
    assert "mesh 'NoNormals' primitive 0: skipped (no NORMAL)" in stdout


def test_refuses_to_overwrite_the_input(tmp_path, capsys):
    source = mirrored_pair(tmp_path)
    before = source.read_bytes()
    code, _, err = run(capsys, "tangents", source, "-o", source)
    assert code == 1 and err.strip() == f"bumpkit: {source}: refusing to overwrite an input file"
    assert source.read_bytes() == before
    gltf = mirrored_pair(tmp_path, ".gltf")
    code, _, err = run(capsys, "tangents", gltf, "-o", tmp_path / "." / "pair.gltf")
    assert code == 1 and "refusing to overwrite an input file" in err


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    broken = tmp_path / "broken.gltf"
    broken.write_text("{not json")
    out = tmp_path / "out.glb"
    code, _, err = run(capsys, "tangents", broken, "-o", out)
    assert code == 1 and len(err.strip().splitlines()) == 1
    assert err.startswith(f"bumpkit: {broken}: not a valid glTF 2.0 file")
    assert not out.exists() and list(tmp_path.iterdir()) == [broken]
    code, _, err = run(capsys, "tangents", tmp_path / "none.glb", "-o", out)
    assert code == 1 and "none.glb: file not found" in err
    code, _, err = run(capsys, "tangents", broken, "-o", tmp_path / "out.png")
    assert code == 1 and "-o writes a model, not '.png' (choose .gltf, .glb)" in err
    code, _, err = run(capsys, "tangents", mirrored_pair(tmp_path), "-o", tmp_path / "missing" / "o.glb")
    assert code == 1 and "cannot write" in err and "does not exist" in err


def test_corner_tangents_of_the_output_are_the_mesh_tangents(tmp_path, capsys):
    out = tmp_path / "o.glb"
    assert run(capsys, "tangents", mirrored_pair(tmp_path), "-o", out)[0] == 0
    mesh = load_model(out).meshes[0][0]
    corners = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices).tangents
    np.testing.assert_allclose(mesh.tangents[mesh.indices.astype(int)], corners, atol=1e-7)
