"""Every command's ``--help`` in Japanese (BUMPKIT_LANG=ja): each help text of the command
tree (read from the parser itself, so a new option is covered as it comes) is a message
with a translation, and no help page shows an English sentence of the catalogue."""

from __future__ import annotations

import argparse
import re

import pytest

from bumpkit import i18n
from bumpkit.cli import build_parser, command_parsers, main
from bumpkit.i18n.help import help_lines


def help_texts(parser: argparse.ArgumentParser) -> list[str]:
    """The msgids of ``parser``'s help page: its description and epilog (the lines of one
    with line breaks), each option's help, each subcommand's summary, each heading."""
    texts = [parser.description, parser.epilog]
    texts += [group.title for group in parser._action_groups] + [group.description for group in parser._action_groups]
    for action in parser._actions:
        if action.help != argparse.SUPPRESS:
            texts.append(action.help)
        if isinstance(action, argparse._SubParsersAction):
            texts += [choice.help for choice in action._choices_actions]
    found = []
    for text in texts:
        if not text:
            continue
        text = text.msgid if isinstance(text, i18n.Text) else text
        found += help_lines(text) if "\n" in text else [text]
    return found


@pytest.fixture(scope="module")
def tree():
    return list(command_parsers(build_parser()))


@pytest.fixture(scope="module")
def japanese():
    return i18n.messages("ja")


@pytest.fixture
def ja(monkeypatch):
    monkeypatch.setenv(i18n.ENV, "ja")
    i18n.use(None)
    yield
    i18n.use(None)


def test_every_help_text_of_every_command_is_a_translated_message(tree, japanese):
    untranslated = sorted({f"bumpkit {' '.join(words)}: {text!r}" for words, parser in tree
                           for text in help_texts(parser) if not japanese.get(text)})
    assert untranslated == []
    assert len({text for _, parser in tree for text in help_texts(parser)}) > 150


def _help(words, capsys) -> str:
    capsys.readouterr()
    with pytest.raises(SystemExit) as stop:
        main([*words, "--help"])
    assert stop.value.code == 0
    return capsys.readouterr().out


def _sentence_parts(msgid: str) -> list[str]:
    """The parts of ``msgid`` between its fields (``{file}``, ``%(default)s``), spaces
    made single: what a help page shows of it verbatim."""
    return [" ".join(part.split()) for part in re.split(r"\{\w+\}|%\(\w+\)s|%%", msgid) if part.strip()]


def test_no_help_page_shows_an_english_sentence_of_the_catalogue(tree, japanese, ja, capsys):
    """Every command's --help under ja: no part of a msgid (between its fields) of two
    English words or more (a sentence, not a word such as ``output`` that an option's name
    also has) that its translation does not keep (code such as ``max_hint =``) is on the page."""
    english = {part for msgid, text in japanese.items() for part in _sentence_parts(msgid)
               if len(re.findall(r"[A-Za-z]{2,}", part)) >= 2 and part not in " ".join(text.split())}
    leaks = []
    for words, _ in tree:
        page = " ".join(_help(words, capsys).split())
        leaks += [f"bumpkit {' '.join(words)} --help: {part!r}" for part in english if part in page]
    assert leaks == []
    assert len(tree) > 15 and len(english) > 300


def _option_help(words, flag) -> str:
    parser = dict(command_parsers(build_parser(list(words))))[words]
    action = parser._option_string_actions[flag]
    return action.help.msgid if isinstance(action.help, i18n.Text) else action.help


@pytest.mark.parametrize("words, flag", [(("bake", "normal"), "--y"), (("render",), "--technique"),
                                         (("render",), "--mesh"), (("homework", "check"), "--vert")])
def test_a_command_help_is_japanese(words, flag, ja, capsys, japanese):
    """The option's help as the catalogue translates it, the usage line's word and
    argparse's headings in Japanese; the page wraps Japanese anywhere, so spaces are
    taken out before comparing."""
    page = _help(words, capsys)
    msgid = _option_help(words, flag)
    wanted = japanese[msgid]
    assert wanted != msgid
    flat = re.sub(r"\s+", "", page)
    first = re.split(r"%\(\w+\)s|\{\w+\}", wanted)[0]
    assert re.sub(r"\s+", "", first) in flat
    assert page.startswith(japanese["usage: "]) and japanese["options"] + ":" in page
    assert "usage:" not in page and "show this help message" not in page


@pytest.mark.parametrize("argv, msgid, fields", [
    (["--many"], "argument {argument}: give it one value or more", {"argument": "--many"}),
    (["--pair", "1"], "argument {argument}: give it {count} values", {"argument": "--pair", "count": "2"}),
    (["--one"], "argument {argument}: give it a value", {"argument": "--one"}),
    (["--level", "x"], "argument {argument}: {value} is not a whole number", {"argument": "--level", "value": "'x'"}),
    (["--kind", "x"], "argument {argument}: {value} is not one of the choices ({choices})",
     {"argument": "--kind", "value": "'x'", "choices": "'a', 'b'"}),
])
def test_argparses_own_errors_are_told_in_japanese(argv, msgid, fields, ja, japanese):
    """argparse's own words (Python's gettext domain has no Japanese): each error it says,
    as it says it, becomes the catalogue's message with the same values."""
    from bumpkit.i18n.help import translated_error

    parser = argparse.ArgumentParser(exit_on_error=False)
    parser.add_argument("--many", nargs="+")
    parser.add_argument("--pair", nargs=2)
    parser.add_argument("--one")
    parser.add_argument("--level", type=int)
    parser.add_argument("--kind", choices=("a", "b"))
    with pytest.raises(argparse.ArgumentError) as raised:
        parser.parse_args(argv)
    assert translated_error(str(raised.value)) == japanese[msgid].format(**fields) != str(raised.value)


@pytest.mark.parametrize("flag", ["--list-presets", "--list-techniques"])
def test_the_listings_are_japanese(flag, ja, capsys, japanese):
    """Each preset's description and each technique's title, as the catalogue translates it."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    capsys.readouterr()
    assert main(["render", flag]) == 0
    lines = capsys.readouterr().out.splitlines()
    said = [p.description for p in PRESETS.values()] if flag == "--list-presets" else [t.title for t in CATALOGUE.values()]
    assert len(lines) == len(said) and all(line.endswith(japanese[text]) for line, text in zip(lines, said))
