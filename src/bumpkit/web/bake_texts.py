"""The bake page's words (``bake.html``, ``pages/bake*.js``), as msgids the gettext
catalogues translate, in every language for the page's data (``bake_page_data``): its
labels (each element's ``data-label``), its notes with their markup (``data-html``: a
``{placeholder}`` is markup made here, filled into the translated text once that is
escaped), and what its scripts say by key (``say(key, values)`` of ``pages/words.js``,
each ``{placeholder}`` a slot), with the shared scripts' errors
(:mod:`bumpkit.web.page_errors`: the PNG decoder's, draw.js's).

The controls' help texts are ``bumpkit bake normal``'s own (its argparse declaration,
:mod:`bumpkit.web.bake_controls`), in English as the command prints them.
"""

from __future__ import annotations

import html

from bumpkit.i18n import N_, placeholders, tr, translate
from bumpkit.web.page_errors import page_error_words
from bumpkit.web.page_texts import NO_WEBGL2, in_languages, slot

BAKE_LABELS = {
    "heading": N_("bake a normal map"),
    "height_image": N_("Height image:"),
    "or_drop": N_("or drop one on this page."),
    "no_image": N_("no image yet"),
    "download_map": N_("download the normal map (PNG)"),
    "map_caption": N_("the normal map (RGB; alpha not shown)"),
    "preview_caption": N_("lit preview: the normal-map preset's scene with this map in place of its own"),
}
"""The page's labels by key (each element with ``data-label="key"``)."""

BAKE_HTML = {
    "same_map": N_("The map is the one {command} writes with the same settings (the command line above), within "
                   "1/255 per channel: the page runs the command's float32 arithmetic in JavaScript. Nothing leaves "
                   "your computer."),
    "decoding": N_("How the image is read: PNG files are decoded by this page, every sample as stored, so {sixteen} "
                   "and palette, grey and colour-key files are read as bumpkit reads them (interlaced PNGs are "
                   "refused). Other formats (JPEG, WebP, GIF, BMP) are decoded by the browser, 8 bits per channel, "
                   "without colour management; a JPEG may then differ from bumpkit's decoder by a level here and "
                   "there. Images larger than {size} texels are refused: bake those with {command}."),
}
"""The page's notes by key (each element with ``data-html="key"``), with markup."""
SIXTEEN_BITS = N_("16-bit PNGs keep all 16 bits")

BAKE_STATUS = {
    "no_webgl2": NO_WEBGL2,
    "not_a_number": N_("{flag}: must be a number in [{minimum}, {maximum}], not {text}"),
    "too_large": N_("{name}: {width}x{height} texels is more than the page bakes ({limit}); use bumpkit bake normal"),
    "zero_size": N_("{name}: zero-size image"),
    "not_decoded": N_("{name}: not an image this browser decodes (PNG, JPEG, WebP, GIF, BMP)"),
    "no_alpha_to_keep": N_("{name}: has no alpha channel to keep (--alpha keep); use --alpha height or none"),
    "no_alpha_channel": N_("the image has no alpha channel ({channels} channel(s)); --channel a needs one"),
    "strength_or_nz": N_("give strength or nz, not both (strength = 510 / nz)"),
    "download": N_("download {file} ({width}x{height}, {layout}, {bits} bits)"),
    "baked_by_page": N_("{name}: {width}x{height}, {channels} channel(s), {bits} bits, read by the page (PNG); "
                        "baked in {ms} ms"),
    "baked_by_browser": N_("{name}: {width}x{height}, {channels} channel(s), {bits} bits, read by the browser "
                           "(8 bits); baked in {ms} ms"),
    "default_value": N_("{value} (default)"),
    "no_preview": N_("no lit preview: this site was written without a {technique} preset"),
}
"""What the bake page's scripts say by key."""


def _code(text: str) -> str:
    return f"<code>{html.escape(text)}</code>"


def _notes() -> dict[str, str]:
    """:data:`BAKE_HTML` in the language speaking, as markup."""
    markup = {"command": _code("bumpkit bake normal"), "size": '<span id="max-texels"></span>',
              "sixteen": f"<b>{html.escape(translate(SIXTEEN_BITS))}</b>"}
    return {key: html.escape(translate(msgid), quote=False).format(**{name: markup[name] for name in placeholders(msgid)})
            for key, msgid in BAKE_HTML.items()}


def _words() -> dict[str, str]:
    out = {key: tr(msgid) for key, msgid in BAKE_LABELS.items()}
    out.update({key: tr(msgid, **{name: slot(name) for name in placeholders(msgid)}) for key, msgid in BAKE_STATUS.items()})
    out.update(page_error_words())
    return out


def bake_texts() -> dict:
    """``{"texts": {language: {key: words}}, "html": {language: {key: markup}}}``: the page's
    words and notes in every language of the catalogues."""
    return {"texts": in_languages(_words), "html": in_languages(_notes)}
