"""Memory bombs: inputs whose headers promise more than the memory budget are refused
from the header, before any large allocation (tracemalloc's peak stays under a few MiB),
with one line saying what they would need and what the budget is."""

from __future__ import annotations

import io
import json
import struct
import tracemalloc
import zlib

import numpy as np
import pytest
from PIL import Image

from bumpkit import budget
from bumpkit.errors import InputError
from bumpkit.io import load_image, read_height, read_image
from bumpkit.io.float_images import read_float_image, write_exr
from bumpkit.io.image_decode import CONVERSION_OVERHEAD
from bumpkit.mesh import load_model

SMALL_PEAK = 4 << 20
MIB = 1 << 20


def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_bomb(path, side: int, colour_type: int = 6, bit_depth: int = 8, *, complete: bool = False):
    """A PNG of ``side`` x ``side`` zeros: every row when ``complete`` (a small file that
    truly decodes to that size), else only the first rows' data."""
    planes = {0: 1, 2: 3, 4: 2, 6: 4}[colour_type]
    row = b"\0" * (1 + side * planes * bit_depth // 8)
    packer = zlib.compressobj(9)
    data = b"".join(packer.compress(row) for _ in range(side if complete else 4)) + packer.flush()
    ihdr = struct.pack(">IIBBBBB", side, side, bit_depth, colour_type, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", data) + chunk(b"IEND", b""))
    return path


def tga_bomb(path, side):
    path.write_bytes(struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, side, side, 32, 8) + b"\0" * 64)
    return path


def bmp_bomb(path, side):
    info = struct.pack("<IiiHHIIiiII", 40, side, side, 1, 32, 0, side * side * 4, 2835, 2835, 0, 0)
    path.write_bytes(b"BM" + struct.pack("<IHHI", 54 + side * side * 4, 0, 0, 54) + info + b"\0" * 64)
    return path


def patched_small_image(path, fmt, side):
    """A real 8 x 8 JPEG / GIF whose header is then made to say ``side`` x ``side``."""
    stream = io.BytesIO()
    Image.new("RGB" if fmt == "JPEG" else "P", (8, 8)).save(stream, format=fmt)
    data = bytearray(stream.getvalue())
    if fmt == "JPEG":
        sof = data.index(b"\xff\xc0")
        data[sof + 5:sof + 9] = struct.pack(">HH", side, side)
    else:
        data[6:10] = struct.pack("<HH", side, side)
        descriptor = data.index(b"\x2c", 13)
        data[descriptor + 5:descriptor + 9] = struct.pack("<HH", side, side)
    path.write_bytes(bytes(data))
    return path


def npy_bomb(path, side):
    """A .npy header for a (side, side, 4) float32 array, the data a sparse hole."""
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, %d, 4), }" % (side, side)
    header = header.ljust(128 - 11) + "\n"
    with open(path, "wb") as stream:
        stream.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode())
        stream.truncate(128 + side * side * 16)
    return path


def exr_bomb(path, side):
    write_exr(path, np.zeros((side, side), np.float32), half=True)
    return path


BOMBS = {
    "png rgba8 complete": (lambda p: png_bomb(p / "b.png", 8192, complete=True), read_image),
    "png rgba8 header": (lambda p: png_bomb(p / "b.png", 16384), read_image),
    "png grey16 (Pillow)": (lambda p: png_bomb(p / "b.png", 8192, 0, 16), read_height),
    "png rgb16 (pypng)": (lambda p: png_bomb(p / "b.png", 8192, 2, 16), read_image),
    "tga": (lambda p: tga_bomb(p / "b.tga", 8192), read_image),
    "bmp": (lambda p: bmp_bomb(p / "b.bmp", 8192), read_image),
    "jpeg": (lambda p: patched_small_image(p / "b.jpg", "JPEG", 8192), read_image),
    "gif": (lambda p: patched_small_image(p / "b.gif", "GIF", 8192), read_image),
    "npy": (lambda p: npy_bomb(p / "b.npy", 8192), read_float_image),
    "exr": (lambda p: exr_bomb(p / "b.exr", 1024), read_float_image),
}


def traced(call):
    tracemalloc.start()
    try:
        try:
            call()
        except InputError as err:
            error = err
        else:
            error = None
        return error, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize("bomb", BOMBS)
def test_bombs_are_refused_from_the_header(tmp_path, monkeypatch, bomb):
    make, reader = BOMBS[bomb]
    path = make(tmp_path)
    limit = "4M" if bomb == "exr" else "64M"
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", limit)
    error, peak = traced(lambda: reader(path))
    assert error is not None, "not refused"
    message = str(error)
    assert "\n" not in message and message.startswith(str(path)), message
    assert " would need " in message and f"more than the budget of {limit[:-1]}.0 MiB (set by BUMPKIT_MAX_MEMORY)" \
        in message, message
    assert peak < SMALL_PEAK, (peak, message)


def test_the_issue_example_is_refused_under_the_machine_default(tmp_path, monkeypatch):
    """A 1 MB-class PNG that decodes to 16384 x 16384 RGBA8, on a machine with 4 GiB free."""
    monkeypatch.delenv("BUMPKIT_MAX_MEMORY", raising=False)
    monkeypatch.setattr(budget, "available_memory", lambda: 4 << 30)
    path = png_bomb(tmp_path / "big.png", 16384)
    error, peak = traced(lambda: read_image(path, channels=4))
    # 16384² x (4 bytes of samples + 16 of float RGBA) + the row blocks' allowance
    need = 16384 * 16384 * 20 + CONVERSION_OVERHEAD
    assert str(error) == (f"{path}: decoding this 16384x16384 RGBA image to float32 would need "
                          f"{budget.format_bytes(need)} of memory, more than the budget of 2.0 GiB "
                          "(half the available memory; set BUMPKIT_MAX_MEMORY to change it)")
    assert peak < SMALL_PEAK


def test_the_estimate_is_exact_at_the_threshold(tmp_path, monkeypatch):
    """An RGBA8 map read as float RGBA needs pixels x max(4 + 4, 4 + 16) bytes + the
    allowance: accepted at exactly that budget, refused one byte below."""
    side = 64
    Image.fromarray(np.full((side, side, 4), 200, np.uint8), "RGBA").save(tmp_path / "m.png")
    need = side * side * 20 + CONVERSION_OVERHEAD
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", str(need))
    assert read_image(tmp_path / "m.png", channels=4).shape == (side, side, 4)
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", str(need - 1))
    with pytest.raises(InputError, match=r"m\.png: decoding this 64x64 RGBA image to float32 would need"):
        read_image(tmp_path / "m.png", channels=4)
    # without the float conversion it needs less: pixels x (4 + 4) + the allowance
    assert load_image(tmp_path / "m.png").pixels.shape == (side, side, 4)


@pytest.mark.parametrize("text, expected", [("4096", 4096), ("512K", 512 << 10), ("1.5G", 3 << 29), ("8GiB", 8 << 30),
                                            ("2 m", 2 << 20), (" 3T ", 3 << 40), ("64mb", 64 << 20), (".5k", 512)])
def test_sizes(text, expected):
    assert budget.parse_size(text) == expected


@pytest.mark.parametrize("text", ["", "lots", "-1", "0", "1.5.5", "4X", "G", "1e9"])
def test_bad_sizes(text):
    with pytest.raises(ValueError):
        budget.parse_size(text)


def test_a_bad_variable_is_a_one_line_error(tmp_path, monkeypatch):
    Image.new("L", (4, 4)).save(tmp_path / "s.png")
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", "lots")
    with pytest.raises(InputError, match=r"^BUMPKIT_MAX_MEMORY='lots' is not a memory size \(give bytes, or a number "
                                         r"with K, M, G or T, e.g\. 4G\)$"):
        read_image(tmp_path / "s.png")


def test_the_default_is_half_the_available_memory(monkeypatch):
    monkeypatch.delenv("BUMPKIT_MAX_MEMORY", raising=False)
    monkeypatch.setattr(budget, "available_memory", lambda: 6 << 30)
    assert budget.memory_budget()[0] == 3 << 30
    monkeypatch.setattr(budget, "available_memory", lambda: None)
    assert budget.memory_budget()[0] == budget.FALLBACK_BUDGET


def test_the_machine_reports_a_plausible_available_memory():
    import os

    available = budget.available_memory()
    total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert available is not None and 0 < available <= total


def gltf_bomb(tmp_path):
    """One triangle primitive whose POSITION accessor has count 2³⁰ and no bufferView."""
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}]}],
           "accessors": [{"componentType": 5126, "count": 1 << 30, "type": "VEC3"},
                         {"componentType": 5126, "count": 1 << 30, "type": "VEC3"},
                         {"componentType": 5126, "count": 1 << 30, "type": "VEC2"}]}
    path = tmp_path / "bomb.gltf"
    path.write_text(json.dumps(doc))
    return path


def test_a_huge_accessor_without_data_is_refused_before_allocation(tmp_path, monkeypatch):
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", "1G")
    path = gltf_bomb(tmp_path)
    error, peak = traced(lambda: load_model(path))
    assert str(error) == (f"{path}: accessor 0 (1073741824 x VEC3, no bufferView) would need 48.0 GiB of memory, "
                          "more than the budget of 1.0 GiB (set by BUMPKIT_MAX_MEMORY)")
    assert peak < SMALL_PEAK


def test_an_obj_is_refused_as_it_grows(tmp_path, monkeypatch):
    path = tmp_path / "many.obj"
    path.write_text("".join(f"v {i} {i * i} 0\n" for i in range(60000)) + "f 1 2 3\n")
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", "1M")
    error, peak = traced(lambda: load_model(path))
    assert error is not None and str(error).startswith(f"{path}: reading this OBJ file (")
    assert "vertices and 0 face corners so far) would need" in str(error)
    assert peak < SMALL_PEAK
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", "64M")
    assert load_model(path).meshes[0][0].triangle_count == 1


def run_cli(capsys, *args):
    from bumpkit.cli import main

    code = main([str(a) for a in args])
    return code, *capsys.readouterr()


@pytest.mark.parametrize("command", ["render --color", "render --mesh", "tangents"])
def test_the_commands_say_it_in_one_line(tmp_path, capsys, monkeypatch, command):
    monkeypatch.setenv("BUMPKIT_MAX_MEMORY", "256M")
    if command == "render --color":
        args = ["render", "--color", png_bomb(tmp_path / "c.png", 16384), "--size", "32x24", "-o", tmp_path / "o.png"]
    elif command == "render --mesh":
        args = ["render", "--mesh", gltf_bomb(tmp_path), "--size", "32x24", "-o", tmp_path / "o.png"]
    else:
        args = ["tangents", gltf_bomb(tmp_path), "-o", tmp_path / "o.glb"]
    code, out, err = run_cli(capsys, *args)
    assert code == 1 and err.count("\n") == 1 and err.startswith("bumpkit: "), err
    assert "would need" in err and "more than the budget of 256.0 MiB" in err
    assert not any(p.name.startswith("o.") for p in tmp_path.iterdir())
