"""Keeping the catalogues: extract the msgids, update the ``.po`` files, compile the ``.mo``.

``python -m bumpkit.i18n.catalogues ACTION`` (Babel's APIs; Babel is a dev dependency,
not needed to run bumpkit):

* ``update``: extract every message of :data:`SOURCES` and merge them into each
  ``locale/LANG/LC_MESSAGES/bumpkit.po``: new msgids come in empty (or fuzzy, when Babel
  finds a close old one), gone ones are dropped;
* ``compile``: write each ``.mo`` beside its ``.po`` (the ``.mo`` is committed: see the
  README's "Translations");
* ``check``: what the tests check (:func:`problems`): exit 1 and one line per problem;
* ``json LANG``: the catalogue as JSON ``{msgid: translation}`` (for the web page).

A message is a string literal given to :func:`~bumpkit.i18n.tr`, :class:`~bumpkit.i18n.Text`
or :func:`~bumpkit.i18n.N_` in :data:`SOURCES`.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
from pathlib import Path

from bumpkit.i18n import DOMAIN, LANGUAGES, LOCALE_FOLDER, placeholders

PACKAGE = Path(__file__).resolve().parents[1]
RENDER_SOURCES = ("errors.py", "commands/render.py", "commands/scene_options.py", "commands/look_options.py",
                  "techniques/__init__.py", "scenes", "mesh/load.py", "mesh/gltf.py", "mesh/gltf_document.py",
                  "mesh/gltf_animation.py", "mesh/gltf_primitive.py", "mesh/external_files.py", "mesh/obj.py",
                  "mesh/gltf_draco.py", "mesh/gltf_meshopt.py", "mesh/gltf_ktx2.py", "mesh/gltf_texture_transform.py",
                  "mesh/gltf_material_extensions.py", "mesh/gltf_deform.py", "mesh/gltf_lights.py",
                  "mesh/gltf_vertex_pose.py", "mesh/gltf_nodes.py", "mesh/tangents.py", "animation.py",
                  "maps/y_convention.py", "wheel_platforms.py")
"""What ``bumpkit render`` says about its scene and its model file (a student draws a glTF
model with the lecture's techniques): its options' refusals, the notes of the model drawn,
a bad model file, a missing extra. Every error these modules raise is a message
(tests/i18n/test_render_japanese.py holds them to it)."""
SOURCES = ("homework", "commands/homework.py", "commands/outputs.py", "i18n", "web/homework_page.py", "web/playground_labels.py",
           "web/page_texts.py", "web/playground_status.py",
           "web/index_page.py", "web/page_errors.py", "web/bake_texts.py",
           # the reasons the site gives for what the browser does not draw
           "web/glsl_es.py", "web/scene_data.py", "web/variants.py", "web/library_data.py",
           # the modules below the commands whose messages homework mode shows (its options'
           # values, output names, overwriting, the rules of its options, JPEG's note)
           "validation.py", "io/output_names.py", "io/atomic.py", "io/pictures.py", "io/image_files.py",
           "io/image_decode.py", "io/_text.py", "commands/option_rules.py", *RENDER_SOURCES)
"""What bumpkit says to a student or teacher, relative to the package: every message of
homework mode and the playground, and what `bumpkit render` says (:data:`RENDER_SOURCES`)."""
KEYWORDS = {"tr": None, "Text": None, "N_": None}
TRANSLATED = tuple(language for language in LANGUAGES[1:])
"""The languages with a catalogue (English is the msgids)."""


def po_path(language: str) -> Path:
    return Path(LOCALE_FOLDER) / language / "LC_MESSAGES" / f"{DOMAIN}.po"


def source_files(sources: tuple[str, ...] = SOURCES) -> list[Path]:
    files = []
    for name in sources:
        path = PACKAGE / name
        files.extend(sorted(path.rglob("*.py")) if path.is_dir() else [path])
    return files


def extract():
    """A Babel catalogue of every msgid in :data:`SOURCES`, with where each is."""
    from babel.messages.catalog import Catalog
    from babel.messages.extract import extract_from_file

    catalog = Catalog(project="bumpkit", domain=DOMAIN)
    for path in source_files():
        # Babel warns of f-strings in the calls: they are fields (numbers), not messages
        with contextlib.redirect_stderr(io.StringIO()):
            found = extract_from_file("python", path, keywords=KEYWORDS)
        for line, message, comments, context in found:
            if isinstance(message, tuple):
                message = message[0]
            if message:
                catalog.add(message, locations=[(str(path.relative_to(PACKAGE)), line)], context=context)
    return catalog


def read_po(language: str):
    from babel.messages.pofile import read_po as read

    with open(po_path(language), "rb") as f:
        return read(f, locale=language, domain=DOMAIN)


def write_po(catalog, language: str) -> None:
    from babel.messages.pofile import write_po as write

    out = io.BytesIO()
    # no line numbers: every edit of a source file would change the .po (merges of parallel work)
    write(out, catalog, width=100, include_lineno=False, sort_output=False, ignore_obsolete=True)
    po_path(language).write_bytes(out.getvalue())


def update() -> None:
    template = extract()
    for language in TRANSLATED:
        catalog = read_po(language)
        # the header's date stays the one written: each update would otherwise change it
        # (a conflict whenever two branches bring messages)
        template.creation_date = catalog.creation_date
        catalog.update(template, update_header_comment=False)
        write_po(catalog, language)


def compiled(language: str) -> bytes:
    from babel.messages.mofile import write_mo

    out = io.BytesIO()
    write_mo(out, read_po(language), use_fuzzy=False)
    return out.getvalue()


def compile_all() -> list[Path]:
    written = []
    for language in TRANSLATED:
        path = po_path(language).with_suffix(".mo")
        path.write_bytes(compiled(language))
        written.append(path)
    return written


def problems(language: str) -> list[str]:
    """Every msgid of the sources with no translation, a fuzzy one, one whose placeholders
    differ from the msgid's, one the sources no longer have, and a stale ``.mo``."""
    found = catalog_problems(extract(), read_po(language), po_path(language).name)
    mo = po_path(language).with_suffix(".mo")
    if not mo.is_file() or mo.read_bytes() != compiled(language):
        found.append(f"{mo.name}: not compiled from the .po (run compile)")
    return found


def catalog_problems(template, catalog, name: str = "catalogue") -> list[str]:
    """:func:`problems` of ``catalog`` against the msgids of ``template`` (Babel catalogues)."""
    found = []
    for message in template:
        if not message.id:
            continue
        translated = catalog.get(message.id, message.context)
        where = f"{name}: {message.id[:60]!r}"
        if translated is None or not translated.string:
            found.append(f"{where}: not translated")
        elif translated.fuzzy:
            found.append(f"{where}: fuzzy")
        elif placeholders(translated.string) != placeholders(message.id):
            found.append(f"{where}: placeholders {sorted(placeholders(translated.string))} "
                         f"where the msgid has {sorted(placeholders(message.id))}")
    found.extend(f"{name}: {m.id[:60]!r}: no source has it (run update)"
                 for m in catalog if m.id and template.get(m.id, m.context) is None)
    return found


def as_json(language: str) -> str:
    """The catalogue of ``language`` as JSON ``{msgid: translation}`` (what the web page
    loads): read from the compiled ``.mo``, as :func:`bumpkit.i18n.messages` does at run time."""
    from bumpkit.i18n import messages

    return json.dumps(messages(language), ensure_ascii=False, indent=1, sort_keys=True)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    actions = ("update", "compile", "check", "json")
    if not argv or argv[0] not in actions or (argv[0] == "json") != (len(argv) == 2) or len(argv) > 2:
        print(f"usage: python -m bumpkit.i18n.catalogues {{{'|'.join(actions[:3])}}} | json LANG "
              f"(LANG: {' or '.join(TRANSLATED)})", file=sys.stderr)
        return 2
    if argv[0] == "update":
        update()
    elif argv[0] == "compile":
        for path in compile_all():
            print(path)
    elif argv[0] == "json":
        if argv[1] not in TRANSLATED:
            print(f"json {argv[1]!r}: no catalogue (choose {' or '.join(TRANSLATED)})", file=sys.stderr)
            return 2
        print(as_json(argv[1]))
    else:
        found = [line for language in TRANSLATED for line in problems(language)]
        print("\n".join(found) or "catalogues complete", file=sys.stderr if found else sys.stdout)
        return 1 if found else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
