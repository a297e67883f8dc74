"""What the viewer tests share: ggsample09's scene, viewer apps on the shared context, and
an X server for the window tests (Xvfb on a free display number, one per test module)."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

from bumpkit.render import ggsample09_scene


@pytest.fixture(scope="module")
def scene():
    """ggsample09's scene, made once per module."""
    return ggsample09_scene()


@pytest.fixture
def make_app(ctx):
    """``make_app(**options)``: a ViewerApp of ``ViewerOptions(**options)`` on the shared
    context (made current first: an in-process render may have made its own current),
    released after the test."""
    from bumpkit.viewer.app import ViewerApp, ViewerOptions

    apps = []

    def make(**options):
        ctx.__enter__()
        app = ViewerApp(ctx, ViewerOptions(**options))
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.release()


@pytest.fixture(scope="module")
def xvfb_display():
    """``:N`` of a running Xvfb; the tests that need it skip where Xvfb is not installed
    (Debian/Ubuntu: ``apt install xvfb``; CI installs it)."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt install xvfb); the window tests need an X server")
    read_end, write_end = os.pipe()
    # -displayfd: Xvfb picks a free display number itself and writes it to the pipe
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x800x24", "-nolisten", "tcp", "-noreset"],
        pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_end)
    try:
        with os.fdopen(read_end) as pipe:
            number = pipe.readline().strip()
        if not number:
            server.kill()
            message = server.communicate(timeout=10)[1].decode(errors="replace").strip().splitlines()
            pytest.fail(f"Xvfb did not start: {message[-1] if message else 'no message'}")
        yield f":{number}"
    finally:
        if server.poll() is None:
            server.terminate()
            try:
                server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                server.kill()
