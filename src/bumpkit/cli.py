"""The ``bumpkit`` command line: one subcommand per job, thin over the library.

Errors the user can fix are raised as :class:`~bumpkit.errors.BumpkitError` anywhere in
the library and printed here as one line, ``bumpkit: <message>``, with the error's exit
status (2 when there is no usable OpenGL, 1 otherwise).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bumpkit import __version__, validation
from bumpkit.errors import BumpkitError, InputError


def option_type(check, name: str):
    """An argparse ``type`` from a :mod:`bumpkit.validation` check: the check's one-line
    message becomes argparse's error (exit status 2), so ``--time -1`` is refused with the
    words a scene file's ``time = -1`` and the API's ``phase=-1`` get."""
    def parse(text: str):
        try:
            return check(text)
        except InputError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    parse.__name__ = name
    return parse


def _lazy(module: str, function: str):
    """A check from a module imported only when the option is given (the catalogue, the library)."""
    def check(text: str):
        import importlib

        return getattr(importlib.import_module(module), function)(text)

    return check


parse_size = option_type(validation.frame_size, "size")
"""``WxH`` -> (W, H); both sides 1..16384."""
non_negative_time = option_type(validation.phase, "time")
"""ggsample09's t: finite, >= 0."""
non_negative_seconds = option_type(validation.seconds, "seconds")
frame_rate = option_type(validation.fps, "fps")
nz_value = option_type(validation.nz, "nz")
normal_format = option_type(validation.normal_format, "normal format")
positive_float = option_type(lambda text: validation.positive(text, "value"), "positive number")
positive_int = option_type(lambda text: validation.whole_number(text, "value", low=1), "whole number")
preset_name = option_type(lambda text: _lazy("bumpkit.techniques", "get_preset")(text).name, "preset")
technique_name = option_type(lambda text: _lazy("bumpkit.techniques", "get_technique")(text).name, "technique")
material_name = option_type(_lazy("bumpkit.render.library", "material_name"), "material")


def technique_names(text: str) -> tuple[str, ...]:
    """``A,B,...`` -> the non-empty names, stripped; at least one."""
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    if not names:
        raise argparse.ArgumentTypeError(f"{text!r} names no technique")
    return names


height_scale = option_type(lambda text: validation.number(text, "height scale", low=0.0, high=1.0, low_open=True),
                           "height scale")
"""A parallax height scale in texture units, 0 < s <= 1."""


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
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except BumpkitError as err:
        print(f"bumpkit: {' '.join(str(err).split())}", file=sys.stderr)
        return err.exit_code
    except KeyboardInterrupt:
        print("bumpkit: interrupted", file=sys.stderr)
        return 130


def require_file(path: Path | None, what: str) -> None:
    if path is None or path.is_file():
        return
    if not path.exists():
        raise InputError(f"{path}: {what} not found")
    from bumpkit.io.images import not_a_file

    raise InputError(f"{path}: {what} {not_a_file(path) or 'is not a file'}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
