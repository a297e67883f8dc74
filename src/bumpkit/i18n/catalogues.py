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
or :func:`~bumpkit.i18n.N_` in :data:`SOURCES`, or a help text of argparse's calls there
(:func:`bumpkit.i18n.help.help_messages`: ``help="..."``, ``description="..."``).
"""

from __future__ import annotations

import ast
import contextlib
import io
import json
import sys
from pathlib import Path

from bumpkit.i18n import DOMAIN, LANGUAGES, LOCALE_FOLDER, placeholders
from bumpkit.i18n.help import help_messages

PACKAGE = Path(__file__).resolve().parents[1]
NOT_SAID_TO_USERS = ("docs_build", "__main__.py", "bench/pyrender_peer.py")
"""What no command says to a user: the docs' builder (its errors are the maintainers'), and
``bench``'s peer, a script run by pyrender's own Python that imports nothing of bumpkit."""
ERROR_SOURCES = tuple(sorted(
    str(path.relative_to(PACKAGE)) for path in PACKAGE.rglob("*.py")
    if "__pycache__" not in path.parts and not any(path.relative_to(PACKAGE).is_relative_to(name)
                                                   for name in NOT_SAID_TO_USERS)))
"""Every module a command runs, whose errors a user reads: each error raised there is a
message (tests/i18n/test_error_messages.py holds them to it), and a source of the catalogue."""
COMMAND_SOURCES = ("cli.py", "commands")
"""Every command's own words: its ``--help`` (the help texts of argparse's calls are
messages: :func:`bumpkit.i18n.help.help_messages`), its refusals, notes and progress lines."""
FIRST_SOURCES = ("homework", "commands/homework.py", "commands/outputs.py", "i18n", "web/homework_page.py",
                 "web/playground_labels.py", "web/page_texts.py", "web/playground_status.py", "validation.py",
                 "io/output_names.py", "io/atomic.py", "io/pictures.py", "io/image_files.py", "io/image_decode.py",
                 "io/_text.py", "commands/option_rules.py", "errors.py", "commands/render.py",
                 "commands/scene_options.py", "commands/look_options.py", "techniques/__init__.py", "scenes",
                 "mesh/load.py", "mesh/gltf.py", "mesh/gltf_document.py", "mesh/gltf_animation.py",
                 "mesh/gltf_primitive.py", "mesh/external_files.py", "mesh/obj.py", "mesh/gltf_draco.py",
                 "mesh/gltf_meshopt.py", "mesh/gltf_ktx2.py", "mesh/gltf_texture_transform.py",
                 "mesh/gltf_material_extensions.py", "mesh/gltf_deform.py", "mesh/gltf_lights.py",
                 "mesh/gltf_vertex_pose.py", "mesh/gltf_nodes.py", "mesh/tangents.py", "animation.py",
                 "maps/y_convention.py", "wheel_platforms.py")
"""The modules whose messages came first (homework mode, the playground, `bumpkit render`),
in the order the ``.po`` has them: an update writes the messages in the order of
:data:`SOURCES`, and keeping the old ones first keeps the ``.po``'s order as new modules
come in (a small diff, and few conflicts between branches that each add messages)."""
SOURCES = (*FIRST_SOURCES, *COMMAND_SOURCES, *ERROR_SOURCES)
"""What bumpkit says to a student, a teacher or any user, relative to the package: every
message of every command (:data:`COMMAND_SOURCES`), of homework mode and the playground, and
of the modules below them (:data:`ERROR_SOURCES`; each module once, in the first place named)."""
KEYWORDS = {"tr": None, "Text": None, "N_": None}
TRANSLATED = tuple(language for language in LANGUAGES[1:])
"""The languages with a catalogue (English is the msgids)."""


def po_path(language: str) -> Path:
    return Path(LOCALE_FOLDER) / language / "LC_MESSAGES" / f"{DOMAIN}.po"


def source_files(sources: tuple[str, ...] = SOURCES) -> list[Path]:
    files = {}  # in the order named, each once (a folder and a module in it)
    for name in sources:
        path = PACKAGE / name
        files.update(dict.fromkeys(sorted(p for p in path.rglob("*.py") if "__pycache__" not in p.parts)
                                   if path.is_dir() else [path]))
    return list(files)


def extract():
    """A Babel catalogue of every msgid in :data:`SOURCES`, with where each is."""
    from babel.messages.catalog import Catalog
    from babel.messages.extract import extract_from_file

    catalog = Catalog(project="bumpkit", domain=DOMAIN)
    for path in source_files():
        # Babel warns of f-strings in the calls: they are fields (numbers), not messages
        with contextlib.redirect_stderr(io.StringIO()):
            found = extract_from_file("python", path, keywords=KEYWORDS)
        found = [(line, message[0] if isinstance(message, tuple) else message, context)
                 for line, message, _, context in found]
        found += [(line, message, None) for line, message in help_messages(ast.parse(path.read_bytes()))]
        for line, message, context in found:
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
