"""``bumpkit demo``: the lecture's homework scene without and with bump mapping, as files.

Writes into ``./bumpkit-demo/`` (or ``--output-dir``):

* ``compare.png``: ggsample09 as shipped next to the bump-mapped answer, labelled;
* ``turntable.mp4``: one 5 s animation cycle (two turns) at 30 fps;
* ``turntable.gif``: the same at half size, for pages and chats.

The files are the demo's own: running it again replaces them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bumpkit.commands.outputs import check_outputs
from bumpkit.commands.progress import progress_bar
from bumpkit.commands.turntable import turntable_frames
from bumpkit.commands.scene_options import (
    add_scene_options, build_request, check_inputs, input_paths, scene_request,
)
from bumpkit.io.folders import prepare_output_folder
from bumpkit.io.output_names import add_output_option
from bumpkit.i18n import N_, Text, tr


COMPARE_PHASE = 0.125
"""A phase that shows both continents and open sea under the highlight."""

FILES = ("compare.png", "turntable.mp4", "turntable.gif")
FILE_FPS, FILE_SECONDS = 30.0, 5.0
"""The turntable's frame rate and length unless --fps and --seconds say."""
"""What the demo writes into its folder; a second run replaces them."""


def register(sub) -> None:
    from bumpkit import validation
    from bumpkit.cli import frame_rate, option_type, parse_size

    p = sub.add_parser("demo", help="render the ggsample09 scene without/with bump mapping and a turntable animation",
                       description="Write a labelled without/with comparison and a turntable animation (MP4 + GIF) of the ggsample09 scene.")
    add_output_option(p, "--output-dir", kinds=("folder",), default=Path("bumpkit-demo"), help="folder for the files (default ./bumpkit-demo)")
    p.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH", help="frame size (default 640x480)")
    p.add_argument("--fps", type=frame_rate, default=None, help=Text(N_("animation frame rate (default {file_fps})"), file_fps=format(FILE_FPS, "g")))
    p.add_argument("--seconds", type=option_type(lambda text: validation.positive(text, "seconds"), "seconds"), default=None,
                   help=Text(N_("animation length (default {file_seconds}: one cycle)"), file_seconds=format(FILE_SECONDS, "g")))
    p.add_argument("--view", action=argparse.BooleanOptionalAction, default=None,
                   help="open the interactive viewer (default: when a display is there, the output is a terminal and CI is unset)")
    add_scene_options(p, "demo")
    p.set_defaults(run=run)


def run(args) -> int:
    from bumpkit.animation import animation_format
    from bumpkit.errors import MissingExtraError, UsageError
    from bumpkit.render import Renderer
    from bumpkit.viewer import demo_opens_viewer, run_demo_viewer

    opens, reason = demo_opens_viewer(args.view)
    if opens:
        from bumpkit.viewer.window import require_display

        require_display()  # before any work, as the other commands check OpenGL first
        for option, value in (("--fps", args.fps), ("--seconds", args.seconds)):
            if value is not None:
                raise UsageError(Text(N_("{option} {value}: shapes the files demo writes, and it opens the "
                                           "viewer, which plays in real time (add --no-view to write the files)"), option=option, value=format(value, "g")))
        return run_demo_viewer(demo_viewer_options(args))
    if args.view is None:
        print(tr("bumpkit demo: not opening the viewer ({reason}); writing files to {output_dir}", reason=reason, output_dir=args.output_dir), file=sys.stderr)
    check_inputs(args)
    out_dir: Path = args.output_dir
    sheet_path, mp4_path, gif_path = (out_dir / name for name in FILES)
    try:
        animation_format(mp4_path, size=args.size)
    except MissingExtraError as missing:  # the core install: picture and GIF only
        print(tr("bumpkit demo: no {name}: {missing}", name=mp4_path.name, missing=missing), file=sys.stderr)
        mp4_path = None
    protect = input_paths(args)
    with Renderer(size=args.size) as renderer:  # first: no OpenGL should fail before any work
        scene = demo_scene(args)
        _refuse_a_still_turntable(renderer, scene, args)
        prepare_output_folder(out_dir, "the demo's files")
        # demo's files are its own: a second run replaces them (bumpkit.commands.outputs)
        check_outputs(own=[p for p in (sheet_path, mp4_path, gif_path) if p is not None], protect=protect)
        return _write_files(renderer, scene, args, sheet_path, mp4_path, gif_path, protect)


def _refuse_a_still_turntable(renderer, scene, args) -> None:
    """--fps and --seconds shape the turntable: refused where nothing moves (one still frame)."""
    given = [(o, v) for o, v in (("--fps", args.fps), ("--seconds", args.seconds)) if v is not None]
    from bumpkit.scenes.applies import moves

    if given and not moves(scene, "ggsample09-bump", renderer):
        from bumpkit.errors import UsageError

        option, value = given[0]
        raise UsageError(Text(N_("{option} {value}: nothing on this stage moves, so the turntable is one still "
                                   "frame whatever its rate and length"), option=option, value=format(value, "g")))


def demo_viewer_options(args):
    """The viewer's options for ``bumpkit demo``'s arguments (maps options, ``--size``,
    ``--output-dir`` for screenshots)."""
    from bumpkit.viewer.launch import demo_viewer_options as options

    check_inputs(args)
    return options(scene=demo_scene(args), view_size=args.size, stage_name=getattr(args, "mesh", None) or "sphere",
                   screenshot_dir=args.output_dir, protect=input_paths(args))


def demo_scene(args):
    """The ggsample09 scene with the maps options (no preset, time or parameters of its own)."""
    req = scene_request(args, preset=None, technique=None, params=(), scene_file=None, time=None, seconds=None,
                        stage_command="demo")
    return build_request(req).scene


def _write_files(renderer, scene, args, sheet_path, mp4_path, gif_path, protect) -> int:
    from bumpkit.animation import frame_count, write_gif, write_mp4
    from bumpkit.compose import labelled_grid
    from bumpkit.io import write_picture

    clear = scene.clear_color
    fps, seconds = args.fps or FILE_FPS, args.seconds or FILE_SECONDS

    without = renderer.render(scene, "ggsample09", COMPARE_PHASE)
    with_bump = renderer.render(scene, "ggsample09-bump", COMPARE_PHASE)
    sheet = labelled_grid([without, with_bump], ["without: ggsample09 as shipped", "with: bump mapping (normal map, nz = 10)"])
    written = [write_picture(sheet_path, sheet, protect=protect)]

    with progress_bar() as progress:
        task = progress.add_task(tr("rendering turntable"), total=frame_count(fps, seconds))
        frames = turntable_frames(renderer, scene, "ggsample09-bump", fps=fps, seconds=seconds,
                                  progress=lambda: progress.advance(task))
        if mp4_path is not None:
            progress.update(task, description=tr("encoding MP4"))
            written.append(write_mp4(mp4_path, frames, fps=fps, background=clear, protect=protect))
        progress.update(task, description=tr("encoding GIF"))
        small = [_half(f) for f in frames]
        written.append(write_gif(gif_path, small, fps=fps, seconds=seconds, background=clear,
                                 protect=protect))
    print(tr("bumpkit demo wrote:"))
    for path in written:
        print(f"  {path}")
    return 0


def _half(frame):
    """2x2 box filter (GIFs are for sharing: half size keeps them a few MB)."""
    h, w = (frame.shape[0] // 2) * 2, (frame.shape[1] // 2) * 2
    if h == 0 or w == 0:
        return frame
    import numpy as np

    f = frame[:h, :w].astype(np.uint16)
    return ((f[0::2, 0::2] + f[1::2, 0::2] + f[0::2, 1::2] + f[1::2, 1::2] + 2) // 4).astype(np.uint8)
