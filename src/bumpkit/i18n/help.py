"""argparse in the current language: ``--lang`` and a help formatter that translates.

A parser's help texts are made when the parser is built, before ``--lang`` is read; they
are kept as English (:class:`~bumpkit.i18n.Text` where they have fields) and translated
when the help is formatted, which happens after every option before ``--help`` has been
parsed. argparse's own words (``usage:``, ``options``, ``show this help message and
exit``) are msgids of bumpkit's catalogue too, looked up the same way.
"""

from __future__ import annotations

import argparse
import sys

from bumpkit.i18n import LANGUAGES, N_, LanguageError, Text, cell_width, check_language, translate, use, wrap

ARGPARSE_WORDS = (N_("usage: "), N_("options"), N_("positional arguments"), N_("show this help message and exit"),
                  N_("show program's version number and exit"),
                  N_("examples:"))
"""argparse's and bumpkit's words of every help page (argparse's own gettext domain has
no Japanese)."""


def _translated(text):
    if text is None:
        return None
    try:
        return text.shown() if isinstance(text, Text) else translate(text)
    except LanguageError:  # a bad BUMPKIT_LANG: the command itself says so, in one line
        return str(text)


class TranslatedHelpFormatter(argparse.HelpFormatter):
    """Help in the current language. A text with line breaks (the examples) keeps them;
    one without is wrapped to the terminal, as argparse's default does."""

    def _expand_help(self, action):
        return super()._expand_help(_with_help(action, _translated(action.help)))

    def _fill_text(self, text, width, indent):
        if "\n" in text:
            return "".join(indent + (_translated(line) if line in help_lines(text) else line) + "\n"
                           for line in text.splitlines()).rstrip("\n")
        return "\n".join(indent + line for line in wrap(_translated(text), width - len(indent)))

    def _split_lines(self, text, width):
        # argparse's textwrap counts characters and breaks only at spaces: Japanese has none
        return wrap(text, width)

    def start_section(self, heading):
        super().start_section(_translated(heading) if heading else heading)

    def add_usage(self, usage, actions, groups, prefix=None):
        super().add_usage(usage, actions, groups, _translated("usage: ") if prefix is None else prefix)

    def _format_usage(self, usage, actions, groups, prefix):
        text = super()._format_usage(usage, actions, groups, prefix)
        # argparse indents the usage's next lines by len(prefix): 使い方 takes two columns a character
        extra = cell_width(prefix or "") - len(prefix or "")
        return text.replace("\n ", "\n " + " " * extra) if extra > 0 else text


HELP_KEYWORDS = ("help", "description", "epilog")
"""The keywords of argparse's calls whose text is help: a string literal given to one is a
msgid, as a literal given to :func:`~bumpkit.i18n.tr` is (:func:`help_messages`)."""
GROUP_CALLS = ("add_argument_group",)
"""argparse's calls whose first argument is a help heading."""


def help_lines(text: str) -> list[str]:
    """The lines of a help text with line breaks (the examples) that are messages: each
    line that is not indented; an indented one (a command line, ``  bumpkit bake ...``)
    is shown as it is."""
    return [line for line in text.splitlines() if line.strip() and not line[0].isspace()]


def help_messages(tree) -> list[tuple[int, str]]:
    """(line, msgid) of every help text written as a string literal in a module's syntax
    tree (``help="..."``, ``description="..."``, ``add_argument_group("...")``): what
    :class:`TranslatedHelpFormatter` translates, so that a command's help needs no marks.
    A help built at run time (an f-string) is not found: it must be a :class:`Text`."""
    import ast

    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        texts = [k.value for k in node.keywords if k.arg in HELP_KEYWORDS]
        name = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
        if name in GROUP_CALLS and node.args:
            texts.append(node.args[0])
        for text in texts:
            if isinstance(text, ast.Constant) and isinstance(text.value, str) and text.value:
                found += [(text.lineno, line) for line in help_lines(text.value)] if "\n" in text.value \
                    else [(text.lineno, text.value)]
    return found


def _with_help(action, text):
    copy = argparse.Namespace(**vars(action))
    copy.help = text
    return copy


class LanguageAction(argparse.Action):
    """``--lang ja|en``: speaks the language at once, so that a later ``--help`` is in it."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            setattr(namespace, self.dest, use(check_language(values, option_string or "--lang")))
        except LanguageError as err:
            from bumpkit.i18n import said

            parser.error(said(err))


def add_language_option(parser: argparse.ArgumentParser) -> None:
    """``--lang`` on ``parser`` (its value: None when not given)."""
    parser.add_argument("--lang", action=LanguageAction, default=None, metavar="|".join(LANGUAGES),
                        help=N_("the language of messages and help (default $BUMPKIT_LANG, then lang in "
                                "bumpkit-homework.toml, then the locale: LC_ALL, LC_MESSAGES, LANG; else en)"))



_ERRORS = (
    (r"argument (?P<argument>\S+): invalid choice: (?P<value>.+) \(choose from (?P<choices>.+)\)",
     N_("argument {argument}: {value} is not one of the choices ({choices})")),
    (r"argument (?P<argument>\S+): invalid int value: (?P<value>.+)",
     N_("argument {argument}: {value} is not a whole number")),
    (r"argument (?P<argument>\S+): invalid (?P<type>\w+) value: (?P<value>.+)",
     N_("argument {argument}: {value} is not a valid {type} value")),
    (r"argument (?P<argument>\S+): expected one argument", N_("argument {argument}: give it a value")),
    (r"argument (?P<argument>\S+): expected at least one argument", N_("argument {argument}: give it one value or more")),
    (r"argument (?P<argument>\S+): expected at most one argument", N_("argument {argument}: give it one value at most")),
    (r"argument (?P<argument>\S+): expected (?P<count>\d+) arguments?", N_("argument {argument}: give it {count} values")),
    (r"one of the arguments (?P<arguments>.+) is required", N_("one of these arguments is needed: {arguments}")),
    (r"argument (?P<argument>\S+): not allowed with argument (?P<other>\S+)",
     N_("argument {argument}: cannot be given together with {other}")),
    (r"the following arguments are required: (?P<arguments>.+)", N_("these arguments are needed: {arguments}")),
    (r"unrecognized arguments: (?P<arguments>.+)", N_("these arguments are not known here: {arguments}")),
    (r"ambiguous option: (?P<option>\S+) could match (?P<options>.+)",
     N_("{option} is short for more than one option: {options}")),
    (r"argument (?P<argument>\S+): ignored explicit argument (?P<value>.+)",
     N_("argument {argument}: takes no value, not {value}")),
    (r"argument (?P<argument>\S+): (?P<message>.+)", N_("argument {argument}: {message}")),
)
"""argparse's usual errors (3.11's wording), as templates of bumpkit's catalogue."""


def translated_error(message: str) -> str:
    """An argparse error in the current language (one it does not know: as it is). The
    option names, values and a type's own message stay as they are."""
    import re

    from bumpkit.i18n import DEFAULT, current

    if current() == DEFAULT:
        return message  # argparse's own English, unchanged
    for pattern, msgid in _ERRORS:
        m = re.fullmatch(pattern, message, re.DOTALL)
        if m:
            from bumpkit.i18n import tr

            return tr(msgid, **m.groupdict())
    return message


def usage_error(parser: argparse.ArgumentParser, message: str):
    """What ``parser.error(message)`` does, in the current language: the usage line (its
    ``usage:`` translated whatever the parser's formatter), then ``PROG: error: MESSAGE``;
    exits 2. In English, or when the language is unknown, argparse's own words."""
    from bumpkit.i18n import DEFAULT, current, tr

    try:
        english = current() == DEFAULT
    except LanguageError:
        english = True
    usage = parser.format_usage()
    if english:
        parser._print_message(usage, sys.stderr)
        parser.exit(2, f"{parser.prog}: error: {message}\n")
    if usage.startswith("usage: "):  # a parser whose formatter does not translate (bumpkit's own)
        usage = translate("usage: ") + usage[len("usage: "):]
    parser._print_message(usage, sys.stderr)
    parser.exit(2, tr("{prog}: error: {message}", prog=parser.prog, message=translated_error(message)) + "\n")


def translating_errors(parser_class: type) -> type:
    """``parser_class`` whose usage errors are in the current language (a subclass)."""

    class TranslatingParser(parser_class):
        def error(self, message):
            usage_error(self, message)

    TranslatingParser.__name__ = TranslatingParser.__qualname__ = f"Translating{parser_class.__name__}"
    return TranslatingParser
