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

import numpy as np

from bumpkit import validation
from bumpkit.errors import InputError
from bumpkit.mesh import Mesh
from bumpkit.render.scene import Scene, SurfaceMaps
from bumpkit.scenes import look as scene_look
from bumpkit.scenes.options import MAP_KIND_NAMES, OPTIONS, scene_fields
from bumpkit.techniques import get_technique
from bumpkit.viewer import light as light_math
from bumpkit.viewer import model_lights
from bumpkit.viewer import sources
from bumpkit.viewer.sides import LIGHT, MODEL_TECHNIQUE, Side, make_side, other_technique  # noqa: F401 - the halves
from bumpkit.viewer.clock import AnimationClock
from bumpkit.viewer.orbit import Orbit
from bumpkit.i18n import N_, Text

SIDES = ("left", "right")
LOOK = ("lighting", "tone_map")
"""The catalogue choices the Look section sets for both halves and every object of a model
(as ``--lighting`` / ``--set tone_map=`` do for ``bumpkit render``)."""
DROP_TARGETS = ("auto", *MAP_KIND_NAMES)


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
    aspect: float = 4.0 / 3.0           # the view's width / height (the app keeps it current)
    look: dict = field(default_factory=dict)  # LOOK values set for both halves
    environment_text: str = "default"   # what the Look section's environment is, as given
    chosen: dict = field(default_factory=dict)  # scene options set by their controls, checked (set_option)
    lights: str | None = None  # a model file's lights as chosen (--lights); None: the rule's default

    def __post_init__(self):
        self.maps: SurfaceMaps = self.base_scene.maps
        self.stage: dict = {name: getattr(self.base_scene, name) for name in sources.STAGE_FIELDS}
        self.orbit = Orbit(home=self.base_scene.camera)
        self.clock.cycle_seconds = self.base_scene.cycle_seconds
        self.model: sources.ModelStage | None = None
        self._maps_before_model = self.maps
        self.environment = self.base_scene.environment
        self.background = self.base_scene.background
        if self.environment is None:
            self.environment_text = "none"
        elif self.environment != "default":
            self.environment_text = getattr(self.environment, "name", "file")
        for side in (self.left, self.right):
            side.look = self.look

    # --- what is drawn -----------------------------------------------------------------
    @property
    def mesh(self) -> Mesh:
        return self.stage["mesh"]

    def scene(self) -> Scene:
        """This frame's scene: the base scene with the chosen maps, mesh (stage), camera,
        environment and background (the light is each half's ``light_eye`` parameter); a
        model's other objects get the Look section's values, as ``bumpkit render`` gives
        ``--lighting`` to every object that has it."""
        stage = dict(self.stage)
        lights = self.model.fields["lights"] if self.model is not None else ()
        if self.model is not None and self.model.poser is not None:  # the file's own animation, on the clock
            posed = self.model.posed_fields(self.clock.phase * self.clock.cycle_seconds)
            stage.update({name: posed[name] for name in ("mesh", "extras", "pose")})
            lights = posed["lights"]
        if self.look and stage["extras"]:
            stage["extras"] = tuple(replace(o, params=tuple({**dict(o.params), **self._look_for(o.technique)}.items()))
                                    for o in stage["extras"])
        extra = {"double_sided": self.model.fields["double_sided"]} if self.model is not None else {}
        stage["camera"] = self.orbit.camera()
        chosen = scene_fields(self.chosen)  # the options' own fields win over the stage's
        scene = replace(self.base_scene, **{**stage, **extra, "maps": self.maps, "environment": self.environment,
                                            "background": self.background, **chosen})
        if self.model is None:
            return scene
        return model_lights.lit_scene(scene, lights, self.lights, self._techniques(), self.model.path)

    def _techniques(self) -> list:
        return [self.side(name).spec for name in self.visible_sides()]

    def side_binding(self, name: str):
        """What a half draws: its technique bound to its parameters (a model without
        heights gets its flat field from the binding, as everywhere:
        :meth:`~bumpkit.techniques.model.Binding.draw_options`)."""
        side = self.side(name)
        return side.spec.bind(side.params())

    def _look_for(self, technique) -> dict:
        tech = get_technique(technique) if isinstance(technique, str) else technique
        names = {p.name for p in tech.all_parameters()}
        return {name: value for name, value in self.look.items() if name in names}

    def side(self, name: str) -> Side:
        if name not in SIDES:
            raise InputError(Text(N_("side {name}: choose left or right"), name=repr(name)))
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
            raise InputError(Text(N_("light for {which}: choose both, left or right"), which=repr(which)))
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
        """The stage's camera: a model's first camera or its three-quarter view."""
        self.orbit = Orbit(home=self.stage["camera"], bounds=self._model_sphere())

    def _model_sphere(self):
        """((centre), radius) of the model's bounding box, as framing measures it; None for a stage."""
        if self.model is None:
            return None
        lo, hi = (np.asarray(b, np.float64) for b in self.model.bounds)
        return tuple(float(c) for c in (lo + hi) / 2.0), float(np.linalg.norm(hi - lo)) / 2.0

    def frame_mesh(self) -> None:
        """A model: :meth:`frame_model`. A stage's mesh: its bounding sphere fills the view."""
        if self.model is not None:
            self.frame_model()
            return
        center, radius = sources.bounding_sphere(self.mesh)
        self.orbit = self.orbit.framing(center, radius)

    def frame_model(self) -> None:
        """The camera ``bumpkit render --view AZIMUTH,ELEVATION --fov FOV`` uses at the
        panel's angles and field of view: the model's box fills the view (with the 8 %
        margin), seen from its centre's orbit."""
        from bumpkit.scenes.framing import frame_bounds

        if self.model is None:
            raise InputError(Text(N_("frame model: no model file is loaded (use frame-mesh for a built-in mesh)")))
        azimuth, elevation = self.view_angles()
        lo, hi = self.model.bounds
        camera = frame_bounds(lo, hi, self.aspect, azimuth=azimuth, elevation=elevation, fovy=self.orbit.field_of_view)
        self.orbit = Orbit(home=camera, bounds=self._model_sphere())

    def view_angles(self) -> tuple[float, float]:
        """The camera's azimuth and elevation about its target, degrees (``--view``'s)."""
        return math.degrees(self.orbit.yaw), math.degrees(self.orbit.pitch)

    def set_view(self, azimuth, elevation) -> None:
        """Degrees, as ``--view AZIMUTH,ELEVATION``: the eye moves round the target at its distance."""
        azimuth, elevation = OPTIONS["view"].parse((azimuth, elevation))
        self.orbit = self.orbit.turned_to(math.radians(azimuth), math.radians(elevation))

    def set_distance(self, distance) -> None:
        """The eye's distance from the target (``--distance``)."""
        self.orbit = self.orbit.at_distance(OPTIONS["distance"].parse(distance))

    def set_fov(self, degrees) -> None:
        """The vertical field of view in degrees (``--fov``), within 0..180."""
        degrees = OPTIONS["fov"].parse(degrees)
        self.orbit = self.orbit.with_fov(math.radians(degrees))

    def use_file_camera(self, index) -> None:
        """The model file's camera ``index`` (``--camera N``)."""
        from bumpkit.scenes.framing import ViewRequest, model_camera

        if self.model is None:
            raise InputError(Text(N_("file camera: no model file is loaded")))
        index = OPTIONS["camera"].parse(index)
        camera = model_camera(self.model.model, self.aspect, ViewRequest(camera=index))
        self.orbit = Orbit(home=camera, bounds=self._model_sphere())

    # --- the look: lighting core, tone map, environment, background ---------------------
    def set_look(self, name: str, value) -> None:
        """``lighting`` or ``tone_map`` for both halves and every object of a model: the
        value each half had set for it gives way."""
        from bumpkit.techniques.lighting import LIGHTING, TONE_MAP

        choices = {"lighting": LIGHTING, "tone_map": TONE_MAP}
        if name not in choices:
            raise InputError(Text(N_("look {name}: choose from {names}"), name=repr(name), names=', '.join(choices)))
        self.look[name] = choices[name].check(value)
        for side in (self.left, self.right):
            for values in side.values.values():
                values.pop(name, None)

    def set_environment(self, spec) -> None:
        """``default`` (the built-in studio), ``none`` (the directional light only) or an
        equirectangular ``.hdr`` / ``.exr`` file, as ``--environment`` takes it
        (:mod:`bumpkit.scenes.look`)."""
        text = OPTIONS["environment"].parse(spec)
        environment = scene_look.environment_choice(text)
        scene_look.check_look(environment, self.background)
        path = scene_look.environment_path(text)
        if path is not None:
            self.map_files.append(path)
        self.environment, self.environment_text = environment, text

    def set_background(self, which: str) -> None:
        """``env`` (the environment, opaque) or ``color`` (the clear colour), as ``--background``."""
        chosen = OPTIONS["background"].parse(which)
        scene_look.check_look(self.environment, chosen)
        self.background = chosen

    def set_lights(self, choice: str) -> None:
        """A model file's lights: ``file``, ``default`` or ``both``, refused as ``--lights``
        is (:mod:`bumpkit.viewer.model_lights`)."""
        choice = OPTIONS["lights"].parse(choice)
        model_lights.check_choice(choice, self.scene(), self.model, self._techniques())
        self.lights = choice

    def set_option(self, name: str, value) -> None:
        """A scene option by its viewer control (:class:`~bumpkit.scenes.options.ViewerControl`):
        the value checked as ``--NAME`` and the scene file's key check it, then given to
        the control's method; :attr:`chosen` keeps it."""
        option = OPTIONS[name]
        if option.viewer is None:
            raise InputError(Text(N_("{name}: the viewer sets it on the command line only (bumpkit view {flag})"), name=name, flag=option.flag))
        checked = option.parse(value, primitives=True)
        if option.viewer.method is not None:
            method = getattr(self, option.viewer.method)
            if option.viewer.spread:
                method(*checked)
            else:
                method(checked)
        self.chosen[name] = checked  # and scene() sets the option's scene field, if it has one

    def set_phase(self, phase) -> None:
        """The animation at ggsample09's ``t`` (``--time``)."""
        self.clock.scrub(OPTIONS["time"].parse(phase))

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

    def load_map(self, kind: str, path) -> None:
        """A map file of ``kind`` (``--map KIND=FILE``) in place of the maps' own."""
        if kind == "color":
            return self.load_color(path)
        if kind == "height":
            return self.load_height(path)
        path = Path(path)
        self.maps = sources.with_map_file(self.maps, kind, path)
        self.map_files.append(path)
        self.notify(f"{kind} map: {path}")

    def load_maps(self, pairs) -> None:
        """Map files by kind, ``(KIND, FILE)`` pairs (``--map``, the script's ``map KIND=FILE``)."""
        for kind, path in pairs:
            self.load_map(kind, path)

    def set_drop_target(self, target: str) -> None:
        if target not in DROP_TARGETS:
            raise InputError(Text(N_("drop target {target}: choose from {names}"), target=repr(target), names=', '.join(DROP_TARGETS)))
        self.drop_target = target

    def drop(self, path) -> None:
        """A file dropped on the window: a model replaces the mesh, an image a map (the
        panel's drop target, or by its content when that is "auto")."""
        path = Path(path)
        if sources.is_model_file(path):
            self.set_mesh(str(path))
            return
        self.load_map(self.drop_target if self.drop_target != "auto" else sources.dropped_map_kind(path), path)

    def set_mesh(self, spec: str, *, keep: tuple[str, ...] = ()) -> None:
        """A mesh choice's name or a model file. The camera goes to the new stage's home; a
        model is framed (files come in any size and place). A model's own materials become
        both halves' technique, except on the halves in ``keep`` (``left``, ``right``: a
        technique named on the command line), which draw theirs on the model's material."""
        name, stage = sources.resolve_mesh(spec, self.mesh_choices, allow_external_files=self.allow_external_files,
                                           aspect=self.aspect)
        self.lights = None  # a choice made for another file's lights
        self.chosen.pop("lights", None)
        if isinstance(stage, sources.ModelStage):
            if self.model is None:
                self._maps_before_model = self.maps
            self.model, self.maps = stage, stage.maps
            self.stage = {name: stage.fields[name] for name in sources.STAGE_FIELDS}
            # the clock runs over the file's animation (its phase is the clip's fraction)
            self.clock.cycle_seconds = stage.clip_seconds or self.base_scene.cycle_seconds
            for side_name, side in (("left", self.left), ("right", self.right)):
                side.adopt_model(stage.technique, stage.params, on_model=stage.on_material, select=side_name not in keep)
        else:
            if self.model is not None:
                self.maps = self._maps_before_model
                for side in (self.left, self.right):
                    side.drop_model()
            self.model, self.stage = None, stage
            self.clock.cycle_seconds = self.base_scene.cycle_seconds
        self.mesh_name = name
        self.reset_camera()

    def mesh_loader_available(self) -> bool:
        import bumpkit.mesh

        return hasattr(bumpkit.mesh, "load_model")

    # --- requests the frame loop carries out -------------------------------------------
    def request_screenshot(self, kind: str = "window", path=None, *, strict: bool = False) -> None:
        if kind not in ("window", "view"):
            raise InputError(Text(N_("screenshot kind {kind}: choose window or view"), kind=repr(kind)))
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
            "camera": {"eye": list(self.orbit.eye()), "target": list(self.orbit.target), "distance": self.orbit.distance,
                       "view_degrees": list(self.view_angles()), "fov_degrees": math.degrees(self.orbit.field_of_view)},
            "look": dict(self.look),
            "environment": self.environment_text,
            "background": self.background,
            "lights": self._lights_snapshot(),
            "maps": self.maps.name,
            "mesh": self.mesh_name,
            "panel": self.panel_visible,
            "saved": [str(p) for p in self.saved],
        }


    def _lights_snapshot(self) -> dict:
        from bumpkit.scenes.file_lights import chosen_lights, lights_used

        scene = self.scene()
        return {"chosen": self.lights, "drawn": chosen_lights(scene), "used": lights_used(scene),
                "positions": [list(light.position) for light in scene.lights]}


def initial_state(scene: Scene, *, left: tuple[str, dict], right: tuple[str, dict] | None = None, split: bool = False,
                  stage_name: str = "sphere", mesh: str | None = None, playing: bool = True,
                  phase: float = 0.0, allow_external_files: bool = False, aspect: float = 4.0 / 3.0,
                  keep: tuple[str, ...] = (), model_maps: dict | None = None,
                  lights: str | None = None) -> ViewerState:
    """The state a viewer starts in: ``left`` / ``right`` are (technique, parameter values);
    without ``right`` the right half starts as another technique. ``scene`` was built on
    the stage ``stage_name``; ``mesh`` replaces it (a model file: the halves in ``keep``
    keep their technique, :meth:`ViewerState.set_mesh`, and ``model_maps``, ``{kind: path}``
    by map kind (:data:`bumpkit.map_kinds.MAP_KINDS`), take the place of its first mesh's
    maps, as ``bumpkit render --mesh`` takes them; ``lights``, its lights as ``--lights``
    chooses them). Bad choices (technique, parameter, mesh) raise
    :class:`InputError` before any window opens."""
    choices, warning = sources.mesh_choices()
    left_side = make_side(*left, scene.light_eye)
    right_side = make_side(*right, scene.light_eye) if right else Side(other_technique(left[0]), left_side.light)
    state = ViewerState(base_scene=scene, left=left_side, right=right_side, mesh_choices=choices,
                        mesh_name=stage_name, split=split, clock=AnimationClock(phase=float(phase) % 1.0, playing=playing),
                        allow_external_files=allow_external_files, aspect=aspect)
    if mesh is not None:
        state.set_mesh(mesh, keep=keep)
        if state.model is not None and model_maps:
            from bumpkit.scenes.maps import with_map_files

            state.maps = with_map_files(state.maps, files=model_maps)
    if lights is not None:
        state.set_lights(lights)
    if warning:
        state.notify(warning, error=True)
    return state
