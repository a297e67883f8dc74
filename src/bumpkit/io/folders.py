"""Output folders: made on demand, refused with one line when they cannot be."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import OutputError
from bumpkit.i18n import N_, Text

__all__ = ["prepare_output_folder"]


def prepare_output_folder(folder: Path, what: str) -> Path:
    """Make ``folder`` (and its parents) unless it is there; ``what`` names the job in the error
    ("the atlas", "the explanation") when a file of that name is in the way or the folder
    cannot be made."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(Text(N_("{folder}: cannot write {what}: it is a file, not a folder"), folder=folder, what=what))
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(Text(N_("{folder}: cannot make the folder: {reason}"), folder=folder, reason=(exc.strerror or str(exc)).lower())) from None
    return folder
