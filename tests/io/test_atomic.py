"""Atomic output: complete file or nothing, never over an input."""

from __future__ import annotations

import os
import stat

import numpy as np
import pytest

from bumpkit.errors import OutputError
from bumpkit.io import atomic_output, load_image, write_png
from bumpkit.io import png_writer


def test_success_renames_temp_into_place(tmp_path):
    target = tmp_path / "out.png"
    with atomic_output(target) as temp:
        assert temp.parent == tmp_path
        assert temp.suffix == ".png"
        assert temp.name.startswith(".") and temp != target
        assert temp.exists() and not target.exists()
        temp.write_bytes(b"complete")
    assert target.read_bytes() == b"complete"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png"]


def test_suffixless_target_gets_suffixless_temp(tmp_path):
    with atomic_output(tmp_path / "README") as temp:
        assert temp.suffix == ""
        temp.write_text("x")
    assert (tmp_path / "README").read_text() == "x"


def test_relative_path_in_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with atomic_output("rel.txt") as temp:
        temp.write_text("ok")
    assert (tmp_path / "rel.txt").read_text() == "ok"
    assert [p.name for p in tmp_path.iterdir()] == ["rel.txt"]


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_exception_leaves_no_file(tmp_path, error):
    target = tmp_path / "out.png"
    with pytest.raises(error), atomic_output(target) as temp:
        temp.write_bytes(b"partial")
        raise error("boom")
    assert list(tmp_path.iterdir()) == []


def test_exception_keeps_the_previous_file(tmp_path):
    target = tmp_path / "out.png"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError), atomic_output(target) as temp:
        temp.write_bytes(b"new but partial")
        raise RuntimeError
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


def test_replaces_an_existing_output(tmp_path):
    target = tmp_path / "out.png"
    target.write_bytes(b"old")
    with atomic_output(target) as temp:
        temp.write_bytes(b"new")
    assert target.read_bytes() == b"new"


def test_new_file_permissions_follow_the_umask(tmp_path):
    previous = os.umask(0o022)
    try:
        with atomic_output(tmp_path / "m.txt") as temp:
            temp.write_text("x")
    finally:
        os.umask(previous)
    assert stat.S_IMODE((tmp_path / "m.txt").stat().st_mode) == 0o644


def test_protect_refuses_an_input(tmp_path):
    source = tmp_path / "in.png"
    source.write_bytes(b"input")
    for spelling in [source, str(source), tmp_path / "." / "in.png", tmp_path / "sub" / ".." / "in.png"]:
        (tmp_path / "sub").mkdir(exist_ok=True)
        with pytest.raises(OutputError) as excinfo, atomic_output(spelling, protect=[source]):
            pytest.fail("the block must not run")
        assert str(excinfo.value) == f"{spelling}: refusing to overwrite an input file"
    assert source.read_bytes() == b"input"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.png", "sub"]


def test_protect_sees_through_links(tmp_path):
    source = tmp_path / "in.png"
    source.write_bytes(b"input")
    (tmp_path / "soft.png").symlink_to(source)
    os.link(source, tmp_path / "hard.png")
    for name in ["soft.png", "hard.png"]:
        with pytest.raises(OutputError, match="refusing to overwrite an input file"):
            with atomic_output(tmp_path / name, protect=(str(source),)):
                pass
    assert source.read_bytes() == b"input"


def test_protect_allows_other_files(tmp_path):
    source = tmp_path / "in.png"
    source.write_bytes(b"input")
    with atomic_output(tmp_path / "out.png", protect=[source, tmp_path / "missing.png"]) as temp:
        temp.write_bytes(b"out")
    assert (tmp_path / "out.png").read_bytes() == b"out"


def test_write_png_protects_inputs(tmp_path):
    source = write_png(tmp_path / "in.png", np.zeros((2, 2), np.uint8))
    before = source.read_bytes()
    with pytest.raises(OutputError) as excinfo:
        write_png(source, np.ones((2, 2)), protect=[source])
    assert str(excinfo.value) == f"{source}: refusing to overwrite an input file"
    assert source.read_bytes() == before


def test_missing_folder(tmp_path):
    target = tmp_path / "nope" / "out.png"
    with pytest.raises(OutputError) as excinfo:
        write_png(target, np.zeros((2, 2), np.uint8))
    message = str(excinfo.value)
    assert message.startswith(f"{target}: cannot write: ") and "does not exist" in message
    assert list(tmp_path.iterdir()) == []


def test_folder_is_a_file(tmp_path):
    (tmp_path / "file").write_text("x")
    target = tmp_path / "file" / "out.png"
    with pytest.raises(OutputError) as excinfo, atomic_output(target):
        pass
    assert str(excinfo.value).startswith(f"{target}: cannot write: ")
    assert "not a folder" in str(excinfo.value)


def test_target_is_a_folder(tmp_path):
    (tmp_path / "out.png").mkdir()
    with pytest.raises(OutputError) as excinfo:
        write_png(tmp_path / "out.png", np.zeros((2, 2), np.uint8))
    assert str(excinfo.value) == f"{tmp_path / 'out.png'}: cannot write: it is a folder"
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root ignores folder permissions")
def test_unwritable_folder(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        with pytest.raises(OutputError) as excinfo:
            write_png(folder / "out.png", np.zeros((2, 2), np.uint8))
    finally:
        folder.chmod(0o755)
    assert str(excinfo.value).startswith(f"{folder / 'out.png'}: cannot write: permission denied")
    assert list(folder.iterdir()) == []


def test_permission_denied_when_creating_the_temp_file(tmp_path, monkeypatch):
    # Runs as root too, where the chmod test above cannot.
    real_open = os.open

    def deny(path, flags, *args):
        if flags & os.O_CREAT:
            raise PermissionError(13, "Permission denied", os.fspath(path))
        return real_open(path, flags, *args)

    monkeypatch.setattr(os, "open", deny)
    target = tmp_path / "out.png"
    with pytest.raises(OutputError) as excinfo:
        write_png(target, np.zeros((2, 2), np.uint8))
    assert str(excinfo.value) == f"{target}: cannot write: permission denied in folder {tmp_path}"
    assert list(tmp_path.iterdir()) == []


def test_failed_rename_is_an_output_error_and_cleans_up(tmp_path, monkeypatch):
    def refuse(src, dst):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OutputError) as excinfo, atomic_output(tmp_path / "out.png") as temp:
        temp.write_bytes(b"data")
    assert str(excinfo.value) == f"{tmp_path / 'out.png'}: cannot write: permission denied"
    assert list(tmp_path.iterdir()) == []


def test_write_png_failure_midway_leaves_nothing(tmp_path, monkeypatch):
    real_encode = png_writer.encode_png

    def encode_then_fail(stream, pixels, bits, *settings):
        real_encode(stream, pixels, bits, *settings)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(png_writer, "encode_png", encode_then_fail)
    with pytest.raises(OutputError) as excinfo:
        write_png(tmp_path / "out.png", np.zeros((4, 4, 3), np.uint8))
    assert str(excinfo.value) == f"{tmp_path / 'out.png'}: cannot write: no space left on device"
    assert list(tmp_path.iterdir()) == []


def test_write_png_result_is_complete(tmp_path):
    pixels = np.arange(24, dtype=np.uint16).reshape(2, 3, 4) * 1000
    out = write_png(tmp_path / "o.png", pixels, bits=16)
    np.testing.assert_array_equal(load_image(out).pixels, pixels)
    assert [p.name for p in tmp_path.iterdir()] == ["o.png"]
