"""Options shared by the commands that draw the ggsample09 scene (render, demo, bench)."""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.render.scene import NORMAL_FORMATS, Scene, SurfaceMaps, builtin_maps, ggsample09_scene


def add_map_options(parser: argparse.ArgumentParser) -> None:
    from bumpkit.cli import positive_float

    group = parser.add_argument_group("maps")
    group.add_argument("--color", type=Path, metavar="IMG", help="colour map (PNG/TGA/JPEG); default: the built-in planet")
    group.add_argument("--height", type=Path, metavar="IMG", help="height map; a colour image is read as its luminance (Rec. 709) unless R = G = B")
    group.add_argument("--material", default=None, metavar="NAME", help="built-in maps: planet (default) or bricks")
    group.add_argument("--nz", type=positive_float, default=10.0, help="z share of the normal made from the height map (default 10, as ggsample09)")
    group.add_argument("--normal-format", choices=NORMAL_FORMATS, default="rgba8", help="internal format of the normal map texture (default rgba8)")


def input_paths(args) -> list[Path]:
    return [p for p in (args.color, args.height) if p is not None]


def load_maps(args, default_material: str = "planet") -> SurfaceMaps:
    """The user's maps where given, the built-in material for the rest."""
    from bumpkit.io import read_height, read_image

    base = builtin_maps(args.material or default_material)
    color = base.color
    height = base.height
    names = []
    if args.color is not None:
        color = read_image(args.color, channels=4)
        names.append(args.color.name)
    if args.height is not None:
        height = read_height(args.height)
        names.append(args.height.name)
    return SurfaceMaps(color=color, height=height, name="+".join(names) or base.name)


def build_scene(args, default_material: str = "planet") -> Scene:
    try:
        return ggsample09_scene(load_maps(args, default_material), nz=args.nz, normal_format=args.normal_format)
    except ValueError as exc:
        raise InputError(str(exc)) from exc
