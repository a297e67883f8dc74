"""GLSL assembly: ``#include`` resolution, a ``#define`` block after ``#version``, ``#line``.

bumpkit's shaders are package data under ``bumpkit/shaders``. A program file pulls in
chunks with ``#include "common/lighting.glsl"`` (paths relative to that folder). ``#line``
directives number file k's line n as ``k * LINES_PER_FILE + n``, so a driver's error maps
back to ``chunks/normal_map.frag.glsl:12``. (The line number carries the file rather than
the GLSL source-string number because Mesa reports some errors with source string 0
whatever ``#line`` said.) Features arrive as data (a mapping of names to values) and
become ``#define`` lines right after ``#version``.

Each file is pasted once per program, where it is first included in a branch the defines
switch on: each chunk includes what it uses, so one program asks for ``material.glsl``
dozens of times (75 in the POM fragment stage, 9,801 lines before; 1,338 now). Package
files are read once per process.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Mapping, Sequence

from bumpkit.gl.branches import Branches

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')
_VERSION = re.compile(r"^\s*#\s*version\b")
_CHUNKS = re.compile(r"^\s*#\s*pragma\s+bumpkit\s+chunks\s*$")
_SAMPLERS = re.compile(r"^\s*#\s*pragma\s+bumpkit\s+samplers\s*$")
_LAYERS = re.compile(r"^\s*#\s*pragma\s+bumpkit\s+layers\s*$")
_DEFINE_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
LINES_PER_FILE = 100000


_TEXTS: dict[str, str] = {}


def package_shader_text(name: str) -> str:
    """``bumpkit/shaders/<name>`` from the installed package (works from a wheel), read
    once per process: every program, and every look at a chunk's text (its slot, its
    explain groups), shares the copy. Hot reload forgets it (:func:`forget_shader_texts`)."""
    text = _TEXTS.get(name)
    if text is None:
        text = _TEXTS[name] = read_package_shader(name)
    return text


def forget_shader_texts() -> None:
    """Drop every kept text, so that the next :func:`package_shader_text` reads the files again."""
    _TEXTS.clear()


def read_package_shader(name: str) -> str:
    """Read ``bumpkit/shaders/<name>`` from the package now (no copy kept)."""
    node = resources.files("bumpkit").joinpath("shaders")
    for part in name.split("/"):
        node = node.joinpath(part)
    try:
        return node.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"bumpkit shader '{name}' is not in the package") from None


@dataclass
class AssembledSource:
    """One shader stage's final text plus the file name behind each source-string number."""

    text: str
    files: list[str] = field(default_factory=list)

    def locate(self, line: int) -> tuple[str, int]:
        """The (file, line in that file) behind a driver-reported line number."""
        number, local = divmod(line, LINES_PER_FILE)
        name = self.files[number] if 0 <= number < len(self.files) else f"<source {number}>"
        return name, local


def _format_define(name: str, value) -> str:
    if not _DEFINE_NAME.match(name):
        raise ValueError(f"invalid GLSL define name {name!r}")
    if value is True or value is None:
        return f"#define {name} 1"
    if isinstance(value, float):
        return f"#define {name} {value!r}"
    return f"#define {name} {value}"


def assemble(
    name: str,
    *,
    defines: Mapping[str, object] | None = None,
    chunks: Sequence[str] = (),
    read=package_shader_text,
) -> AssembledSource:
    """Assemble the shader ``name`` with its includes and the given defines.

    ``read(name) -> str`` loads a file; the default reads package data. Each included file
    is pasted once per program: a later ``#include`` of it becomes a comment line (so the
    numbering of the lines after it stays), as does an include in a branch that
    ``defines`` switch off (:class:`~bumpkit.gl.branches.Branches`). A line ``#pragma bumpkit chunks`` is
    replaced by an include of each of ``chunks``, in order: that is how a technique's
    recipe (an ordered list of chunk files) enters a program. A line ``#pragma bumpkit
    samplers`` is replaced by :func:`sampler_declarations` (``common/samplers.glsl``'s), a
    line ``#pragma bumpkit layers`` by :func:`layer_declarations` (``common/layer_arrays.glsl``'s).

    Where the injector cannot tell whether an include's branch is compiled (its condition
    names a macro some file defines or undefines), the file is pasted there and again at
    its next include; each paste is wrapped in a GLSL ``#ifndef`` guard, so the driver
    keeps the first it compiles and skips the others.
    """
    out = AssembledSource(text="")
    lines: list[str] = []
    stack: list[str] = []
    pasted: set[str] = set()  # files pasted where they are surely compiled
    branches = Branches(defines or {})
    version_seen = False

    def include(fname: str, compiled: bool | None, lineno: int, number: int) -> None:
        """Paste ``fname`` for line ``lineno`` of file ``number``, or leave one comment line."""
        if fname in stack:
            raise ValueError(f"{fname}: #include cycle through {' -> '.join(stack)}")
        if compiled is False or fname in pasted:
            why = "included above" if fname in pasted else "in a branch these defines leave out"
            lines.append(f"// {fname}: {why}")  # no '#include "': moderngl would resolve it
            return
        emit_file(fname, compiled)
        lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")

    def emit_file(fname: str, compiled: bool | None) -> None:
        nonlocal version_seen
        stack.append(fname)
        if compiled:
            pasted.add(fname)
        number = len(out.files)
        out.files.append(fname)
        text = read(fname)
        if text.count("\n") >= LINES_PER_FILE:
            raise ValueError(f"{fname}: more than {LINES_PER_FILE - 1} lines")
        guard = None
        if version_seen:
            guard = "BUMPKIT_INCLUDED_" + re.sub(r"[^A-Za-z0-9]", "_", fname).upper()
            lines.extend([f"#ifndef {guard}", f"#define {guard}", f"#line {number * LINES_PER_FILE + 1}"])
        branches.enter(compiled)
        for piece in _pieces(text):
            if isinstance(piece, str):
                lines.append(piece)
                continue
            lineno, line = piece
            if not version_seen and _VERSION.match(line):
                version_seen = True
                lines.append(line)
                for key, value in sorted((defines or {}).items()):
                    lines.append(_format_define(key, value))
                lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")
                continue
            if _CHUNKS.match(line):
                for chunk in chunks:
                    include(chunk, branches.compiled(), lineno, number)
                lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")
                continue
            generated = sampler_declarations if _SAMPLERS.match(line) else layer_declarations if _LAYERS.match(line) else None
            if generated is not None:
                for declaration in generated().splitlines():  # each at the pragma's line
                    lines.extend([f"#line {number * LINES_PER_FILE + lineno}", declaration])
                lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")
                continue
            match = _INCLUDE.match(line)
            if match:
                include(_resolve(fname, match.group(1)), branches.compiled(), lineno, number)
                continue
            branches.directive(line)
            lines.append(line)
        branches.leave()
        if guard:
            lines.append(f"#endif // {guard}")
        stack.pop()
        if not stack and not version_seen:
            raise ValueError(f"{fname}: no #version line")

    emit_file(name, True)
    out.text = "\n".join(lines) + "\n"
    return out


def sampler_declarations() -> str:
    """One ``uniform <glsl> <sampler>;  // unit N: <description>`` line per material and
    derived map kind (:data:`bumpkit.map_kinds.MAP_KINDS`), in unit order: what the
    programs bind (the environment's are declared in ``common/environment.glsl``)."""
    from bumpkit.map_kinds import MAP_KINDS

    kinds = sorted((k for k in MAP_KINDS.values() if k.owner != "environment"), key=lambda k: k.unit)
    return "".join(f"uniform {k.glsl} {k.sampler};  // unit {k.unit}: {k.description}\n" for k in kinds)


def layer_declarations() -> str:
    """The layers of the 2D-array kinds (:attr:`bumpkit.map_kinds.MapKind.layers`), from
    their records: per kind the texels read from it, ``<sampler>_texels`` (each its layer's
    fill until the material's chunk reads it), then per layer its index ``<SAMPLER>_<LAYER>``
    and each packed texture's channels in the texels, ``<FIELD>_TEXEL`` (e.g.
    ``CLEARCOAT_NORMAL_TEXEL`` for ``clearcoat_normal_texture``)."""
    from bumpkit.map_kinds import MAP_KINDS

    lines = []
    for k in sorted((k for k in MAP_KINDS.values() if k.layers), key=lambda k: k.unit):
        fills = ", ".join(f"vec4({', '.join(f'{c:.1f}' for c in layer.fill)})" for layer in k.layers)
        lines.append(f"vec4 {k.sampler}_texels[{len(k.layers)}] = vec4[{len(k.layers)}]({fills});")
        for index, layer in enumerate(k.layers):
            lines.append(f"#define {k.sampler.upper()}_{layer.name.upper()} {index}  // {layer.channel_text()}")
            lines += [f"#define {field.removesuffix('_texture').upper()}_TEXEL {k.sampler}_texels[{index}].{into}"
                      for field, _, into in layer.sources]
    return "".join(f"{line}\n" for line in lines)


@lru_cache(maxsize=512)
def _pieces(text: str) -> tuple[str | tuple[int, str], ...]:
    """``text`` as runs of plain lines (one string each) and ``(line number, line)`` for
    each preprocessor line: only those need looking at, and the chunks of a file are
    pasted into hundreds of programs."""
    pieces: list = []
    run: list[str] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith("#"):
            if run:
                pieces.append("\n".join(run))
                run = []
            pieces.append((lineno, line))
        else:
            run.append(line)
    if run:
        pieces.append("\n".join(run))
    return tuple(pieces)


def _resolve(current: str, target: str) -> str:
    """Includes are relative to the shaders root unless they start with ./ or ../."""
    if target.startswith("./") or target.startswith("../"):
        return str((Path(current).parent / target).as_posix()).replace("/./", "/")
    return target


_MESA_MSG = re.compile(r"^\s*(\d+):(\d+)\((\d+)\):\s*(.*)$")
_NVIDIA_MSG = re.compile(r"^\s*(\d+)\((\d+)\)\s*:\s*(.*)$")


def map_driver_log(log: str, source: AssembledSource) -> list[str]:
    """Rewrite a driver's compile log into ``file:line: message`` lines.

    Understands Mesa's ``0:12(5): error: ...`` and NVIDIA's ``0(12) : error C1008: ...``.
    Lines in neither form are kept as they are.
    """
    mapped = []
    for raw in log.splitlines():
        raw = raw.strip()
        if not raw:
            continue
        m = _MESA_MSG.match(raw)
        if m:
            name, line = source.locate(int(m.group(2)))
            mapped.append(f"{name}:{line}: {m.group(4)}")
            continue
        m = _NVIDIA_MSG.match(raw)
        if m:
            name, line = source.locate(int(m.group(2)))
            mapped.append(f"{name}:{line}: {m.group(3)}")
            continue
        mapped.append(raw)
    return mapped
