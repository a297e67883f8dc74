"""Compile and link programs from assembled sources; cache them on (files, features).

Compile errors become :class:`~bumpkit.errors.ShaderCompileError` whose one-line message
is ``file:line: <driver message>`` for the first error, with every mapped line kept in
``err.lines`` for a viewer panel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from bumpkit.errors import ShaderCompileError
from bumpkit.gl.context import make_current
from bumpkit.gl.lru import LruCache
from bumpkit.gl.shader_source import (AssembledSource, assemble, forget_shader_texts, map_driver_log,
                                      package_shader_text)

_STAGE_SUFFIX = {
    "vertex_shader": ".vert.glsl",
    "tess_control_shader": ".tesc.glsl",
    "tess_evaluation_shader": ".tese.glsl",
    "geometry_shader": ".geom.glsl",
    "fragment_shader": ".frag.glsl",
}

STAGES = ("vertex_shader", "tess_control_shader", "tess_evaluation_shader", "geometry_shader", "fragment_shader")


@dataclass(frozen=True)
class ProgramRecipe:
    """Which file feeds each stage, the chunks each stage includes, and the defines.

    ``chunks`` are files named ``*.vert.glsl``, ``*.tesc.glsl``, ``*.tese.glsl`` or
    ``*.frag.glsl``; each goes into the stage its suffix names, in the order given, at the
    stage file's ``#pragma bumpkit chunks`` line.
    """

    vertex: str
    fragment: str
    tess_control: str | None = None
    tess_evaluation: str | None = None
    defines: tuple[tuple[str, object], ...] = ()
    chunks: tuple[str, ...] = ()

    def stage_chunks(self, stage: str) -> tuple[str, ...]:
        suffix = _STAGE_SUFFIX[stage]
        return tuple(c for c in self.chunks if c.endswith(suffix))

    def stages(self) -> dict[str, str]:
        pairs = {
            "vertex_shader": self.vertex,
            "tess_control_shader": self.tess_control,
            "tess_evaluation_shader": self.tess_evaluation,
            "fragment_shader": self.fragment,
        }
        return {k: v for k, v in pairs.items() if v}


def _failed_stage(text: str, sources: Mapping[str, AssembledSource]) -> AssembledSource:
    """moderngl heads the driver's log with the stage's keyword (``fragment_shader``)."""
    for line in text.splitlines():
        if line.strip() in sources:
            return sources[line.strip()]
    return next(iter(sources.values()))


def _compile_error(exc: Exception, sources: Mapping[str, AssembledSource]) -> ShaderCompileError:
    text = str(exc)
    lines = [
        line
        for line in map_driver_log(text, _failed_stage(text, sources))
        if line.strip("=") and line not in sources and not line.startswith(("GLSL Compiler failed", "GLSL Linker failed"))
    ]
    errors = [line for line in lines if "error" in line.lower()]
    head = errors[0] if errors else (lines[0] if lines else "GLSL program failed to build")
    if "Linker" in text and not errors:
        head = f"link error: {head}"
    err = ShaderCompileError(" ".join(head.split()))
    err.lines = lines
    return err


def build_program(ctx, sources: Mapping[str, AssembledSource]):
    """Link a moderngl program from assembled stage sources, mapping errors to files."""
    try:
        return ctx.program(**{stage: src.text for stage, src in sources.items()})
    except Exception as exc:  # moderngl raises moderngl.Error with the driver's log
        if exc.__class__.__name__ != "Error":
            raise
        raise _compile_error(exc, sources) from None


DEFAULT_PROGRAM_BUDGET = 256
"""Programs a cache keeps (every technique x choice of the catalogue is a few hundred)."""


class ProgramCache:
    """Programs keyed by recipe: each (files, features) combination is compiled once, and
    at most ``budget`` are kept, the least recently used released first.

    A program from :meth:`get` stays valid until ``budget`` other programs have been asked
    for after it; inside ``with cache.holding():`` (one frame) none is released, and at
    its end those it used are spared. ``on_release(program)`` is called before the cache
    releases a program (eviction, :meth:`rebuild`, :meth:`discard`, :meth:`release`), so
    that whoever holds vertex arrays of it can drop them.
    """

    def __init__(self, ctx, read=package_shader_text, *, budget: int = DEFAULT_PROGRAM_BUDGET):
        self.ctx = ctx
        self._read = read
        self._programs = LruCache(budget, evict=self._release)
        self._files: dict[ProgramRecipe, tuple[str, ...]] = {}
        self.on_release = None  # called with a program before the cache releases it

    @property
    def budget(self) -> int:
        return self._programs.budget

    def __len__(self) -> int:
        return len(self._programs)

    def holding(self):
        """A block in which no program is released (see :class:`~bumpkit.gl.lru.LruCache`)."""
        return self._programs.holding()

    def begin_hold(self) -> None:
        self._programs.begin_hold()

    def end_hold(self) -> None:
        self._programs.end_hold()

    def get(self, recipe: ProgramRecipe):
        program = self._programs.get(recipe)
        if program is None:
            make_current(self.ctx)  # GL calls go to the current context, which may be another's
            defines = dict(recipe.defines)
            sources = {
                stage: assemble(name, defines=defines, chunks=recipe.stage_chunks(stage), read=self._read)
                for stage, name in recipe.stages().items()
            }
            program = build_program(self.ctx, sources)
            self._files[recipe] = tuple(sorted({f for src in sources.values() for f in src.files}))
            self._programs.put(recipe, program)
        return program

    def files(self, recipe: ProgramRecipe) -> tuple[str, ...]:
        """The shader files (names as ``read`` takes them) a cached program was built from."""
        return self._files.get(recipe, ())

    def recipes(self) -> tuple[ProgramRecipe, ...]:
        return tuple(self._programs.keys())

    def rebuild(self, recipe: ProgramRecipe):
        """Compile ``recipe`` afresh from the current files. On success the new program
        replaces the cached one (the old is released); on a compile error the cached
        program stays and :class:`ShaderCompileError` is raised (for hot reload). The package
        texts kept in memory are dropped first: one of them is what changed."""
        forget_shader_texts()
        old = self._programs.pop(recipe)
        old_files = self._files.pop(recipe, ())
        try:
            program = self.get(recipe)
        except Exception:
            if old is not None:
                self._programs.put(recipe, old)
                self._files[recipe] = old_files
            raise
        if old is not None:
            self._release(recipe, old, keep_files=True)
        return program

    def discard(self, recipe: ProgramRecipe) -> bool:
        """Release the cached program of ``recipe``; False if there was none."""
        return self._programs.discard(recipe)

    def release(self) -> None:
        make_current(self.ctx)
        self._programs.clear()
        self._files.clear()

    def _release(self, recipe: ProgramRecipe, program, *, keep_files: bool = False) -> None:
        if self.on_release is not None:
            self.on_release(program)
        program.release()
        if not keep_files:
            self._files.pop(recipe, None)
