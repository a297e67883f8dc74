"""What every command that writes files shares: the overwrite policy and pictures by name.

The policy, one rule for every command:

* A file you name (``-o``, ``--animate``, ``--json``, ``--diff``, a view script's
  ``screenshot``/``save-state``, bake's outputs, which follow from your inputs and ``-o``)
  that exists already is refused, before any work, unless ``--force`` is given.
* A file the command names itself (a default output name such as ``<preset>.png`` or
  ``bumpkit-bench.json``, the fixed files in ``demo``'s and ``atlas``'s folders) is that
  command's own: running it again replaces it. Viewer screenshots without a name take the
  next free ``bumpkit-view-NNNN.png`` and so replace nothing.
* ``homework init`` is the one command whose own files are yours once written (you edit
  them): it never replaces them without ``--force``.
* An input is never replaced, with or without ``--force``.

:func:`check_outputs` applies it; :func:`add_force_option` is the one ``--force`` option.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from pathlib import Path

from bumpkit.errors import OutputError
from bumpkit.i18n import N_, Text

FORCE_HELP = N_("replace output files you named that exist already (inputs never)")


def add_force_option(parser, help: str = FORCE_HELP) -> None:
    """``--force`` on a parser or an argument group; ``args.force`` is False without it."""
    parser.add_argument("--force", action="store_true", help=help)


def check_outputs(named: Iterable[Path | None] = (), *, force: bool = False, own: Iterable[Path | None] = (),
                  protect: Iterable[Path] = ()) -> None:
    """The policy, checked before any work: no output (``named`` by the user, or the
    command's ``own``) is an input or a folder, and no named one exists unless ``force``.
    ``None`` entries (options not given) are skipped."""
    from bumpkit.io.atomic import check_not_protected, refuse_existing

    named = [Path(p) for p in named if p is not None]
    protect = list(protect)
    for path in named + [Path(p) for p in own if p is not None]:
        check_not_protected(path, protect)
        if path.is_dir():
            raise OutputError(Text(N_("{path}: is a folder, not a file"), path=path))
    refuse_existing(named, force=force)


def save_picture(path: Path, image, *, background=(1.0, 1.0, 1.0), protect: Iterable[Path] = ()) -> Path:
    """:func:`bumpkit.io.write_picture`, printing its note (alpha dropped for JPEG) on stderr."""
    from bumpkit.io import picture_note, write_picture

    note = picture_note(path, image, background=background[:3])
    written = write_picture(path, image, background=background[:3], protect=protect)
    if note:
        from bumpkit.i18n import shown

        print(shown(note), file=sys.stderr)
    return written
