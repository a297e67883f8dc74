"""Students' shaders drawn in a child process, with a time limit per frame.

A shader that never finishes a frame (a loop that never ends) would hang the process
that draws it, and on a real GPU possibly the desktop with it; a driver that crashes on
a shader takes its process along. So homework mode never draws a student's program in
its own process: :class:`DrawingProcess` starts the drawing process
(:mod:`bumpkit.homework.worker`) once, keeps it warm (one EGL context, the scene's
textures, the answer's frames) and sends it one request at a time over a socket pair,
waiting at most

* the time limit (:func:`time_limit`: ``--time-limit S``, else ``$BUMPKIT_TIME_LIMIT``,
  else :data:`DEFAULT_TIME_LIMIT`) for each step of the student's: compiling and
  linking, and each frame;
* :data:`SETUP_SECONDS` for bumpkit's own work: starting, making the scene's textures,
  drawing the answer and the usual mistakes.

When a step takes longer the process is killed (SIGKILL) and
:class:`ShaderTimeLimitError` is raised; when the process dies (a driver crash) it is
:class:`DrawingCrashError`. Both are one line with exit status 1, and the next request
starts a fresh process (about 0.5 s) and gives it the scene again. This process never
waits on the driver, so it never hangs.
"""

from __future__ import annotations

import math
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

from bumpkit.errors import BumpkitError, InputError
from bumpkit.i18n import N_, Text, tr

DEFAULT_TIME_LIMIT = 5.0
"""Seconds a student's shaders may take to build or to draw one frame: a frame of the
homework takes 5 to 50 ms on llvmpipe at 640x480, so 5 s is only ever reached by a
loop that does not end."""

TIME_LIMIT_ENV = "BUMPKIT_TIME_LIMIT"
SETUP_SECONDS = 120.0
"""Seconds bumpkit's own steps may take (a first run compiles numba's kernels)."""

_REAP_SECONDS = 5.0


def time_limit(given: float | None = None) -> float:
    """The time limit per frame: ``given`` (``--time-limit``), else ``$BUMPKIT_TIME_LIMIT``,
    else :data:`DEFAULT_TIME_LIMIT`. Raises InputError for a value that is not > 0."""
    if given is not None:
        return float(given)
    text = os.environ.get(TIME_LIMIT_ENV, "").strip()
    if not text:
        return DEFAULT_TIME_LIMIT
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise InputError(tr("{variable}={value}: must be a number of seconds greater than 0", variable=TIME_LIMIT_ENV,
                            value=repr(text)))
    return value


class ShaderTimeLimitError(BumpkitError):
    """A student's shaders took longer than the time limit to build or draw a frame."""

    MESSAGES = {"finish a frame": N_("your shader did not finish a frame in {seconds} s: look for a loop that never ends"),
                "compile and link": N_("your shader did not compile and link in {seconds} s: look for a loop that "
                                       "never ends")}
    """The message of each step timed (whole sentences: the word order differs between languages)."""

    def __init__(self, seconds: float, step: str = "finish a frame"):
        self.seconds = seconds
        super().__init__(tr(self.MESSAGES[step], seconds=f"{seconds:g}"))


class DrawingCrashError(BumpkitError):
    """The drawing process died (a crash in the OpenGL driver, or killed from outside)."""

    def __init__(self, how: str, during: str):
        self.how = how
        super().__init__(tr("the drawing process crashed ({how}) while {during}: the OpenGL driver failed on these "
                            "shaders; simplify the last thing you changed", how=how, during=tr(during)))


class DrawingStuckError(BumpkitError):
    """bumpkit's own drawing took longer than :data:`SETUP_SECONDS`."""

    def __init__(self, seconds: float, during: str):
        super().__init__(tr("the drawing process did not finish {during} in {seconds} s: the OpenGL driver seems stuck",
                            during=tr(during), seconds=f"{seconds:g}"))


def _how_it_ended(returncode: int | None) -> str:
    if returncode is None:
        return Text(N_("it closed its connection"))
    if returncode < 0:
        try:
            return Text(N_("killed by {signal}"), signal=signal.Signals(-returncode).name)
        except ValueError:
            return Text(N_("killed by signal {number}"), number=-returncode)
    return Text(N_("exit status {status}"), status=returncode)


class DrawingProcess:
    """The drawing process, seen from bumpkit: started on first use, restarted after a
    kill or a crash (see the module notes). Use it as a context manager, or call
    :meth:`close`.

    ``kills`` counts the processes killed or lost (tests read it). With ``answer`` false
    the scene request makes the textures only and draws no answer first (for drawing
    without comparing: ``homework run``).
    """

    def __init__(self, *, time_limit: float = DEFAULT_TIME_LIMIT, setup_limit: float = SETUP_SECONDS,
                 answer: bool = True):
        if not (math.isfinite(time_limit) and time_limit > 0):
            raise InputError(tr("time limit {seconds} s: must be greater than 0", seconds=f"{time_limit:g}"))
        self.time_limit = float(time_limit)
        self.setup_limit = float(setup_limit)
        self.answer = bool(answer)  # False: the scene request draws no answer (nothing will be compared)
        self.kills = 0
        self.renderer_name: str | None = None
        self._proc: subprocess.Popen | None = None
        self._conn = None
        self._ready = False
        self._busy = False
        self._scene = None
        self._size: tuple[int, int] | None = None
        self._scene_sent = False
        self.scene_facts: dict | None = None
        """The current scene's ``clear_color`` and ``cycle_seconds``, as the drawing process made it."""

    # --- the process ---------------------------------------------------------------
    def start(self) -> None:
        """Start the process without waiting for it (its EGL context is made meanwhile)."""
        if self._proc is not None:
            return
        from multiprocessing.connection import Connection

        import bumpkit

        ours, theirs = socket.socketpair()
        env = dict(os.environ)
        root = str(Path(bumpkit.__file__).resolve().parents[1])  # the same bumpkit in the child
        env["PYTHONPATH"] = os.pathsep.join([root] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "bumpkit.homework.worker", str(theirs.fileno()), str(os.getpid())],
                pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, env=env,
            )
        finally:
            theirs.close()
        self._conn = Connection(ours.detach())
        self._ready = False
        self._scene_sent = False

    def _forget_process(self) -> None:
        if self._conn is not None:
            self._conn.close()
        self._proc, self._conn, self._ready, self._busy, self._scene_sent = None, None, False, False, False

    def _kill(self) -> None:
        if self._proc is not None:
            self._proc.kill()
            try:
                self._proc.wait(timeout=_REAP_SECONDS)
            except subprocess.TimeoutExpired:  # stuck in the driver: leave it to the OS
                pass
            self.kills += 1
        self._forget_process()

    def _crashed(self, during: str):
        proc = self._proc
        returncode = None
        if proc is not None:
            try:
                returncode = proc.wait(timeout=_REAP_SECONDS)
            except subprocess.TimeoutExpired:
                proc.kill()
        self.kills += 1
        self._forget_process()
        return DrawingCrashError(_how_it_ended(returncode), during)

    def _receive(self, limit: float, during: str, on_timeout):
        if not self._conn.poll(limit):
            self._kill()
            raise on_timeout
        try:
            message = self._conn.recv()
        except (EOFError, OSError):
            raise self._crashed(during) from None
        self._busy = False
        return message

    def _ensure_ready(self) -> None:
        self.start()
        if self._ready:
            return
        self._busy = True
        kind, value = self._receive(self.setup_limit, N_("starting"), DrawingStuckError(self.setup_limit, N_("starting")))
        if kind != "ready":  # no OpenGL there: the error says what to install
            self._kill()
            raise value
        self._ready = True
        self.renderer_name = value
        if self._scene is not None and not self._scene_sent:
            self._scene_sent = True
            self.scene_facts = self._call(("scene", self._scene, self._size, self.answer), self.setup_limit,
                                          N_("preparing the scene"), None)

    def _call(self, request: tuple, limit: float, during: str, student_step: str | None):
        """Send one request, wait at most ``limit`` seconds for its reply, and return it."""
        self._ensure_ready()
        try:
            self._conn.send(request)
        except OSError:
            raise self._crashed(during) from None
        self._busy = True
        timeout = ShaderTimeLimitError(limit, student_step) if student_step else DrawingStuckError(limit, during)
        kind, value = self._receive(limit, during, timeout)
        if kind == "ok":
            return value
        if kind == "error":
            raise value
        raise RuntimeError(f"the drawing process failed while {during}:\n{value}")

    # --- what it draws ---------------------------------------------------------------
    def use_scene(self, scene, size: tuple[int, int]) -> dict:
        """Draw ``scene`` at ``size`` from now on (sent again to a restarted process).

        ``scene`` is a :class:`~bumpkit.render.Scene` or a
        :class:`~bumpkit.homework.scene_files.SceneFiles` (loaded there; a map that cannot
        be read is an InputError here). Returns :attr:`scene_facts`.
        """
        size = (int(size[0]), int(size[1]))
        if scene is self._scene and size == self._size and self._scene_sent:
            return self.scene_facts
        self._scene, self._size, self._scene_sent = scene, size, False
        try:
            self._ensure_ready()
            if not self._scene_sent:
                self._scene_sent = True
                self.scene_facts = self._call(("scene", scene, size, self.answer), self.setup_limit, N_("preparing the scene"),
                                              None)
        except BaseException:
            self._scene_sent = False  # not set up there: the next request tries again
            raise
        return self.scene_facts

    def build(self, vert: Path, frag: Path) -> None:
        """Compile and link the student's files (StudentShaderError, InputError)."""
        self._need_scene()
        self._call(("build", Path(vert), Path(frag)), self.time_limit, N_("compiling your shaders"), "compile and link")

    def frame(self, phase: float, *, send: bool = True):
        """The student's frame at ggsample09's phase ``t``: (H, W, 4) uint8, row 0 = top.
        With ``send`` false it stays in the drawing process (for :meth:`save_frame`): None."""
        self._need_scene()
        return self._call(("frame", float(phase), bool(send)), self.time_limit, N_("drawing your shaders"), "finish a frame")

    def save_frame(self, path: Path, *, protect=()) -> tuple[str | None, bool]:
        """Write the last frame to ``path`` (:func:`bumpkit.io.write_picture`, the format
        by extension, over the scene's clear colour): (the picture's note or None, whether
        the frame is blank).

        The drawing process encodes the picture into a private folder of this process,
        and this process moves it into place with :func:`bumpkit.io.atomic_output`: an
        interrupt, or the drawing process killed while it writes, leaves nothing beside
        ``path`` (the folder goes with this call).
        """
        import shutil
        import tempfile

        from bumpkit.errors import OutputError
        from bumpkit.io.atomic import atomic_output, cannot_write

        self._need_scene()
        path = Path(path)
        folder = Path(tempfile.mkdtemp(prefix="bumpkit-frame-"))
        try:
            encoded = folder / f"frame{path.suffix}"
            try:
                note, blank = self._call(("save", encoded, path), self.setup_limit, N_("writing the picture"), None)
            except OutputError as err:  # the private copy failed (a full disk): said of the picture
                from bumpkit.errors import message
                from bumpkit.io._text import show_path

                said = message(err)
                if isinstance(said, Text) and said.fields.get("path") == show_path(encoded) and "reason" in said.fields:
                    reason = said.fields["reason"]  # the private copy's cause, said of the picture
                    raise cannot_write(path, reason) from None
                raise
            with atomic_output(path, protect=protect) as temp:
                temp.write_bytes(encoded.read_bytes())  # through Python's files, as every writer (tests/faults)
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        return note, blank

    def judge(self, frames, phases, thresholds, heat_map_name: str | None = None):
        """:func:`bumpkit.homework.check.judge_frames` in the drawing process. ``frames``
        None: the frames it drew at ``phases`` since the last :meth:`build` (none sent)."""
        self._need_scene()
        frames = None if frames is None else list(frames)
        return self._call(("judge", frames, tuple(float(p) for p in phases), thresholds, heat_map_name), self.setup_limit,
                          N_("drawing the answer and the usual mistakes"), None)

    def check(self, vert: Path, frag: Path, *, phases, thresholds, heat_map_name: str | None = None):
        """Build, draw every phase under the time limit, then judge: a CheckResult."""
        self.build(vert, frag)
        for phase in phases:
            self.frame(phase, send=False)  # kept there: only the result crosses
        return self.judge(None, phases, thresholds, heat_map_name)

    def _need_scene(self) -> None:
        if self._scene is None:
            raise RuntimeError("DrawingProcess.use_scene() must come first")

    # --- the end -----------------------------------------------------------------------
    def close(self) -> None:
        """End the process: asked to quit when idle, killed when busy or slow to go."""
        if self._proc is None:
            return
        if self._busy:
            self._kill()
            return
        try:
            self._conn.send(("quit",))
            self._proc.wait(timeout=2.0)
        except (OSError, subprocess.TimeoutExpired):
            self._proc.kill()
            self._proc.wait(timeout=_REAP_SECONDS)
        self._forget_process()

    def __enter__(self) -> "DrawingProcess":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
