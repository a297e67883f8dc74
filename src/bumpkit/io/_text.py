"""Helpers that keep user-facing error messages on one line."""

from __future__ import annotations

import os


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
