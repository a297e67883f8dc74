"""The explain output's table is read from the shader, and the catalogue offers it exactly
where the chunk is."""

import pytest

from bumpkit.explain.groups import groups, read_groups, sample_kinds
from bumpkit.techniques import CATALOGUE
from bumpkit.techniques.outputs import EXPLAIN_CHUNK, explains


def test_the_groups_are_numbered_from_zero_without_gaps_and_have_four_fields():
    table = groups()
    assert sorted(g.index for g in table.values()) == list(range(len(table)))
    assert all(len(g.fields) == 4 for g in table.values())
    for name in ("uv", "shaded", "light_ts", "normal_texel", "march", "march_sample", "shadow_sample"):
        assert name in table


def test_sample_kinds_are_read_from_the_recorder():
    kinds = sample_kinds()
    assert {name for name, _ in kinds.values()} == {"layer", "interpolated", "binary", "refined", "lookup"}
    assert all(text for _, text in kinds.values())


@pytest.mark.parametrize("text", [
    "case 0: return a;  // uv: u, v, w\n",                                   # three fields
    "case 0: return a;  // uv: a, b, c, d\ncase 1: return b;  // uv: a, b, c, d\n",  # a name twice
    "case 0: return a;  // uv: a, b, c, d\ncase 0: return b;  // xy: a, b, c, d\n",  # a number twice
])
def test_a_malformed_table_is_refused(text):
    with pytest.raises(ValueError, match="group line"):
        read_groups(text)


def test_the_catalogue_offers_explain_exactly_where_the_chunk_is():
    for name, tech in CATALOGUE.items():
        assert explains(tech) == (EXPLAIN_CHUNK in tech.chunks), name
    assert {"normal-map", "dot3", "blinn", "height-bump", "ggsample09-bump", "parallax", "steep-parallax", "pom",
            "relief", "pom-learnopengl"} <= {n for n, t in CATALOGUE.items() if explains(t)}
