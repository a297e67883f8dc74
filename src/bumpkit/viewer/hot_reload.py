"""Hot reload: watch the ``.glsl`` files behind the Renderer's programs and rebuild them.

Files are polled (``stat``: modification time, size, inode, so editors that save by
renaming are seen too) at most every :data:`POLL_SECONDS`. A changed file rebuilds every
cached program made from it through :meth:`ProgramCache.rebuild`, which keeps the last good
program when the new source fails; the failure is kept here, with its ``file:line`` lines,
for the panel. A program that failed on its very first build has no good version: it is
retried (by the next frame that draws it) whenever any watched file changes.
"""

from __future__ import annotations

import os
import pathlib
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import resources

from bumpkit.errors import ShaderCompileError
from bumpkit.gl.programs import ProgramCache, ProgramRecipe

POLL_SECONDS = 0.25
"""Poll period: with a rebuild of ~0.1 s an edit shows well within a second."""


def package_shader_path(name: str) -> pathlib.Path | None:
    """The file behind package shader ``name`` when the package is installed as files
    (an editable or a normal install); ``None`` from a zip, where nothing can change."""
    node = resources.files("bumpkit").joinpath("shaders")
    for part in name.split("/"):
        node = node.joinpath(part)
    return node if isinstance(node, pathlib.Path) else None


def package_shader_names() -> tuple[str, ...]:
    """Every ``.glsl`` under ``bumpkit/shaders``, as shader names (``chunks/x.frag.glsl``)."""
    root = resources.files("bumpkit").joinpath("shaders")
    if not isinstance(root, pathlib.Path):
        return ()
    return tuple(sorted(p.relative_to(root).as_posix() for p in root.rglob("*.glsl")))


def as_compile_error(exc: Exception) -> ShaderCompileError:
    """Failures other than the compiler's (a deleted include, an #include cycle, bad
    UTF-8) reported the same way: one line, kept in ``lines``."""
    if isinstance(exc, ShaderCompileError):
        if not getattr(exc, "lines", None):
            exc.lines = [str(exc)]
        return exc
    err = ShaderCompileError(" ".join(str(exc).split()))
    err.lines = [str(err)]
    return err


BUILD_FAILURES = (ShaderCompileError, OSError, ValueError)
"""What a shader build raises for a bad file: compile/link errors, a missing or unreadable
file (FileNotFoundError), an include cycle or undecodable text (ValueError)."""


@dataclass(frozen=True)
class ReloadReport:
    changed: tuple[str, ...]
    rebuilt: tuple[ProgramRecipe, ...]
    failed: tuple[ProgramRecipe, ...]
    seconds: float


Stamp = tuple[int, int, int] | None


class ShaderWatcher:
    """Polls shader files and rebuilds the programs of ``programs`` that use them."""

    def __init__(self, programs: ProgramCache, *, locate: Callable[[str], pathlib.Path | None] = package_shader_path,
                 poll_seconds: float = POLL_SECONDS, clock: Callable[[], float] = time.monotonic):
        self.programs = programs
        self._locate = locate
        self.poll_seconds = poll_seconds
        self._clock = clock
        self._stamps: dict[str, Stamp] = {}
        self._last_poll = -float("inf")
        self.errors: dict[ProgramRecipe, ShaderCompileError] = {}   # rebuilt badly: the old program runs
        self.unbuilt: dict[object, ShaderCompileError] = {}         # never built: nothing to draw with
        self.last_report: ReloadReport | None = None

    # --- what is watched ---------------------------------------------------------------
    def track(self, names: Iterable[str]) -> None:
        """Watch these shader names from now on (their current state is the baseline)."""
        for name in names:
            if name not in self._stamps and self._locate(name) is not None:
                self._stamps[name] = self._stamp(name)

    @property
    def watched(self) -> tuple[str, ...]:
        return tuple(self._stamps)

    def _stamp(self, name: str) -> Stamp:
        path = self._locate(name)
        try:
            st = os.stat(path)
        except (OSError, TypeError):
            return None
        return (st.st_mtime_ns, st.st_size, st.st_ino)

    # --- drawing that failed ------------------------------------------------------------
    def record_failure(self, key, exc: Exception) -> ShaderCompileError:
        """A draw whose program never built: remember it under ``key`` (what was drawn),
        so that it is not retried every frame; any change to a watched file retries it."""
        err = as_compile_error(exc)
        self.unbuilt[key] = err
        return err

    def blocked(self, key) -> bool:
        return key in self.unbuilt

    def poll(self) -> ReloadReport | None:
        """Check the files if :attr:`poll_seconds` have passed since the last check."""
        now = self._clock()
        if now - self._last_poll < self.poll_seconds:
            return None
        self._last_poll = now
        return self.check()

    def check(self) -> ReloadReport | None:
        """Rebuild what changed since the last check; ``None`` when nothing did."""
        for recipe in self.programs.recipes():
            self.track(self.programs.files(recipe))
        changed = []
        for name, stamp in self._stamps.items():
            now = self._stamp(name)
            if now != stamp:
                self._stamps[name] = now
                changed.append(name)
        if not changed:
            return None
        start = time.perf_counter()
        touched = set(changed)
        targets = [r for r in self.programs.recipes() if touched & set(self.programs.files(r))]
        targets += [r for r in self.errors if r not in targets]
        self.unbuilt.clear()  # the next frame tries them again
        rebuilt, failed = [], []
        for recipe in targets:
            try:
                self.programs.rebuild(recipe)
            except BUILD_FAILURES as exc:
                self.errors[recipe] = as_compile_error(exc)
                failed.append(recipe)
            else:
                self.errors.pop(recipe, None)
                self.track(self.programs.files(recipe))
                rebuilt.append(recipe)
        self.last_report = ReloadReport(tuple(changed), tuple(rebuilt), tuple(failed), time.perf_counter() - start)
        return self.last_report
