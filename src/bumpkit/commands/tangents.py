"""``bumpkit tangents IN -o OUT.gltf|.glb``: write MikkTSpace TANGENTs into a glTF file."""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.commands.outputs import add_force_option, check_outputs
from bumpkit.commands.scene_options import add_external_files_option
from bumpkit.io.output_names import add_output_option, path_argument
from bumpkit.i18n import N_, shown, Text


def register(sub) -> None:
    p = sub.add_parser(
        "tangents",
        help="add MikkTSpace tangents to a glTF file",
        description="Generate MikkTSpace tangents (TANGENT, w = handedness) for every triangle primitive of a "
                    "glTF 2.0 file that has POSITION, NORMAL and texture coordinates, splitting vertices where "
                    "corners need different tangents, and write the result as .gltf or .glb. Everything else in "
                    "the file is kept: without a split the other attributes keep their bytes, with one they are "
                    "copied exactly. Supplied tangents are kept unless --replace is given.",
    )
    p.add_argument("input", type=path_argument, help="input .gltf or .glb")
    add_output_option(p, "-o", "--output", kinds=("model",), required=True, help="output .gltf or .glb (never the input)")
    p.add_argument("--replace", action="store_true", help="regenerate tangents that the file already has")
    add_external_files_option(p)
    add_force_option(p)
    p.add_argument("-q", "--quiet", action="store_true", help="print only the output path")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from bumpkit.errors import InputError, OutputError
    from bumpkit.mesh.gltf_document import GltfDocument
    from bumpkit.mesh.gltf_tangents import add_tangents
    from bumpkit.mesh.gltf_write import write_gltf

    source: Path = args.input
    output: Path = args.output
    if output.suffix.lower() not in (".gltf", ".glb"):
        raise OutputError(Text(N_("{output}: output must end in .gltf or .glb"), output=output))
    if not source.exists():
        raise InputError(Text(N_("{source}: file not found"), source=source))
    if source.suffix.lower() not in (".gltf", ".glb"):
        raise InputError(Text(N_("{source}: not a glTF file (expected .gltf or .glb)"), source=source))
    check_outputs([output], force=args.force, protect=[source])
    doc = GltfDocument(source, allow_external_files=args.allow_external_files)
    required = doc.json.get("extensionsRequired") or []
    if required:
        raise InputError(Text(N_("{source}: requires the glTF extension(s) {names}; bumpkit cannot rewrite "
                                   "such files safely"), source=source, names=', '.join(required)))
    document, buffers, results = add_tangents(doc, replace=args.replace)
    write_gltf(output, document, buffers, source=source, protect=[source, *_external_files(doc)])
    if not args.quiet:
        for result in results:
            print(shown(result.describe()))
    print(output)
    return 0


def _external_files(doc) -> list[Path]:
    """Buffer and image files the input refers to: never to be overwritten either."""
    uris = [b.get("uri") for b in doc.json.get("buffers", [])] + [i.get("uri") for i in doc.json.get("images", [])]
    return [doc.uri_path(u) for u in uris if isinstance(u, str) and not u.startswith("data:") and "://" not in u]
