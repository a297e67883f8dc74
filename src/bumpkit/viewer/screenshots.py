"""Screenshots: the window as shown (panel included, opaque) or the view's frame alone (the
Renderer's pixels, alpha as ``bumpkit render`` writes it). Unnamed ones are PNG, under the
next free ``bumpkit-view-NNNN.png`` (so they replace nothing); a named one (a script's
``screenshot PATH``) is the picture its extension says (:func:`bumpkit.io.write_picture`).
Written atomically, never over an input."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import OutputError
from bumpkit.i18n import N_, Text

PATTERN = "bumpkit-view-{:04d}.png"


def next_free_path(folder: Path) -> Path:
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(Text(N_("{folder}: cannot create the screenshot folder: {value}"), folder=folder, value=exc.strerror or exc)) from exc
    number = 1
    while (folder / PATTERN.format(number)).exists():
        number += 1
    return folder / PATTERN.format(number)


def write_screenshot(image, path: Path | None, *, folder: Path, protect, background=(1.0, 1.0, 1.0)) -> tuple[Path, str | None]:
    """Write the screenshot; (its path, the note to show when its format dropped alpha)."""
    from bumpkit.io import picture_note, write_picture

    path = Path(path) if path is not None else next_free_path(folder)
    note = picture_note(path, image, background=background)
    write_picture(path, image, background=background, protect=list(protect))
    return path, note
