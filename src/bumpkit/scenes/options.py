"""Scene options as data: one :class:`SceneOption` per choice of a scene, declared once in
:data:`SCENE_OPTIONS`, from which everything else is made.

* the command line's options (:func:`bumpkit.commands.scene_options.add_scene_options`:
  flag, type = the check, help, metavar, group, the commands that take it);
* the scene file's keys (:mod:`bumpkit.scenes.files`: ``SCENE_KEYS``, each read by the check);
* the keywords of :func:`bumpkit.scenes.request` (its signature and docstring) and the
  fields of :class:`~bumpkit.scenes.SceneRequest` an option lands in as it is;
* the viewer's controls (:class:`ViewerControl`: the ``--script`` command and the
  :class:`~bumpkit.viewer.state.ViewerState` method the panel calls);
* the conventions page's table of scene options (:mod:`bumpkit.docs_build.tables`).

Each value is checked once, by the option's :attr:`SceneOption.check` (the checks of
:mod:`bumpkit.validation` and :mod:`bumpkit.scenes.choices`), so a bad value is refused
with the same one-line message whichever way it comes in. Adding a scene option: a record
here, and the code that uses its value (where it reaches the scene or a uniform); its
option, key, keyword and viewer command follow.

Light to import (no numpy): the command line's parser is built from this table.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from bumpkit import validation
from bumpkit.errors import InputError, UsageError
from bumpkit.i18n import N_, Text
from bumpkit.scenes import choices
from bumpkit.scenes.names import MATERIAL_NAMES, STAGE_NAMES
from bumpkit.map_kinds import MATERIAL_KINDS
from bumpkit.validation import BACKGROUNDS, DEFAULT_NZ, LIGHT_CHOICES, MODEL_SUFFIXES, NORMAL_FORMATS

MAP_KIND_NAMES = tuple(kind.name for kind in MATERIAL_KINDS)
"""The kinds ``--map KIND=FILE`` takes (the material map kinds)."""

DEFAULT_PRESET = "ggsample09-bump"
"""The preset a scene starts from when none is named: the lecture's homework answer."""

DRAWING = ("render", "compare", "demo", "view", "explain")
"""The commands that draw a scene."""
ON_PRESETS = ("render", "view", "explain")
"""The commands that start from a preset, a scene file and parameters of their own."""

MADE_FROM_HEIGHTS = "the technique drawn reads a normal map made from the height map"
MOVES = ("something in the scene moves: the object turns, or a program that draws it reads the animation clock "
         "(asked of the compiled programs)")
A_MODEL = "a model file is drawn"
"""Where options apply (their ``applies``), said once for the options that share it."""

GROUPS = (N_("technique"), N_("time"), N_("maps and mesh"), N_("environment"), N_("camera"))
"""The command line's groups of scene options, in ``--help`` order (``time``: the
options of which one at most may be given)."""


@dataclass(frozen=True)
class ViewerControl:
    """How the viewer sets an option: the ``--script`` command (its arguments, ``arity``,
    make the value: one, or a list of ``arity``) and the
    :class:`~bumpkit.viewer.state.ViewerState` method the checked value goes to (``spread``:
    a list value as separate arguments; None: the option's :attr:`SceneOption.scene_field`
    of the scene the viewer draws)."""

    command: str
    method: str | None = None
    arity: int = 1
    spread: bool = False


@dataclass(frozen=True)
class SceneOption:
    """One choice of a scene and every way it is given.

    ``name`` is the keyword of :func:`bumpkit.scenes.request` and the scene file's key
    (``toml``); ``flags`` the command line's (default ``--`` and the name with dashes),
    ``dest`` its argparse destination; ``check`` takes a value of any way in (text, a TOML
    or Python value) and returns it checked, or raises a one-line :class:`InputError`
    (``primitives``: the check takes ``primitives=``, the viewer's ``primitive:NAME``).
    ``kind``: ``value``, ``file`` (a path), ``flag`` (on when given) or ``settings``
    (``NAME=VALUE`` pairs, repeatable; ``each``: the check takes one pair alone, so the
    command line checks each as it comes). ``stored``: a :class:`SceneRequest` field of the
    same name holds the checked value (``default`` when not given); else :func:`request`
    makes it into another field, and ``of`` reads it back from a request. ``beside``: how a
    scene file's value names files, found relative to the scene file: ``beside(value,
    rebase)`` is the value with each file name passed through ``rebase`` (:func:`a_file`
    for an option that is one file).
    ``exclusive``: options of the same word may not be given together. ``scene_field``:
    the :class:`~bumpkit.render.scene.Scene` field the value sets when given (by
    :meth:`SceneRequest.build` and the viewer alike), where it reaches the renderer.
    ``applies``: where the option changes the picture, if not everywhere (given elsewhere
    it is refused: :mod:`bumpkit.scenes.applies` holds the rule's test). ``choices``: the
    words a control offers (the panel's buttons).
    """

    name: str
    check: Callable
    help: str
    annotation: object  # the keyword's type, as signatures show it
    group: str
    commands: tuple[str, ...] = DRAWING
    flags: tuple[str, ...] = ()
    dest: str | None = None
    metavar: str | None = None
    kind: str = "value"
    toml: bool | str = True  # the scene file's key: the name, another word, or False (none)
    stored: bool = True
    default: object = None
    primitives: bool = False
    beside: Callable[[object, Callable[[str], str]], object] | None = None
    exclusive: str | None = None
    viewer: ViewerControl | None = None
    of: Callable | None = None
    choices: tuple[str, ...] = ()
    scene_field: str | None = None
    applies: str | None = None
    each: bool = False  # a settings option whose every NAME=VALUE its check takes alone (the command line checks each)

    def __post_init__(self):
        if self.viewer is not None and self.viewer.method is None and self.scene_field is None:
            raise ValueError(f"scene option {self.name}: a viewer control without a method sets a scene field")

    @property
    def toml_key(self) -> str | None:
        """The scene file's key for the option, None where a scene file cannot give it."""
        return self.toml if isinstance(self.toml, str) else self.name if self.toml else None

    @property
    def flag(self) -> str:
        """The command line's first flag."""
        return self.flags[0] if self.flags else "--" + self.name.replace("_", "-")

    @property
    def all_flags(self) -> tuple[str, ...]:
        return self.flags or (self.flag,)

    @property
    def argument(self) -> str:
        """The argparse destination."""
        return self.dest or self.name

    def parse(self, value, *, primitives: bool = False):
        """``value`` checked (:attr:`check`); a one-line :class:`InputError` when refused."""
        return self.check(value, primitives=primitives) if self.primitives else self.check(value)

    def value_of(self, request):
        """This option's value in a :class:`~bumpkit.scenes.SceneRequest` (None: not given)."""
        return self.of(request) if self.of is not None else getattr(request, self.name)


def file_name(what: str) -> Callable:
    """A check for a file's name: a path, or text that is not empty."""
    def check(value) -> Path:
        if isinstance(value, Path):
            return value
        if isinstance(value, str) and value.strip():
            return Path(value)
        if value == "":
            raise InputError(Text(N_("{what} '': is an empty name: give a file name"), what=what))
        raise InputError(Text(N_("{what} {value}: must be a file name (text)"),
                              what=what, value=validation.shown(value)))

    check.__name__ = f"{what.replace(' ', '_')}_file"
    return check


def a_file(value, rebase: Callable[[str], str]):
    """:attr:`SceneOption.beside` of an option whose value is one file."""
    return type(value)(rebase(str(value)))


def when(names_a_file: Callable[[object], bool]) -> Callable:
    """:attr:`SceneOption.beside` of an option whose value names a file where ``names_a_file``
    holds (a mesh: a model file, not a built-in stage)."""
    return lambda value, rebase: a_file(value, rebase) if names_a_file(value) else value


def settings(value) -> tuple[tuple[str, object], ...]:
    """Parameter values: a mapping (a TOML table), or ``(NAME, VALUE)`` pairs in order; a
    name that is not text is a :class:`~bumpkit.scenes.ParameterError`."""
    from bumpkit.scenes.settings import setting_pairs

    pairs = isinstance(value, (list, tuple)) and all(isinstance(i, (list, tuple)) and len(i) == 2 for i in value)
    if not (isinstance(value, Mapping) or pairs):
        raise InputError(Text(N_("params {value}: must be a table of NAME = value (or NAME, VALUE pairs)"),
                              value=validation.shown(value)))
    return tuple(setting_pairs(value))


def map_pairs(value) -> tuple[tuple[str, Path], ...]:
    """Map files by kind (``--map KIND=FILE``, repeatable): a mapping (a TOML table) or
    ``(KIND, FILE)`` pairs; each kind a material map kind of :data:`bumpkit.map_kinds.MAP_KINDS`,
    given once. ``KIND=FILE`` text (or a list of such texts) as the command line and the
    viewer's ``map`` command give it."""
    if isinstance(value, str) or (isinstance(value, (list, tuple)) and value and all(isinstance(i, str) for i in value)):
        texts = [value] if isinstance(value, str) else value
        if not all("=" in text for text in texts):
            bad = next(text for text in texts if "=" not in text)
            raise InputError(Text(N_("map {value}: must be KIND=FILE pairs (a table of KIND = FILE)"),
                                  value=validation.shown(bad)))
        value = [tuple(text.split("=", 1)) for text in texts]
    pairs = isinstance(value, (list, tuple)) and all(isinstance(i, (list, tuple)) and len(i) == 2 for i in value)
    if not (isinstance(value, Mapping) or pairs):
        raise InputError(Text(N_("map {value}: must be KIND=FILE pairs (a table of KIND = FILE)"),
                              value=validation.shown(value)))
    out: dict[str, Path] = {}
    for name, path in (value.items() if isinstance(value, Mapping) else value):
        if name not in MAP_KIND_NAMES:
            raise InputError(Text(N_("map {kind}={path}: {name} is no map kind; choose from {kinds}"),
                                  kind=name, path=path,
                                  name=validation.shown(name), kinds=", ".join(MAP_KIND_NAMES)))
        if name in out:
            raise UsageError(Text(N_("map {kind}={path}: the {kind} map is given twice ({before} before)"), kind=name,
                                  path=path, before=out[name]))
        out[name] = file_name(f"map {name}")(path)
    return tuple(out.items())


def map_files_beside(pairs, rebase: Callable[[str], str]):
    """:attr:`SceneOption.beside` of ``map_files``: each pair's file."""
    return tuple((kind, a_file(path, rebase)) for kind, path in pairs)


def mesh(value, *, primitives: bool = False) -> str:
    """A built-in stage, a model file (a path, or text by its suffix) or with ``primitives``
    the viewer's ``primitive:NAME`` (:func:`bumpkit.scenes.choices.mesh_name`)."""
    return choices.mesh_name(str(value) if isinstance(value, Path) else value, primitives=primitives)


def environment(value) -> str:
    """``default``, ``none`` or an environment file (a path, or its name)."""
    return str(value) if isinstance(value, Path) else validation.environment(value)


def on(value) -> bool:
    """A permission: on when given (True, or on / true / yes)."""
    return validation.boolean(value, "allow external files")


def _view(part: str) -> Callable:
    """Reads ``part`` of a request's camera (:class:`~bumpkit.scenes.framing.ViewRequest`);
    ``view`` as (azimuth, elevation)."""
    def of(request):
        view = request.view
        if view is None:
            return None
        if part == "view":
            return None if view.azimuth is None else (view.azimuth, view.elevation)
        return getattr(view, part)

    return of


SCENE_OPTIONS: tuple[SceneOption, ...] = (
    SceneOption("preset", choices.preset_name, Text(N_("the preset to start from: technique, built-in material, "
                                                         "stage, parameter values and time (default: the scene "
                                                         "file's, else {default_preset}; explain: the technique's "
                                                         "own; see bumpkit render --list-presets)"), default_preset=DEFAULT_PRESET),
                str | None, "technique", ON_PRESETS, stored=False, of=lambda r: r.preset.name,
                applies="the scene is a built-in stage (a model file is drawn with its own materials, or with a "
                        "technique)"),
    SceneOption("technique", choices.technique_name, Text(N_("technique instead of the preset's (see --list-techniques)")),
                str | None, "technique", ("render", "view"), stored=False,
                of=lambda r: r.technique.name if r.technique is not None else None),
    SceneOption("params", settings, Text(N_("set a parameter (repeatable); vectors as comma lists, e.g. --set "
                                              "light_eye=0,0,1 (a scene file's [params] table; the keyword: a "
                                              "mapping or (NAME, VALUE) pairs)")),
                Mapping[str, object] | Iterable[tuple[str, object]] | None, "technique", ON_PRESETS,
                flags=("--set", "--param"), dest="settings", metavar="NAME=VALUE", kind="settings", stored=False,
                of=lambda r: {name: r.params.get(name, value) for name, value in r.file_settings + r.settings} or None),
    SceneOption("scene_file", file_name("scene file"), Text(N_("a scene file (TOML): its keys are these options' names, "
                                                                 "with a [params] table; options given here win")), str | Path | None, "technique", ON_PRESETS,
                flags=("--scene",), metavar="FILE.toml", kind="file", toml=False),
    SceneOption("time", validation.phase, Text(N_("ggsample09's t: the fraction of the 5 s cycle, two turns "
                                                    "per cycle (0.5 = one full turn, same picture as 0; default: "
                                                    "the preset's)")), float | None, "time", ON_PRESETS,
                metavar="T", exclusive="when", viewer=ViewerControl("phase", "set_phase"), applies=MOVES),
    SceneOption("seconds", validation.seconds, Text(N_("the time in seconds instead (t = fmod(seconds, 5) / 5); on "
                                                         "a model file with an animation, the time of the animation "
                                                         "it is posed at")), float | None, "time", ON_PRESETS,
                exclusive="when", applies=f"{MOVES}, or a model file is posed by its animation"),
    SceneOption("color", file_name("color"), Text(N_("colour map (PNG/TGA/JPEG) instead of the material's")),
                str | Path | None, "maps and mesh", metavar="IMG", kind="file", beside=a_file,
                viewer=ViewerControl("color", "load_color")),
    SceneOption("height", file_name("height"), Text(N_("height map instead of the material's; a colour image is "
                                                         "read as its luminance (Rec. 709) unless R = G = B")), str | Path | None, "maps and mesh", metavar="IMG",
                kind="file", beside=a_file, viewer=ViewerControl("height", "load_height"),
                applies="a built-in stage is drawn, or a model file with a technique that reads heights"),
    SceneOption("normal", file_name("normal"), Text(N_("tangent-space normal map (0.5 n + 0.5, +Y up) instead of "
                                                         "the one made from the height map")), str | Path | None, "maps and mesh", metavar="IMG", kind="file",
                beside=a_file),
    SceneOption("map_files", map_pairs, Text(N_("a map file of a map kind (repeatable): KIND=FILE, KIND one of "
                                                  "{kinds} (bumpkit.map_kinds); --color, --height and --normal "
                                                  "are its short forms"), kinds=', '.join(MAP_KIND_NAMES)), Mapping[str, str | Path] | Iterable[tuple[str, str | Path]] | None, "maps and mesh",
                flags=("--map",), metavar="KIND=FILE", kind="settings", each=True, toml="maps", beside=map_files_beside,
                of=lambda r: {kind: str(path) for kind, path in r.map_files or ()} or None,
                viewer=ViewerControl("map", "load_maps"),
                applies="the technique drawn reads a map of each kind given (its chunks' maps, "
                        "bumpkit.techniques.chunks)"),
    SceneOption("material", choices.material_name, Text(N_("built-in maps: {materials} (on a model file: its first mesh's "
                                                             "colour, height and normal maps)"), materials=', '.join(MATERIAL_NAMES)), str | None, "maps and mesh", metavar="NAME",
                viewer=ViewerControl("material", "use_material")),
    SceneOption("mesh", mesh, Text(N_("built-in stage ({stages}) or a model file ({suffixes}) framed by the "
                                        "camera (the viewer: also primitive:NAME)"), stages=', '.join(STAGE_NAMES), suffixes=', '.join(MODEL_SUFFIXES)), str | Path | None, "maps and mesh", metavar="STAGE|FILE",
                primitives=True, beside=when(validation.is_model_file), viewer=ViewerControl("mesh", "set_mesh")),
    SceneOption("animation", validation.animation_choice, Text(N_("the model file's animation to pose it by, by name or number "
                                                                    "(0 = the first, the default)")), str | int | None, "maps and mesh", ("render",), metavar="NAME|N",
                applies=f"{A_MODEL} with animations (it picks one)"),
    SceneOption("file_scene", validation.scene_index, Text(N_("the model file's scene N (0 = the first; default: the "
                                                                "file's own default scene)")), int | None, "maps and mesh", ("render",), metavar="N",
                applies=f"{A_MODEL} (it picks one of a glTF file's scenes)"),
    SceneOption("nz", validation.nz, Text(N_("z share of the normal made from the height map (default "
                                               "{default_nz}, as ggsample09)"), default_nz=format(DEFAULT_NZ, "g")), float | None, "maps and mesh", default=DEFAULT_NZ, applies=MADE_FROM_HEIGHTS),
    SceneOption("normal_format", validation.normal_format, Text(N_("internal format of the normal map texture (default: the "
                                                                     "preset's, rgba8)")), str | None, "maps and mesh", metavar="|".join(NORMAL_FORMATS),
                applies=MADE_FROM_HEIGHTS),
    SceneOption("allow_external_files", on, Text(N_("let a model read buffers, textures and material libraries "
                                                      "outside its own folder (../ paths, absolute paths, links "
                                                      "pointing out); refused by default")), bool,
                "maps and mesh", ("render", "view"), kind="flag", toml=False, default=False, applies=A_MODEL),
    SceneOption("environment", environment, Text(N_("the pbr core's image-based light: an equirectangular .hdr "
                                                      "or .exr file, default (the built-in studio) or none (the "
                                                      "directional light only)")), str | Path | None,
                "environment", ("render", "view"), metavar="FILE|default|none",
                beside=when(lambda word: word not in ("default", "none")),
                viewer=ViewerControl("environment", "set_environment"),
                applies="the pbr lighting core lights the scene, or the background is the environment"),
    SceneOption("lights", validation.lights_choice, Text(N_("a model file's lights: file (its KHR_lights_punctual "
                                                              "lights), default (bumpkit's directional light) or both "
                                                              "(default: file where the file has lights, else default; a "
                                                              "note says which)")), str | None, "environment", ("render", "view"),
                metavar="|".join(LIGHT_CHOICES), choices=LIGHT_CHOICES, viewer=ViewerControl("lights", "set_lights"),
                applies="a model file with lights (KHR_lights_punctual) is drawn by a technique that shades "
                        "with the lighting core (not by a shading rule of its own)"),
    SceneOption("background", validation.background, Text(N_("behind the scene: color (the clear colour, alpha 0; "
                                                               "default) or env (the environment, opaque)")), str | None, "environment", ("render", "view"),
                metavar="|".join(BACKGROUNDS), choices=tuple(BACKGROUNDS),
                viewer=ViewerControl("background", "set_background")),
    SceneOption("view", validation.view, Text(N_("orbit view in degrees: azimuth 0 from the front (+z), 90 "
                                                   "from the right (+x); elevation 90 from above (models: "
                                                   "default 30,20, or the file's first camera)")),
                str | tuple[float, float] | None, "camera", ("render",), metavar="AZIMUTH,ELEVATION",
                stored=False, of=_view("view"), viewer=ViewerControl("view", "set_view", arity=2, spread=True)),
    SceneOption("distance", validation.distance, Text(N_("camera distance from the model's centre (default: the "
                                                           "nearest that shows all of it)")), float | None, "camera", ("render",), stored=False, of=_view("distance"),
                viewer=ViewerControl("distance", "set_distance")),
    SceneOption("fov", validation.field_of_view, Text(N_("vertical field of view (default about 28.6, ggsample09's "
                                                           "0.5 rad)")),
                float | None, "camera", ("render",), metavar="DEGREES", stored=False, of=_view("fov"),
                viewer=ViewerControl("fov", "set_fov")),
    SceneOption("camera", validation.camera_index, Text(N_("the model file's camera N (0 = the first)")), int | None,
                "camera", ("render",), metavar="N", stored=False, of=_view("camera"),
                viewer=ViewerControl("file-camera", "use_file_camera"),
                applies=f"{A_MODEL} (it picks one of the file's cameras)"),
)
"""Every scene option, in the order the command line's help and :func:`request`'s
signature show them."""

OPTIONS: dict[str, SceneOption] = {option.name: option for option in SCENE_OPTIONS}
"""The options by name."""

BY_TOML_KEY: dict[str, SceneOption] = {o.toml_key: o for o in SCENE_OPTIONS if o.toml_key is not None}
"""The options a scene file may give, by their key."""

SCENE_FILE_KEYS = tuple(BY_TOML_KEY)
"""The keys a scene file may have."""

VIEWER_CONTROLS: dict[str, SceneOption] = {o.viewer.command: o for o in SCENE_OPTIONS if o.viewer is not None}
"""The viewer's ``--script`` commands that set a scene option, by command."""


def options_of(command: str) -> tuple[SceneOption, ...]:
    """The scene options ``bumpkit COMMAND`` takes."""
    return tuple(option for option in SCENE_OPTIONS if command in option.commands)


def scene_fields(values: Mapping[str, object]) -> dict[str, object]:
    """The :class:`~bumpkit.render.scene.Scene` fields that the options given in ``values``
    (name -> checked value, None: not given) set (:attr:`SceneOption.scene_field`)."""
    return {o.scene_field: values[o.name] for o in SCENE_OPTIONS
            if o.scene_field is not None and values.get(o.name) is not None}


def exclusive_clash(given) -> str | None:
    """``give time or seconds, not both`` when ``given`` (names) holds two options that
    exclude each other; else None."""
    for word in {o.exclusive for o in SCENE_OPTIONS if o.exclusive}:
        names = [o.name for o in SCENE_OPTIONS if o.exclusive == word and o.name in given]
        if len(names) > 1:
            return f"give {' or '.join(names)}, not both"
    return None


def exclusive_with(name: str) -> tuple[str, ...]:
    """The options that stand for the same choice as ``name`` (``time``: ``time``, ``seconds``)."""
    word = OPTIONS[name].exclusive
    return tuple(o.name for o in SCENE_OPTIONS if word and o.exclusive == word) or (name,)


def keyword_parameters() -> list[inspect.Parameter]:
    """One keyword-only parameter per option (default None: not given; False for a flag), for signatures."""
    return [inspect.Parameter(o.name, inspect.Parameter.KEYWORD_ONLY, default=o.default if o.kind == "flag" else None,
                              annotation=o.annotation) for o in SCENE_OPTIONS]


def keyword_docs() -> str:
    """A bullet per option: its keyword and help, for :func:`request`'s docstring."""
    return "\n".join(f"    * ``{o.name}``: {o.help}" for o in SCENE_OPTIONS)


def request_fields() -> list[tuple]:
    """The :class:`SceneRequest` fields the options land in as they are (name, type, default)."""
    return [(o.name, o.annotation, field(default=o.default)) for o in SCENE_OPTIONS if o.stored]
