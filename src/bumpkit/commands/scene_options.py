"""Options shared by the commands that draw a scene (render, compare, demo, bench).

A picture is chosen by a preset (technique + built-in material + stage + parameters),
which ``--technique``, ``--material``, ``--mesh``, ``--color`` / ``--height`` and
``--set NAME=VALUE`` override piece by piece.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.render.scene import NORMAL_FORMATS, Scene, SurfaceMaps


def parse_setting(text: str) -> tuple[str, str]:
    """``NAME=VALUE``; the value is checked against the parameter's range later."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"setting {text!r} is not NAME=VALUE")
    return name.strip(), value.strip()


def add_map_options(parser: argparse.ArgumentParser) -> None:
    from bumpkit.cli import positive_float
    from bumpkit.render.library import MATERIALS, STAGES

    group = parser.add_argument_group("maps and mesh")
    group.add_argument("--color", type=Path, metavar="IMG", help="colour map (PNG/TGA/JPEG) instead of the material's")
    group.add_argument("--height", type=Path, metavar="IMG",
                       help="height map instead of the material's; a colour image is read as its luminance (Rec. 709) unless R = G = B")
    group.add_argument("--normal", type=Path, metavar="IMG",
                       help="tangent-space normal map (0.5 n + 0.5, +Y up) instead of the one made from the height map")
    group.add_argument("--material", default=None, metavar="NAME", help=f"built-in maps: {', '.join(MATERIALS)}")
    group.add_argument("--mesh", default=None, metavar="STAGE|FILE",
                       help=f"built-in stage ({', '.join(STAGES)}) or a model file (.gltf, .glb, .obj) framed by the camera")
    group.add_argument("--nz", type=positive_float, default=10.0, help="z share of the normal made from the height map (default 10, as ggsample09)")
    group.add_argument("--normal-format", choices=NORMAL_FORMATS, default=None, help="internal format of the normal map texture (default: the preset's, rgba8)")


def add_external_files_option(parser: argparse.ArgumentParser) -> None:
    """``--allow-external-files``, for the commands that load model files."""
    parser.add_argument("--allow-external-files", action="store_true",
                        help="let a model read buffers, textures and material libraries outside its own folder "
                             "(../ paths, absolute paths, links pointing out); refused by default")


def add_technique_options(parser: argparse.ArgumentParser, *, default_preset: str = "ggsample09-bump") -> None:
    parser.set_defaults(default_preset=default_preset)
    group = parser.add_argument_group("technique")
    group.add_argument("--preset", default=default_preset, help=f"preset name (default {default_preset}; see --list-presets)")
    group.add_argument("--technique", default=None, help="technique instead of the preset's (see --list-techniques)")
    group.add_argument("--set", "--param", dest="settings", type=parse_setting, action="append", default=[], metavar="NAME=VALUE",
                       help="set a parameter (repeatable); vectors as comma lists, e.g. --set light_eye=0,0,1")
    group.add_argument("--scene", type=Path, default=None, metavar="FILE.toml",
                       help="a scene file: preset, technique, material, mesh, and a [params] table (options given here win)")
    group.add_argument("--list-presets", action="store_true", help="list the presets and exit")
    group.add_argument("--list-techniques", action="store_true", help="list the techniques with their lecture sections and exit")


def print_listing(args) -> bool:
    """Handle --list-presets / --list-techniques; True when something was printed."""
    from bumpkit.techniques import CATALOGUE, PRESETS

    if getattr(args, "list_presets", False):
        width = max(len(name) for name in PRESETS)
        for preset in PRESETS.values():
            print(f"{preset.name:<{width}}  {preset.description}")
        return True
    if getattr(args, "list_techniques", False):
        width = max(len(name) for name in CATALOGUE)
        for t in CATALOGUE.values():
            print(f"{t.name:<{width}}  {t.section:<16}  {t.title}")
        return True
    return False


def input_paths(args) -> list[Path]:
    return [p for p in (args.color, args.height, getattr(args, "normal", None)) if p is not None]


def check_inputs(args) -> None:
    from bumpkit.cli import require_file

    for path, what in ((args.color, "colour map"), (args.height, "height map"), (getattr(args, "normal", None), "normal map")):
        require_file(path, what)


def load_maps(args, default_material: str = "planet") -> SurfaceMaps:
    """The user's maps where given, the built-in material for the rest."""
    from dataclasses import replace

    import numpy as np

    from bumpkit.io import load_image, read_height, read_image
    from bumpkit.io.map_kinds import looks_like_height_map, looks_like_normal_map, preview
    from bumpkit.render.library import material

    base = material(args.material or default_material)
    changes, names = {}, []
    # each map is read once into its final array and converted in place: a map needs
    # its decoded samples and itself, never a float copy of the file beside it
    if args.color is not None:
        changes["color"] = read_image(args.color, channels=4)
        names.append(args.color.name)
    if args.height is not None:
        probe = preview(load_image(args.height))
        if looks_like_normal_map(probe) and not looks_like_height_map(probe):
            raise InputError(f"{args.height}: this looks like a normal map (bluish, unit vectors), not a height map; "
                             f"give it with --normal, or make heights with: bumpkit bake height {args.height} -o HEIGHT.png")
        changes["height"] = read_height(args.height)
        changes["normal"] = None  # a given normal map no longer matches the new heights
        names.append(args.height.name)
    normal_path = getattr(args, "normal", None)
    if normal_path is not None:
        normal = read_image(normal_path, channels=4)  # grey files come back with R = G = B
        if looks_like_height_map(normal):
            raise InputError(f"{normal_path}: this is a grey image, a height map rather than a normal map; "
                             f"give it with --height, or bake one with: bumpkit bake normal {normal_path} -o NORMAL.png")
        rgb = normal[..., :3]
        rgb *= np.float32(2.0)
        rgb -= np.float32(1.0)
        height = changes.get("height", base.height)
        # the alpha (sea mask) only where sizes agree
        normal[..., 3] = height if height.shape == normal.shape[:2] else 0.0
        changes["normal"] = normal
        names.append(normal_path.name)
    if names:
        changes["name"] = "+".join(names)
    return replace(base, **changes) if changes else base


def build_scene(args, preset=None) -> Scene:
    """The scene for a preset (default: ggsample09's) with the command line's overrides."""
    from bumpkit.render.library import stage

    material_name = preset.material if preset is not None else "planet"
    stage_name = args.mesh or (preset.mesh if preset is not None else "sphere")
    normal_format = args.normal_format or (preset.normal_format if preset is not None else "rgba8")
    try:
        return Scene(maps=load_maps(args, material_name), nz=args.nz, normal_format=normal_format, **stage(stage_name))
    except ValueError as exc:
        raise InputError(str(exc)) from exc


SCENE_KEYS = {"preset", "technique", "material", "mesh", "normal_format", "time", "params"}


def apply_scene_file(args) -> None:
    """Fill options the command line left unset from ``--scene FILE.toml``::

        preset = "normal-map"
        material = "bricks"
        [params]
        normal_scale = 2.0
        light_eye = [3.0, 3.0, 2.0]
    """
    path = getattr(args, "scene", None)
    if path is None:
        return
    import tomllib

    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"{path}: scene file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the scene file: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from None
    unknown = sorted(set(data) - SCENE_KEYS)
    if unknown:
        raise InputError(f"{path}: unknown key {unknown[0]!r} (keys: {', '.join(sorted(SCENE_KEYS))})")
    params = data.get("params", {})
    if not isinstance(params, dict):
        raise InputError(f"{path}: [params] must be a table of NAME = value")
    if "preset" in data and args.preset == getattr(args, "default_preset", args.preset):
        args.preset = str(data["preset"])
    for key in ("technique", "material", "mesh", "normal_format"):
        if key in data and getattr(args, key, None) is None:
            setattr(args, key, str(data[key]))
    if "time" in data and getattr(args, "time", None) is None:
        args.time = float(data["time"])
    given = {name for name, _ in args.settings}
    file_settings = [(k, ",".join(map(str, v)) if isinstance(v, list) else str(v)) for k, v in params.items() if k not in given]
    args.settings = file_settings + list(args.settings)


MODEL_SUFFIXES = (".gltf", ".glb", ".obj")


def model_file(args) -> Path | None:
    """The model file ``--mesh`` names, if it names one (else a built-in stage)."""
    mesh = getattr(args, "mesh", None)
    if mesh is None or not mesh.lower().endswith(MODEL_SUFFIXES):
        return None
    path = Path(mesh)
    if not path.is_file():
        raise InputError(f"{path}: model file not found")
    return path


def resolve_technique(args, preset) -> tuple[str, dict]:
    """(technique name, parameter values): the preset's, overridden by the options."""
    from bumpkit.techniques import get_technique

    technique = get_technique(args.technique or preset.technique)
    params = dict(preset.params) if args.technique in (None, preset.technique) else {}
    params.update(dict(args.settings))
    technique.resolve(params)  # unknown names and out-of-range values fail here, before any work
    return technique.name, params


ALPHA_CHUNKS = ("chunks/alpha_cutout.frag.glsl",)


def warn_missing_alpha(args, technique_name: str) -> None:
    """A colour map without alpha is opaque (alpha 1): say so when the technique cuts out
    or blends by alpha, since nothing will be cut or blended (the documented fallback)."""
    import sys

    from bumpkit.io import load_image
    from bumpkit.techniques import get_technique

    if args.color is None:
        return
    tech = get_technique(technique_name)
    if tech.blend == "opaque" and not any(c in tech.chunks for c in ALPHA_CHUNKS):
        return
    if load_image(args.color).pixels.shape[2] in (1, 3):
        print(f"bumpkit: note: {args.color} has no alpha channel; it is read as opaque (alpha 1), "
              f"so {technique_name} cuts out or blends nothing", file=sys.stderr)
