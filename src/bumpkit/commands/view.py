"""``bumpkit view``: the interactive viewer (a window with a panel over the Renderer).

The picture is chosen as in ``bumpkit render`` (``--preset``, ``--technique``, ``--set``,
``--scene``, maps, ``--mesh``, ``--size``, ``--time``); the panel changes everything
afterwards. Exit
status 0 when the window is closed or Esc is pressed; 2 for a refused option (usage) and
when there is no display or no OpenGL 4.1 core context (the machine lacks what the
command needs, as for every GPU command); 1 for bad input (a scene file, a map, a
``--script`` line).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bumpkit.commands.look_options import add_look_options
from bumpkit.commands.outputs import add_force_option, check_outputs
from bumpkit.i18n import N_
from bumpkit.commands.scene_options import (
    add_scene_options, check_inputs, input_paths, print_listing, scene_request, usage_errors,
)
from bumpkit.io.output_names import add_output_option, path_argument


def register(sub) -> None:
    from bumpkit.cli import parse_size, technique_name

    p = sub.add_parser(
        "view", help="open the interactive viewer: every technique live, split-view compare, hot-reloaded shaders",
        description="Open a window with the scene and a panel: technique and parameters from the catalogue, maps, mesh, "
                    "light, animation, camera (drag to orbit, right-drag to pan, wheel to zoom), split view with a "
                    "draggable divider, shader hot reload and screenshots (F12). Esc closes it.")
    add_scene_options(p, "view", primitives=True)  # the viewer orbits with the mouse: no camera options
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH",
                   help="size of the 3D view (default 640x480; the window adds the panel beside it)")
    p.add_argument("--paused", action="store_true", help="start with the animation paused")
    compare = p.add_mutually_exclusive_group()
    compare.add_argument("--split", action="store_true",
                         help="start in split view: the preset's 'without' picture on the left (or the same technique, "
                              "to compare parameter sets), the chosen technique on the right")
    compare.add_argument("--compare", type=technique_name, metavar="TECHNIQUE", default=None,
                         help="start in split view with TECHNIQUE on the left and the chosen technique on the right")
    add_output_option(p, "--screenshot-dir", kinds=("folder",), default=Path("."), metavar="DIR",
                   help="folder for screenshots (F12 / the panel's buttons; default: the current folder)")
    p.add_argument("--script", type=path_argument, default=None, metavar="FILE",
                   help="run the viewer from a command file (see bumpkit.viewer.script): for tests and recordings")
    add_force_option(p, N_("let the script's screenshot and save-state files replace files that exist already"))
    add_look_options(p)
    p.epilog = N_("--mesh also takes primitive:NAME (a bumpkit.mesh primitive) or a .gltf/.glb/.obj file. "
                  "Keys (bumpkit.viewer.view_input): Esc quit, F12 screenshot (Shift: the view only), Space play/pause, "
                  "V split view, R reset camera, H hide the panel. Drop image or model files on the window to load "
                  "them.")
    p.set_defaults(run=run)


def view_options(args):
    """The :class:`~bumpkit.viewer.app.ViewerOptions` for these arguments (checks them all)."""
    from bumpkit.scenes.library import STAGES
    from bumpkit.techniques import get_preset, get_technique
    from bumpkit.viewer.app import ViewerOptions
    from bumpkit.viewer.script import parse_script
    from bumpkit.viewer.state import LOOK

    # the viewer draws a model file's geometry with the chosen technique (not its
    # materials): --set is checked against that technique
    req = scene_request(args, materials=False)
    preset, technique, params = req.preset, req.technique.name, req.params
    check_inputs(args)
    script = parse_script(args.script) if args.script is not None else None
    if script is not None:
        check_outputs(script.outputs(), force=args.force, protect=[*input_paths(args), script.path])
    # a stage builds the scene; any other mesh (a primitive, a file) replaces its mesh later
    mesh_spec = req.mesh if req.mesh is not None and req.mesh not in STAGES else None
    scene = req.stage_scene()
    stage_name = req.mesh if req.mesh is not None and mesh_spec is None else preset.mesh
    partner = None
    if preset.compare_with is not None and technique == preset.technique:
        without = get_preset(preset.compare_with)
        partner = (without.technique, dict(without.params))
    if args.compare is not None:
        partner = (get_technique(args.compare).name, {})
    split = args.split or args.compare is not None
    if split:
        left, right = partner or (technique, dict(params)), (technique, params)
    else:
        left, right = (technique, params), partner
    # on a model file the halves draw its own materials, except a technique named here
    named = args.technique is not None
    keep = tuple(side for side, kept in (("left", args.compare is not None or (named and (not split or partner is None))),
                                         ("right", named and split)) if kept)
    phase = req.phase(scene)
    return ViewerOptions(scene=scene, left=left, right=right, split=split, view_size=tuple(args.size),
                         stage_name=stage_name, mesh=mesh_spec, playing=not args.paused, phase=phase, script=script,
                         screenshot_dir=args.screenshot_dir, protect=tuple(input_paths(args)),
                         allow_external_files=args.allow_external_files,
                         look=tuple((name, value) for name, value in args.settings if name in LOOK), keep=keep,
                         model_maps=tuple(req.map_choice.items()), lights=req.lights)


def run(args: argparse.Namespace) -> int:
    if print_listing(args):
        return 0
    from bumpkit.errors import require_extra

    require_extra("imgui_bundle", "viewer", "bumpkit view")
    require_extra("glfw", "viewer", "bumpkit view")
    from bumpkit.viewer import run_viewer
    from bumpkit.viewer.window import require_display

    require_display()  # without a display nothing else matters
    options = view_options(args)
    with usage_errors():  # a choice the model refuses (--lights on a file without lights): status 2, as render's
        state = options.initial_state()
    return run_viewer(options, state=state)
