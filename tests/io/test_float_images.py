"""OpenEXR and .npy images: exact round trips, channel names, atomic writes, bad files."""

from __future__ import annotations

import numpy as np
import OpenEXR
import pytest

from bumpkit.errors import InputError, OutputError
from bumpkit.io import is_float_image_path, read_float_image, write_exr, write_float_image, write_npy


@pytest.mark.parametrize("channels, names", [(1, ["Y"]), (2, ["G", "R"]), (3, ["B", "G", "R"]), (4, ["A", "B", "G", "R"])])
def test_exr_round_trip_is_exact(tmp_path, channels, names):
    data = np.random.default_rng(channels).normal(scale=3.0, size=(7, 9, channels)).astype(np.float32)
    path = write_exr(tmp_path / "a.exr", data)
    with OpenEXR.File(str(path), separate_channels=True) as exr:
        stored = exr.channels()
        assert sorted(stored) == names
        assert all(ch.pixels.dtype == np.float32 for ch in stored.values())
    assert np.array_equal(read_float_image(path), data)


def test_exr_from_strided_views_and_half(tmp_path):
    base = np.random.default_rng(0).random((6, 5, 4), dtype=np.float32)
    view = base[..., 1:3]  # not contiguous: written channel by channel regardless
    assert np.array_equal(read_float_image(write_exr(tmp_path / "v.exr", view)), view)
    back = read_float_image(write_exr(tmp_path / "h.exr", base, half=True))
    assert np.array_equal(back, base.astype(np.float16).astype(np.float32))
    with pytest.raises(ValueError, match="half"):
        write_exr(tmp_path / "big.exr", np.full((2, 2), 1e6, np.float32), half=True)


def test_npy_round_trip_and_dispatch(tmp_path):
    data = np.random.default_rng(1).normal(size=(4, 3, 3)).astype(np.float32)
    assert np.array_equal(read_float_image(write_npy(tmp_path / "a.npy", data)), data)
    grey = data[..., 0]
    path = write_float_image(tmp_path / "g.npy", grey)
    assert np.load(path).shape == (4, 3) and read_float_image(path).shape == (4, 3, 1)
    assert np.load(write_float_image(tmp_path / "h.npy", grey, half=True)).dtype == np.float16
    assert is_float_image_path("x.EXR") and not is_float_image_path("x.png")
    with pytest.raises(ValueError, match="suffix"):
        write_float_image(tmp_path / "a.png", data)


def test_writes_are_atomic_and_protect_inputs(tmp_path):
    src = tmp_path / "in.exr"
    write_exr(src, np.zeros((2, 2), np.float32))
    before = src.read_bytes()
    with pytest.raises(OutputError, match="refusing to overwrite an input"):
        write_exr(src, np.ones((2, 2), np.float32), protect=[src])
    assert src.read_bytes() == before
    with pytest.raises(ValueError, match="NaN"):
        write_npy(tmp_path / "n.npy", np.full((2, 2), np.nan, np.float32))
    with pytest.raises(OutputError, match="does not exist"):
        write_exr(tmp_path / "no" / "x.exr", np.zeros((2, 2), np.float32))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.exr"]


def test_bad_files_give_one_line_errors(tmp_path, capfd):
    good = write_exr(tmp_path / "good.exr", np.random.default_rng(2).random((64, 64, 3), dtype=np.float32))
    cases = {
        "missing.exr": None,
        "empty.exr": b"",
        "text.exr": b"hello world",
        "cut.exr": good.read_bytes()[: good.stat().st_size // 2],
        "text.npy": b"hello world",
    }
    for name, content in cases.items():
        path = tmp_path / name
        if content is not None:
            path.write_bytes(content)
        with pytest.raises(InputError) as info:
            read_float_image(path)
        message = str(info.value)
        assert message.startswith(f"{path}: ") and "\n" not in message
    # The library's own complaints are folded into the message, not printed.
    out, err = capfd.readouterr()
    assert out == "" and err == ""


@pytest.mark.parametrize(
    "array, message",
    [
        (np.zeros((4, 4), np.int32), "float"),
        (np.zeros((4, 4, 5), np.float32), "shape"),
        (np.zeros((0, 4), np.float32), "zero-size"),
        (np.full((2, 2), np.inf, np.float32), "non-finite"),
    ],
)
def test_npy_content_is_checked(tmp_path, array, message):
    path = tmp_path / "a.npy"
    np.save(path, array)
    with pytest.raises(InputError, match=message):
        read_float_image(path)


def test_size_limit_is_checked_from_the_header(tmp_path):
    path = write_exr(tmp_path / "a.exr", np.zeros((20, 30), np.float32))
    with pytest.raises(InputError, match="exceeds the limit of 100 pixels"):
        read_float_image(path, max_pixels=100)
