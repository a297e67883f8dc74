"""A bake that fails leaves nothing behind: no empty output folder, no partial file, for
every bake map that writes into a folder and every kind of bad input."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.cli import main


def bad_inputs(folder):
    """Inputs every reader refuses: NaN floats, a broken EXR, a truncated PNG, an empty file."""
    np.save(folder / "nan.npy", np.full((8, 8, 3), np.nan, np.float32))
    (folder / "broken.exr").write_bytes(b"v/1\x01" + b"\x00" * 40)
    from bumpkit.io import write_png

    good = write_png(folder / "good.png", np.full((8, 8, 3), 128, np.uint8)).read_bytes()
    (folder / "truncated.png").write_bytes(good[: len(good) // 2])
    (folder / "empty.png").write_bytes(b"")
    (folder / "good.png").unlink()
    return sorted(folder.iterdir())


@pytest.mark.parametrize("kind", ["normal", "blinn", "height", "mips"])
def test_a_failed_bake_leaves_no_folder(tmp_path, capsys, kind):
    inputs = tmp_path / "in"
    inputs.mkdir()
    for source in bad_inputs(inputs):
        out = tmp_path / "out"
        assert main(["bake", kind, str(source), "-o", str(out)]) == 1
        assert not out.exists(), f"bake {kind} {source.name} left {out}"
        err = capsys.readouterr().err
        assert f"bumpkit: {source}: " in err
    out = tmp_path / "all"
    assert main(["bake", kind, str(inputs), "-o", str(out)]) == 1  # the whole folder of them
    assert not out.exists()


def test_a_folder_that_was_there_stays(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    np.save(tmp_path / "nan.npy", np.full((8, 8), np.nan, np.float32))
    assert main(["bake", "normal", str(tmp_path / "nan.npy"), "-o", str(out)]) == 1
    assert out.is_dir() and list(out.iterdir()) == []
