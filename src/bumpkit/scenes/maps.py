"""The maps a scene is textured with: a built-in material, with any map the user gives in
its place (``color``, ``height``, ``normal`` image files)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit.errors import InputError

if TYPE_CHECKING:
    from bumpkit.render.scene import SurfaceMaps

MAP_KINDS = (("color", "colour map"), ("height", "height map"), ("normal", "normal map"))
"""The maps a user may give, and what a message calls each."""


def check_map_files(*, color=None, height=None, normal=None) -> None:
    """Each given map file exists and is a file (one line naming it otherwise)."""
    from bumpkit.validation import require_file

    given = {"color": color, "height": height, "normal": normal}
    for key, what in MAP_KINDS:
        require_file(given[key], what)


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
        raise InputError(f"{path}: this looks like a normal map (bluish, unit vectors), not a height map; "
                         f"give it with --normal, or make heights with: bumpkit bake height {path} -o HEIGHT.png")
    return read_height_map(path, unit=True)


def read_normal_file(path: Path, heights=None):
    """(H, W, 4) float32: a tangent-space normal map file decoded to signed vectors
    (``2 c - 1``), alpha the ``heights`` where their size agrees (else 0); a grey file
    is refused as a height map."""
    import numpy as np

    from bumpkit.io.map_files import NotVectorsError, read_normal_map
    from bumpkit.io.map_kinds import looks_like_height_map

    grey = (f"{path}: this is a grey image, a height map rather than a normal map; "
            f"give it with --height, or bake one with: bumpkit bake normal {path} -o NORMAL.png")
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
                   normal: str | Path | None = None) -> SurfaceMaps:
    """``maps`` with the given image files in place of its maps.

    ``color`` (PNG/TGA/JPEG, alpha = coverage), ``height`` (heights in 0..1; a given height drops the normal
    map, which no longer matches it) and ``normal`` (a +Y-up tangent-space normal map; its
    alpha gets the heights where sizes agree). The map set's name lists the files. Bad
    files are one-line :class:`~bumpkit.errors.InputError` errors naming them.
    """
    from dataclasses import replace

    from bumpkit.io.map_files import read_color_map

    changes, names = {}, []
    if color is not None:
        changes["color"] = read_color_map(Path(color))
        changes["uv_transforms"] = {k: v for k, v in maps.uv_transforms.items() if k != "color"}
        names.append(Path(color).name)
    if height is not None:
        changes["height"] = read_height_file(Path(height))
        changes["normal"] = None  # a given normal map no longer matches the new heights
        changes["uv_transforms"] = {k: v for k, v in changes.get("uv_transforms", maps.uv_transforms).items()
                                    if k != "normal"}
        names.append(Path(height).name)
    if normal is not None:
        changes["normal"] = read_normal_file(Path(normal), changes.get("height", maps.height))
        changes["uv_transforms"] = {k: v for k, v in changes.get("uv_transforms", maps.uv_transforms).items()
                                    if k != "normal"}
        names.append(Path(normal).name)
    if names:
        changes["name"] = "+".join(names)
    return replace(maps, **changes) if changes else maps


MATERIAL_MAP_FIELDS = ("color", "height", "normal", "specular", "gloss", "color_wrap", "color_wrap_t",
                       "color_filter")
"""What a built-in material puts on a model's first mesh (``material`` with a model file):
its maps and how they are sampled; the file's metallic-roughness, occlusion and emission stay."""


def with_material(maps: SurfaceMaps, material: str) -> SurfaceMaps:
    """A model mesh's ``maps`` with the built-in ``material``'s maps in their place
    (:data:`MATERIAL_MAP_FIELDS`); the file's texture transforms of those maps are dropped."""
    from dataclasses import replace

    from bumpkit.scenes.library import material as builtin

    source = builtin(material)
    changes = {name: getattr(source, name) for name in MATERIAL_MAP_FIELDS}
    changes["uv_transforms"] = {k: v for k, v in maps.uv_transforms.items() if k not in ("color", "normal")}
    changes["name"] = f"{maps.name} + {material}"
    return replace(maps, **changes)


def surface_maps(material: str = "planet", *, color: str | Path | None = None, height: str | Path | None = None,
                 normal: str | Path | None = None) -> SurfaceMaps:
    """The built-in ``material``'s maps with the given image files in their place
    (:func:`with_map_files`)."""
    from bumpkit.scenes.library import material as builtin

    return with_map_files(builtin(material), color=color, height=height, normal=normal)
