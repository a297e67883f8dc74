"""The maps a scene is textured with: a built-in material, with any map the user gives in
its place (image files by map kind: ``--map KIND=FILE``, ``color``, ``height``, ``normal``)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

if TYPE_CHECKING:
    from bumpkit.render.scene import SurfaceMaps

MAP_KINDS = (("color", Text(N_("colour map"))), ("height", Text(N_("height map"))), ("normal", Text(N_("normal map"))))
"""The maps of the short forms (``--color``, ``--height``, ``--normal``), and what a message calls each."""


def check_map_files(*, color=None, height=None, normal=None, files: Mapping[str, str | Path] | None = None) -> None:
    """Each given map file exists and is a file (one line naming it otherwise); ``files``
    by map kind (``--map KIND=FILE``)."""
    from bumpkit.validation import require_file

    given = {"color": color, "height": height, "normal": normal}
    for key, what in MAP_KINDS:
        require_file(given[key], what)
    for kind, path in (files or {}).items():
        require_file(path, Text(N_("{kind} map"), kind=kind))


def read_height_file(path: Path):
    """(H, W) float32 heights from an image file (a colour image as its luminance, Rec.
    709, unless R = G = B); a file that looks like a normal map is refused, naming the
    option and the command that makes heights from it."""
    from bumpkit.io import is_float_image_path, load_image
    from bumpkit.io.map_files import read_height_map, read_map_pixels
    from bumpkit.io.map_kinds import looks_like_height_map, looks_like_normal_map, preview

    if is_float_image_path(path):  # signed vectors, as bake writes them, seen as 0.5 n + 0.5
        probe = read_map_pixels(path) * 0.5 + 0.5
    else:
        probe = preview(load_image(path))
    if looks_like_normal_map(probe) and not looks_like_height_map(probe):
        raise InputError(Text(N_("{path}: this looks like a normal map (bluish, unit vectors), not a height map; "
                                 "give it with --normal, or make heights with: bumpkit bake height {path} -o HEIGHT.png"),
                              path=path))
    return read_height_map(path, unit=True)


def read_normal_file(path: Path, heights=None):
    """(H, W, 4) float32: a tangent-space normal map file decoded to signed vectors
    (``2 c - 1``), alpha the ``heights`` where their size agrees (else 0); a grey file
    is refused as a height map."""
    import numpy as np

    from bumpkit.io.map_files import NotVectorsError, read_normal_map
    from bumpkit.io.map_kinds import looks_like_height_map

    grey = Text(N_("{path}: this is a grey image, a height map rather than a normal map; "
                   "give it with --height, or bake one with: bumpkit bake normal {path} -o NORMAL.png"), path=path)
    try:
        vectors = read_normal_map(path)
    except NotVectorsError as exc:  # 1 or 2 channels
        raise InputError(grey) from exc
    if looks_like_height_map(vectors):  # R = G = B: a grey picture saved as RGB
        raise InputError(grey)
    alpha = heights if heights is not None and heights.shape == vectors.shape[:2] else np.float32(0.0)
    if vectors.shape[2] == 4:
        vectors[..., 3] = alpha  # in place: a map needs its samples and itself, no float copy beside it
        return vectors
    normal = np.empty(vectors.shape[:2] + (4,), np.float32)
    normal[..., :3] = vectors
    normal[..., 3] = alpha
    return normal


def with_map_files(maps: SurfaceMaps, *, color: str | Path | None = None, height: str | Path | None = None,
                   normal: str | Path | None = None, files: Mapping[str, str | Path] | None = None) -> SurfaceMaps:
    """``maps`` with the given image files in place of its maps: ``files`` by map kind
    (:data:`bumpkit.map_kinds.MAP_KINDS`, ``--map KIND=FILE``), ``color``, ``height`` and
    ``normal`` its short forms.

    ``color`` (PNG/TGA/JPEG, alpha = coverage), ``height`` (heights in 0..1; a given height drops the normal
    map, which no longer matches it) and ``normal`` (a +Y-up tangent-space normal map; its
    alpha gets the heights where sizes agree); every other kind is read by its record's
    reader (:func:`bumpkit.io.map_files.read_color_map` for sRGB colour, else
    :func:`~bumpkit.io.map_files.read_value_map`); a 2D-array kind's file (``layer``,
    ``layer_color``) holds its layers stacked top to bottom, layer 0 at the top
    (:func:`bumpkit.scenes.layer_maps.stacked_layers`). A given map drops the texture transform
    of its sampler (the file's image is not the model's). The map set's name lists the
    files. Bad files are one-line :class:`~bumpkit.errors.InputError` errors naming them.
    """
    from dataclasses import fields, replace

    from bumpkit.io.map_files import read_color_map, read_value_map
    from bumpkit.map_kinds import MATERIAL_KINDS

    given = {**{k: Path(v) for k, v in (files or {}).items()},
             **{k: Path(v) for k, v in (("color", color), ("height", height), ("normal", normal)) if v is not None}}
    changes, names, dropped = {}, [], set()
    own = {f.name for f in fields(maps)}
    for kind in MATERIAL_KINDS:  # unit order: colour, normal, ..., so heights come before the normal's alpha
        path = given.get(kind.name)
        if path is None or kind.name == "normal":
            continue
        dropped.add(kind.sampler)
        names.append(path.name)
        if kind.name == "color":
            changes["color"] = read_color_map(path)
        elif kind.name == "height":
            changes["height"] = read_height_file(path)
            changes["normal"] = None  # a given normal map no longer matches the new heights
            dropped.add("normal")
        else:
            array = read_color_map(path) if kind.reads == "color" else read_value_map(path, channels=kind.channels)
            if kind.layers:  # a 2D array: the image holds its layers stacked top to bottom
                from bumpkit.scenes.layer_maps import stacked_layers

                array = stacked_layers(array, len(kind.layers), path)
            if kind.name in own:
                changes[kind.name] = array
                if f"{kind.name}_srgb" in own:
                    changes[f"{kind.name}_srgb"] = True  # the colour reader's values are sRGB-encoded
            else:
                changes["extra"] = {**maps.extra, **changes.get("extra", {}), kind.name: array}
    if "normal" in given:
        changes["normal"] = read_normal_file(given["normal"], changes.get("height", maps.height))
        dropped.add("normal")
        names.append(given["normal"].name)
    if dropped:  # the file's image is not the model's: its transform and sampler go with it
        changes["uv_transforms"] = {k: v for k, v in maps.uv_transforms.items() if k not in dropped}
        changes["samplers"] = {k: v for k, v in maps.samplers.items() if k not in dropped}
    if names:
        changes["name"] = "+".join(names)
    return replace(maps, **changes) if changes else maps


MATERIAL_MAP_FIELDS = ("color", "height", "normal", "specular", "gloss", "color_wrap", "color_wrap_t",
                       "color_filter")
"""What a built-in material puts on a model's first mesh (``material`` with a model file):
its maps and how they are sampled; the file's metallic-roughness, occlusion and emission stay."""


def with_material(maps: SurfaceMaps, material: str) -> SurfaceMaps:
    """A model mesh's ``maps`` with the built-in ``material``'s maps in their place
    (:data:`MATERIAL_MAP_FIELDS`); the file's texture transforms and samplers of those maps are dropped."""
    from dataclasses import replace

    from bumpkit.map_kinds import MAP_KINDS as KINDS
    from bumpkit.scenes.library import material as builtin

    source = builtin(material)
    changes = {name: getattr(source, name) for name in MATERIAL_MAP_FIELDS}
    replaced = {KINDS[name].sampler for name in ("color", "normal", "specular", "gloss", "height")}
    changes["uv_transforms"] = {k: v for k, v in maps.uv_transforms.items() if k not in ("color", "normal")}
    changes["samplers"] = {k: v for k, v in maps.samplers.items() if k not in replaced}
    changes["name"] = f"{maps.name} + {material}"
    return replace(maps, **changes)


def surface_maps(material: str = "planet", *, color: str | Path | None = None, height: str | Path | None = None,
                 normal: str | Path | None = None, files: Mapping[str, str | Path] | None = None) -> SurfaceMaps:
    """The built-in ``material``'s maps with the given image files in their place
    (:func:`with_map_files`)."""
    from bumpkit.scenes.library import material as builtin

    return with_map_files(builtin(material), color=color, height=height, normal=normal, files=files)
