"""Draw one homework frame into a real window's framebuffer and save it (run by
test_window_raster.py in a subprocess, under Xvfb).

    python -m tests.viewer.window_frame FOLDER WIDTH HEIGHT PHASE OUT.npy

FOLDER holds ggsample09.vert/.frag and color.tga/height.tga. The Renderer's own draw is
pointed at the window's default framebuffer, so the only difference from an offscreen
frame is the framebuffer drawn into. Prints the GL renderer string.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


def main(folder: str, width: str, height: str, phase: str, out: str) -> None:
    import glfw

    from bumpkit.homework import build_student_program, homework_maps, homework_scene, render_frame
    from bumpkit.render import Renderer
    from bumpkit.viewer.window import open_window

    folder, size = Path(folder), (int(width), int(height))
    window, ctx = open_window("window frame", size)
    try:
        assert tuple(glfw.get_framebuffer_size(window)) == size
        renderer = Renderer(ctx, size=size, window_orientation=False)
        renderer.targets.final = ctx.detect_framebuffer(0)  # draw and read back the window's back buffer
        program = build_student_program(ctx, folder / "ggsample09.vert", folder / "ggsample09.frag")
        scene = homework_scene(homework_maps(folder / "color.tga", folder / "height.tga"))
        np.save(out, render_frame(renderer, program, scene, float(phase)))
        print(ctx.info["GL_RENDERER"])
    finally:
        glfw.destroy_window(window)
        glfw.terminate()


if __name__ == "__main__":
    main(*sys.argv[1:])
