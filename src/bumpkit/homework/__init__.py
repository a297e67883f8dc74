"""Homework mode: run a student's own ggsample09 shaders, unchanged, and grade them.

* :func:`init_folder` writes the starting folder (``ggsample09.vert``/``.frag``,
  ``color.tga``, ``height.tga``), as the original ships it.
* :func:`build_student_program` compiles the student's files exactly as they are, with
  the original's interface (``fc`` on attachment 0; attributes and uniforms by name) and
  raises :class:`StudentShaderError` with file:line:column, the source line and the
  driver's message.
* :func:`homework_maps` loads the maps as the original does (TGA rows in file order);
  :func:`homework_scene` and :func:`render_frame` draw the ggsample09 frame with them.
* :func:`check_program` compares against bumpkit's answer and explains a failure with
  a :class:`~bumpkit.homework.hints.Hint` in three levels.
* :class:`~bumpkit.homework.watchdog.DrawingProcess` does the same for untrusted shaders
  in a child process with a time limit per frame (what the command line uses), and
  :mod:`bumpkit.homework.grade` / :mod:`bumpkit.homework.report` grade a class with it.
* :class:`FileWatcher` / :func:`watch` re-run on changes.

The viewer can host this mode by building the student's program with
``build_student_program(ctx, vert, frag)``, drawing it with ``Renderer.draw(program,
homework_scene(homework_maps(color, height)), t)`` and calling ``FileWatcher.poll()``
each frame to rebuild (showing ``err.report()`` when the build fails).
"""

from bumpkit.homework.check import CHECK_PHASES, CheckResult, check_program
from bumpkit.homework.compare import FrameComparison, Thresholds, compare_frames
from bumpkit.homework.diagnostics import Diagnostic, StudentShaderError
from bumpkit.homework.maps import DEFAULT_COLOR, DEFAULT_HEIGHT, homework_maps
from bumpkit.homework.program import FRAGMENT_FILE, VERTEX_FILE, build_student_program
from bumpkit.homework.scene import homework_scene, render_frame
from bumpkit.homework.starter import init_folder
from bumpkit.homework.watcher import FileWatcher, watch

__all__ = [
    "CHECK_PHASES",
    "DEFAULT_COLOR",
    "DEFAULT_HEIGHT",
    "FRAGMENT_FILE",
    "VERTEX_FILE",
    "CheckResult",
    "Diagnostic",
    "FileWatcher",
    "FrameComparison",
    "StudentShaderError",
    "Thresholds",
    "build_student_program",
    "check_program",
    "compare_frames",
    "homework_maps",
    "homework_scene",
    "init_folder",
    "render_frame",
    "watch",
]
