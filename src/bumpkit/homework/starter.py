"""``bumpkit homework init``: the homework's starting folder, as the original ships it.

The folder gets ``ggsample09.vert`` and ``ggsample09.frag`` (bumpkit's own files with
the original's interface, constants and output: ``templates/``) and the default maps as
TGA files with a top-left origin, like the original's: ``color.tga`` (32-bit BGRA) and
``height.tga`` (16-bit grey + alpha, alpha 255), both the built-in planet (1024 x 512).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from bumpkit.errors import OutputError
from bumpkit.i18n import tr
from bumpkit.homework.maps import DEFAULT_COLOR, DEFAULT_HEIGHT
from bumpkit.homework.program import FRAGMENT_FILE, VERTEX_FILE

MISTAKES_FILE = "mistakes.frag.glsl"
STARTER_FILES = (VERTEX_FILE, FRAGMENT_FILE, DEFAULT_COLOR, DEFAULT_HEIGHT)


def template_text(name: str) -> str:
    """A file of ``bumpkit/homework/templates`` (package data)."""
    return resources.files("bumpkit.homework").joinpath("templates", name).read_text(encoding="utf-8")


def _unorm8(values: np.ndarray) -> np.ndarray:
    return np.round(np.clip(values, 0.0, 1.0) * 255.0).astype(np.uint8)


def starter_maps() -> tuple[np.ndarray, np.ndarray]:
    """The default maps as TGA pixels: RGBA (H, W, 4) and grey + alpha (H, W, 2), uint8."""
    from bumpkit.render import builtin_maps

    maps = builtin_maps("planet")
    height = _unorm8(maps.height)
    grey_alpha = np.stack([height, np.full_like(height, 255)], axis=2)
    return _unorm8(maps.color), grey_alpha


def init_folder(folder: Path, *, force: bool = False) -> list[Path]:
    """Write the starting files into ``folder`` (made if missing); returns their paths.

    Raises
    ------
    OutputError
        A starting file is already there (a student's work is never overwritten unless
        ``force``), or the folder cannot be made or written.
    """
    from bumpkit.homework.tga import write_tga
    from bumpkit.io import atomic_output
    from bumpkit.io.atomic import refuse_existing

    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(tr("{path}: is a file, not a folder", path=folder))
    refuse_existing([folder / name for name in STARTER_FILES], force=force)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(tr("{path}: cannot make the folder: {reason}", path=folder,
                             reason=(exc.strerror or str(exc)).lower())) from exc
    written = []
    for name in (VERTEX_FILE, FRAGMENT_FILE):
        target = folder / name
        with atomic_output(target) as temp:
            temp.write_text(template_text(name), encoding="utf-8")
        written.append(target)
    color, height = starter_maps()
    written.append(write_tga(folder / DEFAULT_COLOR, color))
    written.append(write_tga(folder / DEFAULT_HEIGHT, height))
    return written
