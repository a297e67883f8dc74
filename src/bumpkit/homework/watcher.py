"""``--watch``: notice when a student's files change, by polling their status.

No file-system notification library is needed: each poll compares every file's
(modification time in ns, size, inode) with the last one seen. Editors that save by
writing a new file and renaming it over the old one change the inode, and a file that
is missing for a moment (mid-save) counts as changed only once it is back.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

POLL_SECONDS = 0.05
"""Seconds between polls: a save is seen within this (a stat per file and poll costs microseconds)."""
_sleep = time.sleep  # the pause between polls; tests replace it

_Stamp = tuple[int, int, int] | None


def _stamp(path: Path) -> _Stamp:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino)


class FileWatcher:
    """Tells whether any of ``paths`` changed since the last :meth:`poll`.

    The viewer can call :meth:`poll` once per frame; it costs one ``stat`` per file.
    """

    def __init__(self, paths: Sequence[Path]):
        self.paths = tuple(Path(p) for p in paths)
        self._seen = {p: _stamp(p) for p in self.paths}

    def poll(self) -> bool:
        changed = False
        for path in self.paths:
            now = _stamp(path)
            if now is None:  # being saved, or deleted: wait until it is back
                continue
            if now != self._seen[path]:
                self._seen[path] = now
                changed = True
        return changed


def watch(paths: Sequence[Path], on_change: Callable[[], None], *, interval: float = POLL_SECONDS,
          max_runs: int | None = None, sleep: Callable[[float], None] | None = None) -> int:
    """Call ``on_change()`` now and again after each change of ``paths``, until Ctrl-C.

    ``max_runs`` stops after that many calls (for tests and scripts); ``sleep`` is the
    pause between polls (default :func:`time.sleep`). Returns the number of calls made.
    Ctrl-C ends the loop quietly.
    """
    pause = sleep if sleep is not None else _sleep
    watcher = FileWatcher(paths)
    runs = 0
    try:
        on_change()
        runs = 1
        while max_runs is None or runs < max_runs:
            pause(interval)
            if watcher.poll():
                on_change()
                runs += 1
    except KeyboardInterrupt:
        pass
    return runs
