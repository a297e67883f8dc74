"""The site's words in every language: texts made from the gettext catalogues once per
language of :data:`bumpkit.i18n.LANGUAGES` when the site is written, so that a page picks
its language (``?lang=ja``, else the browser's) without a translation of its own.

A value only the page knows is a slot, ``\\u0001name\\u0001`` (:data:`SLOT`), that the
page fills (``pages/words.js``).
"""

from __future__ import annotations

from contextlib import contextmanager

from bumpkit.i18n import DEFAULT, LANGUAGES, N_, Text, shown, speaking

NO_WEBGL2 = N_("this browser has no WebGL2: turn on hardware acceleration or use a current browser")
"""What every page that draws says where the browser has no WebGL2 (the playground, the
homework page, the bake page's preview; the index says it in its own prose)."""

SLOT = "\u0001{}\u0001"
"""A value only the page knows, in a text made here: ``\\u0001ratio\\u0001``."""


def slot(name: str) -> str:
    return SLOT.format(name)


def in_languages(make) -> dict[str, object]:
    """``make()`` in each language: what it returns, with every :class:`Text` shown."""
    out = {}
    for language in LANGUAGES:
        with speaking(language):
            out[language] = shown_all(make())
    return out


def shown_all(value):
    """``value`` (a text, or lists and tables of them) as the language speaking shows it."""
    if isinstance(value, (list, tuple)):
        return [shown_all(v) for v in value]
    if isinstance(value, dict):
        return {k: shown_all(v) for k, v in value.items()}
    return shown(value) if isinstance(value, Text) else value


_gathering: list[set] = []
"""The sets :func:`texts_written` gathers into (one per ``with``, innermost last)."""


def texts_in(value) -> set[Text]:
    """Every :class:`Text` in ``value`` (a text, or lists and tables of them)."""
    if isinstance(value, Text):
        return {value}
    if isinstance(value, (list, tuple)):
        return set().union(*map(texts_in, value))
    if isinstance(value, dict):
        return set().union(*map(texts_in, value.values()))
    return set()


def written(document) -> None:
    """Note the texts of a JSON ``document`` being written (:func:`bumpkit.web.blobs.write_json`)."""
    if _gathering:
        found = texts_in(document)
        for texts in _gathering:
            texts |= found


@contextmanager
def texts_written():
    """``with texts_written() as texts:`` every :class:`Text` in the JSON documents written
    inside (the reasons a frame's file gives for a choice it cannot switch to), gathered
    into ``texts``, for :func:`translations`."""
    texts: set[Text] = set()
    _gathering.append(texts)
    try:
        yield texts
    finally:
        _gathering.remove(texts)


def translations(texts) -> dict[str, dict[str, str]]:
    """``{language: {English: the text in language}}`` for each language but English: what
    a page shows for a text the site's data holds in English (``site.json``'s ``reasons``;
    ``pages/words.js`` ``reason()``)."""
    return {language: {str.__str__(t): t.shown(language) for t in sorted(texts)}
            for language in LANGUAGES if language != DEFAULT}
