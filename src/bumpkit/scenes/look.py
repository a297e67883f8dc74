"""How a scene is lit and seen beyond its technique: the glTF core's environment, what
shows behind the scene, and the camera's orbit (:class:`~bumpkit.scenes.framing.ViewRequest`)."""

from __future__ import annotations

from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text


def environment_choice(value: str | Path | None):
    """A scene's ``environment`` for ``default`` (or None), ``none``, or an equirectangular
    ``.hdr`` / ``.exr`` file (loaded here)."""
    if value is None or value == "default":
        return "default"
    if value == "none":
        return None
    from bumpkit.validation import require_file

    require_file(value, Text(N_("environment file")))  # the words every missing input file gets
    return load_environment(Path(value))


def load_environment(path: Path):
    """An :class:`~bumpkit.render.environment.Environment` from an equirectangular ``.hdr``
    (Radiance RGBE) or ``.exr`` (RGB or RGBA, alpha ignored) file, 2:1 wide; one-line
    :class:`InputError` otherwise."""
    import numpy as np

    from bumpkit.render.environment import Environment

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".hdr":
        from bumpkit.io.radiance_hdr import read_radiance_hdr

        pixels = read_radiance_hdr(path)
    elif suffix == ".exr":
        from bumpkit.io.float_images import read_float_image

        pixels = read_float_image(path)
        if pixels.shape[2] < 3:
            pixels = np.repeat(pixels[..., :1], 3, axis=2)
        pixels = pixels[..., :3]
    else:
        raise InputError(Text(N_("{path}: an environment must be an equirectangular .hdr or .exr file"), path=path))
    height, width = pixels.shape[:2]
    if width != 2 * height:
        raise InputError(Text(N_("{path}: an equirectangular environment is twice as wide as high, this one is "
                                 "{width}x{height}"), path=path, width=width, height=height))
    if height < 2:
        raise InputError(Text(N_("{path}: the environment is too small ({width}x{height}; at least 4x2)"),
                              path=path, width=width, height=height))
    if not np.isfinite(pixels).all() or (pixels < 0).any():
        raise InputError(Text(N_("{path}: the environment holds negative or non-finite radiance"), path=path))
    return Environment(np.ascontiguousarray(pixels, dtype=np.float32), name=path.name)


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
        raise InputError(Text(N_("--background env needs an environment (not --environment none)")))


def with_stage_view(scene, request):
    """A built-in stage's scene with its camera moved onto the orbit ``request`` asks for
    (a file's camera needs a model file)."""
    from dataclasses import replace

    from bumpkit.scenes.framing import orbit_camera

    return replace(scene, camera=orbit_camera(scene.camera, request)) if request.orbit else scene
