"""Entry points: ``bumpkit view``, and ``bumpkit demo``'s choice between the viewer and files.

The demo opens the viewer only when asked (``--view``) or when all of these hold: a display
is available (:func:`display_available`), standard output is a terminal, and ``CI`` is not
set. Tests and CI (no terminal, usually no display) therefore always get the files and
never wait on a window; ``--no-view`` forces the files.
"""

from __future__ import annotations

import os
import sys

from bumpkit.viewer.window import display_available, require_display
from bumpkit.i18n import N_, Text

__all__ = ["demo_opens_viewer", "display_available", "run_demo_viewer", "run_viewer"]

DEMO_LEFT, DEMO_RIGHT = "ggsample09", "ggsample09-bump"
"""The lecture's "without / with": ggsample09 as shipped, and with bump mapping."""


def _viewer_installed() -> bool:
    import importlib.util

    try:
        return all(importlib.util.find_spec(name) is not None for name in ("imgui_bundle", "glfw"))
    except (ImportError, ValueError):
        return False


def demo_opens_viewer(view: bool | None = None) -> tuple[bool, str]:
    """(open the viewer?, why): ``view`` is the demo's ``--view`` (True) / ``--no-view``
    (False) / neither (None)."""
    if view is not None:
        if view:
            from bumpkit.errors import require_extra

            require_extra("imgui_bundle", "viewer", "bumpkit demo --view")
            require_extra("glfw", "viewer", "bumpkit demo --view")
        return bool(view), "--view" if view else "--no-view"
    if not _viewer_installed():
        return False, Text(N_("the viewer extra is not installed: pip install 'bumpkit[viewer]'"))
    if not display_available():
        return False, Text(N_("no display (DISPLAY / WAYLAND_DISPLAY not set)"))
    if not sys.stdout.isatty():
        return False, Text(N_("standard output is not a terminal"))
    if os.environ.get("CI"):
        return False, Text(N_("CI is set"))
    return True, Text(N_("a display is available"))


def run_viewer(options, *, state=None) -> int:
    """Open the viewer window on ``options`` (:class:`~bumpkit.viewer.app.ViewerOptions`),
    starting in ``state`` where given (else ``options.initial_state()``)."""
    from bumpkit.viewer.window import run_window

    return run_window(options, state=state)


def demo_viewer_options(*, scene, view_size, stage_name: str = "sphere", screenshot_dir=".", protect=()):
    """The demo's viewer: ``scene`` (ggsample09's) split without / with bump mapping,
    turning, in a view of ``view_size``; screenshots go to ``screenshot_dir``."""
    from pathlib import Path

    from bumpkit.viewer.app import ViewerOptions

    return ViewerOptions(scene=scene, left=(DEMO_LEFT, {}), right=(DEMO_RIGHT, {}), split=True,
                         view_size=tuple(view_size), stage_name=stage_name, screenshot_dir=Path(screenshot_dir),
                         protect=tuple(protect))


def run_demo_viewer(options) -> int:
    """``bumpkit demo`` in the viewer (``options``: :func:`demo_viewer_options`)."""
    require_display()
    return run_viewer(options)
