"""Atomic output: a file appears complete under its name, or not at all."""

from __future__ import annotations

import contextlib
import os
import pathlib
import secrets
from collections.abc import Iterable, Iterator

from bumpkit.errors import OutputError
from bumpkit.io._text import one_line, show_path

PathLike = str | os.PathLike[str]


def check_not_protected(path: PathLike, protect: Iterable[PathLike]) -> None:
    """Raise :class:`OutputError` if ``path`` is the same file as any path in ``protect``.

    Two paths are the same file when both exist and name one inode (hard links and
    symbolic links included), or when they resolve to the same absolute path.
    """
    target = pathlib.Path(path)
    for other in protect:
        if _same_file(target, pathlib.Path(other)):
            raise OutputError(one_line(f"{show_path(path)}: refusing to overwrite an input file"))


def refuse_existing(paths: Iterable[PathLike], *, force: bool) -> None:
    """Raise ``"<path>: already exists (and N more); pass --force to replace it"`` when any
    of ``paths`` exists (folders aside: writing one fails on its own), unless ``force``.

    bumpkit's overwrite policy (``bumpkit.commands.outputs``): files the user named are
    checked with this before any work.
    """
    existing = [pathlib.Path(p) for p in paths if pathlib.Path(p).exists() and not pathlib.Path(p).is_dir()]
    if existing and not force:
        more = f" (and {len(existing) - 1} more)" if len(existing) > 1 else ""
        raise OutputError(one_line(f"{show_path(existing[0])}: already exists{more}; pass --force to replace it"))


def _same_file(a: pathlib.Path, b: pathlib.Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        # One of them does not exist (yet): fall back to comparing where they point.
        return a.resolve() == b.resolve()


def cannot_write(path: PathLike, reason: str) -> OutputError:
    """The error for an output that cannot be written: ``"<path>: cannot write: <reason>"``."""
    return OutputError(one_line(f"{show_path(path)}: cannot write: {reason}"))


def os_reason(exc: OSError) -> str:
    """An OS error's text without the errno or file name, e.g. ``"no space left on device"``."""
    return (exc.strerror or str(exc) or type(exc).__name__).lower()


def _create_temp(target: pathlib.Path) -> pathlib.Path:
    folder = target.parent
    if not folder.exists():
        raise cannot_write(target, f"folder {show_path(folder)} does not exist")
    if not folder.is_dir():
        raise cannot_write(target, f"{show_path(folder)} is not a folder")
    if target.is_dir():
        raise cannot_write(target, "it is a folder")
    while True:
        # Hidden, and keeping the suffix so writers that pick a format from it still work.
        temp = folder / f".{target.stem}-tmp-{secrets.token_hex(4)}{target.suffix}"
        try:
            # os.open with 0o666 lets the umask decide the final permissions, as for any
            # newly created file (tempfile.mkstemp would force 0o600).
            fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        except PermissionError:
            reason = f"permission denied in folder {show_path(folder)}"
            raise cannot_write(target, reason) from None
        except OSError as exc:
            raise cannot_write(target, os_reason(exc)) from exc
        os.close(fd)
        return temp


def _discard(temp: pathlib.Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        temp.unlink()


def _flush_to_disk(temp: pathlib.Path) -> None:
    # Without this a crash soon after the rename can leave an empty file under the
    # final name on file systems that delay writing data.
    fd = os.open(temp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_output(path: PathLike, *, protect: Iterable[PathLike] = ()) -> Iterator[pathlib.Path]:
    """Write a file under a temporary name and rename it into place on success.

    Parameters
    ----------
    path
        The file to produce. Its folder must exist.
    protect
        Input files that must not be overwritten.

    Yields
    ------
    pathlib.Path
        An empty temporary file in the same folder as ``path``, with the same suffix.
        Write the output there (replacing it is fine).

    Raises
    ------
    OutputError
        ``"<path>: refusing to overwrite an input file"`` if ``path`` is one of
        ``protect``; ``"<path>: cannot write: <reason>"`` if the folder is missing or
        not writable, or the final rename fails.

    Notes
    -----
    If the block raises (any exception, ``KeyboardInterrupt`` included) the temporary
    file is deleted and ``path`` is left as it was. The rename is atomic (same folder),
    so readers see either the old file or the complete new one.
    """
    target = pathlib.Path(path)
    check_not_protected(target, protect)
    temp = _create_temp(target)
    try:
        yield temp
    except BaseException:
        _discard(temp)
        raise
    try:
        _flush_to_disk(temp)
        os.replace(temp, target)
    except OSError as exc:
        _discard(temp)
        raise cannot_write(target, os_reason(exc)) from exc
