"""Helpers that keep user-facing error messages on one line, and word them once."""

from __future__ import annotations

import os

from bumpkit.errors import InputError


def one_line(message: str) -> str:
    """Escape line breaks so that a message (paths included) stays on one line."""
    return message.replace("\r", "\\r").replace("\n", "\\n")


def show_path(path: str | os.PathLike[str]) -> str:
    """The path as the user gave it, with line breaks escaped."""
    return one_line(os.fspath(path))


def describe(exc: BaseException) -> str:
    """A library exception's text on one line, its type name when it has no text."""
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


def os_reason(exc: OSError) -> str:
    """An OS error's text without the errno or file name, e.g. ``"no space left on device"``."""
    return (exc.strerror or str(exc) or type(exc).__name__).lower()


def cannot_read(path: str | os.PathLike[str], exc: OSError) -> InputError:
    """The error for an input the operating system will not read, whichever reader meets it:
    ``"<path>: cannot read: <reason>"`` on one line, the reason as :func:`os_reason` words it
    (``"permission denied"``, ``"input/output error"``)."""
    return InputError(one_line(f"{show_path(path)}: cannot read: {os_reason(exc)}"))
