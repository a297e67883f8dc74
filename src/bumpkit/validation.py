"""Checks for the values a user gives, whichever way they come in.

The command line's option types, scene files (TOML), the Python API (:class:`Scene`,
:class:`Renderer`) and the viewer (its state and ``--script``) call these, so a value
refused by one is refused by all, with the same one-line message::

    <what> <value>: must be <requirement>

Text (a command line, a script) is parsed first; any other value must already have the
right type: a TOML or Python number, not a list, a string of digits is accepted as text
would be, ``True`` is not a number. Every check raises :class:`~bumpkit.errors.InputError`;
where the value came from (an option, a file, a script line) is added by the caller.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

MAX_FRAME_SIDE = 16384
"""Largest frame side before an OpenGL context is there to ask (``GL_MAX_RENDERBUFFER_SIZE``
is at least this on every 4.1 driver bumpkit has met; the Renderer checks the real one)."""

MAX_FPS = 1000.0
"""Above this an animation is a very long render of frames no display shows."""

DEFAULT_NZ = 10.0
"""ggsample09's z share of the normal made from the height map (its ``nz``)."""

NZ_RANGE = (1e-3, 1e6)
"""ggsample09's "z share" of a normal made from heights: the slope scale is ``510 / nz``,
so the range keeps the scale inside what :mod:`bumpkit.maps` accepts (and visible)."""

NORMAL_FORMATS = ("rgba8", "rgba16f", "rgba32f")
"""Internal formats of the normal map texture."""

TONE_MAPS = ("none", "aces", "neutral")
"""How the glTF core's linear light becomes the picture: clamped, Hill's ACES filmic fit, Khronos
PBR Neutral (the ``tone_map`` choice of :mod:`bumpkit.techniques.lighting` and its numpy twin
:func:`bumpkit.maps.color_space.display`)."""

MODEL_SUFFIXES = (".gltf", ".glb", ".obj")
"""The model files bumpkit reads (``bumpkit.mesh.load_model``), by suffix: the one list
``--mesh``, scene files, the API and the viewer go by (light to import: no numpy)."""

BACKGROUNDS = {"color": "color", "env": "environment"}
"""``--background`` / a scene file's ``background``: the words, and the Scene's values."""

LIGHT_CHOICES = ("file", "default", "both")
"""``--lights``: a model file's own lights (KHR_lights_punctual), bumpkit's directional
light, or both (:mod:`bumpkit.scenes.file_lights`)."""

_SHOWN_LENGTH = 60


def shown(value) -> str:
    """A value as a message shows it: numbers as ``%g``, text quoted, lists in brackets;
    long values are cut (a message stays one short line)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, numbers.Real):
        text = f"{float(value):g}"
    elif isinstance(value, str):
        text = repr(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(shown(v) for v in value) + "]"
    else:
        text = repr(value)
    text = text.replace("\n", "\\n")
    return text if len(text) <= _SHOWN_LENGTH else text[: _SHOWN_LENGTH - 3] + "..."


def vector_text(values: Iterable[float]) -> str:
    """Numbers as the command line writes a vector: ``0,0,1``."""
    return ",".join(f"{v:g}" for v in values)


def is_number(value) -> bool:
    """A real number that is not a boolean (``True`` is an int to Python, not to a user)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def parse_number(value) -> float | None:
    """``value`` as a float (text is parsed), or None when it is not a number."""
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return None
    if is_number(value):
        return float(value)
    return None


def _bounds_text(low: float | None, high: float | None, low_open: bool) -> str:
    # Text: the words of the messages homework mode shows, translated where they are printed
    if low is not None and high is not None:
        return (Text(N_("a number > {low} and <= {high}"), low=f"{low:g}", high=f"{high:g}") if low_open else
                Text(N_("a number in {low}..{high}"), low=f"{low:g}", high=f"{high:g}"))
    if low is not None:
        return (Text(N_("a finite number > {low}"), low=f"{low:g}") if low_open else
                Text(N_("a finite number >= {low}"), low=f"{low:g}"))
    if high is not None:
        return Text(N_("a finite number <= {high}"), high=f"{high:g}")
    return Text(N_("a finite number"))


def number(value, what: str, *, low: float | None = None, high: float | None = None, low_open: bool = False) -> float:
    """A finite number in ``[low, high]`` (``(low, high]`` with ``low_open``); either bound
    may be None. Anything else: ``<what> <value>: must be <a number in ...>``."""
    v = parse_number(value)
    ok = v is not None and math.isfinite(v)
    if ok and low is not None:
        ok = v > low if low_open else v >= low
    if ok and high is not None:
        ok = v <= high
    if not ok:
        raise InputError(Text(N_("{what} {value}: must be {bounds}"), what=what,
                              value=shown(v) if v is not None else shown(value), bounds=_bounds_text(low, high, low_open)))
    return v


def parse_whole(value) -> int | float | None:
    """``value`` as a number where it may be a whole number, else None: text must be
    written as one (digits, an optional sign: ``"1e3"`` and ``"3.0"`` are not), a
    number as such (3.0 counts, 3.5 does not; the caller checks)."""
    if isinstance(value, str):
        text = value.strip()
        return int(text) if _WHOLE_TEXT.fullmatch(text) else None
    return parse_number(value)


_WHOLE_TEXT = re.compile(r"[+-]?[0-9]+")


def whole_number(value, what: str, *, low: int = 0, high: int | None = None) -> int:
    """A whole number in ``low..high`` (text must be written as one, :func:`parse_whole`;
    a number 3.0 counts, 3.5 does not)."""
    v = parse_whole(value)
    if v is not None and math.isfinite(v) and v == int(v) and v >= low and (high is None or v <= high):
        return int(v)
    v = parse_number(value) if v is None else v  # the number as written, in the message
    written = shown(v) if v is not None else shown(value)
    if high is not None:
        raise InputError(Text(N_("{what} {value}: must be a whole number in {low}..{high}"), what=what, value=written,
                              low=str(low), high=str(high)))
    raise InputError(Text(N_("{what} {value}: must be a whole number >= {low}"),
                          what=what, value=written, low=str(low)))


def seconds(value, what: str = Text(N_("seconds"))) -> float:
    """A time: finite and >= 0 (seconds, or ggsample09's phase ``t`` as ``what="time"``)."""
    return number(value, what, low=0.0)


def phase(value) -> float:
    """ggsample09's ``t`` (the fraction of the cycle that has passed): a time >= 0."""
    return seconds(value, Text(N_("time")))


def fps(value) -> float:
    """An animation's frame rate: ``0 < fps <= MAX_FPS``."""
    return number(value, Text(N_("fps")), low=0.0, high=MAX_FPS, low_open=True)


def nz(value) -> float:
    """ggsample09's z share of a normal made from heights, in :data:`NZ_RANGE`."""
    return number(value, Text(N_("nz")), low=NZ_RANGE[0], high=NZ_RANGE[1])


VALUE = Text(N_("value"))
"""The word for a value an option takes, where the option has no name of its own."""


def positive(value, what: str = VALUE) -> float:
    """A finite number > 0 (a length, a duration)."""
    return number(value, what, low=0.0, low_open=True)


def frame_size(value, *, limit: int = MAX_FRAME_SIDE) -> tuple[int, int]:
    """A frame size, ``"WxH"`` text or a (W, H) pair of whole numbers, each side 1..limit."""
    if isinstance(value, str):
        parts = value.lower().strip().split("x")
    elif isinstance(value, (list, tuple)):
        parts = list(value)
    else:
        parts = None
    sides = [parse_whole(p) for p in parts] if parts is not None and len(parts) == 2 else None
    if sides is None or any(s is None or not math.isfinite(s) or s != int(s) for s in sides):
        raise InputError(Text(N_("size {value}: must be WxH, e.g. 640x480"), value=shown(value)))
    width, height = (int(s) for s in sides)
    if not (1 <= width <= limit and 1 <= height <= limit):
        raise InputError(Text(N_("size {size}: each side must be 1..{limit}"), size=f"{width}x{height}", limit=limit))
    return width, height


def boolean(value, what: str) -> bool:
    """On or off: a boolean, or the text on/off, true/false, yes/no."""
    if isinstance(value, bool) or type(value).__name__ == "bool_":  # numpy's bool is not a bool
        return bool(value)
    if isinstance(value, str):
        word = value.strip().lower()
        if word in ("on", "true", "yes"):
            return True
        if word in ("off", "false", "no"):
            return False
    raise InputError(Text(N_("{what} {value}: must be on or off"), what=what, value=shown(value)))


def choice(value, what: str, options: Iterable[str]) -> str:
    """One of ``options`` (names are text; anything else is refused with the list)."""
    options = tuple(options)
    if isinstance(value, str) and value in options:
        return value
    raise InputError(Text(N_("{what} {value}: choose from {choices}"), what=what, value=shown(value),
                          choices=", ".join(options)))


def normal_format(value) -> str:
    """The normal map texture's internal format (:data:`NORMAL_FORMATS`)."""
    return choice(value, Text(N_("normal format")), NORMAL_FORMATS)


def name(value, what: str) -> str:
    """A name (a preset, technique, material, stage): text, not a number or a list."""
    if isinstance(value, str) and value.strip():
        return value.strip()
    raise InputError(Text(N_("{what} {value}: must be a name (text)"), what=what, value=shown(value)))


def vector(value, what: str, components: int) -> tuple[float, ...]:
    """``components`` finite numbers: a comma list as text, or a list / tuple / array."""
    if isinstance(value, str):
        items = value.split(",")
    elif isinstance(value, (list, tuple)) or hasattr(value, "__array__"):
        items = list(value) if not hasattr(value, "tolist") else list(value.tolist())
    else:
        items = None
    parsed = [parse_number(v) for v in items] if items is not None else None
    if parsed is None or len(parsed) != components or any(v is None or not math.isfinite(v) for v in parsed):
        raise InputError(Text(N_("{what} {value}: must be {components} finite numbers"), what=what, value=shown(value), components=components))
    return tuple(parsed)


def direction(value, what: str) -> tuple[float, float, float]:
    """A direction: three finite numbers, not all zero (a zero vector points nowhere)."""
    v = vector(value, what, 3)
    if not any(v):
        raise InputError(Text(N_("{what} {vector_text}: is a zero vector; a direction needs a non-zero "
                                   "component"), what=what, vector_text=vector_text(v)))
    return v


def is_model_file(text) -> bool:
    """True when ``text`` (a ``--mesh`` value, a path) names a model file by its suffix."""
    return str(text).lower().endswith(MODEL_SUFFIXES)


def view(value) -> tuple[float, float]:
    """An orbit view: ``AZIMUTH,ELEVATION`` in degrees (text or a pair of numbers), the
    elevation within -90..90."""
    items = value.split(",") if isinstance(value, str) else (list(value) if isinstance(value, (list, tuple)) else None)
    parsed = [parse_number(v) for v in items] if items is not None else None
    if parsed is None or len(parsed) != 2 or any(v is None for v in parsed):
        raise InputError(Text(N_("view {value} is not AZIMUTH,ELEVATION (degrees, e.g. 30,20)"), value=shown(value)))
    azimuth, elevation = parsed
    if not all(map(math.isfinite, (azimuth, elevation))) or not -90.0 <= elevation <= 90.0:
        raise InputError(Text(N_("view {value}: the elevation must be within -90..90 degrees"), value=shown(value)))
    return azimuth, elevation


def _positive_below(value, what: str, upper: float | None = None) -> float:
    v = parse_number(value)
    if v is None:
        raise InputError(Text(N_("{what} {value} is not a number"), what=what, value=shown(value)))
    if not (math.isfinite(v) and v > 0 and (upper is None or v < upper)):
        if upper is None:
            raise InputError(Text(N_("{what} {value} must be positive"), what=what, value=shown(value)))
        raise InputError(Text(N_("{what} {value} must be between 0 and {upper}"), what=what, value=shown(value),
                              upper=f"{upper:g}"))
    return v


def distance(value) -> float:
    """The camera's distance from the model's centre: a finite number > 0."""
    return _positive_below(value, Text(N_("distance")))


def field_of_view(value) -> float:
    """A vertical field of view in degrees, 0 < fov < 180."""
    return _positive_below(value, Text(N_("field of view")), 180.0)


def scene_index(value) -> int:
    """A model file's scene: a whole number >= 0 (0 = the first)."""
    return whole_number(value, Text(N_("file scene")))


def lights_choice(value) -> str:
    """Which lights light a model file: one of :data:`LIGHT_CHOICES`."""
    return choice(value, Text(N_("lights")), LIGHT_CHOICES)


def camera_index(value) -> int:
    """A model file's camera: a whole number >= 0 (0 = the first)."""
    return whole_number(value, Text(N_("camera")))


def animation_choice(value) -> str | int:
    """A model file's animation: its number (a whole number >= 0) or its name (text)."""
    if isinstance(value, int) and not isinstance(value, bool) or (isinstance(value, str) and value.strip().isdigit()):
        return whole_number(value, Text(N_("animation")))
    return name(value, Text(N_("animation")))


def environment(value) -> str:
    """The glTF core's image-based light: ``default``, ``none`` or a file name (the file is
    read when the scene is built)."""
    return name(value, Text(N_("environment")))


def background(value) -> str:
    """What shows behind the scene, as the Scene takes it: ``color`` or ``env``
    (``environment``, also taken)."""
    if value in BACKGROUNDS.values():  # the Scene's own word (environment) is taken as it is
        return value
    return BACKGROUNDS[choice(value, Text(N_("background")), BACKGROUNDS)]


def require_file(path, what: str) -> None:
    """A file that must be there (a map, a scene file): missing, a folder or not a regular
    file is a one-line :class:`InputError` naming it and ``what`` it is; None passes."""
    from pathlib import Path

    if path is None:
        return
    path = Path(path)
    if path.is_file():
        return
    if not path.exists():
        raise InputError(Text(N_("{path}: {what} not found"), path=path, what=what))
    from bumpkit.io.image_files import not_a_file

    raise InputError(Text(N_("{path}: {what} {why}"),
                          path=path, what=what, why=not_a_file(path) or Text(N_("is not a file"))))


DEFORMATION_DEFINES = ("USE_SKINNING", "JOINT_COUNT", "SKIN_INFLUENCES", "SKIN_RIGID", "USE_MORPH_TARGETS",
                       "MORPH_TARGET_COUNT", "MORPH_SLOTS", "MORPH_FLAT_NORMALS", "MORPH_NORMALS", "MORPH_TANGENTS")
"""Every define a mesh posed in the vertex stage can bring (:meth:`bumpkit.mesh.deformation.Deformation.defines`;
kept here, where the catalogue reads it without numpy)."""
