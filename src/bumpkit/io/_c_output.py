"""What C libraries print, caught so that bumpkit's messages stay one line."""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import threading
from collections.abc import Iterator

_lock = threading.Lock()


@contextlib.contextmanager
def captured_c_output() -> Iterator[list[str]]:
    """Collect what a C library prints, into a list of lines, instead of showing it.

    Libraries written in C report problems on the process's standard streams before
    raising (OpenEXR a corrupt file, libtiff a failed write), from C and through
    Python's ``sys.stdout``; bumpkit puts the first line into its own one-line error
    instead. Both the file descriptors and the Python streams are
    redirected for the duration.
    """
    lines: list[str] = []
    python_text = io.StringIO()
    with _lock, tempfile.TemporaryFile(mode="w+b") as sink:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        saved = []
        try:
            for fd in (1, 2):
                try:
                    saved.append((fd, os.dup(fd)))
                    os.dup2(sink.fileno(), fd)
                except OSError:
                    continue
            with contextlib.redirect_stdout(python_text), contextlib.redirect_stderr(python_text):
                yield lines
        finally:
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            text = sink.read().decode("utf-8", "replace") + python_text.getvalue()
            lines.extend(line.strip() for line in text.splitlines() if line.strip())
