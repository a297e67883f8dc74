"""Output folders: made on demand, refused with one line when they cannot be."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import OutputError

__all__ = ["prepare_output_folder"]


def prepare_output_folder(folder: Path, what: str) -> Path:
    """Make ``folder`` (and its parents) unless it is there; ``what`` names the job in the error
    ("the atlas", "the explanation") when a file of that name is in the way or the folder
    cannot be made."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: cannot write {what}: it is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{folder}: cannot make the folder: {(exc.strerror or str(exc)).lower()}") from None
    return folder
