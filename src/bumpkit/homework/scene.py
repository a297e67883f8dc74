"""Drawing a student's program in the ggsample09 scene: one frame, or a cycle of them."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from bumpkit.errors import InputError
from bumpkit.render import Renderer, Scene, SurfaceMaps, ggsample09_scene
from bumpkit.validation import DEFAULT_NZ
from bumpkit.i18n import N_, Text

# the textures the original program makes: its own normal map from the height map
ORIGINAL_MAPS = {"normal": {"material_normal_map": "ggsample09"}}


def homework_scene(maps: SurfaceMaps, *, nz: float = DEFAULT_NZ, normal_format: str = "rgba8") -> Scene:
    """ggsample09's scene (§10) with these maps, the normal map made with ``nz``."""
    try:
        return ggsample09_scene(maps, nz=nz, normal_format=normal_format)
    except ValueError as exc:
        raise InputError(str(exc)) from exc


def render_frame(renderer: Renderer, program, scene: Scene, phase: float) -> np.ndarray:
    """The frame at ggsample09's phase ``t`` as (H, W, 4) uint8, row 0 = top.

    No uniform is set beyond what the original sets (``mw``, ``mc``, ``mg``, the two
    samplers): a student's constants stay the student's. The normal map is the original
    program's own (y down, :func:`bumpkit.maps.ggsample09_normal_map`).
    """
    try:
        renderer.draw(program, scene, phase, texture_options=ORIGINAL_MAPS)
    except InputError:
        raise  # (a ValueError too) it says what it is about already
    except ValueError as exc:  # the height map or nz cannot make a normal map
        raise InputError(Text(N_("{name}: {exc}"), name=scene.maps.name, exc=exc)) from exc
    return renderer.read()


def is_blank(frame: np.ndarray, scene: Scene) -> bool:
    """True when every pixel is the clear colour: nothing was drawn."""
    clear = np.round(np.asarray(scene.clear_color) * 255.0).astype(np.uint8)
    return bool((frame == clear).all())


def cycle_phases(fps: float, seconds: float, cycle_seconds: float) -> list[float]:
    """Phases of the frames of an animation ``seconds`` long at ``fps``:
    ``t = fmod(i / fps, cycle) / cycle`` for frame i, as the original's clock gives."""
    from bumpkit.animation import frame_count

    count = frame_count(fps, seconds)
    return [math.fmod(i / fps, cycle_seconds) / cycle_seconds for i in range(count)]


def frames(renderer: Renderer, program, scene: Scene, phases) -> Iterator[np.ndarray]:
    for phase in phases:
        yield render_frame(renderer, program, scene, phase)
