"""A fake file system layer for fault injection: a disk that fills up, a write that pauses.

It runs anywhere (no root, no tmpfs): Python's own ways of writing a file are wrapped
(``open``/``io.open``, which ``pathlib``, Pillow, numpy and numba use; ``os.open`` +
``os.write``; ``os.fsync``; ``os.replace``), and only for the files a fault *matches*:
bumpkit's temporary files (``.<stem>-tmp-<8 hex digits><suffix>``, see
``bumpkit.io.atomic``) or, given a folder, every file under it. C libraries that open
files themselves (OpenEXR, ffmpeg) are out of its reach; the tmpfs and ``RLIMIT_FSIZE``
tests cover them.

In-process: ``with full_disk(free=1000): ...`` and ``with paused_at("mid", ready): ...``.
In a subprocess (and its spawned workers), ``sitecustomize.py`` next to this file calls
:func:`install_from_environment`, driven by

* ``BUMPKIT_FAULT_FREE=N``: the disk has N bytes free for matching files; the write that
  goes beyond writes what fits, then raises ``OSError(ENOSPC)``;
  ``BUMPKIT_FAULT_ERRNO=EFBIG`` picks another error; ``BUMPKIT_FAULT_AT=fsync|replace``
  fails there instead (a file system that reports a full disk late, as NFS does);
* ``BUMPKIT_FAULT_PAUSE=created|mid|written|renamed|frame`` and
  ``BUMPKIT_FAULT_READY=DIR``: the process writes ``DIR/<pid>`` and sleeps at that point
  of a write, so that a test can send a signal there: after the temporary file is made
  (``created``), halfway through its bytes (``mid``), before it is flushed to disk
  (``written``), just after it is renamed into place (``renamed``), or after the third
  frame piped into ffmpeg (``frame``);
* ``BUMPKIT_FAULT_FOLDER=DIR``: match every file under DIR instead of bumpkit's
  temporary files.
"""

from __future__ import annotations

import builtins
import contextlib
import errno
import io
import os
import re
import select
import signal
import subprocess
from pathlib import Path

TEMP_NAME = re.compile(r"^\..+-tmp-[0-9a-f]{8}(\.[^.]*)?$")
PAUSE_POINTS = ("created", "mid", "written", "renamed", "frame")
PAUSE_LIMIT_S = 60.0


class _Matcher:
    def __init__(self, folder: str | os.PathLike | None = None):
        self.folder = None if folder is None else os.path.realpath(folder)

    def __call__(self, path) -> bool:
        if isinstance(path, int):  # a descriptor (os.fdopen): its file, where /proc tells
            try:
                path = os.readlink(f"/proc/self/fd/{path}")
            except OSError:
                return False
        try:
            text = os.fsdecode(os.fspath(path))
        except TypeError:
            return False
        if self.folder is not None:
            return os.path.realpath(text).startswith(self.folder + os.sep)
        return bool(TEMP_NAME.match(os.path.basename(text)))


class _Disk:
    """Free bytes shared by every matching file; ``OSError(code)`` (or ``raising``, an
    exception of any kind) once they are gone."""

    def __init__(self, free: int, code: int, raising: BaseException | None = None):
        self.free = free
        self.code = code
        self.raising = raising

    def take(self, wanted: int) -> int:
        granted = max(0, min(wanted, self.free))
        self.free -= granted
        return granted

    def fail(self):
        return self.raising if self.raising is not None else OSError(self.code, os.strerror(self.code))


class _File:
    """A file object whose writes go through a fault; everything else is the real file's.

    ``fileno`` is unsupported, as for an in-memory stream, so that libraries (Pillow's
    encoders, numpy) write through :meth:`write` rather than to the descriptor.
    """

    def __init__(self, real, fault):
        self._real = real
        self._fault = fault

    def write(self, data):
        return self._fault.write(self._real, data)

    def writelines(self, lines):
        for line in lines:
            self.write(line)

    def fileno(self):
        raise io.UnsupportedOperation("fileno")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._real.close()
        return False

    def __iter__(self):
        return iter(self._real)

    def __getattr__(self, name):
        return getattr(self._real, name)


class _Fault:
    """One fault: what it matches, and what happens to writes, fsyncs and renames."""

    def __init__(self, matcher: _Matcher):
        self.matches = matcher

    def write(self, real, data):  # a wrapped file's write
        return real.write(data)

    def created(self, path):
        pass

    def fsync(self, path):
        pass

    def replaced(self, src, dst):
        pass

    def before_replace(self, src, dst):
        pass

    def frame_written(self, count):
        pass


class FullDisk(_Fault):
    def __init__(self, matcher: _Matcher, free: int, code: int = errno.ENOSPC, at: str = "write",
                 raising: BaseException | None = None):
        super().__init__(matcher)
        self.disk = _Disk(free, code, raising)
        self.at = at

    def write(self, real, data):
        if self.at != "write":
            return real.write(data)
        size = len(data.encode("utf-8")) if isinstance(data, str) else memoryview(data).nbytes
        granted = self.disk.take(size)
        if granted == size:
            return real.write(data)
        if granted:
            real.write(data[:granted] if isinstance(data, (bytes, bytearray, str)) else bytes(memoryview(data).cast("B")[:granted]))
            real.flush()
        raise self.disk.fail()

    def fsync(self, path):
        if self.at == "fsync":
            raise self.disk.fail()

    def before_replace(self, src, dst):
        if self.at == "replace":
            raise self.disk.fail()


class Pause(_Fault):
    def __init__(self, matcher: _Matcher, point: str, ready: str | os.PathLike):
        if point not in PAUSE_POINTS:
            raise ValueError(f"pause point must be one of {PAUSE_POINTS}, not {point!r}")
        super().__init__(matcher)
        self.point = point
        self.ready = Path(ready)
        self.done = False

    def pause(self):
        """Say so in ``ready``, then wait for a signal (at most PAUSE_LIMIT_S).

        A handler that raises ends the wait with its exception; one that does not (bumpkit
        holding signals back over a rename) ends it too, through the wake-up descriptor
        Python writes every signal's number to, and the write goes on."""
        if self.done:
            return
        self.done = True
        marker = self.ready / f".{os.getpid()}"
        _real["open"](marker, "w").close()
        _real["os.replace"](marker, self.ready / str(os.getpid()))
        wake_read, wake_write = os.pipe()
        os.set_blocking(wake_write, False)
        previous = signal.set_wakeup_fd(wake_write)
        try:
            select.select([wake_read], [], [], PAUSE_LIMIT_S)
        finally:
            signal.set_wakeup_fd(previous)
            os.close(wake_read)
            os.close(wake_write)

    def write(self, real, data):
        if self.point != "mid" or self.done:
            return real.write(data)
        half = len(data) // 2
        real.write(data[:half])
        real.flush()
        self.pause()
        return half + real.write(data[half:])

    def created(self, path):
        if self.point == "created":
            self.pause()

    def fsync(self, path):
        if self.point == "written":
            self.pause()

    def replaced(self, src, dst):
        if self.point == "renamed":
            self.pause()

    def frame_written(self, count):
        if self.point == "frame" and count == 3:
            self.pause()


_active: list[_Fault] = []
_real = {}


def _fault_for(path) -> _Fault | None:
    return next((fault for fault in _active if fault.matches(path)), None)


def _open(file, mode="r", *args, **kwargs):
    real = _real["open"](file, mode, *args, **kwargs)
    fault = _fault_for(file) if any(flag in mode for flag in "wax+") else None
    return real if fault is None else _File(real, fault)


_fd_paths: dict[int, str] = {}


def _os_open(path, flags, *args, **kwargs):
    fd = _real["os.open"](path, flags, *args, **kwargs)
    fault = _fault_for(path)
    if fault is not None and flags & (os.O_WRONLY | os.O_RDWR):
        _fd_paths[fd] = os.fspath(path)
        if flags & os.O_CREAT:
            fault.created(path)
    return fd


def _os_write(fd, data):
    path = _fd_paths.get(fd)
    fault = None if path is None else _fault_for(path)
    if fault is None:
        return _real["os.write"](fd, data)

    class _Descriptor:
        def write(self, chunk):
            return _real["os.write"](fd, chunk)

        def flush(self):
            pass

    return fault.write(_Descriptor(), data)


def _os_close(fd):
    _fd_paths.pop(fd, None)
    return _real["os.close"](fd)


def _os_fsync(fd):
    path = _fd_paths.get(fd) if isinstance(fd, int) else None
    if path is None and isinstance(fd, int):
        with contextlib.suppress(OSError):
            path = os.readlink(f"/proc/self/fd/{fd}")
    fault = None if path is None else _fault_for(path)
    if fault is not None:
        fault.fsync(path)
    return _real["os.fsync"](fd)


def _os_replace(src, dst, *args, **kwargs):
    fault = _fault_for(src)
    if fault is not None:
        fault.before_replace(src, dst)
    result = _real["os.replace"](src, dst, *args, **kwargs)
    if fault is not None:
        fault.replaced(src, dst)
    return result


class _Popen(subprocess.Popen):
    """Popen whose stdin counts the frames written into an encoder."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        if self.stdin is not None and _active:
            self.stdin = _CountingPipe(self.stdin)


class _CountingPipe:
    def __init__(self, real):
        self._real = real
        self._count = 0

    def write(self, data):
        written = self._real.write(data)
        self._count += 1
        for fault in _active:
            fault.frame_written(self._count)
        return written

    def __getattr__(self, name):
        return getattr(self._real, name)


def _patch():
    if _real:
        return
    _real.update({"open": builtins.open, "os.open": os.open, "os.write": os.write, "os.close": os.close,
                  "os.fsync": os.fsync, "os.replace": os.replace, "Popen": subprocess.Popen})
    builtins.open = io.open = _open
    os.open, os.write, os.close, os.fsync, os.replace = _os_open, _os_write, _os_close, _os_fsync, _os_replace
    subprocess.Popen = _Popen


def _unpatch():
    if not _real:
        return
    builtins.open = io.open = _real["open"]
    os.open, os.write, os.close = _real["os.open"], _real["os.write"], _real["os.close"]
    os.fsync, os.replace = _real["os.fsync"], _real["os.replace"]
    subprocess.Popen = _real["Popen"]
    _real.clear()


@contextlib.contextmanager
def _activated(fault: _Fault):
    _patch()
    _active.append(fault)
    try:
        yield fault
    finally:
        _active.remove(fault)
        if not _active:
            _unpatch()


def full_disk(free: int, *, code: int = errno.ENOSPC, at: str = "write", folder=None,
              raising: BaseException | None = None):
    """While active, matching files share ``free`` bytes; then ``OSError(code)``, or
    ``raising``. ``at="fsync"`` or ``"replace"`` fails there instead, whatever was written."""
    if at not in ("write", "fsync", "replace"):
        raise ValueError(f"at must be write, fsync or replace, not {at!r}")
    return _activated(FullDisk(_Matcher(folder), free, code, at, raising))


def paused_at(point: str, ready, *, folder=None):
    """While active, the first matching write pauses at ``point`` (see the module)."""
    return _activated(Pause(_Matcher(folder), point, ready))


_for_good: list = []  # the process-wide faults' context managers, kept from the garbage collector


def install_from_environment(environ=os.environ) -> None:
    """Start the faults the ``BUMPKIT_FAULT_*`` variables describe, for the whole process."""
    folder = environ.get("BUMPKIT_FAULT_FOLDER") or None
    if "BUMPKIT_FAULT_FREE" in environ:
        code = getattr(errno, environ.get("BUMPKIT_FAULT_ERRNO", "ENOSPC"))
        at = environ.get("BUMPKIT_FAULT_AT", "write")
        _for_good.append(full_disk(int(environ["BUMPKIT_FAULT_FREE"]), code=code, at=at, folder=folder))
    if "BUMPKIT_FAULT_PAUSE" in environ:
        _for_good.append(paused_at(environ["BUMPKIT_FAULT_PAUSE"], environ["BUMPKIT_FAULT_READY"], folder=folder))
    for fault in _for_good:
        fault.__enter__()
