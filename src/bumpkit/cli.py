"""The ``bumpkit`` command line: one subcommand per job, thin over the library.

Errors the user can fix are raised as :class:`~bumpkit.errors.BumpkitError` anywhere in
the library and printed here as one line, ``bumpkit: <message>``, with the error's exit
status: 1 the job failed, 2 a usage error (argparse), 3 the environment lacks something
(no OpenGL, no display, a missing extra).
"""

from __future__ import annotations

import argparse
import sys

from bumpkit import __version__, validation
from bumpkit.errors import BumpkitError, InputError, Interrupted
from bumpkit.i18n import N_, shown, Text


def option_type(check, name: str):
    """An argparse ``type`` from a :mod:`bumpkit.validation` check: the check's one-line
    message becomes argparse's error (exit status 2), so ``--time -1`` is refused with the
    words a scene file's ``time = -1`` and the API's ``phase=-1`` get."""
    def parse(text: str):
        try:
            return check(text)
        except InputError as err:
            from bumpkit.i18n import said

            raise argparse.ArgumentTypeError(said(err)) from None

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
positive_float = option_type(validation.positive, "positive number")
positive_int = option_type(lambda text: validation.whole_number(text, validation.VALUE, low=1), "whole number")
preset_name = option_type(lambda text: _lazy("bumpkit.techniques", "get_preset")(text).name, "preset")
technique_name = option_type(lambda text: _lazy("bumpkit.techniques", "get_technique")(text).name, "technique")
material_name = option_type(_lazy("bumpkit.scenes.library", "material_name"), "material")


def technique_names(text: str) -> tuple[str, ...]:
    """``A,B,...`` -> the non-empty names, stripped; at least one."""
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    if not names:
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} names no technique"), text=repr(text))))
    return names


height_scale = option_type(lambda text: validation.number(text, "height scale", low=0.0, high=1.0, low_open=True),
                           "height scale")
"""A parallax height scale in texture units, 0 < s <= 1."""


COMMANDS = {
    "demo": N_("render the ggsample09 scene without/with bump mapping and a turntable animation"),
    "render": N_("render one frame of a preset to a picture (or an animation)"),
    "compare": N_("render two presets (or two settings of one) side by side, labelled"),
    "view": N_("open the interactive viewer: every technique live, split-view compare, hot-reloaded shaders"),
    "bake": N_("bake normal, Blinn offset, height, mip and cube maps"),
    "tangents": N_("add MikkTSpace tangents to a glTF file"),
    "homework": N_("run and check a student's own ggsample09 shaders"),
    "explain": N_("what a technique computes at one pixel: tangent frame, lighting terms, the march (figures, JSON)"),
    "accuracy": N_("parallax family against a ray-traced height field (PSNR, hit-texel error)"),
    "bench": N_("frame time and fetches of every technique, bake and tangent throughput"),
    "atlas": N_("every surface-detail technique against the truly displaced surface: pictures, PSNR/SSIM, cost"),
    "web": N_("write the browser playground as a static site, or serve it on 127.0.0.1"),
    "info": N_("print the OpenGL renderer, version and capabilities"),
    "completion": N_("print a shell completion script (bash, zsh or fish)"),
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
    "web": ["bumpkit web -o site", "bumpkit web --serve --port 8080 --open"],
    "info": ["bumpkit info", "BUMPKIT_EGL_DEVICE=1 bumpkit info"],
    "completion": ["bumpkit completion bash > ~/.local/share/bash-completion/completions/bumpkit",
                   "bumpkit completion fish > ~/.config/fish/completions/bumpkit.fish"],
}
"""Two or three examples per subcommand, printed at the end of its ``--help``."""


def _add_examples(parser: argparse.ArgumentParser, name: str) -> None:
    examples = "examples:\n" + "\n".join(f"  {line}" for line in EXAMPLES.get(name, ()))
    # the translated formatter keeps the examples' line breaks
    parser.epilog = f"{parser.epilog}\n\n{examples}" if parser.epilog else examples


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


class Parser(argparse.ArgumentParser):
    """argparse's parser whose own messages (help, version, usage) end quietly when the
    reader of standard output has left: the same on every 3.11 patch level (3.11.2 lets
    the closed pipe's error through; later releases swallow it). Its usage errors are in
    the current language (``bumpkit homework check --nope`` under ``BUMPKIT_LANG=ja``: the
    top parser finds the unknown option), argparse's own words in English. Its help is in
    the current language too (:class:`~bumpkit.i18n.help.TranslatedHelpFormatter`, for
    every command: the subcommands' parsers are of this class)."""

    def __init__(self, *args, formatter_class=None, **kwargs):
        from bumpkit.i18n.help import TranslatedHelpFormatter

        super().__init__(*args, formatter_class=formatter_class or TranslatedHelpFormatter, **kwargs)

    def error(self, message):
        from bumpkit.i18n.help import usage_error

        usage_error(self, message)

    def _print_message(self, message, file=None):
        if not message:
            return
        file = file or sys.stderr
        try:
            file.write(message)
            file.flush()  # the closed pipe shows here, not in the flush at exit
        except (AttributeError, OSError):
            if file is sys.stdout:
                _stdout_to_devnull()


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; with ``argv``, only the subcommand it names is built in full (the rest
    are one-line stubs), so that start-up imports only what that command needs."""
    parser = Parser(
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


def command_parsers(parser: argparse.ArgumentParser | None = None, words: tuple[str, ...] = ()):
    """(command words, parser) for every parser in the command tree, the top one first
    (``()``, then ``("render",)``, ``("bake", "normal")``, ...): what the tables of options
    (outputs, rules, the docs' tables) are read from."""
    parser = parser or build_parser()
    yield words, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, child in action.choices.items():
                yield from command_parsers(child, words + (name,))


def main(argv: list[str] | None = None) -> int:
    """Run one command; the exit status.

    0 on success; a :class:`~bumpkit.errors.BumpkitError`'s ``exit_code`` (1 the job failed, 2 a usage error,
    3 the environment) after its one line on stderr; 128 + N after a signal N (SIGINT, SIGTERM,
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
            from bumpkit.i18n import shown, tr

            said = shown(stop.text) if isinstance(stop, Interrupted) else tr("interrupted")
            _say(f"bumpkit: {' '.join(said.split())}")
            return getattr(stop, "exit_code", 130)


def _run_command(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(argv).parse_args(argv)
    try:
        from bumpkit.io.output_names import check_output_names

        from bumpkit.commands.option_rules import check_option_rules

        check_output_names(args)  # every output's name, before any command starts its work
        check_option_rules(args)  # and every option that applies only beside another
        return int(args.run(args) or 0)
    except BumpkitError as err:
        from bumpkit.i18n import said

        _say(f"bumpkit: {' '.join(said(err).split())}")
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


require_file = validation.require_file
"""A map or scene file that must be there (:func:`bumpkit.validation.require_file`)."""


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
