"""An input the operating system will not read is refused in one wording, whichever reader
meets it: ``<path>: cannot read: <the OS's reason, lower case>`` (bumpkit.io._text.cannot_read)."""

from __future__ import annotations

import builtins
import errno
import io
import os

import pytest

from bumpkit.errors import InputError
from bumpkit.homework.names import SETTINGS_FILE


def _read_mesh(path):
    from bumpkit.mesh import load_model

    return load_model(path)


def _read_mtl(path):
    from bumpkit.mesh.mtl import load_mtl

    return load_mtl(path)


def _read_tga(path):
    from bumpkit.homework.tga import read_tga

    return read_tga(path)


def _read_shader(path):
    from bumpkit.homework.program import read_student_source

    return read_student_source(path)


def _read_settings(path):
    from bumpkit.homework.settings import read_settings

    return read_settings(path.parent)


def _digest(path):
    from bumpkit.homework.grade import _digest

    return _digest(path)


def _read_scene_file(path):
    from bumpkit.scenes import read_scene_file

    return read_scene_file(path)


def _read_script(path):
    from bumpkit.viewer.script import parse_script

    return parse_script(path)


def _read_image(path):
    from bumpkit.io import read_image

    return read_image(path)


def _read_float_image(path):
    from bumpkit.io import read_float_image

    return read_float_image(path)


READERS = {
    "m.obj": _read_mesh, "m.gltf": _read_mesh, "m.glb": _read_mesh, "m.mtl": _read_mtl, "h.tga": _read_tga,
    "p.frag": _read_shader, SETTINGS_FILE: _read_settings, "c.png": _digest, "s.toml": _read_scene_file,
    "s.txt": _read_script, "i.png": _read_image, "f.npy": _read_float_image,
}


@pytest.mark.parametrize("name", sorted(READERS))
def test_an_unreadable_input_says_cannot_read_and_the_reason(name, tmp_path, monkeypatch):
    path = tmp_path / name
    path.write_bytes(b"x" * 64)
    opened = builtins.open

    def refusing_open(file, *args, **kwargs):
        if isinstance(file, (str, os.PathLike)) and os.fspath(file) == os.fspath(path):
            raise OSError(errno.EIO, os.strerror(errno.EIO), os.fspath(file))
        return opened(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", refusing_open)
    monkeypatch.setattr(io, "open", refusing_open)
    with pytest.raises(InputError) as excinfo:
        READERS[name](path)
    assert str(excinfo.value) == f"{path}: cannot read: {os.strerror(errno.EIO).lower()}"
