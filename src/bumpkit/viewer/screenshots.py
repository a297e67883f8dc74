"""Screenshots to PNG: the window as shown (panel included, opaque) or the view's frame
alone (the Renderer's pixels, alpha as ``bumpkit render`` writes it). Written atomically,
never over an input; unnamed ones take the next free ``bumpkit-view-NNNN.png``."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import OutputError

PATTERN = "bumpkit-view-{:04d}.png"


def next_free_path(folder: Path) -> Path:
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{folder}: cannot create the screenshot folder: {exc.strerror or exc}") from exc
    number = 1
    while (folder / PATTERN.format(number)).exists():
        number += 1
    return folder / PATTERN.format(number)


def write_screenshot(image, path: Path | None, *, folder: Path, protect) -> Path:
    from bumpkit.io import write_png

    path = Path(path) if path is not None else next_free_path(folder)
    write_png(path, image, protect=list(protect))
    return path
