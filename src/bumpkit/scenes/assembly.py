"""A scene asked for by keywords, checked at once, built when wanted.

:func:`request` checks every choice (names, values, the scene file, the parameters of a
preset's technique) without reading a map or a model; :meth:`SceneRequest.build` then
reads them and assembles the :class:`Built` scene. :func:`build` does both. The command
line, the viewer and the tests all come this way, so a value is refused by the same words
wherever it comes from.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit import validation
from bumpkit.errors import InputError
from bumpkit.scenes import choices
from bumpkit.scenes.settings import Settings, setting_pairs

if TYPE_CHECKING:
    from bumpkit.render.scene import Scene
    from bumpkit.techniques.model import Binding, Preset, Technique

DEFAULT_PRESET = "ggsample09-bump"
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

    @property
    def binding(self) -> Binding:
        """The technique with :attr:`params` resolved (defines, uniforms, texture options)."""
        return self.technique.bind(self.params)

    def render(self, renderer):
        """The picture, (H, W, 4) uint8 straight alpha (:meth:`Renderer.render`)."""
        return renderer.render(self.scene, self.binding, self.phase)


@dataclass(frozen=True)
class SceneRequest:
    """Every choice of a scene, checked (:func:`request` makes one); nothing read yet
    but the scene file."""

    preset: Preset
    technique: Technique | None       # None: a model's own materials
    params: dict                      # checked values (a preset's scene); a model's are checked when built
    settings: tuple = ()              # the caller's (NAME, VALUE) pairs, for a model's objects
    file_settings: tuple = ()         # the scene file's [params] the caller does not override
    scene_file: Path | None = None
    material: str | None = None
    mesh: str | None = None           # a stage, a model file, or (viewer) primitive:NAME
    color: Path | None = None
    height: Path | None = None
    normal: Path | None = None
    nz: float = DEFAULT_NZ
    normal_format: str | None = None
    time: float | None = None
    seconds: float | None = None
    environment: str | None = None
    background: str | None = None
    view: object = None               # a bumpkit.scenes.framing.ViewRequest
    allow_external_files: bool = False
    given: frozenset = frozenset()    # the choices given (keywords, scene-file keys): scenes.applies

    @property
    def model(self) -> Path | None:
        """The model file the mesh names, or None (a built-in stage)."""
        return Path(self.mesh) if self.mesh is not None and validation.is_model_file(self.mesh) else None

    @property
    def map_files(self) -> list[Path]:
        """The map files given (inputs a command must not overwrite)."""
        return [p for p in (self.color, self.height, self.normal) if p is not None]

    @property
    def input_files(self) -> list[Path]:
        """Every file the scene reads that a command must not overwrite: maps, the
        environment file."""
        from bumpkit.scenes.look import environment_path

        env = environment_path(self.environment)
        return [*self.map_files, *([env] if env is not None else [])]

    def build(self, *, aspect: float = 4.0 / 3.0) -> Built:
        """Read the maps or the model and assemble the scene; ``aspect`` (width / height of
        the picture) frames a model."""
        if self.model is not None:
            scene, technique, params = self._model_scene(aspect)
        else:
            scene = self._stage_scene(self.mesh)
            technique, params = self.technique, dict(self.params)
        from bumpkit.scenes.look import with_look

        scene = with_look(scene, environment=self.environment, background=self.background)
        phase = self.phase(scene)
        name = self.model.stem if self.model is not None else self.preset.name
        built = Built(scene=scene, technique=technique, params=params, phase=phase, name=name, preset=self.preset,
                      model=self.model)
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
        from bumpkit.scenes.look import with_look

        scene = self._stage_scene(self.mesh if self.mesh in STAGES else None)
        return with_look(scene, environment=self.environment, background=self.background)

    def _stage_scene(self, stage_name: str | None) -> Scene:
        from bumpkit.scenes.library import stage
        from bumpkit.render.scene import Scene
        from bumpkit.scenes.look import with_stage_view
        from bumpkit.scenes.maps import surface_maps

        maps = surface_maps(self.material or self.preset.material, color=self.color, height=self.height,
                            normal=self.normal)
        try:
            scene = Scene(maps=maps, nz=self.nz, normal_format=self.normal_format or self.preset.normal_format,
                          **stage(stage_name or self.preset.mesh))
        except ValueError as exc:
            raise InputError(str(exc)) from exc
        return with_stage_view(scene, self.view) if self.view is not None else scene

    def _model_scene(self, aspect: float):
        """(scene, technique, params) of the model file: the scene file's settings then the
        caller's go to every object whose technique has them, once; the caller's refused
        ones are :class:`ParameterError`\\ s."""
        from bumpkit.scenes.model_scene import model_scene

        scene, technique, params = model_scene(
            self.model, aspect=aspect, settings=list(self.file_settings), given_settings=list(self.settings),
            technique=self.technique.name if self.technique is not None else None,
            allow_external_files=self.allow_external_files, view=self.view)
        if self.material is not None:
            from bumpkit.scenes.maps import with_material

            scene = replace(scene, maps=with_material(scene.maps, self.material))
        if self.map_files:
            # the files take the place of the first mesh's maps (its material's own stay on
            # the others): a height feeds the technique drawn with --technique
            from bumpkit.scenes.maps import with_map_files

            scene = replace(scene, maps=with_map_files(scene.maps, color=self.color, height=self.height,
                                                       normal=self.normal))
        return scene, technique, params


def _view_request(view, distance, fov, camera):
    if view is None and distance is None and fov is None and camera is None:
        return None
    from bumpkit.scenes.framing import ViewRequest

    azimuth, elevation = validation.view(view) if view is not None else (None, None)
    return ViewRequest(azimuth=azimuth, elevation=elevation,
                       distance=validation.distance(distance) if distance is not None else None,
                       fov=validation.field_of_view(fov) if fov is not None else None,
                       camera=validation.camera_index(camera) if camera is not None else None)


def _environment(value) -> str | None:
    if value is None or isinstance(value, Path):
        return None if value is None else str(value)
    return validation.environment(value)


def _path(value) -> Path | None:
    return None if value is None else Path(value)


def request(*, preset: str | None = None, technique: str | None = None, material: str | None = None,
            mesh: str | Path | None = None, color: str | Path | None = None, height: str | Path | None = None,
            normal: str | Path | None = None, nz: float | None = None, normal_format: str | None = None,
            params: Settings | None = None, scene_file: str | Path | None = None, time: float | None = None,
            seconds: float | None = None, environment: str | Path | None = None, background: str | None = None,
            view=None, distance: float | None = None, fov: float | None = None, camera: int | None = None,
            allow_external_files: bool = False, default_preset: str = DEFAULT_PRESET,
            primitives: bool = False, materials: bool = True) -> SceneRequest:
    """Check a scene's choices, keyword by keyword; None means "not given".

    * ``preset``: technique, built-in material, stage, parameter values and phase to start
      from (default: the scene file's, else ``default_preset``).
    * ``technique``, ``material`` (a built-in one), ``mesh`` (a built-in stage or a
      ``.gltf`` / ``.glb`` / ``.obj`` file; ``primitives``: also ``primitive:NAME``),
      ``color`` / ``height`` / ``normal`` (image files), ``nz``, ``normal_format``:
      override the preset's piece by piece.
    * ``params``: parameter values (a mapping or ``(NAME, VALUE)`` pairs), checked by the
      technique they are for; a refused one raises :class:`ParameterError`.
    * ``scene_file``: a TOML scene file (:mod:`bumpkit.scenes.files`); what is given
      here wins over the file, the file over the preset.
    * ``time`` (ggsample09's ``t``) or ``seconds``: when to draw (default the preset's).
    * ``environment`` (``default``, ``none``, an ``.hdr`` / ``.exr`` file), ``background``
      (``color`` or ``env``), ``view`` (``(azimuth, elevation)`` degrees or ``"A,E"``),
      ``distance``, ``fov`` (degrees), ``camera`` (a model file's camera index).
    * ``allow_external_files``: a model may read files outside its folder.
    * ``materials=False``: a model file is only a mesh for the technique (the viewer's way:
      it reads the file itself, :meth:`SceneRequest.stage_scene`), so the technique and
      ``params`` are checked now as for a preset.

    Every problem is a one-line :class:`~bumpkit.errors.InputError` (the scene file's name
    it); map and model files are read by :meth:`SceneRequest.build`.
    """
    from bumpkit.techniques import get_preset, get_technique

    scene_path = _path(scene_file)
    data = {}
    if scene_path is not None:
        from bumpkit.scenes.files import read_scene_file

        data = read_scene_file(scene_path, primitives=primitives)

    def chosen(key, given):
        return given if given is not None else data.get(key)

    if time is not None and seconds is not None:
        raise InputError("give time or seconds, not both")
    if time is None and seconds is None:
        time, seconds = data.get("time"), data.get("seconds")
    preset_value = preset if preset is not None else data.get("preset", default_preset)
    the_preset = get_preset(choices.preset_name(preset_value))
    technique_value = chosen("technique", technique)
    material_value = chosen("material", material)
    mesh_value = chosen("mesh", str(mesh) if mesh is not None else None)
    mesh_value = choices.mesh_name(mesh_value, primitives=primitives) if mesh_value is not None else None
    given = setting_pairs(params)
    given_names = {name for name, _ in given}
    file_settings = [(k, v) for k, v in data.get("params", {}).items() if k not in given_names]
    view_value = _view_request(chosen("view", view), chosen("distance", distance), chosen("fov", fov),
                               chosen("camera", camera))
    out = SceneRequest(
        preset=the_preset, technique=None, params={}, settings=tuple(given), file_settings=tuple(file_settings),
        scene_file=scene_path,
        material=choices.material_name(material_value) if material_value is not None else None,
        mesh=mesh_value, color=_path(color), height=_path(height), normal=_path(normal),
        nz=validation.nz(chosen("nz", nz)) if chosen("nz", nz) is not None else DEFAULT_NZ,
        normal_format=validation.normal_format(chosen("normal_format", normal_format))
        if chosen("normal_format", normal_format) is not None else None,
        time=validation.phase(time) if time is not None else None,
        seconds=validation.seconds(seconds) if seconds is not None else None,
        environment=_environment(chosen("environment", environment)),
        background=validation.background(chosen("background", background))
        if chosen("background", background) is not None else None,
        view=view_value, allow_external_files=bool(allow_external_files),
        given=frozenset(key for key, value in (
            ("preset", preset if preset is not None else data.get("preset")), ("material", material_value),
            ("nz", chosen("nz", nz)), ("normal_format", chosen("normal_format", normal_format)),
            ("time", time), ("seconds", seconds), ("environment", chosen("environment", environment)),
            ("camera", chosen("camera", camera)), ("allow_external_files", allow_external_files or None))
            if value is not None))
    if materials and out.model is not None and not out.model.is_file():
        raise InputError(f"{out.model}: model file not found")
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
