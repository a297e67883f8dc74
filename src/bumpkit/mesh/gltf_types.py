"""Every property of a glTF file's JSON has the type the specification gives it.

pygltflib parses glTF JSON into dataclasses without checking the values' types (some it
converts, some it passes on), so a file saying ``"count": "12"`` or ``"scale": [1, "x"]``
would reach the loaders, or be copied by the tangents command, as it is. This module
walks the file's JSON (the plain dict) once, against the type annotations of pygltflib's
own dataclasses (integers, numbers, strings, booleans, lists of them, nested objects;
vertex attributes are accessor indices; absent properties are left to the reader, which
knows the defaults and the required ones; a property given as null has no type and is
refused), and finds the first property with the wrong
type, or a negative byte offset, length, stride or count, so that the loaders can rely
on the types and every file is refused or read as a whole.
"""

from __future__ import annotations

import dataclasses
import functools
import types
import typing

import pygltflib

_NON_NEGATIVE = frozenset({"byteOffset", "byteLength", "byteStride", "count"})
_FREE_FORM = frozenset({"extras", "extensions"})  # application data: null is theirs to give
_NAMES = {int: "an integer", float: "a number", str: "a string", bool: "true or false"}


@functools.cache
def _hints(cls) -> dict:
    try:
        return typing.get_type_hints(cls)
    except Exception:  # an annotation pygltflib cannot resolve: use them as written
        return {field.name: field.type for field in dataclasses.fields(cls)}


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def type_problem(value, annotation=pygltflib.GLTF2, where: str = "the file") -> str | None:
    """The first property of the JSON ``value`` that does not match ``annotation``, as a
    phrase (``"accessors[3].count is '12', expected an integer"``), or None."""
    if annotation is typing.Any:
        return None
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(annotation) if a is not type(None)]
        if value is None and len(options) < len(typing.get_args(annotation)):
            return None
        problems = [type_problem(value, option, where) for option in options]
        return None if any(p is None for p in problems) else problems[0]
    if origin is list:
        if not isinstance(value, list):
            return f"{where} is {_show(value)}, expected a list"
        (item,) = typing.get_args(annotation) or (typing.Any,)
        for index, element in enumerate(value):
            problem = type_problem(element, item, f"{where}[{index}]")
            if problem:
                return problem
        return None
    if origin is dict or annotation is dict:
        return None if isinstance(value, dict) else f"{where} is {_show(value)}, expected an object"
    if annotation is pygltflib.Attributes:
        if not isinstance(value, dict):
            return f"{where} is {_show(value)}, expected an object of accessor indices"
        for name, index in value.items():
            if index is not None and (not isinstance(index, int) or isinstance(index, bool)):
                return f"{where}.{name} is {_show(index)}, expected an accessor index"
        return None
    if dataclasses.is_dataclass(annotation):
        if not isinstance(value, dict):
            return f"{where} is {_show(value)}, expected an object"
        for name, hint in _hints(annotation).items():
            if name not in value:
                continue  # absent: the reader knows the default, or that it is required
            field = value[name]
            if field is None:
                if name in _FREE_FORM:
                    continue
                return f"{where}.{name} is null" if where != "the file" else f"{name} is null"
            problem = type_problem(field, hint, f"{where}.{name}" if where != "the file" else name)
            if problem:
                return problem
            if name in _NON_NEGATIVE and isinstance(field, int) and field < 0:
                return f"{where}.{name} is {field}, expected a non-negative integer"
        return None
    if annotation in _NAMES:
        if annotation is float:
            ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        elif annotation is int:
            ok = isinstance(value, int) and not isinstance(value, bool)
        else:
            ok = isinstance(value, annotation)
        return None if ok else f"{where} is {_show(value)}, expected {_NAMES[annotation]}"
    return None  # a type this check does not know: left to the reader
