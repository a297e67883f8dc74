"""EXT_meshopt_compression's INDICES mode (meshoptimizer's index-sequence codec, decoded by
bumpkit in numpy; its known answers: tests/mesh/test_meshopt_index_sequence.py): bumpkit's decoder
gives meshoptimizer's own decoder's bytes, and refuses what it refuses, for sequences its
encoder wrote, for gltfpack's file and for random and damaged streams; gltfpack's LINES
file (tests/data/meshopt, README there) decodes to the original file's segments, also
where almeshopt's compiled module exports no C function but its module init (as its
Windows wheel does); a TRIANGLE_STRIP whose indices are stored so draws the plain file's
triangles; a broken stream or view is one line naming the file and the view."""

from __future__ import annotations

import ctypes
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.gltf_meshopt import EXTENSION
from bumpkit.mesh.gltf_nodes import local_matrix
from bumpkit.mesh.meshopt_index_sequence import decode_index_sequence
from tests.mesh.gltf_builder import GltfBuilder
from tests.mesh.ktx2_models import glb_parts, write_glb
from tests.mesh.meshopt_reference import WindowsExports, encode_sequence, meshoptimizer, native_decode
from tests.mesh.test_meshopt_index_sequence import VARINT_EXAMPLES

pytest.importorskip("almeshopt")

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "meshopt"
LINES = DATA / "lines.glb"
LINES_PACKED = DATA / "lines-meshopt.glb"


def bumpkit_decode(source: bytes, count: int, stride: int) -> bytes | str:
    try:
        return decode_index_sequence(source, count, stride)
    except ValueError as error:
        return str(error)


@pytest.mark.parametrize("size, dtype, top", [(2, np.uint16, 65535), (4, np.uint32, 2**30)])
def test_a_sequence_decodes_to_what_meshoptimizer_encoded(size, dtype, top):
    rng = np.random.default_rng(size)
    walk = np.cumsum(rng.integers(-3, 4, 3000))  # small steps, the codec's good case
    # and far ones, up to the top (4-byte: 2^30, the largest step the codec keeps: a step is stored
    # in 32 bits with its sign and the baseline it is taken from in the two low ones)
    jumps = rng.integers(0, top, 500, dtype=np.int64)
    indices = np.concatenate([walk - walk.min(), jumps, [0, 0, top, top, 1]]).astype(dtype)
    rng.shuffle(indices[100:400])
    stream = encode_sequence(indices)
    assert len(stream) < indices.nbytes  # compressed, so the decoder did work
    decoded = np.frombuffer(decode_index_sequence(stream, len(indices), size), dtype)
    np.testing.assert_array_equal(decoded, indices)


def test_a_broken_sequence_is_a_value_error_saying_how():
    stream = encode_sequence(np.arange(100, dtype=np.uint32) * 7)
    cases = {"is not an index sequence's": (b"\x55" + stream[1:], 100),
             "cannot hold 100 indices": (stream[:len(stream) // 2], 100),
             "holds 100 indices, not 99": (stream, 99),
             "runs into the stream's 4-byte tail": (stream[:-5] + b"\x80" + stream[-4:], 100)}
    for words, (broken, count) in cases.items():
        with pytest.raises(ValueError, match=words):
            decode_index_sequence(broken, count, 4)
        assert isinstance(native_decode(broken, count, 4), int)  # meshoptimizer refuses it too


def random_streams(rng, trials: int):
    """(stream, count) pairs: random bytes after a header (most refused), high-bit-heavy
    bodies (5-byte varints), sequences meshoptimizer encoded, some with a byte or the
    count changed; every header byte once."""
    for header in range(256):
        yield bytes([header, 2, 4, 6, 0, 0, 0, 0]), 3
    for trial in range(trials):
        count = int(rng.integers(0, 40))
        if trial % 4 == 0:
            yield b"\xd1" + rng.integers(0, 256, int(rng.integers(0, 60)), dtype=np.uint8).tobytes(), count
        elif trial % 4 == 1:
            body = rng.integers(0, 256, count + int(rng.integers(0, 40)), dtype=np.uint8)
            body[rng.random(len(body)) < 0.7] |= 0x80
            yield b"\xd1" + body.tobytes() + bytes(4), count
        else:
            top = 2**32 if trial % 4 == 2 else 300
            stream = bytearray(encode_sequence(rng.integers(0, top, count, dtype=np.uint64).astype(np.uint32)))
            if rng.random() < 0.3:
                stream[int(rng.integers(0, len(stream)))] = int(rng.integers(0, 256))
            yield bytes(stream), max(0, count + int(rng.integers(-2, 3))) if rng.random() < 0.2 else count


def test_bumpkits_decoder_gives_meshoptimizers_bytes_and_refusals():
    rng = np.random.default_rng(11)
    decoded = refused = 0
    for stream, count in random_streams(rng, 2000):
        for stride in (2, 4):
            want, found = native_decode(stream, count, stride), bumpkit_decode(stream, count, stride)
            if isinstance(want, int):
                assert isinstance(found, str), (stream.hex(), count, stride, want)
                refused += 1
            else:
                assert found == want, (stream.hex(), count, stride)
                decoded += 1
    assert decoded > 1000 and refused > 1000  # both sides of the comparison were exercised


def test_the_varint_examples_are_meshoptimizers_values():
    """One index each, on baseline 1 where the value is odd: meshoptimizer's index is the
    zig-zag delta of ``value >> 1`` from 0."""
    for body, value in VARINT_EXAMPLES.items():
        step = value >> 1
        index = (~(step >> 1) if step & 1 else step >> 1) & 0xFFFFFFFF
        assert native_decode(b"\xd1" + body + bytes(4), 1, 4) == index.to_bytes(4, "little")


def test_gltfpacks_indices_stream_decodes_to_meshoptimizers_bytes():
    document, blob = glb_parts(LINES_PACKED)
    compressed = [v["extensions"][EXTENSION] for v in document["bufferViews"] if EXTENSION in v.get("extensions", {})]
    (extension,) = [e for e in compressed if e["mode"] == "INDICES"]
    start = extension.get("byteOffset", 0)
    stream = blob[start:start + extension["byteLength"]]
    decoded = decode_index_sequence(stream, extension["count"], extension["byteStride"])
    assert decoded == native_decode(stream, extension["count"], extension["byteStride"])
    assert len(decoded) == 180 * extension["byteStride"]  # 90 segments


def segments(path: Path) -> np.ndarray:
    """The file's LINES primitive as ``(K, 2, 3)`` world-space end points (read through
    the document: bumpkit draws no lines)."""
    doc = GltfDocument(path)
    node = doc.gltf.nodes[0]
    primitive = doc.gltf.meshes[node.mesh].primitives[0]
    assert primitive.mode == 1  # LINES
    positions = doc.read_accessor(primitive.attributes.POSITION)
    world = local_matrix(node, doc, 0, None)  # gltfpack's dequantisation: the node's scale and offset
    points = positions @ world[:3, :3].T + world[:3, 3]
    return points[doc.read_accessor(primitive.indices, as_float=False).reshape(-1, 2)]


def test_gltfpacks_lines_decode_to_the_original_segments():
    """gltfpack stores a LINES primitive's indices in INDICES mode (14-bit positions); it
    may reorder vertices and segments, so each original segment must have its twin within
    the quantisation step, and the counts agree."""
    doc_json, _ = glb_parts(LINES_PACKED)
    modes = [v["extensions"][EXTENSION]["mode"] for v in doc_json["bufferViews"] if EXTENSION in v.get("extensions", {})]
    assert "INDICES" in modes
    original, packed = segments(LINES), segments(LINES_PACKED)
    assert original.shape == packed.shape
    step = 2.0 / 16383  # gltfpack's 14-bit grid over the points' 2-unit extent
    gaps = np.minimum(np.abs(original[:, None] - packed[None]).max(axis=(2, 3)),  # a segment either way round
                      np.abs(original[:, None] - packed[None, :, ::-1]).max(axis=(2, 3)))
    assert gaps.min(axis=1).max() <= step and gaps.min(axis=0).max() <= step


WINDOWS_RUN = """
import ctypes, sys
import numpy as np
from tests.mesh.meshopt_reference import WindowsExports
from tests.mesh.test_gltf_meshopt_indices import LINES_PACKED, segments
ctypes.CDLL = ctypes.PyDLL = WindowsExports
import almeshopt.almeshopt_avx2 as native
assert not hasattr(ctypes.CDLL(native.__file__), "meshopt_decodeIndexSequence")
np.save(sys.argv[1], segments(LINES_PACKED))
"""


def test_gltfpacks_lines_decode_the_same_where_almeshopt_exports_only_its_init(tmp_path):
    """Under the Windows wheel's exports (:class:`WindowsExports`, from the start of a fresh
    interpreter, so that nothing loaded under Linux's is reused), the INDICES file decodes
    to the same segments: bumpkit's decoder needs no meshopt_* C function."""
    out = tmp_path / "segments.npy"
    run = subprocess.run([sys.executable, "-c", WINDOWS_RUN, str(out)], cwd=REPO, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    np.testing.assert_array_equal(np.load(out), segments(LINES_PACKED))


def test_the_reference_tests_are_skipped_under_the_windows_exports(monkeypatch):
    monkeypatch.setattr(ctypes, "CDLL", WindowsExports)
    with pytest.raises(pytest.skip.Exception, match="exports no meshopt_"):
        meshoptimizer()


def strip_file(path: Path, dtype, *, compressed: bool) -> Path:
    """A 2 x 12 ribbon drawn as one TRIANGLE_STRIP over shuffled vertices; ``compressed``:
    its index view stored in INDICES mode (the plain bytes zeroed, its fallback buffer
    empty), as a writer may store any index list."""
    rng = np.random.default_rng(7)
    order = rng.permutation(24)
    grid = np.array([[x, y, 0.0] for x in np.linspace(-1, 1, 12) for y in (-0.3, 0.3)], np.float32)
    positions = np.empty_like(grid)
    positions[order] = grid  # strip corner k lies at vertex order[k]
    b = GltfBuilder()
    b.node(mesh=b.mesh({"POSITION": positions, "NORMAL": np.tile(np.float32([0, 0, 1]), (24, 1))},
                       indices=order.astype(dtype), mode=5))
    plain = b.write_glb(path)
    if not compressed:
        return plain
    document, blob = glb_parts(plain)
    blob = bytearray(blob)
    accessor = document["accessors"][document["meshes"][0]["primitives"][0]["indices"]]
    view = document["bufferViews"][accessor["bufferView"]]
    start, length = view.get("byteOffset", 0), view["byteLength"]
    stream = encode_sequence(np.frombuffer(bytes(blob[start:start + length]), dtype))
    blob[start:start + length] = bytes(length)  # only the compressed stream holds the indices now
    blob += b"\0" * (-len(blob) % 4)
    view.update(buffer=1, byteOffset=0, extensions={EXTENSION: {
        "buffer": 0, "byteOffset": len(blob), "byteLength": len(stream), "byteStride": np.dtype(dtype).itemsize,
        "mode": "INDICES", "count": len(order)}})
    blob += stream
    document["buffers"] = [{"byteLength": len(blob)}, {"byteLength": length, "extensions": {EXTENSION: {"fallback": True}}}]
    document["extensionsUsed"] = document["extensionsRequired"] = [EXTENSION]
    return write_glb(path, document, bytes(blob))


@pytest.mark.parametrize("dtype", [np.uint16, np.uint32])
def test_a_strip_stored_in_indices_mode_draws_the_plain_strips_triangles(tmp_path, dtype):
    (plain, _), = load_model(strip_file(tmp_path / "plain.glb", dtype, compressed=False)).meshes
    (found, _), = load_model(strip_file(tmp_path / "packed.glb", dtype, compressed=True)).meshes
    assert len(plain.indices) == 22  # 24 strip corners: 22 triangles
    np.testing.assert_array_equal(found.positions[found.indices], plain.positions[plain.indices])


@pytest.mark.parametrize("change, words", [
    (lambda e: e.update(byteLength=e["byteLength"] // 2), "cannot decode its INDICES data"),
    # count x byteStride still the view's byteLength: the stride rule is what refuses it
    (lambda e: e.update(byteStride=1, count=e["count"] * 2), "INDICES needs byteStride 2 or 4 and no filter"),
    (lambda e: e.update(filter="OCTAHEDRAL"), "INDICES needs byteStride 2 or 4 and no filter"),
])
def test_a_bad_indices_view_is_one_line_naming_the_file_and_view(tmp_path, change, words):
    path = strip_file(tmp_path / "packed.glb", np.uint16, compressed=True)
    document, blob = glb_parts(path)
    index, view = next((i, v) for i, v in enumerate(document["bufferViews"]) if EXTENSION in v.get("extensions", {}))
    change(view["extensions"][EXTENSION])
    write_glb(path, document, blob)
    with pytest.raises(InputError) as error:
        load_model(path)
    message = str(error.value)
    assert "\n" not in message and message.startswith(str(path))
    assert f"bufferView {index} ({EXTENSION}): {words}" in message
