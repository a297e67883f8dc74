"""Homework frames are a window's frames: ggsample09 draws into its window, and the
Renderer's framebuffer must give the same last bits (gl/window_orientation.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bumpkit.gl.window_orientation import EXTENSION

SIZE = (640, 480)
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.gl
def test_homework_frame_is_the_windows_frame(xvfb_display, tmp_path, gl_context):
    from bumpkit.gl import query_info
    from bumpkit.homework import build_student_program, homework_maps, homework_scene, init_folder, render_frame
    answer = Path(__file__).resolve().parents[1] / "homework" / "data" / "ggsample09-answer.frag"
    from bumpkit.render import Renderer

    init_folder(tmp_path)
    (tmp_path / "ggsample09.frag").write_text(answer.read_text(encoding="utf-8"), encoding="utf-8")
    phase = 0.07
    env = {k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}
    env["DISPLAY"] = xvfb_display
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    out = tmp_path / "window.npy"
    done = subprocess.run([sys.executable, "-m", "tests.viewer.window_frame", str(tmp_path), *map(str, SIZE), str(phase), str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    window = np.load(out)
    assert (window[..., 3] == 255).mean() > 0.3  # the sphere is there

    scene = homework_scene(homework_maps(tmp_path / "color.tga", tmp_path / "height.tga"))
    frames = {}
    for flipped in (True, False):
        renderer = Renderer(gl_context, size=SIZE, window_orientation=flipped)
        program = build_student_program(gl_context, tmp_path / "ggsample09.vert", tmp_path / "ggsample09.frag")
        try:
            frames[flipped] = render_frame(renderer, program, scene, phase)
        finally:
            renderer.forget(program)
            program.release()
            renderer.release()
    # the picture is the same either way round
    assert np.abs(frames[False].astype(int) - window).max() <= 2
    if not done.stdout.strip().startswith(query_info(gl_context).renderer) or EXTENSION not in gl_context.extensions:
        pytest.skip(f"the window's driver ({done.stdout.strip()}) is not the test context's, or it lacks {EXTENSION}")
    assert np.array_equal(frames[True], window)
    # and the orientation is what makes it exact: a plain framebuffer object differs
    assert (frames[False] != window).any()
