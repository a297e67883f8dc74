"""The site's pages in Firefox (Gecko over WebDriver BiDi, bumpkit.web.bidi) and WebKit
(Safari's engine, WebKitGTK's MiniBrowser over WebDriver classic, bumpkit.web.webdriver),
WebGL2 on Mesa's llvmpipe in both: the pages use only standard WebGL2, so the Chromium
checks of tests/web hold in the other engines too. One site, one browser of each kind in
turn: a preset of every technique family and of each kind of GL state at >= 40 dB against
``bumpkit render``, the homework flow (the shipped shader's hint, the answer, a syntax
error's line, an endless loop stopped) and bake page round trips within 1/255 of ``bumpkit
bake normal``, with nothing logged as an error (Firefox: and no request failed; WebKit's
WebDriver shows no console, so there the pages' own error attributes are what is seen)."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from bumpkit.homework.starter import template_text
from bumpkit.maps.kernels import METHODS
from bumpkit.techniques import CATALOGUE, PRESETS
from bumpkit.web.blobs import read_json
from bumpkit.web.homework_page import HOMEWORK_DATA
from tests.browser import crawl
from tests.web import test_bake_page as bake
from tests.web import test_homework_page as homework
from tests.web.conftest import OTHER_BROWSERS, other_browser_on, skip_unless_runs
from tests.web.frames import page_frame
from tests.web.test_bake_page import inputs  # noqa: F401 - the bake tests' images, a fixture here too
from tests.web.test_homework_page import native  # noqa: F401 - the native check, a fixture here too
from tests.web.test_site import MIN_PSNR


def _first_of_each_family() -> list[str]:
    first: dict[str, str] = {}
    for name, preset in PRESETS.items():
        first.setdefault(CATALOGUE[preset.technique].family, name)
    return list(first.values())


FAMILY_PRESETS = _first_of_each_family()
"""The first preset of each technique family."""

GL_STATE_PRESETS = ["cutout-a2c", "alpha-blend", "normal-map-float", "flames", "pom-shadows", "displacement-vertex"]
"""Presets whose GL state the family's first does not have: multisampled alpha to coverage,
blending, a float normal map, a flipbook at a time, a loop with self-shadowing, a dense
displaced mesh."""


SIZE = (320, 240)
"""Smaller than test_site's 640x480: these browsers draw on Mesa's llvmpipe, the rasteriser of
``bumpkit render`` here, so the silhouette and minification differences that make small
frames score low against SwiftShader do not arise (these score 79 dB and more)."""


def native_frame(renderer, preset: str) -> np.ndarray:
    from bumpkit import scenes

    renderer.resize(SIZE)
    return np.asarray(scenes.build(preset=preset).render(renderer))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    from bumpkit.web.site_writer import write_site

    folder = tmp_path_factory.mktemp("other-site") / "site"
    presets = list(dict.fromkeys(FAMILY_PRESETS + GL_STATE_PRESETS + ["ggsample09-bump", "normal-map"]))
    report = write_site(folder, presets=presets)
    submissions = folder / "submissions"  # what the homework deep link loads, as in test_homework_page
    submissions.mkdir()
    (submissions / "ggsample09.vert").write_text(template_text("ggsample09.vert"), encoding="utf-8")
    (submissions / "starter.frag").write_text(template_text("ggsample09.frag"), encoding="utf-8")
    return report


@pytest.fixture(scope="module", params=OTHER_BROWSERS)
def engine(request):
    skip_unless_runs(request.param)  # before the site is written
    with other_browser_on(request.param, request.getfixturevalue("site").folder) as browser:
        yield browser


def test_a_preset_of_every_family_matches_bumpkit_render(engine, site, renderer):
    assert {CATALOGUE[PRESETS[name].technique].family for name in FAMILY_PRESETS} == {e.family for e in CATALOGUE.values()}
    scores, failures = {}, []
    for name in dict.fromkeys(FAMILY_PRESETS + GL_STATE_PRESETS):
        assert name in site.drawn, site.not_drawn.get(name)
        picture, data, problems = page_frame(engine, f"preset={name}&size={SIZE[0]}x{SIZE[1]}")
        if picture is None or problems:
            failures.append(f"{name}: {data.get('bumpkitError')} {problems}")
            continue
        scores[name] = psnr(picture, native_frame(renderer, name))
        if scores[name] < MIN_PSNR:
            failures.append(f"{name}: {scores[name]:.2f} dB")
    print(engine.kind, "PSNR (dB):", json.dumps({k: round(v, 2) for k, v in scores.items()}))
    assert not failures, "; ".join(failures)


GLTF_FRAMES = {"RiggedSimple/RiggedSimple.glb": "&time=1.6",  # the animation sampled, posed in the vertex stage
               "NormalTangentTest/NormalTangentTest.glb": "",  # MikkTSpace tangents made by the page
               "TextureCoordinateTest/glTF-KTX2/TextureCoordinateTest.glb": "",  # a KTX2 texture, transcoded
               "lit.glb": "", "layers.glb": ""}  # KHR_lights_punctual; the material extension layers
"""glTF files the playground draws in each engine (``model=URL``), with the query's rest."""


def test_the_playground_draws_gltf_files_as_bumpkit_render(engine, site, renderer):
    """A skinned file posed at a time, made tangents, a KTX2 texture, file lights and the extension layers
    (tests/web/test_playground_gltf.py's files) against ``bumpkit render --mesh``, as Chromium draws them."""
    import shutil

    from bumpkit import scenes
    from tests.web import test_playground_gltf as gltf

    models = site.folder / "models"
    if not models.exists():
        shutil.copytree(gltf.MODELS, models)
    made = {"lit.glb": gltf._lit_sphere(site.folder), "layers.glb": gltf._layered_spheres(site.folder)}
    renderer.resize(SIZE)
    scores, failures = {}, []
    for name, rest in GLTF_FRAMES.items():
        path = made.get(name, gltf.MODELS / name)
        url = name if name in made else f"models/{name}"
        picture, data, problems = page_frame(engine, f"model={url}&size={SIZE[0]}x{SIZE[1]}{rest}")
        if picture is None or problems:
            failures.append(f"{name}: {data.get('bumpkitError')} {problems}")
            continue
        seconds = float(rest.split("=")[1]) if rest else None
        want = scenes.build(mesh=str(path), aspect=SIZE[0] / SIZE[1], seconds=seconds).render(renderer)
        scores[name] = psnr(picture, np.asarray(want))
        if scores[name] < MIN_PSNR:
            failures.append(f"{name}: {scores[name]:.2f} dB")
    print(engine.kind, "glTF PSNR (dB):", json.dumps({k: round(v, 2) for k, v in scores.items()}))
    assert not failures, "; ".join(failures)


@pytest.fixture(scope="module")
def homework_page(engine):
    engine.visit(engine.base + "homework.html?vert=submissions/ggsample09.vert&frag=submissions/starter.frag", settle=0)
    return engine, engine.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))


def test_homework_the_shipped_shader_fails_with_the_checks_level_1_hint(homework_page, native):  # noqa: F811
    homework.test_the_shipped_shader_fails_with_the_checks_level_1_hint(homework_page, native)


def test_homework_the_answer_passes(homework_page):
    homework.test_the_answer_passes_and_draws_the_references_frames(homework_page)


def test_homework_a_syntax_error_names_the_students_file_and_line(homework_page):
    homework.test_a_syntax_error_names_the_students_file_and_line(homework_page)


def test_homework_an_endless_loop_is_stopped_and_the_page_recovers(homework_page):
    homework.test_an_endless_loop_is_stopped_and_the_page_recovers(homework_page)


@pytest.mark.parametrize("name", ["loop-30", "loop-2000"])
def test_homework_the_pages_speed_verdict_is_the_checks(homework_page, native, name):  # noqa: F811
    """The check's speed verdict (a loop of 30 rounds passes, one of 2000 is too slow, as
    natively). Firefox names its renderer, llvmpipe, the check's: the page judges whole frames
    there, as the check does; WebKit names none ("Apple GPU"), so there the ratio is less the
    base, as on any other renderer."""
    engine, _ = homework_page
    seconds = homework.speed_verdict_is_the_checks(homework_page, native, name)
    named = "llvmpipe" in seconds["renderer"].lower()
    assert named is (type(engine).__name__ == "FirefoxBrowser"), seconds["renderer"]


@pytest.fixture(scope="module")
def bake_page(engine):
    engine.visit(engine.base + "bake.html", settle=0)
    assert engine.wait_for_attribute(("bumpkitReady",)).get("bumpkitReady") == "1", engine.problems()
    engine.current = None
    yield engine
    assert engine.problems() == []


BAKES = [("noise", bake.slope_flags(m, "down" if i % 2 else "up", i in (1, 2))) for i, m in enumerate(METHODS)] + [
    ("terrain", ["--bits", "16", "--strength", "400"]), ("bmp", ["--method", "scharr"]),
    ("rgba", ["--alpha", "keep"]), ("photo", ["--blur", "2", "--invert-height"])]
"""Every method (each Y convention and border among them) and the decoders: 16-bit PNG,
the browser's own (BMP), alpha, a blur."""


def test_the_bake_page_equals_bake_normal(bake_page, inputs, tmp_path):  # noqa: F811
    worst = {}
    for name, flags in BAKES:
        browser_map, _ = bake.page_bake(bake_page, inputs[name], flags)
        worst[f"{name} {' '.join(flags)}"] = bake._difference(browser_map, bake.command_bake(inputs[name], flags, tmp_path))
    print(bake_page.kind, "bake, largest difference (levels):", max(worst.values()), "over", len(worst), "bakes")
    assert all(d <= 1 for d in worst.values()), worst
    assert bake_page.evaluate("document.documentElement.dataset.bumpkitPreviewOf") is not None  # the lit preview drew


# --- a browser without WebGL2 ----------------------------------------------------------------

WHAT_TO_DO = "turn on hardware acceleration or use a current"
"""What every page tells a reader whose browser has no WebGL2 (then: browser, or the browsers named)."""


@pytest.fixture(scope="module")
def no_webgl(request):
    """WebKit with WebGL turned off (MiniBrowser --enable-webgl=false): no WebGL2 on the page
    nor in a worker (Chromium's --disable-3d-apis leaves a worker's OffscreenCanvas its WebGL2)."""
    skip_unless_runs("webkit")  # before the site is written
    with other_browser_on("webkit", request.getfixturevalue("site").folder, webgl=False) as webkit:
        yield webkit


def test_every_page_says_what_to_do_without_webgl2(no_webgl, site):
    words = read_json(site.folder, HOMEWORK_DATA)["texts"]["labels"]
    no_webgl.visit(no_webgl.base + "index.html", settle=0)
    assert WHAT_TO_DO in no_webgl.evaluate("document.querySelector('main').textContent.replace(/\\s+/g, ' ')")

    no_webgl.visit(no_webgl.base + "playground.html?preset=normal-map&size=64x48", settle=0)
    playground = no_webgl.wait_for_attribute(("bumpkitFrame", "bumpkitError"))
    assert playground.get("bumpkitError") == words["en"]["no_webgl2"], playground
    assert no_webgl.evaluate("document.getElementById('status').textContent") == words["en"]["no_webgl2"]

    for lang in words:
        no_webgl.visit(no_webgl.base + f"homework.html?lang={lang}&vert=submissions/ggsample09.vert"
                       "&frag=submissions/starter.frag", settle=0)
        homework_page = no_webgl.wait_for_attribute(("bumpkitVerdict",))
        assert (homework_page["bumpkitVerdict"], homework_page.get("bumpkitError")) == ("error", words[lang]["no_webgl2"])
        assert words[lang]["no_webgl2"] in no_webgl.evaluate("document.getElementById('verdict').textContent")

    no_webgl.visit(no_webgl.base + "bake.html", settle=0)  # bakes all the same: the lit preview says why it is missing
    assert no_webgl.wait_for_attribute(("bumpkitReady",)).get("bumpkitReady") == "1"
    note = "document.getElementById('preview-note').textContent"
    for _ in range(100):  # the preview finds out about WebGL2 after the page is ready to bake
        if no_webgl.evaluate(note) == words["en"]["no_webgl2"]:
            break
        time.sleep(0.1)
    assert no_webgl.evaluate(note) == words["en"]["no_webgl2"]
    assert WHAT_TO_DO in words["en"]["no_webgl2"]


# --- what a person would notice --------------------------------------------------------------

SEEN = {"firefox": ("console.error: something broke", "uncaught exception: Error: uncaught",
                    "network error: 404 {base}missing.js", "image not loaded: {base}missing.png"),
        "webkit": ("image not loaded: {base}missing.png",)}
"""What each engine's driver reports of a broken page: WebKit's WebDriver shows no console
and no network, so there only what the page itself shows (and its error attributes) is seen."""


def test_the_driver_reports_what_a_person_would_notice(engine, site):
    broken = site.folder / "broken-page.html"
    broken.write_text('<!DOCTYPE html><html><head><title>broken</title><link rel="icon" href="data:,"></head><body>'
                      '<img src="missing.png"><script src="missing.js"></script>'
                      '<script>console.error("something broke"); throw new Error("uncaught");</script></body></html>',
                      encoding="utf-8")
    try:
        problems = engine.visit(engine.base + broken.name).problems
    finally:
        broken.unlink()
    for expected in SEEN[engine.kind]:
        assert expected.format(base=engine.base) in problems, (expected, problems)


def test_no_page_logs_an_error_or_fails_a_request(engine):
    """The index and every page it leads to, and the links between them (tests/browser.crawl)."""
    reports, problems = crawl(engine, [engine.base + "index.html"], within=engine.base)
    assert {engine.base + page for page in ("index.html", "homework.html", "bake.html")} <= set(reports)
    assert problems == []


def test_a_load_cut_short_by_leaving_the_page_is_not_a_problem():
    """Firefox reports the requests a navigation cancels (NS_BINDING_ABORTED): leaving a page
    while its worker loads is not a failure a person would notice; a refused request is."""
    from bumpkit.web.bidi import ABORTED, _event_problems

    def fetch_error(text):
        return {"method": "network.fetchError", "params": {"errorText": text, "request": {"url": "http://h/w.js"}}}

    assert _event_problems(fetch_error(ABORTED)) == []
    assert _event_problems(fetch_error("NS_ERROR_CONNECTION_REFUSED")) == [
        "network error: NS_ERROR_CONNECTION_REFUSED http://h/w.js"]
