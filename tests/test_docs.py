"""The documentation in docs/: citations resolve, anchors agree, examples run, the site
builds strictly and a real browser finds nothing broken in it (docs/about.md#how-the-pages-are-tested)."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bumpkit.docs_build.sections import headings, lecture_sections, section_numbers, slugify
from tests.doc_examples import Skip, bumpkit_shim, claims, code_blocks, indented_blocks, recipe_problems, run_page, runnable

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.rglob("*.md"))
JAPANESE = DOCS / "ja"
ENGLISH_PAGES = [p for p in PAGES if JAPANESE not in p.parents]
"""docs/ja/'s pages have their English pages' blocks (tests/docs_build/test_japanese.py), which run here."""

# --- citations ---------------------------------------------------------------------------

CITED_IN = [ROOT / "src", ROOT / "tests", ROOT / "README.md"]
TEXT_SUFFIXES = {".py", ".glsl", ".frag", ".vert", ".json", ".md", ".toml", ".txt"}
SKIPPED_DIRS = {"__pycache__", "data"}
# modules whose Markdown names are data (paths they write), not citations
NOT_CITATIONS = {ROOT / "src" / "bumpkit" / "docs_build", ROOT / "tests" / "docs_build", Path(__file__),
                 # third-party files as their packages ship them (a manifest naming their own READMEs)
                 ROOT / "src" / "bumpkit" / "web" / "vendor"}
MENTION = re.compile(r"(?<![\w./-])([\w./-]*[\w-]\.md)(#[\w-]+)?(?![\w])")


def _cited_files():
    for base in CITED_IN:
        candidates = [base] if base.is_file() else sorted(base.rglob("*"))
        for path in candidates:
            if (not path.is_file() or path.suffix not in TEXT_SUFFIXES or SKIPPED_DIRS & set(path.parts)
                    or any(part.endswith(".egg-info") for part in path.parts)
                    or any(path == skip or skip in path.parents for skip in NOT_CITATIONS)):
                continue
            yield path


def _mentions():
    """(file, line number, path named, anchor or None) for every ``*.md`` a file names."""
    for path in _cited_files():
        for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), start=1):
            for m in MENTION.finditer(line):
                yield path, number, m.group(1), (m.group(2) or "")[1:] or None


def test_citations_name_sections_of_these_docs():
    """Every ``docs/...md#anchor`` cited in src/, tests/ and the README is a page here with
    that heading; any other ``*.md`` named is a file of the repository (README.md)."""
    cited, problems = 0, []
    for path, number, target, anchor in _mentions():
        where = f"{path.relative_to(ROOT)}:{number}"
        file = ROOT / target
        if not target.startswith("docs/"):
            if not file.is_file() or "/" in target and ".." in target.split("/"):
                problems.append(f"{where}: {target} is not a file of this repository (cite a section of docs/)")
            continue
        cited += 1
        if not file.is_file():
            problems.append(f"{where}: {target} does not exist")
        elif anchor is not None and anchor not in {h.anchor for h in headings(file.read_text(encoding="utf-8"))}:
            problems.append(f"{where}: {target} has no heading with the anchor #{anchor}")
    assert not problems, "\n".join(problems)
    assert cited >= 60  # the comments of src/ and tests/ cite the lecture pages throughout


def test_the_citation_check_catches_what_it_should(tmp_path):
    """The pattern finds the citations it must judge (a check that sees nothing passes anything)."""
    line = ("see docs/lecture/05-bump-mapping.md#55-normal-maps, ``docs/conventions.md`` and techniques.md §5; "
            "../shared/docs/ggsample09-conventions.md too")
    found = [(m.group(1), m.group(2)) for m in MENTION.finditer(line)]
    assert found == [("docs/lecture/05-bump-mapping.md", "#55-normal-maps"), ("docs/conventions.md", None),
                     ("techniques.md", None), ("../shared/docs/ggsample09-conventions.md", None)]


def test_catalogue_sections_are_lecture_sections():
    """Every section the catalogue names (techniques and preset descriptions) has its lecture page."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    sections = lecture_sections(DOCS)
    assert set(sections) >= {str(n) for n in range(1, 11)} | {f"5.{n}" for n in range(1, 8)}
    named = [(t.name, n) for t in CATALOGUE.values() for n in section_numbers(t.section)]
    named += [(p.name, n) for p in PRESETS.values() for n in section_numbers(p.description)]
    assert len(named) > len(CATALOGUE)
    assert [(name, n) for name, n in named if n not in sections] == []


# --- anchors -----------------------------------------------------------------------------


def github_slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation but '-' and '_' dropped, each
    space a '-' (letters of any script are kept)."""
    text = re.sub(r"`([^`]*)`", r"\1", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(DOCS)))
def test_anchors_are_the_same_on_github_and_on_the_site(page):
    """A citation must work on GitHub (the Markdown source) and on the built site, so
    every heading's anchor must come out the same under both rules, once per page."""
    found = headings(page.read_text(encoding="utf-8"))
    assert found, "a page without headings"
    assert [h.text for h in found if slugify(h.text) != github_slug(h.text)] == []
    anchors = [h.anchor for h in found]
    assert sorted(a for a in set(anchors) if anchors.count(a) > 1) == []  # a repeated heading gets a suffix


def test_slugify_is_mkdocs_rule():
    """Where MkDocs is installed, the slug function mkdocs.yml gives the toc extension agrees
    on every heading, the Japanese ones too."""
    slugs = pytest.importorskip("pymdownx.slugs", reason="pymdown-extensions is not installed (the docs extra)")
    assert "slugify: !!python/object/apply:pymdownx.slugs.slugify {kwds: {case: lower}}" in (
        ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    site_slug = slugs.slugify(case="lower")
    texts = [h.text for page in PAGES for h in headings(page.read_text(encoding="utf-8"))]
    assert len(texts) > 100 and any(not t.isascii() for t in texts)
    assert [t for t in texts if "`" not in t and slugify(t) != site_slug(t, "-")] == []


# --- examples ---------------------------------------------------------------------------

EXAMPLE_PAGES = [p for p in ENGLISH_PAGES + [ROOT / "README.md"]
                 if runnable(p.read_text(encoding="utf-8")) or claims(p.read_text(encoding="utf-8"))]


@pytest.mark.parametrize("page", EXAMPLE_PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_examples_run(page, tmp_path, gl_context):
    """Every ``python`` and ``sh`` block of the page, in order, in a fresh folder, and every
    claim the page makes about their results (tests/doc_claims.py), each checked."""
    env = bumpkit_shim(tmp_path / "bin", ROOT / "src")
    folder = tmp_path / "work"
    folder.mkdir()
    try:
        checked = run_page(page, folder, env)
    finally:
        gl_context.__enter__()  # the examples made contexts of their own; give the session's back
    assert [c.claim for c in checked] == claims(page.read_text(encoding="utf-8"))
    assert all(c.found for c in checked)  # each check says what it measured


def test_the_guides_have_examples():
    """The three guides are tutorials that run, not prose about running."""
    for name in ("student", "artist", "python"):
        assert len(runnable((DOCS / "guides" / f"{name}.md").read_text(encoding="utf-8"))) >= 3, name


# Blocks that look like recipes (or show a recipe's output) and do not run, each with why.
NOT_RUN = [
    Skip("about.md", "$ python -m bumpkit.docs_build          # or: scripts/run docs, which also builds the site",
         "rewrites the committed docs/ in place (minutes); tests/docs_build runs it with --check instead"),
    Skip("about.md", "$ scripts/run docs                 # generate, then mkdocs build --strict into site/",
         "the same, then MkDocs; test_site_builds_strictly runs mkdocs build --strict"),
    Skip("guides/student.md", "$ bumpkit homework check",
         "a check's output with its exit status 1 (the shipped shader, a compile error): generated from what check "
         "prints by docs_build.student, and tests/docs_build/test_student_guide.py fails when it is stale"),
    Skip("guides/student.md", "$ bumpkit homework check --hint 3",
         "the shipped shader's check at hint level 3: generated from what check prints by docs_build.student, and "
         "tests/docs_build/test_student_guide.py fails when it is stale"),
    Skip("guides/student.md", "BUMPKIT_LANG=ja bumpkit homework check --hint 2",
         "a check in the student's homework folder (exit 1 on the shipped shader); the same check in Japanese, "
         "every mistake at every hint level, runs in tests/homework/test_japanese.py"),
    Skip("reference/commands.md", "bumpkit demo [--output-dir DIR] [--size WxH] [--fps N]",
         "the synopsis of every command; its one line without options, `bumpkit info`, is a synopsis line too "
         "(tests/gl/test_context.py runs it)"),
    Skip("reference/homework.md", "bumpkit homework init hw && cd hw   # ggsample09.vert/.frag, color.tga, height.tga",
         "a summary of homework mode: `check --watch` runs until Ctrl-C, `check` of the shipped shader exits 1, "
         "`grade` needs a class's submissions; guides/student.md runs init, run and check"),
    Skip("reference/homework.md",
         'bumpkit homework grade "ggsample09-12345.zip" -o grades                    # Moodle: Download all submissions',
         "the reader's own class download, roster and rubric; tests/homework/test_class_grading.py grades a generated "
         "Moodle zip with a roster and a rubric, tests/homework/test_submissions.py reads each layout"),
    Skip("reference/meshes.md", "bumpkit render --mesh wall.glb --technique pom --height bricks_height.png",
         "wall.glb and bricks_height.png stand for the reader's own model and map; no such files here"),
    Skip("reference/benchmarks.md",
         "BUMPKIT_EGL_DEVICE=0 bumpkit bench          # pick the GPU by EGL device index on multi-GPU machines",
         "bench and atlas take minutes, and the variable only matters on a machine with several GPUs"),
]


def test_every_recipe_runs():
    """Every block of every page that a reader would type runs in test_examples_run, and a
    recipe's shown output is checked by a claim; the exceptions are NOT_RUN, each with a
    reason, and every one of them still names a block."""
    problems, used = [], set()
    for page in ENGLISH_PAGES + [ROOT / "README.md"]:
        name, text = page.relative_to(DOCS if DOCS in page.parents else ROOT).as_posix(), page.read_text(encoding="utf-8")
        problems += recipe_problems(name, text, NOT_RUN)
        used |= {s for s in NOT_RUN for b in code_blocks(text) + indented_blocks(text) if s.matches(name, b)}
    assert problems == []
    assert [s for s in NOT_RUN if s not in used] == []  # a skip whose block is gone goes too
    assert all(len(s.reason) > 40 for s in NOT_RUN)


def test_claims_name_checks_and_every_check_is_claimed():
    """A claim names a check that exists; a check no page claims is dead code."""
    from tests.doc_claims import CHECKS

    named = {c.check for page in EXAMPLE_PAGES for c in claims(page.read_text(encoding="utf-8"))}
    assert sorted(named - set(CHECKS)) == []
    assert sorted(set(CHECKS) - named) == []


# --- the built site -----------------------------------------------------------------------


def _mkdocs_problem() -> str | None:
    for module in ("mkdocs", "material"):
        if importlib.util.find_spec(module) is None:
            return f"{module} is not installed (pip install -e '.[docs]'; scripts/run installs it)"
    return None


@pytest.fixture(scope="module")
def built_site(tmp_path_factory):
    problem = _mkdocs_problem()
    if problem:
        pytest.skip(problem)
    site = tmp_path_factory.mktemp("site") / "site"
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--config-file", str(ROOT / "mkdocs.yml"),
                           "--site-dir", str(site)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"mkdocs build --strict failed:\n{done.stdout[-4000:]}\n{done.stderr[-4000:]}"
    # the browser site the docs embed: python -m bumpkit.docs_build writes it into docs/web/,
    # which is not committed, and MkDocs copies it; here it is written where the copy goes
    from bumpkit.docs_build.web_embed import FOLDER
    from bumpkit.web.site_writer import write_site

    write_site(site / FOLDER)
    return site


def test_site_builds_strictly(built_site):
    """No warning (a broken link, anchor or image fails --strict); every page is there."""
    built = {p.relative_to(built_site).as_posix() for p in built_site.rglob("index.html")}
    for page in PAGES:
        relative = page.relative_to(DOCS).with_suffix("")
        expected = "index.html" if relative.as_posix() == "index" else (
            (relative.parent if relative.name == "index" else relative) / "index.html").as_posix()
        assert expected in built, page
    assert (built_site / "images" / "presets" / "pom-shadows.png").is_file()


def _url(page: Path) -> str:
    """A page's folder on the site, relative to its root (``ja/lecture/05-bump-mapping/``)."""
    relative = page.relative_to(DOCS).with_suffix("")
    folder = relative.parent if relative.name == "index" else relative
    return "" if folder.as_posix() == "." else folder.as_posix() + "/"


def test_each_japanese_page_and_its_english_page_link_to_each_other(built_site):
    """The language switch of a Japanese page leads to its English page, and back; the
    Japanese pages say they are Japanese."""
    import os.path

    def switch(url: str) -> dict[str, str]:
        html = (built_site / url / "index.html").read_text(encoding="utf-8")
        links = dict(re.findall(r'<a href="([^"]*)" hreflang="([a-z]+)" class="md-select__link"', html))
        return {lang: os.path.normpath(os.path.join(url, href)) + "/" for href, lang in links.items()}

    pairs = [(_url(p), _url(p)[len("ja/"):]) for p in PAGES if JAPANESE in p.parents]
    assert len(pairs) >= 15
    for japanese, english in pairs:
        assert switch(japanese)["en"] == (english or "./"), japanese
        assert switch(english or ".")["ja"] == japanese, english
        assert '<html lang="ja"' in (built_site / japanese / "index.html").read_text(encoding="utf-8")


def test_site_and_atlas_in_a_real_browser(built_site, tmp_path):
    """Headless Chromium opens every page of the site and an atlas's index.html: no console
    error, no failed load, every image decoded, every internal link and anchor there."""
    from tests.browser import Browser, StaticServer, crawl, environment_problem, find_chromium

    problem = environment_problem()
    if problem:
        pytest.skip(problem)
    served = tmp_path / "served"
    served.mkdir()
    (served / "site").symlink_to(built_site, target_is_directory=True)
    atlas = served / "atlas"
    made = subprocess.run([sys.executable, "-m", "bumpkit", "atlas", "-o", str(atlas), "--quick", "--size", "96x72",
                           "--texels", "32", "--cost-size", "96x72", "--techniques", "normal-map,pom"],
                          capture_output=True, text=True, timeout=300)
    assert made.returncode == 0, made.stderr[-3000:]
    started = time.monotonic()
    with StaticServer(served) as server, Browser(find_chromium()) as browser:
        site, atlas_page = server.url + "site/", server.url + "atlas/index.html"
        # the Japanese site's English pages are the English site's in other chrome: they must
        # load, and are not opened twice
        translated = {site + _url(p) for p in PAGES if JAPANESE in p.parents}
        reports, problems = crawl(browser, [site, atlas_page], within=site,
                                  visit=lambda url: not url.startswith(site + "ja/") or url in translated)
        # without WebGL2 a technique page shows its preset's picture where the live view would be
        browser.visit(site + "techniques/pom/")
        stand_in = browser.evaluate("[!!document.querySelector('iframe.bumpkit-live'), "
                                    "document.querySelector('article img[src*=\"presets/pom-shadows\"]').naturalWidth]")
    assert not problems, "\n".join(problems)
    assert stand_in[0] is False and stand_in[1] > 0, stand_in
    assert len(reports) >= len(PAGES) + 1  # every page of the site, and the atlas
    assert reports[atlas_page].title == "bumpkit technique atlas"
    assert time.monotonic() - started < 2 * len(reports)  # 2 s a page: none takes long to load


LIVE_PAGES = ("playground/", "techniques/normal-map/", "techniques/uv-scroll/", "ja/techniques/pom/")
"""The docs pages whose live view a browser with WebGL2 draws in the test (the playground,
a technique's first preset, a technique no preset draws, a page of the Japanese site: a few
seconds each on SwiftShader); every technique page's frame is checked to lead to a frame
the site has."""

_LIVE = re.compile(r'src="([^"]*images/presets/[^"]+)"[^>]*>\s*</p>\s*<script>\(\(\) => \{ // the live view.*?'
                   r'frame\.src = root \+ "web/playground\.html\?([^"]+)"', re.S)


def test_every_technique_page_opens_with_a_live_view_of_the_site(built_site):
    """docs/techniques/NAME.md, in English and in the Japanese site: the preset's picture,
    which a browser with WebGL2 replaces by the playground's deep link to the first preset
    (or the technique on the planet), a frame the embedded site has; or the reason not."""
    import json
    from urllib.parse import parse_qs, urljoin, urlparse

    from bumpkit.docs_build.web_embed import live_target
    from bumpkit.techniques import CATALOGUE

    site = json.loads((built_site / "web" / "site.json").read_text(encoding="utf-8"))
    for name in CATALOGUE:
        query, other = live_target(name)
        for language in ("", "ja/"):
            url = f"http://docs/{language}techniques/{name}/"
            found = _LIVE.findall((built_site / f"{language}techniques" / name / "index.html").read_text(encoding="utf-8"))
            if query is None:
                assert found == [], url
                continue
            assert len(found) == 1, url
            picture, asked_for = found[0]
            picture_url = urljoin(url, picture)
            assert (built_site / urlparse(picture_url).path.lstrip("/")).is_file(), picture_url
            target = urlparse(picture_url[:picture_url.rindex("images/presets/")] + "web/playground.html?" + asked_for)
            assert target.netloc == "docs" and target.path == "/web/playground.html", (url, target)
            asked = {k: v[0] for k, v in parse_qs(target.query).items()}
            assert asked["preset"] in site["presets"]
            if "technique" in asked:
                assert asked["technique"] in site["techniques"] and "frame" in site["techniques"][asked["technique"]]
            else:
                assert site["presets"][asked["preset"]]["technique"] == name and other == asked["preset"]


def test_the_live_views_draw_in_a_browser_with_webgl2(built_site):
    """The playground page and a few technique pages in Chromium with WebGL2: the frame
    loads, the playground in it puts its picture into data-bumpkit-frame, nothing is
    logged as an error and nothing fails to load."""
    from tests.browser import Browser, StaticServer, environment_problem, find_chromium

    problem = environment_problem()
    if problem:
        pytest.skip(problem)
    inner = ("(() => { const f = document.querySelector('iframe.bumpkit-live');"
             " const d = f && f.contentDocument && f.contentDocument.documentElement;"
             " return d ? Object.assign({}, d.dataset) : {}; })()")
    with StaticServer(built_site) as server, Browser(find_chromium(), webgl=True, timeout=60) as browser:
        for page in LIVE_PAGES:
            report = browser.visit(server.url + page, settle=0)
            deadline = time.monotonic() + 30
            while not {"bumpkitFrame", "bumpkitError"} & set(data := browser.evaluate(inner)):
                assert time.monotonic() < deadline, f"{page}: the live view did not finish"
                time.sleep(0.05)
            assert "bumpkitError" not in data, f"{page}: {data['bumpkitError']}"
            assert data["bumpkitFrame"].startswith("data:image/png;base64,")
            assert report.problems + browser.problems() == [], page


def test_the_browser_check_sees_what_a_person_would(tmp_path):
    """A page with a console error, a thrown exception, a missing image, a link to a missing
    page and one to a missing anchor: the check reports each of them, and nothing on a
    clean page."""
    from tests.browser import Browser, StaticServer, crawl, environment_problem, find_chromium

    problem = environment_problem()
    if problem:
        pytest.skip(problem)
    site = tmp_path / "site"
    site.mkdir()
    png = (DOCS / "images" / "presets" / "ggsample09.png").read_bytes()
    (site / "ok.png").write_bytes(png)
    (site / "clean.html").write_text('<!DOCTYPE html><html><head><title>clean</title><link rel="icon" href="data:,">'
                                     '</head><body><h1 id="top">clean</h1><img src="ok.png"><a href="index.html#here">'
                                     'back</a></body></html>', encoding="utf-8")
    (site / "index.html").write_text(
        '<!DOCTYPE html><html><head><title>broken</title><link rel="icon" href="data:,"></head><body>'
        '<h1 id="here">broken</h1><img src="ok.png"><img src="missing.png">'
        '<a href="clean.html">fine</a><a href="clean.html#top">fine too</a>'
        '<a href="nowhere.html">a missing page</a><a href="clean.html#nothing">a missing anchor</a>'
        '<script>console.error("something broke"); throw new Error("uncaught");</script></body></html>',
        encoding="utf-8")
    with StaticServer(site) as server, Browser(find_chromium()) as browser:
        reports, problems = crawl(browser, [server.url + "index.html"], within=server.url)
    text = "\n".join(problems)
    assert set(reports) == {server.url + "index.html", server.url + "clean.html"}
    assert reports[server.url + "clean.html"].problems == []
    for expected in ("image not loaded: " + server.url + "missing.png", "console.error: something broke",
                     "uncaught exception: Error: uncaught", "link to " + server.url + "nowhere.html: does not load",
                     "link to " + server.url + "clean.html#nothing: no such anchor", "missing.png"):
        assert expected in text, expected
    assert "#top" not in text and "#here" not in text
