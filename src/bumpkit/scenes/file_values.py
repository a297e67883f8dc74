"""A model file's own values drawn within bumpkit's parameter ranges, and said where they
are not: glTF allows numbers a slider does not offer (an ``alphaCutoff`` above 1, an
``ior`` of 20, a normal texture's scale of 12), which must neither be refused as if the
user had set a parameter nor changed silently."""

from __future__ import annotations

from bumpkit.i18n import N_, Text


def within_ranges(technique, values: dict, where: str) -> tuple[dict, list[Text]]:
    """``values`` (a material's parameter values for ``technique``) with each number
    outside its parameter's range moved to the range's nearest end, and one note per value
    moved naming ``where`` (the material), the parameter, the file's value and the drawn one."""
    parameters = {p.name: p for p in technique.all_parameters()}
    out, notes = dict(values), []
    for name, value in values.items():
        p = parameters.get(name)
        if p is None or isinstance(value, (str, bool)) or value is None:
            continue
        numbers = tuple(value) if isinstance(value, (tuple, list)) else (value,)
        drawn = tuple(min(max(float(v), p.minimum), p.maximum) for v in numbers)
        if drawn == tuple(float(v) for v in numbers):
            continue
        out[name] = drawn if isinstance(value, (tuple, list)) else drawn[0]
        notes.append(Text(N_("{where}: {parameter} {value} is drawn as {drawn} (bumpkit draws {low}..{high})"),
                          where=where, parameter=name, value=_shown(numbers), drawn=_shown(drawn),
                          low=f"{p.minimum:g}", high=f"{p.maximum:g}"))
    return out, notes


def _shown(numbers: tuple) -> str:
    return ",".join(f"{float(v):g}" for v in numbers)
