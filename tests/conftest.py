"""Shared fixtures: one headless EGL context per test session, checked for GL errors
before and after every test that uses it (moderngl's own test-suite does the same)."""

from __future__ import annotations

import os
import shutil
import tempfile

import pytest


def pytest_configure(config):
    # bumpkit.cache writes to the user's cache folder; a test session gets its own, so that
    # it computes what it checks and leaves nothing behind
    config._bumpkit_cache = tempfile.mkdtemp(prefix="bumpkit-test-cache-")
    os.environ["BUMPKIT_CACHE_DIR"] = config._bumpkit_cache


def pytest_unconfigure(config):
    folder = getattr(config, "_bumpkit_cache", None)
    if folder:
        shutil.rmtree(folder, ignore_errors=True)


@pytest.fixture(scope="session")
def gl_context():
    from bumpkit.errors import GLUnavailableError
    from bumpkit.gl import create_headless_context

    try:
        ctx = create_headless_context()
    except GLUnavailableError as err:
        if os.environ.get("BUMPKIT_ALLOW_NO_GL"):
            pytest.skip(str(err))
        pytest.fail(f"{err} (set BUMPKIT_ALLOW_NO_GL=1 to skip GL tests)", pytrace=False)
    yield ctx
    ctx.release()


@pytest.fixture
def ctx(gl_context):
    """The session context, with a GL-error check around the test."""
    from bumpkit.gl import check_gl_error

    # in-process CLI calls create contexts of their own, and the newest is current:
    # make the session context current again before using it
    gl_context.__enter__()
    check_gl_error(gl_context, "before the test")
    yield gl_context
    check_gl_error(gl_context, "after the test")


@pytest.fixture(scope="session")
def session_renderer(gl_context):
    from bumpkit.render import Renderer

    renderer = Renderer(gl_context, size=(160, 120))
    yield renderer
    renderer.release()


@pytest.fixture
def renderer(ctx, session_renderer):
    """The shared 160x120 renderer; tests may resize it, the next one gets 160x120 again."""
    session_renderer.resize((160, 120))
    return session_renderer


def pytest_collection_modifyitems(config, items):
    gl_fixtures = {"ctx", "gl_context", "renderer", "session_renderer"}
    for item in items:
        if gl_fixtures & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.gl)
