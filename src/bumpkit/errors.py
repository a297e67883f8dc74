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


class UsageError(InputError):
    """A value given on the command line is refused once the command knows what it is for
    (a ``--set`` its technique does not take): a usage error, exit status 2, as argparse's."""

    exit_code = 2
