"""A preset's frame as data for the page: program, mesh, textures, camera, uniforms.

Everything comes from the objects ``bumpkit render`` draws with: the scene that
:func:`bumpkit.scenes.build` assembles for the preset, the technique's
:class:`~bumpkit.techniques.model.Binding`, its program recipe (translated by
:mod:`bumpkit.web.glsl_es`), the uniforms :func:`~bumpkit.render.uniforms.binding_uniforms`
gives, and the textures the native :class:`~bumpkit.render.renderer.Renderer` makes for
each sampler, read back level by level from the driver (so the mip levels are the ones
GL built, not a second mipmap filter). The page redoes only what changes with the URL:
the model matrix at time T and the projection of the frame's aspect
(``pages/matrices.js``, ggsample09's float32 formulas of :mod:`bumpkit.render.camera`).

What the page cannot draw yet, or WebGL2 cannot at all, is refused with a one-line
:class:`~bumpkit.web.glsl_es.NotDrawable` reason (the site's table lists them).
"""

from __future__ import annotations

import numpy as np

from bumpkit.gl.textures import SAMPLER_UNITS
from bumpkit.i18n import N_, Text
from bumpkit.techniques.model import Choice, Parameter
from bumpkit.web.blobs import Blobs
from bumpkit.web.glsl_es import NotDrawable, es_program
from bumpkit.web.variants import choice_variants, environment_part

_BYTES = {"f1": 1, "f2": 2, "f4": 4}
PRODUCTS = {"ambient_term": ("kamb", "lamb"), "diffuse_factor": ("kdiff", "ldiff"), "specular_factor": ("kspec", "lspec")}
"""The uniforms :func:`~bumpkit.render.uniforms.lighting_products` forms, K (x) L in float32,
and their factors: the page forms them again when a factor is set (a test holds the two equal)."""
GL_ENUMS = {0x2600: "NEAREST", 0x2601: "LINEAR", 0x2703: "LINEAR_MIPMAP_LINEAR", 0x2701: "LINEAR_MIPMAP_NEAREST",
            0x2702: "NEAREST_MIPMAP_LINEAR", 0x2700: "NEAREST_MIPMAP_NEAREST"}


DATA_OUTPUT = N_("a data output (hit-uv, explain), not a picture")
"""Why the page draws no technique that writes data: the reason of a preset and of a choice."""


def why_not_drawn(built) -> Text | None:
    """Why the page does not draw this built scene (None: it does)."""
    scene = built.scene
    try:
        es_program(built.binding.recipe(scene))
    except NotDrawable as reason:
        return reason.text
    for obj in scene.extras:
        other = obj.technique if not isinstance(obj.technique, str) else None
        if other is None:
            from bumpkit.techniques import get_technique

            other = get_technique(obj.technique)
        if other.passes or other.samples or other.patches:
            return Text(N_("a static object drawn with {technique}, which the page does not draw"), technique=other.name)
    if scene.background != "color":
        return Text(N_("the environment background: not yet in the page"))
    if built.binding.writes_data:
        return Text(DATA_OUTPUT)
    return None


def _matrix(m) -> list[float]:
    """A float32 4x4 row by row (``M[row, column]``), as :mod:`bumpkit.render.camera` holds it."""
    return [float(v) for v in np.asarray(m, np.float32).ravel()]


def texture_data(tex, blobs: Blobs, levels: int | None = None) -> dict:
    """A moderngl texture's texels, every level it samples (``levels``: the chain it was
    given, where that is shorter than the full one), with its sampling state."""
    import moderngl

    width, height = tex.size
    info = {"components": tex.components, "dtype": tex.dtype, "width": width, "height": height,
            "min": GL_ENUMS[tex.filter[0]], "mag": GL_ENUMS[tex.filter[1]]}
    width_bytes = _BYTES[tex.dtype]
    if isinstance(tex, moderngl.TextureCube):
        info["kind"] = "cube"
        info["faces"] = [blobs.put(tex.read(face, alignment=1), width=width_bytes) for face in range(6)]
        return info
    info["kind"] = "2d"
    info["repeat"] = [bool(tex.repeat_x), bool(tex.repeat_y)]
    if levels is None:
        levels = int(np.floor(np.log2(max(width, height)))) + 1 if "MIPMAP" in info["min"] else 1
    info["levels"] = [blobs.put(tex.read(level=level, alignment=1), width=width_bytes) for level in range(levels)]
    return info


def _draw(binding, recipe_scene, mesh, textures, renderer, blobs: Blobs, extra=None) -> dict:
    """One object (or one pass of it, ``extra`` its defines): its program in GLSL ES 3.00
    (the lighting as uniforms: the viewer's way, what the controls change), its mesh and
    the textures of the samplers it reads."""
    recipe = binding.recipe(recipe_scene, extra=extra)
    members = renderer.members(renderer.programs.get(recipe))  # the samplers the program really reads
    samplers = {}
    for name, unit in SAMPLER_UNITS.items():
        if name in members:
            tex = textures.get(name, **binding.texture_options.get(name, {}))
            samplers[name] = {"unit": unit, **texture_data(tex, blobs)}
    return {"program": es_program(recipe), "samplers": samplers, "mesh": mesh_data(mesh, blobs)}


def mesh_data(mesh, blobs: Blobs) -> dict:
    """A mesh's interleaved vertex rows and indices, with the attributes' layout."""
    rows = mesh.interleaved()
    layout = {name: [count, offset] for name, (count, offset) in mesh.attribute_layout().items()}
    return {"vertices": blobs.put(rows, width=4), "indices": blobs.put(np.asarray(mesh.indices, np.uint32), width=4),
            "stride": int(rows.shape[1]), "layout": layout, "count": int(np.asarray(mesh.indices).size)}


def _numbers(uniforms: dict) -> dict:
    return {name: [float(v) for v in np.atleast_1d(np.asarray(value, np.float64))] for name, value in uniforms.items()}


def static_draws(scene, renderer, blobs: Blobs) -> list[dict]:
    """The scene's static objects, each with its technique's program, mesh, textures,
    uniforms and fixed model matrix, as the Renderer draws them."""
    from bumpkit.render.draws import ObjectView
    from bumpkit.render.uniforms import binding_uniforms
    from bumpkit.techniques import get_technique

    draws = []
    for obj in scene.extras:
        tech = get_technique(obj.technique) if isinstance(obj.technique, str) else obj.technique
        obj_binding = tech.bind(dict(obj.params))
        view = ObjectView(obj, scene)  # what a recipe reads of the scene for a static object
        textures = renderer.textures_for(obj.maps, nz=scene.nz, normal_format="rgba8")
        draws.append({**_draw(obj_binding, view, obj.mesh, textures, renderer, blobs), "main": False,
                      "uniforms": _numbers(binding_uniforms(obj_binding, scene)), "blend": tech.blend,
                      "double_sided": bool(obj.double_sided), "model": _matrix(obj.model_matrix())})
    return draws


def stage_fields(scene) -> dict:
    """What the stage sets of a frame besides its objects: the camera (and its view
    matrix), the turning object's placement and spin, the cycle, the clear colour."""
    base = np.asarray(scene.base_model, np.float64).reshape(4, 4)
    camera = scene.camera
    return {
        "view": _matrix(camera.view()),
        "camera": {"fovy": float(camera.fovy), "near": float(camera.near), "far": float(camera.far),
                   "eye": [float(v) for v in camera.eye], "target": [float(v) for v in camera.target],
                   "up": [float(v) for v in camera.up]},
        "base_model": None if np.array_equal(base, np.identity(4)) else _matrix(base),
        "spin_rate": float(scene.spin_rate),
        "cycle_seconds": float(scene.cycle_seconds),
        "clear_color": [float(c) for c in scene.clear_color],
    }


def frame_data(built, renderer, blobs: Blobs) -> dict:
    """The page's description of ``built`` (a :class:`bumpkit.scenes.assembly.Built` of a
    preset on a built-in stage); :class:`NotDrawable` when :func:`why_not_drawn` says so.

    ``draws`` lists the scene's static objects (each with its technique's program, mesh,
    textures, uniforms and fixed model matrix, as the Renderer draws them) and the turning
    object (``"main": true``: drawn with the page's uniform values at the page's time); the
    page orders them as :meth:`~bumpkit.render.renderer.Renderer.render` does."""
    from bumpkit.render.uniforms import binding_uniforms

    reason = why_not_drawn(built)
    if reason is not None:
        raise NotDrawable(reason)
    scene, binding = built.scene, built.binding
    draws = static_draws(scene, renderer, blobs)
    textures = renderer.scene_textures(scene)
    if built.technique.passes:
        # multi-pass (emboss): each pass its own program, blended into a float target in turn
        for number, step in enumerate(built.technique.passes):
            draws.append({**_draw(binding, scene, scene.mesh, textures, renderer, blobs, extra=step.defines),
                          "main": True, "pass": number, "blend": step.blend, "double_sided": False})
    else:
        draws.append({**_draw(binding, scene, scene.mesh, textures, renderer, blobs), "main": True,
                      "blend": built.technique.blend, "double_sided": bool(scene.double_sided)})
    uniforms = _numbers(binding_uniforms(binding, scene))
    variants, variant_programs = choice_variants(built, renderer, blobs, draws[-1]["samplers"])
    settable = {p.name: {"components": p.components, "minimum": p.minimum, "maximum": p.maximum,
                         "direction": p.direction, "help": p.help, "default": uniforms.get(p.name)}
                for p in built.technique.all_parameters()
                if isinstance(p, Parameter) and p.uniform and p.texture is None and p.name in uniforms}
    return {
        "technique": built.technique.name,
        "draws": draws,
        "uniforms": uniforms,
        "parameters": settable,
        "products": {name: list(pair) for name, pair in PRODUCTS.items()},
        **stage_fields(scene),
        "choices": {p.name: {"options": list(p.options), "value": p.check(built.params.get(p.name, p.default)),
                             "help": p.help}
                    for p in built.technique.all_parameters() if isinstance(p, Choice)},
        "phase": float(built.phase),
        "passes": bool(built.technique.passes),
        "samples": int(built.technique.samples),
        "variants": variants,
        "variant_programs": variant_programs,
        **environment_part(built, variants, renderer, blobs),
    }
