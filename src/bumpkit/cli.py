"""The ``bumpkit`` command line: one subcommand per job, thin over the library.

Errors the user can fix are raised as :class:`~bumpkit.errors.BumpkitError` anywhere in
the library and printed here as one line, ``bumpkit: <message>``, with the error's exit
status: 1 the job failed, 2 a usage error (argparse), 3 the environment lacks something
(no OpenGL, no display, a missing extra).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bumpkit import __version__
from bumpkit.errors import BumpkitError, InputError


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


COMMANDS = {
    "demo": "render the ggsample09 scene without/with bump mapping and a turntable animation",
    "render": "render one frame of a preset to a picture (or an animation)",
    "compare": "render two presets (or two settings of one) side by side, labelled",
    "view": "open the interactive viewer: every technique live, split-view compare, hot-reloaded shaders",
    "bake": "bake normal, Blinn offset, height, mip and cube maps",
    "tangents": "add MikkTSpace tangents to a glTF file",
    "homework": "run and check a student's own ggsample09 shaders",
    "explain": "what a technique computes at one pixel: tangent frame, lighting terms, the march (figures, JSON)",
    "accuracy": "parallax family against a ray-traced height field (PSNR, hit-texel error)",
    "bench": "frame time and fetches of every technique, bake and tangent throughput",
    "atlas": "every surface-detail technique against the truly displaced surface: pictures, PSNR/SSIM, cost",
    "info": "print the OpenGL renderer, version and capabilities",
    "completion": "print a shell completion script (bash, zsh or fish)",
}
"""The subcommands in ``--help`` order with their one-line summaries; each is the module
``bumpkit.commands.<name>`` with ``register(subparsers)``. The summaries are here so that
``bumpkit --help`` imports no command module (a test checks they equal the modules' own)."""


EXAMPLES = {
    "demo": ["bumpkit demo", "bumpkit demo --no-view --output-dir out --size 1280x720"],
    "render": ["bumpkit render --preset normal-map -o bricks.png",
               "bumpkit render --technique pom --material bricks --mesh plane-grazing --set shadow=soft -o pom.png",
               "bumpkit render --preset flames --animate flames.gif"],
    "compare": ["bumpkit compare gouraud-vs-phong", "bumpkit compare dot3 dot3 --set-a cube_size=8 --set-b dot3_light=alu"],
    "view": ["bumpkit view --preset pom-shadows", "bumpkit view --compare normal-map --mesh model.glb"],
    "bake": ["bumpkit bake normal height.png -o normal.png", "bumpkit bake normal heights/ -o normals/ --y down --bits 16",
             "bumpkit bake cubemap --size 32 -o cube.png"],
    "tangents": ["bumpkit tangents model.gltf -o model-tangents.glb"],
    "homework": ["bumpkit homework init hw && cd hw", "bumpkit homework check", "bumpkit homework check --watch"],
    "explain": ["bumpkit explain pom --pixel 320,300 -o pom-explained",
                "bumpkit explain ggsample09-bump --pixel 300,200 --time 0.2 -o planet-pixel",
                "bumpkit explain relief --preset parallax-limits --set shadow=soft --pixel 200,330 -o relief-limits"],
    "accuracy": ["bumpkit accuracy", "bumpkit accuracy --size 320x240 --json accuracy.json"],
    "bench": ["bumpkit bench --quick", "bumpkit bench --only render --sizes 1920x1080 --json gpu.json"],
    "atlas": ["bumpkit atlas -o atlas", "bumpkit atlas -o atlas --quick --techniques normal-map,pom,relief"],
    "info": ["bumpkit info", "BUMPKIT_EGL_DEVICE=1 bumpkit info"],
    "completion": ["bumpkit completion bash > ~/.local/share/bash-completion/completions/bumpkit",
                   "bumpkit completion fish > ~/.config/fish/completions/bumpkit.fish"],
}
"""Two or three examples per subcommand, printed at the end of its ``--help``."""


def _add_examples(parser: argparse.ArgumentParser, name: str) -> None:
    examples = "examples:\n" + "\n".join(f"  {line}" for line in EXAMPLES.get(name, ()))
    parser.epilog = f"{parser.epilog}\n\n{examples}" if parser.epilog else examples
    if parser.formatter_class is argparse.HelpFormatter:  # keep the examples' line breaks
        parser.formatter_class = argparse.RawDescriptionHelpFormatter


def command_modules(names=None) -> list:
    """The modules of these subcommands (default: all), imported."""
    import importlib

    return [importlib.import_module(f"bumpkit.commands.{name}") for name in (names or COMMANDS)]


def _chosen_command(argv: list[str]) -> str | None:
    """The subcommand named on the command line: the first argument that is one."""
    for arg in argv:
        if arg in COMMANDS:
            return arg
        if not arg.startswith("-"):
            return None
    return None


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; with ``argv``, only the subcommand it names is built in full (the rest
    are one-line stubs), so that start-up imports only what that command needs."""
    parser = argparse.ArgumentParser(
        prog="bumpkit",
        description="Real-time surface detail: material maps, alpha, per-pixel lighting and bump mapping, rendered headless with OpenGL 4.",
        epilog="Exit status: 0 done, 1 the job failed (a bad input, a failed write), 2 usage error, "
               "3 environment (no OpenGL, no display, a missing extra). 'bumpkit COMMAND --help' for each command.",
    )
    parser.add_argument("--version", action="version", version=f"bumpkit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    full = set(COMMANDS) if argv is None else {_chosen_command(argv)}
    for name, summary in COMMANDS.items():
        if name in full:
            command_modules([name])[0].register(sub)
            _add_examples(sub.choices[name], name)
        else:
            sub.add_parser(name, help=summary, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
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
    if path is not None and not path.is_file():
        raise InputError(f"{path}: {what} not found" if not path.exists() else f"{path}: {what} is not a file")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
