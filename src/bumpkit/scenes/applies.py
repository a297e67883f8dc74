"""Where a scene choice applies: one table of the rules (:data:`RULES`), so that no choice
is silently ignored. A choice given where it would change nothing is refused in one line
naming it (the command line's option and the library's keyword share the name).

:func:`check_request` applies the rules that need nothing read (from
:func:`bumpkit.scenes.request`), :func:`check_built` those that need the built scene
(from :meth:`~bumpkit.scenes.SceneRequest.build`), :func:`check_clock` the time rule, with the
renderer that compiles the program. ``material`` given with a model file is not refused: it
puts the built-in maps on the file's first mesh (:func:`bumpkit.scenes.maps.with_material`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bumpkit.scenes.settings import ParameterError

if TYPE_CHECKING:
    from bumpkit.scenes.assembly import Built, SceneRequest

def _rules() -> dict[str, str]:
    from bumpkit.scenes.options import SCENE_OPTIONS

    rules: dict[str, list[str]] = {}
    for option in SCENE_OPTIONS:
        if option.applies is not None:
            rules.setdefault(option.applies, []).append(option.name)
    return {", ".join(names): when for when, names in rules.items()}


RULES: dict[str, str] = _rules()
"""Scene choices (keywords, those of one rule together; the option is ``--`` and the name
with dashes) -> when they apply: each option's ``applies`` (:mod:`bumpkit.scenes.options`)."""

class NotApplicable(ParameterError):
    """A choice the caller gave where it changes nothing: on the command line a usage error
    (exit status 2), as a refused parameter value is."""


def _shown(name: str, value) -> str:
    """``nz 2 (--nz)``: the keyword, its value and the command line's option."""
    from bumpkit.scenes.options import OPTIONS

    shown = f"{value:g}" if isinstance(value, float) else value
    option = OPTIONS[name].flag
    given_a_value = value is not None and value is not True  # 1 == True: a flag's True is no value
    return f"{name} {shown} ({option})" if given_a_value else f"{name} ({option})"


def check_request(req: SceneRequest, *, materials: bool = True, technique: str | None = None) -> None:
    """The rules that need nothing read: ``preset``, ``height`` on a model, ``allow_external_files``,
    ``camera`` (``technique``: the one asked for, if any)."""
    given = req.given
    model = req.model is not None and materials
    if model and req.height is not None and technique is None:
        raise NotApplicable(f"{req.height}: a model's materials read no height map; draw it with a technique that does "
                            "(--technique pom, relief, parallax, displacement, height-bump ...)")
    if "preset" in given and model:
        raise NotApplicable(f"{_shown('preset', req.preset.name)}: a model file is drawn with its own materials; draw its "
                         f"technique on them with technique={req.preset.technique} (--technique {req.preset.technique})")
    if "allow_external_files" in given and req.model is None:
        raise NotApplicable(f"{_shown('allow_external_files', True)}: applies to a model file (mesh=FILE, "
                         "--mesh FILE.gltf|glb|obj); a built-in stage reads no files")
    if "file_scene" in given and req.model is None:
        raise NotApplicable(f"{_shown('file_scene', req.file_scene)}: picks a scene of a model file "
                            "(--mesh MODEL.gltf); a built-in stage has none")
    if "lights" in given and req.model is None:
        raise lights_without_model(req.lights)
    if "animation" in given and req.model is None:
        raise NotApplicable(f"{_shown('animation', req.animation)}: picks an animation of a model file "
                            "(--mesh MODEL.gltf); a built-in stage has none")
    if "camera" in given and req.model is None:
        raise NotApplicable(f"--camera picks a camera of a model file (--mesh MODEL.gltf); camera {req.view.camera}: "
                         "a built-in stage has none (use view, distance, fov)")


def lights_without_model(choice: str) -> NotApplicable:
    """``lights`` where no model file is drawn (a request's, the viewer's on a stage)."""
    return NotApplicable(f"{_shown('lights', choice)}: chooses the lights of a model file "
                         "(--mesh MODEL.gltf); a built-in stage has bumpkit's directional light only")


def check_built(built: Built, req: SceneRequest) -> None:
    """The rules that need the built scene: ``nz``, ``normal_format``, ``environment``, ``map_files``."""
    check_maps(built, req)
    check_animation(built, req)
    given = req.given
    made_from_heights = built.scene.maps.normal is None and built.technique.reads_normal_map
    for name, value in (("nz", req.nz), ("normal_format", req.normal_format)):
        if name in given and not made_from_heights:
            why = (f"{built.technique.name} reads no normal map" if not built.technique.reads_normal_map
                   else "this scene's normal map is given (a file or the model's own)")
            raise NotApplicable(f"{_shown(name, value)}: shapes a normal map made from the height map, but {why}")
    if "environment" in given:
        lighting = built.params.get("lighting", _default(built.technique, "lighting"))
        if lighting != "pbr" and built.scene.background != "environment":
            raise NotApplicable(f"{_shown('environment', req.environment)}: lights the pbr core only, and {built.technique.name} "
                             f"is lit by {lighting} (add lighting=pbr, --lighting pbr, or background=env)")


def check_animation(built: Built, req: SceneRequest) -> None:
    """``animation`` on a model file without animations."""
    if "animation" in req.given and not built.animations:
        raise NotApplicable(f"{_shown('animation', req.animation)}: {built.model} has no animation")


def check_maps(built: Built, req: SceneRequest) -> None:
    """``map_files``: each kind given (``--map KIND=FILE``; its short forms ``--color``,
    ``--height``, ``--normal`` have their own rules) is read by the technique drawn (its
    chunks' declared maps, :attr:`~bumpkit.techniques.model.Technique.samplers`)."""
    from bumpkit.map_kinds import MAP_KINDS
    from bumpkit.scenes.maps import MAP_KINDS as SHORT_FORMS

    reads = built.technique.samplers
    for kind, path in req.map_files or ():
        if kind in dict(SHORT_FORMS) or (MAP_KINDS[kind].sampler in reads and _layer_map_read(built, kind)):
            continue
        if MAP_KINDS[kind].sampler in reads:  # a packed layer map the material has no texture for
            from bumpkit.scenes.layer_maps import packed_textures

            textures = ", ".join(field.removesuffix("_texture") for field in packed_textures(kind))
            raise NotApplicable(f"map {kind}={path} (--map): stands for the textures of the material's layers "
                                f"({textures}), and {built.technique.name} draws none of them")
        readers = sorted(k.name for k in MAP_KINDS.values()
                         if k.sampler in reads and k.owner == "material" and _layer_map_read(built, k.name))
        raise NotApplicable(f"map {kind}={path} (--map): {built.technique.name} reads no {kind} map (it reads "
                            f"{', '.join(readers) or 'none'}); draw it with a technique that does")


def _layer_map_read(built: Built, kind: str) -> bool:
    """Whether the program drawn reads the packed layer map ``kind`` (True for any other
    kind): one of its layer textures' defines is on (bumpkit.techniques.material_layers
    LAYER_MAPS), whose textures pack into it (bumpkit.scenes.layer_maps.PACKED_KINDS)."""
    from bumpkit.scenes.layer_maps import PACKED_KINDS, packed_textures
    from bumpkit.techniques.material_layers import LAYER_MAPS

    if kind not in PACKED_KINDS:
        return True
    packed = set(packed_textures(kind))
    defines = dict(built.binding.recipe(built.scene).defines)
    return any(define in defines and packed & set(fields) for define, (_, fields) in LAYER_MAPS.items())


def moves(scene, technique, renderer) -> bool:
    """Whether anything in ``scene`` drawn with ``technique`` changes with the time: the
    object turns, or a program that draws it reads the clock (:meth:`Renderer.reads_clock`)."""
    return scene.turns_per_cycle != 0 or renderer.reads_clock(scene, technique)


def check_clock(built: Built, req: SceneRequest, renderer) -> None:
    """The time rule: ``time`` or ``seconds`` given for a scene where nothing moves (a
    model file posed by its animation moves with ``seconds``)."""
    name = "time" if "time" in req.given else "seconds" if "seconds" in req.given else None
    if name is None or (name == "seconds" and built.animations) or moves(built.scene, built.binding, renderer):
        return
    if built.animations:
        raise NotApplicable(f"{_shown('time', req.time)}: is the fraction of the 5 s cycle, and nothing in this scene "
                            f"reads it; pose the model's animation with seconds (--seconds SECONDS)")
    value = req.time if name == "time" else req.seconds
    raise NotApplicable(f"{_shown(name, value)}: nothing in this scene moves (the object does not turn and "
                     f"{built.technique.name} reads no clock), so every time draws the same picture")


def _default(technique, name: str):
    try:
        return technique.parameter(name).default
    except (KeyError, ValueError, LookupError):
        return None
