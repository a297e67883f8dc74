"""The atlas's JSON Schema and the small validator that checks reports against it."""

import json

import pytest

from bumpkit.atlas.schema import SchemaError, load_schema, schema_text, validate

SCHEMA = {
    "type": "object",
    "required": ["a", "b"],
    "additionalProperties": False,
    "properties": {
        "a": {"type": "integer", "minimum": 1},
        "b": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/item"}},
        "c": {"type": ["number", "null"], "maximum": 1},
        "d": {"enum": ["x", "y"]},
        "e": {"const": "fixed"},
        "f": {"type": "object", "additionalProperties": {"type": "boolean"}},
    },
    "$defs": {"item": {"type": "string", "pattern": "^[0-9]+x[0-9]+$"}},
}


def test_a_valid_document():
    assert validate({"a": 2, "b": ["640x480"], "c": None, "d": "x", "e": "fixed", "f": {"k": True}}, SCHEMA) == []


@pytest.mark.parametrize(("document", "problem"), [
    ({"b": ["1x1"]}, "/: missing required 'a'"),
    ({"a": 0, "b": ["1x1"]}, "/a: 0 is below the minimum 1"),
    ({"a": 1.5, "b": ["1x1"]}, "/a: expected integer, got float"),
    ({"a": True, "b": ["1x1"]}, "/a: expected integer, got bool"),
    ({"a": 1, "b": []}, "/b: 0 items, fewer than 1"),
    ({"a": 1, "b": ["640 by 480"]}, "/b/0: '640 by 480' does not match"),
    ({"a": 1, "b": ["1x1"], "c": 2}, "/c: 2 is above the maximum 1"),
    ({"a": 1, "b": ["1x1"], "d": "z"}, "/d: 'z' is not one of"),
    ({"a": 1, "b": ["1x1"], "e": "other"}, "/e: expected 'fixed'"),
    ({"a": 1, "b": ["1x1"], "f": {"k": 1}}, "/f/k: expected boolean, got int"),
    ({"a": 1, "b": ["1x1"], "g": 0}, "/: unexpected property 'g'"),
])
def test_each_problem_is_reported(document, problem):
    errors = validate(document, SCHEMA)
    assert len(errors) == 1 and errors[0].startswith(problem)


def test_unsupported_keywords_are_refused():
    with pytest.raises(SchemaError, match="oneOf"):
        validate({}, {"oneOf": [{"type": "string"}]})
    with pytest.raises(SchemaError, match=r"\$ref"):
        validate(1, {"$ref": "#/$defs/missing"})


def test_the_atlas_schema_file_is_json_that_the_validator_understands():
    schema = load_schema()
    assert schema == json.loads(schema_text()) and schema["$id"] == "bumpkit-atlas/2"
    errors = validate({"schema": "bumpkit-atlas/2"}, schema)  # checks every keyword on the way
    assert "/: missing required 'entries'" in errors
