"""The playground's own words (its panel's legends and labels), as msgids the gettext
catalogues translate: :func:`playground_texts` makes them, and its status line's texts
(:mod:`bumpkit.web.playground_status`) and the shared scripts' errors
(:mod:`bumpkit.web.page_errors`), in every language for the site (``site.json``),
and ``pages/words.js`` picks the page's."""

from __future__ import annotations

from bumpkit.i18n import N_, placeholders, tr
from bumpkit.web.page_errors import page_error_words
from bumpkit.web.page_texts import NO_WEBGL2, in_languages, slot
from bumpkit.web.playground_status import STATUS

LABELS = {
    "title": N_("bumpkit playground"),
    "loading": N_("loading…"),
    "scene": N_("scene"),
    "preset": N_("preset"),
    "technique": N_("technique"),
    "stage": N_("stage"),
    "material": N_("material"),
    "library_pick": N_("a built-in stage, material and technique"),
    "not_drawn": N_("(not drawn)"),
    "not_in_page": N_("(not in the page)"),
    "split_view": N_("split view"),
    "split_left": N_("left: the values the page opened with (or the technique below); right: these"),
    "divider": N_("divider"),
    "opened_with": N_("the values the page opened with"),
    "left_technique": N_("left: this technique"),
    "time": N_("animation time t"),
    "clip_time": N_("time in the clip (seconds)"),
    "play": N_("play"),
    "choices": N_("choices (one at a time)"),
    "model_file": N_("open a glTF or GLB file (or drop it onto the page, a .gltf with its .bin and images)"),
    "no_webgl2": NO_WEBGL2,
}
"""The panel's words by key (what ``pages/controls.js`` asks for)."""

SLOTTED = {"not_in_browser": N_("{name} is not drawn in the browser: {why}")}
"""Words with values only the page knows, as slots."""


def playground_texts() -> dict[str, dict[str, str]]:
    """Language -> key -> the words, for every language of the catalogues."""
    def words():
        out = {key: tr(msgid) for key, msgid in LABELS.items()}
        # each {placeholder} a slot the page fills (words.js)
        out.update({key: tr(msgid, **{name: slot(name) for name in placeholders(msgid)})
                    for key, msgid in {**SLOTTED, **STATUS}.items()})
        out.update(page_error_words())  # what draw.js and data.js say
        return out

    return in_languages(words)
