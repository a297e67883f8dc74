"""The conventions page's generated tables are the code's tables (docs_build.tables): what
every output option writes, how every map file is read, where an option applies."""

from __future__ import annotations

from pathlib import Path

from bumpkit.docs_build.markers import END, START
from bumpkit.docs_build.tables import BLOCKS, LIGHTING_PAGE, PAGE, generated_blocks, layer_arrays_table, stale_tables

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_the_page_holds_the_tables_the_code_runs_on():
    assert stale_tables(DOCS) == []


def test_a_stale_table_is_found(tmp_path):
    page = tmp_path / PAGE
    for name in (PAGE, LIGHTING_PAGE):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text((DOCS / name).read_text(encoding="utf-8"), encoding="utf-8")
    text = (DOCS / PAGE).read_text(encoding="utf-8")
    name = "output-names"
    begin = text.index(START.format(name=name)) + len(START.format(name=name))
    end = text.index(END.format(name=name))
    page.write_text(text[:begin] + "\n| `bumpkit render` | `-o` | a folder |\n" + text[end:], encoding="utf-8")
    assert stale_tables(tmp_path) == [f"{page} (the generated {name})"]


def test_every_output_option_and_every_rule_is_in_a_table():
    from tests.cli.test_option_rules import declared
    from tests.cli.test_output_names import declared_outputs

    blocks = generated_blocks()
    assert set(blocks) == set(BLOCKS)
    for prog, _, option, _ in declared_outputs():
        assert f"| `bumpkit {' '.join(prog)}` | `{option}` |" in blocks["output-names"]
    for prog, (_, option, *_) in declared():
        assert f"| `{option}` of `bumpkit {' '.join(prog)}` |" in blocks["option-rules"]


def test_the_layer_arrays_table_has_a_row_per_layer_and_each_packed_slot_in_its_channels():
    """From the map kinds' records: each layer of the 2D-array kinds a row, each glTF slot
    packed into it in the cells of the channels it fills."""
    from bumpkit.map_kinds import CHANNELS, MATERIAL_KINDS

    rows = layer_arrays_table().splitlines()[2:]
    arrays = [k for k in MATERIAL_KINDS if k.layers]
    assert len(rows) == sum(len(k.layers) for k in arrays) and arrays
    row = iter(rows)
    for kind in arrays:
        for index, layer in enumerate(kind.layers):
            cells = [c.strip() for c in next(row).strip("|").split("|")]
            assert cells[:3] == [str(kind.unit), f"`{kind.name}`", f"{index} `{layer.name}`"]
            for field, read, into in layer.sources:
                slot = kind.gltf[kind.material_fields.index(field)].split("/")[1]
                for source, target in zip(read, into):
                    assert cells[3 + CHANNELS.index(target)].startswith(f"`{slot}` {source.upper()}")
