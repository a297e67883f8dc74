"""The Japanese catalogue: complete, not fuzzy, the same placeholders, compiled, shipped,
exportable; and written as the lecture writes (its terms, です/ます, code kept)."""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

import pytest

from bumpkit.i18n import catalogues

import babel  # noqa: F401,E402 - a dev dependency (pyproject): the catalogues are kept with it

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def template():
    return catalogues.extract()


@pytest.fixture(scope="module")
def japanese():
    return catalogues.read_po("ja")


def test_every_message_has_a_japanese_translation_that_fits(template):
    assert catalogues.problems("ja") == []
    assert len(template) > 150  # every hint, verdict, error and help line of homework mode


def test_the_check_finds_missing_fuzzy_stale_and_misplaced(template, japanese):
    from babel.messages.catalog import Catalog

    broken = Catalog(locale="ja")
    ids = [m.id for m in template if m.id]
    for msgid in ids[3:]:
        broken.add(msgid, japanese.get(msgid).string)
    broken.add(ids[1], "訳", flags=["fuzzy"])
    broken.add(ids[2], "{ratio} {extra}")  # FAIL: your shader takes {ratio} ... at most {limit}x
    broken.add("a msgid no source has", "古い")
    found = catalogues.catalog_problems(template, broken, "x.po")
    assert found == [f"x.po: {ids[0][:60]!r}: not translated", f"x.po: {ids[1][:60]!r}: fuzzy",
                     f"x.po: {ids[2][:60]!r}: placeholders ['extra', 'ratio'] where the msgid has ['limit', 'ratio']",
                     "x.po: 'a msgid no source has': no source has it (run update)"]


def test_the_tables_of_messages_are_extracted(template):
    """Messages kept as data (the mistakes, the places on the sphere) are msgids too."""
    from bumpkit.homework.grade import RESULT_LABELS
    from bumpkit.homework.hints import MISTAKES, NOTHING_DRAWN

    wanted = [text for m in MISTAKES for text in (m.look, m.step, m.fix)]
    wanted += [str(level) for level in NOTHING_DRAWN.levels] + list(RESULT_LABELS.values())
    assert [text for text in wanted if template.get(text) is None] == []


def test_the_compiled_catalogue_is_shipped_in_the_wheel():
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["bumpkit"]
    package = ROOT / "src" / "bumpkit"
    shipped = {p for pattern in patterns for p in package.glob(pattern)}
    mo = set(package.rglob("*.mo"))
    assert mo == {catalogues.po_path("ja").with_suffix(".mo")} and mo <= shipped


def test_the_catalogue_exports_as_json_for_the_web_page(japanese):
    """From the shipped .mo (no Babel needed at run time): every translation of the .po."""
    from bumpkit.i18n import messages

    data = json.loads(catalogues.as_json("ja"))
    assert data == {m.id: m.string for m in japanese if m.id} == messages("ja")
    assert data["hint 2"] == "ヒント 2" and messages("en") == {}


def test_the_command_says_its_usage_in_one_line(capsys):
    assert catalogues.main(["json", "fr"]) == 2
    assert capsys.readouterr().err == "json 'fr': no catalogue (choose ja)\n"
    assert catalogues.main([]) == 2
    assert capsys.readouterr().err.count("\n") == 1


# --- written as the lecture writes ----------------------------------------------------------

def _messages(japanese):
    return [(m.id, m.string) for m in japanese if m.id]


def test_the_lectures_terms_are_used(japanese):
    """Where a msgid names a term of the glossary (src/bumpkit/i18n/glossary.toml), its
    translation says the lecture's word for it."""
    from bumpkit.i18n.glossary import missing_terms, terms

    wrong = [(term.japanese, msgid[:50]) for msgid, text in _messages(japanese) for term in missing_terms(msgid, text)]
    assert wrong == []
    assert len({t.japanese for msgid, _ in _messages(japanese) for t in terms() if t.named_in(msgid)}) >= 10


def test_code_numbers_and_file_names_are_kept_as_they_are(japanese):
    """Every `quoted` span, GLSL expression, number and file name of a msgid is in its translation
    (English's plural in brackets, extension(s), is no call: a language without plurals drops it)."""
    kept = re.compile(r"`[^`]+`|\b[\w.]+\.(?:vert|frag|tga|png|csv|html|toml)\b|\d+(?:\.\d+)?"
                      r"|\w+\((?!e?s\))[^()]*(?:\([^()]*\))?[^()]*\)(?:\.\w+)?|--[a-z-]+")
    lost = [(msgid[:50], piece) for msgid, text in _messages(japanese) for piece in kept.findall(msgid)
            if piece not in text]
    assert lost == []


POLITE_END = re.compile(r"(?:です|ます|ません|ました|でした|ください|\})(?:（[^）]*）)?。$")
"""A sentence ends in です/ます (or in a placeholder that is a sentence of its own), a note in
brackets after it allowed."""


def _sentences(text: str) -> list[str]:
    """The sentences of ``text`` that end in 。 outside brackets."""
    found, depth, start = [], 0, 0
    for i, c in enumerate(text):
        depth += c in "（(" 
        depth -= c in "）)"
        if c == "。" and depth == 0:
            found.append(text[start:i + 1].strip())
            start = i + 1
    return found


def test_sentences_are_polite_form(japanese):
    """です/ます, as a teaching assistant writes to students: no plain or command forms. Option
    help (any text of a ``--help`` page or of ``--list-presets``/``--list-techniques``, and commands/,
    i18n/help.py) and the playground's panel labels (web/playground_labels.py)
    may name a thing without a verb, as help pages and forms do; what a check, a hint or an
    error says ends every sentence politely."""
    plain = re.compile(r"である|だ。|だ$|せよ|しなさい|すること。")
    assert [text for _, text in _messages(japanese) if plain.search(text)] == []
    from bumpkit.cli import build_parser, command_parsers
    from tests.i18n.test_help_japanese import help_texts

    from bumpkit.techniques import CATALOGUE, PRESETS

    help_pages = {text for _, parser in command_parsers(build_parser()) for text in help_texts(parser)}
    help_pages |= {p.description for p in PRESETS.values()} | {t.title for t in CATALOGUE.values()}  # --list-*
    feedback = [m.string for m in japanese if m.id and m.id not in help_pages and not all(
        where.startswith(("commands/", "i18n/", "web/playground_labels.py")) for where, _ in m.locations)]
    sentences = [s for text in feedback for s in _sentences(text) if not s.startswith("例:")]
    assert len(sentences) > 40
    assert [s for s in sentences if not POLITE_END.search(s)] == []
    # a message's last sentence, with no 。 (a hint line) and before a trailing ": code" part
    # (the thresholds' clause goes inside a verdict's brackets: a noun phrase by design)
    clauses = _clauses()
    tails = [_last_clause(m.string) for m in japanese if m.string in feedback and len(m.id.split()) >= 8
             and not m.id.startswith("PSNR >= ") and m.id not in clauses]
    assert [t for t in tails if t and not re.search(r"(?:です|ます|ません|ました|でした|ください)", t)] == []


def _clauses() -> set[str]:
    """The msgids that are a clause of another message, not a sentence: what would need
    the memory (``check_memory(path, need, WHAT)``, the subject of the budget's refusal)."""
    import ast

    found = set()
    for path in catalogues.source_files():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "check_memory" and len(node.args) == 3):
                for inner in ast.walk(node.args[2]):
                    if isinstance(inner, ast.Constant) and isinstance(inner.value, str):
                        found.add(inner.value)
    return found


def _last_clause(text: str) -> str:
    """The words after the last 。, the GLSL or the file a hint ends with (``: {decode}``) left out."""
    tail = text[text.rfind("。") + 1:].strip()
    tail = re.sub(r":\s*(?:\{\w+\}|[^\u3000-\u9fff\uff00-\uffef]*)$", "", tail)
    return tail if re.search(r"[\u3040-\u30ff\u4e00-\u9fff]", tail) else ""


def test_no_message_hides_inside_an_f_string():
    """gettext's extraction does not look into an f-string's fields: a ``tr("...")`` there
    is never in the catalogue, so it stays English in every language. None may be."""
    import ast

    hidden = []
    for path in catalogues.source_files():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, ast.JoinedStr):
                continue
            for inner in ast.walk(node):
                if (isinstance(inner, ast.Call) and isinstance(inner.func, ast.Name) and inner.func.id in catalogues.KEYWORDS
                        and inner.args and isinstance(inner.args[0], ast.Constant)):
                    hidden.append(f"{path.relative_to(catalogues.PACKAGE)}:{inner.lineno}: {inner.args[0].value!r}")
    assert hidden == []
