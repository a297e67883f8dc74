"""Wavefront MTL material libraries, onto the lecture's material maps.

=============================  =========================================================
MTL                            :class:`~bumpkit.mesh.model.MaterialDesc`
=============================  =========================================================
``Kd r g b``, ``map_Kd``       ``base_color`` RGB, ``base_color_texture`` (K_diff map, sRGB)
``Ks r g b``, ``map_Ks``       ``specular``, ``specular_texture`` (K_spec map)
``Ns e``, ``map_Ns``           ``shininess``, ``gloss_texture`` (K_shi = Ns · g, g in [0, 1])
``d a`` / ``Tr 1-a``, ``map_d`` ``base_color`` alpha, ``alpha_texture``
``bump`` / ``map_Bump`` ``-bm`` height map (``bump_texture``, ``bump_scale``), or a normal map
                               (``normal_texture``, ``normal_scale``) when the image looks
                               like one (RGB, blue about 1, red and green about 0.5)
``norm``                       ``normal_texture`` (tangent space, +Y up)
``disp``                       ``displacement_texture``
``Ke``, ``map_Ke``             ``emissive``, ``emissive_texture``
=============================  =========================================================

Alpha: a material with ``map_d`` is a cutout (``MASK``, threshold 0.5, the lecture's §3);
one with ``d < 1`` and no map blends (``BLEND``); else ``OPAQUE``. The coverage is
``d · map_d``, each once (``map_Kd``'s own alpha is not a factor, also where ``map_d``
names the same image). Keys a material does not
give keep the :class:`MaterialDesc` defaults (the lecture's K_diff 0.6, K_spec 0.4,
K_shi 40). Single-value maps (``map_Ns``, ``map_d``, height, ``disp``) are made
single-channel when loaded: the channel ``-imfchan`` names (``m`` = alpha), by default the
alpha channel for ``map_d`` when the image has one and otherwise the luminance (Rec. 709,
or R exactly when R = G = B). ``-clamp on`` gives clamp-to-edge wrapping. ``-o``, ``-s``,
``-t``, ``-mm``, ``-blendu/v``, ``-boost``, ``-texres``, ``-cc`` and ``-type`` are read
and ignored. Texture paths are relative to the MTL file; backslashes count as ``/``; they
must lie under the model's folder (``root``) unless ``allow_external_files`` is given
(:mod:`bumpkit.mesh.external_files`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError
from bumpkit.io._text import cannot_read, one_line, show_path
from bumpkit.map_kinds import mtl_texture_slots
from bumpkit.mesh.external_files import refuse_outside
from bumpkit.mesh.model import MaterialDesc, TextureRef, unit_floats
from bumpkit.mesh.texture_images import image_from_file
from bumpkit.i18n import N_, Text

_OPTION_ARITY = {"-blendu": 1, "-blendv": 1, "-boost": 1, "-mm": 2, "-texres": 1, "-clamp": 1, "-bm": 1,
                 "-imfchan": 1, "-type": 1, "-cc": 1, "-o": 3, "-s": 3, "-t": 3}
_UP_TO_THREE = {"-o", "-s", "-t"}
_READ_APART = ("map_d", "norm", "bump")
"""Statements read apart from the rest: coverage from alpha or luminance, a normal map's
bump multiplier, a bump map that may be a normal map."""
_MAP_KEYS = {"map_kd", "map_ks", "map_ns", "map_d", "bump", "map_bump", "norm", "disp", "map_ke", "map_ka",
             "map_refl", "refl"}


@dataclass
class _TextureSpec:
    file: str
    options: dict[str, list[str]]
    line: int


@dataclass
class _MaterialSpec:
    name: str
    line: int
    values: dict[str, list[str]] = field(default_factory=dict)
    maps: dict[str, _TextureSpec] = field(default_factory=dict)


def load_mtl(path: str | os.PathLike[str], *, root: str | os.PathLike[str] | None = None,
             allow_external_files: bool = False) -> dict[str, MaterialDesc]:
    """Read an MTL file: material name -> :class:`MaterialDesc`, textures loaded.

    ``root`` is the model's folder (default: the MTL file's): textures outside it are
    refused unless ``allow_external_files``.

    Raises
    ------
    InputError
        ``"<file>:<line>: ..."`` for a malformed statement, ``"<file>: material 'X':
        map_Kd texture 'a.png' not found"`` for a missing texture, a texture outside the
        model's folder, or the image reader's error for a bad one.
    """
    file = Path(path)
    specs = _parse(file)
    cache: dict[tuple, TextureRef] = {}
    place = _Place(Path(root) if root is not None else file.parent, allow_external_files)
    return {spec.name: _material(file, spec, cache, place) for spec in specs}


@dataclass(frozen=True)
class _Place:
    """Where textures may come from: under ``root``, or anywhere when ``allow``."""

    root: Path
    allow: bool


def _fail(file: Path, line: int | None, message: str) -> InputError:
    where = f"{show_path(file)}:{line}" if line else show_path(file)
    return InputError(Text(N_("{where}: {message}"), where=where, message=message))


def _parse(file: Path) -> list[_MaterialSpec]:
    try:
        text = file.read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        raise InputError(Text(N_("{path}: material library not found"), path=show_path(file))) from None
    except OSError as exc:
        raise cannot_read(file, exc) from None
    specs: list[_MaterialSpec] = []
    current: _MaterialSpec | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        keyword, _, rest = line.partition(" ")
        keyword = keyword.lower()
        rest = rest.strip()
        if keyword == "newmtl":
            if not rest:
                raise _fail(file, number, Text(N_("newmtl without a name")))
            current = _MaterialSpec(rest, number)
            specs.append(current)
            continue
        if current is None:
            raise _fail(file, number, Text(N_("{keyword} before any newmtl"), keyword=repr(keyword)))
        if keyword in _MAP_KEYS:
            current.maps[keyword if keyword != "map_bump" else "bump"] = _texture_spec(file, number, rest)
        else:
            current.values[keyword] = rest.split()
    return specs


def _texture_spec(file: Path, number: int, rest: str) -> _TextureSpec:
    tokens = rest.split()
    options: dict[str, list[str]] = {}
    i = 0
    while i < len(tokens) and tokens[i].startswith("-") and tokens[i].lower() in _OPTION_ARITY:
        name = tokens[i].lower()
        arity = _OPTION_ARITY[name]
        args = []
        i += 1
        while len(args) < arity and i < len(tokens) - 1:
            if name in _UP_TO_THREE and args and not _is_number(tokens[i]):
                break
            args.append(tokens[i])
            i += 1
        options[name] = args
    name = " ".join(tokens[i:])
    if not name:
        raise _fail(file, number, Text(N_("texture statement without a file name")))
    return _TextureSpec(name.replace("\\", "/"), options, number)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _floats(file: Path, spec: _MaterialSpec, key: str, count: int) -> tuple[float, ...] | None:
    values = spec.values.get(key)
    if values is None:
        return None
    if values and values[0].lower() in ("spectral", "xyz"):
        raise _fail(file, spec.line, Text(N_("material {name}: {key} {values} colours are not supported"), name=repr(spec.name), key=key, values=values[0]))
    try:
        numbers = [float(v) for v in values[:count]]
    except ValueError:
        raise _fail(file, spec.line, Text(N_("material {name}: {key} {values} is not numeric"), name=repr(spec.name), key=key, values=repr(' '.join(values)))) from None
    if not numbers:
        raise _fail(file, spec.line, Text(N_("material {name}: {key} without a value"), name=repr(spec.name), key=key))
    while len(numbers) < count:  # "Kd 0.5" means grey
        numbers.append(numbers[-1])
    return tuple(numbers)


def _material(file: Path, spec: _MaterialSpec, cache: dict, place: _Place) -> MaterialDesc:
    desc = MaterialDesc(name=spec.name)
    kd = _floats(file, spec, "kd", 3)
    ks = _floats(file, spec, "ks", 3)
    ns = _floats(file, spec, "ns", 1)
    ke = _floats(file, spec, "ke", 3)
    d = _floats(file, spec, "d", 1)
    tr = _floats(file, spec, "tr", 1)
    alpha = d[0] if d is not None else (1.0 - tr[0] if tr is not None else 1.0)
    rgb = kd if kd is not None else desc.base_color[:3]
    changes: dict = {"base_color": (*rgb, float(np.clip(alpha, 0.0, 1.0)))}
    if ks is not None:
        changes["specular"] = ks
    if ns is not None:
        changes["shininess"] = ns[0]
    if ke is not None:
        changes["emissive"] = ke

    def texture(key: str, *, srgb: bool = False, scalar: str | None = None) -> TextureRef | None:
        tex = spec.maps.get(key)
        if tex is None:
            return None
        return _load_texture(file, spec.name, key, tex, cache, place, srgb=srgb, scalar=scalar)

    # every map statement from the map kinds (bumpkit.map_kinds); the three below it read their own way
    for kind, field, statement in mtl_texture_slots():
        if statement not in _READ_APART:
            changes[field] = texture(statement, srgb=kind.colour_space == "srgb",
                                     scalar="l" if kind.channels == (1,) else None)
    changes["alpha_texture"] = texture("map_d", scalar="alpha-or-l")
    if "norm" in spec.maps:
        changes["normal_texture"] = texture("norm")
        changes["normal_scale"] = _bump_multiplier(file, spec, "norm")
    if "bump" in spec.maps:
        bump = texture("bump")
        scale = _bump_multiplier(file, spec, "bump")
        if _looks_like_normal_map(bump.image) and "normal_texture" not in changes:
            changes["normal_texture"], changes["normal_scale"] = bump, scale
        else:
            changes["bump_texture"] = _single_channel(bump, spec.maps["bump"], "l")
            changes["bump_scale"] = scale
    if changes["alpha_texture"] is not None:
        changes["alpha_mode"] = "MASK"
    elif alpha < 1.0:
        changes["alpha_mode"] = "BLEND"
    return replace(desc, **changes)


def _bump_multiplier(file: Path, spec: _MaterialSpec, key: str) -> float:
    args = spec.maps[key].options.get("-bm")
    if not args:
        return 1.0
    try:
        return float(args[0])
    except ValueError:
        raise _fail(file, spec.maps[key].line, Text(N_("material {name}: -bm {args} is not a number"), name=repr(spec.name), args=repr(args[0]))) from None


def _load_texture(file: Path, material: str, key: str, tex: _TextureSpec, cache: dict, place: _Place, *,
                  srgb: bool, scalar: str | None) -> TextureRef:
    # relative to the MTL file, and under the model's folder
    image_path = refuse_outside(place.root, file.parent / tex.file, reference=tex.file,
                                owner=f"{show_path(file)}:{tex.line}", what=f"material {material!r}: {key} texture",
                                allow=place.allow)
    if not image_path.is_file():
        raise _fail(file, tex.line, Text(N_("material {material}: {key} texture {file} not found"), material=repr(material), key=key, file=repr(tex.file)))
    clamp = (tex.options.get("-clamp") or ["off"])[0].lower() == "on"
    wrap = "clamp" if clamp else "repeat"
    cache_key = (str(image_path),)
    if cache_key not in cache:
        cache[cache_key] = image_from_file(image_path)
    ref = TextureRef(image=cache[cache_key], source=tex.file, wrap_s=wrap, wrap_t=wrap, srgb=srgb)
    return _single_channel(ref, tex, scalar) if scalar else ref


def _single_channel(ref: TextureRef, tex: _TextureSpec, default: str) -> TextureRef:
    image = ref.image
    channel = (tex.options.get("-imfchan") or [default])[0].lower()
    channels = image.shape[2]
    if channel == "alpha-or-l":
        channel = "m" if channels in (2, 4) else "l"
    if channels == 1:
        return ref
    if channel == "m":
        opaque = 255 if image.dtype == np.uint8 else 1
        plane = image[:, :, channels - 1] if channels in (2, 4) else np.full(image.shape[:2], opaque, image.dtype)
    elif channel in ("r", "g", "b") and channels >= 3:
        plane = image[:, :, "rgb".index(channel)]
    elif channels <= 2:
        plane = image[:, :, 0]
    else:
        from bumpkit.maps.color_space import REC709_LUMA

        rgb = image[:, :, :3]
        grey = np.all(rgb == rgb[:, :, :1])
        plane = rgb[:, :, 0] if grey else unit_floats(rgb) @ np.asarray(REC709_LUMA, dtype=np.float32)
    out = np.ascontiguousarray(plane[:, :, None])  # uint8 samples stay uint8
    out.flags.writeable = False
    return replace(ref, image=out)


def _looks_like_normal_map(image: np.ndarray) -> bool:
    """A tangent-space normal map: colour, mean blue near 1, mean red and green near 0.5."""
    if image.shape[2] < 3:
        return False
    rgb = unit_floats(image[::max(1, image.shape[0] // 64), ::max(1, image.shape[1] // 64), :3]).reshape(-1, 3)
    mean = rgb.mean(axis=0)
    spread = np.abs(rgb[:, 0] - rgb[:, 2]).mean()
    return bool(mean[2] > 0.7 and abs(mean[0] - 0.5) < 0.15 and abs(mean[1] - 0.5) < 0.15 and spread > 0.2)
