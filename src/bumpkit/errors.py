"""The errors bumpkit reports to users.

Every error a user can cause (a bad file, a bad option, a missing driver) is raised as
a :class:`BumpkitError` with a one-line message that names the file and the problem.
The CLI prints ``bumpkit: <message>`` and exits with the error's ``exit_code``.
"""

from __future__ import annotations


class BumpkitError(Exception):
    """A problem the user can fix; ``str(err)`` is a single line."""

    exit_code = 1


class InputError(BumpkitError):
    """An input file or option is unusable (missing, corrupt, wrong shape, too large)."""


class OutputError(BumpkitError):
    """An output cannot be written (folder missing or unwritable, would overwrite an input)."""


class GLUnavailableError(BumpkitError):
    """No usable OpenGL 4.1 context; the message says what to install."""

    exit_code = 2


class ShaderCompileError(BumpkitError):
    """GLSL failed to compile or link; the message gives file:line and the driver's text."""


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

    def __str__(self) -> str:
        message = f"interrupted by {self.signal_name}"
        if self.unfinished:
            message += f"; {self.unfinished} was not written"
        return message
