"""The student's guide shows what ``homework check`` prints: its sample outputs and its hint
table are generated, and a page whose text is not what the check prints now is stale."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from bumpkit.docs_build.sections import headings
from bumpkit.docs_build.student import (
    BLOCKS, END, PAGE, START, example_hints, generated_blocks, hint_table, same_but_numbers, stale_guide, with_blocks,
)
from bumpkit.errors import InputError
from bumpkit.homework.check import NAMED_MISTAKES

DOCS = Path(__file__).resolve().parents[2] / "docs"


@pytest.fixture(scope="module")
def fresh(gl_context):
    """The parts as the generator writes them now (runs `bumpkit homework check` three times;
    ``gl_context``: skipped, or failed, as every OpenGL test is where there is none)."""
    return generated_blocks()


def test_the_committed_guide_shows_what_check_prints(fresh):
    stale = stale_guide(DOCS, fresh)
    assert stale == [], "out of date (run python -m bumpkit.docs_build and commit):\n" + "\n".join(stale)


def test_the_outputs_are_the_checks_own(fresh):
    """The shipped shader fails with the flat hint; the answer passes on every phase."""
    from bumpkit.homework.hints import MISTAKES

    flat = next(m for m in MISTAKES if m.name == "flat").hint("rgba8")
    shipped = fresh["check-shipped"].splitlines()
    assert shipped[:2] == ["```console", "$ bumpkit homework check"] and f"hint: {flat.text(1)}" in shipped
    assert "(more with --hint 2)" in shipped
    levels = fresh["check-shipped-hint-3"].splitlines()
    assert [line for line in levels if line.startswith("hint")] == flat.lines(3)
    answer = fresh["check-answer"]
    assert answer.count("inf        0/255     0.000%  ok") == 4 and "\nPASS: " in answer


def test_a_stale_guide_is_found(fresh, tmp_path):
    docs = tmp_path / "docs"
    (docs / PAGE).parent.mkdir(parents=True)
    shutil.copyfile(DOCS / PAGE, docs / PAGE)
    assert stale_guide(docs, fresh) == []
    page = docs / PAGE
    text = page.read_text(encoding="utf-8")
    flat_hint = next(line for line in fresh["check-shipped"].splitlines() if line.startswith("hint: "))
    page.write_text(text.replace(flat_hint, "hint: the normal map is not used"), encoding="utf-8")
    assert stale_guide(docs, fresh) == [f"{page} (the generated check-shipped)", f"{page} (the generated check-shipped-hint-3)"]
    row = next(line for line in fresh["hint-table"].splitlines() if line.startswith("| `color-as-normal`"))
    page.write_text(text.replace(row + "\n", ""), encoding="utf-8")
    assert stale_guide(docs, fresh) == [f"{page} (the generated hint-table)"]
    page.write_text(with_blocks(text, {"check-answer": "```console\n$ bumpkit homework check\nPASS\n```"}), encoding="utf-8")
    assert stale_guide(docs, fresh) == [f"{page} (the generated check-answer)"]
    page.write_text(text.replace(END.format(name="hint-table"), ""), encoding="utf-8")
    with pytest.raises(InputError, match="hint-table"):
        stale_guide(docs, fresh)


def test_numbers_may_differ_in_their_last_digit_only():
    assert same_but_numbers("  0.0000      32.16      138/255   11.676%", "  0.0000      32.17      138/255   11.680%")
    assert not same_but_numbers("  0.0000      32.16      138/255", "  0.0000      35.16      138/255")
    assert not same_but_numbers("32.16 dB", "32.16 dB off")
    assert not same_but_numbers("at most 8x", "at most 9x")


def test_with_blocks_replaces_only_between_the_markers():
    page = f"before\n{START.format(name='a')}\nold\n{END.format(name='a')}\nafter\n"
    assert with_blocks(page, {"a": "new"}) == f"before\n{START.format(name='a')}\nnew\n{END.format(name='a')}\nafter\n"
    with pytest.raises(InputError):
        with_blocks("no markers", {"a": "new"})


def test_the_hint_table_has_every_hint_at_every_level():
    table = hint_table().splitlines()
    rows = [[cell.strip() for cell in line.strip("|").split(" | ")] for line in table[2:]]
    assert [row[0].split()[0] for row in rows] == [f"`{name}`" for name in NAMED_MISTAKES] + ["(not"]
    hints = dict(example_hints())
    for row in rows:
        label = row[0]
        assert row[1:] == [hints[label].text(level).replace("|", "\\|") for level in (1, 2, 3)]
    assert "402x" in rows[0][1]


def test_the_guide_documents_the_hint_levels_and_keeps_its_markers():
    text = (DOCS / PAGE).read_text(encoding="utf-8")
    assert "How much a hint says" in [h.text for h in headings(text)]
    assert "`--hint 1|2|3`" in text and "`--hint 2`" in text and "`--hint 3`" in text
    for name in BLOCKS:
        assert text.count(START.format(name=name)) == text.count(END.format(name=name)) == 1
