"""The ``bumpkit`` command line: one subcommand per job, thin over the library.

Errors the user can fix are raised as :class:`~bumpkit.errors.BumpkitError` anywhere in
the library and printed here as one line, ``bumpkit: <message>``, with the error's exit
status (2 when there is no usable OpenGL, 1 otherwise).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bumpkit import __version__
from bumpkit.errors import BumpkitError, InputError, Interrupted


def parse_size(text: str) -> tuple[int, int]:
    """``WxH`` -> (W, H); both sides 1..16384."""
    try:
        w, h = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size {text!r} is not WxH, e.g. 640x480") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"size {text!r}: each side must be 1..16384")
    return w, h


def non_negative_time(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"time {text!r} is not a number") from None
    if not (value >= 0.0) or value == float("inf"):
        raise argparse.ArgumentTypeError(f"time {text!r} must be a finite number of seconds >= 0")
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (0.0 < value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r} must be a positive number")
    return value


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be at least 1")
    return value


def technique_names(text: str) -> tuple[str, ...]:
    """``A,B,...`` -> the non-empty names, stripped; at least one."""
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    if not names:
        raise argparse.ArgumentTypeError(f"{text!r} names no technique")
    return names


def height_scale(text: str) -> float:
    """A parallax height scale in texture units, 0 < s <= 1."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"height scale {text!r} is not a number") from None
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"height scale {text!r} must be in (0, 1] texture units")
    return value


COMMAND_ORDER = ("demo", "render", "compare", "view", "bake", "tangents", "homework", "accuracy", "bench", "atlas", "info")
"""Order in ``--help``; any other module in ``bumpkit.commands`` with ``register`` follows."""


def command_modules() -> list:
    """The subcommand modules: every ``bumpkit.commands`` module that defines ``register``."""
    import importlib
    import pkgutil

    import bumpkit.commands as package

    names = [m.name for m in pkgutil.iter_modules(package.__path__) if not m.name.startswith("_")]
    names.sort(key=lambda n: (COMMAND_ORDER.index(n) if n in COMMAND_ORDER else len(COMMAND_ORDER), n))
    modules = [importlib.import_module(f"bumpkit.commands.{name}") for name in names]
    return [m for m in modules if hasattr(m, "register")]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bumpkit",
        description="Real-time surface detail: material maps, alpha, per-pixel lighting and bump mapping, rendered headless with OpenGL 4.",
    )
    parser.add_argument("--version", action="version", version=f"bumpkit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in command_modules():
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command; the exit status.

    0 on success; a :class:`~bumpkit.errors.BumpkitError`'s ``exit_code`` (1, or 2 without
    OpenGL) after its one line on stderr; 128 + N after a signal N (SIGINT, SIGTERM,
    SIGHUP: :mod:`bumpkit.interrupts`), temporary files and child processes gone; 1,
    silently, when the program reading standard output stops early (``| head``), as the
    Python documentation recommends (``signal``, "Note on SIGPIPE").
    """
    from bumpkit import interrupts

    with interrupts.handled():
        try:
            try:
                return _run_command(argv)
            finally:
                sys.stdout.flush()  # a reader that left shows here, inside the try
        except BrokenPipeError:
            _stdout_to_devnull()
            return 1
        except KeyboardInterrupt as stop:  # Interrupted (a signal) or a plain Ctrl-C
            _say(f"bumpkit: {' '.join(str(stop).split()) if isinstance(stop, Interrupted) else 'interrupted'}")
            return getattr(stop, "exit_code", 130)


def _run_command(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except BumpkitError as err:
        _say(f"bumpkit: {' '.join(str(err).split())}")
        return err.exit_code


def _say(line: str) -> None:
    """One line on stderr; nothing when stderr is gone (the terminal closed: SIGHUP)."""
    try:
        print(line, file=sys.stderr)
    except (OSError, ValueError):
        pass


def _stdout_to_devnull() -> None:
    """Point file descriptor 1 at the null device, so that Python's own flush at exit
    does not fail a second time on the closed pipe."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # stdout replaced by an object without a descriptor
        pass


def require_file(path: Path | None, what: str) -> None:
    if path is not None and not path.is_file():
        raise InputError(f"{path}: {what} not found" if not path.exists() else f"{path}: {what} is not a file")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
