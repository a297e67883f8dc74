"""Everything the viewer shows, as plain data, and the actions that change it.

No OpenGL here: the panel, the keyboard, the mouse, dropped files and ``--script`` all
change the picture through these methods, and the tests call them directly. Actions raise
:class:`~bumpkit.errors.BumpkitError` for bad input; the panel shows the message, a script
stops with it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from bumpkit import validation
from bumpkit.errors import InputError
from bumpkit.mesh import Mesh
from bumpkit.render.scene import Scene, SurfaceMaps
from bumpkit.techniques import CATALOGUE, Technique, get_technique
from bumpkit.techniques.lighting import LIGHT_EYE
from bumpkit.viewer import light as light_math
from bumpkit.viewer import sources
from bumpkit.viewer.clock import AnimationClock
from bumpkit.viewer.orbit import Orbit

SIDES = ("left", "right")
DROP_TARGETS = ("auto", "color", "height")
LIGHT = "light_eye"
"""The lighting parameter the Light section edits; each half has its own (a comparison may
differ in it), and the Light section moves both unless told one."""


@dataclass
class Side:
    """One half of the comparison: a technique, the parameter values set for it (kept per
    technique, so switching away and back keeps them) and the light it is lit by."""

    technique: str
    light: tuple[float, float, float]
    values: dict[str, dict[str, object]] = field(default_factory=dict)

    def __post_init__(self):
        get_technique(self.technique)
        self.home_light = self.light

    @property
    def spec(self) -> Technique:
        return get_technique(self.technique)

    def value(self, name: str):
        """The current value of a parameter (set, or its default)."""
        if name == LIGHT:
            return self.light
        return self.values.get(self.technique, {}).get(name, self.spec.parameter(name).default)

    def params(self) -> dict[str, object]:
        """What the Renderer gets: the values set for the current technique, and the light."""
        return {**self.values.get(self.technique, {}), LIGHT: self.light}

    def select(self, name: str) -> None:
        get_technique(name)
        self.technique = name

    def set_param(self, name: str, value) -> None:
        """Set a parameter (a number, a vector or comma list, a choice's option name),
        checked against its range."""
        checked = self.spec.parameter(name).check(value)
        if name == LIGHT:
            self.set_light(checked)
        else:
            self.values.setdefault(self.technique, {})[name] = checked

    def set_light(self, direction) -> None:
        """The light's direction, checked as every ``light_eye`` is (three finite numbers in
        range, not all zero)."""
        self.light = LIGHT_EYE.check(direction)

    def reset_params(self) -> None:
        self.values.pop(self.technique, None)


def make_side(technique: str, params: dict | None, light) -> Side:
    """A half with a technique and parameter values (a ``light_eye`` among them lights it)."""
    params = dict(params or {})
    side = Side(technique, LIGHT_EYE.check(light))
    if LIGHT in params:
        side.set_param(LIGHT, params.pop(LIGHT))
        side.home_light = side.light
    for name, value in params.items():
        side.set_param(name, value)
    return side


def other_technique(name: str) -> str:
    """The first catalogue technique that is not ``name`` (the split view's first partner)."""
    return next((t for t in CATALOGUE if t != name), name)


@dataclass(frozen=True)
class Message:
    text: str
    error: bool
    at: float


@dataclass
class ScreenshotRequest:
    kind: str                # "window" (what you see, panel included) or "view" (the frame only)
    path: Path | None        # None: the next free name in the screenshot folder
    strict: bool = False     # a script's: a failure stops the script instead of a panel message


@dataclass
class ViewerState:
    base_scene: Scene
    left: Side
    right: Side
    mesh_choices: tuple[sources.MeshChoice, ...]
    mesh_name: str = "sphere"
    split: bool = False
    divider: float = 0.5
    clock: AnimationClock = field(default_factory=AnimationClock)
    light_sides: str = "both"
    panel_visible: bool = True
    watch_shaders: bool = True
    drop_target: str = "auto"
    map_files: list[Path] = field(default_factory=list)
    screenshots: list[ScreenshotRequest] = field(default_factory=list)
    saved: list[Path] = field(default_factory=list)
    quit_requested: bool = False
    message: Message | None = None
    allow_external_files: bool = False  # model files may read files outside their folder

    def __post_init__(self):
        self.maps: SurfaceMaps = self.base_scene.maps
        self.stage: dict = {name: getattr(self.base_scene, name) for name in sources.STAGE_FIELDS}
        self.orbit = Orbit(home=self.base_scene.camera)
        self.clock.cycle_seconds = self.base_scene.cycle_seconds

    # --- what is drawn -----------------------------------------------------------------
    @property
    def mesh(self) -> Mesh:
        return self.stage["mesh"]

    def scene(self) -> Scene:
        """This frame's scene: the base scene with the chosen maps, mesh (stage) and camera
        (the light is each half's ``light_eye`` parameter)."""
        return replace(self.base_scene, **{**self.stage, "camera": self.orbit.camera()}, maps=self.maps)

    def side(self, name: str) -> Side:
        if name not in SIDES:
            raise InputError(f"side {name!r}: choose left or right")
        return self.left if name == "left" else self.right

    def visible_sides(self) -> tuple[str, ...]:
        return SIDES if self.split else SIDES[:1]

    # --- techniques and the comparison -------------------------------------------------
    def set_technique(self, side: str, name: str) -> None:
        self.side(side).select(name)

    def set_param(self, side: str, name: str, value) -> None:
        self.side(side).set_param(name, value)

    def set_split(self, on) -> None:
        self.split = validation.boolean(on, "split")

    def set_divider(self, fraction) -> None:
        """Where the halves meet, as a fraction of the view's width."""
        self.divider = validation.number(fraction, "divider", low=0.0, high=1.0)

    def swap_sides(self) -> None:
        self.left, self.right = self.right, self.left

    # --- light, camera, animation ------------------------------------------------------
    def light_targets(self) -> tuple[Side, ...]:
        """The halves the Light section moves: both, or one of them (to compare lights)."""
        if not self.split or self.light_sides == "both":
            return (self.left, self.right)
        return (self.side(self.light_sides),)

    def set_light_sides(self, which: str) -> None:
        if which not in ("both", *SIDES):
            raise InputError(f"light for {which!r}: choose both, left or right")
        self.light_sides = which

    @property
    def light(self) -> tuple[float, float, float]:
        """The light the Light section shows: that of the first half it moves."""
        return self.light_targets()[0].light

    def set_light(self, direction) -> None:
        for side in self.light_targets():
            side.set_light(direction)

    def set_light_angles(self, azimuth: float, elevation: float) -> None:
        """Radians; see :mod:`bumpkit.viewer.light`."""
        self.set_light(light_math.direction_of(azimuth, elevation))

    def light_angles(self) -> tuple[float, float]:
        return light_math.angles_of(self.light)

    def reset_light(self) -> None:
        for side in self.light_targets():
            side.light = side.home_light

    def reset_camera(self) -> None:
        self.orbit = Orbit(home=self.stage["camera"])

    def frame_mesh(self) -> None:
        center, radius = sources.bounding_sphere(self.mesh)
        self.orbit = self.orbit.framing(center, radius)

    def toggle_play(self) -> None:
        self.clock.playing = not self.clock.playing

    # --- maps and mesh -----------------------------------------------------------------
    def use_material(self, name: str) -> None:
        self.maps = sources.builtin_material(name)

    def load_color(self, path) -> None:
        path = Path(path)
        self.maps = sources.with_color_file(self.maps, path)
        self.map_files.append(path)
        self.notify(f"colour map: {path}")

    def load_height(self, path) -> None:
        path = Path(path)
        self.maps = sources.with_height_file(self.maps, path)
        self.map_files.append(path)
        self.notify(f"height map: {path}")

    def set_drop_target(self, target: str) -> None:
        if target not in DROP_TARGETS:
            raise InputError(f"drop target {target!r}: choose from {', '.join(DROP_TARGETS)}")
        self.drop_target = target

    def drop(self, path) -> None:
        """A file dropped on the window: a model replaces the mesh, an image a map (the
        panel's drop target, or by its content when that is "auto")."""
        path = Path(path)
        if sources.is_model_file(path):
            self.set_mesh(str(path))
            return
        kind = self.drop_target if self.drop_target != "auto" else sources.dropped_map_kind(path)
        (self.load_height if kind == "height" else self.load_color)(path)

    def set_mesh(self, spec: str) -> None:
        """A mesh choice's name or a model file. The camera goes to the new stage's home; a
        model is framed (files come in any size and place)."""
        name, stage = sources.resolve_mesh(spec, self.mesh_choices, allow_external_files=self.allow_external_files)
        self.mesh_name, self.stage = name, stage
        self.reset_camera()
        if name not in {c.name for c in self.mesh_choices}:
            self.frame_mesh()

    def mesh_loader_available(self) -> bool:
        import bumpkit.mesh

        return hasattr(bumpkit.mesh, "load_model")

    # --- requests the frame loop carries out -------------------------------------------
    def request_screenshot(self, kind: str = "window", path=None, *, strict: bool = False) -> None:
        if kind not in ("window", "view"):
            raise InputError(f"screenshot kind {kind!r}: choose window or view")
        self.screenshots.append(ScreenshotRequest(kind, Path(path) if path is not None else None, strict))

    def request_quit(self) -> None:
        self.quit_requested = True

    def notify(self, text: str, *, error: bool = False) -> None:
        self.message = Message(" ".join(str(text).split()), error, time.monotonic())

    def protected_paths(self) -> list[Path]:
        """Inputs a screenshot must never overwrite."""
        return list(self.map_files)

    def snapshot(self) -> dict:
        """The state as JSON-ready data (``save-state`` in scripts; the tests read it)."""
        azimuth, elevation = self.light_angles()

        def plain(value):
            return list(value) if isinstance(value, tuple) else value

        return {
            "sides": {name: {"technique": self.side(name).technique,
                             "params": {k: plain(v) for k, v in self.side(name).params().items() if k != LIGHT},
                             "light": list(self.side(name).light)} for name in SIDES},
            "split": self.split,
            "divider": self.divider,
            "phase": self.clock.phase,
            "playing": self.clock.playing,
            "speed": self.clock.speed,
            "light": list(self.light),
            "light_degrees": [math.degrees(azimuth), math.degrees(elevation)],
            "camera": {"eye": list(self.orbit.eye()), "target": list(self.orbit.target), "distance": self.orbit.distance},
            "maps": self.maps.name,
            "mesh": self.mesh_name,
            "panel": self.panel_visible,
            "saved": [str(p) for p in self.saved],
        }


def initial_state(scene: Scene, *, left: tuple[str, dict], right: tuple[str, dict] | None = None, split: bool = False,
                  stage_name: str = "sphere", mesh: str | None = None, playing: bool = True,
                  phase: float = 0.0, allow_external_files: bool = False) -> ViewerState:
    """The state a viewer starts in: ``left`` / ``right`` are (technique, parameter values);
    without ``right`` the right half starts as another technique. ``scene`` was built on
    the stage ``stage_name``; ``mesh`` replaces it. Bad choices (technique,
    parameter, mesh) raise :class:`InputError` before any window opens."""
    choices, warning = sources.mesh_choices()
    left_side = make_side(*left, scene.light_eye)
    right_side = make_side(*right, scene.light_eye) if right else Side(other_technique(left[0]), left_side.light)
    state = ViewerState(base_scene=scene, left=left_side, right=right_side, mesh_choices=choices,
                        mesh_name=stage_name, split=split, clock=AnimationClock(phase=float(phase) % 1.0, playing=playing),
                        allow_external_files=allow_external_files)
    if mesh is not None:
        state.set_mesh(mesh)
    if warning:
        state.notify(warning, error=True)
    return state
