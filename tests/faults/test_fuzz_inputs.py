"""Malformed inputs, generated: whatever the bytes, reading them either works or raises
bumpkit's one-line InputError, never another exception.

Images: random bytes under every image suffix, valid files of every format cut short,
overwritten in their header or followed by random bytes. glTF: a valid file whose JSON
has one property replaced, removed or retyped (accessors, views, nodes, materials...)
or whose buffer bytes are changed. OBJ: files of generated statements (v, vt, vn, f with
every corner form, mtllib, usemtl, s, o, g and garbage) with generated MTL libraries.
The memory budget is set low (64 MiB) so that a header promising a huge image is refused
quickly instead of decoded. A few of each also go through the CLI: exit status 1, one line.
"""

from __future__ import annotations

import base64
import copy
import io
import json
import os
import tempfile
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.io import load_image, read_height, read_image, write_png
from bumpkit.io.float_images import read_float_image, write_exr, write_npy
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.gltf_tangents import add_tangents
from tests.mesh.gltf_builder import quad_builder

FUZZ = settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", 40)), deadline=None, suppress_health_check=[HealthCheck.too_slow])
LOW_BUDGET = {"BUMPKIT_MAX_MEMORY": "64M"}


def sample_files() -> dict[str, bytes]:
    """One small valid file per format and flavour: (name with suffix) -> bytes."""
    rng = np.random.default_rng(3)
    pixels = rng.integers(0, 256, (6, 5, 4)).astype(np.uint8)
    files = {}
    for fmt, suffix, mode in (("PNG", ".png", "RGBA"), ("PNG", ".png", "P"), ("JPEG", ".jpg", "RGB"),
                              ("BMP", ".bmp", "RGB"), ("GIF", ".gif", "P"), ("WEBP", ".webp", "RGBA"),
                              ("TGA", ".tga", "RGBA"), ("PNG", ".png", "LA")):
        image = Image.fromarray(pixels, "RGBA").convert(mode)
        stream = io.BytesIO()
        image.save(stream, format=fmt)
        files[f"{mode.lower()}{suffix}"] = stream.getvalue()
    with tempfile.TemporaryDirectory() as folder:
        base = Path(folder)
        write_png(base / "a16.png", rng.integers(0, 65536, (6, 5, 3)).astype(np.uint16), bits=16)
        write_exr(base / "a.exr", rng.standard_normal((6, 5, 3)).astype(np.float32))
        write_npy(base / "a.npy", rng.standard_normal((6, 5, 2)).astype(np.float32))
        for name in ("a16.png", "a.exr", "a.npy"):
            files[name] = (base / name).read_bytes()
    return files


SAMPLES = sample_files()
SUFFIXES = [".png", ".jpg", ".tga", ".bmp", ".gif", ".webp", ".exr", ".npy", ".icb"]


def read_every_way(path: Path) -> None:
    """Every reader that takes this suffix; each must succeed or raise InputError."""
    readers = [read_float_image] if path.suffix in (".exr", ".npy") else [
        load_image, read_image, lambda p: read_image(p, channels=4), read_height, lambda p: read_height(p, channel="a")]
    for reader in readers:
        try:
            reader(path)
        except InputError as err:
            assert "\n" not in str(err)


def try_bytes(name: str, data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder, mock.patch.dict(os.environ, LOW_BUDGET):
        path = Path(folder) / name
        path.write_bytes(data)
        read_every_way(path)


@FUZZ
@given(suffix=st.sampled_from(SUFFIXES), data=st.binary(max_size=300))
def test_random_bytes(suffix, data):
    try_bytes(f"x{suffix}", data)


@FUZZ
@given(name=st.sampled_from(sorted(SAMPLES)), cut=st.floats(0, 1, exclude_max=True))
def test_truncated_files(name, cut):
    data = SAMPLES[name]
    try_bytes(name, data[: int(len(data) * cut)])


@FUZZ
@given(name=st.sampled_from(sorted(SAMPLES)), edits=st.lists(st.tuples(st.integers(0, 63), st.integers(0, 255)),
                                                             min_size=1, max_size=6))
def test_overwritten_headers(name, edits):
    data = bytearray(SAMPLES[name])
    for offset, value in edits:
        if offset < len(data):
            data[offset] = value
    try_bytes(name, bytes(data))


@FUZZ
@given(name=st.sampled_from(sorted(SAMPLES)), keep=st.integers(8, 80), tail=st.binary(min_size=1, max_size=200))
def test_random_bytes_after_a_valid_header(name, keep, tail):
    try_bytes(name, SAMPLES[name][:keep] + tail)


# -- glTF ---------------------------------------------------------------------------------

def base_gltf() -> tuple[dict, bytes]:
    b = quad_builder(material=0)
    texture = b.texture(b.png_image(np.full((2, 2, 3), 128, np.uint8)), sampler={"wrapS": 33071})
    b.material(name="M", normalTexture={"index": texture}, pbrMetallicRoughness={"baseColorFactor": [1, 1, 1, 1]})
    b.node(mesh=0, translation=[1, 0, 0], rotation=[0, 0, 0, 1], scale=[1, 2, 1])
    sparse_values = b.view(np.float32([[0, 0, 0.5]]).tobytes())
    sparse_indices = b.view(np.uint16([1]).tobytes())
    b.json["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": sparse_indices, "componentType": 5123},
                                        "values": {"bufferView": sparse_values}}
    doc = b._document(None)
    return doc, bytes(b.blob)


BASE_GLTF = base_gltf()

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-2**40, 2**40) | st.sampled_from([0, 1, -1, 4, 5, 6, 2**31, 2**32 + 1])
    | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8)
    | st.sampled_from(["../x.bin", "/etc/hostname", "data:,", "data:application/octet-stream;base64,@@", "VEC3",
                       "SCALAR", "MAT4", "BLEND", "MASK"]),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=6), children, max_size=3),
    max_leaves=6)


def paths_of(value, prefix=()):
    """Every (path, value) in a JSON document, depth first."""
    yield prefix, value
    if isinstance(value, dict):
        for key, item in value.items():
            yield from paths_of(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from paths_of(item, prefix + (index,))


BASE_PATHS = [path for path, _ in paths_of(BASE_GLTF[0]) if path]


def mutated(doc: dict, path: tuple, action: str, value) -> dict:
    doc = copy.deepcopy(doc)
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    if action == "delete" and isinstance(parent, dict):
        del parent[path[-1]]
    elif action == "append" and isinstance(parent[path[-1]], list):
        parent[path[-1]].append(value)
    else:
        parent[path[-1]] = value
    return doc


def load_gltf_every_way(path: Path) -> None:
    for call in (lambda: load_model(path), lambda: add_tangents(GltfDocument(path))):
        try:
            call()
        except InputError as err:
            assert "\n" not in str(err)


def write_glb(path: Path, doc: dict, blob: bytes) -> None:
    import struct

    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(blob), b"BIN\0") + blob
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


@FUZZ
@given(path=st.sampled_from(BASE_PATHS), action=st.sampled_from(["set", "delete", "append"]), value=JSON_VALUES,
       container=st.sampled_from(["glb", "gltf"]))
def test_gltf_json_with_one_property_changed(path, action, value, container):
    doc, blob = BASE_GLTF
    doc = mutated(doc, path, action, value)
    with tempfile.TemporaryDirectory() as folder, mock.patch.dict(os.environ, LOW_BUDGET):
        file = Path(folder) / f"m.{container}"
        if container == "glb":
            write_glb(file, doc, blob)
        else:
            doc = copy.deepcopy(doc)
            buffers = doc.get("buffers")
            if isinstance(buffers, list) and buffers and isinstance(buffers[0], dict) and "uri" not in buffers[0]:
                buffers[0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
            file.write_text(json.dumps(doc))
        load_gltf_every_way(file)


@FUZZ
@given(edits=st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), min_size=1, max_size=8),
       cut=st.integers(0, 10**6))
def test_gltf_buffer_bytes_changed_or_cut(edits, cut):
    doc, blob = BASE_GLTF
    data = bytearray(blob)
    for offset, value in edits:
        data[offset % len(data)] = value
    with tempfile.TemporaryDirectory() as folder, mock.patch.dict(os.environ, LOW_BUDGET):
        file = Path(folder) / "m.glb"
        write_glb(file, doc, bytes(data))
        raw = file.read_bytes()
        file.write_bytes(raw[: max(1, cut % (len(raw) + 1))])
        load_gltf_every_way(file)


# -- OBJ and MTL --------------------------------------------------------------------------

NUMBER = st.one_of(st.floats(-1e6, 1e6).map(repr), st.sampled_from(["nan", "inf", "-inf", "1e400", "x", "", "0x10"]),
                   st.integers(-5, 5).map(str))
INDEX = st.one_of(st.integers(-6, 8).map(str), st.sampled_from(["", "x", "99999999999999999999", "1.5"]))
CORNER = st.one_of(INDEX, st.builds(lambda a, b: f"{a}/{b}", INDEX, INDEX), st.builds(lambda a, c: f"{a}//{c}", INDEX, INDEX),
                   st.builds(lambda a, b, c: f"{a}/{b}/{c}", INDEX, INDEX, INDEX), st.just("1/2/3/4"))
OBJ_LINE = st.one_of(
    st.builds(lambda xs: "v " + " ".join(xs), st.lists(NUMBER, max_size=5)),
    st.builds(lambda xs: "vt " + " ".join(xs), st.lists(NUMBER, max_size=3)),
    st.builds(lambda xs: "vn " + " ".join(xs), st.lists(NUMBER, max_size=4)),
    st.builds(lambda cs: "f " + " ".join(cs), st.lists(CORNER, max_size=6)),
    st.sampled_from(["usemtl a", "usemtl missing", "usemtl", "mtllib m.mtl", "mtllib none.mtl", "mtllib ../up.mtl",
                     "mtllib /etc/hostname", "s 1", "s off", "s 99999999999999999999999", "s x", "o", "g thing",
                     "l 1 2", "p 1", "# c", "", "\x00\xff", "vp 1 2"]),
    st.text(max_size=12),
)
MTL_LINE = st.one_of(
    st.sampled_from(["newmtl a", "newmtl", "Kd 1 0 0", "Kd x", "Kd", "Ks spectral f.rfl", "Ns 10", "d 0.5", "Tr 0.2",
                     "map_Kd t.png", "map_Kd missing.png", "map_Kd ../t.png", "map_Kd", "bump -bm x t.png",
                     "bump -bm 2 t.png", "norm t.png", "map_d -imfchan q t.png", "map_Kd -o 1 2 t.png",
                     "disp -clamp on t.png", "map_Ks -s", "illum 2"]),
    st.text(max_size=12),
)
QUAD = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"


@FUZZ
@given(lines=st.lists(OBJ_LINE, max_size=12), mtl=st.lists(MTL_LINE, max_size=8), prefix=st.booleans())
def test_obj_files_of_generated_statements(lines, mtl, prefix):
    with tempfile.TemporaryDirectory() as folder, mock.patch.dict(os.environ, LOW_BUDGET):
        base = Path(folder)
        Image.new("RGB", (2, 2), (128, 128, 255)).save(base / "t.png")
        (base / "m.mtl").write_text("newmtl a\n" + "\n".join(mtl) + "\n", encoding="utf-8", errors="surrogatepass")
        text = (QUAD if prefix else "") + "\n".join(lines) + "\n"
        path = base / "m.obj"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        try:
            load_model(path)
        except InputError as err:
            assert "\n" not in str(err)


# -- through the CLI ----------------------------------------------------------------------

def run_cli(capsys, *args):
    from bumpkit.cli import main

    code = main([str(a) for a in args])
    return code, *capsys.readouterr()


@pytest.mark.parametrize("kind", ["normal", "blinn", "height", "mips"])
@pytest.mark.parametrize("case", ["truncated png", "truncated 16-bit png", "random bytes", "png header then noise"])
def test_bake_says_it_in_one_line(tmp_path, capsys, case, kind):
    """Every bake of an input file: one line, naming the file once (an InputError is also a
    ValueError, and must not be prefixed with the file a second time)."""
    data = SAMPLES["a16.png" if "16-bit" in case else "rgba.png"]
    data = {"truncated png": data[: len(data) // 2], "truncated 16-bit png": data[: len(data) // 2],
            "random bytes": os.urandom(200), "png header then noise": data[:33] + os.urandom(100)}[case]
    source = tmp_path / "h.png"
    source.write_bytes(data)
    out_path = tmp_path / ("mips" if kind == "mips" else "n.png")
    code, out, err = run_cli(capsys, "bake", kind, source, "-o", out_path)
    assert code == 1 and err.count("\n") == 1 and err.startswith(f"bumpkit: {source}: "), err
    assert err.count(str(source)) == 1, err
    assert not out_path.exists() or not any(out_path.iterdir())


@pytest.mark.parametrize("case", ["count as text", "negative offset", "bad node scale", "index past the end"])
def test_tangents_says_it_in_one_line(tmp_path, capsys, case):
    doc, blob = BASE_GLTF
    path, value = {"count as text": (("accessors", 0, "count"), "4"),
                   "negative offset": (("bufferViews", 0, "byteOffset"), -8),
                   "bad node scale": (("nodes", 1, "scale"), [1, "x", 1]),
                   "index past the end": (("meshes", 0, "primitives", 0, "indices"), 99)}[case]
    write_glb(tmp_path / "m.glb", mutated(doc, path, "set", value), blob)
    code, out, err = run_cli(capsys, "tangents", tmp_path / "m.glb", "-o", tmp_path / "o.glb")
    assert code == 1 and err.count("\n") == 1 and err.startswith(f"bumpkit: {tmp_path / 'm.glb'}: "), err
    assert not (tmp_path / "o.glb").exists()


@pytest.mark.parametrize("text, words", [
    ("v 0 0 0\nv nan 1 0\nv 1 0 0\nf 1 2 3\n", "mesh 'm': position of vertex 2 is NaN or infinite"),
    ("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "mesh 'm': all 1 triangles have zero area"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "m.obj:4: face vertex index 4 is out of range (3 defined so far)"),
])
def test_render_refuses_bad_geometry_in_one_line(tmp_path, capsys, text, words):
    (tmp_path / "m.obj").write_text(text)
    code, out, err = run_cli(capsys, "render", "--mesh", tmp_path / "m.obj", "--size", "32x24", "-o", tmp_path / "o.png")
    assert code == 1 and err.count("\n") == 1 and words in err, err
    assert not (tmp_path / "o.png").exists()
