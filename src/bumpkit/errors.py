"""The errors bumpkit reports to users.

Every error a user can cause (a bad file, a bad option, a missing driver) is raised as
a :class:`BumpkitError` with a one-line message that names the file and the problem.
The CLI prints ``bumpkit: <message>`` and exits with the error's ``exit_code``:
1 the job failed (a bad input, a failed write), 3 the environment lacks something (no
OpenGL, no display, a missing extra); argparse's usage errors exit with 2.
"""

from __future__ import annotations


class BumpkitError(Exception):
    """A problem the user can fix; ``str(err)`` is a single line."""

    exit_code = 1


class InputError(BumpkitError, ValueError):
    """An input file or option is unusable (missing, corrupt, wrong shape, too large).

    Also a :class:`ValueError`, so library callers may catch it as one."""


class OutputError(BumpkitError):
    """An output cannot be written (folder missing or unwritable, would overwrite an input)."""


class EnvironmentProblem(BumpkitError):
    """The machine lacks something bumpkit needs (exit status 3); the message says what."""

    exit_code = 3


class GLUnavailableError(EnvironmentProblem):
    """No usable OpenGL 4.1 context; the message says what to install."""


class MissingExtraError(EnvironmentProblem):
    """A command needs an optional dependency that is not installed."""


def require_extra(module: str, extra: str, what: str) -> None:
    """Import ``module`` or raise :class:`MissingExtraError` naming ``pip install 'bumpkit[extra]'``;
    where the extra cannot be installed or run on this machine
    (:func:`bumpkit.wheel_platforms.why_not_here`), the error says why instead."""
    import importlib

    from bumpkit.wheel_platforms import why_not_here

    from bumpkit.i18n import N_, Text

    reason = why_not_here(module)
    if reason is not None:
        raise MissingExtraError(Text(N_("{what} needs the '{extra}' extra, which cannot run here: {reason} (save the "
                                        "file without it, or open it on a machine the extra supports)"),
                                     what=what, extra=extra, reason=reason))
    try:
        importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(Text(N_("{what} needs the '{extra}' extra ({module} is not installed): "
                                        "pip install 'bumpkit[{extra}]'"), what=what, extra=extra, module=module)) from None


def message(error: BaseException):
    """The message ``error`` was raised with, as it was: a :class:`~bumpkit.i18n.Text` keeps
    its msgid (an error raised again as another kind is still translated where it is shown)."""
    return error.args[0] if len(error.args) == 1 and isinstance(error.args[0], str) else str(error)


class ShaderCompileError(BumpkitError):
    """GLSL failed to compile or link; the message gives file:line and the driver's text."""


class UsageError(InputError):
    """A value given on the command line is refused once the command knows what it is for
    (a ``--set`` its technique does not take): a usage error, exit status 2, as argparse's."""

    exit_code = 2


class Interrupted(KeyboardInterrupt):
    """A signal (SIGINT, SIGTERM, SIGHUP) ended the command: :mod:`bumpkit.interrupts`
    raises it so that ``finally`` blocks and context managers remove temporary files.

    A :class:`KeyboardInterrupt`, so that ``except Exception`` never swallows it. The
    CLI exits with ``exit_code`` = 128 + the signal's number (130 for SIGINT, 143 for
    SIGTERM, 129 for SIGHUP), the shells' convention. ``unfinished`` is the output that
    was being written (and so was not), when there was one.
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = int(signum)
        self.unfinished: str | None = None

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    @property
    def signal_name(self) -> str:
        import signal

        try:
            return signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"

    @property
    def text(self):
        """The message as a :class:`~bumpkit.i18n.Text` (the command prints it translated)."""
        from bumpkit.i18n import N_, Text

        if self.unfinished:
            return Text(N_("interrupted by {signal}; {output} was not written"), signal=self.signal_name,
                        output=self.unfinished)
        return Text(N_("interrupted by {signal}"), signal=self.signal_name)

    def __str__(self) -> str:
        return str.__str__(self.text)
