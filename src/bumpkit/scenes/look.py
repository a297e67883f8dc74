"""How a scene is lit and seen beyond its technique: the glTF core's environment, what
shows behind the scene, and the camera's orbit (:class:`~bumpkit.scenes.framing.ViewRequest`)."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import InputError


def environment_choice(value: str | Path | None):
    """A scene's ``environment`` for ``default`` (or None), ``none``, or an equirectangular
    ``.hdr`` / ``.exr`` file (loaded here)."""
    if value is None or value == "default":
        return "default"
    if value == "none":
        return None
    from bumpkit.render.environment import load_environment
    from bumpkit.validation import require_file

    require_file(value, "environment file")  # the words every missing input file gets
    return load_environment(Path(value))


def environment_path(value) -> Path | None:
    """The environment file named, if one is (an input a command must not overwrite)."""
    return Path(value) if value not in (None, "default", "none") else None


def with_look(scene, *, environment=None, background: str | None = None):
    """The scene with its environment (``default``, ``none``, a file) and background
    (``color``, or ``environment`` / ``env``; None keeps the scene's)."""
    from dataclasses import replace

    from bumpkit import validation

    env = environment_choice(environment)
    chosen = scene.background if background is None else validation.background(background)
    check_look(env, chosen)
    return replace(scene, environment=env, background=chosen)


def check_look(environment, background: str) -> None:
    """Refuse a background of the environment (the Scene's ``environment``) without one to show."""
    if background == "environment" and environment is None:
        raise InputError("--background env needs an environment (not --environment none)")


def with_stage_view(scene, request):
    """A built-in stage's scene with its camera moved onto the orbit ``request`` asks for
    (a file's camera needs a model file)."""
    from dataclasses import replace

    from bumpkit.scenes.framing import orbit_camera

    return replace(scene, camera=orbit_camera(scene.camera, request)) if request.orbit else scene
