"""Compile and link programs from assembled sources; cache them on (files, features).

Compile errors become :class:`~bumpkit.errors.ShaderCompileError` whose one-line message
is ``file:line: <driver message>`` for the first error, with every mapped line kept in
``err.lines`` for a viewer panel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from bumpkit.errors import ShaderCompileError
from bumpkit.gl.shader_source import AssembledSource, assemble, map_driver_log, package_shader_text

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


class ProgramCache:
    """Programs keyed by recipe: each (files, features) combination is compiled once."""

    def __init__(self, ctx, read=package_shader_text):
        self.ctx = ctx
        self._read = read
        self._programs: dict[ProgramRecipe, object] = {}
        self._files: dict[ProgramRecipe, tuple[str, ...]] = {}
        self.on_release = None  # called with a program before a rebuild releases it

    def get(self, recipe: ProgramRecipe):
        program = self._programs.get(recipe)
        if program is None:
            defines = dict(recipe.defines)
            sources = {
                stage: assemble(name, defines=defines, chunks=recipe.stage_chunks(stage), read=self._read)
                for stage, name in recipe.stages().items()
            }
            program = build_program(self.ctx, sources)
            self._programs[recipe] = program
            self._files[recipe] = tuple(sorted({f for src in sources.values() for f in src.files}))
        return program

    def files(self, recipe: ProgramRecipe) -> tuple[str, ...]:
        """The shader files (names as ``read`` takes them) a cached program was built from."""
        return self._files.get(recipe, ())

    def recipes(self) -> tuple[ProgramRecipe, ...]:
        return tuple(self._programs)

    def rebuild(self, recipe: ProgramRecipe):
        """Compile ``recipe`` afresh from the current files. On success the new program
        replaces the cached one (the old is released); on a compile error the cached
        program stays and :class:`ShaderCompileError` is raised (for hot reload)."""
        old = self._programs.pop(recipe, None)
        old_files = self._files.pop(recipe, ())
        try:
            program = self.get(recipe)
        except Exception:
            if old is not None:
                self._programs[recipe] = old
                self._files[recipe] = old_files
            raise
        if old is not None:
            if self.on_release is not None:
                self.on_release(old)
            old.release()
        return program

    def release(self) -> None:
        for program in self._programs.values():
            program.release()
        self._programs.clear()
        self._files.clear()
