"""EXT_meshopt_compression: gltfpack's compressed conformance models load to the plain
models' surfaces within the quantisation gltfpack chose, draw their pictures, and the
numpy filters agree with meshoptimizer's own C decoders.

The files (tests/data/conformance/README.md) were made by gltfpack from the npm registry:
TextureCoordinateTest (``-cc``: 14-bit integer positions, OCTAHEDRAL 8-bit normals, 12-bit
UVs; ``-cc -vpf -vtf``: EXPONENTIAL float positions and UVs; ``-c -cf``: with an external
fallback buffer) and RiggedSimple (``-cc``: QUATERNION animation rotations).
"""

from __future__ import annotations

import shutil
import sys
from dataclasses import replace

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.analysis.metrics import psnr
from bumpkit.errors import InputError, MissingExtraError
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_meshopt import exponential, octahedral, quaternion
from tests.mesh.ktx2_models import glb_parts, write_glb
from tests.mesh.meshopt_reference import meshoptimizer
from tests.mesh.test_conformance import ROOT

PLAIN = ROOT / "TextureCoordinateTest" / "TextureCoordinateTest.glb"
PACKED = ROOT / "TextureCoordinateTest" / "glTF-meshopt" / "TextureCoordinateTest.glb"
FLOATS = ROOT / "TextureCoordinateTest" / "glTF-meshopt" / "TextureCoordinateTest-float.glb"
FALLBACK = ROOT / "TextureCoordinateTest" / "glTF-meshopt-fallback" / "TextureCoordinateTest.glb"
RIGGED = ROOT / "RiggedSimple" / "RiggedSimple.glb"
RIGGED_PACKED = ROOT / "RiggedSimple" / "glTF-meshopt" / "RiggedSimple.glb"

POSITION_STEP = 2.4 / 16383
"""gltfpack's 14-bit positions over the model's 2.4-unit extent (-vp 14): half of it is the
largest error; EXPONENTIAL floats keep 14 bits of mantissa, which is finer."""
NORMAL_ERROR = 1.5 / 127
"""8-bit octahedral normals (-vn 8): a step of 1/127 in x and y of the octahedron."""
UV_STEP = 1 / 4095
"""12-bit texture coordinates (-vt 12)."""


def corners(model) -> list[np.ndarray]:
    """Each mesh's triangles as ``(T, 3, 8)`` corners (position, normal, UV with the
    texture's KHR_texture_transform applied: gltfpack keeps UVs' dequantisation there)."""
    out = []
    for mesh, material in model.meshes:
        uv = mesh.uvs.astype(np.float64)
        texture = model.materials[material].base_color_texture if material is not None else None
        if texture is not None and texture.uv_transform is not None:
            matrix = np.asarray(texture.uv_transform).reshape(3, 3)
            uv = uv @ matrix[:2, :2].T + matrix[:2, 2]
        rows = np.concatenate([mesh.positions, mesh.normals, uv], axis=1)
        out.append(rows[np.asarray(mesh.indices)])
    return out


def worst_differences(model, reference) -> np.ndarray:
    """The largest (position, normal, UV) difference between each triangle of ``model`` and
    the triangle of ``reference`` it matches best, over the same vertices in any cyclic
    order (winding kept); ``inf`` where the triangles do not pair off one to one."""
    found, expected = np.concatenate(corners(model)), np.concatenate(corners(reference))
    if len(found) != len(expected):
        return np.full(3, np.inf)
    rotations = np.stack([np.roll(found, k, axis=1) for k in range(3)], axis=1)  # (T, 3 rotations, 3, 8)
    gaps = np.abs(rotations[:, :, None] - expected[None, None])  # (T, rot, T', 3, 8)
    parts = np.stack([gaps[..., :3].max((-1, -2)), gaps[..., 3:6].max((-1, -2)), gaps[..., 6:].max((-1, -2))], -1)
    best = parts.max(-1).min(1).argmin(1)  # the reference triangle each one matches
    if len(set(best.tolist())) != len(best):  # two triangles matched the same one
        return np.full(3, np.inf)
    chosen = parts[np.arange(len(found)), :, best]  # (T, rot, 3)
    return chosen[np.arange(len(found)), chosen.max(-1).argmin(1)].max(0)


@pytest.mark.parametrize("path", [PACKED, FLOATS, FALLBACK], ids=["integers", "floats", "fallback-file"])
def test_the_decoded_model_is_the_plain_model_within_its_quantisation(path):
    position, normal, uv = worst_differences(load_model(path), load_model(PLAIN))
    assert position <= POSITION_STEP / 2 * 1.01
    assert normal <= NORMAL_ERROR
    assert uv <= UV_STEP / 2 * 1.01


def test_the_comparison_sees_a_wrong_decoding():
    """Positions 1 % off, or one triangle's winding reversed, are found."""
    packed = load_model(PACKED)
    moved = [(replace(m, positions=m.positions * 1.01), k) for m, k in packed.meshes]
    assert worst_differences(replace(packed, meshes=moved), load_model(PLAIN))[0] > 1e-3
    (first, k), *others = packed.meshes
    turned = replace(first, indices=np.concatenate([first.indices[:1, ::-1], first.indices[1:]]))
    assert worst_differences(replace(packed, meshes=[(turned, k), *others]), load_model(PLAIN)).max() > 0.1


@pytest.fixture(scope="module")
def plain_picture(session_renderer):
    session_renderer.resize((96, 72))
    return np.asarray(scenes.build(mesh=PLAIN, environment="none").render(session_renderer))


@pytest.mark.parametrize("path", [PACKED, FLOATS])
def test_the_decoded_model_draws_the_plain_models_picture(session_renderer, plain_picture, path):
    session_renderer.resize((96, 72))
    picture = np.asarray(scenes.build(mesh=path, environment="none").render(session_renderer))
    assert (plain_picture[..., 3] > 0).sum() > 1000  # the model fills much of the frame
    assert psnr(picture, plain_picture) >= 40.0


def test_quaternion_keys_pose_the_skin_as_the_plain_file_does():
    """RiggedSimple at t = 0.5 s (its joints bent): 12-bit QUATERNION rotations, 14-bit
    positions; the skinned vertices agree within a step of the positions' grid."""
    expected, = load_model(RIGGED, seconds=0.5).meshes
    found, = load_model(RIGGED_PACKED, seconds=0.5).meshes
    rest, = load_model(RIGGED).meshes
    extent = float(np.ptp(rest[0].positions, axis=0).max())
    assert np.abs(expected[0].positions - rest[0].positions).max() > 0.1 * extent  # the pose moves it
    assert len(found[0].positions) == len(expected[0].positions)
    gaps = np.linalg.norm(found[0].positions[:, None] - expected[0].positions[None], axis=-1)
    assert max(gaps.min(0).max(), gaps.min(1).max()) <= 4 * extent / 16383  # each vertex has its twin


def _reference(encode, decode, data: np.ndarray, dtype, stride: int, bits: int, *extra) -> tuple[np.ndarray, np.ndarray]:
    """(encoded, decoded by meshoptimizer) of float32 ``data`` for one filter."""
    data = np.ascontiguousarray(data, np.float32)
    encoded = np.zeros((len(data), stride // np.dtype(dtype).itemsize), dtype)
    encode(encoded.ctypes.data, len(data), stride, bits, data.ctypes.data, *extra)
    decoded = encoded.copy()
    decode(decoded.ctypes.data, len(data), stride)
    return encoded, decoded


@pytest.mark.parametrize("stride, bits", [(4, 8), (8, 12), (8, 16)])
def test_octahedral_agrees_with_meshoptimizer(stride, bits):
    c = meshoptimizer()
    rng = np.random.default_rng(bits)
    vectors = rng.normal(size=(500, 3))
    vectors /= np.linalg.norm(vectors, axis=1, keepdims=True)
    data = np.column_stack([vectors, rng.choice([-1.0, 1.0], 500)])  # w: a tangent's sign, passed through
    dtype = np.int8 if stride == 4 else np.int16
    encoded, expected = _reference(c.meshopt_encodeFilterOct, c.meshopt_decodeFilterOct, data, dtype, stride, bits)
    found = octahedral(encoded)
    assert np.abs(found.astype(int) - expected).max() <= 1  # the extension allows one unit in the last place
    top = np.iinfo(dtype).max
    assert np.abs(found[:, :3] / top - vectors).max() < 2.5 / (1 << (bits - 1))
    np.testing.assert_array_equal(found[:, 3], encoded[:, 3])


@pytest.mark.parametrize("bits", [12, 16])
def test_quaternion_agrees_with_meshoptimizer(bits):
    c = meshoptimizer()
    rng = np.random.default_rng(bits)
    quats = rng.normal(size=(500, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    encoded, expected = _reference(c.meshopt_encodeFilterQuat, c.meshopt_decodeFilterQuat, quats, np.int16, 8, bits)
    found = quaternion(encoded)
    assert np.abs(found.astype(int) - expected).max() <= 1
    same = np.sign(np.sum(found / 32767.0 * quats, axis=1, keepdims=True))  # q and -q are one rotation
    assert np.abs(found / 32767.0 - same * quats).max() < 4.0 / (1 << (bits - 1))


def test_exponential_agrees_with_meshoptimizer():
    c = meshoptimizer()
    rng = np.random.default_rng(3)
    values = rng.normal(size=(400, 3)) * 10.0 ** rng.integers(-6, 6, size=(400, 1))
    encoded, expected = _reference(c.meshopt_encodeFilterExp, c.meshopt_decodeFilterExp, values, np.int32, 12, 23, 0)
    found = exponential(encoded)
    np.testing.assert_array_equal(found, expected.view(np.float32))
    np.testing.assert_allclose(found, values, rtol=2.0 ** -21)  # 22 bits of magnitude, rounded
    assert exponential(np.array([(-3 << 24) | 5, (2 << 24) | (0xFFFFFF & -7)], np.int32)).tolist() == [5 / 8, -28.0]


@pytest.mark.parametrize("size, dtype, top", [(2, np.uint16, 60000), (4, np.uint32, 3_000_000)])
def test_triangles_are_what_meshoptimizer_writes_for_each_index_size(size, dtype, top):
    """almeshopt always decodes to 4-byte indices; a 2-byte view keeps their low 16 bits,
    which is what meshoptimizer writes when asked for 2-byte indices."""
    import almeshopt

    c = meshoptimizer()
    rng = np.random.default_rng(5)
    indices = rng.integers(0, top, size=3 * 400).astype(np.uint32)
    stream = almeshopt.encode_index_buffer(indices, top)
    expected = np.zeros(len(indices), dtype)
    assert c.meshopt_decodeIndexBuffer(expected.ctypes.data, len(indices), size, stream, len(stream)) == 0
    np.testing.assert_array_equal(almeshopt.decode_index_buffer(stream, len(indices)).astype(dtype), expected)

    def canonical(triangles):  # the codec may start a triangle at another corner, keeping its winding
        triangles = np.asarray(triangles, np.int64).reshape(-1, 3)
        first = triangles.argmin(1)[:, None]
        return np.take_along_axis(triangles, (first + np.arange(3)) % 3, 1)

    np.testing.assert_array_equal(canonical(expected), canonical(indices))


def test_without_the_meshopt_extra_the_file_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "almeshopt", None)  # import almeshopt raises ImportError
    with pytest.raises(MissingExtraError) as missing:
        load_model(PACKED)
    words = str(missing.value)
    assert "\n" not in words and str(PACKED) in words and "pip install 'bumpkit[meshopt]'" in words
    assert missing.value.exit_code == 3


@pytest.mark.parametrize("module, extra, path", [("almeshopt", "meshopt", PACKED),
                                                  ("alktx2", "ktx2", ROOT / "TextureCoordinateTest" / "glTF-KTX2" /
                                                   "TextureCoordinateTest.glb")])
def test_render_without_the_extra_exits_with_status_3_in_one_line(monkeypatch, capsys, tmp_path, module, extra, path):
    from bumpkit.cli import main

    monkeypatch.setitem(sys.modules, module, None)
    assert main(["render", "--mesh", str(path), "--size", "32x24", "-o", str(tmp_path / "out.png")]) == 3
    words = capsys.readouterr().err.strip()
    assert "\n" not in words and str(path) in words and f"pip install 'bumpkit[{extra}]'" in words
    assert not (tmp_path / "out.png").exists()


def test_without_the_extra_a_fallback_file_is_read(monkeypatch):
    monkeypatch.setitem(sys.modules, "almeshopt", None)
    assert worst_differences(load_model(FALLBACK), load_model(PLAIN))[0] <= POSITION_STEP / 2 * 1.01


def test_with_the_extra_the_fallback_file_is_not_read(tmp_path):
    folder = tmp_path / "packed"
    shutil.copytree(FALLBACK.parent, folder)
    (folder / "TextureCoordinateTest.fallback.bin").unlink()
    assert len(load_model(folder / FALLBACK.name).meshes) == 5


def _changed(tmp_path, change, source=PACKED):
    """``source`` copied to ``tmp_path``, ``change(document, blob)`` applied."""
    document, blob = glb_parts(source)
    blob = bytearray(blob)
    change(document, blob)
    return write_glb(tmp_path / source.name, document, bytes(blob))


def _compressed(document, mode: str) -> tuple[int, dict]:
    return next((i, v["extensions"]["EXT_meshopt_compression"]) for i, v in enumerate(document["bufferViews"])
                if v.get("extensions", {}).get("EXT_meshopt_compression", {}).get("mode") == mode)


@pytest.mark.parametrize("mode", ["ATTRIBUTES", "TRIANGLES"])
@pytest.mark.parametrize("damage", ["header", "truncated"])
def test_a_corrupt_stream_is_one_line_naming_the_file_and_view(tmp_path, mode, damage):
    def corrupt(document, blob):
        index, extension = _compressed(document, mode)
        if damage == "header":
            blob[extension.get("byteOffset", 0)] = 0x55
        else:
            extension["byteLength"] //= 2
        corrupt.index = index

    path = _changed(tmp_path, corrupt)
    with pytest.raises(InputError) as error:
        load_model(path)
    words = str(error.value)
    assert "\n" not in words and words.startswith(str(path))
    assert f"bufferView {corrupt.index} (EXT_meshopt_compression): cannot decode its {mode} data" in words


def test_a_triangle_stream_labelled_indices_is_refused_as_not_that_codecs(tmp_path):
    """The two index codecs' streams start with different headers: meshoptimizer's
    index-sequence decoder (tests/mesh/test_gltf_meshopt_indices.py) refuses the other's."""
    def sequence(document, blob):
        _compressed(document, "TRIANGLES")[1]["mode"] = "INDICES"

    with pytest.raises(InputError, match=r"TextureCoordinateTest\.glb: bufferView \d+ \(EXT_meshopt_compression\): "
                                         r"cannot decode its INDICES data \(\d+ bytes\): the stream is corrupt"):
        load_model(_changed(tmp_path, sequence))


@pytest.mark.parametrize("rule, match", [
    (lambda v, e: e.update(byteStride=6), r"byteStride 6 differs from the bufferView's"),
    (lambda v, e: e.update(count=e["count"] + 1), r"byteLength \d+ is not count x byteStride"),
    (lambda v, e: e.update(filter="SPIRAL"), r"filter 'SPIRAL' is not one of NONE, OCTAHEDRAL"),
    (lambda v, e: e.update(buffer=1), r"its compressed data lies in buffer 1, a fallback buffer"),
])
def test_an_extension_object_that_breaks_the_rules_is_named(tmp_path, rule, match):
    def change(document, blob):
        index, extension = _compressed(document, "ATTRIBUTES")
        rule(document["bufferViews"][index], extension)

    with pytest.raises(InputError, match=match):
        load_model(_changed(tmp_path, change))


def test_a_plain_view_in_the_fallback_buffer_is_refused(tmp_path):
    def plain(document, blob):
        index, _ = _compressed(document, "ATTRIBUTES")
        del document["bufferViews"][index]["extensions"]

    with pytest.raises(InputError, match=r"bufferView \d+ lies in buffer 1, a fallback buffer of "
                                         r"EXT_meshopt_compression, which holds no data"):
        load_model(_changed(tmp_path, plain))


def test_a_rewritten_file_keeps_its_fallback_data(tmp_path, monkeypatch):
    """``bumpkit tangents`` on a file that uses the extension without requiring it (float
    data, ``gltfpack -c -cf -noq``): the output still reads, without the extra, from its
    fallback data, as the same model with tangents."""
    from bumpkit.cli import main

    source = FALLBACK.parent / "TextureCoordinateTest-unquantised.glb"
    out = tmp_path / "with-tangents.glb"
    assert main(["tangents", str(source), "-o", str(out), "-q"]) == 0
    expected = load_model(source)
    monkeypatch.setitem(sys.modules, "almeshopt", None)
    assert worst_differences(load_model(out), expected).max() == 0.0


def test_a_glb_written_from_several_buffers_keeps_the_compressed_bytes_found(tmp_path):
    """write_gltf merges the buffers into the GLB chunk: the extension's own buffer and
    offset move with them (here the stream is in the second buffer)."""
    import almeshopt

    from bumpkit.mesh.gltf_document import GltfDocument
    from bumpkit.mesh.gltf_write import write_gltf

    values = np.arange(24, dtype=np.float32).reshape(8, 3) * 0.5
    stream = almeshopt.encode_vertex_buffer(values.view(np.uint8).reshape(8, 12), version=0)
    document = {"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_meshopt_compression"],
                "buffers": [{"byteLength": 96}, {"byteLength": 4 + len(stream)}],
                "bufferViews": [{"buffer": 0, "byteLength": 96, "byteStride": 12, "extensions": {
                    "EXT_meshopt_compression": {"buffer": 1, "byteOffset": 4, "byteLength": len(stream),
                                                "byteStride": 12, "count": 8, "mode": "ATTRIBUTES"}}}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3"}]}
    out = tmp_path / "two.glb"
    write_gltf(out, document, [bytes(96), b"\0" * 4 + stream], source=out)
    np.testing.assert_array_equal(GltfDocument(out).read_accessor(0), values)
