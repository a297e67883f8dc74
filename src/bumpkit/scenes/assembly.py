"""A scene asked for by keywords, checked at once, built when wanted.

:func:`request` checks every choice (names, values, the scene file, the parameters of a
preset's technique) without reading a map or a model; :meth:`SceneRequest.build` then
reads them and assembles the :class:`Built` scene. :func:`build` does both. The command
line, the viewer and the tests all come this way, so a value is refused by the same words
wherever it comes from.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field, make_dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit import validation
from bumpkit.errors import InputError, UsageError, message
from bumpkit.i18n import N_, Text
from bumpkit.scenes import choices, options

if TYPE_CHECKING:
    from bumpkit.render.scene import Scene
    from bumpkit.techniques.model import Binding, Preset, Technique

DEFAULT_PRESET = options.DEFAULT_PRESET
"""The preset a scene starts from when none is named: the lecture's homework answer."""

DEFAULT_NZ = validation.DEFAULT_NZ
"""ggsample09's z share of the normal made from the height map."""


@dataclass(frozen=True)
class Built:
    """A scene ready to draw: ``renderer.render(built.scene, built.binding, built.phase)``,
    or :meth:`render`.

    ``technique`` is what draws the scene's own object (for a model file without a
    technique asked for, its first material's), ``params`` its checked values, ``phase``
    ggsample09's ``t`` to draw at, ``name`` what a picture of it is called by default
    (the preset's name, or the model file's stem), ``model`` the model file or None.
    """

    scene: Scene
    technique: Technique
    params: dict
    phase: float
    name: str
    preset: Preset
    model: Path | None = None
    animations: tuple[tuple[str, float], ...] = ()  # the model file's clips: (name, seconds)
    notes: tuple[str, ...] = ()  # what the model's loader said (extensions not drawn, the pose)
    poser: object = None  # the model file's GltfPoser where it has an animation (scene_at)
    chosen: Technique | None = None  # the catalogue technique asked for on a model
    posed: tuple[str, float] | None = None  # the animation and time the model is posed at (None: at rest)
    vertex_posed: object = None  # a VertexPosedScenes beside the poser: scene_at's meshes posed on the GPU

    def pose_note(self, *, playing: bool = False) -> str | None:
        """One line on the model's motion: the animation it is posed at (or plays), or
        the animations a model drawn at rest has; None for a model that does not move."""
        if not self.animations:
            return None
        if playing and self.poser is not None:
            return Text(N_("plays animation {name} ({seconds} s)"), name=repr(self.poser.clip.name),
                        seconds=f"{self.poser.clip.duration:g}")
        if self.posed is not None:
            name, seconds = self.posed
            length = dict(self.animations)[name]
            return Text(N_("posed by animation {name} at {seconds} s (of {length} s)"), name=repr(name),
                        seconds=f"{seconds:g}", length=f"{length:g}")
        listed = ", ".join(f"{name} ({length:g} s)" for name, length in self.animations)
        return Text(N_("drawn at rest; the file's animation(s): {animations}: --seconds S poses it, --animate plays it"),
                    animations=listed)

    @property
    def clip_seconds(self) -> float | None:
        """The length of the animation the model is posed by, None where it has none."""
        return self.poser.clip.duration if self.poser is not None else None

    def scene_at(self, seconds: float) -> Scene:
        """:attr:`scene` with the model posed at ``seconds`` of its animation (the maps,
        techniques and camera as built): its meshes uploaded once and posed in the vertex
        stage (:mod:`bumpkit.scenes.vertex_posing`), or where the file does not allow that,
        :meth:`cpu_scene_at`."""
        if self.poser is None:
            return self.scene
        posed = self.vertex_posed.at(seconds) if self.vertex_posed is not None else None
        return posed if posed is not None else self.cpu_scene_at(seconds)

    def cpu_scene_at(self, seconds: float) -> Scene:
        """:meth:`scene_at` with new meshes posed on the CPU (:mod:`bumpkit.mesh.gltf_deform`,
        the reference the vertex stage is held to)."""
        if self.poser is None:
            return self.scene
        from bumpkit.scenes.model_scene import posed_scene

        return posed_scene(self.scene, self.poser.model(seconds), self.model, self.chosen)

    @property
    def binding(self) -> Binding:
        """The technique with :attr:`params` resolved (defines, uniforms, texture options)."""
        return self.technique.bind(self.params)

    def render(self, renderer):
        """The picture, (H, W, 4) uint8 straight alpha (:meth:`Renderer.render`)."""
        return renderer.render(self.scene, self.binding, self.phase)


SceneChoices = make_dataclass("SceneChoices", options.request_fields(), frozen=True)
SceneChoices.__module__ = __name__
SceneChoices.__doc__ = """The scene options a :class:`SceneRequest` holds as they are, checked: one field per
option declared ``stored`` in :data:`bumpkit.scenes.options.SCENE_OPTIONS`."""


@dataclass(frozen=True)
class SceneRequest(SceneChoices):
    """Every choice of a scene, checked (:func:`request` makes one); nothing read yet
    but the scene file. The options' own fields come from :class:`SceneChoices`; the
    others are made of options: ``preset`` and ``technique`` (the catalogue's), the
    caller's ``settings`` and the scene file's ``file_settings`` it does not override
    (``params``), ``view`` (``view``, ``distance``, ``fov``, ``camera``), ``given`` (the
    options given, by keyword or scene-file key: :mod:`bumpkit.scenes.applies`)."""

    preset: Preset | None = None
    technique: Technique | None = None  # None: a model's own materials
    params: dict = field(default_factory=dict)  # checked values (a preset's scene); a model's are checked when built
    settings: tuple = ()
    file_settings: tuple = ()
    view: object = None               # a bumpkit.scenes.framing.ViewRequest
    given: frozenset = frozenset()

    @property
    def model(self) -> Path | None:
        """The model file the mesh names, or None (a built-in stage)."""
        return Path(self.mesh) if self.mesh is not None and validation.is_model_file(self.mesh) else None

    @property
    def map_choice(self) -> dict[str, Path]:
        """The map files given, by map kind: ``map_files`` (``--map KIND=FILE``) and its short
        forms ``color``, ``height``, ``normal``."""
        short = {"color": self.color, "height": self.height, "normal": self.normal}
        return {**{kind: Path(p) for kind, p in short.items() if p is not None}, **dict(self.map_files or ())}

    @property
    def map_paths(self) -> list[Path]:
        """The map files given (inputs a command must not overwrite)."""
        return list(self.map_choice.values())

    @property
    def input_files(self) -> list[Path]:
        """Every file the scene reads that a command must not overwrite: maps, the
        environment file."""
        from bumpkit.scenes.look import environment_path

        env = environment_path(self.environment)
        return [*self.map_paths, *([env] if env is not None else [])]

    def build(self, *, aspect: float = 4.0 / 3.0) -> Built:
        """Read the maps or the model and assemble the scene; ``aspect`` (width / height of
        the picture) frames a model."""
        animations, notes, poser, posed = (), (), None, None
        if self.model is not None:
            scene, technique, params, loaded, poser = self._model_scene(aspect)
            animations, notes, posed = tuple(loaded.animations), tuple(loaded.notes), loaded.posed
            from bumpkit.scenes.file_lights import with_file_lights

            scene, lights_note = with_file_lights(scene, loaded.lights, self.lights, technique, self.model)
            notes += (lights_note,) * (lights_note is not None)
        else:
            scene = self._stage_scene(self.mesh)
            technique, params = self.technique, dict(self.params)
        scene = self._look(scene)
        phase = self.phase(scene)
        name = self.model.stem if self.model is not None else self.preset.name
        vertex_posed = None
        if poser is not None:
            from bumpkit.scenes.vertex_posing import VertexPosedScenes

            vertex_posed = VertexPosedScenes(scene, poser, self.model, self.technique)
        built = Built(scene=scene, technique=technique, params=params, phase=phase, name=name, preset=self.preset,
                      model=self.model, animations=animations, notes=notes, poser=poser,
                      chosen=self.technique, posed=posed, vertex_posed=vertex_posed)
        from bumpkit.scenes.applies import check_built

        check_built(built, self)
        return built

    def phase(self, scene: Scene) -> float:
        """ggsample09's ``t`` to draw ``scene`` at: the time asked for, the seconds asked for
        on the scene's cycle, else the preset's."""
        if self.seconds is not None:
            return scene.phase_at(self.seconds)
        return self.preset.phase if self.time is None else self.time

    def stage_scene(self) -> Scene:
        """The scene of the built-in stage with the maps, looked at as asked; a mesh that
        is not a stage (a model file, a primitive) is not read: the viewer places it into
        this scene itself."""
        from bumpkit.scenes.library import STAGES

        return self._look(self._stage_scene(self.mesh if self.mesh in STAGES else None))

    def _look(self, scene: Scene) -> Scene:
        """``scene`` with the environment and background asked for, and the fields the
        options given set (:attr:`~bumpkit.scenes.options.SceneOption.scene_field`)."""
        from bumpkit.scenes.look import with_look

        scene = with_look(scene, environment=self.environment, background=self.background)
        fields = options.scene_fields({o.name: getattr(self, o.name) for o in options.SCENE_OPTIONS if o.stored})
        return replace(scene, **fields) if fields else scene

    def _stage_scene(self, stage_name: str | None) -> Scene:
        from bumpkit.scenes.library import stage
        from bumpkit.render.scene import Scene
        from bumpkit.scenes.look import with_stage_view
        from bumpkit.scenes.maps import surface_maps

        maps = surface_maps(self.material or self.preset.material, files=self.map_choice)
        try:
            scene = Scene(maps=maps, nz=self.nz, normal_format=self.normal_format or self.preset.normal_format,
                          **stage(stage_name or self.preset.mesh))
        except ValueError as exc:
            raise InputError(message(exc)) from exc
        return with_stage_view(scene, self.view) if self.view is not None else scene

    def _model_scene(self, aspect: float):
        """(scene, technique, params, the loaded model) of the model file, posed by its
        animation at ``seconds`` where that is given: the scene file's settings then the
        caller's go to every object whose technique has them, once; the caller's refused
        ones are :class:`ParameterError`\\ s."""
        from bumpkit.mesh.load import model_poser
        from bumpkit.scenes.model_scene import model_scene

        # the file read once; it is kept (for --animate) only where it has an animation
        poser = model_poser(self.model, allow_external_files=self.allow_external_files, animation=self.animation,
                            scene=self.file_scene)
        loaded = poser.model(0.0 if self.seconds is None and self.animation is not None else self.seconds)
        poser = poser if poser.clip is not None else None
        drawn_as = []  # the material values drawn at their range's end
        scene, technique, params = model_scene(
            self.model, aspect=aspect, settings=list(self.file_settings), given_settings=list(self.settings),
            technique=self.technique.name if self.technique is not None else None,
            allow_external_files=self.allow_external_files, view=self.view, model=loaded, notes=drawn_as)
        loaded = replace(loaded, notes=[*loaded.notes, *drawn_as])
        if self.material is not None:
            from bumpkit.scenes.maps import with_material

            scene = replace(scene, maps=with_material(scene.maps, self.material))
        if self.map_paths:
            # the files take the place of the first mesh's maps (its material's own stay on
            # the others): a height feeds the technique drawn with --technique
            from bumpkit.scenes.maps import with_map_files

            scene = replace(scene, maps=with_map_files(scene.maps, files=self.map_choice))
        return scene, technique, params, loaded, poser


def _view_request(values: dict):
    """The camera the options ask for (``view``, ``distance``, ``fov``, ``camera``), or None."""
    from bumpkit.scenes.framing import ViewRequest

    azimuth, elevation = values.get("view") or (None, None)
    view = ViewRequest(azimuth=azimuth, elevation=elevation, distance=values.get("distance"), fov=values.get("fov"),
                       camera=values.get("camera"))
    return None if view == ViewRequest() else view


def _given(chosen: dict, *, primitives: bool) -> dict:
    """The caller's keywords, each checked by its option (None, or False for a flag: not given)."""
    unknown = sorted(set(chosen) - set(options.OPTIONS))
    if unknown:
        import difflib

        near = difflib.get_close_matches(unknown[0], options.OPTIONS, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise TypeError(f"request() got an unexpected keyword argument {unknown[0]!r}{hint}; "
                        f"the scene options: {', '.join(options.OPTIONS)}")
    values = {}
    for name, value in chosen.items():
        option = options.OPTIONS[name]
        if value is None or (option.kind == "flag" and value is False) or (option.kind == "settings" and not value):
            continue  # not given (a repeatable option's empty list too: a scene file may give it)
        values[name] = option.parse(value, primitives=primitives)
    clash = options.exclusive_clash(values)
    if clash is not None:
        raise InputError(clash)
    for kind, path in values.get("map_files", ()):  # --map KIND=FILE and its short form: one file per kind
        if kind in values:
            raise UsageError(Text(N_("map {kind}={path}: the {kind} map is given twice (also as {kind}={before}, --{kind} on "
                                     "the command line); give it once"), kind=kind, path=path, before=values[kind]))
    return values


def request(*, default_preset: str = DEFAULT_PRESET, primitives: bool = False, materials: bool = True,
            **chosen) -> SceneRequest:
    """Check a scene's choices, keyword by keyword; None means "not given". The keywords
    are the scene options (:data:`bumpkit.scenes.options.SCENE_OPTIONS`), each checked as
    its command-line option and scene-file key are; a keyword that is none of them is a
    :class:`TypeError` naming them:

{options}

    What is given here wins over the ``scene_file``, the file over the preset; ``params``
    are checked by the technique they are for (a refused one raises
    :class:`ParameterError`). ``default_preset``: the preset when neither names one.
    ``primitives``: ``mesh`` may be the viewer's ``primitive:NAME``. ``materials=False``:
    a model file is only a mesh for the technique (the viewer's way: it reads the file
    itself, :meth:`SceneRequest.stage_scene`), so the technique and ``params`` are checked
    now as for a preset.

    Every problem is a one-line :class:`~bumpkit.errors.InputError` (the scene file's name
    it); map and model files are read by :meth:`SceneRequest.build`.
    """
    from bumpkit.techniques import get_preset, get_technique

    values = _given(chosen, primitives=primitives)
    scene_path = values.get("scene_file")
    data = {}
    if scene_path is not None:
        from bumpkit.scenes.files import read_scene_file

        data = read_scene_file(scene_path, primitives=primitives)
    given = values.get("params", ())
    given_names = {name for name, _ in given}
    file_settings = tuple((k, v) for k, v in data.pop("params", ()) if k not in given_names)
    for name, value in data.items():  # the file fills in a choice the caller left (time and seconds are one)
        if not any(other in values for other in options.exclusive_with(name)):
            values[name] = value
    the_preset = get_preset(choices.preset_name(values.get("preset", default_preset)))
    technique_value = values.get("technique")
    stored = {o.name: values[o.name] for o in options.SCENE_OPTIONS if o.stored and o.name in values}
    out = SceneRequest(preset=the_preset, settings=tuple(given), file_settings=file_settings,
                       view=_view_request(values), given=frozenset(values), **stored)
    if materials and out.model is not None and not out.model.is_file():
        raise InputError(Text(N_("{path}: model file not found"), path=out.model))
    from bumpkit.scenes.applies import check_request

    check_request(out, materials=materials, technique=technique_value)
    if out.model is None or not materials:
        # a preset's scene: the technique and every value are checked now, before any work
        from bumpkit.scenes.settings import technique_values

        tech, values = technique_values(the_preset, technique_value, given, file_params=file_settings,
                                        scene_file=scene_path)
        return replace(out, technique=tech, params=values)
    tech = get_technique(choices.technique_name(technique_value)) if technique_value is not None else None
    return replace(out, technique=tech)


if request.__doc__:  # None under python -OO
    request.__doc__ = request.__doc__.replace("{options}", options.keyword_docs())
_MODES = [p for p in inspect.signature(request, eval_str=True).parameters.values()
          if p.kind is inspect.Parameter.KEYWORD_ONLY]
request.__signature__ = inspect.Signature([*options.keyword_parameters(), *_MODES], return_annotation=SceneRequest)


def build(*, aspect: float = 4.0 / 3.0, **choices_) -> Built:
    """:func:`request` then :meth:`SceneRequest.build`: the keywords are :func:`request`'s,
    ``aspect`` frames a model. For example::

        from bumpkit import scenes
        from bumpkit.render import Renderer

        built = scenes.build(preset="pom-shadows", material="bricks", params={"height_scale": 0.08})
        with Renderer(size=(320, 240)) as renderer:
            picture = built.render(renderer)
    """
    return request(**choices_).build(aspect=aspect)


build.__signature__ = inspect.Signature(
    [inspect.Parameter("aspect", inspect.Parameter.KEYWORD_ONLY, default=4.0 / 3.0, annotation=float),
     *request.__signature__.parameters.values()], return_annotation=Built)
