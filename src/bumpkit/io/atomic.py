"""Atomic output: a file appears complete under its name, or not at all."""

from __future__ import annotations

import contextlib
import os
import pathlib
import secrets
from collections.abc import Iterable, Iterator

from bumpkit.errors import Interrupted, OutputError
from bumpkit.io._text import describe, one_line, os_reason, show_path
from bumpkit.i18n import N_, Text

PathLike = str | os.PathLike[str]


def check_not_protected(path: PathLike, protect: Iterable[PathLike]) -> None:
    """Raise :class:`OutputError` if ``path`` is the same file as any path in ``protect``.

    Two paths are the same file when both exist and name one inode (hard links and
    symbolic links included), or when they resolve to the same absolute path.
    """
    target = pathlib.Path(path)
    for other in protect:
        if _same_file(target, pathlib.Path(other)):
            raise OutputError(Text(N_("{path}: refusing to overwrite an input file"), path=show_path(path)))


def refuse_existing(paths: Iterable[PathLike], *, force: bool) -> None:
    """Raise ``"<path>: already exists (and N more); pass --force to replace it"`` when any
    of ``paths`` exists (folders aside: writing one fails on its own), unless ``force``.

    bumpkit's overwrite policy (``bumpkit.commands.outputs``): files the user named are
    checked with this before any work.
    """
    existing = [pathlib.Path(p) for p in paths if pathlib.Path(p).exists() and not pathlib.Path(p).is_dir()]
    if existing and not force:
        from bumpkit.i18n import N_, Text

        path = one_line(show_path(existing[0]))
        if len(existing) > 1:
            raise OutputError(Text(N_("{path}: already exists (and {more} more); pass --force to replace it"),
                                   path=path, more=len(existing) - 1))
        raise OutputError(Text(N_("{path}: already exists; pass --force to replace it"), path=path))


def _same_file(a: pathlib.Path, b: pathlib.Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        # One of them does not exist (yet): fall back to comparing where they point.
        return a.resolve() == b.resolve()


def cannot_write(path: PathLike, reason: str) -> OutputError:
    """The error for an output that cannot be written: ``"<path>: cannot write: <reason>"``."""
    return OutputError(Text(N_("{path}: cannot write: {reason}"), path=show_path(path),
                            reason=reason if isinstance(reason, Text) else one_line(str(reason))))


def _create_temp(target: pathlib.Path) -> pathlib.Path:
    folder = target.parent
    if not folder.exists():
        raise cannot_write(target, Text(N_("folder {folder} does not exist"), folder=show_path(folder)))
    if not folder.is_dir():
        raise cannot_write(target, Text(N_("{folder} is not a folder"), folder=show_path(folder)))
    if target.is_dir():
        raise cannot_write(target, Text(N_("it is a folder")))
    while True:
        temp = folder / _temp_name(target, secrets.token_hex(4))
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


def _temp_name(target: pathlib.Path, tag: str) -> str:
    # hidden, and keeping the suffix so writers that pick a format from it still work
    return f".{target.stem}-tmp-{tag}{target.suffix}"


def discard_leftovers(path: PathLike) -> list[pathlib.Path]:
    """Remove the temporary files :func:`atomic_output` left for ``path`` in a process
    that died without cleaning up (SIGKILL, the out-of-memory killer); the files removed.

    Only for a caller that knows no writer of ``path`` still runs (``bake``'s parent,
    once its workers are gone).
    """
    target = pathlib.Path(path)
    prefix, suffix = _temp_name(target, "|").split("|")
    try:
        names = [entry.name for entry in target.parent.iterdir()]
    except OSError:
        return []
    removed = []
    for name in names:
        tag = name[len(prefix):len(name) - len(suffix)]
        if (name.startswith(prefix) and name.endswith(suffix) and len(tag) == 8
                and all(c in "0123456789abcdef" for c in tag)):
            _discard(target.parent / name)
            removed.append(target.parent / name)
    return removed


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
        An empty temporary file ``.<stem>-tmp-<8 hex digits><suffix>`` in the folder of
        ``path``. Write the output there (replacing it is fine).

    Raises
    ------
    OutputError
        ``"<path>: refusing to overwrite an input file"`` if ``path`` is one of
        ``protect``; ``"<path>: cannot write: <reason>"`` if the folder is missing or
        not writable, if the block raises :class:`OSError` (a full disk: ``no space left
        on device``; the file size limit: ``file too large``), if the block raises
        anything else while the disk is full or the file at its size limit (a library's
        own error about a failed write, see :func:`failure_cause`), or if the final
        rename fails.

    Notes
    -----
    Whatever the block raises (:class:`KeyboardInterrupt` and
    :class:`~bumpkit.errors.Interrupted` included) the temporary file is deleted and
    ``path`` is left as it was. The rename is atomic (same folder), so readers see either
    the old file or the complete new one. Creating the temporary file and renaming it
    are :func:`bumpkit.interrupts.deferred`, so a signal can only arrive before the
    temporary file exists, while it is being written (it is removed), or after the
    rename (the new file is complete).
    """
    from bumpkit.interrupts import deferred

    target = pathlib.Path(path)
    check_not_protected(target, protect)
    temp: pathlib.Path | None = None
    try:
        with deferred():
            temp = _create_temp(target)
        yield temp
        _flush_to_disk(temp)
        with deferred():
            os.replace(temp, target)
            temp = None
    except BaseException as exc:
        failure = _as_output_error(target, temp, exc)
        if temp is not None:
            _discard(temp)
        if failure is None:
            raise
        raise failure from exc


def _as_output_error(target: pathlib.Path, temp: pathlib.Path | None, exc: BaseException) -> OutputError | None:
    """The one-line error to raise instead of ``exc``, or None to let ``exc`` through."""
    if isinstance(exc, Interrupted):
        if temp is not None and exc.unfinished is None:
            exc.unfinished = show_path(target)
        return None
    if temp is None or not isinstance(exc, Exception):
        return None  # no temporary file yet (its creation failed, and said why), or not an error
    if isinstance(exc, OSError) and exc.strerror:
        return cannot_write(target, os_reason(exc))
    cause = failure_cause(target.parent, temp)
    if cause is not None:
        return cannot_write(target, cause)
    if isinstance(exc, OSError):
        return cannot_write(target, describe(exc))
    return None


_FULL_BYTES = 64 * 1024
"""A file system with less than this available is full for every practical purpose."""


def failure_cause(folder: PathLike, temp: PathLike | None = None) -> str | None:
    """Why a write into ``folder`` failed when the library that failed does not say
    (numpy's ``"262144 requested and 5088 written"``, Pillow's ``"encoder error -2"``):
    ``"file too large"`` when ``temp`` has reached the process's file size limit
    (``ulimit -f``, ``RLIMIT_FSIZE``), ``"no space left on device"`` when the file
    system of ``folder`` has less than 64 KiB left for this user; None otherwise."""
    limit = _file_size_limit()
    if limit is not None and temp is not None:
        try:
            if os.stat(temp).st_size >= limit:
                return "file too large"
        except OSError:
            pass
    try:
        stats = os.statvfs(folder)
    except (AttributeError, OSError):  # no statvfs (Windows), or the folder went
        return None
    blocks = stats.f_bfree if hasattr(os, "geteuid") and os.geteuid() == 0 else stats.f_bavail
    if blocks * stats.f_frsize < _FULL_BYTES:
        return "no space left on device"
    return None


def _file_size_limit() -> int | None:
    try:
        import resource
    except ImportError:
        return None
    soft, _hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    return None if soft == resource.RLIM_INFINITY else soft
