"""``bumpkit bake``: the maps the techniques need, from height maps, normal maps or nothing.

    bumpkit bake normal  HEIGHT... -o OUT    normal map (ggsample09's method and others)
    bumpkit bake blinn   HEIGHT... -o OUT    Blinn's two-channel (b_u, b_v) offsets
    bumpkit bake height  NORMAL... -o OUT    height field integrated from a normal map
    bumpkit bake mips    NORMAL... -o DIR    renormalised mip chain (+ Toksvig factor)
    bumpkit bake cubemap --size N -o OUT     normalisation cube map

One input file and an ``OUT`` with a suffix (.png, .exr, .npy) make one file; several
inputs, or a folder, make ``<stem>_<map>.<ext>`` files in the folder ``OUT`` (created if
missing). This module parses, checks and plans; :mod:`bumpkit.commands.bake_work` does one
task (read, bake with :mod:`bumpkit.maps`, write).
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

from bumpkit.commands._bake_batch import (
    AUTO,
    Task,
    check_outputs,
    expand_inputs,
    parse_jobs,
    report,
    run_tasks,
    timed,
)
from bumpkit.commands.bake_work import work
from bumpkit.commands.outputs import add_force_option
from bumpkit.errors import InputError, OutputError
from bumpkit.io.folders import prepare_output_folder
from bumpkit.io.output_names import FOLDER, MAP_FORMATS, add_output_option, output_kind, path_argument
from bumpkit.i18n import N_, shown, Text


OUTPUT_FORMATS = MAP_FORMATS
_SUFFIX_FORMATS = {suffix: name for name, suffix in OUTPUT_FORMATS.items()}


# --- the command line ----------------------------------------------------------------------


def register(sub) -> None:
    parser = sub.add_parser(
        "bake",
        help="bake normal, Blinn offset, height, mip and cube maps",
        description="Bake the maps the techniques need. Conventions: row 0 is the top of the image; "
        "--y up (OpenGL, glTF, Blender) puts +y towards the top; --wrap treats maps as tileable.",
    )
    kinds = parser.add_subparsers(dest="bake_map", metavar="MAP")
    kinds.required = True
    _register_normal(kinds)
    _register_blinn(kinds)
    _register_height(kinds)
    _register_mips(kinds)
    _register_cubemap(kinds)


def _non_negative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} is not a number"), text=repr(text)))) from None
    if not (0.0 <= value < float("inf")):
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} must be a finite number >= 0"), text=repr(text))))
    return value


INPUT_HELP = {"HEIGHT": N_("height map files or folders of them"), "NORMAL": N_("normal map files or folders of them")}


def _add_inputs(parser, what: str) -> None:
    parser.add_argument("inputs", nargs="+", type=path_argument, metavar=what, help=INPUT_HELP[what])


def _add_output_options(parser, *, default_bits: int, folder_only: bool = False) -> None:
    where = N_("output folder") if folder_only else N_("output file (.png, .exr, .npy) for one input, else a folder")
    add_output_option(parser, "-o", "--output", kinds=("folder",) if folder_only else ("map", "folder"), required=True, metavar="OUT", help=where)
    group = parser.add_argument_group("output")
    group.add_argument("--format", choices=tuple(OUTPUT_FORMATS), default=None,
                       help="file format in an output folder (default png; a file's suffix decides otherwise)")
    group.add_argument("--bits", type=int, choices=(8, 16), default=None,
                       help=Text(N_("PNG sample size (default {default_bits})"), default_bits=default_bits))
    group.add_argument("--compression", choices=("fast", "small"), default=None,
                       help="PNG encoding: fast (default) or small (several times slower, smaller files); "
                       "the pixels are the same")
    group.add_argument("--half", action="store_true", help="16-bit half floats in .exr/.npy instead of 32-bit")
    add_force_option(group, N_("replace outputs that exist already (never done otherwise; inputs never)"))
    group.add_argument("--jobs", type=parse_jobs, default=AUTO, metavar="N|auto",
                       help="worker processes, each with cores/N threads; auto (default) picks processes and threads "
                       "from the files' sizes and the cores")
    parser.set_defaults(default_bits=default_bits)


def _add_slope_options(parser, *, for_normals_in: bool = False) -> None:
    from bumpkit.cli import positive_float
    from bumpkit.maps.kernels import METHODS

    group = parser.add_argument_group("slopes")
    group.add_argument("--method", choices=METHODS, default="central",
                       help=N_("derivative kernel the map was made with: central (ggsample09), sobel, scharr (3x3), "
                               "sobel5 (5x5); default central") if for_normals_in else
                       N_("derivative kernel: central (ggsample09), sobel, scharr (3x3), sobel5 (5x5); default central"))
    scale = group.add_mutually_exclusive_group()
    scale.add_argument("--strength", type=positive_float, default=None,
                       help="slope scale s: the full height range rises by s texels (default 51 = ggsample09's nz 10)")
    scale.add_argument("--nz", type=positive_float, default=None,
                       help="ggsample09's z share, the same setting spelled otherwise (strength = 510 / nz, same bits); "
                       "central + wrap + --y down on an 8-bit height is ggsample09 bit for bit")
    group.add_argument("--invert-height", action="store_true", help="white is low (use 1 - h)")
    border = group.add_mutually_exclusive_group()
    border.add_argument("--wrap", dest="border", action="store_const", const="wrap", help="the map tiles (default)")
    border.add_argument("--clamp", dest="border", action="store_const", const="clamp", help="the map does not tile: repeat the edge texel")
    group.add_argument("--y", choices=("up", "down"), default="up",
                       help="+y towards the top of the image (up: OpenGL, glTF, Blender; default) or the bottom (down: DirectX)")
    parser.set_defaults(border="wrap")


def _add_height_source_options(parser) -> None:
    group = parser.add_argument_group("height source")
    group.add_argument("--channel", choices=("luminance", "r", "g", "b", "a"), default="luminance",
                       help="which value of a colour image is the height (default luminance; R exactly where R = G = B)")
    group.add_argument("--blur", type=_non_negative_float, default=0.0, metavar="SIGMA",
                       help="Gaussian pre-blur of the height, sigma in texels (default 0)")


def _register_normal(kinds) -> None:
    p = kinds.add_parser("normal", help="normal map from a height map",
                         description="Tangent-space normal map from a height map. PNG stores 0.5 n + 0.5; "
                         ".exr and .npy store the signed normal (RGB16F / RGB32F ready).")
    _add_inputs(p, "HEIGHT")
    _add_slope_options(p)
    _add_height_source_options(p)
    p.add_argument("--alpha", choices=("height", "none", "keep"), default="height",
                   help="4th channel: the height (ggsample09; default), none, or the input's own alpha")
    _add_output_options(p, default_bits=8)
    p.set_defaults(run=run_normal)


def _register_blinn(kinds) -> None:
    p = kinds.add_parser("blinn", help="Blinn's (b_u, b_v) offset map from a height map",
                         description="Blinn's two-channel map: N' = N + b_u u + b_v v gives the normal map's normal. "
                         ".exr/.npy store (b_u, b_v) as they are; PNG stores 0.5 b / R + 0.5 in R, G (B = 0) "
                         "and prints R.")
    _add_inputs(p, "HEIGHT")
    _add_slope_options(p)
    _add_height_source_options(p)
    from bumpkit.cli import positive_float

    p.add_argument("--offset-range", type=positive_float, default=None, metavar="R",
                   help="PNG only: offsets are stored as b / R (default: the smallest power of two >= max |b|)")
    _add_output_options(p, default_bits=8)
    p.set_defaults(run=run_blinn)


def _register_height(kinds) -> None:
    p = kinds.add_parser("height", help="height field from a normal map",
                         description="Integrate a normal map back to a height field: a Fourier "
                         "(Frankot-Chellappa) solve with --wrap, the same on the mirrored map with --clamp.")
    _add_inputs(p, "NORMAL")
    _add_slope_options(p, for_normals_in=True)
    p.add_argument("--no-rescale", dest="rescale", action="store_false",
                   help="keep heights in the strength's units with mean 0 (.exr/.npy only); default: rescale to 0..1")
    _add_output_options(p, default_bits=16)
    p.set_defaults(run=run_height)


def _register_mips(kinds) -> None:
    p = kinds.add_parser("mips", help="renormalised mip chain of a normal map",
                         description="Mip levels that average the unnormalised vectors and renormalise; "
                         "written as <stem>_mip<k>.<ext> in the output folder.")
    from bumpkit.cli import positive_float, positive_int

    _add_inputs(p, "NORMAL")
    p.add_argument("--levels", type=positive_int, default=None, help="number of levels, level 0 included (default: down to 1x1)")
    p.add_argument("--toksvig", action="store_true", help="store the average length |n| (Toksvig) in alpha")
    p.add_argument("--shininess", type=positive_float, default=None, metavar="M",
                   help="with --toksvig: store the Toksvig factor |n| / (|n| + M (1 - |n|)) instead")
    _add_output_options(p, default_bits=8, folder_only=True)
    p.set_defaults(run=run_mips)


def _register_cubemap(kinds) -> None:
    from bumpkit.cli import positive_int

    p = kinds.add_parser("cubemap", help="normalisation cube map",
                         description="Each texel holds the encoded unit vector pointing at it; faces in the GL order "
                         "+X -X +Y -Y +Z -Z, as posx..negz files in the folder OUT, or one horizontal cross image.")
    p.add_argument("--size", type=positive_int, required=True, metavar="N", help="face size in texels")
    p.add_argument("--layout", choices=("faces", "cross"), default="faces", help="six files (default) or one cross image")
    add_output_option(p, "-o", "--output", kinds=("map", "folder"), required=True, metavar="OUT", help="folder (faces) or file (cross)")
    group = p.add_argument_group("output")
    group.add_argument("--format", choices=tuple(OUTPUT_FORMATS), default=None, help="face file format (default png)")
    group.add_argument("--bits", type=int, choices=(8, 16), default=None, help="PNG sample size (default 8)")
    group.add_argument("--compression", choices=("fast", "small"), default=None,
                       help="PNG encoding: fast (default) or small (several times slower, smaller files); "
                       "the pixels are the same")
    group.add_argument("--half", action="store_true", help="16-bit half floats in .exr/.npy")
    add_force_option(group, N_("replace outputs that exist already"))
    p.set_defaults(run=run_cubemap, default_bits=8, jobs=1)


# --- planning -------------------------------------------------------------------------------


def _output_format(args, *, folder_only: bool) -> tuple[str, bool]:
    """(suffix, single-file mode) from -o, --format and the inputs."""
    out: Path = args.output
    suffix = out.suffix.lower()
    single = (
        not folder_only
        and suffix in _SUFFIX_FORMATS
        and not out.is_dir()
        and len(args.inputs) == 1
        and not args.inputs[0].is_dir()
    )
    if single:
        if args.format is not None and OUTPUT_FORMATS[args.format] != suffix:
            raise InputError(Text(N_("{out}: --format {format} contradicts the file's suffix {suffix}"), out=out, format=args.format, suffix=suffix))
        chosen = suffix
    else:
        if suffix in _SUFFIX_FORMATS and not out.is_dir() and not folder_only:
            raise OutputError(Text(N_("{out}: several inputs need an output folder, not a file name"), out=out))
        if out.exists() and not out.is_dir():
            raise OutputError(Text(N_("{out}: is a file; the output must be a folder"), out=out))
        chosen = OUTPUT_FORMATS[args.format or "png"]
    _check_png_only(args, chosen)
    if args.half and chosen == ".png":
        raise InputError(Text(N_("--half applies to .exr/.npy output, not PNG")))
    return chosen, single


def _check_png_only(args, suffix: str) -> None:
    """--bits and --compression are PNG settings: refused for .exr/.npy output."""
    for flag, value in (("--bits", args.bits), ("--compression", args.compression)):
        if value is not None and suffix != ".png":
            raise InputError(Text(N_("{flag} applies to PNG output, not {suffix}"), flag=flag, suffix=suffix))


def _write_options(args, suffix: str) -> dict:
    return {"bits": args.bits or args.default_bits, "half": bool(args.half), "suffix": suffix,
            "compression": args.compression or "fast"}


def _plan(args, kind: str, options: dict, *, name: str) -> tuple[list[Task], list[Path], Path | None]:
    """One task per input, and the output folder to create (None for a single file)."""
    inputs = expand_inputs(args.inputs)  # first: an empty folder is the problem, not the output's name
    suffix, single = _output_format(args, folder_only=False)
    options = {**options, **_write_options(args, suffix)}
    if single:
        return [Task(kind, inputs[0], (args.output,), options)], inputs, None
    tasks = [Task(kind, src, (args.output / f"{src.stem}_{name}{suffix}",), options) for src in inputs]
    return tasks, inputs, args.output


def _make_folder(folder: Path) -> bool:
    """Create the output folder; whether it was made here (False: it was there)."""
    if folder.is_dir():
        return False
    if not folder.parent.is_dir():  # bake makes the folder, not its parents: a typo stays a typo
        raise OutputError(Text(N_("{folder}: cannot make the folder: {parent} does not exist"), folder=folder, parent=folder.parent))
    prepare_output_folder(folder, "the baked maps")
    return True


def _execute(args, tasks: list[Task], inputs: list[Path], folder: Path | None, command: str) -> int:
    """Check every output, create the folder, bake, report; a folder made here that no
    file reached is removed again (a bake that failed leaves nothing behind)."""
    check_outputs(tasks, inputs, force=args.force)
    made = folder is not None and _make_folder(folder)
    try:
        outcomes, elapsed = timed(lambda: run_tasks(tasks, work, jobs=args.jobs, label=f"bake {command}"))
    finally:
        if made and not any(folder.iterdir()):
            folder.rmdir()
    return report(outcomes, command=command, elapsed=elapsed)


def _slope_options(args) -> dict:
    return {
        "method": args.method,
        "strength": args.strength,
        "nz": args.nz,
        "invert": bool(args.invert_height),
        "border": args.border,
        "y": args.y,
    }


# --- subcommands -----------------------------------------------------------------------------


def run_normal(args) -> int:
    options = {**_slope_options(args), "channel": args.channel, "blur": args.blur, "alpha": args.alpha}
    tasks, inputs, folder = _plan(args, "normal", options, name="normal")
    return _execute(args, tasks, inputs, folder, "normal")


def run_blinn(args) -> int:
    options = {**_slope_options(args), "channel": args.channel, "blur": args.blur, "offset_range": args.offset_range}
    tasks, inputs, folder = _plan(args, "blinn", options, name="blinn")
    if args.offset_range is not None and tasks[0].options["suffix"] != ".png":
        raise InputError(Text(N_("--offset-range applies to PNG output only (.exr/.npy store the offsets as "
                                   "they are)")))
    return _execute(args, tasks, inputs, folder, "blinn")


def run_height(args) -> int:
    options = {**_slope_options(args), "rescale": bool(args.rescale)}
    tasks, inputs, folder = _plan(args, "height", options, name="height")
    if not args.rescale and tasks[0].options["suffix"] == ".png":
        raise InputError(Text(N_("--no-rescale keeps signed heights, which PNG cannot hold: write .exr or .npy")))
    return _execute(args, tasks, inputs, folder, "height")


def run_mips(args) -> int:
    if args.shininess is not None and not args.toksvig:
        raise InputError(Text(N_("--shininess needs --toksvig")))
    inputs = expand_inputs(args.inputs)
    suffix, _ = _output_format(args, folder_only=True)
    options = {"levels": args.levels, "toksvig": bool(args.toksvig), "shininess": args.shininess,
               **_write_options(args, suffix)}
    tasks = []
    for src in inputs:
        count = _level_count(src, args.levels)
        digits = len(str(max(0, count - 1)))  # mip00 .. mip12 sort in level order
        outputs = tuple(args.output / f"{src.stem}_mip{k:0{digits}d}{suffix}" for k in range(count))
        tasks.append(Task("mips", src, outputs, options))
    return _execute(args, tasks, inputs, args.output, "mips")


def run_cubemap(args) -> int:
    from bumpkit.maps.cube_map import FACE_NAMES, MAX_CUBE_SIZE

    if args.size > MAX_CUBE_SIZE:
        raise InputError(Text(N_("--size {size}: a cube map face may be at most {max_cube_size} texels"), size=args.size, max_cube_size=MAX_CUBE_SIZE))
    out: Path = args.output
    # the layout decides which of -o's kinds applies: one file (cross) or a folder of six (faces)
    output_kind(out, ("map",) if args.layout == "cross" else (FOLDER,), f"-o with --layout {args.layout}")
    if args.layout == "cross":
        suffix = out.suffix.lower()
        if args.format is not None and OUTPUT_FORMATS[args.format] != suffix:
            raise InputError(Text(N_("{out}: --format {format} contradicts the file's suffix {suffix}"), out=out, format=args.format, suffix=suffix))
        outputs = (out,)
    else:
        if out.exists() and not out.is_dir():
            raise OutputError(Text(N_("{out}: is a file; the faces layout writes six files into a folder"), out=out))
        suffix = OUTPUT_FORMATS[args.format or "png"]
        outputs = tuple(out / f"{name}{suffix}" for name in FACE_NAMES)
    _check_png_only(args, suffix)
    if args.half and suffix == ".png":
        raise InputError(Text(N_("--half applies to .exr/.npy output, not PNG")))
    task = Task("cubemap", None, outputs, {"size": args.size, "layout": args.layout, **_write_options(args, suffix)})
    return _execute(args, [task], [], out if args.layout == "faces" else None, "cubemap")


def _level_count(path: Path, levels: int | None) -> int:
    """How many mip levels an input makes, from its header only (0 if unreadable: the
    bake then reports the file's own error)."""
    from bumpkit.maps import mip_sizes

    size = _image_size(path)
    if size is None:
        return 0
    width, height = size
    try:
        return len(mip_sizes(height, width, levels))
    except ValueError:
        return 0


def _image_size(path: Path) -> tuple[int, int] | None:
    import numpy as np
    from PIL import Image

    try:
        suffix = path.suffix.lower()
        if suffix == ".npy":
            array = np.load(path, mmap_mode="r", allow_pickle=False)
            return int(array.shape[1]), int(array.shape[0])
        if suffix == ".exr":
            import OpenEXR

            with OpenEXR.File(str(path), header_only=True) as exr:
                low, high = exr.header()["dataWindow"]
            return int(high[0] - low[0] + 1), int(high[1] - low[1] + 1)
        with warnings.catch_warnings():
            # Sizes above Pillow's bomb limit are refused later by bumpkit's own limit.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as image:
                return image.size
    except Exception:
        return None
