"""The programs of the turning object's choices, one at a time, for the page's panel and
its ``set=choice:option``: each option of each choice of the technique, the others at the
frame's values, assembled and translated as the frame's own program is
(:func:`bumpkit.web.glsl_es.es_program`) and stored as a compressed blob; or the one-line
reason the page cannot switch to it (it shapes a texture the site made for the frame's
values, reads a map or the environment the frame has not loaded, writes data).

One at a time: every combination of a technique's choices is hundreds of programs (the
compile test builds them all), too many for a site of 10 MB.
"""

from __future__ import annotations

import json

from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
from bumpkit.techniques.model import Choice
from bumpkit.web.blobs import Blobs
from bumpkit.web.glsl_es import NotDrawable, es_program


def choice_variants(built, renderer, blobs: Blobs, samplers: dict) -> dict:
    """``{choice: {option: {"program": blob} | {"why": reason}}}`` for every option other
    than the frame's; ``samplers`` are the frame's main object's (what the page loaded)."""
    tech = built.technique
    if tech.passes:
        return {}
    out: dict[str, dict] = {}
    for p in (q for q in tech.all_parameters() if isinstance(q, Choice)):
        current = p.check(built.params.get(p.name, p.default))
        for option in p.options:
            if option != current:
                out.setdefault(p.name, {})[option] = _variant(built, renderer, blobs, samplers, {p.name: option})
    return out


def _variant(built, renderer, blobs: Blobs, samplers: dict, change: dict) -> dict:
    binding = built.technique.bind({**built.params, **change})
    if binding.writes_data:
        return {"why": "a data output (hit-uv, explain), not a picture"}
    if binding.texture_options != built.binding.texture_options:
        return {"why": "it changes how a texture is made (the site made them for the frame's values)"}
    recipe = binding.recipe(built.scene)
    try:
        program = es_program(recipe)
    except NotDrawable as reason:
        return {"why": str(reason)}
    members = renderer.members(renderer.programs.get(recipe))
    if ENVIRONMENT_SAMPLERS & members:
        return {"why": "the environment's light: not in the page yet"}
    missing = sorted(name for name in SAMPLER_UNITS if name in members and name not in samplers)
    if missing:
        return {"why": f"it reads {', '.join(missing)}, which this frame does not load"}
    return {"program": blobs.put(json.dumps(program, separators=(",", ":")).encode(), width=1)}
