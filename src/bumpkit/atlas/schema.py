"""The atlas report's JSON Schema (``atlas.schema.json``, package data) and a validator
for the part of JSON Schema (draft 2020-12) it uses, so checking needs no dependency.

Supported keywords: ``type`` (a name or a list of names), ``properties``, ``required``,
``additionalProperties`` (false or a schema), ``items``, ``minItems``, ``enum``,
``const``, ``minimum``, ``maximum``, ``pattern``, ``$ref`` to ``#/$defs/NAME``, and the
annotations ``$schema``, ``$id``, ``title``, ``description``. A schema that uses any
other keyword is refused rather than half-checked.
"""

from __future__ import annotations

import json
import re
from importlib import resources

SCHEMA_FILE = "atlas.schema.json"
_ANNOTATIONS = {"$schema", "$id", "title", "description", "$defs"}
_KEYWORDS = {"type", "properties", "required", "additionalProperties", "items", "minItems", "enum", "const", "minimum",
             "maximum", "pattern", "$ref"} | _ANNOTATIONS


class SchemaError(ValueError):
    """The schema itself uses something this validator does not check."""


def schema_text() -> str:
    return resources.files("bumpkit.atlas").joinpath(SCHEMA_FILE).read_text(encoding="utf-8")


def load_schema() -> dict:
    return json.loads(schema_text())


def _is_type(value, name: str) -> bool:
    if name == "object":
        return isinstance(value, dict)
    if name == "array":
        return isinstance(value, list)
    if name == "string":
        return isinstance(value, str)
    if name == "boolean":
        return isinstance(value, bool)
    if name == "null":
        return value is None
    if name == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if name == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    raise SchemaError(f"unknown type {name!r}")


def _resolve(ref: str, root: dict) -> dict:
    prefix = "#/$defs/"
    if not ref.startswith(prefix) or ref[len(prefix):] not in root.get("$defs", {}):
        raise SchemaError(f"unsupported or missing $ref {ref!r}")
    return root["$defs"][ref[len(prefix):]]


def _check(value, schema: dict, root: dict, path: str, errors: list[str]) -> None:
    unknown = set(schema) - _KEYWORDS
    if unknown:
        raise SchemaError(f"schema at {path or '/'} uses unsupported keywords: {', '.join(sorted(unknown))}")
    if "$ref" in schema:
        _check(value, _resolve(schema["$ref"], root), root, path, errors)
    where = path or "/"
    if "type" in schema:
        names = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_is_type(value, n) for n in names):
            errors.append(f"{where}: expected {' or '.join(names)}, got {type(value).__name__}")
            return
    if "const" in schema and value != schema["const"]:
        errors.append(f"{where}: expected {schema['const']!r}, got {value!r}")
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{where}: {value!r} is not one of {schema['enum']}")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if "minimum" in schema and value < schema["minimum"]:
            errors.append(f"{where}: {value} is below the minimum {schema['minimum']}")
        if "maximum" in schema and value > schema["maximum"]:
            errors.append(f"{where}: {value} is above the maximum {schema['maximum']}")
    if isinstance(value, str) and "pattern" in schema and not re.search(schema["pattern"], value):
        errors.append(f"{where}: {value!r} does not match {schema['pattern']!r}")
    if isinstance(value, dict):
        for name in schema.get("required", ()):
            if name not in value:
                errors.append(f"{where}: missing required {name!r}")
        properties = schema.get("properties", {})
        extra = schema.get("additionalProperties", True)
        for name, item in value.items():
            if name in properties:
                _check(item, properties[name], root, f"{path}/{name}", errors)
            elif extra is False:
                errors.append(f"{where}: unexpected property {name!r}")
            elif isinstance(extra, dict):
                _check(item, extra, root, f"{path}/{name}", errors)
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            errors.append(f"{where}: {len(value)} items, fewer than {schema['minItems']}")
        if "items" in schema:
            for i, item in enumerate(value):
                _check(item, schema["items"], root, f"{path}/{i}", errors)


def validate(instance, schema: dict | None = None) -> list[str]:
    """Every way ``instance`` breaks ``schema`` (the atlas schema by default), as
    ``/json/pointer: problem`` lines; empty when it is valid."""
    schema = load_schema() if schema is None else schema
    errors: list[str] = []
    _check(instance, schema, schema, "", errors)
    return errors


__all__ = ["SCHEMA_FILE", "SchemaError", "load_schema", "schema_text", "validate"]
