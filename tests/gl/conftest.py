"""The X server fixture of the window tests (one source), and every preset drawn once on the
session's context for the tests that compare another context's pictures with it."""

import pytest

from tests.viewer.conftest import xvfb_display  # noqa: F401


@pytest.fixture(scope="session")
def every_preset_here(gl_context, session_renderer):
    """{preset: picture} at :data:`tests.gl.every_preset.SIZE` on the session's context."""
    from tests.gl.every_preset import render_every_preset

    gl_context.__enter__()
    try:
        return render_every_preset(session_renderer)
    finally:
        session_renderer.resize((160, 120))
