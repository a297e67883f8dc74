"""Options shared by the commands that draw a scene (render, compare, demo, bench).

A picture is chosen by a preset (technique + built-in material + stage + parameters),
which ``--technique``, ``--material``, ``--mesh``, ``--color`` / ``--height`` and
``--set NAME=VALUE`` override piece by piece.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from bumpkit import validation
from bumpkit.errors import InputError
from bumpkit.validation import NORMAL_FORMATS

if TYPE_CHECKING:  # the CLI's parser must not import numpy: scenes are built in run()
    from bumpkit.render.scene import Scene, SurfaceMaps


def parse_setting(text: str) -> tuple[str, str]:
    """``NAME=VALUE``; the value is checked against the parameter's range later."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"setting {text!r} is not NAME=VALUE")
    return name.strip(), value.strip()


def mesh_option(text: str, *, primitives: bool = False) -> str:
    """``--mesh``: a built-in stage, a model file (by suffix), or with ``primitives`` a
    ``primitive:NAME`` (the viewer's); the file itself is checked when it is read."""
    from bumpkit.render.library import stage_name

    if text.lower().endswith(MODEL_SUFFIXES) or (primitives and text.startswith("primitive:")):
        return text
    try:
        return stage_name(text)
    except InputError as err:
        raise InputError(f"{err}, or a model file ({', '.join(MODEL_SUFFIXES)})") from None


def add_map_options(parser: argparse.ArgumentParser, *, primitives: bool = False) -> None:
    from bumpkit.cli import material_name, normal_format, nz_value, option_type
    from bumpkit.render.names import MATERIAL_NAMES, STAGE_NAMES

    parser.set_defaults(mesh_primitives=primitives)
    group = parser.add_argument_group("maps and mesh")
    group.add_argument("--color", type=Path, metavar="IMG", help="colour map (PNG/TGA/JPEG) instead of the material's")
    group.add_argument("--height", type=Path, metavar="IMG",
                       help="height map instead of the material's; a colour image is read as its luminance (Rec. 709) unless R = G = B")
    group.add_argument("--normal", type=Path, metavar="IMG",
                       help="tangent-space normal map (0.5 n + 0.5, +Y up) instead of the one made from the height map")
    group.add_argument("--material", type=material_name, default=None, metavar="NAME", help=f"built-in maps: {', '.join(MATERIAL_NAMES)}")
    group.add_argument("--mesh", type=option_type(lambda text: mesh_option(text, primitives=primitives), "mesh"),
                       default=None, metavar="STAGE|FILE",
                       help=f"built-in stage ({', '.join(STAGE_NAMES)}) or a model file (.gltf, .glb, .obj) framed by the camera")
    group.add_argument("--nz", type=nz_value, default=None,
                       help=f"z share of the normal made from the height map (default {DEFAULT_NZ:g}, as ggsample09)")
    group.add_argument("--normal-format", type=normal_format, default=None, metavar="|".join(NORMAL_FORMATS),
                       help="internal format of the normal map texture (default: the preset's, rgba8)")


def add_external_files_option(parser: argparse.ArgumentParser) -> None:
    """``--allow-external-files``, for the commands that load model files."""
    parser.add_argument("--allow-external-files", action="store_true",
                        help="let a model read buffers, textures and material libraries outside its own folder "
                             "(../ paths, absolute paths, links pointing out); refused by default")


def add_technique_options(parser: argparse.ArgumentParser, *, default_preset: str = "ggsample09-bump") -> None:
    from bumpkit.cli import preset_name, technique_name

    parser.set_defaults(default_preset=default_preset)
    group = parser.add_argument_group("technique")
    group.add_argument("--preset", type=preset_name, default=default_preset, help=f"preset name (default {default_preset}; see --list-presets)")
    group.add_argument("--technique", type=technique_name, default=None, help="technique instead of the preset's (see --list-techniques)")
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
    from bumpkit.render.scene import Scene

    material_name = preset.material if preset is not None else "planet"
    stage_name = args.mesh or (preset.mesh if preset is not None else "sphere")
    normal_format = args.normal_format or (preset.normal_format if preset is not None else "rgba8")
    nz = DEFAULT_NZ if getattr(args, "nz", None) is None else args.nz
    try:
        return Scene(maps=load_maps(args, material_name), nz=nz, normal_format=normal_format, **stage(stage_name))
    except ValueError as exc:
        raise InputError(str(exc)) from exc


DEFAULT_NZ = 10.0
"""ggsample09's z share of the normal made from the height map."""

SCENE_KEYS = {"preset", "technique", "material", "mesh", "normal_format", "nz", "time", "seconds", "params"}


def _preset(value) -> str:
    from bumpkit.techniques import get_preset

    return get_preset(value).name


def _technique(value) -> str:
    from bumpkit.techniques import get_technique

    return get_technique(value).name


def _material(value) -> str:
    from bumpkit.render.library import material_name

    return material_name(value)


SCENE_CHECKS = {
    "preset": _preset, "technique": _technique, "material": _material,
    "normal_format": validation.normal_format, "nz": validation.nz, "time": validation.phase, "seconds": validation.seconds,
}
"""The scene file's keys and their checks: the ones the command line's options use."""


def read_scene_file(path: Path, *, primitives: bool = False) -> dict:
    """A scene file's settings, each checked as its option is (``[params]`` values are
    checked against the technique later); a problem is one line naming the file."""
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
    if "time" in data and "seconds" in data:
        raise InputError(f"{path}: give time or seconds, not both")
    checked = {}
    try:
        for key, value in data.items():
            if key == "params":
                if not isinstance(value, dict):
                    raise InputError("[params] must be a table of NAME = value")
                checked[key] = dict(value)
            elif key == "mesh":
                checked[key] = mesh_option(validation.name(value, "mesh"), primitives=primitives)
            else:
                checked[key] = SCENE_CHECKS[key](value)
    except InputError as err:
        raise InputError(f"{path}: {err}") from None
    return checked


def apply_scene_file(args) -> None:
    """Fill options the command line left unset from ``--scene FILE.toml``::

        preset = "normal-map"
        material = "bricks"
        time = 0.25
        [params]
        normal_scale = 2.0
        light_eye = [3.0, 3.0, 2.0]

    Values are checked as the options are (:mod:`bumpkit.validation`); the ``[params]``
    go to :attr:`scene_settings`, checked against the technique by
    :func:`resolve_technique` with errors naming the file.
    """
    path = getattr(args, "scene", None)
    if path is None:
        return
    data = read_scene_file(path, primitives=getattr(args, "mesh_primitives", False))
    if "preset" in data and args.preset == getattr(args, "default_preset", args.preset):
        args.preset = data["preset"]
    for key in ("technique", "material", "mesh", "normal_format", "nz"):
        if key in data and getattr(args, key, None) is None:
            setattr(args, key, data[key])
    if getattr(args, "time", None) is None and getattr(args, "seconds", None) is None:
        if "time" in data:
            args.time = data["time"]
        elif "seconds" in data:
            args.seconds = data["seconds"]
    given = {name for name, _ in args.settings}
    args.scene_settings = [(k, v) for k, v in data.get("params", {}).items() if k not in given]


def scene_settings(args) -> list[tuple[str, object]]:
    """The scene file's ``[params]`` the command line does not override."""
    return list(getattr(args, "scene_settings", []))


def _checked_settings(technique, args) -> dict:
    """The scene file's then the command line's settings, each checked by the technique's
    parameter: a file's bad value names the file (exit status 1), an option's is a usage
    error (exit status 2)."""
    from bumpkit.errors import UsageError

    out = {}
    for name, value in scene_settings(args):
        try:
            out[name] = technique.parameter(name).check(value)
        except InputError as err:
            raise InputError(f"{args.scene}: {err}") from None
    for name, value in args.settings:
        try:
            out[name] = technique.parameter(name).check(value)
        except InputError as err:
            raise UsageError(str(err)) from None
    return out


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
    params.update(_checked_settings(technique, args))  # unknown names and bad values fail here, before any work
    technique.resolve(params)
    return technique.name, params


def model_scene_with_settings(args, model: Path, *, aspect: float, view=None):
    """(scene, technique, params) for a model file, the scene file's settings then the
    command line's applied to every object whose technique has them; a refused option is
    a usage error (exit status 2), as for a preset."""
    from dataclasses import replace

    from bumpkit.errors import UsageError
    from bumpkit.render.model_scene import apply_settings, model_scene
    from bumpkit.techniques import get_technique

    scene, technique, params = model_scene(model, aspect=aspect, settings=scene_settings(args), technique=args.technique,
                                           allow_external_files=getattr(args, "allow_external_files", False), view=view)
    if not args.settings:
        return scene, technique, params
    drawn = [(technique, params)] + [(get_technique(o.technique) if isinstance(o.technique, str) else o.technique, dict(o.params))
                                     for o in scene.extras]
    try:
        values = apply_settings(model, drawn, args.settings)
    except InputError as err:
        raise UsageError(str(err)) from None
    extras = tuple(replace(o, params=tuple(v.items())) for o, v in zip(scene.extras, values[1:]))
    return replace(scene, extras=extras), technique, values[0]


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


def warn_y_convention(args, technique_name: str, params: dict) -> None:
    """Say so when the ``--normal`` map's slopes fit the other Y convention than the one it
    is read with (``normal_y``): the relief would be lit from the wrong side."""
    import sys

    from bumpkit.io import read_image
    from bumpkit.maps import guess_y_convention
    from bumpkit.techniques import get_technique

    path = getattr(args, "normal", None)
    if path is None:
        return
    tech = get_technique(technique_name)
    if not tech.reads_normal_map or not any(p.name == "normal_y" for p in tech.parameters):
        return
    declared = str(params.get("normal_y", tech.parameter("normal_y").default))
    evidence = guess_y_convention(read_image(path)[..., :3] * 2.0 - 1.0)
    if evidence.convention is not None and evidence.convention != declared:
        print(f"bumpkit: note: {path}: {evidence.describe()}, but it is read with normal_y={declared}; "
              f"if the relief looks lit from the wrong side, add --set normal_y={evidence.convention}", file=sys.stderr)
