"""Choosing the language (bumpkit.i18n): the variables' order, --lang, the teacher's
file, one-line errors, Text across processes, cell widths, and the cost of importing it."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

import pytest

from bumpkit import i18n
from bumpkit.i18n import LanguageError, Text, cell_width, choose, from_environment, pad, shown, tr


@pytest.fixture(autouse=True)
def english_after(monkeypatch):
    """Every test starts and ends with no language chosen and no BUMPKIT_LANG (use() sets it
    behind monkeypatch's back: it is put back by hand)."""
    before = os.environ.get(i18n.ENV)
    for name in (i18n.ENV, "LC_ALL", "LC_MESSAGES", "LANG"):
        monkeypatch.delenv(name, raising=False)
    i18n.use(None)
    yield
    i18n.use(None)
    os.environ.pop(i18n.ENV, None)
    if before is not None:
        os.environ[i18n.ENV] = before


@pytest.mark.parametrize("environ, expected", [
    ({}, "en"),
    ({"LANG": "ja_JP.UTF-8"}, "ja"),
    ({"LANG": "ja_JP.eucJP@euro"}, "ja"),
    ({"LANG": "C.UTF-8"}, "en"),
    ({"LANG": "fr_FR.UTF-8"}, "en"),  # a locale bumpkit has no messages for: English, as gettext does
    ({"LC_MESSAGES": "ja_JP.UTF-8", "LANG": "en_US.UTF-8"}, "ja"),
    ({"LC_ALL": "en_GB.UTF-8", "LC_MESSAGES": "ja_JP.UTF-8"}, "en"),  # LC_ALL first
    ({"BUMPKIT_LANG": "ja", "LC_ALL": "en_US.UTF-8"}, "ja"),  # BUMPKIT_LANG before every locale variable
    ({"BUMPKIT_LANG": "EN", "LANG": "ja_JP.UTF-8"}, "en"),
])
def test_the_environment_decides_in_order(environ, expected):
    assert from_environment(environ) == expected


def test_a_bad_bumpkit_lang_is_one_line_naming_the_choices():
    with pytest.raises(LanguageError) as info:
        from_environment({"BUMPKIT_LANG": "fr"})
    assert str(info.value) == "BUMPKIT_LANG='fr': unknown language (choose en or ja)"


def test_lang_beats_the_environment_and_the_teachers_file_beats_only_the_locale():
    assert choose("en", "ja", {"BUMPKIT_LANG": "ja"}) == "en"
    assert choose(None, "ja", {"BUMPKIT_LANG": "en"}) == "en"
    assert choose(None, "ja", {"LANG": "en_US.UTF-8"}) == "ja"
    assert choose(None, None, {"LANG": "ja_JP.UTF-8"}) == "ja"
    with pytest.raises(LanguageError, match=r"^--lang 'de': unknown language \(choose en or ja\)$"):
        choose("de", None, {})


def test_use_speaks_the_language_and_hands_it_to_child_processes():
    assert tr("hint 2") == "hint 2"
    i18n.use("ja")
    assert tr("hint 2") == "ヒント 2"
    assert os.environ[i18n.ENV] == "ja"
    child = subprocess.run([sys.executable, "-c", "from bumpkit.i18n import tr; print(tr('hint 2'))"],
                           capture_output=True, text=True, check=True, env=os.environ)
    assert child.stdout.strip() == "ヒント 2"


def test_a_text_is_english_until_shown_and_keeps_its_fields_across_a_pickle():
    where = Text("{shade}, mostly {place} of the sphere", shade=Text("they are darker than the answer"),
                 place=Text("at the top"))
    assert where == "they are darker than the answer, mostly at the top of the sphere"
    copy = pickle.loads(pickle.dumps(where))
    assert copy == where and copy.msgid == where.msgid
    i18n.use("ja")
    assert shown(copy) == "主に球の上部で、答えより暗くなっています"
    assert str(copy) == where  # str() stays English: only shown() translates
    assert shown("not a message") == "not a message"


def test_cell_widths_count_wide_characters_twice():
    assert cell_width("phase t") == 7
    assert cell_width("位相 t") == 6
    assert cell_width("（エラー 1 件）") == 15
    assert pad("最大誤差", 10, ">") == "  最大誤差" and pad("ok", 4) == "ok  "


def test_importing_i18n_reads_no_catalogue_and_imports_no_gettext():
    code = ("import sys; import bumpkit.i18n as i; "
            "print(sorted(m for m in ('gettext', 'babel', 'unicodedata') if m in sys.modules), bool(i._catalogues))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[] False"


def test_wrap_breaks_japanese_between_characters_but_not_before_punctuation():
    import textwrap

    from bumpkit.i18n import wrap

    text = "学生のシェーダと bumpkit の答えを 4 つの位相で描き、位相ごとに PSNR、最大誤差、不一致の画素の割合を表示します。"
    for width in (10, 21, 33):
        lines = wrap(text, width)
        assert "".join(lines).replace(" ", "") == text.replace(" ", "")
        assert all(cell_width(line) <= width for line in lines)
        assert not any(line[0] in "、。" for line in lines)
    english_text = "the relief on the land is lit from the wrong side from north to south"
    assert wrap(english_text, 20) == textwrap.wrap(english_text, 20)


def test_speaking_puts_the_language_back():
    i18n.use("en")
    os.environ.pop(i18n.ENV)
    with i18n.speaking("ja") as language:
        assert language == "ja" and tr("hint 2") == "ヒント 2" and os.environ[i18n.ENV] == "ja"
    assert tr("hint 2") == "hint 2" and i18n.ENV not in os.environ
    with i18n.speaking(None) as language:
        assert language == "en"
