"""The drawing process: where students' shaders are compiled and drawn, apart from bumpkit.

:class:`bumpkit.homework.watchdog.DrawingProcess` starts it as ``python -m
bumpkit.homework.worker FD PARENT_PID`` (FD: its end of a socket pair) and kills it when a request
takes too long. It holds one EGL context, the scene's textures, the student's program,
and the answer's and the mistakes' frames of the current scene (so that ``--watch`` and
grading draw only the student's frames again), and answers one request at a time:

=====================================================  =======================================
request                                                reply value
=====================================================  =======================================
``("scene", scene, (width, height)[, answer])``        the scene's clear colour and cycle length (a dict):
                                                       textures made, the answer drawn once (not
                                                       with ``answer`` false); ``scene``
                                                       may be a :class:`~bumpkit.homework.scene_files.SceneFiles`,
                                                       loaded here
``("build", vert_path, frag_path)``                    None (compile errors are errors)
``("frame", phase[, send])``                           the student's frame, (H, W, 4) uint8 (None
                                                       with ``send`` false: it is kept here only)
``("save", path, shown_path)``                         the last frame written to ``path`` (a private
                                                       file the parent moves into place): (the note
                                                       naming ``shown_path`` or None, whether it is blank)
``("judge", frames, phases, thresholds, heat_name)``   a :class:`~bumpkit.homework.check.CheckResult`;
                                                       ``frames`` None: the frames drawn here at
                                                       ``phases`` since the last build, timed
                                                       against the answer's (see below)
``("quit",)``                                          (none: the process ends)
=====================================================  =======================================

A reply is ``("ok", value)``, ``("error", err)`` for a :class:`~bumpkit.errors.BumpkitError`
(a :class:`~bumpkit.homework.diagnostics.StudentShaderError` among them) or ``("bug",
traceback)``. The first message is ``("ready", renderer)`` or ``("error", err)`` when
there is no OpenGL. The process ends when its socket closes, and with its parent
(``PR_SET_PDEATHSIG`` on Linux), so a killed parent leaves no drawing process behind.

Each frame of the student's is timed as it is drawn (the draw and its read-back), and the
answer's frames when the scene comes; a judgement whose ratio is over the limit times
the answer again first, so that both sides are timed under the same load
(:mod:`bumpkit.homework.speed`).

For tests only: with ``BUMPKIT_TEST_CRASH_MARKER`` set, a fragment shader containing
that text makes the process die of SIGSEGV while drawing, as a driver crash would.
"""

from __future__ import annotations

import os
import signal
import sys
import traceback
from pathlib import Path
from bumpkit.i18n import N_, Text

CRASH_MARKER_ENV = "BUMPKIT_TEST_CRASH_MARKER"


def _die_with_parent() -> None:
    """Ask Linux to SIGKILL this process when its parent ends (no-op elsewhere)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


class _Drawing:
    """The state of the drawing process and one method per request."""

    def __init__(self):
        from bumpkit.render import Renderer

        self.renderer = Renderer(size=(64, 48))
        self.scene = None
        self.program = None
        self.reference: dict[tuple, list] = {}
        self.gallery = None
        self.crash_on_draw = False
        self.last_frame = None
        self.drawn: dict[float, object] = {}  # phase -> the student's frame, since the last build
        self.seconds: dict[float, float] = {}  # phase -> the seconds that frame took

    def scene_request(self, scene, size, answer: bool = True) -> dict:
        from bumpkit.errors import InputError
        from bumpkit.homework.scene import ORIGINAL_MAPS
        from bumpkit.homework.scene_files import SceneFiles

        if isinstance(scene, SceneFiles):
            scene = scene.load()
        try:
            self.renderer.resize(size)
        except ValueError as exc:
            raise InputError(Text(N_("--size {size}x{size2}: {exc}"), size=size[0], size2=size[1], exc=exc)) from None
        if self.scene is not None and self.scene.maps is not scene.maps:
            self.renderer.release_textures(self.scene.maps)
        if self.gallery is not None:
            self.gallery.drop_frames()
        self.scene, self.reference = scene, {}
        # bumpkit's own work, done here under the generous set-up limit and not in the
        # student's time: the textures, the normal map made from the height map, and a
        # first program compiled and drawn (a fresh context's first compile and draw set
        # up the driver's compiler, which takes a while on a busy machine); a command that
        # never compares with the answer (run) leaves that to the student's first frame
        # (tens of milliseconds more, far under any time limit)
        textures = self.renderer.scene_textures(scene)
        for name in ("color", "normal"):
            try:
                textures.get(name, **ORIGINAL_MAPS.get(name, {}))
            except InputError:
                raise  # (a ValueError too) it says what it is about already
            except ValueError as exc:  # the height map or nz cannot make a normal map
                raise InputError(Text(N_("{name}: {exc}"), name=scene.maps.name, exc=exc)) from exc
        if answer:  # (the checking modules are imported only where the answer is drawn)
            from bumpkit.homework.check import REFERENCE_TECHNIQUE

            self.renderer.render(scene, REFERENCE_TECHNIQUE, 0.0)
        return {"clear_color": tuple(float(c) for c in scene.clear_color), "cycle_seconds": float(scene.cycle_seconds)}

    def build_request(self, vert: Path, frag: Path) -> None:
        from bumpkit.homework.program import build_student_program

        if self.program is not None:
            self.renderer.forget(self.program)
            self.program.release()
            self.program = None
        self.drawn, self.seconds = {}, {}
        self.program = build_student_program(self.renderer.ctx, vert, frag)
        marker = os.environ.get(CRASH_MARKER_ENV)
        self.crash_on_draw = bool(marker) and marker in Path(frag).read_text(errors="replace")

    def frame_request(self, phase: float, send: bool = True):
        from bumpkit.homework.scene import render_frame
        from bumpkit.homework.speed import timed

        if self.program is None or self.scene is None:
            raise RuntimeError("frame requested before scene and build")
        if self.crash_on_draw:
            os.kill(os.getpid(), signal.SIGSEGV)
        self.last_frame, self.seconds[phase] = timed(lambda: render_frame(self.renderer, self.program, self.scene, phase))
        self.drawn[phase] = self.last_frame
        return self.last_frame if send else None

    def save_request(self, path: Path, shown_path: Path):
        from bumpkit.homework.scene import is_blank
        from bumpkit.io import picture_note, write_picture

        if self.last_frame is None:
            raise RuntimeError("save requested before a frame")
        background = self.scene.clear_color[:3]
        note = picture_note(shown_path, self.last_frame, background=background)
        write_picture(path, self.last_frame, background=background)
        return note, is_blank(self.last_frame, self.scene)

    def judge_request(self, frames, phases, thresholds, heat_map_name):
        from bumpkit.homework.check import judge_frames, timed_reference
        from bumpkit.homework.hints import MistakeGallery
        from bumpkit.homework.speed import FrameSpeed

        if self.gallery is None:
            self.gallery = MistakeGallery(self.renderer)
        seconds = None  # frames sent in were not drawn here: nothing to time
        if frames is None:
            missing = [p for p in phases if p not in self.drawn]
            if missing:
                raise RuntimeError(f"judge requested before the frames at {missing} were drawn")
            frames = [self.drawn[p] for p in phases]
            seconds = [self.seconds[p] for p in phases]
        key = (tuple(phases), self.renderer.size)
        if key not in self.reference:
            self.reference[key] = timed_reference(self.renderer, self.scene, phases)
        reference, answer_seconds = self.reference[key]
        if seconds is not None and FrameSpeed(tuple(seconds), answer_seconds).too_slow(thresholds.max_time_ratio):
            # the answer was timed when the scene came, maybe under another load (--watch):
            # time it again now, so that both sides are timed under the same one
            answer_seconds = timed_reference(self.renderer, self.scene, phases)[1]
        sources = getattr(self.program, "extra", None) if seconds is not None else None
        return judge_frames(self.renderer, list(frames), self.scene, phases=phases, thresholds=thresholds,
                            reference=reference, gallery=self.gallery, heat_map_name=heat_map_name,
                            sources=sources, seconds=seconds, answer_seconds=answer_seconds)


def serve(conn) -> None:
    """Answer requests on ``conn`` until it closes or ``("quit",)`` comes."""
    from bumpkit.errors import BumpkitError

    try:
        drawing = _Drawing()
    except BumpkitError as err:
        conn.send(("error", err))
        return
    conn.send(("ready", drawing.renderer.ctx.info.get("GL_RENDERER", "?")))
    handlers = {"scene": drawing.scene_request, "build": drawing.build_request,
                "frame": drawing.frame_request, "save": drawing.save_request, "judge": drawing.judge_request}
    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):
            return
        if request[0] == "quit":
            return
        try:
            reply = ("ok", handlers[request[0]](*request[1:]))
        except BumpkitError as err:
            reply = ("error", err)
        except Exception:  # a bug in bumpkit: the parent shows it in full
            reply = ("bug", traceback.format_exc())
        try:
            conn.send(reply)
        except (EOFError, OSError):
            return


def main(argv: list[str] | None = None) -> None:
    from multiprocessing.connection import Connection

    args = sys.argv[1:] if argv is None else argv
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    if len(args) > 1 and os.getppid() != int(args[1]):
        return  # the parent ended before the death signal was asked for
    conn = Connection(int(args[0]))
    try:
        serve(conn)
    finally:
        conn.close()


if __name__ == "__main__":
    main()
    # nothing is left to save: ending here skips the interpreter's teardown (every module,
    # the GL context one object at a time), so the parent waiting for the end waits less
    sys.stderr.flush()
    os._exit(0)
