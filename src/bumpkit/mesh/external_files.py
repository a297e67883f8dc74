"""Which files a model may make bumpkit read: those under the model's own folder.

A glTF buffer or image URI, an OBJ ``mtllib`` and an MTL texture path are resolved
against the folder of the model file (percent-decoded for glTF). By default the result
must lie under that folder once every ``..`` and symbolic link is followed: ``../x``,
an absolute path and a link pointing out of the folder are refused, so that a model
bumpkit did not author (a homework submission, a file from the web) cannot make it read
any file the user can. ``--allow-external-files`` on the command line, and
``allow_external_files=True`` in :func:`bumpkit.mesh.load_model`, lift the rule.
``data:`` URIs and the GLB binary chunk are not files and are always read.
"""

from __future__ import annotations

import os
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import one_line, show_path

OPTION = "--allow-external-files"
KEYWORD = "allow_external_files=True"


def is_inside(folder: Path, path: Path) -> bool:
    """True when ``path``, with links and ``..`` resolved, lies under ``folder`` (resolved too)."""
    try:
        return Path(os.path.realpath(path)).is_relative_to(Path(os.path.realpath(folder)))
    except (OSError, ValueError):
        return False


def contained_path(folder: str | os.PathLike[str], reference: str, *, owner: str | os.PathLike[str], what: str,
                   allow: bool) -> Path:
    """``folder / reference``, checked by :func:`refuse_outside`."""
    return refuse_outside(folder, Path(folder) / reference, reference=reference, owner=owner, what=what, allow=allow)


def refuse_outside(folder: str | os.PathLike[str], path: str | os.PathLike[str], *, reference: str,
                   owner: str | os.PathLike[str], what: str, allow: bool) -> Path:
    """``path``: refused unless it lies under ``folder`` or ``allow`` is set.

    ``reference`` is the path as the file writes it; ``owner`` (the file that names it,
    with a line number where it has one) and ``what`` (``"buffer 0 uri"``, ``"mtllib"``)
    make the one-line message, which names the option that allows it.
    """
    base, target = Path(folder), Path(path)
    if not allow and not is_inside(base, target):
        raise InputError(Text(N_("{owner}: {what} {reference} lies outside the model's folder {folder}; bumpkit reads "
                                 "files under that folder only, unless you give {option} ({keyword} in "
                                 "bumpkit.mesh.load_model)"), owner=show_path(owner), what=what,
                              reference=one_line(repr(reference)), folder=show_path(base), option=OPTION, keyword=KEYWORD))
    return target
