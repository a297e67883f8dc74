"""The playground's status line speaks the page's language: every text its glTF flow and
its URL's checks can show (playground.js, query.js, library.js, gltf_*.js) comes from the translated texts of site.json (the msgids of
bumpkit/web/playground_status.py), and what every other page script says (draw.js, data.js, png_read.js, ...:
bumpkit/web/page_errors.py) too: none is written in a script; and in headless Chromium
with ?lang=ja a dropped file the page cannot draw, and a drawn one, are told in Japanese,
the importer's own reason in the importer's words."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from bumpkit.i18n import placeholders, said, speaking
from bumpkit.web.playground_labels import LABELS, SLOTTED
from bumpkit.web.playground_status import STATUS
from tests.i18n.test_render_japanese import english
from tests.web.test_playground_gltf import MODELS, _choose, _points, _wait

PAGES = Path(__file__).resolve().parents[2] / "src" / "bumpkit" / "web" / "pages"
FLOW = ["playground.js", "query.js", "library.js", *sorted(p.name for p in PAGES.glob("gltf_*.js"))]
"""The playground's scripts that write its status line: the page, its URL's checks, and the
glTF flow's."""

PROSE = re.compile(r"[A-Za-z]{2,}[,;:]? [A-Za-z]{2,}|[a-z]{2,}[,;:]? \x01|\x01 [a-z]{2,}")
"""Words of a sentence: two words in a row, or a word beside a value (``${n} triangles``)."""
GLTF_NAMED = re.compile(r"\b(?:animation|channel|skin|light|mesh|primitive|node|accessor|mode|material|texture|image|sampler"
                        r"|buffer|bufferView|target) \x01|\(sparse\)|#define")
"""glTF's own name of an object and its number (``mesh ${m}``, ``node ${n}``), as the
importer's messages name them (what a message's ``{where}`` is made of), and GLSL's."""


def prose(text: str) -> bool:
    from bumpkit.mesh.gltf import DEFAULT_MATERIAL_NAME

    return PROSE.search(GLTF_NAMED.sub(" ", text.replace(DEFAULT_MATERIAL_NAME, " "))) is not None


def literals(source: str) -> list[tuple[int, str]]:
    """(line, text) of each string and template literal of a JS source (comments and regular
    expressions skipped); a template's ``${...}`` is \\x01 in its text, its own literals come too."""
    found: list[tuple[int, str]] = []
    regex_before = set("(,=:[!&|?{};+-*%<>~^")

    def end_of_quote(i: int, quote: str) -> int:
        j = i + 1
        while source[j] != quote:
            j += 2 if source[j] == "\\" else 1
        return j

    def code(i: int, field: bool) -> int:
        depth, prev = 0, ";"
        while i < len(source):
            c = source[i]
            if source.startswith("//", i):
                i = source.find("\n", i) if "\n" in source[i:] else len(source)
            elif source.startswith("/*", i):
                i = source.index("*/", i) + 2
            elif c == "/" and prev in regex_before:  # a regular expression
                j, in_class = i + 1, False
                while in_class or source[j] != "/":
                    in_class = (in_class or source[j] == "[") and source[j] != "]"
                    j += 2 if source[j] == "\\" else 1
                i, prev = j + 1, "x"
            elif c in "'\"":
                j = end_of_quote(i, c)
                found.append((source.count("\n", 0, i) + 1, source[i + 1:j]))
                i, prev = j + 1, "x"
            elif c == "`":
                i, prev = template(i + 1), "x"
            else:
                if field and c in "{}":
                    if c == "}" and depth == 0:
                        return i + 1
                    depth += 1 if c == "{" else -1
                prev = c if not c.isspace() else prev
                i += 1
        return i

    def template(i: int) -> int:
        start, text = i, []
        while source[i] != "`":
            if source[i] == "\\":
                text.append(source[i:i + 2])
                i += 2
            elif source.startswith("${", i):
                text.append("\x01")
                i = code(i + 2, True)
            else:
                text.append(source[i])
                i += 1
        found.append((source.count("\n", 0, start) + 1, "".join(text)))
        return i + 1

    code(0, False)
    return found


NOT_SHOWN = {
    ("draw.js", "#version 300 es"): "GLSL source of the alpha-to-one pass (a stand-in for fixed-function state)",
    ("homework_es.js", "int bumpkit_rounds"): "GLSL the loop guard writes into the student's translated shader",
    ("homework_es.js", "#define main"): "GLSL the loop guard writes into the student's translated shader",
    ("homework_es.js", "#undef main"): "GLSL the loop guard writes into the student's translated shader",
    ("homework_es.js", "void main()"): "GLSL the loop guard writes into the student's translated shader",
    ("homework_es.js", "uniform \x01"): "an initialiser refused in glsl_es.uniform_defaults' own words (a test holds the "
                                         "two equal); the page shows its translated LABELS['initialiser'] instead",
    ("homework.js", "\\`out "): "GLSL quoted as the student wrote it (a declaration), inside a translated sentence",
    ("homework.js", "bumpkit: \x01"): "the tab's title: the name bumpkit and the page's translated title",
    ("bake.js", "bumpkit: \x01"): "the tab's title: the name bumpkit and the page's translated title",
    ("bake.js", "bumpkit bake normal"): "the command line the page shows (a command, the same in every language)",
}
"""What a page script may write that reads like a sentence and is never shown to a reader
as one: (file, the literal's start) -> why. Everything else a page shows comes from the
catalogue, said by key."""


def _not_shown(name: str, text: str) -> bool:
    return any(name == file and text.startswith(start) for file, start in NOT_SHOWN)


def test_no_page_script_writes_a_sentence_of_its_own():
    """What any page of the site shows (a status line, an error, a note, a download's name)
    is said by key (words.js say()) in the page's language, never written in a script."""
    written = [f"{path.name}:{line}: {text!r}" for path in sorted(PAGES.glob("*.js"))
               for line, text in literals(path.read_text()) if prose(text) and not _not_shown(path.name, text)]
    assert written == []


def test_what_may_be_written_is_in_the_scripts():
    """Each allowance of :data:`NOT_SHOWN` still matches a literal (none outlives its reason)."""
    for file, start in NOT_SHOWN:
        assert any(text.startswith(start) for _, text in literals((PAGES / file).read_text())), (file, start)


def test_the_finder_finds_a_sentence_in_a_script():
    source = "throw new Error(`${name}: not a valid GLB file`); // not this\nconst re = /it's/; say('x', { n: `${a} triangles` });"
    found = [text for _, text in literals(source) if prose(text)]
    assert found == ["\x01: not a valid GLB file", "\x01 triangles"]
    assert not prose("mesh '\x01' primitive \x01") and not prose("\x01: \x01: HTTP \x01")


def said_keys(names) -> set[str]:
    """The keys the page scripts ``names`` ask say() for."""
    lines = [line for name in names for line in (PAGES / name).read_text().splitlines() if "say(" in line]
    found = {key for line in lines for key in re.findall(r"\bsay\('(\w+)'", line)}
    return found | {key for line in lines for pair in re.findall(r"\? '(\w+)' : '(\w+)'", line) for key in pair}  # say(c ? 'a' : 'b')


def test_every_key_a_script_says_is_a_text_of_the_site_and_every_text_is_said():
    from bumpkit.web.bake_texts import BAKE_LABELS, BAKE_STATUS
    from bumpkit.web.page_errors import PAGE_ERRORS

    said = said_keys(p.name for p in PAGES.glob("*.js"))
    assert said - set(STATUS) - set(PAGE_ERRORS) - set(BAKE_STATUS) - set(BAKE_LABELS) == set()
    assert (set(STATUS) | set(PAGE_ERRORS) | set(BAKE_STATUS)) - said == set()
    assert set(STATUS) - said_keys(FLOW) == set()  # the status line's texts are the playground's
    # the bake page's words are its own and the shared scripts'
    assert said_keys(p.name for p in PAGES.glob("bake*.js")) - set(BAKE_STATUS) - set(BAKE_LABELS) - set(PAGE_ERRORS) == set()
    # each page's words one table, no key in two of its parts: the playground's, the bake page's
    for parts in ([STATUS, {**LABELS, **SLOTTED}, PAGE_ERRORS], [BAKE_STATUS, BAKE_LABELS, PAGE_ERRORS]):
        assert sum(map(len, parts)) == len(set().union(*parts))


def test_every_label_and_note_of_the_bake_page_is_a_text_of_its_own():
    from bumpkit.web.bake_texts import BAKE_HTML, BAKE_LABELS

    page = (PAGES / "bake.html").read_text()
    assert set(re.findall(r'data-label="(\w+)"', page)) == set(BAKE_LABELS)
    assert set(re.findall(r'data-html="(\w+)"', page)) == set(BAKE_HTML)


def test_the_site_carries_each_status_text_in_every_language_with_its_slots(site):
    import json

    page = (site.folder / "playground.html").read_text()
    texts = json.loads(re.search(r'id="bumpkit-site">(.*?)</script>', page, re.DOTALL).group(1))["texts"]
    from bumpkit.web.page_errors import PAGE_ERRORS

    for language, words in texts.items():
        for key, msgid in {**STATUS, **PAGE_ERRORS}.items():
            assert set(re.findall("\x01(\\w+)\x01", words[key])) == placeholders(msgid), (language, key)
    assert texts["en"]["glb_length"] == "its header says \x01length\x01 bytes, the file has \x01size\x01"
    assert texts["ja"]["glb_length"] == "ヘッダでは \x01length\x01 バイトですが、ファイルは \x01size\x01 バイトです"


def _native(path: Path) -> str:
    """What bumpkit's importer says of the file in Japanese, without the file's name."""
    from bumpkit.errors import InputError
    from bumpkit.mesh.load import load_model

    with pytest.raises(InputError) as caught:
        load_model(path)
    with speaking("ja"):
        return said(caught.value).split(": ", 1)[1]


def test_a_dropped_file_is_told_in_japanese_with_lang_ja(browser, tmp_path):
    """Files the page cannot draw (a cut GLB, a .gltf without its .bin, one requiring an
    extension the page does not read, points)
    each give one Japanese line naming the file; points in the importer's Japanese words;
    then a .gltf with its .bin is drawn, its line Japanese too."""
    from tests.web.frames import page_frame

    _, first, _ = page_frame(browser, "lang=ja&preset=ggsample09-bump&size=160x120")
    assert "bumpkitFrame" in first
    line = browser.evaluate("document.getElementById('status').textContent")  # the preset's frame
    assert re.fullmatch(r"ggsample09-bump（ggsample09-bump）160x120 t=[\d.]+: 1 フレーム [\d.]+ ms です"
                        r"（最初のフレームはページを開いてから \d+ ms で描きました）", line), line
    bad = tmp_path / "bad.glb"
    bad.write_bytes((MODELS / "OrientationTest/OrientationTest.glb").read_bytes()[:100])
    points = _points(tmp_path)
    box = MODELS / "Box"
    unread = tmp_path / "unread.gltf"
    unread.write_text(json.dumps({**json.loads((box / "Box.gltf").read_text()),
                                  "extensionsRequired": ["EXT_lights_image_based"]}), encoding="utf-8")
    cases = (([bad], "bad.glb: 正しい GLB ファイルではありません: ヘッダでは "),
             ([box / "Box.gltf"], "Box.gltf: Box0.bin を参照していますが、一緒にドロップされていません"),
             ([unread, box / "Box0.bin"], "unread.gltf: glTF の拡張 EXT_lights_image_based が必要です"),
             ([points], "points.gltf: " + _native(points)))
    for files, start in cases:
        browser.evaluate("delete document.documentElement.dataset.bumpkitError")
        _choose(browser, files)
        line = _wait(browser, lambda d: "bumpkitError" in d, f"no error for {files}")["bumpkitError"]
        assert line.startswith(start) and "\n" not in line, line
        assert english(line, [f.name for f in files]) == [], line
        assert browser.evaluate("document.getElementById('status').textContent") == line
    _choose(browser, [box / "Box.gltf", box / "Box0.bin"])
    _wait(browser, lambda d: d.get("bumpkitModel") == "Box.gltf", "no frame of the files")
    line = browser.evaluate("document.getElementById('status').textContent")
    assert re.fullmatch(r"Box\.gltf: メッシュ 1 個、三角形 12 個、160x120、1 フレーム [\d.]+ ms です", line), line
    assert browser.problems() == []


def test_a_refused_option_of_the_url_is_told_in_japanese_with_lang_ja(browser):
    """The URL's checks (query.js, library.js) in the page's language: a bad size, time and
    set=, an unknown preset and stage; English with no lang=."""
    from tests.web.frames import page_frame

    for query, start in (("size=nope", "size=nope: WxH の形で"), ("time=-1", "time=-1: 0 以上の有限の数"),
                         ("set=kshi", "set=kshi: name:value の形で"), ("preset=nope", "preset=nope: ありません。"),
                         ("stage=nope", "stage=nope: ありません。")):
        _, data, _ = page_frame(browser, f"lang=ja&{query}&size=160x120" if "size" not in query else f"lang=ja&{query}")
        line = data.get("bumpkitError", "")
        assert line.startswith(start) and english(line, [query]) == [], line
    _, data, _ = page_frame(browser, "size=nope")
    assert data["bumpkitError"] == "size=nope: must be WxH, both sides 1..4096"
