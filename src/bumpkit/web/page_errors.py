"""What the site's shared scripts say when they cannot go on: WebGL2 that lacks what a
frame needs, a shader the browser does not compile, a file of the site that does not
arrive whole (``pages/draw.js``, ``pages/data.js``), an image the bake page cannot decode
(``pages/png_read.js``), a student's file the homework page cannot translate
(``pages/homework_es.js``), a ``lang=`` the site has no words for (``pages/words.js``), as
msgids the gettext catalogues translate.

The scripts say them by key (``say(key, values)`` of ``pages/words.js``), each
``{placeholder}`` a slot the page fills: every page that uses those scripts carries
:func:`page_error_texts` in every language (the playground's ``site.json`` beside its
status line's texts, the homework page's data, the bake page's controls). A driver's own
log (``{log}``) is the driver's words, shown as it gives them.
"""

from __future__ import annotations

from bumpkit.i18n import N_, placeholders, tr
from bumpkit.web.page_texts import in_languages, slot

PAGE_ERRORS = {
    # draw.js: the context, the programs, the uniforms, the targets
    "no_webgl2_short": N_("this browser has no WebGL2"),
    "float_linear": N_("WebGL2 lacks OES_texture_float_linear (filtered float maps)"),
    "float_target": N_("WebGL2 lacks EXT_color_buffer_float (multi-pass float target)"),
    "vertex_shader": N_("vertex shader: {log}"),
    "fragment_shader": N_("fragment shader: {log}"),
    "no_log": N_("does not compile (the driver gives no log)"),
    "link_failed": N_("the program does not link: {log}"),
    "link_no_log": N_("does not link (the driver gives no log)"),
    "uniform_type": N_("uniform {name}: a type the page does not set (0x{type})"),
    "uniform_count": N_("uniform {name}: {count} numbers for {expected}"),
    # data.js: the site's files
    "http": N_("{file}: cannot be read (HTTP {status})"),
    "byte_count": N_("{file}: {count} bytes, expected {expected}"),
    "not_this_site": N_("{url}: not on this site ({origin}); only files of this site are loaded"),
    # words.js
    "unknown_language": N_("lang={asked}: choose from {languages}"),
    # homework_es.js: a student's file before it is translated
    "empty_source": N_("the shader source is empty"),
    "version_first": N_("expected '#version 410 core' first, found '{found}'"),
    # png_read.js: a PNG file the bake page decodes itself
    "not_png": N_("not a PNG file"),
    "png_chunk_past_end": N_("truncated PNG file (the {chunk} chunk runs past the end)"),
    "png_crc": N_("corrupt PNG file (the {chunk} chunk's CRC does not match)"),
    "png_no_iend": N_("truncated PNG file (no IEND chunk)"),
    "png_inflate": N_("corrupt PNG file (its image data does not inflate)"),
    "png_filter": N_("corrupt PNG file (row {row} has filter type {filter})"),
    "png_format": N_("not a valid PNG file (colour type {colour_type}, {bits} bits)"),
    "png_interlaced": N_("an interlaced (Adam7) PNG: the page does not decode those; save it without interlacing "
                         "or use bumpkit bake normal"),
    "png_no_palette": N_("corrupt PNG file (a palette image without PLTE)"),
    "png_short": N_("truncated or corrupt PNG file (too little image data)"),
    "png_palette_index": N_("corrupt PNG file (palette index {index} out of range)"),
}
"""The shared scripts' errors by key (what they ask ``say()`` for)."""


def page_error_words() -> dict[str, str]:
    """:data:`PAGE_ERRORS` in the language speaking, each placeholder a slot."""
    return {key: tr(msgid, **{name: slot(name) for name in placeholders(msgid)}) for key, msgid in PAGE_ERRORS.items()}


def page_error_texts() -> dict[str, dict[str, str]]:
    """Language -> key -> :data:`PAGE_ERRORS`'s text, for every language of the catalogues."""
    return in_languages(page_error_words)
