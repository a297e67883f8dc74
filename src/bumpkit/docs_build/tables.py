"""The conventions page's tables, written from the tables the code runs on
(:mod:`bumpkit.docs_build.markers`): what every output option writes
(:mod:`bumpkit.io.output_names`), how every map file is read (:mod:`bumpkit.io.map_files`),
every scene option's ways in (:mod:`bumpkit.scenes.options`), and where a scene choice or
an option applies (:mod:`bumpkit.scenes.applies`, :mod:`bumpkit.commands.option_rules`);
and the lighting page's layout of the material extensions' texture arrays
(:attr:`bumpkit.map_kinds.MapKind.layers`)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from bumpkit.docs_build.markers import stale_parts, with_blocks

PAGE = "conventions.md"
"""The page, relative to ``docs/``."""


def _commands():
    from bumpkit.cli import command_parsers

    return list(command_parsers())


def output_table() -> str:
    """command | option | what it writes: every declared output option."""
    from bumpkit.io.output_names import FOLDER, OUTPUT_KINDS, OUTPUT_KINDS_DEFAULT

    rows = ["| command | option | writes |", "|---|---|---|"]
    for prog, parser in _commands():
        for dest, (option, kinds) in sorted((parser.get_default(OUTPUT_KINDS_DEFAULT) or {}).items()):
            words = [f"{OUTPUT_KINDS[k][0]} ({', '.join(f'`{s}`' for s in OUTPUT_KINDS[k][1])})" for k in kinds
                     if k != FOLDER] + (["a folder (a name without a suffix)"] if FOLDER in kinds else [])
            rows.append(f"| `bumpkit {' '.join(prog)}` | `{option}` | {'; '.join(words)} |")
    return "\n".join(rows)


def map_input_table() -> str:
    """map | integer samples | float samples."""
    from bumpkit.io.map_files import MAP_INPUTS

    rows = ["| map | PNG (8, 16 bits), JPEG, TGA, BMP, GIF, WebP, TIFF | `.exr`, `.npy` |", "|---|---|---|"]
    rows += [f"| {role} | {families['integer']} | {families['float']} |" for role, families in MAP_INPUTS.items()]
    return "\n".join(rows)


def scene_options_table() -> str:
    """option | scene file | keyword | viewer | commands: every scene option, from its declaration."""
    from bumpkit.scenes.options import SCENE_OPTIONS

    rows = ["| option | scene file | `bumpkit.scenes` keyword | viewer (`--script`) | commands |", "|---|---|---|---|---|"]
    for o in SCENE_OPTIONS:
        key = ("-" if o.toml_key is None else f"`[{o.toml_key}]`" if o.kind == "settings" else f"`{o.toml_key}`")
        viewer = f"`{o.viewer.command}`" if o.viewer is not None else "-"
        rows.append(f"| {', '.join(f'`{flag}`' for flag in o.all_flags)} | {key} | `{o.name}` | {viewer} | "
                    f"{', '.join(o.commands)} |")
    return "\n".join(rows)


def rules_table() -> str:
    """Scene choices and options that apply only somewhere, and where."""
    from bumpkit.commands.option_rules import rules_of
    from bumpkit.scenes.applies import RULES
    from bumpkit.scenes.options import OPTIONS

    rows = ["| option | applies when |", "|---|---|"]
    for names, when in RULES.items():
        options = ", ".join(f"`{OPTIONS[name.strip()].flag}`" for name in names.split(","))
        rows.append(f"| {options} | {when} |")
    for prog, parser in _commands():
        for kind, option, other, why, unless in rules_of(parser):
            when = (f"`{other}` is given ({why})" if kind == "needs" else
                    f"`{other}` is not given{f', or `{unless}` is too' if unless else ''} ({why})")
            rows.append(f"| `{option}` of `bumpkit {' '.join(prog)}` | {when} |")
    return "\n".join(rows)


def layer_arrays_table() -> str:
    """unit | map kind | layer | R | G | B | A: each layer of the 2D-array kinds, each
    channel the glTF slot packed into it and the slot's channel, or the layer's fill."""
    from bumpkit.map_kinds import CHANNELS, MATERIAL_KINDS

    rows = ["| unit | map kind | layer | R | G | B | A |", "|---|---|---|---|---|---|---|"]
    for kind in (k for k in MATERIAL_KINDS if k.layers):
        slot_of = dict(zip(kind.material_fields, kind.gltf))
        for index, layer in enumerate(kind.layers):
            cells = [f"{value:g}" for value in layer.fill]
            for field, read, into in layer.sources:
                linear = " (linear)" if kind.is_colour(field) else ""
                for source, target in zip(read, into):
                    cells[CHANNELS.index(target)] = (f"`{slot_of[field].split('/')[1]}` {source.upper()}"
                                                     f"{linear if source != 'a' else ''}")
            rows.append(f"| {kind.unit} | `{kind.name}` | {index} `{layer.name}` | {' | '.join(cells)} |")
    return "\n".join(rows)


BLOCKS: dict[str, Callable[[], str]] = {"output-names": output_table, "map-inputs": map_input_table,
                                        "scene-options": scene_options_table, "option-rules": rules_table}
"""Each generated part of the page, by name, and what writes it."""

LIGHTING_PAGE = "reference/lighting.md"
LIGHTING_BLOCKS: dict[str, Callable[[], str]] = {"layer-arrays": layer_arrays_table}
"""The lighting page's generated parts."""


def generated_blocks() -> dict[str, str]:
    return {name: make() for name, make in BLOCKS.items()}


def _pages() -> dict[str, dict[str, str]]:
    return {PAGE: generated_blocks(), LIGHTING_PAGE: {name: make() for name, make in LIGHTING_BLOCKS.items()}}


def stale_tables(docs: Path) -> list[str]:
    """The pages' generated tables that differ from the code's."""
    return [item for page, blocks in _pages().items() for item in stale_parts(docs / page, page, blocks)]


def write_tables(docs: Path, write: Callable[[Path, str], None]) -> Path:
    """Writes the pages' generated tables; the conventions page's path."""
    for page, blocks in _pages().items():
        path = docs / page
        write(path, with_blocks(path.read_text(encoding="utf-8"), blocks, page))
    return docs / PAGE
