"""The one progress bar of the commands: rich's, with the task's name, the bar, done / total
and the time left (or, for work whose steps differ in length, the time so far); transient,
and off where the console is not a terminal (CI, a pipe, a log file), so that nothing but
the command's own lines reaches a file."""

from __future__ import annotations


def progress_bar(console=None, *, elapsed: bool = False):
    """A ``rich.progress.Progress`` on ``console`` (default: stderr)."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    console = console if console is not None else Console(stderr=True)
    clock = TimeElapsedColumn() if elapsed else TimeRemainingColumn()
    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), clock, console=console,
                    transient=True, disable=not console.is_terminal)
