"""The site ``bumpkit web`` writes and one headless Chromium on it, shared by the web
tests (writing the site takes seconds, starting a browser too)."""

from __future__ import annotations

import contextlib
import os

import pytest


@pytest.fixture(scope="session")
def site(tmp_path_factory):
    from bumpkit.web.site_writer import write_site

    return write_site(tmp_path_factory.mktemp("site") / "site")


@contextlib.contextmanager
def browser_on(folder):
    """One headless Chromium with WebGL2 on ``folder`` served on 127.0.0.1 (its URL is
    ``.base``); the test is skipped where no browser can run."""
    from tests.browser import Browser, StaticServer, environment_problem, find_chromium

    problem = environment_problem()
    if problem:
        pytest.skip(problem)
    with StaticServer(folder) as server, Browser(find_chromium(), webgl=True, timeout=60) as chromium:
        chromium.base = server.url
        yield chromium


OTHER_BROWSERS = ("firefox", "webkit")
"""The engines beside Chromium the pages are checked in: Gecko over WebDriver BiDi
(bumpkit.web.bidi), WebKit over WebDriver classic (bumpkit.web.webdriver)."""


def skip_unless_runs(kind: str) -> None:
    """Skip the test where the browser of ``kind`` cannot run here; fail it under CI
    (.ci/run installs both: a skip there would hide a missing engine)."""
    from bumpkit.web import bidi, webdriver

    problem = bidi.firefox_problem() if kind == "firefox" else webdriver.webkit_problem()
    if problem and os.environ.get("CI") and not os.environ.get("BUMPKIT_NO_BROWSER"):
        pytest.fail(f"{kind}: {problem}")
    if problem:
        pytest.skip(problem)


@contextlib.contextmanager
def other_browser_on(kind: str, folder, *, webgl: bool = True):
    """One browser of ``kind`` (:data:`OTHER_BROWSERS`) on ``folder`` served on 127.0.0.1 (its
    URL is ``.base``, its kind ``.kind``); the test is skipped where that browser cannot run (:func:`skip_unless_runs`)."""
    from bumpkit.web import bidi, webdriver
    from tests.browser import StaticServer

    skip_unless_runs(kind)
    opened = (bidi.FirefoxBrowser(bidi.find_firefox(), webgl=webgl, timeout=60) if kind == "firefox"
              else webdriver.WebKitBrowser(webgl=webgl, timeout=60))
    with StaticServer(folder) as server, opened as browser:
        browser.base, browser.kind = server.url, kind
        yield browser


@pytest.fixture(scope="session")
def browser(site):
    with browser_on(site.folder) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def own_site(site, tmp_path_factory):
    """The site copied for one test module, whose tests write model files beside its pages (same origin)."""
    import shutil

    out = tmp_path_factory.mktemp("own") / "site"
    shutil.copytree(site.folder, out)
    return out


@pytest.fixture(scope="module")
def own_page(own_site):
    """One headless Chromium on the module's :func:`own_site`."""
    with browser_on(own_site) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def module_renderer(request):
    """One :class:`~bumpkit.render.Renderer` per test module at the module's ``SIZE``."""
    from bumpkit.render import Renderer

    with Renderer(size=request.module.SIZE) as r:
        yield r
