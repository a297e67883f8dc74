"""Which lights light a model file (``--lights``, docs/reference/lighting.md#the-files-lights):
``file``, its own (glTF ``KHR_lights_punctual``, :mod:`bumpkit.mesh.gltf_lights`);
``default``, bumpkit's directional light (``light_eye``) as for every other scene; ``both``.
Not given: ``file`` where the file has lights and the technique shades with the lighting
core, as the Khronos sample viewer does, else ``default``; a note says which.

Refused, in one line: the choice for a built-in stage (:mod:`bumpkit.scenes.applies`) or a
file without lights (nothing to choose from), ``file`` or ``both`` for a technique that
shades by its own rule from the directional light (its chunk takes the ``STAGE_SHADE``
slot: Gouraud, Dot3, emboss).
"""

from __future__ import annotations

from dataclasses import replace

from bumpkit.i18n import N_, Text


def shades_with_core(technique) -> bool:
    """Whether ``technique``'s programs light the surface with the lighting core
    (``shade_surface``, where the file's lights are), not by a chunk's own rule."""
    return not any(chunk.slot == "STAGE_SHADE" for chunk in technique.chunks)


def with_file_lights(scene, lights, choice: str | None, technique, source) -> tuple[object, str | None]:
    """(``scene`` lit as ``choice`` asks, the note for the default or None). ``lights``: the
    file's (world space); ``technique``: the one drawing the scene's own object."""
    from bumpkit.scenes.applies import NotApplicable

    count = _count(lights)
    if choice is not None:
        if not lights:
            raise NotApplicable(Text(N_("lights {choice} (--lights): {model} has no lights (KHR_lights_punctual); it is "
                                        "lit by bumpkit's directional light"), choice=choice, model=source.name))
        if choice != "default" and not shades_with_core(technique):
            raise NotApplicable(Text(N_("lights {choice} (--lights): {technique} shades by its own rule from the directional "
                                        "light only; draw the {count} of {model} with a technique that shades with the "
                                        "lighting core (its own materials, phong, normal-map, pom ...)"),
                                     choice=choice, technique=technique.name, count=count, model=source.name))
        return _lit(scene, lights, choice), None
    if not lights:
        return scene, None
    names = _names(lights)
    if not shades_with_core(technique):
        return scene, Text(N_("lit by bumpkit's directional light: {technique} shades by its own rule, without the "
                              "file's {count} ({names})"), technique=technique.name, count=count, names=names)
    return _lit(scene, lights, "file"), Text(N_("lit by the file's {count} (KHR_lights_punctual: {names}); --lights "
                                                "default|both for bumpkit's directional light instead or beside"),
                                             count=count, names=names)


def chosen_lights(scene) -> str:
    """The choice ``scene`` is lit as: ``default`` (no file lights), ``file`` or ``both``."""
    if not scene.lights:
        return "default"
    return "both" if scene.default_light else "file"


def lights_used(scene) -> str:
    """One line naming the lights ``scene`` is lit by (the viewer's panel says it)."""
    own = "bumpkit's directional light"
    if not scene.lights:
        return own
    theirs = f"the file's {_count(scene.lights)} ({_names(scene.lights)})"
    return f"{theirs} and {own}" if scene.default_light else theirs


def _count(lights) -> Text:
    return Text(N_("1 light")) if len(lights) == 1 else Text(N_("{count} lights"), count=len(lights))


def _names(lights) -> str:
    return ", ".join(f"{light.name} ({light.kind})" for light in lights)


def _lit(scene, lights, choice: str):
    if choice == "default":
        return scene
    return replace(scene, lights=tuple(lights), default_light=choice == "both")
