"""The X server fixture of the window tests, for the GLX tests here (one source)."""

from tests.viewer.conftest import xvfb_display  # noqa: F401
