"""Signals that end a command, turned into an exception so that nothing half-written stays.

By default SIGTERM and SIGHUP end a Python process on the spot: no ``finally`` block runs,
so a temporary file of :func:`bumpkit.io.atomic_output` or an ffmpeg child would be left
behind. :func:`handled` (the CLI runs every command inside it) makes SIGINT, SIGTERM and
SIGHUP raise :class:`~bumpkit.errors.Interrupted` in the main thread instead; the clean-up
code then runs as for any error (temporary files removed, ffmpeg and pool workers ended),
and the CLI exits with 128 + the signal's number and one line.

Only the first signal raises: the ones that follow while the command cleans up are
ignored, so that a second Ctrl-C cannot cut the clean-up short (it is bounded: pool
workers get ten seconds before they are killed). A signal the process inherited as
ignored (``nohup`` ignores SIGHUP, a shell's ``&`` SIGINT) stays ignored.

:func:`deferred` holds the signals back over a few statements that must not be split
(creating a temporary file and taking charge of it; renaming it into place), and
:func:`end_with_parent` makes a pool worker end when its parent does, even one killed
with SIGKILL.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator

from bumpkit.errors import Interrupted

SIGNALS: tuple[int, ...] = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                                 if hasattr(signal, name))
"""The signals that end a command (those the platform has)."""

_raised: list[int] = []  # the signal already turned into Interrupted, if any


def _interrupt(signum: int, frame) -> None:
    if _raised:
        return  # cleaning up after the first one: let it finish
    _raised.append(signum)
    raise Interrupted(signum)


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """Within the block, :data:`SIGNALS` raise :class:`~bumpkit.errors.Interrupted` (once).

    The previous handlers come back afterwards. Outside the main thread (where Python
    cannot set handlers) the block runs unchanged.
    """
    if not _in_main_thread():
        yield
        return
    previous = {}
    _raised.clear()
    try:
        for signum in SIGNALS:
            handler = signal.getsignal(signum)
            if handler is signal.SIG_IGN:
                continue
            previous[signum] = signal.signal(signum, _interrupt)
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, signal.SIG_DFL if handler is None else handler)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Hold :data:`SIGNALS` back until the block has run, then deliver them.

    Python runs signal handlers in the main thread between two bytecodes; a signal that
    arrives in the block is recorded and raised again (:func:`signal.raise_signal`) once
    the previous handlers are back, so the block is never split. Blocking signals with
    ``pthread_sigmask`` would not do: the kernel would hand the signal to another thread
    and Python would still run the handler in the main thread at once. Outside the main
    thread handlers never run, and the block runs unchanged.
    """
    if not _in_main_thread():
        yield
        return
    pending: list[int] = []
    saved = {}
    try:
        for signum in SIGNALS:
            handler = signal.getsignal(signum)
            if handler is signal.SIG_IGN or handler is None:
                continue
            saved[signum] = signal.signal(signum, lambda number, frame: pending.append(number))
        yield
    finally:
        for signum, handler in saved.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(pending):
            signal.raise_signal(signum)


# --- pool workers ---------------------------------------------------------------------------

_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
_busy: list[bool] = []


def _worker_signal(signum: int, frame) -> None:
    if _busy:
        _interrupt(signum, frame)  # a task runs: unwind it (once), its temporary files go
        return
    os._exit(128 + signum)  # idle: nothing of ours to clean up


def worker_handlers(parent_pid: int) -> None:
    """Set a pool worker up (call it from the pool's initializer).

    :data:`SIGNALS` end the worker: at once when it is idle, by unwinding the task with
    :class:`~bumpkit.errors.Interrupted` inside :func:`worker_task`; one the worker
    inherited as ignored (its parent runs under ``nohup``) stays ignored, as in the
    parent. The worker also ends when its parent does, see :func:`end_with_parent`.
    """
    for signum in SIGNALS:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            signal.signal(signum, _worker_signal)
    end_with_parent(parent_pid)


@contextlib.contextmanager
def worker_task() -> Iterator[None]:
    """Run one task in a pool worker: a signal unwinds it, and the worker then exits with
    128 + the signal's number (so a pool never hands a stopped worker another task)."""
    _busy.append(True)
    try:
        yield
    except Interrupted as stop:
        _flush_standard_streams()
        os._exit(stop.exit_code)
    finally:
        _busy.clear()


def _flush_standard_streams() -> None:
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()


def end_with_parent(parent_pid: int) -> None:
    """Have SIGTERM sent to this process when ``parent_pid`` (its parent) ends, however.

    On Linux ``prctl(PR_SET_PDEATHSIG, SIGTERM)``; elsewhere a daemon thread that looks
    at :func:`os.getppid` once a second. A parent gone before this call ends the
    process now.
    """
    watched = _parent_death_signal()
    if os.getppid() != parent_pid:
        os._exit(128 + signal.SIGTERM)
    if not watched:
        threading.Thread(target=_watch_parent, args=(parent_pid,), name="bumpkit-parent-watch", daemon=True).start()


def _parent_death_signal() -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent_pid: int) -> None:
    import time

    while os.getppid() == parent_pid:
        time.sleep(1.0)
    os.kill(os.getpid(), signal.SIGTERM)


__all__ = ["SIGNALS", "deferred", "end_with_parent", "handled", "worker_handlers", "worker_task"]
