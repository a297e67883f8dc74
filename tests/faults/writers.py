"""Every way bumpkit writes a file, each with content that does not compress away and a
check that the file it left is whole and right.

The fault tests run each of these under each fault. ``COVERED`` says, for every module
of ``src/bumpkit`` that writes files, which writers stand for it; a test fails when a
module starts writing files without being listed, so a new writer cannot skip the
fault tests.
"""

from __future__ import annotations

import importlib.util
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SIDE = 64  # pictures are SIDE x SIDE noise: tens of kB, more than any fault lets through


@dataclass(frozen=True)
class Writer:
    """``write(path)`` makes the file at ``path``; ``check(path)`` asserts it is whole.

    ``python_io``: its bytes go through Python file objects (the fake file system layer
    can fail them halfway); False for C libraries that open the file themselves
    (OpenEXR, ffmpeg), which only the tmpfs and RLIMIT_FSIZE tests reach halfway.
    """

    name: str
    suffix: str
    write: Callable[[Path], object]
    check: Callable[[Path], None]
    python_io: bool = True
    available: Callable[[], bool] = lambda: True


def _noise(channels: int, dtype=np.uint8, seed: int = 16) -> np.ndarray:
    rng = np.random.default_rng(seed)
    top = np.iinfo(dtype).max
    return rng.integers(0, top, size=(SIDE, SIDE, channels), endpoint=True).astype(dtype)


def _pillow(path: Path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as image:
        image.load()
        return np.asarray(image)


# --- pictures -------------------------------------------------------------------------------


def _png8(path):
    from bumpkit.io import write_png

    write_png(path, _noise(4))


def _check_png8(path):
    assert np.array_equal(_pillow(path), _noise(4))


def _png16(path):
    from bumpkit.io import write_png

    write_png(path, _noise(3, np.uint16), bits=16)


def _check_png16(path):
    import png

    width, height, rows, info = png.Reader(filename=str(path)).read()
    assert info["bitdepth"] == 16
    assert np.array_equal(np.vstack(list(rows)).reshape(height, width, 3), _noise(3, np.uint16))


def _png_blocks(path):
    """The writer's threaded path: blocks of a few rows, encoded in threads, ``small``."""
    from unittest import mock

    from bumpkit.io import png_writer, write_png

    with mock.patch.object(png_writer, "BLOCK_BYTES", 2048):
        write_png(path, _noise(4, np.uint16), bits=16, compression="small")


def _check_png_blocks(path):
    import png

    width, height, rows, info = png.Reader(filename=str(path)).read()
    assert info["bitdepth"] == 16 and path.read_bytes().count(b"IDAT") > 8
    assert np.array_equal(np.vstack(list(rows)).reshape(height, width, 4), _noise(4, np.uint16))


def _picture(path):
    from bumpkit.io import write_picture

    write_picture(path, _noise(4 if path.suffix != ".jpg" else 3))


def _check_exact_picture(path):
    assert np.array_equal(_pillow(path), _noise(4))


def _check_jpeg(path):
    # quality 95 on noise: close, not exact
    error = np.abs(_pillow(path).astype(int) - _noise(3).astype(int)).mean()
    assert error < 12, error


# --- float maps -----------------------------------------------------------------------------


def _floats() -> np.ndarray:
    return np.random.default_rng(9).standard_normal((SIDE, SIDE, 3)).astype(np.float32)


def _exr(path):
    from bumpkit.io import write_exr

    write_exr(path, _floats())


def _npy(path):
    from bumpkit.io import write_npy

    write_npy(path, _floats())


def _check_floats(path):
    from bumpkit.io import read_float_image

    assert np.array_equal(read_float_image(path), _floats())


# --- animations -----------------------------------------------------------------------------

FRAMES = 6


def _frames() -> list[np.ndarray]:
    rng = np.random.default_rng(4)
    return [rng.integers(0, 255, size=(48, SIDE, 3), endpoint=True).astype(np.uint8) for _ in range(FRAMES)]


def _gif(path):
    from bumpkit.animation import write_gif

    write_gif(path, _frames(), fps=6)


def _check_gif(path):
    from PIL import Image

    with Image.open(path) as image:
        assert image.n_frames == FRAMES
        image.seek(FRAMES - 1)
        image.load()


def _mp4(path):
    from bumpkit.animation import write_mp4

    write_mp4(path, _frames(), fps=6)


def _check_mp4(path):
    import imageio_ffmpeg

    assert imageio_ffmpeg.count_frames_and_secs(str(path))[0] == FRAMES


# --- glTF, TGA, text ------------------------------------------------------------------------

_PAYLOAD = np.random.default_rng(3).bytes(24_000)


def _gltf_document() -> tuple[dict, list[bytes]]:
    document = {"asset": {"version": "2.0"}, "buffers": [{"byteLength": len(_PAYLOAD)}],
                "bufferViews": [{"buffer": 0, "byteLength": len(_PAYLOAD)}]}
    return document, [_PAYLOAD]


def _gltf(path):
    from bumpkit.mesh.gltf_write import write_gltf

    document, buffers = _gltf_document()
    write_gltf(path, document, buffers, source=path.parent / "source.gltf")


def _check_glb(path):
    import struct

    data = path.read_bytes()
    magic, version, length = struct.unpack("<4sII", data[:12])
    assert (magic, version, length) == (b"glTF", 2, len(data))
    assert _PAYLOAD in data


def _check_gltf(path):
    import base64

    document = json.loads(path.read_text(encoding="utf-8"))
    uri = document["buffers"][0]["uri"]
    assert base64.b64decode(uri.split(",", 1)[1]) == _PAYLOAD


def _tga(path):
    from bumpkit.homework.tga import write_tga

    write_tga(path, _noise(4), rle=True)


def _check_tga(path):
    from bumpkit.homework.tga import encode_tga

    assert path.read_bytes() == encode_tga(_noise(4), rle=True)


_REPORT = {"rows": [{"name": f"technique-{k}", "ms": k / 7, "note": "x" * 40} for k in range(300)]}


def _text(path):
    """What bench, accuracy, atlas (JSON, HTML, schema), the viewer's save-state and
    homework init do: text into :func:`bumpkit.io.atomic_output`'s temporary file."""
    from bumpkit.io import atomic_output

    with atomic_output(path) as temp:
        temp.write_text(json.dumps(_REPORT, indent=2), encoding="utf-8")


def _check_text(path):
    assert json.loads(path.read_text(encoding="utf-8")) == _REPORT


_CHART_VIEWS = [{"key": f"{mesh}-{a}", "mesh": mesh} for mesh in ("plane", "sphere") for a in (0, 45)]
_CHART_REPORT = {
    "entries": [{"label": f"t{k}", "by_mesh": {mesh: {"ms": 1.0 + k, "rmse": 3.0 / (k + 1), "pareto": k % 2 == 0}
                                              for mesh in ("plane", "sphere")}}
                for k in range(4)],
    "truth": {"ms": 9.0, "view_ms": {v["key"]: 9.0 for v in _CHART_VIEWS}}, "views": _CHART_VIEWS,
    "gl": {"renderer": "test"},
    "settings": {"material": "bricks", "height_scale": 0.05, "cost_size": "64x64", "clock": "gpu"},
}


def _chart(path):
    from bumpkit.atlas.chart import write_chart

    write_chart(_CHART_REPORT, path, "matplotlib")


def _check_chart(path):
    assert _pillow(path).ndim == 3


def _has(module: str) -> Callable[[], bool]:
    return lambda: importlib.util.find_spec(module) is not None


WRITERS: tuple[Writer, ...] = (
    Writer("png-8", ".png", _png8, _check_png8),
    Writer("png-16", ".png", _png16, _check_png16),
    Writer("png-blocks", ".png", _png_blocks, _check_png_blocks),
    Writer("jpeg", ".jpg", _picture, _check_jpeg),
    Writer("webp", ".webp", _picture, _check_exact_picture),
    Writer("tiff", ".tif", _picture, _check_exact_picture),
    Writer("exr", ".exr", _exr, _check_floats, python_io=False),
    Writer("npy", ".npy", _npy, _check_floats),
    Writer("gif", ".gif", _gif, _check_gif),
    Writer("mp4", ".mp4", _mp4, _check_mp4, python_io=False),
    Writer("glb", ".glb", _gltf, _check_glb),
    Writer("gltf", ".gltf", _gltf, _check_gltf),
    Writer("tga", ".tga", _tga, _check_tga),
    Writer("json", ".json", _text, _check_text),
    Writer("chart", ".png", _chart, _check_chart, available=_has("matplotlib")),
)

BY_NAME = {writer.name: writer for writer in WRITERS}

COVERED: dict[str, tuple[str, ...]] = {
    "bumpkit.io.atomic": ("json",),
    "bumpkit.io.png_writer": ("png-8", "png-16", "png-blocks"),
    "bumpkit.io.pictures": ("jpeg", "webp", "tiff"),
    "bumpkit.io.float_images": ("exr", "npy"),
    "bumpkit.animation": ("gif", "mp4"),
    "bumpkit.mesh.gltf_write": ("glb", "gltf"),
    "bumpkit.homework.tga": ("tga",),
    "bumpkit.homework.starter": ("json", "tga"),
    "bumpkit.homework.report": ("json", "png-8"),
    # homework check's record of the highest hint shown: a line of text through atomic_output
    "bumpkit.homework.hint_record": ("json",),
    # homework run's picture, encoded by the drawing process in a private folder: its
    # bytes into atomic_output's temporary file, as the text writers do
    "bumpkit.homework.watchdog": ("json",),
    # homework grade's private copy of the download (archives unpacked, each student's files,
    # the shipped vertex shader) in a temporary folder of its own, removed when grading ends:
    # never an output (the report goes through bumpkit.homework.report's atomic writes)
    "bumpkit.homework.submissions": (),
    "bumpkit.homework.submissions.archives": (),
    "bumpkit.explain.report": ("json", "png-8"),
    # the docs' generated pages and pictures (a developer's command, through atomic_output)
    "bumpkit.docs_build.build": ("json", "png-8"),
    # the student guide's sample answer: a shader edited in a temporary homework folder
    # that the command's check then reads (never an output; the folder goes at the end)
    "bumpkit.docs_build.student": (),
    "bumpkit.commands.bench": ("json",),
    "bumpkit.commands.accuracy": ("json",),
    "bumpkit.atlas.output": ("json", "png-8"),
    "bumpkit.atlas.chart": ("chart", "png-8"),
    "bumpkit.viewer.script": ("json",),
    # the disk cache of environments and built-in materials (bumpkit.assets.disk_cache
    # stores through it): best effort, a failed write is skipped and its temporary removed
    # in a finally block (tests/assets/test_disk_cache.py)
    "bumpkit.cache": (),
    # the start-up benchmark's input height map, in a temporary folder of its own
    "bumpkit.bench.startup": (),
    # the grading benchmark's generated class download, in a temporary folder of its own
    "bumpkit.bench.grade_class": (),
    # the compressed-mesh benchmark's three model files, in a temporary folder of its own
    # (through atomic_output; render --mesh writes the pictures there too)
    "bumpkit.bench.compressed_models": (),
    # the PNG benchmark's height map, bakes and encodings, in a temporary folder of its own
    "bumpkit.bench.bake_methods": (),
    # the peer's picture (pyrender, run by its own python), into the model benchmark's
    # temporary folder: as a pyrender user writes it, not through bumpkit's writers
    "bumpkit.bench.pyrender_peer": (),
    # the launcher's one-line record of a child's time and peak memory, into the model
    # benchmark's temporary folder (a bare interpreter: no bumpkit writers to use)
    "bumpkit.bench.child_usage": (),
    # bumpkit web's site: made in a stage folder beside the target and moved in at the end,
    # the stage removed in a finally block (tests/web/test_web_command.py fails it half way);
    # the blobs, the library's parts and the glTF page's data are written into that stage
    "bumpkit.web.site_writer": (),
    "bumpkit.web.gltf_programs": (),
    "bumpkit.web.blobs": (),
    # the test browser's profile settings (Firefox's user.js), in a temporary profile of its
    # own that goes when the browser closes: never an output
    "bumpkit.web.bidi": (),
    # the translators' tool: the .po and .mo catalogues in the source tree, not a user's output
    "bumpkit.i18n.catalogues": (),
}
"""Module that writes files -> the writers above that exercise its way of writing."""
