"""The site's index page (``index.html``) in every language: its words, and the tables of
what the site draws (each preset, each technique, and what the library of stages,
materials and techniques does not draw), with each reason in the language of the block.

The page holds one block per language of :data:`bumpkit.i18n.LANGUAGES`
(``<div data-language="ja" lang="ja" hidden>``); ``pages/index.js`` shows the one
``pages/words.js`` chooses (``?lang=ja``, else the browser's language where the site has
it, else English), so without JavaScript the page reads in English. A msgid's
``{placeholder}`` is markup made here (a link, a command in ``<code>``), filled into the
translated text once that is escaped.
"""

from __future__ import annotations

import html

from bumpkit.i18n import DEFAULT, LANGUAGES, N_, shown, speaking, translate

WORDS = {
    "title": N_("bumpkit in the browser"),
    "intro": N_("Each preset below is drawn with WebGL2 from the same GLSL chunks {render} uses, assembled by "
                "bumpkit's injector and translated to GLSL ES 3.00 when this site was written. Where a browser has no "
                "WebGL2, turn on hardware acceleration or use a current Chrome, Edge, Firefox or Safari; the pictures "
                "are those of {render_preset} on any machine with OpenGL 4.1."),
    "homework": N_("{link}: edit or open your shaders, see your planet beside the answer's, get the verdict and hints "
                   "of {check}."),
    "homework_link": N_("The ggsample09 homework, checked in this browser"),
    "bake": N_("{link} from a height image in this browser, as {bake} does."),
    "bake_link": N_("Bake a normal map"),
    "preset": N_("preset"),
    "technique": N_("technique"),
    "what_it_shows": N_("what it shows"),
    "not_drawn": N_("not drawn"),
    "not_drawn_why": N_("not drawn: {why}"),
    "techniques": N_("Techniques"),
    "drawn_on": N_("drawn on the scene of"),
    "library_heading": N_("Stages, materials and techniques not drawn"),
    "library_rest": N_("Every other combination of a built-in stage, material and technique is drawn: {url}."),
    "what": N_("what"),
    "why": N_("why"),
}
"""The index page's own words by key."""


def _say(key: str, **markup: str) -> str:
    """WORDS[key] in the language speaking, escaped, each placeholder filled with ``markup``."""
    return html.escape(translate(WORDS[key]), quote=False).format(**markup)


def _code(text: str) -> str:
    return f"<code>{html.escape(text)}</code>"


def index_body(entries: dict, not_drawn: dict, techniques: dict, techniques_not_drawn: dict,
               library: dict | None) -> str:
    """The index page's content, one block per language (the first, English, shown)."""
    blocks = []
    for language in LANGUAGES:
        with speaking(language):
            hidden = "" if language == DEFAULT else " hidden"
            blocks.append(f'<div data-language="{language}" lang="{language}"{hidden}>\n' +
                          _block(entries, not_drawn, techniques, techniques_not_drawn, library) + "\n</div>")
    return "\n".join(blocks)


def _block(entries, not_drawn, techniques, techniques_not_drawn, library) -> str:
    """The index page's content in the language speaking."""
    paragraphs = [
        _say("intro", render=_code("bumpkit render"), render_preset=_code("bumpkit render --preset NAME")),
        _say("homework", link=f'<a href="homework.html">{_say("homework_link")}</a>', check=_code("bumpkit homework check")),
        _say("bake", link=f'<a href="bake.html">{_say("bake_link")}</a>', bake=_code("bumpkit bake normal")),
    ]
    return (f"<h1>{_say('title')}</h1>\n" + "\n".join(f"<p>{p}</p>" for p in paragraphs) + "\n" +
            preset_table(entries, not_drawn) + technique_table(techniques, techniques_not_drawn) +
            (library_table(library) if library is not None else ""))


def _why(text) -> str:
    """A reason in the language speaking (a :class:`~bumpkit.i18n.Text` translated), escaped."""
    return html.escape(shown(text))


def technique_table(drawn: dict, not_drawn: dict) -> str:
    """Every catalogue technique: where the page draws it, or why it does not."""
    if not drawn and not not_drawn:
        return ""
    rows = []
    for name, entry in drawn.items():
        query = f"preset={entry['preset']}" + (f"&amp;technique={name}" if "frame" in entry else "")
        rows.append(f'<tr><td><a href="playground.html?{query}">{html.escape(name)}</a></td>'
                    f"<td>{html.escape(entry['preset'])}</td></tr>")
    rows += [f"<tr><td>{html.escape(name)}</td><td>{_say('not_drawn_why', why=_why(why))}</td></tr>"
             for name, why in not_drawn.items()]
    return (f"\n<h2>{_say('techniques')}</h2>\n<table><tr><th>{_say('technique')}</th><th>{_say('drawn_on')}</th></tr>\n" +
            "\n".join(rows) + "\n</table>")


def preset_table(entries: dict, not_drawn: dict) -> str:
    """Each preset, a link to its frame or the reason it is not drawn."""
    rows = [f'<tr><td><a href="playground.html?preset={html.escape(name)}">{html.escape(name)}</a></td>'
            f"<td>{html.escape(entry['technique'])}</td><td>{html.escape(entry['description'])}</td></tr>"
            for name, entry in entries.items()]
    rows += [f"<tr><td>{html.escape(name)}</td><td>{_say('not_drawn')}</td><td>{_why(why)}</td></tr>"
             for name, why in not_drawn.items()]
    return (f"<table><tr><th>{_say('preset')}</th><th>{_say('technique')}</th><th>{_say('what_it_shows')}</th></tr>\n" +
            "\n".join(rows) + "\n</table>")


def library_table(index: dict) -> str:
    """What the library does not draw: a stage or technique, or a technique on a material,
    with the reason."""
    rows = [(what, why) for what, why in index["not_drawn"].items()]
    rows += [(f"technique={name} material={material}", why)
             for name, materials in index["pairs_not_drawn"].items() for material, why in materials.items()]
    cells = "\n".join(f"<tr><td>{html.escape(what)}</td><td>{_why(why)}</td></tr>" for what, why in rows)
    url = _code("playground.html?stage=S&material=M&technique=T")
    return (f"\n<h2>{_say('library_heading')}</h2>\n<p>{_say('library_rest', url=url)}</p>\n"
            f"<table><tr><th>{_say('what')}</th><th>{_say('why')}</th></tr>\n" + cells + "\n</table>")
