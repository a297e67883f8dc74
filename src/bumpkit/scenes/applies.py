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

from bumpkit.i18n import N_, Text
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
        raise NotApplicable(Text(N_("{path}: a model's materials read no height map; draw it with a technique that does "
                                    "(--technique pom, relief, parallax, displacement, height-bump ...)"), path=req.height))
    if "preset" in given and model:
        raise NotApplicable(Text(N_("{option}: a model file is drawn with its own materials; draw its technique on them "
                                    "with technique={technique} (--technique {technique})"),
                                 option=_shown("preset", req.preset.name), technique=req.preset.technique))
    if "allow_external_files" in given and req.model is None:
        raise NotApplicable(Text(N_("{option}: applies to a model file (mesh=FILE, --mesh FILE.gltf|glb|obj); a built-in "
                                    "stage reads no files"), option=_shown("allow_external_files", True)))
    if "file_scene" in given and req.model is None:
        raise NotApplicable(Text(N_("{option}: picks a scene of a model file (--mesh MODEL.gltf); a built-in stage has "
                                    "none"), option=_shown("file_scene", req.file_scene)))
    if "lights" in given and req.model is None:
        raise lights_without_model(req.lights)
    if "animation" in given and req.model is None:
        raise NotApplicable(Text(N_("{option}: picks an animation of a model file (--mesh MODEL.gltf); a built-in stage "
                                    "has none"), option=_shown("animation", req.animation)))
    if "camera" in given and req.model is None:
        raise NotApplicable(Text(N_("--camera picks a camera of a model file (--mesh MODEL.gltf); camera {camera}: a "
                                    "built-in stage has none (use view, distance, fov)"), camera=req.view.camera))


def lights_without_model(choice: str) -> NotApplicable:
    """``lights`` where no model file is drawn (a request's, the viewer's on a stage)."""
    return NotApplicable(Text(N_("{option}: chooses the lights of a model file (--mesh MODEL.gltf); a built-in stage "
                                 "has bumpkit's directional light only"), option=_shown("lights", choice)))


def check_built(built: Built, req: SceneRequest) -> None:
    """The rules that need the built scene: ``nz``, ``normal_format``, ``environment``, ``map_files``."""
    check_maps(built, req)
    check_animation(built, req)
    given = req.given
    made_from_heights = built.scene.maps.normal is None and built.technique.reads_normal_map
    for name, value in (("nz", req.nz), ("normal_format", req.normal_format)):
        if name in given and not made_from_heights:
            why = (Text(N_("{technique} reads no normal map"), technique=built.technique.name)
                   if not built.technique.reads_normal_map
                   else Text(N_("this scene's normal map is given (a file or the model's own)")))
            raise NotApplicable(Text(N_("{option}: shapes a normal map made from the height map, but {why}"),
                                     option=_shown(name, value), why=why))
    if "environment" in given:
        lighting = built.params.get("lighting", _default(built.technique, "lighting"))
        if lighting != "pbr" and built.scene.background != "environment":
            raise NotApplicable(Text(N_("{option}: lights the pbr core only, and {technique} is lit by {lighting} (add "
                                        "lighting=pbr, --lighting pbr, or background=env)"),
                                     option=_shown("environment", req.environment), technique=built.technique.name,
                                     lighting=lighting))


def check_animation(built: Built, req: SceneRequest) -> None:
    """``animation`` on a model file without animations."""
    if "animation" in req.given and not built.animations:
        raise NotApplicable(Text(N_("{option}: {model} has no animation"), option=_shown("animation", req.animation),
                                 model=built.model))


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
            raise NotApplicable(Text(N_("map {kind}={path} (--map): stands for the textures of the material's layers "
                                        "({textures}), and {technique} draws none of them"), kind=kind, path=path,
                                     textures=textures, technique=built.technique.name))
        readers = sorted(k.name for k in MAP_KINDS.values()
                         if k.sampler in reads and k.owner == "material" and _layer_map_read(built, k.name))
        raise NotApplicable(Text(N_("map {kind}={path} (--map): {technique} reads no {kind} map (it reads {kinds}); draw "
                                    "it with a technique that does"), kind=kind, path=path, technique=built.technique.name,
                                 kinds=", ".join(readers) if readers else Text(N_("none"))))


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
        raise NotApplicable(Text(N_("{option}: is the fraction of the 5 s cycle, and nothing in this scene reads it; pose "
                                    "the model's animation with seconds (--seconds SECONDS)"), option=_shown("time", req.time)))
    value = req.time if name == "time" else req.seconds
    raise NotApplicable(Text(N_("{option}: nothing in this scene moves (the object does not turn and {technique} reads "
                                "no clock), so every time draws the same picture"), option=_shown(name, value),
                             technique=built.technique.name))


def _default(technique, name: str):
    try:
        return technique.parameter(name).default
    except (KeyError, ValueError, LookupError):
        return None
