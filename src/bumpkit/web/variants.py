"""The programs of the turning object's choices, one at a time, for the page's panel and
its ``set=choice:option``: each option of each choice of the technique, the others at the
frame's values, assembled and translated as the frame's own program is
(:func:`bumpkit.web.glsl_es.es_program`) and stored in one compressed blob; or the one-line
reason the page cannot switch to it (it shapes a texture the site made for the frame's
values, reads a map the frame has not loaded, writes data).

``lighting=pbr`` (the glTF core) reads the colour map in linear light and lights with the
scene's environment. The page decodes the colour map's 8-bit texels it loaded on the GPU
(``"srgb"``: uploaded as ``SRGB8_ALPHA8``, as the native renderer uploads an 8-bit sRGB
map; it makes the built-in materials' half floats from their float colour, which differs
by the 8-bit rounding) and the frame carries the environment's textures and values
(:func:`environment_part`).

One at a time: every combination of a technique's choices is hundreds of programs (the
compile test builds them all), too many for a site of 10 MB.
"""

from __future__ import annotations

import json

import numpy as np

from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
from bumpkit.i18n import N_, Text
from bumpkit.techniques.model import Choice
from bumpkit.web.blobs import Blobs
from bumpkit.web.glsl_es import NotDrawable, es_program


def choice_variants(built, renderer, blobs: Blobs, samplers: dict) -> tuple[dict, dict | None]:
    """``{choice: {option: {"program": k} | {"why": reason}}}`` for every option other than
    the frame's, and the blob of the programs, a JSON list (``k`` the index in it), or
    None; ``samplers`` are the frame's main object's (what the page loaded). One blob for
    all: the programs differ in a few lines, and compressed together they take a quarter
    of what they take apart."""
    tech = built.technique
    if tech.passes:
        return {}, None
    out: dict[str, dict] = {}
    programs: list[dict] = []
    for p in (q for q in tech.all_parameters() if isinstance(q, Choice)):
        current = p.check(built.params.get(p.name, p.default))
        for option in p.options:
            if option != current:
                variant = _variant(built, renderer, samplers, {p.name: option})
                if "program" in variant:
                    programs.append(variant["program"])
                    variant["program"] = len(programs) - 1
                out.setdefault(p.name, {})[option] = variant
    if not programs:
        return out, None
    return out, blobs.put(json.dumps(programs, separators=(",", ":")).encode(), width=1)


def _variant(built, renderer, samplers: dict, change: dict) -> dict:
    binding = built.technique.bind({**built.params, **change})
    if binding.writes_data:
        from bumpkit.web.scene_data import DATA_OUTPUT

        return {"why": Text(DATA_OUTPUT)}
    recipe = binding.recipe(built.scene)
    try:
        program = es_program(recipe)
    except NotDrawable as reason:
        return {"why": reason.text}
    members = renderer.members(renderer.programs.get(recipe))
    srgb = []
    for name in sorted(SAMPLER_UNITS.keys() & members - ENVIRONMENT_SAMPLERS):
        old, new = built.binding.texture_options.get(name, {}), binding.texture_options.get(name, {})
        if old == new:
            continue
        if _decoded_on_the_gpu(name, old, new, samplers):
            srgb.append(name)
        else:
            return {"why": Text(N_("it changes how a texture is made (the site made them for the frame's values)"))}
    missing = sorted(name for name in SAMPLER_UNITS if name in members and name not in samplers
                     and name not in ENVIRONMENT_SAMPLERS)
    if missing:
        return {"why": Text(N_("it reads {samplers}, which this frame does not load"), samplers=", ".join(missing))}
    out = {"program": program}
    if srgb:
        out["srgb"] = srgb
    if ENVIRONMENT_SAMPLERS & members:
        out["environment"] = True
    return out


def _decoded_on_the_gpu(name: str, old: dict, new: dict, samplers: dict) -> bool:
    """True where the only change is reading an sRGB kind's map in linear light and the
    frame loaded it as 8-bit RGBA: the page decodes those texels on the GPU."""
    from bumpkit.map_kinds import kind_of_sampler

    info = samplers.get(name)
    return (kind_of_sampler(name).colour_space == "srgb" and bool(new.get("linear"))
            and {k: v for k, v in new.items() if k != "linear"} == {k: v for k, v in old.items() if k != "linear"}
            and info is not None and info["dtype"] == "f1" and info["components"] == 4 and info["kind"] == "2d")


def environment_part(built, variants: dict, renderer, blobs: Blobs) -> dict:
    """``{"environment": ...}`` where one of the ``variants`` (:func:`choice_variants`) lights
    with the scene's environment: its
    prefiltered chain and split-sum table (each sampler's data), the nine irradiance
    coefficients and the chain's level count, as
    :func:`~bumpkit.render.environment_textures.bind_environment` gives them; else ``{}``."""
    from bumpkit.render.environment import resolve
    from bumpkit.render.environment_textures import EnvironmentTextures
    from bumpkit.web.scene_data import texture_data

    if not any(v.get("environment") for options in variants.values() for v in options.values()):
        return {}
    if resolve(built.scene.environment) is None:
        return {}
    made = EnvironmentTextures(renderer.ctx)
    try:
        env = made.get(built.scene)
        samplers = {name: {"unit": SAMPLER_UNITS[name], **texture_data(env[name], blobs, levels=1)}
                    for name in sorted(ENVIRONMENT_SAMPLERS)}
        # the chain's levels as they were uploaded (half floats made by numpy, stored as
        # they are): moderngl reads back only the levels it made itself
        chain = resolve(built.scene.environment).lighting().specular
        levels = [blobs.put(np.ascontiguousarray(level, np.float32).astype(np.float16), width=2) for level in chain]
        assert levels[0] == samplers["environment_specular"]["levels"][0], "the chain's base is not the texture's"
        samplers["environment_specular"]["levels"] = levels
        coefficients = [float(v) for v in np.frombuffer(env["sh_irradiance"], np.float32)]
        return {"environment": {"samplers": samplers, "sh_irradiance": coefficients,
                                "environment_levels": float(env["environment_levels"])}}
    finally:
        made.release()
