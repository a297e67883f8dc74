"""The site speaks Japanese wherever it speaks: every reason its data gives for what it does
not draw (site.json, the frames' and the library's files) is carried in every language
(``site.json``'s ``reasons``, bumpkit/web/page_texts.py), and in headless Chromium with
?lang=ja the index page, a not-drawn preset, the panel's note, draw.js's and data.js's
errors and the homework page's refusal of a file are the catalogue's Japanese."""

from __future__ import annotations

import gzip
import json
import re

from bumpkit.i18n import LANGUAGES, Text, speaking, tr, translate
from tests.i18n.test_render_japanese import english

OTHER_LANGUAGES = LANGUAGES[1:]


def _reasons(node, path=()):
    """(where, text) of every reason in a document of the site: each ``why`` and each value of
    a ``not_drawn`` table (preset, technique, stage) or of ``pairs_not_drawn`` (technique ->
    material -> why)."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key in ("texts", "reasons") and not path:  # the site's words, not its data
                continue
            if key == "why" and isinstance(value, str):
                yield (*path, key), value
            elif key in ("not_drawn", "techniques_not_drawn"):
                yield from (((*path, key, name), why) for name, why in value.items())
            elif key == "pairs_not_drawn":
                yield from (((*path, key, t, m), why) for t, materials in value.items() for m, why in materials.items())
            else:
                yield from _reasons(value, (*path, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from _reasons(value, (*path, index))


def _site_json(site) -> dict:
    return json.loads((site.folder / "site.json").read_text(encoding="utf-8"))


def test_every_reason_the_site_gives_is_carried_in_every_language(site):
    """site.json's, each frame's and each library part's reasons: each has its text in
    every other language, translated (no English word left but the names it quotes)."""
    index = _site_json(site)
    documents = {"site.json": index}
    for path in sorted([*site.folder.glob("frames/*.json.gz"), *site.folder.glob("library/*.json.gz")]):
        documents[path.relative_to(site.folder).as_posix()] = json.loads(gzip.decompress(path.read_bytes()))
    found = [(name, where, why) for name, doc in documents.items() for where, why in _reasons(doc)]
    assert {why for *_, why in found} >= {site.not_drawn["bump-vs-displacement"], "a data output (hit-uv, explain), not a picture"}
    for language in OTHER_LANGUAGES:
        said = index["reasons"][language]
        missing = [f"{name} {where}: {why}" for name, where, why in found if why not in said]
        assert missing == []
        assert [said[why] for *_, why in found if english(said[why], ["KiB"])] == []


def test_the_finder_of_reasons_finds_them_in_each_table():
    doc = {"not_drawn": {"a": "x"}, "library": {"pairs_not_drawn": {"t": {"m": "y"}}},
           "variants": {"c": {"o": {"why": "z"}}}, "draws": [{"samplers": {"why": "w"}}]}
    assert sorted(why for _, why in _reasons(doc)) == ["w", "x", "y", "z"]


def test_the_site_keeps_its_reasons_english_in_their_fields(site):
    """The English stays where tests and docs read it (site.json's ``not_drawn``), each
    reason a catalogue message: its Japanese is the catalogue's msgstr."""
    index = _site_json(site)
    why = site.not_drawn["bump-vs-displacement"]
    assert isinstance(why, Text) and index["not_drawn"]["bump-vs-displacement"] == str(why)
    assert index["reasons"]["ja"][str(why)] == translate(why.msgid, "ja") != str(why)


def _until(browser, expression: str, what: str, timeout: float = 30.0):
    """The value of ``expression`` in the page once it is truthy (a page's script that awaits
    its data), failing with ``what`` after ``timeout`` seconds."""
    import time

    deadline = time.monotonic() + timeout
    while not (value := browser.evaluate(expression)):
        assert time.monotonic() < deadline, what
        time.sleep(0.05)
    return value


def _visible_text(browser) -> str:
    return browser.evaluate("document.querySelector('main').innerText")


def test_the_index_page_speaks_japanese_with_lang_ja(site, browser):
    """?lang=ja shows the Japanese block only: its words the catalogue's, the not-drawn
    preset's reason its Japanese msgstr; no lang= shows English."""
    from bumpkit.web.index_page import WORDS

    browser.visit(browser.base + "index.html?lang=ja", settle=0)
    _until(browser, "document.documentElement.lang === 'ja'", "the index chose no language")
    row = browser.evaluate("[...document.querySelectorAll('[data-language=ja] tr')].map(r => r.innerText)"
                           ".find(t => t.split('\\t')[0] === 'bump-vs-displacement')")
    why = site.not_drawn["bump-vs-displacement"]
    assert row.split("\t")[1:] == [translate(WORDS["not_drawn"], "ja"), why.shown("ja")], row
    text = _visible_text(browser)
    assert translate(WORDS["title"], "ja") in browser.evaluate("document.title")
    assert str(why) not in text and translate(WORDS["techniques"], "ja") in text
    names = [*site.drawn, *site.not_drawn, *site.techniques, *site.techniques_not_drawn, "KiB", "NAME",
             "Chrome", "Edge", "Firefox", "Safari"]  # a command's placeholder, browsers' names
    left = {line: english(line, names, ["bumpkit homework check", "bumpkit bake normal", "GLSL ES 3.00", "OpenGL 4.1"]) for line in text.split("\n")}
    # the presets' descriptions are the catalogue of techniques' English (not yet translated)
    assert {line: words for line, words in left.items() if words and line.split("\t")[0] not in site.drawn} == {}
    assert browser.problems() == []
    browser.visit(browser.base + "index.html", settle=0)
    assert browser.evaluate("document.title") == WORDS["title"]
    assert str(why) in _visible_text(browser)


def test_a_not_drawn_preset_and_the_panels_note_are_japanese(site, browser):
    """The status line's refusal of a not-drawn preset and the panel's note on the technique
    the site does not draw, in the catalogue's Japanese."""
    from bumpkit.web.playground_labels import SLOTTED
    from bumpkit.web.playground_status import STATUS
    from tests.web.frames import page_frame

    why = site.not_drawn["bump-vs-displacement"]
    _, data, _ = page_frame(browser, "lang=ja&preset=bump-vs-displacement&size=64x48")
    with speaking("ja"):
        refusal = tr(STATUS["not_in_browser_option"], option="preset", value="bump-vs-displacement", why=why)
        note = tr(SLOTTED["not_in_browser"], name="displacement", why=site.techniques_not_drawn["displacement"])
    assert data.get("bumpkitError") == refusal
    picture, data, problems = page_frame(browser, "lang=ja&preset=displacement-vertex&size=64x48")
    assert picture is not None and not problems
    assert browser.evaluate("[...document.querySelectorAll('#controls .note')].map(n => n.textContent)") == [note]


def test_draw_and_data_say_their_errors_in_the_pages_language(browser):
    """A shader the browser does not compile and a file of the site that is not there, said
    by draw.js and data.js in the page's Japanese (the driver's log as it gives it)."""
    from bumpkit.web.page_errors import PAGE_ERRORS
    from tests.web.frames import page_frame

    page_frame(browser, "lang=ja&preset=ggsample09-bump&size=64x48")
    said = browser.evaluate("""(async () => {
        const draw = await import('./draw.js'), data = await import('./data.js');
        const gl = document.createElement('canvas').getContext('webgl2');
        const caught = async f => { try { await f(); return null; } catch (e) { return e.message; } };
        return [await caught(() => draw.program(gl, { vertex: 'nope', fragment: 'nope' })),
                await caught(() => data.fetchJSON('frames/nope.json.gz'))];
    })()""")
    with speaking("ja"):
        log = said[0].split(": ", 1)[1]
        assert said == [tr(PAGE_ERRORS["vertex_shader"], log=log), tr(PAGE_ERRORS["http"], file="frames/nope.json.gz", status=404)]
    assert log and english(said[1], ["frames", "nope"]) == []


def test_the_homework_page_refuses_an_empty_file_in_japanese(browser):
    """homework_es.js's refusal, with the words the homework page's own data brings."""
    from bumpkit.homework.starter import template_text
    from bumpkit.web.page_errors import PAGE_ERRORS
    from tests.web.test_homework_page import submit

    browser.visit(browser.base + "homework.html?lang=ja", settle=0)
    browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))  # its check of the shipped files
    assert browser.evaluate("document.documentElement.lang") == "ja"
    found = submit(browser, template_text("ggsample09.frag"), vert="\n")
    with speaking("ja"):
        assert found.get("bumpkitHint", "").endswith(f": {tr(PAGE_ERRORS['empty_source'])}"), found
    assert re.search(r"ggsample09\.vert:1: ", found["bumpkitHint"]), found


def test_the_bake_page_speaks_japanese_with_lang_ja(browser, tmp_path):
    """Its labels and notes the catalogue's Japanese, and a file it cannot read refused in
    Japanese: an interlaced PNG (png_read.js) and a file no browser decodes (bake.js)."""
    import numpy as np

    from bumpkit.web.bake_texts import BAKE_LABELS, BAKE_STATUS, SIXTEEN_BITS
    from bumpkit.web.page_errors import PAGE_ERRORS
    from tests.web.test_bake_page import _open_file, _write_pypng

    browser.visit(browser.base + "bake.html?lang=ja", settle=0)
    assert browser.wait_for_attribute(("bumpkitReady",)).get("bumpkitReady") == "1"
    assert browser.evaluate("document.getElementById('status').textContent") == translate(BAKE_LABELS["no_image"], "ja")
    assert translate(SIXTEEN_BITS, "ja") in browser.evaluate("document.getElementById('decoding').textContent")
    words = browser.evaluate("[...document.querySelectorAll('[data-label], [data-html]')].map(e => e.textContent).join(' ')")
    assert english(words, ["bumpkit bake normal", "JPEG", "WebP", "GIF", "BMP", "PNG", "RGB",
                                            "JavaScript", "float32", "x", "bumpkit"]) == []
    interlaced, notes = tmp_path / "interlaced.png", tmp_path / "notes.png"
    _write_pypng(interlaced, np.arange(35).reshape(5, 7), greyscale=True, bitdepth=8, interlace=True)
    notes.write_text("not an image", encoding="utf-8")
    with speaking("ja"):
        expected = {interlaced: f"interlaced.png: {tr(PAGE_ERRORS['png_interlaced'])}",
                    notes: tr(BAKE_STATUS["not_decoded"], name="notes.png")}
    for path, line in expected.items():
        assert _open_file(browser, path).get("bumpkitError") == line
